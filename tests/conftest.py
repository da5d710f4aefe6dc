"""Shared pytest setup: which FMUs to test, built on demand.

The FMUs come from (first that applies):
  --fmu PATH (repeatable)            explicit .fmu files
  --fmu-dir DIR or $RDMV_FMU_DIR     every *.fmu in DIR
  $CARGO_TARGET_DIR/fmu or target/fmu of the repository
If that folder holds no .fmu, `cargo run --release -p build-fmu` builds them.
"""
from __future__ import annotations

import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent


def pytest_addoption(parser):
    g = parser.getgroup("rdmv")
    g.addoption("--fmu", action="append", default=[], help="an .fmu file to test (repeatable)")
    g.addoption("--fmu-dir", default=None, help="folder whose *.fmu files are tested")


def default_fmu_dir() -> Path:
    target = os.environ.get("CARGO_TARGET_DIR")
    return (Path(target) if target else ROOT / "target") / "fmu"


def build_fmus() -> None:
    subprocess.run(["cargo", "run", "--release", "-p", "build-fmu"], cwd=ROOT, check=True)


_found: list[Path] | None = None


def fmu_files(config) -> list[Path]:
    """The .fmu files under test (built once per session if missing)."""
    global _found
    if _found is None:
        explicit = [Path(p).resolve() for p in config.getoption("--fmu")]
        if explicit:
            _found = explicit
        else:
            d = config.getoption("--fmu-dir") or os.environ.get("RDMV_FMU_DIR")
            folder = Path(d) if d else default_fmu_dir()
            if not d and not sorted(folder.glob("*.fmu")):
                build_fmus()
            _found = sorted(folder.glob("*.fmu"))
            if not _found:
                raise pytest.UsageError(f"no .fmu files in {folder}")
    return _found


def pytest_generate_tests(metafunc):
    if "fmu_path" in metafunc.fixturenames:
        files = fmu_files(metafunc.config)
        metafunc.parametrize("fmu_path", files, ids=[f.stem for f in files])


@pytest.fixture(scope="session")
def all_fmus(request) -> list[Path]:
    """Every .fmu under test, for tests that need several at once."""
    return fmu_files(request.config)


@pytest.fixture(autouse=True)
def _fmpy_log_proxy_stays_valid():
    """After each test, fmpy's native log proxy targets a live callback (fmi_log.reanchor)."""
    yield
    from fmi_log import reanchor
    reanchor()

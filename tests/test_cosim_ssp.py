"""The coupled system as SSP 1.0 (build-fmu/src/ssp.rs): fmpy reads and runs
every `*.ssp` that build-fmu wrote beside the FMUs; its wiring is the Python
master's; its run is finite (and, for the LMPC system, stays on the path:
path max < 1 m, sinkage max < 0.04 m; the nominal MPC drifts by metres under
our own master too). Skipped when no .ssp has been built."""
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
try:
    import rdmv_cosim  # noqa: F401
except ImportError:
    sys.path.insert(0, str(ROOT / "cosim"))

from rdmv_cosim import Coupling, metrics  # noqa: E402
from rdmv_cosim.scenario import fmu_dirs  # noqa: E402


def ssp_files():
    for d in fmu_dirs():
        found = sorted(d.glob("*.ssp"))
        if found:
            return found
    return []


SSPS = ssp_files()
pytestmark = pytest.mark.skipif(not SSPS, reason="no .ssp in target/fmu: build-fmu has not written the SSP files")


@pytest.fixture(params=SSPS, ids=[p.stem for p in SSPS])
def ssp(request, tmp_path):
    path = request.param
    with zipfile.ZipFile(path) as z:
        z.extractall(tmp_path)
    return path, tmp_path


def test_ssp_wiring_equals_the_python_masters(ssp):
    from fmpy.ssp.ssd import get_connections, read_ssd
    path, unz = ssp
    ssd = read_ssd(str(path))  # validates SystemStructure.ssd against the SSP 1.0 schema
    assert ssd.version.startswith("1.")
    comps = {c.name: c for c in ssd.system.elements}
    assert set(comps) == {"plant", "controller"}
    coupling = Coupling(str(unz / comps["plant"].source), str(unz / comps["controller"].source))
    expected = {("plant" if c.source == "plant" else "controller", c.name) for c in coupling.wiring}
    got = {(a.parent.name, a.name) for a, b in get_connections(ssd.system)}
    assert got == expected
    for a, b in get_connections(ssd.system):
        assert a.name == b.name and a.parent.name != b.parent.name


def test_fmpy_simulate_ssp_runs_the_paper_scenario(ssp, capsys):
    from fmpy.ssp.simulation import simulate_ssp
    path, unz = ssp
    r = simulate_ssp(str(path), stop_time=150.0, step_size=0.05)
    t = r["time"]
    m = metrics.metrics(t, r["plant.mrt.x"], r["plant.mrt.y"], r["plant.mrt.sinkage"],
                        r["plant.hrov.x"], r["plant.hrov.y"])
    with capsys.disabled():
        print(f"\n{path.name} under fmpy simulate_ssp (Jacobi, connectors start at 0, the FMUs' "
              f"default case and seed): " + "  ".join(f"{k} {v:.4f}" for k, v in m.items()))
    assert abs(len(t) - 3000) <= 1  # fmpy accumulates time += step
    for name in r.dtype.names:
        assert np.all(np.isfinite(r[name])), name
    if "lmpc" in path.name:  # the paper's controller stays on the path under fmpy's Jacobi master
        assert m["path_max"] < 1.0 and m["sinkage_max"] < 0.04, m

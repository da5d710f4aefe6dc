"""Batch runs: a grid of scenarios in parallel with dask.

The pattern of fmpy's parameter-variation example: one task per run, each task
instantiates its own FMUs, simulates, frees them and returns only the metrics.
The FMU files travel with the tasks as bytes (one dask key per file, shared by
all tasks), so the same batch runs unchanged on local processes or on a
dask.distributed cluster whose workers do not see this machine's files.
"""
from __future__ import annotations

import csv
import hashlib
import itertools
import os
import sys
import tempfile
import traceback
from dataclasses import asdict, replace
from pathlib import Path

from .metrics import METRICS
from .scenario import Scenario, find_fmu, run_scenario

GRID_KEYS = ("controller", "case", "seed", "amplitude", "omega", "speed")
_CACHE: dict[str, str] = {}


def grid(base: Scenario, controllers, cases, seeds, amplitudes=(None,), omegas=(None,),
         speeds=(None,)) -> list[Scenario]:
    """Every combination, controllers outermost."""
    return [replace(base, controller=c, case=k, seed=s, amplitude=a, omega=o, speed=v)
            for c, k, s, a, o, v in itertools.product(controllers, cases, seeds, amplitudes,
                                                      omegas, speeds)]


def _materialize(name: str, blob: bytes) -> str:
    """Write an FMU's bytes once per worker process; return its path."""
    key = hashlib.sha256(blob).hexdigest()[:16]
    path = _CACHE.get(key)
    if path is None or not os.path.isfile(path):
        d = tempfile.mkdtemp(prefix=f"rdmv-{key}-")
        path = os.path.join(d, f"{name}.fmu")
        with open(path, "wb") as f:
            f.write(blob)
        _CACHE[key] = path
    return path


def run_one(sc: Scenario, plant_blob: bytes, ctrl_blob: bytes) -> dict:
    """One task: run a scenario, return its row (scenario + metrics, or error)."""
    row = {k: getattr(sc, k) for k in GRID_KEYS}
    row.update(master=sc.master, duration=sc.duration, step=sc.step)
    try:
        plant = _materialize("rdmv_plant", plant_blob)
        ctrl = _materialize(f"rdmv_{sc.controller}", ctrl_blob)
        r = run_scenario(sc, plant_fmu=plant, controller_fmu=ctrl)
        row.update(r.metrics())
        row["amplitude_used"] = r.meta.get("amplitude")
        row["omega_used"] = r.meta.get("omega")
        row["speed_used"] = r.meta.get("speed")
        row["error"] = ""
    except Exception as e:  # one failed run must not lose the batch
        row.update({k: float("nan") for k in METRICS})
        row["error"] = f"{type(e).__name__}: {e}".replace("\n", " | ")
        row["traceback"] = traceback.format_exc(limit=3)
    return row


def run_batch(scenarios: list[Scenario], *, fmu_dir=None, scheduler: str = "processes",
              workers: int | None = None, progress: bool = True) -> list[dict]:
    """Run every scenario as a dask task and return one row per run, in order.

    `scheduler`: "processes" (default, local cores), "threads", "synchronous",
    or the address of a dask.distributed scheduler ("tcp://host:8786"); a
    `distributed.Client` already created in this process is used as well when
    `scheduler` is None."""
    import dask

    blobs = {}
    for c in sorted({s.controller for s in scenarios}):
        blobs[c] = Path(find_fmu(f"rdmv_{c}", fmu_dir)).read_bytes()
    plant = Path(find_fmu("rdmv_plant", fmu_dir)).read_bytes()
    d_plant = dask.delayed(plant, name="rdmv_plant.fmu", traverse=False)
    d_ctrl = {c: dask.delayed(b, name=f"rdmv_{c}.fmu", traverse=False) for c, b in blobs.items()}
    tasks = [dask.delayed(run_one, pure=False, name=f"run-{i}")(s, d_plant, d_ctrl[s.controller])
             for i, s in enumerate(scenarios)]

    client = None
    kwargs = {}
    if scheduler is not None and "://" in scheduler:
        from distributed import Client
        client = Client(scheduler)
    elif scheduler is not None:
        kwargs["scheduler"] = scheduler
        if workers:
            kwargs["num_workers"] = workers
    try:
        if client is not None:
            futures = client.compute(tasks)
            if progress and sys.stderr.isatty():
                from distributed import progress as dprogress
                dprogress(futures)
            rows = client.gather(futures)
        elif progress and kwargs.get("scheduler") != "synchronous" and sys.stderr.isatty():
            from dask.diagnostics import ProgressBar
            with ProgressBar(minimum=2.0, out=sys.stderr):
                rows = list(dask.compute(*tasks, **kwargs))
        else:
            rows = list(dask.compute(*tasks, **kwargs))
    finally:
        if client is not None:
            client.close()
    return rows


def write_table(rows: list[dict], path) -> str:
    """One CSV with the metrics of every run (full precision)."""
    keys = list(GRID_KEYS) + ["master", "duration", "step", "amplitude_used", "omega_used",
                                                     "speed_used"] \
        + list(METRICS) + ["error"]
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, extrasaction="ignore")
        w.writeheader()
        for r in rows:
            w.writerow({k: (repr(v) if isinstance(v, float) else ("" if v is None else v))
                        for k, v in r.items()})
    return str(path)


def read_table(path) -> list[dict]:
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    for r in rows:
        for k in METRICS:
            r[k] = float(r[k])
    return rows


__all__ = ["grid", "run_batch", "run_one", "write_table", "read_table", "asdict"]

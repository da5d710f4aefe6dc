"""Smoke test of the FMI 3.0 FMUs with fmpy (run by hand after `cargo run --release -p build-fmu`):

    .venv/bin/python fmi3/fmpy_smoke.py [FMU_DIR]      # FMU_DIR: target/fmu ($CARGO_TARGET_DIR/fmu)

For each FMU in FMU_DIR/fmi3: fmpy's validate_fmu finds no problem, simulate_fmu runs 5 s and
gives the FMI 2.0 FMU's results bit for bit (the wall-clock solve.*.time outputs left out), and
FMU3Slave steps by hand with an FMU state saved, restored and serialized.
"""
import os
import sys

import numpy as np
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Slave
from fmpy.validation import validate_fmu


def wall_clock(name):
    return name.startswith("solve.") and name.endswith(".time")


def main(fmu_dir):
    failures = 0
    for f in sorted(os.listdir(os.path.join(fmu_dir, "fmi3"))):
        p3, p2 = os.path.join(fmu_dir, "fmi3", f), os.path.join(fmu_dir, f)
        md = read_model_description(p3)
        problems = validate_fmu(p3)
        a, b = simulate_fmu(p2, stop_time=5.0), simulate_fmu(p3, stop_time=5.0)
        cols = [n for n in a.dtype.names if not wall_clock(n)]
        same = set(cols) <= set(b.dtype.names) and all(np.array_equal(a[n], b[n]) for n in cols)
        # by hand: 20 steps, a state, 10 steps, restore, the same 10 steps
        s = FMU3Slave(guid=md.guid, unzipDirectory=extract(p3), modelIdentifier=md.coSimulation.modelIdentifier, instanceName="smoke")
        s.instantiate()
        s.enterInitializationMode(startTime=0.0)
        s.exitInitializationMode()
        h = float(md.defaultExperiment.stepSize)
        outs = [v.valueReference for v in md.modelVariables if v.causality == "output" and v.type == "Float64" and not wall_clock(v.name)]
        n = sum(int(v.dimensions[0].start) if v.dimensions else 1 for v in md.modelVariables if v.valueReference in outs)
        for k in range(20):
            s.doStep(k * h, h)
        st = s.getFMUState()
        for k in range(20, 30):
            s.doStep(k * h, h)
        y1 = s.getFloat64(outs, nValues=n) if outs else []
        s.setFMUState(st)
        for k in range(20, 30):
            s.doStep(k * h, h)
        y2 = s.getFloat64(outs, nValues=n) if outs else []
        size = len(s.serializeFMUState(st))
        s.freeFMUState(st)
        s.terminate()
        s.freeInstance()
        ok = not problems and same and y1 == y2
        failures += not ok
        print(f"{f}: fmiVersion {md.fmiVersion}, validate {'ok' if not problems else problems}, "
              f"simulate_fmu == FMI 2.0 {same}, FMU state round trip {y1 == y2} ({size} bytes)")
    return failures


if __name__ == "__main__":
    default = os.path.join(os.environ.get("CARGO_TARGET_DIR", "target"), "fmu")
    sys.exit(1 if main(sys.argv[1] if len(sys.argv) > 1 else default) else 0)

"""Demo: simulate every built FMU on its own with fmpy (inputs at their start
values) for a short horizon and print each output's final value, minimum and
maximum. Usage: demo.py FMU_DIR [SECONDS]"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu


def main(argv: list[str]) -> int:
    folder = Path(argv[1]) if len(argv) > 1 else Path("target/fmu")
    horizon = float(argv[2]) if len(argv) > 2 else 10.0
    fmus = sorted(folder.glob("*.fmu"))
    if not fmus:
        print(f"no .fmu in {folder}", file=sys.stderr)
        return 1
    failed = 0
    for path in fmus:
        md = read_model_description(str(path))
        de = md.defaultExperiment
        start = float(de.startTime or 0.0)
        stop = start + horizon
        if de.stopTime:
            stop = min(stop, float(de.stopTime))
        try:
            res = simulate_fmu(str(path), stop_time=stop)
        except Exception as e:  # report and go on with the next FMU
            print(f"{path.name}: simulation failed: {e}")
            failed += 1
            continue
        outputs = [v for v in md.modelVariables if v.causality == "output"]
        print(f"{path.name}: {md.modelName} ({len(md.modelVariables)} variables), open loop, "
              f"{len(res)} points from t={res['time'][0]:g} to t={res['time'][-1]:g} s (step {de.stepSize} s)")
        for v in outputs:
            if v.type == "String":
                continue
            col = res[v.name]
            unit = f" {v.unit}" if getattr(v, "unit", None) else ""
            print(f"  {v.name:24s} final {col[-1]:.6g}{unit}   min {np.min(col):.6g}   max {np.max(col):.6g}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

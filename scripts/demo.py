"""Demo: simulate every built FMU with fmpy over its default experiment and
print the final value of each output. Usage: demo.py FMU_DIR"""
from __future__ import annotations

import sys
from pathlib import Path

import numpy as np
from fmpy import read_model_description, simulate_fmu


def main(argv: list[str]) -> int:
    folder = Path(argv[1]) if len(argv) > 1 else Path("target/fmu")
    fmus = sorted(folder.glob("*.fmu"))
    if not fmus:
        print(f"no .fmu in {folder}", file=sys.stderr)
        return 1
    for path in fmus:
        md = read_model_description(str(path))
        de = md.defaultExperiment
        res = simulate_fmu(str(path))
        outputs = [v for v in md.modelVariables if v.causality == "output"]
        print(f"{path.name}: {md.modelName} ({len(md.modelVariables)} variables), "
              f"{len(res)} points from t={res['time'][0]:g} to t={res['time'][-1]:g} s (step {de.stepSize} s)")
        for v in outputs:
            col = res[v.name]
            unit = f" {v.unit}" if getattr(v, "unit", None) else ""
            print(f"  {v.name:24s} final {col[-1]:.6g}{unit}   min {np.min(col):.6g}   max {np.max(col):.6g}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

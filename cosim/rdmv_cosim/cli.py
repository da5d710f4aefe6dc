"""Command line: `python -m rdmv_cosim {run,paper,batch,fig45,theorem2,table5,table2} ...` (see --help)."""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import replace
from pathlib import Path

from . import learning
from . import paper as _paper
from .batch import grid, run_batch, write_table
from .fmu import CosimError
from .metrics import METRICS
from .options import add_scenario_options, scenario_from_args
from .scenario import CASES, CONTROLLERS, PAPER_DURATION, PAPER_STEP, Scenario, run_scenario

_LABELS = {"path_avg": "MRT path avg", "path_max": "MRT path max",
           "sinkage_avg": "sinkage avg", "sinkage_max": "sinkage max",
           "sync_avg": "HROV sync avg", "sync_max": "HROV sync max"}


def _floats(s):
    return [float(x) for x in s.split(",")] if s else [None]


def _ints(s):
    out = []
    for part in s.split(","):
        if "-" in part:
            a, b = part.split("-")
            out += list(range(int(a), int(b) + 1))
        else:
            out.append(int(part))
    return out


def format_metrics(m: dict) -> str:
    return "  ".join(f"{_LABELS[k]} {m[k]:.4f} m" for k in METRICS)


def comparison_table(ours: dict[str, dict]) -> str:
    """Our figures beside the paper's Tables 7 and 8, one row per metric."""
    cols = [c for c in ("lmpc", "mpc") if c in ours]
    head = f"{'metric (m)':<16}{'source':<9}" + "".join(
        f"{c.upper() + ' ours':>12}{c.upper() + ' paper':>13}" for c in cols)
    lines = [head, "-" * len(head)]
    for k in METRICS:
        row = f"{_LABELS[k]:<16}{_paper.SOURCE[k]:<9}"
        for c in cols:
            row += f"{ours[c][k]:>12.4f}{_paper.paper_text(c, k):>13}"
        lines.append(row)
    if "lmpc" in ours and "mpc" in ours:
        for k in ("path_avg", "sync_avg"):
            ratio = ours["mpc"][k] / ours["lmpc"][k] if ours["lmpc"][k] > 0 else float("inf")
            pr = _paper.TABLES_7_8["mpc"][k] / _paper.TABLES_7_8["lmpc"][k]
            lines.append(f"MPC/LMPC {_LABELS[k]}: ours {ratio:.1f}x, paper {pr:.0f}x")
    return "\n".join(lines)


def cmd_run(args) -> int:
    sc = scenario_from_args(args)
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    r = run_scenario(sc, fmu_dir=args.fmu_dir, progress=not args.quiet)
    stem = f"{sc.controller}_{sc.case}_seed{sc.seed}" + ("" if sc.master == "gauss-seidel" else "_jacobi")
    r.to_csv(out / f"{stem}.csv")
    m = r.metrics()
    print(f"{sc.label()}: {format_metrics(m)}")
    print(f"results: {out / (stem + '.csv')}")
    if not args.no_plots:
        from . import plots  # matplotlib (1.3 s to import) only when plotting
        print("plots:", plots.fig6({sc.controller.upper(): r}, out / f"{stem}_fig6.png"),
              plots.fig7({sc.case: r}, out / f"{stem}_fig7.png"))
    if args.json:
        print(json.dumps(m))
    return 0


def paper_runs(seed: int = 1, duration: float = PAPER_DURATION, step: float = PAPER_STEP,
               master: str = "gauss-seidel", fmu_dir=None, scheduler="processes",
               workers=None, progress=True, base: Scenario | None = None):
    """The paper scenario (OcdRan, LMPC and MPC) and the LMPC in the other three
    cases of Fig. 7, in parallel. Returns {(controller, case): Result}."""
    import dask

    base = base or Scenario()
    wanted = [("lmpc", "OcdRan"), ("mpc", "OcdRan")] + [("lmpc", c) for c in CASES if c != "OcdRan"]
    scs = [replace(base, controller=c, case=k, seed=seed, duration=duration, step=step, master=master)
           for c, k in wanted]
    tasks = [dask.delayed(run_scenario, pure=False)(s, fmu_dir=fmu_dir) for s in scs]
    kw = {"scheduler": scheduler}
    if workers:
        kw["num_workers"] = workers
    if progress and sys.stderr.isatty():
        from dask.diagnostics import ProgressBar
        with ProgressBar(minimum=2.0, out=sys.stderr):
            res = dask.compute(*tasks, **kw)
    else:
        res = dask.compute(*tasks, **kw)
    return dict(zip(wanted, res))


def cmd_paper(args) -> int:
    from . import plots  # matplotlib on demand (see cmd_run)

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = scenario_from_args(args)
    runs = paper_runs(seed=args.seed, duration=args.duration, step=args.step, master=args.master,
                      fmu_dir=args.fmu_dir, scheduler=args.scheduler, workers=args.workers,
                      progress=not args.quiet, base=base)
    ours = {c: runs[(c, "OcdRan")].metrics() for c in ("lmpc", "mpc")}
    print(f"Paper scenario: case OcdRan, {args.duration:g} s, T = {args.step:g} s, seed {args.seed}, "
          f"{args.master} master")
    print(comparison_table(ours))
    print("\nFig. 7 (LMPC per disturbance case):")
    for c in CASES:
        print(f"  {c:<9} {format_metrics(runs[('lmpc', c)].metrics())}   paper: {_paper.FIG7_TEXT[c]}")
    for (c, k), r in runs.items():
        r.to_csv(out / f"{c}_{k}_seed{args.seed}.csv")
    f6 = plots.fig6({"LMPC": runs[("lmpc", "OcdRan")], "MPC": runs[("mpc", "OcdRan")]}, out / "fig6.png")
    f7 = plots.fig7({c: runs[("lmpc", c)] for c in CASES}, out / "fig7.png")
    print(f"\nplots: {f6} {f7}\nresults: {out}/*.csv")
    return 0


def cmd_batch(args) -> int:
    base = scenario_from_args(args)
    scs = grid(base, args.controllers.split(","), args.cases.split(","), _ints(args.seeds),
               _floats(args.amplitudes), _floats(args.omegas), _floats(args.speeds))
    for s in scs:
        if s.controller not in CONTROLLERS or s.case not in CASES:
            raise CosimError(f"bad grid entry {s.controller}/{s.case}: "
                             f"controllers {CONTROLLERS}, cases {CASES}")
    print(f"batch: {len(scs)} runs of {args.duration:g} s")
    rows = run_batch(scs, fmu_dir=args.fmu_dir, scheduler=args.scheduler, workers=args.workers,
                     progress=not args.quiet)
    path = write_table(rows, args.out)
    for r in rows:
        tag = f"{r['controller']:<5}{r['case']:<9}seed={r['seed']:<4}" + "".join(
            f"{k}={r[k]:g} " for k in ("amplitude", "omega", "speed") if r.get(k) is not None)
        print(tag + (f"ERROR {r['error']}" if r["error"] else format_metrics(r)))
    print(f"table: {path}")
    return 1 if any(r["error"] for r in rows) else 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="python -m rdmv_cosim", description=__doc__)
    sub = p.add_subparsers(dest="cmd", required=True)

    s = sub.add_parser("run", help="one scenario: CSV, metrics, plots")
    s.add_argument("--controller", choices=CONTROLLERS, default="lmpc")
    s.add_argument("--case", choices=CASES, default="OcdRan")
    s.add_argument("--out", default="cosim-results")
    s.add_argument("--no-plots", action="store_true")
    s.add_argument("--json", action="store_true", help="also print the metrics as JSON")
    add_scenario_options(s)
    s.set_defaults(fn=cmd_run)

    s = sub.add_parser("paper", help="the paper scenario, Tables 7-8 side by side, Figs. 6-7")
    s.add_argument("--out", default="paper-results")
    s.add_argument("--scheduler", default="processes")
    s.add_argument("--workers", type=int, default=None)
    add_scenario_options(s)
    s.set_defaults(fn=cmd_paper)

    s = sub.add_parser("batch", help="a grid of runs in parallel with dask; one metrics CSV")
    s.add_argument("--controllers", default="lmpc,mpc")
    s.add_argument("--cases", default="OcdRan")
    s.add_argument("--seeds", default="1", help="e.g. 1-5 or 1,3,7")
    s.add_argument("--amplitudes", default="", help="comma list (default: the FMU's)")
    s.add_argument("--omegas", default="")
    s.add_argument("--speeds", default="")
    s.add_argument("--scheduler", default="processes",
                   help="processes|threads|synchronous or tcp://host:port of a dask scheduler")
    s.add_argument("--workers", type=int, default=None)
    s.add_argument("--out", default="batch-metrics.csv")
    add_scenario_options(s, single=False)
    s.set_defaults(fn=cmd_batch)

    learning.add_parsers(sub)  # fig45, theorem2, table5, table2 (issue 7)
    return p


def main(argv=None) -> int:
    args = build_parser().parse_args(argv)
    try:
        return args.fn(args)
    except CosimError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

"""The learning results of the paper (Section 4.3, Theorem 2) on a recorded run.

Figs. 4-5: the learned f_hat2, f_hat3 (controller outputs `fhat2[j]`, `fhat3[j]`, eq. 48)
against the true f2, f3 (plant outputs `f2[j]`, `f3[j]`, eqs. 30/32 as the increment per
period T) and the noisy measured values (eq. 47); per component the MSE and the max error.

Time alignment (Gauss-Seidel master, see master.py: row k holds the plant's outputs read at
t_k and the controller's outputs after its step at t_k):

* plant row k: the state X(k), `f[j]` = f(X(k), t_k), the increment of the Euler-discrete
  model over [t_k, t_k + T] besides A X + B U, and `noise[j]` = w(k), the noise of the period
  [t_k, t_k + T) (drawn at t_k);
* controller row k: `fhat[j]` = f_hat queried at s(k) = (X(k), U(k-1)) (CONTROLLER.md item 6),
  i.e. its prediction of the increment over [t_k, t_k + T]: it is compared with f at row k;
* the measured value of the same transition is f~ = X(k+1) - A X(k) - B U(k) (eq. 47). The
  controller outputs it as `ftilde[j]` at the sample where it is formed, k+1; so ftilde at row
  k+1 is compared with f at row k. A build without `ftilde` outputs gets the measured value as
  f + noise at row k (the plant's Euler-of-the-period increment; the real f~ also carries the
  plant's substep integration error).
* Jacobi master: the controller's outputs of row k are those of its step at t_{k-1}, so every
  controller column is read one row later.

Warm-up: the rows before the KI data set first reaches its final size (ki.window) are left out
of the statistics (f_hat = 0 with no sample, eq. 48 over fewer than N samples before that).

Theorem 2 (eq. 70): |f(s(k)) - f_hat(s(k))|_inf <= (L_n + L*)/L_n p + 2 e_bar. Our reading of
p: p = L_n eps, eps the inf-norm distance from the query s(k) to the nearest sample of the KI
data set (Theorem 1: eps_S = p / L_n). We check it per step, with eps_k of that step (the first
line of eq. 75: (L_n + L*) eps_k + 2 e_bar), and with the sup over steps of eps_k (a constant p).
L* is estimated from the recorded true f with LACKI ([24]): the largest
(|f_i - f_j|_inf - lambda) / |s_i - s_j|_inf over pairs of recorded (s, f) (a NumPy port of
rdmv_control::kinky_inference::lacki_lipschitz, same formula).
"""
from __future__ import annotations

import os
import subprocess
from dataclasses import dataclass
from pathlib import Path
from time import perf_counter

import numpy as np

from .fmu import CosimError
from .master import Coupling
from .options import add_scenario_options, scenario_from_args
from .result import Result
from .scenario import CASES, case_value, find_fmu, run_scenario, target_dirs

#: (n_x, state variable names, input variable names) of the TROV (2) and HROV (3) (eq. 27)
SYSTEMS = {
    2: (("trov.u", "trov.v", "trov.r", "trov.delta"), ("tau2.FX", "tau2.FY", "tau2.TN")),
    3: (("hrov.u", "hrov.v", "hrov.r", "hrov.w", "hrov.z"),
        ("tau3.FX", "tau3.FY", "tau3.FZ", "tau3.TN")),
}
#: Section 4: the noise bound e_bar per component, T * 0.05 (our reading; heave T * 0.01)
E_BAR = 0.05 * 0.05

#: Table 5 of the paper: (proposed NPL, comparative NPL)
TABLE5 = {"samples": (6, 13), "mse": (0.0856, 0.1251), "time": (82.27, 123.18)}


def _col(r, name: str) -> np.ndarray:
    """A controller column (prefixed 'controller.' where it clashes with a plant output)."""
    if name in r:
        return r[name]
    return r["controller." + name]


def _ctrl_shift(r) -> int:
    return 1 if r.meta.get("master", "gauss-seidel") == "jacobi" else 0


@dataclass
class Learned:
    """One system's aligned series over rows 0..m-1 (the transitions [t_k, t_k + T])."""

    system: int
    time: np.ndarray      # (m,) t_k
    f: np.ndarray         # (m, n) true f at row k
    fhat: np.ndarray      # (m, n) f_hat predicting the transition of row k
    measured: np.ndarray  # (m, n) f~ of that transition
    measured_source: str  # "ftilde" or "f+noise"
    window: np.ndarray    # (m,) KI data set size used for fhat of row k
    start: int            # first row of the statistics (after the warm-up)

    @property
    def error(self) -> np.ndarray:
        return self.fhat - self.f

    def stats(self) -> dict:
        """Per component MSE, max |error| (and the same for measured - f), after warm-up."""
        e = self.error[self.start:]
        em = (self.measured - self.f)[self.start:]
        return {"mse": (e ** 2).mean(axis=0), "max": np.abs(e).max(axis=0),
                "mse_meas": (em ** 2).mean(axis=0), "max_meas": np.abs(em).max(axis=0),
                "mse_all": float((e ** 2).mean())}


def learned(r, system: int) -> Learned:
    """The aligned f, f_hat and measured f~ of system 2 (TROV) or 3 (HROV) of a run."""
    n = len(SYSTEMS[system][0])
    sh = _ctrl_shift(r)
    rows = len(r.time) - 1 - sh   # rows with a transition and a controller step after them
    f = np.column_stack([r[f"f{system}[{j}]"] for j in range(1, n + 1)])
    fhat = np.column_stack([_col(r, f"fhat{system}[{j}]") for j in range(1, n + 1)])
    win = _col(r, f"ki.window{system}")
    if f"ftilde{system}[1]" in r:
        ft = np.column_stack([_col(r, f"ftilde{system}[{j}]") for j in range(1, n + 1)])
        meas = ft[1 + sh:rows + 1 + sh]
        src = "ftilde"
    else:
        noise = np.column_stack([r[f"noise{system}[{j}]"] for j in range(1, n + 1)])
        meas = (f + noise)[:rows]
        src = "f+noise"
    fhat = fhat[sh:rows + sh]
    win = win[sh:rows + sh]
    full = np.nonzero(win >= win.max())[0]
    start = int(full[0]) if len(full) and win.max() > 0 else rows
    return Learned(system, r.time[:rows], f[:rows], fhat, meas, src, win, start)


# ---------------------------------------------------------------- Theorem 2

def lacki(s: np.ndarray, f: np.ndarray, lam: float = 0.0, chunk: int = 256) -> float:
    """LACKI ([24]): max over pairs (|f_i - f_j|_inf - lam) / |s_i - s_j|_inf, at least 0;
    pairs at zero distance skipped. NumPy port of kinky_inference::lacki_lipschitz."""
    s = np.asarray(s, float)
    f = np.asarray(f, float)
    best = 0.0
    for a in range(0, len(s), chunk):
        ds = np.abs(s[a:a + chunk, None, :] - s[None, :, :]).max(axis=2)
        df = np.abs(f[a:a + chunk, None, :] - f[None, :, :]).max(axis=2)
        ok = ds > 0
        if ok.any():
            best = max(best, float(((df[ok] - lam) / ds[ok]).max()))
    return best


def state_input(r, system: int) -> tuple[np.ndarray, np.ndarray]:
    """X(k) (plant rows) and the applied U(k) (the controller's output fed to the plant over
    [t_k, t_k + T]; Gauss-Seidel: row k, Jacobi: row k of the exchanged outputs, i.e. the
    controller's previous step). Both (rows, .)."""
    xs, us = SYSTEMS[system]
    x = np.column_stack([r[n] for n in xs])
    u = np.column_stack([_col(r, n) for n in us])
    return x, u


def query_distances(r, system: int, window: int) -> np.ndarray:
    """eps_k: inf-norm distance from the query s(k) = (X(k), U(k-1)) to the nearest sample
    s(j) = (X(j), U(j)), j = k-window..k-1, of the sliding window (eq. 51). NaN for k < 2."""
    x, u = state_input(r, system)
    m = len(r.time) - 1
    eps = np.full(m, np.nan)
    for k in range(2, m):
        q = np.concatenate([x[k], u[k - 1]])
        lo = max(0, k - window)
        smp = np.column_stack([x[lo:k], u[lo:k]])
        eps[k] = np.abs(smp - q).max(axis=1).min()
    return eps


@dataclass
class Theorem2:
    system: int
    l_n: float
    l_star: float
    e_bar: float
    p: float                 # L_n * sup eps_k
    error: np.ndarray        # |f - f_hat|_inf per step (after warm-up)
    bound_step: np.ndarray   # (L_n + L*) eps_k + 2 e_bar
    bound_sup: float         # (L_n + L*)/L_n p + 2 e_bar
    meas_err_max: float      # max |f~ - f|_inf: how far the measurement noise is from e_bar

    @property
    def worst_ratio_step(self) -> float:
        return float(np.max(self.error / self.bound_step))

    @property
    def worst_ratio_sup(self) -> float:
        return float(np.max(self.error) / self.bound_sup)


def theorem2(r, system: int, l_n: float, window: int, e_bar: float = E_BAR,
             lam: float = 0.0, lacki_stride: int = 1) -> Theorem2:
    """Check eq. 70 at every step of a sliding-window (ki.method = 0) Gauss-Seidel run."""
    if _ctrl_shift(r):
        raise ValueError("theorem2 needs a Gauss-Seidel run (the window is rebuilt from rows)")
    lr = learned(r, system)
    x, u = state_input(r, system)
    m = len(lr.time)
    s = np.column_stack([x[:m], u[:m]])
    l_star = lacki(s[::lacki_stride], lr.f[::lacki_stride], lam)
    eps = query_distances(r, system, window)[:m]
    k0 = max(lr.start, 2)
    err = np.abs(lr.error[k0:]).max(axis=1)
    eps = eps[k0:]
    p = l_n * float(np.max(eps))
    return Theorem2(system, l_n, l_star, e_bar, p, err, (l_n + l_star) * eps + 2 * e_bar,
                    (l_n + l_star) / l_n * p + 2 * e_bar,
                    float(np.abs(lr.measured - lr.f)[k0:].max()))


# ---------------------------------------------------------------- Table 5

def solve_time_total(r) -> float:
    """Sum over the run of the four OCP solve times the controller reports (s)."""
    names = ("solve.dmpc1.time", "solve.dmpc3.time", "solve.lmpc2.time", "solve.lmpc3.time")
    sh = _ctrl_shift(r)
    m = len(r.time) - 1
    return float(sum(_col(r, n)[sh:m + sh].sum() for n in names))


def npl_summary(r, wall: float) -> dict:
    """Table 5's figures of one run: samples (TROV, HROV: final KI data set sizes), MSE of the
    learned dynamics (over every component of both systems after warm-up), times."""
    l2, l3 = learned(r, 2), learned(r, 3)
    e = np.concatenate([l2.error[l2.start:].ravel(), l3.error[l3.start:].ravel()])
    return {"samples2": int(l2.window[-1]), "samples3": int(l3.window[-1]),
            "mse": float((e ** 2).mean()), "mse2": l2.stats()["mse_all"], "mse3": l3.stats()["mse_all"],
            "solve_time": solve_time_total(r), "wall": float(wall)}


# ---------------------------------------------------------------- Figs. 4-5

_UNITS = {2: ("m/s", "m/s", "rad/s", "rad"), 3: ("m/s", "m/s", "rad/s", "m/s", "m")}


def fig_learned(lr: Learned, path, title: str | None = None) -> str:
    """Fig. 4 (system 2) / Fig. 5 (system 3): per component the measured f~, f_hat and the
    true f over time (left) and the histogram of f_hat - f (right)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = lr.f.shape[1]
    fig, ax = plt.subplots(n, 2, figsize=(13, 2.4 * n), gridspec_kw={"width_ratios": [3, 1]})
    st = lr.stats()
    for j in range(n):
        a = ax[j, 0]
        a.plot(lr.time, lr.measured[:, j], ".", ms=1.5, color="0.6", label=f"measured f~ ({lr.measured_source})")
        a.plot(lr.time, lr.fhat[:, j], "-", lw=0.8, color="C0", label="estimated f_hat")
        a.plot(lr.time, lr.f[:, j], "-", lw=0.8, color="C3", label="actual f")
        a.set_ylabel(f"f{lr.system}_{j + 1} ({_UNITS[lr.system][j]})")
        if j == 0:
            a.legend(fontsize=7, loc="upper right")
        e = lr.error[lr.start:, j]
        b = ax[j, 1]
        b.hist(e, bins=60, color="C0")
        b.set_title(f"MSE {st['mse'][j]:.2e}, max {st['max'][j]:.2e}", fontsize=8)
    ax[-1, 0].set_xlabel("t (s)")
    ax[-1, 1].set_xlabel("f_hat - f")
    fig.suptitle(title or f"Fig. {4 if lr.system == 2 else 5}: learned f{lr.system}")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


# ---------------------------------------------------------------- commands

def _run(args, ctrl_params: dict | None = None):
    """One LMPC run of the scenario of the command line (or a recorded CSV); (Result, wall s)."""
    if getattr(args, "from_csv", None):
        return Result.from_csv(args.from_csv), float("nan")
    sc = scenario_from_args(args)
    sc.controller = "lmpc"
    sc.ctrl_params = {**sc.ctrl_params, **(ctrl_params or {})}
    t0 = perf_counter()
    r = run_scenario(sc, fmu_dir=args.fmu_dir, progress=not args.quiet)
    return r, perf_counter() - t0


def _ctrl_param(r, name: str, default: float) -> float:
    cp = r.meta.get("ctrl_params", {}) or {}
    return float(cp.get(name, default))


def _fmt(v) -> str:
    return " ".join(f"{x:9.2e}" for x in v)


def cmd_fig45(args) -> int:
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    r, _ = _run(args)
    if not getattr(args, "from_csv", None):
        r.to_csv(out / "lmpc_learning.csv")
    print(f"Figs. 4-5: {r.meta.get('label', '')}, f_hat (eq. 48) vs the true f (eqs. 30/32) per "
          "period T; paper: no figure printed, 'the estimated value fits the actual value well, "
          "the error is bounded' (Section 4.3)")
    for sysn, fig in ((2, 4), (3, 5)):
        lr = learned(r, sysn)
        st = lr.stats()
        print(f"\nFig. {fig} ({'TROV' if sysn == 2 else 'HROV'}), rows {lr.start}..{len(lr.time) - 1}, "
              f"measured = {lr.measured_source}")
        print(f"  {'component':<18}" + "".join(f"{f'f{sysn}_{j + 1}':>10}" for j in range(lr.f.shape[1])))
        print(f"  {'MSE f_hat - f':<18}{_fmt(st['mse'])}")
        print(f"  {'max |f_hat - f|':<18}{_fmt(st['max'])}")
        print(f"  {'MSE f~ - f':<18}{_fmt(st['mse_meas'])}")
        print(f"  {'max |f~ - f|':<18}{_fmt(st['max_meas'])}")
        print(f"  {'rms of f':<18}{_fmt(np.sqrt((lr.f[lr.start:] ** 2).mean(axis=0)))}")
        print("  plot:", fig_learned(lr, out / f"fig{fig}.png"))
    return 0


def cmd_theorem2(args) -> int:
    r, _ = _run(args)
    print(f"Theorem 2 (eq. 70) on {r.meta.get('label', '')}: |f - f_hat|_inf <= (L_n + L*)/L_n p + 2 e_bar")
    print("  p = L_n sup_k eps_k, eps_k = inf-norm distance from s(k) to the nearest window sample;"
          " L* by LACKI on the recorded true f (lambda = %g)" % args.lam)
    worst = 0.0
    for sysn in (2, 3):
        l_n = _ctrl_param(r, f"L_n{sysn}", (0.5578, 0.7957)[sysn - 2])
        win = int(_ctrl_param(r, f"N_ki{sysn}", 5))
        th = theorem2(r, sysn, l_n, win, lam=args.lam, lacki_stride=args.lacki_stride)
        ok_s = np.all(th.error <= th.bound_step)
        ok_p = np.all(th.error <= th.bound_sup)
        print(f"  {'TROV' if sysn == 2 else 'HROV'}: L_n {l_n:g}  L* {th.l_star:.4g}  e_bar {th.e_bar:g}  "
              f"p {th.p:.4g}  max error {th.error.max():.3e}  max |f~ - f| {th.meas_err_max:.3e}")
        print(f"     per-step bound (L_n+L*) eps_k + 2 e_bar: min {th.bound_step.min():.3e}, "
              f"worst error/bound {th.worst_ratio_step:.3f} -> {'holds' if ok_s else 'VIOLATED'} at every step")
        print(f"     sup bound (L_n+L*)/L_n p + 2 e_bar = {th.bound_sup:.3e}, "
              f"worst error/bound {th.worst_ratio_sup:.4f} -> {'holds' if ok_p else 'VIOLATED'}")
        if th.meas_err_max > th.e_bar:
            print(f"     note: the measured f~ departs from f by up to {th.meas_err_max:.3e} > e_bar (the plant's "
                  "substeps and the current's change within a period add to the noise): Theorem 2's noise "
                  "assumption |f~ - f| <= e_bar holds only approximately; with e_bar = that departure the "
                  f"worst per-step ratio is {np.max(th.error / (th.bound_step + 2 * (th.meas_err_max - th.e_bar))):.3f}")
        worst = max(worst, th.worst_ratio_step)
    print("  paper: 'the absolute value of the NPL estimated error is less than the conservative "
          "upper bound in Theorem 2' (Section 4.3)")
    return 0 if worst <= 1.0 else 1


def table5_text(ours: tuple[dict, dict]) -> str:
    a, b = ours
    rows = [("number of samples (TROV/HROV)", f"{a['samples2']}/{a['samples3']}", f"{b['samples2']}/{b['samples3']}",
             TABLE5["samples"], a["samples2"] + a["samples3"] < b["samples2"] + b["samples3"]),
            ("MSE of the learned dynamics", f"{a['mse']:.3e}", f"{b['mse']:.3e}", TABLE5["mse"], a["mse"] < b["mse"]),
            ("controller solve time (s)", f"{a['solve_time']:.2f}", f"{b['solve_time']:.2f}", None,
             a["solve_time"] < b["solve_time"]),
            ("wall time of the run (s)", f"{a['wall']:.2f}", f"{b['wall']:.2f}", TABLE5["time"], a["wall"] < b["wall"])]
    head = f"{'Table 5':<32}{'proposed ours':>14}{'compar. ours':>14}{'proposed paper':>16}{'compar. paper':>15}  direction"
    lines = [head, "-" * len(head)]
    for name, x, y, p, ok in rows:
        ps = (f"{p[0]:>16}{p[1]:>15}" if p else f"{'-':>16}{'-':>15}")
        lines.append(f"{name:<32}{x:>14}{y:>14}{ps}  {'as paper (proposed < comparative)' if ok else 'NOT as paper'}")
    lines.append(f"(MSE per system: proposed TROV {a['mse2']:.3e} HROV {a['mse3']:.3e}; "
                 f"comparative TROV {b['mse2']:.3e} HROV {b['mse3']:.3e})")
    return "\n".join(lines)


def samples_csv(r, system: int, path) -> str:
    """The sample stream of a run for the offline tools (`lacki`, `ki-cost`): rows
    s(j) = (X(j), U(j)), f~ of the transition j (the measured value, see `learned`)."""
    lr = learned(r, system)
    x, u = state_input(r, system)
    m = len(lr.time)
    np.savetxt(path, np.column_stack([x[:m], u[:m], lr.measured]), delimiter=",", fmt="%.17g")
    return str(path)


#: the environment variable that names the `ki-cost` program (else ki_cost_tool looks in target/)
KI_COST_ENV = "RDMV_KI_COST"
KI_COST_BUILD = "./rdmv build (or: cargo build --release -p rdmv-control --bin ki-cost)"


def ki_cost_tool() -> Path:
    """The program `ki-cost` (crate rdmv-control, src/bin/ki-cost.rs) that times the KI learners
    for Table 5. This package builds no Rust: it runs the program prebuilt by `./rdmv build`
    (`setup`, `run`, `test` build it too) into <target>/release/ki-cost. Looked for as
    $RDMV_KI_COST if set (and only there), else in the release folder of each of
    scenario.target_dirs() ($CARGO_TARGET_DIR, the repository's target, ./target).
    CosimError saying where it looked and how to build it if it is absent."""
    if os.environ.get(KI_COST_ENV):
        p = Path(os.environ[KI_COST_ENV])
        if p.is_file() and os.access(p, os.X_OK):
            return p
        raise CosimError(f"${KI_COST_ENV} = {p} is not an executable file: point it at the ki-cost "
                         f"program, or unset it and build it with {KI_COST_BUILD}")
    tried = [d / "release" / "ki-cost" for d in target_dirs()]
    for p in tried:
        if p.is_file() and os.access(p, os.X_OK):
            return p
    raise CosimError(f"the KI timing program ki-cost is not built (looked for {', '.join(map(str, tried))}): "
                     f"build it with {KI_COST_BUILD}, set ${KI_COST_ENV} to its path, or skip the timing "
                     "with --no-ki-cost")


def ki_cost(r, out_dir, repeats: int = 20, tool=None) -> dict:
    """Time per record + predict of the two learners on this run's sample streams, measured by
    the Rust program `ki-cost` (ki_cost_tool() unless `tool` is given): {(system, "window" |
    "distance"): {"per_call_s", "final_samples", "mean_samples", "mse_next"}}. CosimError if the
    program is absent or fails."""
    tool = Path(tool) if tool is not None else ki_cost_tool()
    res = {}
    for sysn, l_n in ((2, 0.5578), (3, 0.7957)):
        ns = len(SYSTEMS[sysn][0]) + len(SYSTEMS[sysn][1])
        csv = samples_csv(r, sysn, Path(out_dir) / f"samples{sysn}.csv")
        cmd = [str(tool), csv, str(ns), str(int(_ctrl_param(r, f"N_ki{sysn}", 5))),
               str(_ctrl_param(r, "ki.dist_eps", 0.05)), str(int(_ctrl_param(r, "ki.dist_cap", 13))),
               str(l_n), str(repeats)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            raise CosimError(f"{tool} failed ({p.returncode}): {p.stderr.strip()[-300:]}")
        for line in p.stdout.splitlines():
            w = line.split()
            res[(sysn, w[0])] = {w[i]: float(w[i + 1]) for i in range(1, len(w) - 1, 2)}
    return res


def cmd_table5(args) -> int:
    # the timing program is looked for before the two runs: if it is missing, say so at once
    tool = None if args.no_ki_cost else ki_cost_tool()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    runs, res = [], []
    for method in (0, 1):
        r, wall = _run(args, {"ki.method": method})
        r.to_csv(out / f"lmpc_ki_method{method}.csv")
        runs.append(r)
        res.append(npl_summary(r, wall))
    print(f"Table 5: enhanced NPL (ki.method = 0, sliding window eq. 51) vs comparative NPL "
          f"(ki.method = 1, distance-based selection of [18], our reading), LMPC {args.case} seed {args.seed}, "
          f"{args.duration:g} s (the paper's Table 5 is on the stabilization example of [18])")
    print(table5_text(tuple(res)))
    print("(solve times are the four QPs only: the KI prediction is outside them; the wall time is "
          "the whole co-simulation on a shared machine)")
    if tool is not None:
        cost = ki_cost(runs[0], out, tool=tool)
        for sysn in (2, 3):
            w, d = cost[(sysn, "window")], cost[(sysn, "distance")]
            print(f"KI record + predict per call, {'TROV' if sysn == 2 else 'HROV'} stream of this run (ki-cost): "
                  f"window {w['per_call_s'] * 1e6:.3f} us ({w['mean_samples']:.2f} samples avg) vs distance "
                  f"{d['per_call_s'] * 1e6:.3f} us ({d['mean_samples']:.2f} samples avg) -> "
                  f"{'as paper (proposed faster)' if w['per_call_s'] < d['per_call_s'] else 'NOT as paper'}")
    return 0


#: Table 2 of the paper (avg, max): depth m, yaw deg; the yaw max 0.01 < avg 0.05 is the paper's typo
TABLE2 = {"proposed": ("< 0.01", "0.01", "0.05", "0.01"), "[38]": ("0.04", "0.05", "0.07", "0.08")}
#: the single-ROV controller's `variant` values
SINGLE_ROV_VARIANTS = {"lmpc": 0, "mpc": 1}


def run_single_rov(variant: str = "lmpc", case: str = "OcdRan", seed: int = 1, duration: float = 150.0,
                   z_amp: float = 0.5, *, step: float = 0.05, master: str = "gauss-seidel",
                   fmu_dir=None, progress: bool = False):
    """One Table 2 run: rdmv_single_rov + rdmv_single_rov_lmpc coupled by names (master.py)."""
    c = Coupling(str(find_fmu("rdmv_single_rov", fmu_dir)), str(find_fmu("rdmv_single_rov_lmpc", fmu_dir)))
    pp = {"case": case_value(c.plant, case), "seed": int(seed)}
    cp = {"variant": SINGLE_ROV_VARIANTS[variant], "ref.z_amp": float(z_amp)}
    meta = {"label": f"single ROV {variant} {case} seed={seed}", "case": case, "seed": seed, "variant": variant}
    return c.run(duration, step, master=master, plant_params=pp, ctrl_params=cp, progress=progress, meta=meta)


def table2_stats(r) -> dict:
    """Table 2's figures of a run: avg/max |z - z_r| (m) and |psi - psi_r| (deg) over the rows
    t_0 .. t_{n-1} (plant state at t_k, the controller's references of its sample at t_k), as
    rdmv_control::single_rov::run sums them (sequentially)."""
    ez = np.abs(r["rov.z"][:-1] - r["ref.z"][:-1])
    ey = np.abs(r["rov.psi"][:-1] - r["ref.psi"][:-1]) * (180.0 / np.pi)
    n = len(ez)
    return {"depth_avg": float(np.cumsum(ez)[-1] / n), "depth_max": float(ez.max()),
            "yaw_avg_deg": float(np.cumsum(ey)[-1] / n), "yaw_max_deg": float(ey.max()),
            "fallbacks": int(r["fallbacks"][-1])}


def cmd_table2(args) -> int:
    """Table 2 (Section 4.1): the single-ROV FMU pair co-simulated per variant and seed."""
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    seeds = [int(x) for x in str(args.seeds).split(",") if x.strip()]
    print(f"Table 2: single ROV (rdmv_single_rov + rdmv_single_rov_lmpc, {args.master}), depth z_r = "
          f"{args.z_amp:g} sin(0.05 t) m, yaw psi_r = atan(0.25 cos(0.05 t)), case {args.case}, {args.duration:g} s")
    print(f"{'method':<34}{'depth avg':>10}{'depth max':>10}{'yaw avg':>12}{'yaw max':>12}{'fallbacks':>10}")
    print(f"{'':<34}{'(m)':>10}{'(m)':>10}{'(deg)':>12}{'(deg)':>12}")
    trace = None
    for variant, name in (("lmpc", "LMPC (KI) ours"), ("mpc", "nominal MPC (eq. 78) ours")):
        for i, seed in enumerate(seeds):
            r = run_single_rov(variant, args.case, seed, args.duration, args.z_amp, step=args.step,
                               master=args.master, fmu_dir=args.fmu_dir, progress=not args.quiet)
            if i == 0 and variant == "lmpc":
                trace = out / "table2_trace.csv"
                cols = ("rov.z", "ref.z", "rov.psi", "ref.psi", "tau.FX", "tau.FY", "tau.FZ", "tau.TN")
                np.savetxt(trace, np.column_stack([r.time] + [r[c] for c in cols])[:-1], delimiter=",",
                           header="t,z,z_r,psi,psi_r,FX,FY,FZ,TN", comments="", fmt="%.17e")
            st = table2_stats(r)
            print(f"{name + f' seed {seed}':<34}{st['depth_avg']:>10.4f}{st['depth_max']:>10.4f}"
                  f"{st['yaw_avg_deg']:>12.4f}{st['yaw_max_deg']:>12.4f}{st['fallbacks']:>10}")
    for k, v in TABLE2.items():
        print(f"{'paper, ' + k:<34}{v[0]:>10}{v[1]:>10}{v[2]:>12}{v[3]:>12}")
    print("(the paper's yaw max 0.01 < avg 0.05 is a typo of the paper, quoted as printed; the Rust "
          "cross-check: cargo run --release -p rdmv-control --example table2)")
    if trace is not None:
        print("trace:", trace)
        print("plot:", fig_table2(trace, out / "table2.png"))
    return 0


def fig_table2(trace, path) -> str:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    d = np.loadtxt(trace, delimiter=",", skiprows=1, ndmin=2)
    t = d[:, 0]
    fig, ax = plt.subplots(3, 1, figsize=(11, 8), sharex=True)
    ax[0].plot(t, d[:, 2], "k:", label="z_r"); ax[0].plot(t, d[:, 1], label="z")
    ax[0].set_ylabel("depth z (m)"); ax[0].legend(fontsize=8)
    a = ax[1]
    a.plot(t, np.degrees(d[:, 3] - d[:, 4]), lw=0.8, label="psi - psi_r")
    a.plot(t, d[:, 1] - d[:, 2], lw=0.8, label="z - z_r (m)")
    a.set_ylabel("deviation (deg / m)"); a.legend(fontsize=8)
    for j, n in enumerate(("FX", "FY", "FZ", "TN")):
        ax[2].plot(t, d[:, 5 + j], lw=0.8, label=n)
    ax[2].set(xlabel="t (s)", ylabel="input (N, N m)"); ax[2].legend(fontsize=8)
    fig.suptitle("Table 2 scenario: single ROV, LMPC with KI (seed of the first run)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


def add_parsers(sub) -> None:
    """The learning subcommands of the runner on `sub` (cli.build_parser's subparsers)."""

    def base(s, name, fn, help_):
        s.add_argument("--case", choices=CASES, default="OcdRan")
        s.add_argument("--out", default="learning-results")
        add_scenario_options(s)
        s.set_defaults(fn=fn)

    s = sub.add_parser("fig45", help="Figs. 4-5: learned f_hat vs true and measured f, MSE, max error")
    s.add_argument("--from-csv", default=None, help="use a recorded LMPC run instead of running")
    base(s, "fig45", cmd_fig45, "")
    s = sub.add_parser("theorem2", help="Theorem 2 (eq. 70): the estimation-error bound at every step")
    s.add_argument("--from-csv", default=None)
    s.add_argument("--lam", type=float, default=0.0, help="LACKI lambda for L* (true f: no noise)")
    s.add_argument("--lacki-stride", type=int, default=1, help="use every n-th row for L*")
    base(s, "theorem2", cmd_theorem2, "")
    s = sub.add_parser("table5", help="Table 5: enhanced vs comparative NPL on the same run")
    s.add_argument("--no-ki-cost", "--no-cargo", dest="no_ki_cost", action="store_true",
                   help="skip the KI timing by the prebuilt Rust program ki-cost (see `./rdmv build`; "
                   "--no-cargo: the former name)")
    base(s, "table5", cmd_table5, "")
    s = sub.add_parser("table2", help="Table 2: single ROV depth/yaw control (FMUs rdmv_single_rov + rdmv_single_rov_lmpc)")
    s.add_argument("--seeds", default="1,2,3,4,5")
    s.add_argument("--z-amp", type=float, default=0.5, help="depth reference amplitude (m), 0 = hold depth")
    base(s, "table2", cmd_table2, "")

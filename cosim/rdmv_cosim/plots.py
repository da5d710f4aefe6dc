"""PNG plots like the paper's Fig. 6 (trajectories, sinkage, states) and Fig. 7
(deviation ranges and control inputs per disturbance case)."""
from __future__ import annotations

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from . import metrics as _m  # noqa: E402
from .result import Result  # noqa: E402

_STYLES = ["-", "-.", "--", ":"]


def _opt(r: Result, name: str):
    return r[name] if name in r else None


def fig6(results: dict[str, Result], path) -> str:
    """Fig. 6 for each labelled run (e.g. {"LMPC": r1, "MPC": r2}): (a) MRT and
    HROV horizontal trajectories over the reference, (b) the MRT's sinkage,
    (c) the MRT's states and the TROV's frame angle, (d) the HROV's states."""
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    first = next(iter(results.values()))
    t = first.time
    x_r, y_r = _m.reference(t, first.meta.get("amplitude", _m.AMPLITUDE),
                            first.meta.get("omega", _m.OMEGA), first.meta.get("speed", _m.SPEED))
    a = ax[0, 0]
    a.plot(x_r, y_r, "k:", lw=1.2, label="reference")
    for i, (lab, r) in enumerate(results.items()):
        ls = _STYLES[i % len(_STYLES)]
        a.plot(r["mrt.x"], r["mrt.y"], ls, color="C0", label=f"MRT {lab}")
        a.plot(r["hrov.x"], r["hrov.y"], ls, color="C3", lw=0.9, label=f"HROV {lab}")
    a.set(xlabel="x (m)", ylabel="y (m)", title="(a) trajectory of the RDMV")
    a.legend(fontsize=8)
    a = ax[0, 1]
    for i, (lab, r) in enumerate(results.items()):
        a.plot(r.time, r["mrt.sinkage"], _STYLES[i % 4], label=f"sinkage {lab}")
    a.axhline(first.meta.get("sinkage_ref", _m.SINKAGE_REF), color="k", ls=":", label="dz_r")
    a.set(xlabel="t (s)", ylabel="dz (m)", title="(b) MRT body sinkage")
    a.legend(fontsize=8)
    a = ax[1, 0]
    r = first
    for n in ("mrt.u", "mrt.v", "mrt.r", "trov.delta"):
        y = _opt(r, n)
        if y is not None:
            a.plot(r.time, y, lw=0.9, label=n)
    a.set(xlabel="t (s)", title=f"(c) MRT states and frame angle ({next(iter(results))})")
    a.legend(fontsize=8)
    a = ax[1, 1]
    for n in ("hrov.u", "hrov.v", "hrov.w", "hrov.r"):
        y = _opt(r, n)
        if y is not None:
            a.plot(r.time, y, lw=0.9, label=n)
    a.set(xlabel="t (s)", title=f"(d) HROV states ({next(iter(results))})")
    a.legend(fontsize=8, loc="upper left")
    z = _opt(r, "hrov.z")
    if z is not None:  # the height on its own axis: it sits near L1 + h, far from the speeds
        az = a.twinx()
        az.plot(r.time, z, lw=0.9, color="C4", label="hrov.z (right, m)")
        az.set_ylabel("hrov.z (m)")
        az.legend(fontsize=8, loc="upper right")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)


def fig7(by_case: dict[str, Result], path) -> str:
    """Fig. 7 over the disturbance cases (e.g. {"NoOcdRan": r, ...}): ranges of
    (a) the MRT's path deviation e_p1, (b) the synchronization deviation e_p3,
    (c) the TROV's and (d) the HROV's control inputs."""
    fig, ax = plt.subplots(2, 2, figsize=(13, 9))
    cases = list(by_case)
    devs = {c: r.deviations() for c, r in by_case.items()}
    for a, i, lab, title in ((ax[0, 0], 0, "e_p1 (m)", "(a) range of the MRT's path tracking deviation"),
                             (ax[0, 1], 2, "e_p3 (m)", "(b) range of the synchronization deviation")):
        a.boxplot([devs[c][i] for c in cases], positions=np.arange(len(cases)), whis=(0, 100))
        a.set_xticks(np.arange(len(cases)), cases)
        a.set(ylabel=lab, title=title)
    for a, names, title in ((ax[1, 0], ("tau2.FX", "tau2.FY", "tau2.TN"), "(c) TROV control input"),
                            (ax[1, 1], ("tau3.FX", "tau3.FY", "tau3.FZ", "tau3.TN"),
                             "(d) HROV control input")):
        names = [n for n in names if all(n in r for r in by_case.values())]
        width = 0.8 / max(1, len(cases))
        for j, c in enumerate(cases):
            r = by_case[c]
            pos = np.arange(len(names)) + (j - (len(cases) - 1) / 2) * width
            bp = a.boxplot([r[n] for n in names], positions=pos, widths=width * 0.9,
                           whis=(0, 100), patch_artist=True, manage_ticks=False)
            for b in bp["boxes"]:
                b.set_facecolor(f"C{j}")
            a.plot([], [], "s", color=f"C{j}", label=c)
        a.set_xticks(np.arange(len(names)), names)
        a.set(ylabel="N, N.m", title=title)
        a.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return str(path)

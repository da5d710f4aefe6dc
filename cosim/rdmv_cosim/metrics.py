"""The evaluation metrics of Section 4 (Tables 7 and 8, Fig. 7).

Over the whole run (every communication point, the start included):
- e_p1 = sqrt(e_x1^2 + e_y1^2): the MRT's position against the reference of
  eq. 77 at the same time, x_r = V t, y_r = A sin(omega t) (Table 7), with the
  paper's V = 1 m/s (x_r = t) unless a run changes the path speed (the
  controller's reference is x_r = V t too);
- |e_z| = |dz - dz_r|: the MRT's sinkage against dz_r = 0.04 m (Table 8);
- e_p3: the horizontal distance between the HROV and the MRT (Table 8).
Each as its average and its maximum.
"""
from __future__ import annotations

import numpy as np

#: reference sinkage dz_r of eq. 77 (m)
SINKAGE_REF = 0.04
#: path parameters of eq. 77: y_r = A sin(omega t)
AMPLITUDE = 5.0
OMEGA = 0.05
SPEED = 1.0

METRICS = ("path_avg", "path_max", "sinkage_avg", "sinkage_max", "sync_avg", "sync_max")


def reference(t, amplitude=AMPLITUDE, omega=OMEGA, speed=SPEED):
    """Eq. 77: x_r = V t (V = 1: x_r = t), y_r = A sin(omega t)."""
    t = np.asarray(t, dtype=float)
    return speed * t, amplitude * np.sin(omega * t)


def deviations(t, mrt_x, mrt_y, sinkage, hrov_x, hrov_y, *, amplitude=AMPLITUDE,
               omega=OMEGA, speed=SPEED, sinkage_ref=SINKAGE_REF):
    """The three deviation signals (e_p1, |e_z|, e_p3) at every time of `t`."""
    x_r, y_r = reference(t, amplitude, omega, speed)
    e_p1 = np.hypot(np.asarray(mrt_x) - x_r, np.asarray(mrt_y) - y_r)
    e_z = np.abs(np.asarray(sinkage) - sinkage_ref)
    e_p3 = np.hypot(np.asarray(hrov_x) - np.asarray(mrt_x), np.asarray(hrov_y) - np.asarray(mrt_y))
    return e_p1, e_z, e_p3


def summarize(e_p1, e_z, e_p3) -> dict:
    """Average and maximum of each deviation signal."""
    out = {}
    for key, e in (("path", e_p1), ("sinkage", e_z), ("sync", e_p3)):
        e = np.asarray(e, dtype=float)
        if e.size == 0 or not np.all(np.isfinite(e)):
            out[key + "_avg"] = out[key + "_max"] = float("nan")
        else:
            out[key + "_avg"] = float(np.mean(e))
            out[key + "_max"] = float(np.max(e))
    return out


def metrics(t, mrt_x, mrt_y, sinkage, hrov_x, hrov_y, **kw) -> dict:
    """Section 4's six figures: path_avg/max, sinkage_avg/max, sync_avg/max (m)."""
    return summarize(*deviations(t, mrt_x, mrt_y, sinkage, hrov_x, hrov_y, **kw))

"""Section 4's metrics on synthetic arrays against hand-computed values."""
import math
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]
try:
    import rdmv_cosim  # noqa: F401
except ImportError:
    sys.path.insert(0, str(ROOT / "cosim"))

from rdmv_cosim.metrics import deviations, metrics, reference  # noqa: E402


def test_reference_is_eq77():
    x, y = reference([0.0, 10.0, 31.4159], amplitude=5, omega=0.05)
    assert list(x) == [0.0, 10.0, 31.4159]
    assert y[0] == 0.0
    assert y[1] == pytest.approx(5 * math.sin(0.5))
    assert y[2] == pytest.approx(5.0, abs=1e-8)  # the first extreme at t = pi/(2 omega)


def test_reference_speed():
    x, y = reference([0.0, 2.0], amplitude=5, omega=0.05, speed=1.5)
    assert list(x) == [0.0, 3.0] and y[1] == pytest.approx(5 * math.sin(0.1))
    x1, _ = reference([2.0])
    assert x1[0] == 2.0  # the paper's V = 1: x_r = t


def test_perfect_tracking_gives_zero():
    t = np.linspace(0, 150, 3001)
    x, y = reference(t)
    m = metrics(t, x, y, np.full_like(t, 0.04), x, y)
    assert all(v == 0.0 for v in m.values())


def test_hand_computed_values():
    t = np.array([0.0, 1.0, 2.0, 3.0])
    x_r, y_r = reference(t, amplitude=2.0, omega=0.5)
    # MRT offsets (3,4) -> 5 at t=1 only; (0,1) at t=2
    mrt_x = x_r + np.array([0.0, 3.0, 0.0, 0.0])
    mrt_y = y_r + np.array([0.0, 4.0, 1.0, 0.0])
    sink = np.array([0.04, 0.05, 0.01, 0.04])
    hrov_x = mrt_x + np.array([0.0, 0.0, 0.6, 0.0])
    hrov_y = mrt_y + np.array([0.0, 0.0, 0.8, 0.2])
    m = metrics(t, mrt_x, mrt_y, sink, hrov_x, hrov_y, amplitude=2.0, omega=0.5)
    assert m["path_avg"] == pytest.approx((0 + 5 + 1 + 0) / 4)
    assert m["path_max"] == pytest.approx(5.0)
    assert m["sinkage_avg"] == pytest.approx((0 + 0.01 + 0.03 + 0) / 4)
    assert m["sinkage_max"] == pytest.approx(0.03)
    assert m["sync_avg"] == pytest.approx((0 + 0 + 1.0 + 0.2) / 4)
    assert m["sync_max"] == pytest.approx(1.0)


def test_reference_at_the_same_time_not_nearest_point():
    # an MRT exactly on the path but 1 s late has a non-zero e_p1 (reference at the same time)
    t = np.linspace(0, 10, 11)
    x, y = reference(t - 1.0)
    e_p1, _, _ = deviations(t, x, y, np.full_like(t, 0.04), x, y)
    assert np.all(e_p1 > 0.99)


def test_sinkage_is_absolute():
    t = np.array([0.0, 1.0])
    x, y = reference(t)
    m = metrics(t, x, y, np.array([0.03, 0.05]), x, y)
    assert m["sinkage_avg"] == pytest.approx(0.01) and m["sinkage_max"] == pytest.approx(0.01)


def test_nan_poisons_the_figures():
    t = np.array([0.0, 1.0])
    x, y = reference(t)
    m = metrics(t, np.array([0.0, np.nan]), y, np.full(2, 0.04), x, y)
    assert math.isnan(m["path_avg"]) and math.isnan(m["sync_max"])
    assert m["sinkage_avg"] == 0.0

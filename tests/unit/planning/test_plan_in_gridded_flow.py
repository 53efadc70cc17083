"""plan() in a GriddedFlow: the solver samples it at its own records (knots), exactly.

A current uniform in space whose records, every 0.1 in time, are V(t_k) = (a cos ω t_k,
b sin ω t_k) is, as a GriddedFlow, linear in time between records. Sampling it at the records and
interpolating linearly in time (the solver's "knots" mode) must therefore give the same flow as
evaluating it afresh at every step's mid-time, and the same arrival time to round-off; and the
arrival time solves |g − s − D(T)| = F (T − t0) with D the exact integral of the piecewise-linear
current (trapezoids between records).
"""

import numpy as np
import pytest
import xarray as xr
from scipy.optimize import brentq

import oceanreach as orc

A, B, OMEGA, F, T0 = 0.4, 0.3, 3.0, 1.0, 0.3
START, GOAL = (0.25, 0.3), (0.8, 0.75)
TIMES = np.round(np.arange(0.0, 3.01, 0.1), 12)
X = np.linspace(-0.5, 1.5, 5)
Y = np.linspace(-0.5, 1.5, 6)
GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(101, 101))


def records():
    u = A * np.cos(OMEGA * TIMES)
    v = B * np.sin(OMEGA * TIMES)
    shape = (TIMES.size, Y.size, X.size)
    return xr.Dataset(
        {"u": (("time", "y", "x"), np.broadcast_to(u[:, None, None], shape).copy()),
         "v": (("time", "y", "x"), np.broadcast_to(v[:, None, None], shape).copy())},
        coords={"time": TIMES, "x": X, "y": Y})


def drift(t):
    """∫_{t0}^{t} V for the piecewise-linear records (exact)."""
    u = A * np.cos(OMEGA * TIMES)
    v = B * np.sin(OMEGA * TIMES)
    ts = np.concatenate([[T0], TIMES[(TIMES > T0) & (TIMES < t)], [t]])
    return np.array([np.trapezoid(np.interp(ts, TIMES, u), ts), np.trapezoid(np.interp(ts, TIMES, v), ts)])


def exact_arrival():
    d = np.subtract(GOAL, START)
    return brentq(lambda T: np.hypot(*(d - drift(T))) - F * (T - T0), T0, 2.9, xtol=1e-14)


@pytest.fixture(scope="module")
def both():
    gridded = orc.flows.GriddedFlow(records())

    class Fresh(orc.flows.Flow):
        """The same current and speed bound (so the same time steps), but no knots: the
        solver samples it at every step's mid-time."""

        def velocity(self, x, y, t):
            return gridded.velocity(x, y, t)

        def max_speed(self, t0, t1):
            return gridded.max_speed(t0, t1)

    fresh = Fresh()
    kw = dict(start=START, goal=GOAL, speed=F, t0=T0, t_max=2.9)
    return orc.plan(gridded, GRID, **kw), orc.plan(fresh, GRID, **kw)


def test_knots_are_exact_for_a_flow_linear_between_records(both):
    knots, every_step = both
    res = knots.info["reach"]
    # the records bracketing the solve, not one sample per step
    used = TIMES[(TIMES >= T0 - 0.1) & (TIMES <= res.t_end + 0.1)]
    fresh = res.stats["flow_samples"] - res.stats["flow_resamples"]  # (again: band outgrew a box)
    assert fresh <= used.size < every_step.info["reach"].stats["flow_samples"]
    assert knots.arrival_time == pytest.approx(every_step.arrival_time, abs=1e-12)


def test_arrival_time_in_the_gridded_current(both):
    knots, _ = both
    # Measured 3.6e-4, as for the analytic current of test_exact_unsteady_uniform (same grid,
    # preset and nearly the same flow); tolerance 1.5×.
    assert abs(knots.arrival_time - exact_arrival()) <= 1.5 * 3.6e-4


def test_land_nan_in_the_file_is_fine_but_nan_in_the_water_is_named():
    ds = records()
    land_x = X > 1.0  # the file's land: its last column, outside the planning domain
    ds["u"] = ds["u"].where(~land_x[None, None, :])
    ds["v"] = ds["v"].where(~land_x[None, None, :])
    route = orc.plan(orc.flows.GriddedFlow(ds), GRID, start=START, goal=GOAL, speed=F, t0=T0)
    assert np.isfinite(route.arrival_time)
    # a hole of missing values inside the planning domain
    bad = records()
    bad["u"][:, 2, 2] = np.nan  # (x, y) = (0.5, 0.3); its neighbours keep the point finite ...
    bad["u"][:, 2, 1:4] = np.nan
    bad["u"][:, 1:4, 2] = np.nan
    bad["u"][:, 1, 1:4] = np.nan
    bad["u"][:, 3, 1:4] = np.nan  # ... until the whole 3 × 3 block around it is missing
    with pytest.raises(orc.FlowError, match=r"flow component u is nan at \(x, y\) = "):
        orc.plan(orc.flows.GriddedFlow(bad), GRID, start=START, goal=GOAL, speed=F, t0=T0)


def test_a_hole_appearing_later_near_the_front_is_named():
    """Missing values that appear only in later records are named by the sample that first
    meets them (a sample of the faces near the band, not the solve's first, whole-grid one):
    variable, a place where the current is indeed missing, and the record's time."""
    import re

    ds = records()
    late = TIMES >= 0.6 - 1e-9  # from t = 0.6 on, the nodes x = 0, 0.5 and y = -0.1, 0.3 missing
    ds["u"][late, 1:3, 1:3] = np.nan
    flow = orc.flows.GriddedFlow(ds)
    with pytest.raises(orc.FlowError) as info:
        orc.plan(flow, GRID, start=START, goal=GOAL, speed=F, t0=T0)
    m = re.match(r"flow component u is nan at \(x, y\) = \(([-\d.e]+), ([-\d.e]+)\), t = 0\.6,",
                 str(info.value))
    assert m, str(info.value)
    x, y = float(m.group(1)), float(m.group(2))
    assert np.isnan(flow.velocity(x, y, 0.6)[0]) and np.isfinite(flow.velocity(x, y, 0.5)[0])

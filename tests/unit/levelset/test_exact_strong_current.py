"""A uniform current stronger than the vehicle, V = (U, 0), U > F: the downstream cone.

Exact solution. The set reachable at τ is the disc |x − s − V τ| ≤ F τ, so the set reachable by
t_max is the union of these discs for 0 ≤ τ ≤ t_max: a cone of apex s, axis +x and half-angle
asin(F/U), cut off by the disc at t_max. With d = x − s the first arrival is the smallest
positive root of

    (U² − F²) τ² − 2 U d_x τ + |d|² = 0   ⇒   τ = (U d_x − sqrt(U² d_x² − (U² − F²)|d|²)) / (U² − F²),

real iff x is inside the cone (d_x > 0 and |d_y| / |d| ≤ F/U). The distance from x to the set
reachable by t_max is max(0, min over 0 ≤ τ ≤ t_max of |d − V τ| − F τ); the function of τ is
convex (a norm minus a linear term), so a ternary search finds the minimum to round-off.
"""

import numpy as np
import pytest

import oceanreach as orc

U, F = 1.5, 1.0
HALF_ANGLE = np.arcsin(F / U)  # 41.8°
START = (0.3, 0.5)
T_MAX = 0.5
SHAPE = (75, 50)  # [0, 1.5] × [0, 1], h = 0.02


def exact_T(dx, dy):
    qa = U * U - F * F
    disc = (U * dx) ** 2 - qa * (dx * dx + dy * dy)
    inside = (disc >= 0.0) & (dx > 0.0)
    root = (U * dx - np.sqrt(np.where(inside, disc, 0.0))) / qa
    return np.where(inside, root, np.inf)


def distance_to_reachable_set(dx, dy, t_max):
    def g(tau):
        return np.hypot(dx - U * tau, dy) - F * tau

    lo = np.zeros_like(dx)
    hi = np.full_like(dx, t_max)
    for _ in range(200):
        m1 = lo + (hi - lo) / 3.0
        m2 = hi - (hi - lo) / 3.0
        left = g(m1) < g(m2)
        hi = np.where(left, m2, hi)
        lo = np.where(left, lo, m1)
    return np.maximum(g(0.5 * (lo + hi)), 0.0)


# Measured (merged normal steps, CFL 0.8, default preset, h = 0.02, t_max = 0.5):
#   largest distance from a reached cell centre to the exact reachable set: 0.0 (no reached cell
#   lies outside it); tolerance one tenth of a cell, the smallest position error that means
#   anything at this resolution (a 2× margin on 0 would be 0).
#   max |T − T_exact| over cells > 5 cells from the start and > 2 cells inside the cone's edges:
#   4.10e-3; tolerance 1.5×. (At the edges ∇T is singular, T − t ~ sqrt(distance).)
MEASURED = {"outside_cells": 0.0, "field": 4.10e-3}
OUTSIDE_TOL_CELLS = 0.1


@pytest.fixture(scope="module")
def solved():
    grid = orc.Grid(x=(0, 1.5), y=(0, 1), shape=SHAPE)
    res = orc.reach(orc.flows.Uniform(u=U), grid, start=START, speed=F, t_max=T_MAX)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    dx, dy = X - START[0], Y - START[1]
    return grid, res, dx, dy, exact_T(dx, dy), distance_to_reachable_set(dx, dy, T_MAX)


def test_solve_runs_to_t_max(solved):
    _, res, *_ = solved
    assert res.stats["stop"] == "t_max"
    assert res.t_end == pytest.approx(T_MAX, abs=1e-12)


def test_cells_outside_the_cone_are_never_reached(solved):
    grid, res, dx, _dy, _Te, D = solved
    h = grid.dx
    reached = np.isfinite(res.arrival)
    worst = D[reached].max() / h
    print(f"strong current: farthest reached cell from the exact set: {worst:.3f} cells")
    # the statement of the problem: upstream / outside the cone by more than two cells: NaN
    assert not reached[D > 2 * h].any()
    assert not reached[dx < -2 * h].any()
    assert (D > 2 * h).sum() > 1000  # 1406 of the 3750 cells are out of reach: the check bites
    # and the measured sharpness of the cone
    assert worst <= OUTSIDE_TOL_CELLS


def test_cells_inside_the_cone_have_the_smallest_positive_root(solved):
    grid, res, dx, dy, Te, _D = solved
    h = grid.dx
    reached = np.isfinite(res.arrival)
    # distance inside the cone from its edge lines (positive inside)
    edge = dx * np.sin(HALF_ANGLE) - np.abs(dy) * np.cos(HALF_ANGLE)
    deep = (edge > 2 * h) & (np.hypot(dx, dy) > 5 * h) & (Te <= T_MAX)
    # every deep cell reached before t_max by more than twice the time error is reached
    assert reached[deep & (Te <= T_MAX - 2 * MEASURED["field"])].all()
    err = np.abs(res.arrival - Te)[deep & reached]
    print(f"strong current: {err.size} deep cells, max error {err.max():.3e}, mean {err.mean():.3e}")
    assert err.size > 200
    assert err.max() <= 1.5 * MEASURED["field"]


def test_upstream_goal_is_unreachable_and_says_so():
    grid = orc.Grid(x=(0, 1.5), y=(0, 1), shape=SHAPE)
    with pytest.raises(orc.UnreachableGoal) as info:
        orc.plan(orc.flows.Uniform(u=U), grid, start=START, goal=(0.1, 0.5), speed=F, t_max=T_MAX)
    exc = info.value
    assert isinstance(exc, orc.PlanningError)
    msg = str(exc)
    assert "(0.1, 0.5)" in msg
    assert "t_max = 0.5" in msg
    # the forward solve as far as it went comes with the error
    assert isinstance(exc.result, orc.ReachResult)
    assert exc.result.t_end == pytest.approx(T_MAX, abs=1e-12)
    j, i = grid.cell_of(0.1, 0.5)
    assert np.isnan(exc.result.arrival[j, i])

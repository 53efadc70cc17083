"""reach() in a steady uniform current |V| < F against the exact arrival-time field.

Exact solution. With V = (a, b) constant, a heading ĥ held from the start s gives
x(τ) = s + V τ + F τ ĥ, so the set reachable at τ is the disc |x − s − V τ| ≤ F τ and the first
arrival time at x is the least τ > 0 with |d − V τ| = F τ, d = x − s. Squaring,

    (F² − |V|²) τ² + 2 (d·V) τ − |d|² = 0   ⇒   τ = (−d·V + sqrt((d·V)² + (F² − |V|²)|d|²)) / (F² − |V|²),

the only positive root when |V| < F (the product of the roots is −|d|²/(F² − |V|²) < 0).
"""

import numpy as np
import pytest

import oceanreach as orc

F = 1.0
A, B = 0.3, 0.2  # |V| = 0.36 < F
START = (0.25, 0.3)
GOAL = (0.8, 0.75)
N = 101  # h = 1/101 ≈ 0.0099


def exact_T(dx, dy, a=A, b=B, speed=F):
    """Least positive root of (F² − |V|²) τ² + 2 (d·V) τ − |d|² = 0 (module docstring)."""
    qa = speed * speed - a * a - b * b
    qb = dx * a + dy * b
    qc = dx * dx + dy * dy
    return (-qb + np.sqrt(qb * qb + qa * qc)) / qa


T_GOAL = float(exact_T(GOAL[0] - START[0], GOAL[1] - START[1]))  # 0.523211...

# Measured (merged normal steps, CFL 0.8, N = 101) per preset:
#   field: max |T − T_exact| over reached cells more than 5 cells from the start,
#   goal:  |T_goal − T_exact(goal)|.
# Tolerances are 1.5× these (measured at the commit that starts the front from characteristics; orders in
# tests/convergence/test_order.py). For "default" and "accurate" the field maximum sits
# within 2 cells of the domain boundary, whose faces carry no current (the interior maximum is
# 1.7e-3 and 9.7e-4).
MEASURED = {
    "fast": {"field": 1.41e-2, "goal": 5.76e-3},
    "default": {"field": 2.53e-3, "goal": 2.40e-4},
    "accurate": {"field": 1.78e-3, "goal": 6.30e-5},
}


@pytest.fixture(scope="module", params=sorted(MEASURED))
def solved(request):
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(N, N))
    res = orc.reach(orc.flows.Uniform(u=A, v=B), grid, start=START, goals=[GOAL], speed=F,
                    settings=orc.Settings.preset(request.param))
    X, Y = np.meshgrid(grid.xc, grid.yc)
    return request.param, grid, res, X, Y, exact_T(X - START[0], Y - START[1])


def test_goal_arrival_time_matches_quadratic_root(solved):
    preset, _grid, res, *_ = solved
    err = abs(res.goal_times[0] - T_GOAL)
    print(f"[{preset}] goal arrival error {err:.3e} (T_exact = {T_GOAL:.6f})")
    assert err <= 1.5 * MEASURED[preset]["goal"]


def test_arrival_field_matches_quadratic_root_away_from_start(solved):
    preset, grid, res, X, Y, Te = solved
    h = grid.dx
    far = np.hypot(X - START[0], Y - START[1]) > 5 * h
    reached = np.isfinite(res.arrival)
    err = np.abs(res.arrival - Te)[reached & far]
    print(f"[{preset}] field: {err.size} cells, max error {err.max():.3e}, mean {err.mean():.3e}")
    assert err.size > 0.5 * N * N  # the front covered a large part of the domain (≈ 8000 cells)
    assert err.max() <= 1.5 * MEASURED[preset]["field"]


def test_reached_set_is_the_exact_sublevel_set(solved):
    """Every cell with T_exact clearly before the goal time is reached; none clearly after the
    end of the solve is. "Clearly": by twice the measured field error of the preset."""
    preset, _grid, res, _X, _Y, Te = solved
    margin = 2.0 * MEASURED[preset]["field"]
    reached = np.isfinite(res.arrival)
    assert reached[Te <= T_GOAL - margin].all()
    assert not reached[Te >= res.t_end + margin].any()
    # the solve stopped soon after the goal was reached, not at the default t_max
    assert res.stats["stop"] == "goals reached"
    assert res.t_end < T_GOAL + 0.1


def test_start_disc_is_exact_small_time_set(solved):
    """The start front (characteristics from the start) is the circle of radius F τ centred on
    the drifted start s + V τ in a uniform current, and its arrival times are the exact ones."""
    _preset, grid, res, X, Y, Te = solved
    d = res.disc
    # the rays' end points lie on the circle: RK4 of a constant field is exact to round-off
    assert d.radius == pytest.approx(F * d.tau, rel=1e-12)
    # its size: the larger of 3 cells and 5 % of the domain's side (Settings defaults)
    assert d.radius == pytest.approx(max(3.0 * grid.dx, 0.05 * 1.0), rel=1e-12)
    assert d.centre == pytest.approx((START[0] + A * d.tau, START[1] + B * d.tau), abs=1e-13)
    inside = np.hypot(X - d.centre[0], Y - d.centre[1]) <= d.radius
    assert inside.sum() >= 20
    # inside, times come from a cubic in time through the ray fronts (24 steps over τ) and the
    # curvature-corrected distance to the front polygon: measured 6.7e-8 of τ = 0.05
    np.testing.assert_allclose(res.arrival[inside], Te[inside], rtol=0, atol=1e-7)


# Measured: largest distance of a front point from the exact circle at t = 0.2 and 0.4 (fast
# 7.1e-3, default 1.59e-3, accurate 9.4e-4, in length units, h = 0.0099); tolerance 1.5×.
MEASURED_FRONT = {"fast": 7.1e-3, "default": 1.59e-3, "accurate": 9.4e-4}


def test_fronts_are_the_drifted_circles(solved):
    """The front at t is the circle of radius F t about s + V t (contours of the arrival field)."""
    preset, _grid, res, *_ = solved
    for t, lines in zip((0.2, 0.4), res.fronts([0.2, 0.4]), strict=True):
        pts = np.concatenate(lines)
        assert pts.shape[0] > 50
        r = np.hypot(pts[:, 0] - START[0] - A * t, pts[:, 1] - START[1] - B * t)
        assert np.abs(r - F * t).max() <= 1.5 * MEASURED_FRONT[preset]

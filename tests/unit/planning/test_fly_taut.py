"""Flying a polyline at the vehicle's speed, and pulling a route taut.

Exact solutions:

* a straight stretch d in a uniform current U takes |d| / s(d̂), s(d̂) = d̂·U + √(F² − |U|² +
  (d̂·U)²), at the heading (s d̂ − U) / F (support/exact_walls.py);
* in the steady shear V = (α y, 0) a stretch from (x0, y0) to (x1, y1) at constant heading has
  ground velocity (F cos θ + α y, F sin θ): along the straight stretch y(τ) runs linearly, so its
  mean current is the current at the middle point exactly (Simpson's rule of ``fly`` is exact
  for a current linear in space and steady);
* in a current uniform in space, V(t) = A (cos ωt, ½ sin ωt), a vehicle at a constant heading
  from a reaches b = a + F ĥ T + ∫₀ᵀ V dt: the straight stretch a → b takes T exactly, and the
  error of Simpson's rule for ∫V is O(T⁵);
* among polygons in a uniform current the fastest route is the shortest path through their
  vertices in the norm |d| / s(d̂) (support/exact_walls.py).
"""

import itertools

import numpy as np
import pytest
import shapely

import oceanreach as orc
from oceanreach.corners import convex_corners
from oceanreach.errors import BacktrackFailure
from oceanreach.planning.fly import fly, implied_speed_ratio
from oceanreach.planning.taut import pulled_taut
from support.exact_walls import ground_speed, leg_time, shortest_time


def test_a_polyline_in_a_uniform_current_takes_the_sum_of_its_legs():
    F, U = 0.5, (0.2, -0.1)
    xy = np.array([[0.0, 0.0], [0.3, 0.1], [0.5, 0.6], [0.1, 0.9], [-0.2, 0.4]])
    t, heading = orc.planning.fly.fly(xy, 2.0, F, orc.flows.Uniform(u=U[0], v=U[1]))
    legs = [leg_time(a, b, F, U) for a, b in itertools.pairwise(xy)]
    np.testing.assert_allclose(np.diff(t), legs, rtol=1e-14)
    assert t[0] == 2.0
    # the heading at the first point is the first stretch's: F ĥ + U along the stretch
    d = (xy[1] - xy[0]) / np.hypot(*(xy[1] - xy[0]))
    g = F * np.array([np.cos(heading[0]), np.sin(heading[0])]) + U
    np.testing.assert_allclose(g / np.hypot(*g), d, atol=1e-14)
    np.testing.assert_allclose(np.hypot(*g), ground_speed(d, F, U), rtol=1e-14)
    # and the times imply exactly the vehicle's speed through the water
    assert implied_speed_ratio(t, xy, orc.flows.Uniform(u=U[0], v=U[1]), F, 0.05) == \
        pytest.approx(1.0, abs=1e-12)


class Shear:
    """V = (α y, 0), steady."""

    def __init__(self, alpha):
        self.alpha = alpha

    def velocity_at(self, x, y, t):
        return self.alpha * y, 0.0


def test_a_stretch_in_a_linear_shear_is_timed_exactly():
    # constant heading θ from (0, 0): x(τ) = (F cos θ) τ + α F sin θ τ² / 2, y(τ) = F sin θ τ
    F, alpha, theta, tau = 1.0, 0.4, 0.7, 0.9
    x1 = F * np.cos(theta) * tau + alpha * F * np.sin(theta) * tau ** 2 / 2
    y1 = F * np.sin(theta) * tau
    t, _ = orc.planning.fly.fly(np.array([[0.0, 0.0], [x1, y1]]), 0.0, F, Shear(alpha))
    assert t[1] == pytest.approx(tau, rel=1e-13)


class Turning:
    """V(t) = A (cos ωt, ½ sin ωt), uniform in space."""

    A, omega = 0.3, 2.0

    def velocity_at(self, x, y, t):
        return self.A * np.cos(self.omega * t), 0.5 * self.A * np.sin(self.omega * t)

    def integral(self, t0, t1):
        w = self.omega
        return (self.A / w * (np.sin(w * t1) - np.sin(w * t0)),
                -0.5 * self.A / w * (np.cos(w * t1) - np.cos(w * t0)))


def test_a_stretch_in_a_turning_current_is_timed_to_fourth_order():
    # (a heading along which the error's leading term, ∝ ĥ·d⁴V/dt⁴, does not vanish nearby)
    F, theta, t0 = 0.5, 1.0, 0.4
    flow = Turning()
    durations = np.array([0.4, 0.2, 0.1, 0.05])
    errors = []
    for T in durations:
        wx, wy = flow.integral(t0, t0 + T)
        b = np.array([F * np.cos(theta) * T + wx, F * np.sin(theta) * T + wy])
        t, _ = orc.planning.fly.fly(np.array([[0.0, 0.0], b]), t0, F, flow)
        errors.append(abs(t[1] - t0 - T))
    order = np.polyfit(np.log(durations), np.log(errors), 1)[0]
    assert 4.9 < order < 5.1  # the time of one stretch, O(T⁵): fourth order along a route


def test_a_stretch_against_a_current_stronger_than_the_vehicle_cannot_be_flown():
    with pytest.raises(BacktrackFailure, match=r"cannot be flown at speed 0\.2"):
        orc.planning.fly.fly(np.array([[1.0, 0.0], [0.0, 0.0]]), 0.0, 0.2,
                             orc.flows.Uniform(u=0.5, v=0.0))


LAND = shapely.union_all([shapely.box(0.6, 0.3, 0.9, 0.7), shapely.box(1.2, 0.35, 1.4, 0.8)])
START, GOAL = (0.2, 0.52), (1.8, 0.3)


@pytest.fixture(scope="module")
def grid():
    return orc.Grid(x=(0, 2), y=(0, 1), shape=(100, 50)).with_land(LAND)


@pytest.mark.parametrize("F, U", [(1.0, (0.0, 0.0)), (0.3, (0.12, -0.05))])
def test_a_wobbly_route_pulled_taut_is_the_exact_shortest_path(grid, F, U):
    """A polyline along the exact path, its points pushed off it by up to a third of a cell
    (staying in the water), becomes the exact path again."""
    flow = orc.flows.Uniform(u=U[0], v=U[1])
    exact, path = shortest_time(START, GOAL, LAND, F, U)
    rng = np.random.default_rng(3)
    pts = [np.array(path[0])]
    for a, b in itertools.pairwise(path):
        m = int(np.ceil(np.hypot(*(b - a)) / (0.5 * grid.dx)))
        for k in range(1, m + 1):
            p = a + (b - a) * k / m
            if k < m:  # the corners stay where they are; the points between them wobble
                for _ in range(20):
                    q = p + rng.uniform(-1, 1, 2) * grid.dx / 3
                    if grid.coast.clear(pts[-1], q)[0]:
                        p = q
                        break
            pts.append(p)
    xy = np.array(pts)
    t, _ = orc.planning.fly.fly(xy, 0.0, F, flow)
    assert t[-1] > exact + 0.05 * grid.dx / F  # the wobble costs time
    taut = pulled_taut(xy, t, flow, F, grid.coast, 0.5 * grid.dx, convex_corners(grid))
    t2, _ = orc.planning.fly.fly(taut, 0.0, F, flow)
    assert t2[-1] == pytest.approx(exact, rel=1e-9)
    assert grid.coast.clear(taut[:-1], taut[1:]).all()


def test_pulling_never_crosses_land_thinner_than_a_cell():
    """A straight stretch across a sliver would be faster; it is not taken."""
    sliver = shapely.box(0.99, 0.2, 0.993, 1.0)
    g = orc.Grid(x=(0, 2), y=(0, 1), shape=(100, 50)).with_land(sliver)
    flow = orc.flows.Uniform()
    xy = np.array([[0.5, 0.6], [0.99, 0.185], [1.5, 0.6]])
    xy = np.concatenate([np.linspace(xy[0], xy[1], 30)[:-1], np.linspace(xy[1], xy[2], 30)])
    t, _ = orc.planning.fly.fly(xy, 0.0, 1.0, flow)
    taut = pulled_taut(xy, t, flow, 1.0, g.coast, 0.5 * g.dx, convex_corners(g))
    assert g.coast.clear(taut[:-1], taut[1:]).all()
    assert not shapely.relate_pattern(shapely.LineString(taut), sliver, "T********")
    # it bends round the sliver's tip, the short way round. The exact route bends at both of
    # the tip's corners, 0.15 cells apart; the corners kept are at least 1.5 cells apart
    # (corners.py), so the pulled route bends once, beside them: measured 0.27 cells late
    exact = np.hypot(0.49, 0.4) + 0.003 + np.hypot(0.507, 0.4)
    t2, _ = orc.planning.fly.fly(taut, 0.0, 1.0, flow)
    assert exact - 1e-12 <= t2[-1] < t[-1]
    print(f"sliver tip: pulled route {(t2[-1] - exact) / g.dx:.3f} cells late, "
          f"the original {(t[-1] - exact) / g.dx:.3f}")
    assert (t2[-1] - exact) / g.dx <= 1.5 * 0.27


def test_a_point_repeated_is_one_point_and_keeps_the_time_spent():
    """A descent onto the centre the route stood on repeats a point: the flown polyline has it
    once (two coinciding points cannot be flown), and the stretches keep the total duration."""
    import sys

    bt = sys.modules["oceanreach.planning.backtrack"]
    xy = np.array([[0, 0], [0, 0], [1, 0], [1, 0], [2, 0], [3, 0], [3, 0]], dtype=float)
    durations = np.ones(6)
    out, merged, _ = bt._thinned(xy, durations, 0.05, lambda a, b: False)
    np.testing.assert_array_equal(out, [[0, 0], [1, 0], [2, 0], [3, 0]])
    assert merged.sum() == durations.sum()
    assert np.all(np.hypot(*np.diff(out, axis=0).T) > 0)


def test_a_polyline_kept_on_slower_times_needs_the_exact_speeds():
    """On given times the speed through the water of each straight stretch in a uniform current
    is |d / Δt − U|, and the route then implies exactly its own schedule (ratio 1)."""
    from oceanreach.planning.fly import kept_on_time

    U = np.array([0.1, 0.05])
    flow = orc.flows.Uniform(u=U[0], v=U[1])
    xy = np.array([[0.0, 0.0], [0.3, 0.1], [0.5, 0.45], [0.9, 0.5]])
    t_full, _ = fly(xy, 0.0, 1.0, flow)
    t = 1.5 * t_full  # slower than it could
    heading, speeds = kept_on_time(xy, t, flow)
    w = np.diff(xy, axis=0) / np.diff(t)[:, None] - U
    np.testing.assert_allclose(speeds[:-1], np.hypot(*w.T), rtol=1e-12)
    np.testing.assert_allclose(np.cos(heading[0]), w[0, 0] / np.hypot(*w[0]), rtol=1e-12)
    assert (speeds < 1.0).all()
    ratio = implied_speed_ratio(t, xy, flow, lambda s: np.interp(s, t[:-1], speeds[:-1]),
                                0.0)
    assert ratio == pytest.approx(1.0, abs=1e-9)

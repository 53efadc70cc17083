"""plan() in a steady uniform current |V| < F: the optimal route is a straight line.

Exact solution. In a uniform current the vehicle's ground velocity V + F ĥ is constant when ĥ
is, and the first arrival T* at g is the least τ > 0 with |g − s − V τ| = F τ (the quadratic
of tests/unit/levelset/test_exact_uniform_current.py). The optimal heading is constant,
ĥ* = (g − s − V T*) / (F T*), and the route is the straight segment x(t) = s + (V + F ĥ*)(t − t0).
"""

import numpy as np
import pytest

import oceanreach as orc

F = 1.0
V = np.array([0.3, 0.2])
START = np.array([0.25, 0.3])
GOAL = np.array([0.8, 0.75])
N = 101  # h ≈ 0.0099


def exact_T(d, v=V, speed=F):
    qa = speed * speed - v @ v
    qb = d @ v
    return (-qb + np.sqrt(qb * qb + qa * (d @ d))) / qa


T_STAR = exact_T(GOAL - START)
H_STAR = (GOAL - START - V * T_STAR) / (F * T_STAR)  # unit vector
THETA_STAR = np.arctan2(H_STAR[1], H_STAR[0])
GROUND = V + F * H_STAR

# Measured (CFL 0.8, N = 101), per preset:
#   heading: max |heading − θ*| over the route points but the first and last 5 (rad);
#   offset:  max distance of the route points from the segment s–g (cells);
#   track:   max |x_route(t) − x_exact(t)| (cells: the route is flown at F, so its timetable
#            is the exact one along its own polyline);
#   miss:    open-loop miss distance of the heading schedule (length units);
#   late:    the route's (flown) arrival time minus T* (a flown route cannot be earlier).
# Tolerances 1.5× these (measured at the commit that flies the routes).
MEASURED = {
    "fast": {"heading": 1.48e-2, "offset": 0.104, "track": 0.104, "miss": 2.89e-5, "late": 4.99e-6},
    "default": {"heading": 2.85e-3, "offset": 0.006, "track": 0.006, "miss": 4.31e-6, "late": 4.12e-8},
    "accurate": {"heading": 1.47e-3, "offset": 0.008, "track": 0.008, "miss": 3.02e-6, "late": 6.35e-8},
}


@pytest.fixture(scope="module", params=sorted(MEASURED))
def route(request):
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(N, N))
    r = orc.plan(orc.flows.Uniform(u=V[0], v=V[1]), grid, start=tuple(START), goal=tuple(GOAL),
                 speed=F, settings=request.param)
    return request.param, grid, r


def test_route_runs_from_start_at_t0_to_goal_at_arrival(route):
    _preset, _grid, r = route
    assert r.t[0] == 0.0
    assert r.t[-1] == r.arrival_time
    assert (np.diff(r.t) > 0).all()
    np.testing.assert_array_equal(r.xy[0], START)
    np.testing.assert_array_equal(r.xy[-1], GOAL)
    assert r.info["front_arrival"] == r.info["reach"].goal_times[0]
    assert r.duration == r.arrival_time
    assert r.unique


def test_the_flown_arrival_is_no_earlier_than_the_optimum_and_close_to_it(route):
    preset, _grid, r = route
    late = r.arrival_time - T_STAR
    print(f"[{preset}] flown arrival − T* = {late:.3e}")
    assert late >= -1e-12
    assert late <= 1.5 * MEASURED[preset]["late"]


def test_heading_is_constant_and_optimal(route):
    preset, _grid, r = route
    dh = np.angle(np.exp(1j * (r.heading - THETA_STAR)))[5:-5]
    print(f"[{preset}] heading error max {np.abs(dh).max():.3e} rad over {dh.size} points")
    assert dh.size > 100
    assert np.abs(dh).max() <= 1.5 * MEASURED[preset]["heading"]


def test_route_is_the_straight_segment(route):
    preset, grid, r = route
    u = (GOAL - START) / np.linalg.norm(GOAL - START)
    offset = np.abs((r.xy - START) @ np.array([-u[1], u[0]])) / grid.dx
    print(f"[{preset}] max offset from the segment {offset.max():.3f} cells")
    assert offset.max() <= 1.5 * MEASURED[preset]["offset"]
    # monotone along the segment
    along = (r.xy - START) @ u
    assert (np.diff(along) >= 0).all()


def test_route_keeps_the_exact_timetable(route):
    """x(t) = s + (V + F ĥ*) t, not just the right line."""
    preset, grid, r = route
    exact = START + np.outer(r.t, GROUND)
    dev = np.hypot(*(r.xy - exact).T) / grid.dx
    print(f"[{preset}] max deviation from the exact timetable {dev.max():.3f} cells")
    assert dev.max() <= 1.5 * MEASURED[preset]["track"]


def test_open_loop_miss_distance_is_small(route):
    preset, _grid, r = route
    print(f"[{preset}] open-loop miss distance {r.miss_distance:.3e}")
    assert r.miss_distance <= 1.5 * MEASURED[preset]["miss"]


@pytest.mark.parametrize("cells", [0.5, 2.0, 5.0])
def test_a_goal_inside_the_start_front(cells):
    """A goal closer to the start than the exact start front's radius (a few cells) is reached
    on the start front's rays: the exact arrival time and the straight route. Measured (in cells,
    times as distances at F + |V|): arrival error 3.6e-11 at half a cell, 2.4e-9 at 2 and 5;
    route off the exact segment by at most 2.8e-5; miss distance at most 4.4e-5."""
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(N, N))
    h = 1.0 / N
    goal = START + cells * h * np.array([0.6, 0.8])
    route = orc.plan(orc.flows.Uniform(u=V[0], v=V[1]), grid, start=tuple(START), goal=tuple(goal),
                     speed=F)
    t_star = exact_T(goal - START)
    assert route.info["reach"].disc.tau > t_star  # the goal is inside the start front
    assert abs(route.arrival_time - t_star) * (F + np.hypot(*V)) < 3e-5 * h
    assert np.all(np.diff(route.t) > 0) and route.t[-1] == route.arrival_time
    np.testing.assert_allclose(route.xy[-1], goal, atol=1e-12)
    heading = (goal - START - V * t_star) / (F * t_star)
    exact = START + (V + F * heading) * (route.t - route.t0)[:, None]
    assert np.max(np.hypot(*(route.xy - exact).T)) < 4e-4 * h
    assert route.miss_distance < 6.5e-5 * h

"""Still water around a disc-shaped island: the tangent–arc–tangent shortest path.

Exact solution. In still water the fastest route is the shortest path avoiding the island, at
speed F. When the island (disc of radius R about c) blocks the segment s–g, the shortest path
runs along a tangent from s to the circle, along the circle, and along a tangent to g:

    L = sqrt(d1² − R²) + sqrt(d2² − R²) + R (θ − acos(R/d1) − acos(R/d2)),

d1 = |s − c|, d2 = |g − c|, θ the angle at c between s − c and g − c (going round on the side of
that angle; the tangent from s touches the circle acos(R/d1) away from the direction of s).
T = L / F.

The land mask is staircased: a cell is land when its centre is within R of c, so the coast the
front sees lies within about one cell of the circle; the expected arrival-time error is of the
order of a cell, h / F.
"""

import numpy as np
import pytest

import oceanreach as orc

F = 1.0
CENTRE = np.array([1.0, 0.5])
R = 0.2
START = np.array([0.3, 0.5])
GOAL = np.array([1.7, 0.42])  # below the axis: the route goes round the south side
GOAL_SYM = np.array([1.7, 0.5])  # on the axis: two optimal routes
SHAPE = (200, 100)  # [0, 2] × [0, 1], h = 0.01


def tangent_arc_tangent(s, g):
    d1, d2 = np.linalg.norm(s - CENTRE), np.linalg.norm(g - CENTRE)
    theta = np.arccos(np.dot(s - CENTRE, g - CENTRE) / (d1 * d2))
    arc = theta - np.arccos(R / d1) - np.arccos(R / d2)
    assert arc > 0  # the segment s–g is blocked
    return np.sqrt(d1 ** 2 - R ** 2) + np.sqrt(d2 ** 2 - R ** 2) + R * arc


L_GOAL = tangent_arc_tangent(START, GOAL)  # 1.439151 (straight line 1.402284)
L_SYM = tangent_arc_tangent(START, GOAL_SYM)  # 1.457541 (straight line 1.4)

# Measured (merged normal steps, CFL 0.8, default preset, h = 0.01): arrival-time error T − L/F
# = 3.82e-3 (0.38 cell) for GOAL and 4.41e-3 (0.44 cell) for GOAL_SYM — the staircase coast; tolerance
# 1.5× (≈ 0.6–0.7 cell).
MEASURED = {"goal": 3.82e-3, "sym": 4.41e-3}


@pytest.fixture(scope="module")
def solved():
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=SHAPE).with_land(
        lambda X, Y: np.hypot(X - CENTRE[0], Y - CENTRE[1]) < R)
    routes = orc.plan_many(orc.flows.Uniform(), grid, start=tuple(START),
                           goals=[tuple(GOAL), tuple(GOAL_SYM)], speed=F, settings="default",
                           simulate=False)
    return grid, routes


def test_arrival_time_is_tangent_arc_tangent_length(solved):
    grid, (r, r_sym) = solved
    # precondition of the formula: the island cuts the segment s–g
    u = (GOAL - START) / np.linalg.norm(GOAL - START)
    assert np.linalg.norm(CENTRE - (START + np.dot(CENTRE - START, u) * u)) < R
    err, err_sym = r.arrival_time - L_GOAL / F, r_sym.arrival_time - L_SYM / F
    print(f"island: T error {err:.3e} ({err * F / grid.dx:.2f} cells), "
          f"symmetric goal {err_sym:.3e} ({err_sym * F / grid.dx:.2f} cells)")
    assert abs(err) <= 1.5 * MEASURED["goal"]
    assert abs(err_sym) <= 1.5 * MEASURED["sym"]
    # both far from the straight-line time 1.40, which the island forbids
    assert r.arrival_time - np.linalg.norm(GOAL - START) / F > 3 * 1.5 * MEASURED["goal"]


def test_route_stays_off_the_island(solved):
    """Every route point is at least R − 1 cell from the centre (the staircase coast lies within
    h/√2 of the circle). Measured closest approach: R − 0.37 cell (GOAL) and R − 0.38 cell
    (GOAL_SYM); the bound R − 0.75 cell is 2× that."""
    grid, routes = solved
    for route in routes:
        dist = np.hypot(route.x - CENTRE[0], route.y - CENTRE[1])
        print(f"island: closest approach R {(dist.min() - R) / grid.dx:+.2f} cells")
        assert dist.min() >= R - grid.dx
        assert dist.min() >= R - 0.75 * grid.dx


def test_route_points_lie_in_water_cells(solved):
    # the front lives in water cells only (the coast is their staircase), so must the route
    grid, routes = solved
    for route in routes:
        assert all(grid.is_water(x, y) for x, y in route.xy)


def test_route_goes_round_the_short_side(solved):
    grid, (r, _) = solved
    # where the route passes the island's meridian x = 1 it is south of it
    k = np.argmin(np.abs(r.x - CENTRE[0]))
    assert r.y[k] < CENTRE[1] - R + grid.dx


def test_front_never_enters_land(solved):
    grid, (r, _) = solved
    res = r.info["reach"]
    assert grid.land.sum() > 1000  # 1256 land cells (π R² / h² ≈ 1257)
    assert np.isnan(res.arrival[grid.land]).all()
    # while the water all around the island was reached
    ring = (~grid.land) & (np.hypot(*np.meshgrid(grid.xc - CENTRE[0], grid.yc - CENTRE[1])) < R + 3 * grid.dx)
    assert np.isfinite(res.arrival[ring]).all()

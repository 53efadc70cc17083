"""Still water around a disc-shaped island: the tangent–arc–tangent shortest path.

Exact solution. In still water the fastest route is the shortest path avoiding the island, at
speed F. When the island (disc of radius R about c) blocks the segment s–g, the shortest path
runs along a tangent from s to the circle, along the circle, and along a tangent to g:

    L = sqrt(d1² − R²) + sqrt(d2² − R²) + R (θ − acos(R/d1) − acos(R/d2)),

d1 = |s − c|, d2 = |g − c|, θ the angle at c between s − c and g − c (going round on the side of
that angle; the tangent from s touches the circle acos(R/d1) away from the direction of s).
T = L / F.

The island is given as a polygon (the circle to 1024 vertices: T differs from L by 2e-7), so the
front sees the coast itself, not a staircase of cells. The route is flown at F, so its arrival
can only be later than T; the front's arrival at the goal is late too (the front that creeps
round a smooth coast lags behind the exact one by a fraction of a cell, see docs/validation.md).
"""

import numpy as np
import pytest
import shapely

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

# Measured (default preset, h = 0.01), in cells of travel: the route's (flown) arrival − L/F
# +0.079 (GOAL) and +0.205 (GOAL_SYM, on the ridge behind the island, where the route follows one
# side); the front's arrival − L/F +0.497 and +0.543 (late: the front that creeps round a smooth
# coast lags). Tolerances 1.5×; neither is ever early.
MEASURED = {"goal": 0.079, "sym": 0.205, "front_goal": 0.497, "front_sym": 0.543}
DISC = shapely.Point(*CENTRE).buffer(R, quad_segs=256)


@pytest.fixture(scope="module")
def solved():
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=SHAPE).with_land(DISC)
    routes = orc.plan_many(orc.flows.Uniform(), grid, start=tuple(START),
                           goals=[tuple(GOAL), tuple(GOAL_SYM)], speed=F, settings="default")
    return grid, routes


def test_arrival_time_is_tangent_arc_tangent_length(solved):
    grid, (r, r_sym) = solved
    # precondition of the formula: the island cuts the segment s–g
    u = (GOAL - START) / np.linalg.norm(GOAL - START)
    assert np.linalg.norm(CENTRE - (START + np.dot(CENTRE - START, u) * u)) < R
    cells = F / grid.dx
    late, late_sym = (r.arrival_time - L_GOAL / F) * cells, (r_sym.arrival_time - L_SYM / F) * cells
    front = (r.info["front_arrival"] - L_GOAL / F) * cells
    front_sym = (r_sym.info["front_arrival"] - L_SYM / F) * cells
    print(f"island: route late by {late:.3f} cells (front {front:+.3f}), symmetric goal "
          f"{late_sym:.3f} (front {front_sym:+.3f})")
    # a flown route is never faster than the optimum (the polygon's vertices lie on the circle:
    # its geodesic is at most 2e-7 shorter than L)
    assert late >= -1e-4 and late_sym >= -1e-4
    assert late <= 1.5 * MEASURED["goal"]
    assert late_sym <= 1.5 * MEASURED["sym"]
    assert 0.0 <= front <= 1.5 * MEASURED["front_goal"]
    assert 0.0 <= front_sym <= 1.5 * MEASURED["front_sym"]
    # both far from the straight-line time 1.40, which the island forbids
    assert r.arrival_time - np.linalg.norm(GOAL - START) / F > 3 * grid.dx


def test_route_never_crosses_the_island(solved):
    """No stretch of the polyline enters the polygon (touching its boundary is allowed)."""
    grid, routes = solved
    for route in routes:
        line = shapely.LineString(route.xy)
        assert not shapely.relate_pattern(line, DISC, "T********")
        dist = np.hypot(route.x - CENTRE[0], route.y - CENTRE[1])
        print(f"island: closest approach R {(dist.min() - R) / grid.dx:+.3f} cells")
        # the polygon's edges lie inside the circle by at most R (1 − cos(π/1024)) = 9e-7
        assert dist.min() >= R - 1e-6


def test_route_points_lie_in_the_water(solved):
    grid, routes = solved
    for route in routes:
        assert not grid.coast.on_land(route.x, route.y).any()
        assert not shapely.contains_xy(DISC, route.x, route.y).any()


def test_route_goes_round_the_short_side(solved):
    grid, (r, _) = solved
    # where the route passes the island's meridian x = 1 it is south of it
    k = np.argmin(np.abs(r.x - CENTRE[0]))
    assert r.y[k] < CENTRE[1] - R + grid.dx


def test_front_never_enters_land(solved):
    grid, (r, _) = solved
    res = r.info["reach"]
    assert grid.land.sum() > 1000  # 1256 land cells (π R² / h² ≈ 1257)
    assert grid.geometry is DISC
    assert np.isnan(res.arrival[grid.land]).all()
    # while the water all around the island was reached
    ring = (~grid.land) & (np.hypot(*np.meshgrid(grid.xc - CENTRE[0], grid.yc - CENTRE[1])) < R + 3 * grid.dx)
    assert np.isfinite(res.arrival[ring]).all()

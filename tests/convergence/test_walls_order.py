"""Order of convergence at walls: arrival among polygons in a uniform current, against the exact
minimum time.

Exact solution (support/exact_walls.py): in a uniform current U the fastest path among polygons
is the shortest path through their vertices in the norm |d| / s(d̂),
s(d̂) = d̂·U + √(F² − |U|² + (d̂·U)²).

Case: a triangle and a rotated square (edges at any angle to the cells: the coast seen as
polygons, at sub-cell precision) on [0, 2] × [0, 1], from (0.2, 0.52) to (1.8, 0.3), F = 0.3 in
the current (0.12, −0.05); the route passes both islands' corners. Grids 100 × 50 to 800 × 400.

What is measured:

* the front's arrival at the goal (the solve) is never earlier than the exact time (the front
  at a wall is not faster than a vehicle) and converges at first order: a fraction of a cell
  late on every grid (measured: errors 3.27e-2, 1.38e-2, 7.59e-3, 3.02e-3 in time, 0.49, 0.41,
  0.46, 0.36 cells of travel; fitted order 1.15, local orders 1.24, 0.86, 1.33);
* the route, flown at F through the current, is never earlier than the exact minimum and, pulled
  taut onto the corners, within a few hundredths of a cell of it on every grid (measured
  0.0000, 0.0000, 0.0000, 0.0002 cells).
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc
from support.exact_walls import shortest_time

START, GOAL = (0.2, 0.52), (1.8, 0.3)
F, U = 0.3, (0.12, -0.05)
LAND = shapely.union_all([
    shapely.Polygon([(0.62, 0.26), (0.95, 0.43), (0.7, 0.74)]),
    shapely.affinity.rotate(shapely.box(1.18, 0.34, 1.42, 0.58), 27.0, origin="centroid"),
])
GRIDS = (100, 200, 400, 800)


@pytest.fixture(scope="module")
def errors():
    exact, path = shortest_time(START, GOAL, LAND, F, U)
    assert len(path) > 2  # the islands bend the route
    out = []
    for n in GRIDS:
        grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(n, n // 2)).with_land(LAND)
        r = orc.plan(orc.flows.Uniform(u=U[0], v=U[1]), grid, start=START, goal=GOAL, speed=F)
        cells = F / grid.dx
        out.append(((r.info["front_arrival"] - exact), (r.arrival_time - exact), cells, r))
    return out


def test_the_front_at_walls_is_late_and_converges_at_first_order(errors):
    front = np.array([e for e, _, _, _ in errors])
    print("front errors", front, "cells", [e * c for e, _, c, _ in errors])
    assert (front >= 0.0).all()
    h = 2.0 / np.array(GRIDS)
    fit = np.polyfit(np.log(h), np.log(front), 1)[0]
    local = np.log2(front[:-1] / front[1:])
    print("fitted order", fit, "local", local)
    assert fit >= 0.9
    assert (local >= 0.6).all()
    assert max(e * c for e, _, c, _ in errors) <= 0.75


def test_routes_flown_at_the_vehicle_speed_match_the_exact_minimum(errors):
    for _, late, cells, route in errors:
        print(f"route late by {late * cells:.4f} cells")
        assert late >= -1e-9  # a flown route is never faster than the optimum
        assert late * cells <= 0.05
        assert not shapely.relate_pattern(shapely.LineString(route.xy), LAND, "T********")

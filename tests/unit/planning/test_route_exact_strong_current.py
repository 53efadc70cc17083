"""A uniform current stronger than the vehicle among rectangular islands.

Exact solution. With |U| > F the vehicle holds only the ground directions of a cone about U
(half-angle asin(F/|U|)); the set it reaches in a time is still the disc of radius F t about
U t, so the minimum time among polygons is a shortest path through their vertices in the
metric |d| / s(d), s(d) = d·U + √(F² − |U|² + (d·U)²) (infinite outside the cone), found by
Dijkstra on the visibility graph (tests/support/exact_walls.py).

Here the routes must bend round the islands' corners inside that cone; no step of the
backtracking may be a correction the vehicle could not fly (sliding along a coast the current
pushes onto, or crossing the current at more than the cone allows), so every route returned
is flown at its speed and is never faster than the exact minimum.
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc
from oceanreach.planning.fly import implied_speed_ratio
from support.exact_walls import shortest_time

LAND = shapely.union_all([shapely.box(0.6, 0.3, 0.9, 0.7), shapely.box(1.2, 0.35, 1.4, 0.8)])
F = 0.3
GRID = orc.Grid(x=(0, 2), y=(0, 1), shape=(200, 100)).with_land(LAND)

# Measured (default preset, h = 0.01): every route's own arrival within 0.001 cells of travel of
# the exact minimum (the front's 0.30–1.80 cells late); before the walk, U = (0.4, 0.1) from
# (0.2, 0.52) gave a route 0.9 cells *below* the exact minimum implying 4.1 F on some stretch.
CASES = [((0.4, -0.1), (0.2, 0.52), (1.8, 0.3)), ((0.4, -0.1), (0.2, 0.5), (1.8, 0.6)),
         ((0.4, 0.1), (0.2, 0.52), (1.8, 0.3)), ((0.36, 0.0), (0.2, 0.5), (1.8, 0.6))]


@pytest.mark.parametrize(("U", "start", "goal"), CASES)
def test_route_is_flown_and_never_faster_than_the_exact_minimum(U, start, goal):
    assert np.hypot(*U) > F  # a current stronger than the vehicle
    exact, _ = shortest_time(start, goal, LAND, F, U)
    flow = orc.flows.Uniform(u=U[0], v=U[1])
    r = orc.plan(flow, GRID, start=start, goal=goal, speed=F)
    cells = F / GRID.dx
    assert -1e-6 <= (r.arrival_time - exact) * cells <= 0.05
    assert implied_speed_ratio(r.t, r.xy, flow, r.speed_at, GRID.dx) <= 1.0 + 1e-6
    assert GRID.coast.clear(r.xy[:-1], r.xy[1:]).all()
    assert r.miss_distance <= 0.5 * GRID.dx

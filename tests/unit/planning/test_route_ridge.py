"""Where two optimal routes meet: a goal straight behind a disc island in still water.

Exact solution. From s = (0.5, 0.5) to g = (1.5, 0.5) around the disc of radius R = 0.2 centred
at c = (1, 0.5), the routes over the top and under the bottom are mirror images, each
tangent–arc–tangent of length L = 2 sqrt(d² − R²) + R (π − 2 arccos(R / d)), d = |s − c| = 0.5.
The arrival-time field has a ridge on the axis y = 0.5 behind the island: the planner must
return one of the two routes, whole on one side, and say that it is not unique.
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc

R, C = 0.2, np.array([1.0, 0.5])
START = (0.5, 0.5)
DISC = shapely.Point(*C).buffer(R, quad_segs=256)  # the circle to 1024 vertices
GRID = orc.Grid(x=(0, 2), y=(0, 1), shape=(200, 100)).with_land(DISC)
D = 0.5
L = 2 * np.sqrt(D**2 - R**2) + R * (np.pi - 2 * np.arccos(R / D))  # 1.081122
# Measured (default preset, h = 0.01): the route's (flown) arrival time − L/F = 9.25e-3 (0.9
# cell: on the ridge the gradient the route follows at the start of the backtracking is
# one-sided); tolerance 1.5×. A flown route can never be earlier than L/F.
MEASURED_T_ERR = 9.25e-3


@pytest.fixture(scope="module")
def routes():
    goals = [(1.5, 0.5), (1.5, 0.505), (1.5, 0.495), (1.5, 0.62)]
    return dict(zip(goals, orc.plan_many(orc.flows.Uniform(), GRID, start=START, goals=goals,
                                         speed=1.0), strict=True))


def test_goal_on_the_ridge_is_flagged_and_routed_round_one_side(routes):
    r = routes[1.5, 0.5]
    assert not r.unique
    y = r.xy[:, 1]
    assert (y <= 0.5 + 1e-12).all() or (y >= 0.5 - 1e-12).all()
    assert -1e-6 <= r.arrival_time - L <= 1.5 * MEASURED_T_ERR
    assert not shapely.relate_pattern(shapely.LineString(r.xy), DISC, "T********")


def test_near_the_ridge_the_route_takes_the_goal_s_side(routes):
    # half a cell off the axis the ridge is still within the probe: flagged, and each goal gets
    # the route on its own side (the earlier-reached one)
    above, below = routes[1.5, 0.505], routes[1.5, 0.495]
    assert not above.unique and not below.unique
    assert (above.xy[:, 1] >= 0.5 - 1e-12).all()
    assert (below.xy[:, 1] <= 0.5 + 1e-12).all()


def test_away_from_the_ridge_the_route_is_unique(routes):
    r = routes[1.5, 0.62]
    assert r.unique
    assert (r.xy[:, 1] >= 0.5 - 1e-12).all()

"""The coast as geometry: exact point and segment tests, faces closed by land thinner than a cell.

Reference: shapely on the same polygons. A point is on land when it lies in a polygon's interior
(points on the coast itself count as water); a segment is clear when both ends are water and it
does not meet the land's interior.
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc
from oceanreach.passages import water_components

# a rotated triangle, a square with a hole (a lagoon) and a sliver a tenth of a cell wide
TRIANGLE = shapely.Polygon([(0.21, 0.13), (0.73, 0.31), (0.37, 0.62)])
RING = shapely.box(1.1, 0.2, 1.7, 0.8).difference(shapely.box(1.3, 0.4, 1.5, 0.6))
SHAPE = (100, 50)  # [0, 2] × [0, 1], h = 0.02
SLIVER = shapely.box(0.9, 0.06, 0.902, 0.94)  # 0.1 h wide, between two columns of centres
LAND = shapely.union_all([TRIANGLE, RING, SLIVER])


@pytest.fixture(scope="module")
def grid():
    return orc.Grid(x=(0, 2), y=(0, 1), shape=SHAPE).with_land(LAND)


def test_points_on_land_match_the_polygons(grid):
    rng = np.random.default_rng(7)
    x, y = rng.uniform(0, 2, 20000), rng.uniform(0, 1, 20000)
    expected = shapely.contains_xy(LAND, x, y)
    assert expected.sum() > 2000  # the sample reaches every shape
    np.testing.assert_array_equal(grid.coast.on_land(x, y), expected)


def test_points_on_the_coast_and_in_the_lagoon_are_water(grid):
    # vertices and points on edges (the boundary is water's edge)
    vx, vy = np.asarray(TRIANGLE.exterior.coords).T
    assert not grid.coast.on_land(vx, vy).any()
    mid = shapely.get_coordinates(shapely.line_interpolate_point(
        TRIANGLE.exterior, [0.1, 0.45, 0.8], normalized=True))
    assert not grid.coast.on_land(mid[:, 0], mid[:, 1]).any()
    assert not grid.coast.on_land(1.4, 0.5)  # the lagoon
    assert grid.coast.on_land(1.2, 0.5)  # the ring around it
    assert grid.coast.on_land(-0.01, 0.5) and grid.coast.on_land(1.0, 1.01)  # outside the domain


def test_segments_are_clear_exactly_when_they_miss_the_land(grid):
    rng = np.random.default_rng(11)
    a = np.column_stack([rng.uniform(0, 2, 4000), rng.uniform(0, 1, 4000)])
    b = a + rng.normal(0, 0.08, a.shape)
    b = np.clip(b, 1e-6, [2 - 1e-6, 1 - 1e-6])
    lines = shapely.linestrings(np.stack([a, b], axis=1))
    blocked = shapely.intersects(lines, shapely.buffer(LAND, 0)) & \
        ~shapely.touches(lines, LAND)
    expected = ~blocked & ~shapely.contains_xy(LAND, *a.T) & ~shapely.contains_xy(LAND, *b.T)
    assert 400 < (~expected).sum() < 3600
    np.testing.assert_array_equal(grid.coast.clear(a, b), expected)


def test_land_thinner_than_a_cell_closes_the_faces_it_crosses(grid):
    coast = grid.coast
    # the sliver lies between the centres x = 0.89 and 0.91 (columns 44 and 45): no centre is in
    # it, every face between those columns that it spans is closed
    xc, yc = grid.xc, grid.yc
    i = int(np.searchsorted(xc, 0.9))
    assert xc[i - 1] < 0.9 and xc[i] > 0.902
    rows = (yc > 0.06) & (yc < 0.94)
    assert not coast.land[:, i - 1].any() and not coast.land[:, i].any()
    assert not coast.open_x[rows, i].any()
    assert coast.open_x[~rows, i].all()
    # those faces count as closed between water cells (and the triangle's slanted edges close
    # a few more where they pass between two water centres)
    assert coast.closed_faces >= rows.sum()


def test_the_mask_built_from_cells_is_its_own_coast():
    land = np.zeros((20, 30), dtype=bool)
    land[5:9, 10:20] = True
    g = orc.Grid(x=(0, 3), y=(0, 2), shape=(30, 20), land=land)
    X, Y = np.meshgrid(g.xc, g.yc)
    np.testing.assert_array_equal(g.coast.on_land(X, Y), land)
    # a face is open exactly when both its cells are water
    np.testing.assert_array_equal(g.coast.open_x[:, 1:-1], ~land[:, 1:] & ~land[:, :-1])
    np.testing.assert_array_equal(g.coast.open_y[1:-1, :], ~land[1:, :] & ~land[:-1, :])
    assert g.coast.closed_faces == 0


def test_routes_and_the_front_go_round_the_sliver():
    """Still water, start west of a wall a tenth of a cell thin with a gap at its south end: the
    front must go round through the gap (a mask of the same wall is empty and would let it
    straight through). Exact: the detour by the wall's two southern corners.

    Measured (h = 0.02, 0.01, 0.005): the front late by 1.36, 1.30, 1.27 cells (it wraps round
    a tip of 180°, the hardest corner), the route flown 0.14, 0.07, 0.20 cells late."""
    wall = shapely.box(0.9, 0.3, 0.902, 1.0)
    g = orc.Grid(x=(0, 2), y=(0, 1), shape=SHAPE).with_land(wall)
    assert not g.land.any()  # no centre is in the wall: a mask sees nothing
    start, goal = np.array([0.6, 0.7]), np.array([1.2, 0.7])
    route = orc.plan(orc.flows.Uniform(), g, start=tuple(start), goal=tuple(goal), speed=1.0,
                     settings="default")
    detour = np.hypot(*(np.array([0.9, 0.3]) - start)) + 0.002 + \
        np.hypot(*(goal - np.array([0.902, 0.3])))
    front = (route.info["front_arrival"] - detour) / g.dx
    late = (route.arrival_time - detour) / g.dx
    print(f"sliver: front late by {front:.3f} cells, route {late:.3f}")
    assert 0.0 <= front <= 1.5 * 1.36
    assert -1e-9 <= late <= 1.5 * 0.14
    assert not shapely.relate_pattern(shapely.LineString(route.xy), wall, "T********")


def test_water_the_grid_does_not_join_is_a_separate_component():
    # a closed ring of thin land: its inside is water, but no face crosses the ring
    ring = shapely.Point(1.0, 0.5).buffer(0.3).exterior.buffer(0.002)
    g = orc.Grid(x=(0, 2), y=(0, 1), shape=SHAPE).with_land(ring)
    labels = water_components(g)
    inside, outside = labels[g.cell_of(1.0, 0.5)], labels[g.cell_of(0.2, 0.2)]
    assert inside >= 0 and outside >= 0 and inside != outside

"""Passages the coast leaves open and the grid closes: found, measured, and reported to the user.

A wall across the domain with a slit a third of a cell wide: the polygons join the water on
either side, the grid's cell centres cannot see each other through the slit. A goal beyond it is
enclosed on that grid; the error names the passage, its width and the cell size that opens it,
and a grid of that size does route through the slit.
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc
from oceanreach.passages import closed_passages, water_components

H = 0.02  # the coarse grid's cell: [0, 2] × [0, 1] on 100 × 50
SLIT = (0.5, 0.5 + H / 3)  # y range of the gap in the wall
WALL = shapely.union_all([shapely.box(0.95, 0.0, 1.05, SLIT[0]), shapely.box(0.95, SLIT[1], 1.05, 1.0)])
START, GOAL = (0.5, 0.3), (1.5, 0.7)


@pytest.fixture(scope="module")
def grid():
    return orc.Grid(x=(0, 2), y=(0, 1), shape=(100, 50)).with_land(WALL)


def test_the_slit_is_a_passage_of_its_width(grid):
    labels = water_components(grid)
    assert labels[grid.cell_of(*START)] != labels[grid.cell_of(*GOAL)]
    (p,) = closed_passages(grid)
    width = SLIT[1] - SLIT[0]
    # on the slit's line, within the wall, its width to the lattice's quarter cell
    assert 0.95 <= p.x <= 1.05
    assert SLIT[0] <= p.y <= SLIT[1]
    assert abs(p.width - width) <= 0.25 * H
    assert p.resolve_with == pytest.approx(0.5 * p.width)


def test_a_goal_beyond_it_is_enclosed_and_the_error_says_what_opens_it(grid):
    with pytest.raises(orc.UnreachableGoal) as err:
        orc.plan(orc.flows.Uniform(), grid, start=START, goal=GOAL, speed=1.0, t_max=100.0)
    msg = str(err.value)
    print(msg)
    assert "goals[0] = (1.5, 0.7): enclosed" in msg
    assert "no t_max can reach it" in msg
    assert "passage at (0.95" in msg and "use cells of at most" in msg
    # the solve stopped once the front had filled the start's water, long before t_max
    assert err.value.result.t_end < 5.0


def test_cells_of_the_size_it_names_route_through_it(grid):
    (p,) = closed_passages(grid)
    n = int(np.ceil(2.0 / p.resolve_with))
    fine = orc.Grid(x=(0, 2), y=(0, 1), shape=(n, n // 2)).with_land(WALL)
    assert not closed_passages(fine)
    r = orc.plan(orc.flows.Uniform(), fine, start=START, goal=GOAL, speed=1.0)
    line = shapely.LineString(r.xy)
    assert not shapely.relate_pattern(line, WALL, "T********")
    # through the slit: straight to it and on (the only way round the wall)
    k = np.argmin(np.abs(r.x - 1.0))
    assert SLIT[0] <= r.y[k] <= SLIT[1]


def test_a_mask_grid_has_no_hidden_passages():
    land = np.zeros((50, 100), dtype=bool)
    land[:, 48:52] = True
    g = orc.Grid(x=(0, 2), y=(0, 1), shape=(100, 50), land=land)
    assert closed_passages(g) == []

"""The candidate tracks' helpers against the backtracking's own."""

import numpy as np

import oceanreach as orc
from oceanreach.formation.tracks import _into_water_many
from oceanreach.planning.backtrack import _into_water


def test_many_points_are_moved_into_water_as_one_is():
    """Random land (40 %), points in land cells: the vectorised move puts each where the
    backtracking's point-by-point one does (to the clipping margin, 1e-9 of a cell, where two
    cells are equally near)."""
    rng = np.random.default_rng(1)
    grid = orc.Grid(x=(0, 5), y=(0, 4), shape=(50, 40), land=rng.random((40, 50)) < 0.4)
    p = np.column_stack([rng.uniform(0, 5, 4000), rng.uniform(0, 4, 4000)])
    p = p[grid.dry(p[:, 0], p[:, 1])]
    assert len(p) > 1000
    want = np.array([_into_water(grid, q) for q in p])
    got = _into_water_many(grid, p)
    np.testing.assert_allclose(got, want, rtol=0, atol=2e-9 * grid.dx)
    moved = ~np.all(want == p, axis=1)
    assert moved.mean() > 0.9 and not grid.dry(got[moved, 0], got[moved, 1]).any()

"""Moving many points into water cells at once, as the backtracking moves one."""

import numpy as np

import oceanreach as orc
from oceanreach.planning.backtrack import into_water_many


def nearest_water(grid, p):
    # the point onto the nearest point of a water cell among the 5 × 5 cells around it, the
    # first of equally near ones row by row (clipped 1e-9 of a cell inside the cell)
    i = int(np.clip(np.floor((p[0] - grid.x[0]) / grid.dx), 0, grid.nx - 1))
    j = int(np.clip(np.floor((p[1] - grid.y[0]) / grid.dy), 0, grid.ny - 1))
    best, best_d = p, np.inf
    eps = 1e-9 * min(grid.dx, grid.dy)
    for jj in range(max(j - 2, 0), min(j + 3, grid.ny)):
        for ii in range(max(i - 2, 0), min(i + 3, grid.nx)):
            if grid.land[jj, ii]:
                continue
            x0, y0 = grid.x[0] + ii * grid.dx, grid.y[0] + jj * grid.dy
            q = np.array([np.clip(p[0], x0 + eps, x0 + grid.dx - eps),
                          np.clip(p[1], y0 + eps, y0 + grid.dy - eps)])
            if np.hypot(*(q - p)) < best_d:
                best, best_d = q, float(np.hypot(*(q - p)))
    return best


def test_many_points_are_moved_into_water_as_one_is():
    """Random land (40 %), points in land cells: each goes where the point-by-point search puts
    it, to the last bit, and the moved ones are in water cells."""
    rng = np.random.default_rng(1)
    grid = orc.Grid(x=(0, 5), y=(0, 4), shape=(50, 40), land=rng.random((40, 50)) < 0.4)
    p = np.column_stack([rng.uniform(0, 5, 4000), rng.uniform(0, 4, 4000)])
    p = p[grid.dry(p[:, 0], p[:, 1])]
    assert len(p) > 1000
    want = np.array([nearest_water(grid, q) for q in p])
    got = into_water_many(grid, p)
    np.testing.assert_array_equal(got, want)
    moved = ~np.all(want == p, axis=1)
    assert moved.mean() > 0.9 and not grid.dry(got[moved, 0], got[moved, 1]).any()

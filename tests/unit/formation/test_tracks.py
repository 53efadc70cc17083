"""Moving many points into water cells at once, as the backtracking moves one."""

import numpy as np
import pytest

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


def test_bilinear_weights_the_finite_corners_only():
    # a linear field is reproduced from whichever corners are finite; no finite corner: NaN
    from oceanreach.formation.tracks import _bilinear

    grid = orc.Grid(x=(0.0, 4.0), y=(0.0, 4.0), shape=(4, 4))  # centres at 0.5 … 3.5
    xc, yc = np.meshgrid(grid.xc, grid.yc)
    lin = 2.0 + 3.0 * xc - 1.5 * yc
    holes = lin.copy()
    holes[0, 1] = np.nan  # the corner (1.5, 0.5)
    holes[:, 3] = np.nan  # the column x = 3.5
    x = np.array([1.0, 1.2, 3.2, 0.1, 2.5, 3.9])
    y = np.array([1.0, 0.7, 1.0, 1.9, 1.0, 0.2])
    (a,) = _bilinear(grid, (lin,), x, y)
    px = np.clip(x, 0.5, 3.5)
    py = np.clip(y, 0.5, 3.5)
    np.testing.assert_allclose(a, 2.0 + 3.0 * px - 1.5 * py, rtol=1e-14)
    (b,) = _bilinear(grid, (holes,), x, y)
    # (1, 1): corners (0.5, 0.5), (0.5, 1.5), (1.5, 1.5) weigh 1/4 each (1/3 after renormalising)
    assert b[0] == pytest.approx((lin[0, 0] + lin[1, 0] + lin[1, 1]) / 3, rel=1e-14)
    # (3.2, 1.0) sees the column x = 3.5 as missing: the x = 2.5 corners alone
    assert b[2] == pytest.approx(0.5 * (lin[0, 2] + lin[1, 2]), rel=1e-14)
    nan = np.full((4, 4), np.nan)
    (c,) = _bilinear(grid, (nan,), x, y)
    assert np.isnan(c).all()

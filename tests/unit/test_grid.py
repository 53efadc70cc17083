"""Grid.dry: points outside the domain or in land cells."""

import numpy as np

import oceanreach as orc


def test_dry_points_are_outside_the_domain_or_on_land():
    land = np.zeros((4, 6), dtype=bool)
    land[1, 2] = True  # the cell x in [2, 3), y in [1, 2)
    grid = orc.Grid(x=(0.0, 6.0), y=(0.0, 4.0), shape=(6, 4), land=land)
    x = np.array([0.0, 2.5, 2.999, 3.0, 5.999, 6.0, -1e-9, 1.0, np.nan, 1e300])
    y = np.array([0.0, 1.5, 1.999, 1.5, 3.999, 1.0, 1.0, 4.0, 1.0, 1.0])
    want = [False, True, True, False, False, True, True, True, True, True]
    np.testing.assert_array_equal(grid.dry(x, y), want)
    # broadcast shapes, and a grid without land: outside only
    got = grid.dry(np.array([[2.5], [4.5]]), np.array([1.5, 3.5]))
    assert got.tolist() == [[True, False], [False, False]]
    open_sea = orc.Grid(x=(0.0, 6.0), y=(0.0, 4.0), shape=(6, 4))
    np.testing.assert_array_equal(open_sea.dry(x, y), [False, False, False, False, False, True, True,
                                                       True, True, True])

"""The exact small-time start front: halved near land, or refused at full size."""

import numpy as np

import oceanreach as orc
from oceanreach.levelset.start import start_front


def _grid():
    land = np.zeros((50, 100), dtype=bool)
    land[20:30, 55:65] = True  # an island centred on (1.2, 0.5)
    return orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(100, 50), land=land)


def test_full_size_front_or_none():
    grid, still = _grid(), orc.flows.Uniform(u=0.0, v=0.0)
    # far from the island: the disc of the full radius, exactly F t
    disc = start_front(still, grid, (0.5, 0.5), 0.2, 0.0, 0.15, shrink=False)
    assert disc is not None and disc.tau == 0.15 / 0.2
    r = np.hypot(*(disc.polygon - [0.5, 0.5]).T)
    np.testing.assert_allclose(r, 0.15, rtol=1e-12)
    # 0.1 from the island's west coast: the disc of radius 0.15 would touch it
    assert start_front(still, grid, (1.0, 0.5), 0.2, 0.0, 0.15, shrink=False) is None
    halved = start_front(still, grid, (1.0, 0.5), 0.2, 0.0, 0.15)
    assert halved.tau < 0.15 / 0.2
    assert np.hypot(*(halved.polygon - [1.0, 0.5]).T).max() < 0.1

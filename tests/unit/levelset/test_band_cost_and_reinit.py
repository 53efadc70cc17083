"""The narrow band: its cost follows the front, not the grid; reinitialisation is sub-cell."""

import numpy as np

import oceanreach as orc
from oceanreach.levelset import band
from oceanreach.levelset.kernels import GHOST, LAND_VALUE
from oceanreach.levelset.walls import blocked_sums, reach_codes


def test_active_cells_do_not_grow_with_the_grid():
    # Same spacing, same start and goal far from every boundary, a domain 9 times larger: the
    # front and its band are the same, so the work (active cell-steps) must be the same.
    flow = orc.flows.Uniform(u=0.02, v=0.01)
    small = orc.Grid(x=(-1.5, 3.5), y=(-1.0, 4.0), shape=(100, 100))
    large = orc.Grid(x=(-6.5, 8.5), y=(-6.0, 9.0), shape=(300, 300))
    # the start front's size is held in cells (start_fraction = 0): a size relative to the
    # domain would differ between the two domains
    kw = dict(start=(1.0, 1.5), goals=[(2.0, 1.5)], speed=0.2,
              settings=orc.Settings(start_fraction=0.0))
    a = orc.reach(flow, small, **kw)
    b = orc.reach(flow, large, **kw)
    assert a.stats["steps"] == b.stats["steps"]
    assert a.stats["active_cell_steps"] == b.stats["active_cell_steps"]
    assert abs(a.goal_times[0] - b.goal_times[0]) < 1e-12 * a.goal_times[0]  # coordinates round off
    # and the band is a small part of the small grid already
    assert a.stats["active_cell_steps"] / a.stats["steps"] < 0.25 * small.nx * small.ny


def _circle_buffers(n, R, width):
    h = 1.0 / n
    g = GHOST
    c = (np.arange(n) + 0.5) * h
    X, Y = np.meshgrid(c, c)
    r = np.hypot(X - 0.5, Y - 0.5)
    # a level-set function with the circle as zero level but far from a distance (|∇φ| = 3)
    phi = np.clip(3.0 * (r - R), -width, width)
    buffers = np.full((4, n + 2 * g, n + 2 * g), LAND_VALUE)
    buffers[:, g:-g, g:-g] = phi
    water = np.zeros(buffers.shape[1:], dtype=bool)
    water[g:-g, g:-g] = True
    inband = water & (np.abs(buffers[0]) < width)
    return buffers, water, band.spans_from_mask(inband), r, h


def test_reinitialisation_gives_the_signed_distance_and_keeps_the_front():
    n, R = 100, 0.3
    width = 8.0 / n
    buffers, water, spans, r, h = _circle_buffers(n, R, width)
    before = buffers[0, GHOST:-GHOST, GHOST:-GHOST].copy()
    dist = np.full(water.shape, np.inf)
    coast = orc.Grid(x=(0, 1), y=(0, 1), shape=(n, n)).coast
    hidden = np.zeros(water.shape, dtype=bool)
    spans2, inband = band.reinitialise(buffers, 0, water, spans, dist, h, h, width,
                                       reach_codes(coast), blocked_sums(coast), hidden)
    assert not hidden.any()
    assert np.isinf(dist).all()  # scratch restored
    assert int(np.sum(spans2[:, 2] - spans2[:, 1])) == int(inband.sum())
    new = buffers[0, GHOST:-GHOST, GHOST:-GHOST]
    cells = inband[GHOST:-GHOST, GHOST:-GHOST]
    exact = r - R
    # cells at the corners of blocks the front crosses keep their values (the zero level does
    # not move); they lie within a cell diagonal of the front
    kept = cells & (new == before) & (np.abs(exact) < 1.5 * h)
    assert kept.sum() > 0.8 * (2 * np.pi * R / h) * 2
    # the others get the distance to the chord polygon of the front: exact up to the chords'
    # sagitta h²/(8R) = 4e-5 plus the O(h²) error of the linearly interpolated crossings
    far = cells & ~kept
    err = np.max(np.abs(new[far] - exact[far]))
    assert err < 0.01 * h, err  # measured 0.007 h
    # the band is every cell within width of the front (up to that error)
    assert (np.abs(exact[cells]) < width + 0.02 * h).all()
    assert cells[np.abs(exact) < width - 0.02 * h].all()
    # all buffers agree after a rebuild
    assert all(np.array_equal(buffers[0], buffers[q]) for q in range(1, 4))

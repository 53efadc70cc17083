"""A start next to a straight coast, and next to the domain's edge, in still water.

Exact solution: the coast x = 0.5 only clips the discs of radius F t about the start, so the
arrival time at a goal on the same side is |g − s| / F. The start front cannot shrink below two
cells there (the scheme could not resolve it) and overlaps the coast; its water part is exact.
"""

import numpy as np
import pytest

import oceanreach as orc

H = 0.02
GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(50, 50)).with_land(lambda X, Y: X > 0.5)
# Measured (default preset): arrival error 0.10, 0.15 and 0.10 cells for the three starts; the
# start at the domain's edge 0.13 cells. Tolerance 1.5 × 0.15 cells.
TOL = 1.5 * 0.15 * H


@pytest.mark.parametrize("sx", [0.49, 0.48, 0.45])
def test_start_half_a_cell_from_the_coast(sx):
    r = orc.plan(orc.flows.Uniform(), GRID, start=(sx, 0.5), goal=(0.1, 0.5), speed=1.0)
    assert abs(r.arrival_time - (sx - 0.1)) <= TOL
    assert r.info["reach"].disc.tau == pytest.approx(2 * H)  # the two-cell floor
    assert all(GRID.is_water(x, y) for x, y in r.xy)


def test_start_at_the_domain_edge():
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(50, 50))
    r = orc.plan(orc.flows.Uniform(), grid, start=(0.005, 0.5), goal=(0.9, 0.5), speed=1.0)
    assert abs(r.arrival_time - 0.895) <= TOL
    assert np.all(r.xy[:, 0] >= 0.0)

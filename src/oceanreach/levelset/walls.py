"""Where the stencils meet the coast: how far each cell's stencil may reach along each axis.

The coast closes faces (:class:`~oceanreach.coast.Coast`); a cell's stencil along an axis may use
the neighbours up to the first closed face on each side. ``reach_codes`` packs, for every padded
cell, the number of usable neighbours (0–3) west, east, south and north into one byte; a cell
with fewer than the scheme's stencil on some side is a *wall cell*. The kernels update the band's
wall cells apart (:mod:`oceanreach.levelset.kernels`): the missing neighbours are extrapolated
from the cell's own side, which solves Eq. (3) up to the coast with one-sided differences and
takes nothing from the water beyond it.

Why extrapolation and not a mirror (zero gradient): a zero-gradient wall forces the front to meet
the coast at a right angle and drops the current's component across it, so that along a coast the
front runs at ``F + V_t`` where a vehicle can reach only ``V_t + √(F² − V_n²)``. One-sided
differences keep both, and in a region the straight paths of a uniform current stay inside (a
half-plane, a straight channel) the free solution they continue *is* the constrained one. The
exception is a channel one cell wide, where the front cannot tilt across the channel: there the
normal speed is reduced to ``√(F² − V_n²)``, the speed along the channel of a vehicle that holds
its place across it.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset.kernels import GHOST

__all__ = ["WALL_CLEAR", "blocked_sums", "padded_fractions", "reach_codes", "wall_cells"]

#: the code of a cell whose stencil of radius 3 is free on every side
WALL_CLEAR = 0xFF


def reach_codes(coast) -> np.ndarray:
    """Padded uint8 codes ``W | E << 2 | S << 4 | N << 6``: for each water cell, how many of its
    next three neighbours on each side its stencil may use (0 for land and ghost cells)."""
    ny, nx = coast.land.shape
    g = GHOST
    ox = np.zeros((ny + 2 * g, nx + 2 * g + 1), dtype=np.bool_)
    oy = np.zeros((ny + 2 * g + 1, nx + 2 * g), dtype=np.bool_)
    ox[g:-g, g:-g] = coast.open_x
    oy[g:-g, g:-g] = coast.open_y
    water = np.zeros((ny + 2 * g, nx + 2 * g), dtype=np.bool_)
    water[g:-g, g:-g] = ~coast.land
    return _codes(ox, oy, water)


def padded_fractions(coast) -> np.ndarray:
    """:attr:`Coast.fractions` on the padded cells (4, NY, NX): where the coast lies beyond each
    closed face, as a fraction of the way to the next centre (0.5 off the grid)."""
    ny, nx = coast.land.shape
    g = GHOST
    out = np.full((4, ny + 2 * g, nx + 2 * g), 0.5)
    out[:, g:-g, g:-g] = coast.fractions
    return out


def blocked_sums(coast) -> np.ndarray:
    """Box sums (NY + 1, NX + 1) over the padded cells of the *blocked* ones: land, or water with
    a closed face towards another cell of the domain. A straight path between two cell centres
    whose box holds none is in the water (:func:`oceanreach.levelset.band.sees` is asked only
    otherwise)."""
    ny, nx = coast.land.shape
    g = GHOST
    blocked = coast.land.copy()
    inner_x = ~coast.open_x[:, 1:-1]  # the faces between cells (j, i) and (j, i + 1)
    blocked[:, :-1] |= inner_x
    blocked[:, 1:] |= inner_x
    inner_y = ~coast.open_y[1:-1, :]
    blocked[:-1, :] |= inner_y
    blocked[1:, :] |= inner_y
    padded = np.zeros((ny + 2 * g, nx + 2 * g), dtype=np.int64)
    padded[g:-g, g:-g] = blocked
    out = np.zeros((ny + 2 * g + 1, nx + 2 * g + 1), dtype=np.int64)
    out[1:, 1:] = padded.cumsum(0).cumsum(1)
    return out


@nb.njit(cache=True)
def _codes(ox, oy, water):  # pragma: no cover - compiled
    NY, NX = water.shape
    out = np.zeros((NY, NX), dtype=np.uint8)
    for J in range(NY):
        for I in range(NX):
            if not water[J, I]:
                continue
            w = 0
            while w < 3 and ox[J, I - w]:  # face I - w is the west face of cell I - w
                w += 1
            e = 0
            while e < 3 and ox[J, I + 1 + e]:
                e += 1
            s = 0
            while s < 3 and oy[J - s, I]:
                s += 1
            n = 0
            while n < 3 and oy[J + 1 + n, I]:
                n += 1
            out[J, I] = w | (e << 2) | (s << 4) | (n << 6)
    return out


@nb.njit(cache=True)
def wall_cells(spans, codes, radius):  # pragma: no cover - compiled
    """The band's cells whose stencil of ``radius`` cells is cut on some side: ``(cells (n, 2),
    their codes (n,))``, in the order of the spans."""
    n = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            c = codes[J, I]
            if (c & 3) < radius or ((c >> 2) & 3) < radius or ((c >> 4) & 3) < radius \
                    or ((c >> 6) & 3) < radius:
                n += 1
    cells = np.empty((n, 2), dtype=np.int64)
    out = np.empty(n, dtype=np.int64)
    m = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            c = codes[J, I]
            if (c & 3) < radius or ((c >> 2) & 3) < radius or ((c >> 4) & 3) < radius \
                    or ((c >> 6) & 3) < radius:
                cells[m, 0] = J
                cells[m, 1] = I
                out[m] = c
                m += 1
    return cells, out

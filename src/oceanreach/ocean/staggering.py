"""The C-grid staggering on top of :class:`oceanreach.grid.Grid`.

``u`` lives on the x-faces, shape ``(ny, nx + 1)``, at ``(grid.xf[i], grid.yc[j])``; ``v`` on
the y-faces, shape ``(ny + 1, nx)``, at ``(grid.xc[i], grid.yf[j])``; the pressure at the cell
centres, shape ``(ny, nx)``.

Both velocity components are handled by the same code through a :class:`Frame`: the component
``q`` normal to its faces, laid out as ``(m, n + 1)`` (``u`` itself, or ``v.T``), with the cell
mask, spacings and sides seen in that orientation. Each face is classified:

- ``FIXED``: its value is known (a wall, an inflow, a face touching land);
- ``UNKNOWN``: between two water cells, advanced by the momentum equation;
- ``OUTFLOW``: on an outflow side, extrapolated from inside and corrected by the projection.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oceanreach.grid import Grid
from oceanreach.ocean.boundaries import Boundaries, Boundary

__all__ = ["FIXED", "OUTFLOW", "UNKNOWN", "Frame", "frames"]

FIXED, UNKNOWN, OUTFLOW = 0, 1, 2


@dataclass(frozen=True, kw_only=True, eq=False)
class Frame:
    """One velocity component in its own orientation (see the module docstring).

    Attributes
    ----------
    water : bool array, shape (m, n)
        Water cells, ``grid.water`` for u and ``grid.water.T`` for v.
    hn, ht : float
        Spacing along the component (normal to its faces) and across it.
    lo, hi, tlo, thi : Boundary
        Sides crossed by the component (west/east for u) and sides along it (south/north for u).
    kind : int array, shape (m, n + 1)
        ``FIXED``, ``UNKNOWN`` or ``OUTFLOW`` per face.
    fixed : float array, shape (m, n + 1)
        The known face values (zero elsewhere).
    index : int array, shape (m, n + 1)
        Running number of each ``UNKNOWN`` face (row-major), -1 elsewhere.
    """

    water: np.ndarray
    hn: float
    ht: float
    lo: Boundary
    hi: Boundary
    tlo: Boundary
    thi: Boundary
    kind: np.ndarray
    fixed: np.ndarray
    index: np.ndarray

    @property
    def n_unknown(self) -> int:
        """Number of faces advanced by the momentum equation."""
        return int(np.count_nonzero(self.kind == UNKNOWN))

    def solid_face(self) -> np.ndarray:
        """Faces with land on both sides, shape (m, n + 1): no-slip ghosts for neighbours."""
        m, n = self.water.shape
        land = ~self.water
        solid = np.zeros((m, n + 1), dtype=bool)
        solid[:, 1:n] = land[:, :-1] & land[:, 1:]
        solid[:, 0] = land[:, 0]
        solid[:, n] = land[:, -1]
        return solid


def _frame(water: np.ndarray, hn: float, ht: float, s: np.ndarray, sides: tuple) -> Frame:
    lo, hi, tlo, thi = sides
    m, n = water.shape
    kind = np.full((m, n + 1), FIXED, dtype=np.int8)
    kind[:, 1:n][water[:, :-1] & water[:, 1:]] = UNKNOWN
    fixed = np.zeros((m, n + 1))
    for col, cell, side, sign in ((0, 0, lo, 1.0), (n, n - 1, hi, -1.0)):
        wet = water[:, cell]
        if side.kind == "outflow":
            kind[wet, col] = OUTFLOW
        elif side.kind == "inflow":
            # the profile is the inward speed: +q on the low side, -q on the high side
            fixed[:, col] = np.where(wet, sign * side.inflow_speed(s), 0.0)
    index = np.full((m, n + 1), -1, dtype=np.int64)
    index[kind == UNKNOWN] = np.arange(np.count_nonzero(kind == UNKNOWN))
    return Frame(water=water, hn=hn, ht=ht, lo=lo, hi=hi, tlo=tlo, thi=thi, kind=kind, fixed=fixed,
                 index=index)


def frames(grid: Grid, boundaries: Boundaries) -> tuple[Frame, Frame]:
    """The frames of ``u`` (as is) and of ``v`` (transposed, ``v.T``) on ``grid``."""
    b = boundaries
    fu = _frame(grid.water, grid.dx, grid.dy, grid.yc, (b.west, b.east, b.south, b.north))
    fv = _frame(grid.water.T, grid.dy, grid.dx, grid.xc, (b.south, b.north, b.west, b.east))
    return fu, fv

"""The arrival-time field seen from a point: values and gradients that never reach across land.

The backtracking follows ``∇T`` (Eq. 8). At cell centres the gradient is a difference along each
axis; at a point between centres it is the bilinear mean of the four centres around it. Both
would take values from across a sandbar or a headland thinner than a cell (where the front came
from elsewhere, and later), so here:

* a difference uses a neighbour only across an open face (:class:`~oceanreach.coast.Coast`): one
  sided next to the coast, or where the two one-sided slopes disagree (a kink, where optimal
  routes meet: upwind, towards the earlier neighbour), and zero across a channel one cell wide;
* the mean at a point weights only the centres the straight segment from the point reaches
  without crossing the coast, and that were reached.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.coast import clear_one

__all__ = ["axis_gradient", "sample"]


@nb.njit(cache=True)
def _gradient_rows(T, h, open_, out):  # pragma: no cover - compiled
    # the derivative of T along the rows; open_[a, b] tells whether the face between columns
    # b - 1 and b of row a is open (shape (rows, columns + 1))
    nan = np.nan
    for a in range(T.shape[0]):
        n = T.shape[1]
        for b in range(n):
            c = T[a, b]
            tm = T[a, b - 1] if b > 0 and open_[a, b] else nan
            tp = T[a, b + 1] if b < n - 1 and open_[a, b + 1] else nan
            dm = (c - tm) / h
            dp = (tp - c) / h
            if np.isnan(dp):
                g = dm
            elif np.isnan(dm):
                g = dp
            elif abs(dp - dm) > 0.5 * max(abs(dp), abs(dm)):  # a kink: one-sided, upwind
                g = dm if tm <= tp else dp
            else:
                g = 0.5 * (dm + dp)
            if np.isnan(tm) and np.isnan(tp) and np.isfinite(c):
                g = 0.0
            out[a, b] = g


def axis_gradient(T: np.ndarray, grid) -> tuple[np.ndarray, np.ndarray]:
    """``(∂T/∂x, ∂T/∂y)`` at the cell centres, shapes (ny, nx); NaN where T is unknown."""
    T = np.ascontiguousarray(T, dtype=float)
    coast = grid.coast
    gx = np.empty_like(T)
    gy = np.empty_like(T)
    _gradient_rows(T, float(grid.dx), coast.open_x, gx)
    gyt = np.empty_like(T.T)
    _gradient_rows(np.ascontiguousarray(T.T), float(grid.dy), np.ascontiguousarray(coast.open_y.T), gyt)
    gy[:] = gyt.T
    return gx, gy


@nb.njit(cache=True)
def sample(T, gx, gy, j0, i0, px, py, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """``(T, ∂T/∂x, ∂T/∂y)`` at the point: the bilinear mean over the four centres around it
    of those reached and in sight across the water (NaN when none is). The fields hold the
    grid's cells from ``(j0, i0)`` on (a block; the point's four centres must be in it)."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    fx = min(max((px - x0) / dx - 0.5, 0.0), nx - 1.0)
    fy = min(max((py - y0) / dy - 0.5, 0.0), ny - 1.0)
    i = min(int(fx), nx - 2)
    j = min(int(fy), ny - 2)
    tx = fx - i
    ty = fy - j
    near = _near_coast(ptr, nx, j, i)
    num_t = 0.0
    num_x = 0.0
    num_y = 0.0
    den = 0.0
    for q in range(4):
        a = q % 2
        b = q // 2
        w = (tx if a else 1.0 - tx) * (ty if b else 1.0 - ty)
        if w <= 0.0:
            continue
        jj = j + b
        ii = i + a
        if not (0 <= jj - j0 < T.shape[0] and 0 <= ii - i0 < T.shape[1]):
            continue
        t = T[jj - j0, ii - i0]
        ux = gx[jj - j0, ii - i0]
        uy = gy[jj - j0, ii - i0]
        if not np.isfinite(t) or not np.isfinite(ux) or not np.isfinite(uy):
            continue
        cx = x0 + (ii + 0.5) * dx
        cy = y0 + (jj + 0.5) * dy
        if near and not clear_one(px, py, cx, cy, edges, ptr, idx, land, geom):
            continue
        num_t += w * t
        num_x += w * ux
        num_y += w * uy
        den += w
    if den <= 1e-12:
        return np.nan, np.nan, np.nan
    return num_t / den, num_x / den, num_y / den


@nb.njit(cache=True, inline="always")
def _near_coast(ptr, nx, j, i):  # pragma: no cover - compiled
    # whether a coast edge meets the block of cells (j..j+1, i..i+1)
    for b in range(2):
        for a in range(2):
            c = (j + b) * nx + i + a
            if ptr[c] != ptr[c + 1]:
                return True
    return False

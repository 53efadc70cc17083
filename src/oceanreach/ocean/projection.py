"""The pressure projection: a discrete divergence, a gradient and the Poisson matrix ``D G``.

``G`` maps cell-centre pressures to the faces that are free to change (``UNKNOWN`` and
``OUTFLOW``), ``D`` maps those faces to the cell divergence, so the Poisson matrix ``D G`` is
exactly the divergence of the correction: after ``q -= dt G phi`` with ``D G phi = div(q*) / dt``
the discrete divergence is zero to round-off. An outflow face sees ``p = 0`` half a cell away
(Dirichlet); walls, inflow and land are Neumann. A water basin with no outflow has a pressure
defined up to a constant: one cell per basin is pinned to zero, and the mean of the right-hand
side over the basin is removed (the compatibility condition, exact up to round-off when the
prescribed boundary fluxes balance).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.ndimage as ndi
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from oceanreach.grid import Grid
from oceanreach.ocean.staggering import OUTFLOW, UNKNOWN, Frame

__all__ = ["Projection", "divergence", "factorise"]


def factorise(A: sp.spmatrix):
    """The sparse LU factors of ``A`` (``splu``), with the column ordering for matrices of
    symmetric structure: minimum degree on ``Aᵀ + A``. Measured on the strait's 37 000 unknowns,
    its factors hold 35 % fewer entries than with SuperLU's default (COLAMD) and a solve takes
    2.6 (Helmholtz) and 1.8 (Poisson) times less time."""
    return spla.splu(sp.csc_matrix(A), permc_spec="MMD_AT_PLUS_A")


def divergence(grid: Grid, u: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Cell divergence ``u_x + v_y``, shape (ny, nx), 1 / time (zero on land)."""
    div = (u[:, 1:] - u[:, :-1]) / grid.dx + (v[1:] - v[:-1]) / grid.dy
    return np.where(grid.water, div, 0.0)


def _operators(frame: Frame, cells: np.ndarray, n_cells: int):
    """``G`` (free faces x cells) and ``D`` (cells x free faces) of one component."""
    n1 = frame.kind.shape[1]
    jj, ii = np.nonzero((frame.kind == UNKNOWN) | (frame.kind == OUTFLOW))
    face = np.arange(jj.size)
    g_rows, g_cols, g_vals, d_rows, d_cols, d_vals = [], [], [], [], [], []
    for di, sign in ((-1, -1.0), (0, 1.0)):  # the cells below (i - 1) and above (i) the face
        c = ii + di
        inside = (c >= 0) & (c < n1 - 1)
        cc = np.clip(c, 0, n1 - 2)
        wet = inside & frame.water[jj, cc]
        # an outflow face is half a cell from its cell, with p = 0 on the face
        h = np.where(frame.kind[jj, ii] == OUTFLOW, 0.5 * frame.hn, frame.hn)
        g_rows.append(face[wet])
        g_cols.append(cells[jj, cc][wet])
        g_vals.append(sign / h[wet])
        d_rows.append(cells[jj, cc][wet])
        d_cols.append(face[wet])
        d_vals.append(np.full(wet.sum(), -sign / frame.hn))
    cat = np.concatenate
    G = sp.csr_matrix((cat(g_vals), (cat(g_rows), cat(g_cols))), shape=(face.size, n_cells))
    D = sp.csr_matrix((cat(d_vals), (cat(d_rows), cat(d_cols))), shape=(n_cells, face.size))
    return (jj, ii), G, D


@dataclass(frozen=True, kw_only=True, eq=False)
class Projection:
    """Factorised pressure projection on a grid (built once, reused every step).

    Use :meth:`build`; then :meth:`gradient` and :meth:`project`.
    """

    grid: Grid
    cells: np.ndarray  # (ny, nx) running number of each water cell, -1 on land
    faces: tuple  # ((j, i) of the free u faces, (j, i) of the free v faces in the v frame)
    G: tuple  # (G_u, G_v) sparse gradients
    basins: list  # per closed basin: the cell numbers (mean removal of the rhs)
    solve: object  # the factorised Poisson matrix

    @classmethod
    def build(cls, grid: Grid, fu: Frame, fv: Frame) -> Projection:
        """Assemble and factorise ``D G`` for the frames of u and v."""
        cells = np.full(grid.water.shape, -1, dtype=np.int64)
        n_cells = int(grid.water.sum())
        cells[grid.water] = np.arange(n_cells)
        face_u, Gu, Du = _operators(fu, cells, n_cells)
        face_v, Gv, Dv = _operators(fv, cells.T, n_cells)
        A = (Du @ Gu + Dv @ Gv).tolil()
        # basins that touch no outflow face: singular Neumann problems, pin one cell each
        labels, n_basins = ndi.label(grid.water)
        open_cells = np.zeros(n_cells, dtype=bool)
        for frame, face, cell_map in ((fu, face_u, cells), (fv, face_v, cells.T)):
            jj, ii = face
            out = frame.kind[jj, ii] == OUTFLOW
            col = np.where(ii[out] == 0, 0, ii[out] - 1)
            open_cells[cell_map[jj[out], col]] = True
        basins = []
        for label in range(1, n_basins + 1):
            members = cells[labels == label]
            if not open_cells[members].any():
                pin = members.min()
                A[pin, :] = 0.0
                A[pin, pin] = 1.0
                basins.append(members)
        solve = factorise(A).solve
        return cls(grid=grid, cells=cells, faces=(face_u, face_v), G=(Gu, Gv), basins=basins,
                   solve=solve)

    def gradient(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Pressure gradient on the free faces: (u faces, v faces in the v frame), p / length."""
        flat = p[self.grid.water]
        return self.G[0] @ flat, self.G[1] @ flat

    def project(self, u: np.ndarray, v: np.ndarray, dt: float):
        """Make ``(u, v)`` discretely divergence-free.

        Parameters
        ----------
        u, v : ndarray, shapes (ny, nx + 1) and (ny + 1, nx)
            The predicted velocity (all faces, known values in place).
        dt : float
            The time step (time units).

        Returns
        -------
        u, v : ndarray
            The projected velocity (new arrays).
        phi : ndarray, shape (ny, nx)
            The pressure increment, ``D G phi = div(u, v) / dt`` (zero on land).
        """
        rhs = divergence(self.grid, u, v)[self.grid.water] / dt
        for members in self.basins:
            rhs[members] -= rhs[members].mean()
            rhs[members.min()] = 0.0
        phi_flat = self.solve(rhs)
        gu, gv = self.G[0] @ phi_flat, self.G[1] @ phi_flat
        u, vt = u.copy(), v.T.copy()
        (ju, iu), (jv, iv) = self.faces
        u[ju, iu] -= dt * gu
        vt[jv, iv] -= dt * gv
        phi = np.zeros(self.grid.water.shape)
        phi[self.grid.water] = phi_flat
        return u, vt.T, phi

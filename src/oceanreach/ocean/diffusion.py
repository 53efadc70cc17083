"""Second-order central diffusion of a C-grid velocity component, as a sparse matrix.

The five-point Laplacian of ``q`` at its ``UNKNOWN`` faces is ``L @ q[unknown] + b``: ``L``
couples unknown faces, ``b`` carries the known neighbours (walls, inflow, moving lids).
Across a side the tangential ghost value is ``sign * q_inside + offset``
(:attr:`Boundary.tangential_ghost`): ``-q + 2 U_wall`` on a no-slip wall, ``q`` on a free-slip
wall or an outflow. An outflow face in the normal direction equals its inside neighbour
(zero gradient). Faces with land on both sides act as no-slip walls at rest.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from oceanreach.ocean.staggering import OUTFLOW, UNKNOWN, Frame

__all__ = ["laplacian", "order"]

order = 2  # truncation order of the interior stencil (measured in tests/unit/ocean)


def laplacian(frame: Frame) -> tuple[sp.csr_matrix, np.ndarray]:
    """The discrete Laplacian on the unknown faces of one component.

    Parameters
    ----------
    frame : Frame
        The component (``u``, or ``v`` transposed).

    Returns
    -------
    L : scipy.sparse.csr_matrix, shape (N, N)
        ``N = frame.n_unknown``; units 1 / length².
    b : ndarray, shape (N,)
        Contribution of the known face values (velocity / length²).
    """
    kind, index, fixed = frame.kind, frame.index, frame.fixed
    m = kind.shape[0]
    jj, ii = np.nonzero(kind == UNKNOWN)
    row = index[jj, ii]
    diag = np.zeros(row.size)
    b = np.zeros(row.size)
    rows, cols, vals = [], [], []

    # along the component: the neighbours i +- 1 always exist for an unknown (interior) face
    wn = 1.0 / frame.hn**2
    for di in (-1, 1):
        nk = kind[jj, ii + di]
        diag -= wn
        inner = nk == UNKNOWN
        rows.append(row[inner])
        cols.append(index[jj, ii + di][inner])
        vals.append(np.full(inner.sum(), wn))
        diag += np.where(nk == OUTFLOW, wn, 0.0)  # zero gradient: the neighbour is this face
        b += np.where((nk != UNKNOWN) & (nk != OUTFLOW), wn * fixed[jj, ii + di], 0.0)

    # across the component: neighbours j +- 1, or a ghost across a side or a land wall
    wt = 1.0 / frame.ht**2
    solid = frame.solid_face()
    for dj, side in ((-1, frame.tlo), (1, frame.thi)):
        diag -= wt
        nj = jj + dj
        outside = (nj < 0) | (nj >= m)
        njc = np.clip(nj, 0, m - 1)
        nk = np.where(outside, -1, kind[njc, ii])
        inner = nk == UNKNOWN
        rows.append(row[inner])
        cols.append(index[njc, ii][inner])
        vals.append(np.full(inner.sum(), wt))
        sign, offset = side.tangential_ghost
        diag += np.where(outside, sign * wt, 0.0)
        b += np.where(outside, offset * wt, 0.0)
        # a land face on the other side: a no-slip wall half-way; a corner face: its value (0)
        diag -= np.where(~outside & ~inner & solid[njc, ii], wt, 0.0)

    rows.append(row)
    cols.append(row)
    vals.append(diag)
    size = row.size
    L = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))), shape=(size, size)
    )
    return L, b

"""TVD advection of a C-grid velocity component with the monotonised-central (MC) limiter.

The momentum flux divergence ``-(d(q q)/dn + d(w q)/dt)`` of Eq. (23) is computed in flux form
on the control volume of each ``q`` face: the advecting velocity at a flux point is the mean of
the two neighbouring face velocities (central), the advected ``q`` is reconstructed from the
upwind side with the MC-limited slope (van Leer, 1977):

    s_i = minmod(2 (q_i - q_{i-1}), (q_{i+1} - q_{i-1}) / 2, 2 (q_{i+1} - q_i)).

Second order where the field is smooth and monotone, first order at extrema (the limiter).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.ocean.staggering import Frame

__all__ = ["advection", "mc_slope", "order"]

order = 2  # away from extrema, where the MC limiter clips the slope to first order


_jit = nb.njit(cache=True, nogil=True)


def mc_slope(qm: np.ndarray, q: np.ndarray, qp: np.ndarray) -> np.ndarray:
    """MC-limited slope (per cell, same units as ``q``) from the values at i-1, i, i+1."""
    a, c = q - qm, qp - q
    s = np.minimum(np.minimum(2.0 * np.abs(a), 2.0 * np.abs(c)), 0.5 * np.abs(a + c))
    return np.where(a * c > 0.0, np.sign(a) * s, 0.0)


@_jit
def _mc(qm, q, qp):  # pragma: no cover - compiled; the scalar form of mc_slope
    a = q - qm
    c = qp - q
    if a * c <= 0.0:
        return 0.0
    s = min(2.0 * abs(a), 2.0 * abs(c), 0.5 * abs(a + c))
    return s if a > 0.0 else -s


@_jit
def _upwind(vel, lo, slo, hi, shi):  # pragma: no cover - compiled
    # the face value reconstructed from the upwind side: ``lo`` below, ``hi`` above the face
    return lo + 0.5 * slo if vel > 0.0 else hi - 0.5 * shi


@_jit
def _tendency(q, w, hn, ht, sign_lo, off_lo, sign_hi, off_hi, out):  # pragma: no cover - compiled
    m, n1 = q.shape
    n = n1 - 1
    # along the component: fluxes at the cell centres, linear extrapolation past the ends
    slope = np.empty(n1)
    for j in range(m):
        for i in range(n1):
            qm = q[j, i - 1] if i > 0 else 2.0 * q[j, 0] - q[j, 1]
            qp = q[j, i + 1] if i < n else 2.0 * q[j, n] - q[j, n - 1]
            slope[i] = _mc(qm, q[j, i], qp)
        prev = 0.0
        for k in range(n):
            vel = 0.5 * (q[j, k] + q[j, k + 1])
            flux = vel * _upwind(vel, q[j, k], slope[k], q[j, k + 1], slope[k + 1])
            if k > 0:
                out[j, k] -= (flux - prev) / hn
            prev = flux
    # across the component: fluxes at the cell corners, wall ghosts past the sides
    prev = np.zeros(n1)
    for c in range(m + 1):  # the corners between rows c - 1 and c
        for i in range(1, n):
            r0 = _row(q, c - 2, i, m, sign_lo, off_lo, sign_hi, off_hi)
            r1 = _row(q, c - 1, i, m, sign_lo, off_lo, sign_hi, off_hi)
            r2 = _row(q, c, i, m, sign_lo, off_lo, sign_hi, off_hi)
            r3 = _row(q, c + 1, i, m, sign_lo, off_lo, sign_hi, off_hi)
            vel = 0.5 * (w[c, i - 1] + w[c, i])
            flux = vel * _upwind(vel, r1, _mc(r0, r1, r2), r2, _mc(r1, r2, r3))
            if c > 0:
                out[c - 1, i] -= (flux - prev[i]) / ht
            prev[i] = flux


@_jit
def _row(q, row, i, m, sign_lo, off_lo, sign_hi, off_hi):  # pragma: no cover - compiled
    # q at (row, i), rows past the sides being the wall ghosts mirrored across them
    if row < 0:
        return sign_lo * q[-row - 1, i] + off_lo
    if row >= m:
        return sign_hi * q[2 * m - row - 1, i] + off_hi
    return q[row, i]


def advection(frame: Frame, q: np.ndarray, w: np.ndarray) -> np.ndarray:
    """Advective tendency ``-(d(q²)/dn + d(w q)/dt)`` at every face of one component.

    Parameters
    ----------
    frame : Frame
        The component's frame (``u``, or ``v`` transposed).
    q : ndarray, shape (m, n + 1)
        The component on its faces, boundary values included (velocity).
    w : ndarray, shape (m + 1, n)
        The other component in the same frame (``v`` for u, ``u.T`` for v).

    Returns
    -------
    ndarray, shape (m, n + 1)
        The tendency (velocity / time); zero on the first and last columns (boundary faces).
    """
    out = np.zeros(q.shape)
    (s_lo, o_lo), (s_hi, o_hi) = frame.tlo.tangential_ghost, frame.thi.tangential_ghost
    _tendency(np.ascontiguousarray(q, dtype=float), np.ascontiguousarray(w, dtype=float),
              float(frame.hn), float(frame.ht), float(s_lo), float(o_lo), float(s_hi), float(o_hi),
              out)
    return out

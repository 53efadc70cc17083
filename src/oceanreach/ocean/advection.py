"""TVD advection of a C-grid velocity component with the monotonised-central (MC) limiter.

The momentum flux divergence ``-(d(q q)/dn + d(w q)/dt)`` of Eq. (23) is computed in flux form
on the control volume of each ``q`` face: the advecting velocity at a flux point is the mean of
the two neighbouring face velocities (central), the advected ``q`` is reconstructed from the
upwind side with the MC-limited slope (van Leer, 1977):

    s_i = minmod(2 (q_i - q_{i-1}), (q_{i+1} - q_{i-1}) / 2, 2 (q_{i+1} - q_i)).

Second order where the field is smooth and monotone, first order at extrema (the limiter).
"""

from __future__ import annotations

import numpy as np

from oceanreach.ocean.staggering import Frame

__all__ = ["advection", "mc_slope", "order"]

order = 2  # away from extrema, where the MC limiter clips the slope to first order


def mc_slope(qm: np.ndarray, q: np.ndarray, qp: np.ndarray) -> np.ndarray:
    """MC-limited slope (per cell, same units as ``q``) from the values at i-1, i, i+1."""
    a, c = q - qm, qp - q
    s = np.minimum(np.minimum(2.0 * np.abs(a), 2.0 * np.abs(c)), 0.5 * np.abs(a + c))
    return np.where(a * c > 0.0, np.sign(a) * s, 0.0)


def _upwind(vel: np.ndarray, lo: np.ndarray, slo: np.ndarray, hi: np.ndarray, shi: np.ndarray):
    """Face value reconstructed from the upwind side: ``lo`` below, ``hi`` above the face."""
    return np.where(vel > 0.0, lo + 0.5 * slo, hi - 0.5 * shi)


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
    out = np.zeros_like(q)

    # along the component: fluxes at the cell centres, linear extrapolation past the ends
    qx = np.concatenate([2 * q[:, :1] - q[:, 1:2], q, 2 * q[:, -1:] - q[:, -2:-1]], axis=1)
    slope = mc_slope(qx[:, :-2], qx[:, 1:-1], qx[:, 2:])  # (m, n + 1), one per face
    vel = 0.5 * (q[:, :-1] + q[:, 1:])  # (m, n)
    flux = vel * _upwind(vel, q[:, :-1], slope[:, :-1], q[:, 1:], slope[:, 1:])
    out[:, 1:-1] -= (flux[:, 1:] - flux[:, :-1]) / frame.hn

    # across the component: fluxes at the cell corners, wall ghosts past the sides
    ghost = []
    for side, rows in ((frame.tlo, q[1::-1]), (frame.thi, q[:-3:-1])):
        sign, offset = side.tangential_ghost
        ghost.append(sign * rows + offset)  # mirror images of the two rows next to the side, in order
    qy = np.concatenate([ghost[0], q, ghost[1]], axis=0)  # (m + 4, n + 1)
    slope = mc_slope(qy[:-2], qy[1:-1], qy[2:])  # rows -1 .. m, shape (m + 2, n + 1)
    vel = 0.5 * (w[:, :-1] + w[:, 1:])  # corners (m + 1, n - 1), interior columns only
    lo, hi = qy[1:-2, 1:-1], qy[2:-1, 1:-1]
    flux = vel * _upwind(vel, lo, slope[:-1, 1:-1], hi, slope[1:, 1:-1])
    out[:, 1:-1] -= (flux[1:] - flux[:-1]) / frame.ht
    return out

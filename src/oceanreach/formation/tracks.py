"""Where each candidate point of a follower's front is reached from, at earlier times.

The pattern optimisation can check the formation along the whole interval, not only at its
end: a candidate end point ``z`` of a short-term front is reached by one optimal segment, and
the vehicle's positions on it at the interval's intermediate times are what the search then
scores. These are the segments' positions for many candidates at once (vectorised), to guide
the search: the chosen points' segments are backtracked in full, and the search checks them
(:func:`oceanreach.formation.plan_formation`).

* On an exact front (the characteristics from the follower's position) a candidate's segment is
  the ray ending there, interpolated between the two neighbouring rays — exact.
* On a level-set front it is integrated backward from ``z`` with the heading ``∇T/|∇T|`` of
  the arrival-time field (Eq. 8, Heun's scheme, half a cell per step, each point projected back
  onto its isochrone and kept in water cells as the backtracking does) down to the start
  front's time, then along the start front's rays.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset.start import nearest_edges
from oceanreach.planning.backtrack import _bilinear_one, arrival_gradient, into_water_many

__all__ = ["disc_tracks", "field_tracks"]


def disc_tracks(disc, points, times) -> np.ndarray:
    """Positions (n, S, 2) at ``times`` (within the disc's span) on the rays of ``disc`` that
    end at ``points`` (n, 2), points of its front (as :meth:`StartFront.track`, for many
    points)."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    times = np.asarray(times, dtype=float).ravel()
    if pts.shape[0] == 0:
        return np.zeros((0, times.size, 2))
    M = disc.polygon.shape[0]
    k, w = nearest_edges(disc.polygon, pts)
    k1 = (k + 1) % M
    rays = (1.0 - w)[None, :, None] * disc.xs[:, k] + w[None, :, None] * disc.xs[:, k1]  # (nt, n, 2)
    rays[0] = disc.start
    tn = disc.times
    j = np.clip(np.searchsorted(tn, times, side="right") - 1, 0, tn.size - 2)
    f = np.clip((times - tn[j]) / (tn[j + 1] - tn[j]), 0.0, 1.0)
    out = (1.0 - f)[:, None, None] * rays[j] + f[:, None, None] * rays[j + 1]  # (S, n, 2)
    out[times >= tn[-1]] = pts  # on the front itself: the points (not their interpolation)
    return np.ascontiguousarray(out.transpose(1, 0, 2))


@nb.njit(cache=True)
def _bilinear_kernel(fields, x0, y0, dx, dy, nx, ny, x, y, out):  # pragma: no cover - compiled
    # out[q, p]: field q at point p, the finite corners weighted (NaN where none), as the
    # backtracking interpolates at one point
    for p in range(x.size):
        fx = min(max((x[p] - x0) / dx - 0.5, 0.0), nx - 1.0)
        fy = min(max((y[p] - y0) / dy - 0.5, 0.0), ny - 1.0)
        i = min(int(fx), nx - 2)
        j = min(int(fy), ny - 2)
        for q in range(len(fields)):
            out[q, p] = _bilinear_one(fields[q], j, i, fx - i, fy - j)


def _bilinear(grid, fields, x, y):
    # cell-centred fields at many points, weighting the finite corners only (NaN where none)
    x = np.ascontiguousarray(x, dtype=float)
    y = np.ascontiguousarray(y, dtype=float)
    out = np.empty((len(fields), x.size))
    _bilinear_kernel(tuple(np.asarray(f, dtype=float) for f in fields), float(grid.x[0]),
                     float(grid.y[0]), float(grid.dx), float(grid.dy), int(grid.nx), int(grid.ny),
                     x.ravel(), y.ravel(), out)
    return [row.reshape(x.shape) for row in out]


def _onto(grid, T, gx, gy, p, t, cell):
    # as the backtracking does (Appendix A.2): each point projected onto the isochrone T = t
    # (by a cell at most), kept in the domain and in water cells
    Tp, ax, ay = _bilinear(grid, (T, gx, gy), p[:, 0], p[:, 1])
    g2 = ax * ax + ay * ay
    ok = np.isfinite(Tp) & np.isfinite(g2) & (g2 > 0)
    g2 = np.where(ok, g2, 1.0)
    move = np.where(ok[:, None], ((Tp - t) / g2)[:, None] * np.stack([ax, ay], 1), 0.0)
    size = np.hypot(move[:, 0], move[:, 1])
    move *= np.minimum(1.0, cell / np.maximum(size, 1e-300))[:, None]
    p = p - move
    np.clip(p[:, 0], grid.x[0], grid.x[1], out=p[:, 0])
    np.clip(p[:, 1], grid.y[0], grid.y[1], out=p[:, 1])
    if grid.land is not None:
        dry = np.flatnonzero(grid.dry(p[:, 0], p[:, 1]))
        if dry.size:
            p[dry] = into_water_many(grid, p[dry])
    return p


def field_tracks(result, points, t1: float, times) -> np.ndarray:
    """Positions (n, S, 2) at ``times`` (ascending, ``t0 <= times <= t1``) on the optimal
    segments of the solve ``result`` that end at ``points`` at ``t1``."""
    pts = np.asarray(points, dtype=float).reshape(-1, 2)
    times = np.asarray(times, dtype=float).ravel()
    n, S = pts.shape[0], times.size
    out = np.zeros((n, S, 2))
    if n == 0:
        return out
    grid, flow, F, disc = result.grid, result.flow, result.speed, result.disc
    T = np.asarray(result.arrival, dtype=float)
    gx, gy = arrival_gradient(result)  # (NaN where unknown: the interpolation skips those)
    cell = min(grid.dx, grid.dy)
    t_disc = disc.t0 + disc.tau
    vmax = flow.max_speed(result.t0, t1) or 0.0
    step = 0.5 * min(grid.dx, grid.dy) / (F + vmax)
    p = pts.copy()
    n_prev = np.zeros_like(p)

    def rhs(q, s):
        ax, ay = _bilinear(grid, (gx, gy), q[:, 0], q[:, 1])
        norm = np.hypot(ax, ay)
        good = np.isfinite(norm) & (norm > 0)
        nrm = np.where(good[:, None], np.stack([ax, ay], 1) / np.where(good, norm, 1.0)[:, None], n_prev)
        qx = np.clip(q[:, 0], grid.x[0], grid.x[1])
        qy = np.clip(q[:, 1], grid.y[0], grid.y[1])
        u, v = flow.velocity(qx, qy, s)
        vel = np.nan_to_num(np.stack([np.asarray(u, dtype=float), np.asarray(v, dtype=float)], 1))
        return -(F * nrm + vel), nrm

    # integrate from t1 down through the requested times that lie after the start front's time
    stops = sorted({float(s) for s in times if s >= t_disc} | {t_disc}, reverse=True)
    t = float(t1)
    at = {}
    for s_stop in stops:
        while t > s_stop + 1e-9 * step:
            h = min(step, t - s_stop)
            k1, n_prev = rhs(p, t)
            q = p + h * k1
            k2, _ = rhs(q, t - h)
            p = p + 0.5 * h * (k1 + k2)
            t -= h
            p = _onto(grid, T, gx, gy, p, t, cell)
        at[s_stop] = p.copy()
    early = times < t_disc
    for k, s in enumerate(times):
        if not early[k]:
            out[:, k] = pts if s >= t1 else at[float(s)]
    if early.any():  # inside the start front: the rays ending where the segments meet it
        out[:, early] = disc_tracks(disc, at[t_disc], times[early])
    return out

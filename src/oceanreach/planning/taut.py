"""Pulling a backtracked route taut: straight stretches where they are faster.

The backtracking follows ``∇T`` of a field that is accurate to a fraction of a cell; next to a
coast, and where it meets a headland it bends round, its points scatter about the optimal route
by that much. Wherever a straight stretch between two of its points lies in the water and is
quicker to fly (at constant heading, in the current at its middle) than the points between
them, it takes their place; a bend of the pulled route then moves onto a convex corner of the
coast nearby (:mod:`oceanreach.corners`) where the two stretches on either side are faster so.
In a uniform current the route becomes the exact shortest path through the coast's corners; in
a varying one it stays where the field put it unless a chord is faster. The result is flown
again as a whole and kept only if it arrives earlier.
"""

from __future__ import annotations

import itertools

import numpy as np

__all__ = ["pulled_taut"]


def _legs(a: np.ndarray, b: np.ndarray, u: np.ndarray, v: np.ndarray, speed: float) -> np.ndarray:
    # time of the straight legs a → b at constant heading in the currents (u, v); inf where the
    # current is too strong across a leg to hold it
    d = b - a
    L = np.hypot(d[:, 0], d[:, 1])
    with np.errstate(invalid="ignore", divide="ignore"):
        du = (d[:, 0] * u + d[:, 1] * v) / L
        disc = speed * speed - (u * u + v * v) + du * du
        s = du + np.sqrt(np.where(disc >= 0, disc, np.nan))
        out = np.where((disc >= 0) & (s > 0), L / s, np.inf)
    return out


def pulled_taut(xy: np.ndarray, t: np.ndarray, flow, speed: float, coast, spacing: float,
                corners=None, window: int = 256, duration: float | None = None) -> np.ndarray:
    """The polyline with every run of points that a faster straight stretch in the water can
    replace so replaced (greedily from the start, each stretch at most ``window`` points long),
    its bends moved onto the coast's convex corners (``corners = (xy, out)``, see
    :func:`oceanreach.corners.convex_corners`) within ``4 × spacing`` where that is faster, the
    new stretches cut in pieces of about ``spacing`` and, when given, of at most about
    ``duration`` (each piece is flown at one heading: in a current that turns with the tide, a
    piece must be short in time as well as in length). ``t`` are the route's flown times;
    ``coast`` the grid's :class:`~oceanreach.coast.Coast`."""
    xy = np.asarray(xy, dtype=float)
    t = np.asarray(t, dtype=float)
    keep = _straightened(xy, t, flow, speed, coast, window)
    pts, ts = xy[keep].copy(), t[keep]
    if corners is not None and len(corners[0]) and len(pts) > 2:
        _onto_corners(pts, ts, flow, speed, coast, corners, 4.0 * spacing)
        # and straightened again between the corners (a bend moved onto a corner may leave the
        # points before or after it in line)
        again = _straightened(pts, ts, flow, speed, coast, window)
        pts, ts = pts[again], ts[again]
    out = [pts[0]]
    for (a, b), dt in zip(itertools.pairwise(pts), np.diff(ts), strict=True):
        m = max(int(np.ceil(np.hypot(*(b - a)) / spacing)), 1)
        if duration is not None and np.isfinite(dt):
            m = max(m, int(np.ceil(dt / duration)))
        out += [a + (b - a) * k / m for k in range(1, m)]
        out.append(b)
    return np.array(out)


def _onto_corners(pts, ts, flow, speed, coast, corners, reach) -> None:
    # each bend of the pulled polyline onto the corner nearby that makes its two stretches
    # fastest, when they stay in the water (in place)
    from scipy.spatial import cKDTree

    cxy, cout = corners
    tree = cKDTree(cxy)
    for k in range(1, len(pts) - 1):
        near = tree.query_ball_point(pts[k], reach)
        if not near:
            continue
        cand = np.vstack([pts[k][None], cxy[near] + 1e-6 * reach * cout[near]])
        a = np.broadcast_to(pts[k - 1], cand.shape)
        b = np.broadcast_to(pts[k + 1], cand.shape)
        t1 = float(0.5 * (ts[k - 1] + ts[k]))
        t2 = float(0.5 * (ts[k] + ts[k + 1]))
        u1, v1 = flow.velocity(0.5 * (a[:, 0] + cand[:, 0]), 0.5 * (a[:, 1] + cand[:, 1]), t1)
        u2, v2 = flow.velocity(0.5 * (cand[:, 0] + b[:, 0]), 0.5 * (cand[:, 1] + b[:, 1]), t2)
        total = _legs(a, cand, np.asarray(u1, float), np.asarray(v1, float), speed) + \
            _legs(cand, b, np.asarray(u2, float), np.asarray(v2, float), speed)
        ok = coast.clear(a, cand) & coast.clear(cand, b)
        ok[0] = True
        total = np.where(ok, total, np.inf)
        best = int(np.argmin(total))
        if best > 0 and total[best] < total[0]:
            pts[k] = cand[best]


def _straightened(xy, t, flow, speed, coast, window) -> list:
    # the indices the greedy straightening keeps
    n = len(xy)
    keep = [0]
    i = 0
    while i < n - 1:
        j = np.arange(i + 2, min(i + window, n - 1) + 1)
        best = i + 1
        if j.size:
            a = np.broadcast_to(xy[i], (j.size, 2))
            mid = 0.5 * (a + xy[j])
            u = np.empty(j.size)
            v = np.empty(j.size)
            for g in range(0, j.size, 16):  # the current at the legs' middle times, 16 at a time
                sl = slice(g, g + 16)
                uu, vv = flow.velocity(mid[sl, 0], mid[sl, 1], float(np.mean(0.5 * (t[i] + t[j[sl]]))))
                u[sl], v[sl] = uu, vv
            legs = _legs(a, xy[j], u, v, speed)
            good = (legs < (t[j] - t[i]) * (1.0 - 1e-9)) & coast.clear(a, xy[j])
            if good.any():
                best = int(j[np.flatnonzero(good)[-1]])
        keep.append(best)
        i = best
    return keep

"""The pattern optimisation (Eq. 16–17): the exhaustive search over the followers' fronts.

Given the leader's position and, for each follower, the points of its discretised short-term
front, find the combination of one point per follower that minimises the score, among those
whose every pair of vehicles is between ``d_min`` and ``d_max`` apart (Remark 7). Points too
close to or too far from the leader are dropped first; the remaining combinations are
enumerated in blocks (vectorised), follower-to-follower bounds applied, and scored at once.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numba as nb
import numpy as np

__all__ = ["SearchResult", "search", "search_centre", "search_regular"]

#: combinations scored per vectorised block
BLOCK = 1_000_000


@dataclass(frozen=True, kw_only=True)
class SearchResult:
    """The best combination (``points`` (n_f, 2), ``score``), or ``points`` None when no
    combination satisfies the bounds; ``candidates`` per follower after the leader-distance
    pruning, ``combinations`` their product, ``feasible`` the combinations within the bounds
    that were scored (the compiled search's branch and bound skips some), wall time."""

    points: np.ndarray | None
    score: float
    candidates: tuple
    combinations: int
    feasible: int
    wall_s: float


def _pruned(centre, fronts, d_min, d_max, tracks=None, centre_track=None):
    """Each front's points within [d_min, d_max] of ``centre`` (the leader, or the group's
    centre) — at every sub-time when ``tracks`` are given — and their counts. Returns the
    centre (S, 2), the candidates (n_k, S, 2) (the last sub-time is the point itself) and the
    counts."""
    C = np.asarray(centre, dtype=float).reshape(1, 2)
    if tracks is None:
        tracks = [np.asarray(f, dtype=float).reshape(-1, 1, 2) for f in fronts]
    else:
        C = np.asarray(centre_track, dtype=float).reshape(-1, 2)
        tracks = [np.asarray(t, dtype=float) for t in tracks]
    cand = []
    for f in tracks:
        d = np.hypot(f[..., 0] - C[:, 0], f[..., 1] - C[:, 1])  # (n_k, S), n_k may be 0
        cand.append(f[np.all((d >= d_min) & (d <= d_max), axis=1)])
    return C, cand, tuple(int(c.shape[0]) for c in cand)


def _blocks(cand, d_min, d_max):
    # the combinations in vectorised blocks, follower-pair bounds applied at every sub-time:
    # (C, S, nf, 2) arrays
    counts = [c.shape[0] for c in cand]
    nf = len(cand)
    S = cand[0].shape[1]
    rest = int(np.prod(counts[1:], dtype=np.int64))
    step = max(1, BLOCK // max(rest * S, 1))
    for a0 in range(0, counts[0], step):
        a1 = min(a0 + step, counts[0])
        idx = np.indices((a1 - a0, *counts[1:])).reshape(nf, -1)
        idx[0] += a0
        P = np.stack([cand[k][idx[k]] for k in range(nf)], axis=2)
        ok = np.ones(P.shape[0], dtype=bool)
        for a in range(nf):
            for b in range(a + 1, nf):
                d = np.hypot(P[:, :, a, 0] - P[:, :, b, 0], P[:, :, a, 1] - P[:, :, b, 1])
                ok &= np.all((d >= d_min) & (d <= d_max), axis=1)
        if ok.any():
            yield P[ok]


def _scored(score, L, P):
    # the root mean square of the score over the sub-times of each combination P (C, S, nf, 2)
    V = np.concatenate([np.broadcast_to(L[None, :, None, :], (P.shape[0], P.shape[1], 1, 2)), P], axis=2)
    g = np.asarray(score(V), dtype=float).reshape(P.shape[0], P.shape[1])
    return np.sqrt(np.mean(g * g, axis=1))


def search(score, leader, fronts, d_min: float = 0.0, d_max: float = np.inf, *, keep=None,
           tie: float = 0.0, tracks=None, leader_track=None) -> SearchResult:
    """Minimise ``score([leader, z_1, …, z_nf])`` over ``z_k ∈ fronts[k]`` subject to
    ``d_min ≤ |p − q| ≤ d_max`` for every pair of vehicles.

    Scores are invariant to rotations of the pattern, so many combinations score within the
    fronts' resolution of the best. With ``keep`` (nf, 2), the followers' present offsets from
    the leader, the combination returned is, among those within ``tie`` of the best score, the
    one whose offsets change least (the formation is not turned for nothing).

    With ``tracks`` (one (n_k, S, 2) array per front: each point's positions at S sub-times of
    the interval, the last being the point) and ``leader_track`` (S, 2), the bounds hold at
    every sub-time and a combination's score is the root mean square of its score over them
    (large values weigh more than in the mean; and every sub-time counts, unlike the maximum,
    which the sub-time just after the interval's start, inherited, often sets).
    """
    wall0 = time.perf_counter()
    L, cand, counts = _pruned(leader, fronts, d_min, d_max, tracks, leader_track)
    nf = len(cand)
    total = int(np.prod(counts, dtype=np.int64)) if nf else 0
    if nf == 0 or min(counts) == 0:
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=0,
                            feasible=0, wall_s=time.perf_counter() - wall0)
    best, best_P, feasible = np.inf, None, 0
    for P in _blocks(cand, d_min, d_max):
        feasible += P.shape[0]
        g = _scored(score, L, P)
        k = int(np.argmin(g))
        if g[k] < best:
            best, best_P = float(g[k]), P[k].copy()
    if keep is not None and best_P is not None and tie > 0.0:
        ref = np.asarray(keep, dtype=float).reshape(nf, 2)
        change = np.inf
        for P in _blocks(cand, d_min, d_max):
            g = _scored(score, L, P)
            near = g <= best + tie
            if not near.any():
                continue
            Q = P[near][:, -1]
            c = np.sum(np.linalg.norm(Q - L[-1] - ref, axis=-1), axis=-1)
            k = int(np.argmin(c))
            if c[k] < change:
                change, best_P = float(c[k]), P[near][k].copy()
        best = float(_scored(score, L, best_P[None])[0])
    points = None if best_P is None else best_P[-1].copy()
    return SearchResult(points=points, score=best, candidates=counts, combinations=total,
                        feasible=feasible, wall_s=time.perf_counter() - wall0)


# ----------------------------------------------------------------------------- compiled path
@nb.njit(cache=True, nogil=True)
def _gamma(V, ls, la):
    # RegularPolygon's γ of the vertices V (m, 2): the same formulas as scores.gamma_side/angle
    m = V.shape[0]
    out = 0.0
    if ls > 0.0:
        dmax = 0.0
        prev = -1.0
        num = 0.0
        for k in range(m):
            j = (k + 1) % m
            d = np.hypot(V[j, 0] - V[k, 0], V[j, 1] - V[k, 1])
            if d > dmax:
                dmax = d
            if k > 0:
                num = max(num, abs(d - prev))
            prev = d
        out = max(out, ls * (num / dmax if dmax > 0.0 else 1.0))
    if la > 0.0:
        cx = 0.0
        cy = 0.0
        for k in range(m):
            cx += V[k, 0]
            cy += V[k, 1]
        cx /= m
        cy /= m
        rmax = 0.0
        num = 0.0
        prev = -1.0
        for k in range(m):
            r = np.hypot(V[k, 0] - cx, V[k, 1] - cy)
            if r > rmax:
                rmax = r
            if k > 0:
                num = max(num, abs(r - prev))
            prev = r
        out = max(out, la * (num / rmax if rmax > 0.0 else 1.0))
    return out


@nb.njit(cache=True, nogil=True, parallel=True)
def _scan(L, pts, start, count, d_min, d_max, ls, la, best_in, tie, keep, use_keep):
    """Every combination (one point per follower; ``pts[start[k]:start[k]+count[k]]`` are
    follower k's, each (S, 2): its positions at the S sub-times, the last its end point; ``L``
    (S, 2) the leader's), pair bounds applied at every sub-time, scored by the root mean
    square of γ over them. Pass 1 (``use_keep`` False): the least score and its combination. Pass 2: among
    combinations scoring ≤ best_in + tie, the one whose end offsets from the leader differ
    least from ``keep``. Returns (value, indices, feasible count).

    Branch and bound on the first two followers: every side is at most ``d_max``, so
    ``γ(s) ≥ λ_side |d(L, z1) − d(z1, z2)| / d_max`` at each sub-time s (so for their root
    mean square too); pairs (z1, z2) whose
    bound already exceeds the best score found (pass 1) or best_in + tie (pass 2) are not
    extended. The optimum is the same; the ``feasible`` count then counts only the
    combinations scored."""
    nf = count.shape[0]
    S = L.shape[0]
    n0 = count[0]
    n1 = count[1] if nf > 1 else 1
    rest = 1
    for k in range(2, nf):
        rest *= count[k]
    bound = ls > 0.0 and nf > 1 and np.isfinite(d_max)
    vals = np.full(n0, np.inf)
    gbest = np.full(n0, np.inf)
    args = np.zeros((n0, nf), dtype=np.int64)
    feas = np.zeros(n0, dtype=np.int64)
    for a in nb.prange(n0):
        V = np.empty((S, nf + 1, 2))
        dL1 = np.empty(S)
        for s in range(S):
            V[s, 0, 0] = L[s, 0]
            V[s, 0, 1] = L[s, 1]
            V[s, 1, 0] = pts[start[0] + a, s, 0]
            V[s, 1, 1] = pts[start[0] + a, s, 1]
            dL1[s] = np.hypot(V[s, 1, 0] - L[s, 0], V[s, 1, 1] - L[s, 1])
        idx = np.zeros(nf, dtype=np.int64)
        idx[0] = a
        for b in range(n1):
            if nf > 1:
                idx[1] = b
                ok = True
                lb = 0.0
                for s in range(S):
                    V[s, 2, 0] = pts[start[1] + b, s, 0]
                    V[s, 2, 1] = pts[start[1] + b, s, 1]
                    d12 = np.hypot(V[s, 2, 0] - V[s, 1, 0], V[s, 2, 1] - V[s, 1, 1])
                    if d12 < d_min or d12 > d_max:
                        ok = False
                        break
                    if bound:
                        e = ls * abs(dL1[s] - d12) / d_max
                        lb += e * e
                if not ok:
                    continue
                if bound:
                    limit = best_in + tie if use_keep else gbest[a]
                    if np.sqrt(lb / S) > limit:
                        continue
            for r in range(rest):
                q = r
                for k in range(nf - 1, 1, -1):
                    idx[k] = q % count[k]
                    q //= count[k]
                    for s in range(S):
                        V[s, k + 1, 0] = pts[start[k] + idx[k], s, 0]
                        V[s, k + 1, 1] = pts[start[k] + idx[k], s, 1]
                ok = True
                for s in range(S):
                    for i in range(1, nf + 1):
                        for j in range(max(i + 1, 3), nf + 1):
                            d = np.hypot(V[s, i, 0] - V[s, j, 0], V[s, i, 1] - V[s, j, 1])
                            if d < d_min or d > d_max:
                                ok = False
                                break
                        if not ok:
                            break
                    if not ok:
                        break
                if not ok:
                    continue
                feas[a] += 1
                g = 0.0
                for s in range(S):
                    e = _gamma(V[s], ls, la)
                    g += e * e
                g = np.sqrt(g / S)
                if g < gbest[a]:
                    gbest[a] = g
                if use_keep:
                    if g > best_in + tie:
                        continue
                    c = 0.0
                    for k in range(nf):
                        c += np.hypot(V[S - 1, k + 1, 0] - L[S - 1, 0] - keep[k, 0],
                                      V[S - 1, k + 1, 1] - L[S - 1, 1] - keep[k, 1])
                    g = c
                if g < vals[a]:
                    vals[a] = g
                    for k in range(nf):
                        args[a, k] = idx[k]
    a = int(np.argmin(vals))
    return vals[a], args[a], int(feas.sum())


def search_regular(score, leader, fronts, d_min=0.0, d_max=np.inf, *, keep=None, tie=0.0,
                   tracks=None, leader_track=None):
    """:func:`search` for :class:`~oceanreach.formation.scores.RegularPolygon`, compiled (the
    same result; tens of nanoseconds per combination and sub-time)."""
    wall0 = time.perf_counter()
    L, cand, counts = _pruned(leader, fronts, d_min, d_max, tracks, leader_track)
    total = int(np.prod(counts, dtype=np.int64)) if cand else 0
    if not cand or min(counts) == 0:
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=0,
                            feasible=0, wall_s=time.perf_counter() - wall0)
    pts = np.ascontiguousarray(np.concatenate(cand, axis=0))
    count = np.array(counts, dtype=np.int64)
    start = np.concatenate([[0], np.cumsum(count)[:-1]]).astype(np.int64)
    ls, la = float(score.lambda_side), float(score.lambda_angle)
    ref = np.zeros((len(cand), 2)) if keep is None else np.asarray(keep, dtype=float).reshape(-1, 2)
    L = np.ascontiguousarray(L)
    best, arg, feasible = _scan(L, pts, start, count, float(d_min), float(d_max), ls, la, 0.0, 0.0,
                                ref, False)
    if not np.isfinite(best):
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=total,
                            feasible=0, wall_s=time.perf_counter() - wall0)
    if keep is not None and tie > 0.0:
        _, arg, _ = _scan(L, pts, start, count, float(d_min), float(d_max), ls, la, best, tie, ref,
                          True)
    P = np.stack([cand[k][arg[k]] for k in range(len(cand))], axis=1)  # (S, nf, 2)
    V = np.concatenate([L[:, None, :], P], axis=1)
    g = np.asarray(score(V), dtype=float)
    g = float(np.sqrt(np.mean(g * g)))
    return SearchResult(points=P[-1].copy(), score=g, candidates=counts, combinations=total,
                        feasible=feasible, wall_s=time.perf_counter() - wall0)


def search_centre(score, centre, fronts, d_min=0.0, d_max=np.inf, *, tol, keep=None, tie=0.0):
    """The search of Remark 1: every vehicle's point is free, and the polygon's centroid must be
    within ``tol`` of ``centre``. For each combination of the first n − 1 vehicles the last
    one's point must lie within ``n·tol`` of ``n·centre − Σ z``; the nearest such point of its
    front is taken (a k-d tree), so the search grows as the product of n − 1 fronts only.
    ``d_min``/``d_max`` bound the distance of each vehicle from the centre and of every pair."""
    from scipy.spatial import cKDTree

    wall0 = time.perf_counter()
    C, cand, counts = _pruned(centre, fronts, d_min, d_max)
    C, cand = C[-1], [c[:, -1] for c in cand]
    n = len(cand)
    if n < 2 or min(counts) == 0:
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=0, feasible=0,
                            wall_s=time.perf_counter() - wall0)
    tree = cKDTree(cand[-1])
    idx = np.indices(counts[:-1]).reshape(n - 1, -1)
    P = np.stack([cand[k][idx[k]] for k in range(n - 1)], axis=1)  # (C, n-1, 2)
    need = n * C - P.sum(axis=1)
    dist, j = tree.query(need, distance_upper_bound=n * tol)
    ok = np.isfinite(dist)
    P = np.concatenate([P[ok], cand[-1][j[ok]][:, None, :]], axis=1)  # (C', n, 2)
    good = np.ones(P.shape[0], dtype=bool)
    for a in range(n):
        for b in range(a + 1, n):
            d = np.hypot(P[:, a, 0] - P[:, b, 0], P[:, a, 1] - P[:, b, 1])
            good &= (d >= d_min) & (d <= d_max)
    P = P[good]
    total = int(np.prod(counts, dtype=np.int64))
    if P.shape[0] == 0:
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=total, feasible=0,
                            wall_s=time.perf_counter() - wall0)
    g = np.asarray(score(P), dtype=float)
    k = int(np.argmin(g))
    best = float(g[k])
    if keep is not None and tie > 0.0:
        near = g <= best + tie
        c = np.sum(np.linalg.norm(P[near] - C - np.asarray(keep, dtype=float), axis=-1), axis=-1)
        k = int(np.flatnonzero(near)[int(np.argmin(c))])
    return SearchResult(points=P[k].copy(), score=float(g[k]), candidates=counts, combinations=total,
                        feasible=int(P.shape[0]), wall_s=time.perf_counter() - wall0)

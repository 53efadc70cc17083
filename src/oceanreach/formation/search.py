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

import numpy as np

__all__ = ["SearchResult", "search"]

#: combinations scored per vectorised block
BLOCK = 1_000_000


@dataclass(frozen=True, kw_only=True)
class SearchResult:
    """The best combination (``points`` (n_f, 2), ``score``), or ``points`` None when no
    combination satisfies the bounds; ``candidates`` per follower after the leader-distance
    pruning, ``combinations`` enumerated, ``feasible`` combinations scored, wall time."""

    points: np.ndarray | None
    score: float
    candidates: tuple
    combinations: int
    feasible: int
    wall_s: float


def _blocks(L, cand, d_min, d_max):
    # the combinations in vectorised blocks, follower-pair bounds applied: (C, nf, 2) arrays
    counts = [c.shape[0] for c in cand]
    nf = len(cand)
    rest = int(np.prod(counts[1:], dtype=np.int64))
    step = max(1, BLOCK // max(rest, 1))
    for a0 in range(0, counts[0], step):
        a1 = min(a0 + step, counts[0])
        idx = np.indices((a1 - a0, *counts[1:])).reshape(nf, -1)
        idx[0] += a0
        P = np.stack([cand[k][idx[k]] for k in range(nf)], axis=1)
        ok = np.ones(P.shape[0], dtype=bool)
        for a in range(nf):
            for b in range(a + 1, nf):
                d = np.hypot(P[:, a, 0] - P[:, b, 0], P[:, a, 1] - P[:, b, 1])
                ok &= (d >= d_min) & (d <= d_max)
        if ok.any():
            yield P[ok]


def search(score, leader, fronts, d_min: float = 0.0, d_max: float = np.inf, *, keep=None,
           tie: float = 0.0) -> SearchResult:
    """Minimise ``score([leader, z_1, …, z_nf])`` over ``z_k ∈ fronts[k]`` subject to
    ``d_min ≤ |p − q| ≤ d_max`` for every pair of vehicles.

    Scores are invariant to rotations of the pattern, so many combinations score within the
    fronts' resolution of the best. With ``keep`` (nf, 2), the followers' present offsets from
    the leader, the combination returned is, among those within ``tie`` of the best score, the
    one whose offsets change least (the formation is not turned for nothing).
    """
    wall0 = time.perf_counter()
    L = np.asarray(leader, dtype=float).reshape(2)
    cand = []
    for f in fronts:
        f = np.asarray(f, dtype=float).reshape(-1, 2)
        d = np.hypot(f[:, 0] - L[0], f[:, 1] - L[1])
        cand.append(f[(d >= d_min) & (d <= d_max)])
    counts = tuple(int(c.shape[0]) for c in cand)
    nf = len(cand)
    total = int(np.prod(counts, dtype=np.int64)) if nf else 0
    if nf == 0 or min(counts) == 0:
        return SearchResult(points=None, score=np.inf, candidates=counts, combinations=0,
                            feasible=0, wall_s=time.perf_counter() - wall0)
    best, best_pts, feasible = np.inf, None, 0
    for P in _blocks(L, cand, d_min, d_max):
        feasible += P.shape[0]
        V = np.concatenate([np.broadcast_to(L, (P.shape[0], 1, 2)), P], axis=1)
        g = np.asarray(score(V), dtype=float)
        k = int(np.argmin(g))
        if g[k] < best:
            best, best_pts = float(g[k]), P[k].copy()
    if keep is not None and best_pts is not None and tie > 0.0:
        ref = np.asarray(keep, dtype=float).reshape(nf, 2)
        change = np.inf
        for P in _blocks(L, cand, d_min, d_max):
            V = np.concatenate([np.broadcast_to(L, (P.shape[0], 1, 2)), P], axis=1)
            g = np.asarray(score(V), dtype=float)
            near = g <= best + tie
            if not near.any():
                continue
            Q = P[near]
            c = np.sum(np.linalg.norm(Q - L - ref, axis=-1), axis=-1)
            k = int(np.argmin(c))
            if c[k] < change:
                change, best_pts = float(c[k]), Q[k].copy()
        V = np.concatenate([L[None], best_pts], axis=0)
        best = float(np.asarray(score(V[None]), dtype=float)[0])
    return SearchResult(points=best_pts, score=best, candidates=counts, combinations=total,
                        feasible=feasible, wall_s=time.perf_counter() - wall0)

"""Exact minimum times among polygonal land in a uniform current.

In a uniform current ``U`` a vehicle of speed ``F`` that keeps a constant heading moves in a
straight line; to cover the displacement ``d`` it takes ``|d| / s(d̂)``, where the ground speed
along ``d̂`` is

    s(d̂) = d̂·U + √(F² − |U|² + (d̂·U)²)

(the heading ``h`` solves ``F h + U = s d̂``). For ``F > |U|`` this is a norm (asymmetric, but
convex: its unit ball is the disc of radius F about U, scaled); for ``F ≤ |U|`` only the
directions of a cone can be held (elsewhere the time is infinite), and since the set reachable
in a given time is still that disc, the triangle inequality holds as well. So the fastest path
from ``a`` to ``b`` avoiding polygons is a shortest path in that metric: a chain of straight
segments that bends only at the polygons' vertices. It is found exactly by Dijkstra's algorithm
on the visibility graph of the start, the goal and the vertices (directed: the metric is not
symmetric).
"""

from __future__ import annotations

import heapq

import numpy as np
import shapely

__all__ = ["ground_speed", "leg_time", "shortest_time"]


def ground_speed(direction, speed: float, current=(0.0, 0.0)) -> float:
    """``s(d̂)``: the ground speed along the unit vector ``direction``; 0 where the vehicle
    cannot make way along it (a current stronger than the vehicle: outside the cone of ground
    directions it can hold)."""
    d = np.asarray(direction, dtype=float)
    d = d / np.hypot(*d)
    U = np.asarray(current, dtype=float)
    du = float(d @ U)
    disc = speed ** 2 - U @ U + du * du
    s = du + np.sqrt(disc) if disc >= 0.0 else 0.0
    return max(s, 0.0)


def leg_time(a, b, speed: float, current=(0.0, 0.0)) -> float:
    """Time of the straight leg ``a → b`` at constant heading (inf where it cannot be held)."""
    d = np.asarray(b, dtype=float) - np.asarray(a, dtype=float)
    n = float(np.hypot(*d))
    if n == 0.0:
        return 0.0
    s = ground_speed(d, speed, current)
    return n / s if s > 0.0 else np.inf


def _blocked(a, b, land) -> bool:
    # the open segment meets the interior of the land (touching a vertex or running along an
    # edge is allowed: the boundary is water's edge)
    line = shapely.LineString([a, b])
    return bool(shapely.relate_pattern(line, land, "T********"))


def shortest_time(start, goal, land, speed: float, current=(0.0, 0.0)):
    """The minimum time from ``start`` to ``goal`` around ``land`` (a shapely polygon or
    multipolygon, in the planner's coordinates) and the path's vertices.

    Returns ``(time, path)``, ``path`` an (n, 2) array from start to goal.
    """
    land = shapely.union_all(shapely.get_parts(land))
    shapely.prepare(land)
    rings = [np.asarray(r.coords)[:-1] for p in shapely.get_parts(land)
             for r in (p.exterior, *p.interiors)]
    nodes = [np.asarray(start, dtype=float), np.asarray(goal, dtype=float)]
    nodes += [v for ring in rings for v in ring]
    n = len(nodes)
    best = np.full(n, np.inf)
    back = np.full(n, -1)
    best[0] = 0.0
    heap = [(0.0, 0)]
    done = np.zeros(n, dtype=bool)
    while heap:
        t, k = heapq.heappop(heap)
        if done[k]:
            continue
        done[k] = True
        if k == 1:
            break
        for m in range(1, n):
            if done[m] or m == k:
                continue
            tm = t + leg_time(nodes[k], nodes[m], speed, current)
            if tm < best[m] and not _blocked(nodes[k], nodes[m], land):
                best[m] = tm
                back[m] = k
                heapq.heappush(heap, (tm, m))
    path = [1]
    while path[-1] != 0:
        path.append(int(back[path[-1]]))
    return float(best[1]), np.array([nodes[k] for k in path[::-1]])


def arrival_field(x, y, start, land, speed: float, current=(0.0, 0.0)) -> np.ndarray:
    """The exact arrival time at the points ``(x, y)`` (arrays): the least over the start and
    the polygons' vertices that see a point of the vertex's own arrival plus the straight leg."""
    land = shapely.union_all(shapely.get_parts(land))
    shapely.prepare(land)
    verts = [v for p in shapely.get_parts(land) for r in (p.exterior, *p.interiors)
             for v in np.asarray(r.coords)[:-1]]
    sources = [(np.asarray(start, dtype=float), 0.0)]
    sources += [(v, shortest_time(start, v, land, speed, current)[0]) for v in verts]
    x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
    pts = np.stack([x.ravel(), y.ravel()], 1)
    U = np.asarray(current, dtype=float)
    out = np.full(len(pts), np.inf)
    inside = shapely.contains_xy(land, pts[:, 0], pts[:, 1])
    for s, ts in sources:
        d = pts - s
        n = np.hypot(d[:, 0], d[:, 1])
        du = (d @ U) / np.where(n > 0, n, 1.0)
        t = ts + np.where(n > 0, n / (du + np.sqrt(speed ** 2 - U @ U + du * du)), 0.0)
        better = (t < out) & ~inside
        if not better.any():
            continue
        lines = shapely.linestrings(np.stack([np.broadcast_to(s, (better.sum(), 2)), pts[better]], 1))
        ok = ~shapely.relate_pattern(lines, land, "T********")
        k = np.flatnonzero(better)[ok]
        out[k] = t[k]
    out[inside] = np.nan
    return out.reshape(x.shape)

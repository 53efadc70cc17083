"""Convex corners of the coast: where the shortest routes bend round a headland.

In a uniform current the fastest route among polygons bends only at their convex corners (see
tests/support/exact_walls.py), so a route pulled taut (:mod:`oceanreach.planning.taut`) may be
made to pass through one. Here they are found once per grid: the corners of a cell mask's land
as the water sees them, or those of the polygons at the grid's scale.
"""

from __future__ import annotations

import numpy as np

__all__ = ["convex_corners"]


def _mask_corners(land: np.ndarray, geom) -> tuple[np.ndarray, np.ndarray]:
    """Grid nodes inside the domain with exactly one land cell of the four around them: the
    corners of a cell mask's land as seen from the water, and the diagonal from the land cell
    towards the water (a unit vector)."""
    x0, y0, dx, dy = geom[:4]
    a, b = land[:-1, :-1], land[:-1, 1:]
    c, d = land[1:, :-1], land[1:, 1:]
    count = a.astype(int) + b + c + d
    j, i = np.nonzero(count == 1)
    xy = np.stack([x0 + (i + 1) * dx, y0 + (j + 1) * dy], 1)
    # the water side: away from the land cell
    sx = np.where(a[j, i] | c[j, i], 1.0, -1.0)
    sy = np.where(a[j, i] | b[j, i], 1.0, -1.0)
    out = np.stack([sx, sy], 1) / np.sqrt(2.0)
    return xy.astype(float), out


def _polygon_corners(geometry, geom, min_turn: float) -> tuple[np.ndarray, np.ndarray]:
    """Convex corners of land polygons at the grid's scale, and the bisector pointing into the
    water: the vertices of the outline simplified to a quarter of a cell (each one of the
    polygon's own) where it turns by more than ``min_turn`` radians towards the land, no two
    within a cell and a half (the sharper stays).

    A coast drawn to metres (GSHHG) turns at every vertex, a few per hundred metres; corners that
    close share one front, and their times, read from a level set the grid cannot resolve between
    them, would only add their errors."""
    import shapely

    x0, y0, dx, dy, nx, ny = geom
    h = max(dx, dy)
    poly = shapely.simplify(shapely.make_valid(geometry), 0.25 * h, preserve_topology=True)
    poly = shapely.orient_polygons(poly, exterior_cw=False)
    pts, outs, turns = [], [], []
    for part in shapely.get_parts(poly):
        if part.geom_type != "Polygon":
            continue
        for ring in (part.exterior, *part.interiors):
            c = np.asarray(shapely.get_coordinates(ring))[:-1]
            if len(c) < 3:
                continue
            a = np.roll(c, 1, axis=0)
            b = np.roll(c, -1, axis=0)
            u = c - a
            v = b - c
            cross = u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]
            turn = np.arctan2(cross, (u * v).sum(1))
            # land lies on the left of both kinds of ring: a left turn is a convex land corner
            keep = turn > min_turn
            nu = u / np.hypot(*u.T)[:, None]
            nv = v / np.hypot(*v.T)[:, None]
            bis = nu - nv  # points away from the land at a convex corner
            nb_ = np.hypot(*bis.T)
            ok = keep & (nb_ > 0)
            pts.append(c[ok])
            outs.append(bis[ok] / nb_[ok, None])
            turns.append(turn[ok])
    if not pts:
        return np.zeros((0, 2)), np.zeros((0, 2))
    xy, out, turn = np.vstack(pts), np.vstack(outs), np.concatenate(turns)
    inside = (xy[:, 0] > x0) & (xy[:, 0] < x0 + nx * dx) & (xy[:, 1] > y0) & (xy[:, 1] < y0 + ny * dy)
    xy, out, turn = xy[inside], out[inside], turn[inside]
    keep = _sparse(xy, turn, 1.5 * h)
    return xy[keep], out[keep]


def _sparse(xy: np.ndarray, weight: np.ndarray, spacing: float) -> np.ndarray:
    """Indices of points no two of which are within ``spacing``, the heavier first."""
    if len(xy) == 0:
        return np.zeros(0, dtype=np.int64)
    from scipy.spatial import cKDTree

    tree = cKDTree(xy)
    taken = np.zeros(len(xy), dtype=bool)
    blocked = np.zeros(len(xy), dtype=bool)
    for k in np.lexsort((np.arange(len(xy)), -weight)):  # heaviest first, then in order
        if blocked[k]:
            continue
        taken[k] = True
        blocked[tree.query_ball_point(xy[k], spacing)] = True
    return np.flatnonzero(taken)


def convex_corners(grid, min_turn: float = np.radians(10.0)) -> tuple[np.ndarray, np.ndarray]:
    """``(xy, out)``: the convex corners (V, 2) of ``grid``'s coast and the unit vectors from
    each into the water; none for a grid without land."""
    if not grid.has_land:
        return np.zeros((0, 2)), np.zeros((0, 2))
    geom = grid._geom
    if grid.geometry is not None:
        return _polygon_corners(grid.geometry, geom, min_turn)
    return _mask_corners(grid.land, geom)

"""Corners of the coast as sources: the front that bends round a headland.

Where the front passes a convex corner P of the land (a headland, the end of an island), the
optimal routes into the shadow behind it touch P: the front there is the set reached from P, a
point source started at the time T_P the front reaches P. On the grid a point source is a cone
the stencils cannot resolve — one or two cells of travel are lost at every corner passed (the
cells next to P are updated from neighbours that do not see P). So each corner is given its own
start, as the start point is (:mod:`oceanreach.levelset.start`): T_P is found where the level set
interpolated at P changes sign, and for the cells within ``radius`` of P that see it, the level
set is kept at most the signed distance to the set reached from P in the current at P,

    ρ(x, t) = |x − P − V_P s| − F s,    s = t − T_P,

and their arrival at most ``T_P + |d| / s(d̂)`` (the straight leg at constant heading). That set
*is* reached (a vehicle at P at T_P can get there), so the minimum never makes the front faster
than a vehicle; where the scheme already holds it, nothing changes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from oceanreach.coast import clear_one
from oceanreach.levelset.kernels import GHOST

__all__ = ["Corners", "corners_of"]


@dataclass(frozen=True, kw_only=True, eq=False)
class Corners:
    """The coast's convex corners and the cells each one starts.

    Attributes
    ----------
    xy : (V, 2) corner positions; out : (V, 2) unit vectors into the water;
    fit_ptr, fit_cell : the padded cells (CSR) within 1.5 cells that see the corner, the level set
    at it is continued from; src_ptr, src_cell, src_d: the padded cells within the radius that
    see the corner, and their offsets from it; cell_ptr, cell_corner: the corners
    of each padded cell (CSR over NY * NX), for listing those in the band.
    """

    xy: np.ndarray
    out: np.ndarray  # (V, 2) unit vectors from each corner into the water (its bisector)
    fit_ptr: np.ndarray
    fit_cell: np.ndarray
    src_ptr: np.ndarray
    src_cell: np.ndarray
    src_d: np.ndarray
    cell_ptr: np.ndarray
    cell_corner: np.ndarray
    nb_ptr: np.ndarray  # CSR over corners: the corners within 3 cells that see each corner
    nb_corner: np.ndarray

    @property
    def count(self) -> int:
        return int(self.xy.shape[0])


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


def corners_of(grid, radius: float, min_turn: float = np.radians(10.0)) -> Corners:
    """The convex corners of ``grid``'s coast with the cells within ``radius`` (length units) of
    each that see it."""
    coast = grid.coast
    geom = grid._geom
    if grid.geometry is not None:
        xy, out = _polygon_corners(grid.geometry, geom, min_turn)
    else:
        land = grid.land if grid.land is not None else np.zeros((grid.ny, grid.nx), bool)
        xy, out = _mask_corners(land, geom)
    return _build(xy, out, coast, geom, float(radius))


@nb.njit(cache=True)
def _sources(xy, out, edges, ptr, idx, land, geom, radius):  # pragma: no cover - compiled
    # for each corner: the cells (unpadded j, i) within radius whose centre it sees, and the
    # cells within 1.5 cells (that see it) the level set at it is fitted from
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    V = xy.shape[0]
    h = max(dx, dy)
    eps = 1e-7 * min(dx, dy)
    rj = int(np.ceil(radius / dy)) + 1
    ri = int(np.ceil(radius / dx)) + 1
    cap_s = V * (2 * rj + 1) * (2 * ri + 1)
    src = np.empty((cap_s, 3), dtype=np.int64)
    srcd = np.empty((cap_s, 2))
    fit = np.empty((V * 16, 3), dtype=np.int64)
    ns = 0
    nf = 0
    for v in range(V):
        px = xy[v, 0] + eps * out[v, 0]
        py = xy[v, 1] + eps * out[v, 1]
        i0 = int(np.floor((xy[v, 0] - x0) / dx - 0.5))
        j0 = int(np.floor((xy[v, 1] - y0) / dy - 0.5))
        for j in range(max(j0 - rj, 0), min(j0 + rj + 2, ny)):
            cy = y0 + (j + 0.5) * dy
            for i in range(max(i0 - ri, 0), min(i0 + ri + 2, nx)):
                if land[j, i]:
                    continue
                cx = x0 + (i + 0.5) * dx
                r = np.hypot(cx - xy[v, 0], cy - xy[v, 1])
                if r > radius and r > 1.5 * h:
                    continue
                if not clear_one(px, py, cx, cy, edges, ptr, idx, land, geom):
                    continue
                if r <= radius:
                    src[ns, 0] = v
                    src[ns, 1] = j
                    src[ns, 2] = i
                    srcd[ns, 0] = cx - xy[v, 0]
                    srcd[ns, 1] = cy - xy[v, 1]
                    ns += 1
                if r <= 1.5 * h and nf < fit.shape[0]:
                    fit[nf, 0] = v
                    fit[nf, 1] = j
                    fit[nf, 2] = i
                    nf += 1
    return src[:ns], srcd[:ns], fit[:nf]


@nb.njit(cache=True)
def _neighbours(xy, out, edges, ptr, idx, land, geom, reach):  # pragma: no cover - compiled
    # (a, b) pairs of corners within ``reach`` of each other that see each other (both ways)
    V = xy.shape[0]
    eps = 1e-7 * min(geom[2], geom[3])
    # the corners sorted along x, to look only at those within reach
    order = np.argsort(xy[:, 0])
    pairs = []
    for a_ in range(V):
        a = order[a_]
        for b_ in range(a_ + 1, V):
            b = order[b_]
            if xy[b, 0] - xy[a, 0] > reach:
                break
            if np.hypot(xy[b, 0] - xy[a, 0], xy[b, 1] - xy[a, 1]) > reach:
                continue
            if clear_one(xy[a, 0] + eps * out[a, 0], xy[a, 1] + eps * out[a, 1],
                         xy[b, 0] + eps * out[b, 0], xy[b, 1] + eps * out[b, 1],
                         edges, ptr, idx, land, geom):
                pairs.append((a, b))
                pairs.append((b, a))
    res = np.empty((len(pairs), 2), dtype=np.int64)
    for k in range(len(pairs)):
        res[k, 0] = pairs[k][0]
        res[k, 1] = pairs[k][1]
    return res


def _csr(owner: np.ndarray, n: int) -> np.ndarray:
    counts = np.bincount(owner, minlength=n)
    return np.concatenate([[0], np.cumsum(counts)]).astype(np.int64)


def _build(xy, out, coast, geom, radius) -> Corners:
    g = GHOST
    nx, ny = int(geom[4]), int(geom[5])
    NX = nx + 2 * g
    src, srcd, fit = _sources(np.ascontiguousarray(xy), np.ascontiguousarray(out), coast.edges,
                              coast.ptr, coast.idx, coast.land, np.asarray(geom, dtype=float), radius)
    V = xy.shape[0]
    # (corners that no cell sees, inside the land's mask or on the domain's edge, start nothing)
    # the corners of each padded cell: a water cell next to the corner that sees it (the first
    # of its fitting cells; the cell holding the corner may be land), for listing the band's
    fit_ptr = _csr(fit[:, 0], V)
    has = fit_ptr[1:] > fit_ptr[:-1]
    first = np.where(has, fit_ptr[:-1], 0)
    ci = np.where(has, fit[first, 2] + g, 0) if len(fit) else np.zeros(V, dtype=np.int64)
    cj = np.where(has, fit[first, 1] + g, 0) if len(fit) else np.zeros(V, dtype=np.int64)
    key = cj * NX + ci
    order = np.argsort(key, kind="stable")
    cell_ptr = _csr(key, (ny + 2 * g) * NX)
    pairs = _neighbours(np.ascontiguousarray(xy), np.ascontiguousarray(out), coast.edges, coast.ptr,
                        coast.idx, coast.land, np.asarray(geom, dtype=float),
                        3.0 * max(geom[2], geom[3]))
    pairs = pairs[np.lexsort((pairs[:, 1], pairs[:, 0]))] if len(pairs) else pairs.reshape(0, 2)
    return Corners(
        xy=np.ascontiguousarray(xy, dtype=float), out=np.ascontiguousarray(out, dtype=float),
        fit_ptr=fit_ptr, fit_cell=np.ascontiguousarray(fit[:, 1:] + g),
        src_ptr=_csr(src[:, 0], V), src_cell=np.ascontiguousarray(src[:, 1:] + g),
        src_d=np.ascontiguousarray(srcd), cell_ptr=cell_ptr, cell_corner=order.astype(np.int64),
        nb_ptr=_csr(pairs[:, 0], V), nb_corner=np.ascontiguousarray(pairs[:, 1]))


@nb.njit(cache=True)
def band_corners(spans, NX, cell_ptr, cell_corner, done):  # pragma: no cover - compiled
    """The corners in the band's cells that have not finished starting their front."""
    n = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        n += cell_ptr[J * NX + spans[k, 2]] - cell_ptr[J * NX + spans[k, 1]]
    out = np.empty(n, dtype=np.int64)
    m = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for q in range(cell_ptr[J * NX + spans[k, 1]], cell_ptr[J * NX + spans[k, 2]]):
            v = cell_corner[q]
            if not done[v]:
                out[m] = v
                m += 1
    return out[:m]


@nb.njit(cache=True, inline="always")
def _open(c, d):  # pragma: no cover - compiled
    # whether the reach code c (walls.reach_codes) has an open face towards direction d
    # (0 west, 1 east, 2 south, 3 north)
    return ((c >> (2 * d)) & 3) > 0


@nb.njit(cache=True)
def _level_at(v, xy, fit_ptr, fit_cell, level, codes, x0, y0, dx, dy):  # pragma: no cover
    """The level set at corner v, continued from the cell around it that the front holds most
    (the least value: on the side the front comes from; a cell in the corner's shadow holds a
    distance through the water, too large for the front still to come) along its own gradient
    (centred differences, one-sided next to the coast)."""
    k = fit_ptr[v]
    for q in range(fit_ptr[v] + 1, fit_ptr[v + 1]):
        if level[fit_cell[q, 0], fit_cell[q, 1]] < level[fit_cell[k, 0], fit_cell[k, 1]]:
            k = q
    J = fit_cell[k, 0]
    I = fit_cell[k, 1]
    c = codes[J, I]
    p = level[J, I]
    if _open(c, 0) and _open(c, 1):
        gx = (level[J, I + 1] - level[J, I - 1]) / (2.0 * dx)
    elif _open(c, 1):
        gx = (level[J, I + 1] - p) / dx
    elif _open(c, 0):
        gx = (p - level[J, I - 1]) / dx
    else:
        gx = 0.0
    if _open(c, 2) and _open(c, 3):
        gy = (level[J + 1, I] - level[J - 1, I]) / (2.0 * dy)
    elif _open(c, 3):
        gy = (level[J + 1, I] - p) / dy
    elif _open(c, 2):
        gy = (p - level[J - 1, I]) / dy
    else:
        gy = 0.0
    cx = x0 + (I - 3 + 0.5) * dx
    cy = y0 + (J - 3 + 0.5) * dy
    return p + gx * (xy[v, 0] - cx) + gy * (xy[v, 1] - cy)


@nb.njit(cache=True, inline="always")
def _leg_time(dx_, dy_, u, v, speed):  # pragma: no cover - compiled
    # the time of the straight leg (dx_, dy_) at constant heading in the current (u, v)
    d = np.hypot(dx_, dy_)
    if d == 0.0:
        return 0.0
    du = (dx_ * u + dy_ * v) / d
    disc = speed * speed - (u * u + v * v) + du * du
    if disc <= 0.0:
        return np.inf
    s = du + np.sqrt(disc)
    return d / s if s > 0.0 else np.inf


@nb.njit(cache=True)
def corner_step(active, xy, fit_ptr, fit_cell, src_ptr, src_cell, src_d, nb_ptr, nb_corner, reached,
                phi_prev, done, level, cur, arrival, uf, vf, codes, geom, t, dt, dt_next,
                speed):  # pragma: no cover
    """After a step from ``t`` to ``t + dt``: the active corners the front has now reached get
    their time (where the level set fitted at them changes sign, linear in time), and every
    reached corner lowers the level set ``level`` (at t + dt) and ``cur`` (half a normal step
    further) of the cells it sees to its own front, and their arrival to the straight leg's.
    A corner is done once its front has passed every cell it sees. Returns how many are done now.
    """
    g = 3
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    t1 = t + dt
    newly = 0
    for a in range(active.shape[0]):
        v = active[a]
        if done[v]:
            continue
        if np.isnan(reached[v]):
            if fit_ptr[v + 1] == fit_ptr[v]:
                done[v] = True
                continue
            val = _level_at(v, xy, fit_ptr, fit_cell, level, codes, x0, y0, dx, dy)
            prev = phi_prev[v]
            phi_prev[v] = val
            if val > 0.0:
                continue
            tp = t + dt * (prev / (prev - val)) if prev > 0.0 and np.isfinite(prev) else t1
            # where the front comes from a corner a cell or two away (a staircase, a jagged
            # coast), it is that corner's own front, whose curvature the level set continued
            # along its tangent cannot follow (up to a third of a cell early): the time by the
            # straight leg from that corner is exact there, and never early
            J = fit_cell[fit_ptr[v], 0]
            I = fit_cell[fit_ptr[v], 1]
            u = 0.5 * (uf[J, I] + uf[J, I + 1])
            w = 0.5 * (vf[J, I] + vf[J + 1, I])
            slack = 0.5 * max(dx, dy) / speed
            chained = np.inf
            for q in range(nb_ptr[v], nb_ptr[v + 1]):
                b = nb_corner[q]
                if np.isfinite(reached[b]):
                    chained = min(chained, reached[b] + _leg_time(xy[v, 0] - xy[b, 0],
                                                                    xy[v, 1] - xy[b, 1], u, w,
                                                                    speed))
            if chained <= tp + slack:
                tp = max(tp, chained)
            reached[v] = tp
        tp = reached[v]
        # the current at the corner: at the centre of the nearest cell that sees it
        J = fit_cell[fit_ptr[v], 0]
        I = fit_cell[fit_ptr[v], 1]
        u = 0.5 * (uf[J, I] + uf[J, I + 1])
        w = 0.5 * (vf[J, I] + vf[J + 1, I])
        s1 = t1 - tp
        s2 = s1 + 0.5 * dt_next
        all_in = True
        for q in range(src_ptr[v], src_ptr[v + 1]):
            J = src_cell[q, 0]
            I = src_cell[q, 1]
            ddx = src_d[q, 0]
            ddy = src_d[q, 1]
            r1 = np.hypot(ddx - u * s1, ddy - w * s1) - speed * s1
            r2 = np.hypot(ddx - u * s1, ddy - w * s1) - speed * s2
            if r1 < level[J, I]:
                level[J, I] = r1
            if r2 < cur[J, I]:
                cur[J, I] = r2
            if r1 <= 0.0:
                ta = tp + _leg_time(ddx, ddy, u, w, speed)
                j = J - g
                i = I - g
                if np.isnan(arrival[j, i]) or ta < arrival[j, i]:
                    arrival[j, i] = ta
            else:
                all_in = False
        if all_in:
            done[v] = True
            newly += 1
    return newly

"""Land as geometry: the coast's segments, the faces they close, and exact point and segment tests.

The level-set front lives on cell centres and moves between neighbouring centres, so what it must
know of the land is, for every pair of neighbouring centres, whether the straight segment between
them stays in the water. That is decided here from the coast itself — polygons in the grid's
coordinates, or the outline of a cell mask — not from a raster: a headland, islet or sandbar
thinner than a cell closes the faces it crosses although every cell centre around it is water,
and a channel stays open wherever the segments between its centres are clear.

The coast is held as its edges (straight segments), bucketed by the cells they meet. A point's
side is found from the nearest cell centre, whose side is known, by counting the edges the
segment between them crosses; a segment is clear when it crosses no edge and starts in the water.
Both tests are exact for the polygons given and cost a few edge tests, so the backtracking can ask
them of every route point.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

__all__ = ["Coast"]

#: fraction of a cell by which an edge's bucket is widened: an edge lying on a cell's side is in
#: the buckets of both cells it borders
_EPS = 1e-9


@dataclass(frozen=True, kw_only=True, eq=False)
class Coast:
    """The coast seen by a grid: its edges, the land at the cell centres, and the open faces.

    Attributes
    ----------
    edges : array (E, 4)
        The coast's segments ``(x0, y0, x1, y1)`` in the grid's coordinates.
    land : array of bool (ny, nx)
        Cell centres inside land.
    open_x : array of bool (ny, nx + 1)
        Face ``[j, i]`` joins cells ``(j, i - 1)`` and ``(j, i)``: open when both centres are water
        and the segment between them crosses no edge; the domain's edges are closed.
    open_y : array of bool (ny + 1, nx)
        The same for face ``[j, i]`` between cells ``(j - 1, i)`` and ``(j, i)``.
    """

    geom: np.ndarray  # (x0, y0, dx, dy, nx, ny)
    edges: np.ndarray
    ptr: np.ndarray  # (ny * nx + 1,) CSR: the edges meeting cell k are idx[ptr[k]:ptr[k + 1]]
    idx: np.ndarray
    land: np.ndarray
    open_x: np.ndarray
    open_y: np.ndarray

    @property
    def fractions(self) -> np.ndarray:
        """(4, ny, nx): for each water cell and direction (west, east, south, north), the
        fraction of the way to that neighbour's centre at which the coast (or the domain's edge)
        begins; 1.0 where the face is open. Built once."""
        out = self.__dict__.get("_fractions")
        if out is None:
            out = wall_fractions(self.edges, self.ptr, self.idx, self.land, self.geom)
            object.__setattr__(self, "_fractions", out)
        return out

    @classmethod
    def from_mask(cls, geom: np.ndarray, land: np.ndarray) -> Coast:
        """The coast of a cell mask: the sides of its land cells that face water cells."""
        land = np.ascontiguousarray(land, dtype=np.bool_)
        edges = _mask_edges(land, geom)
        return cls._build(geom, edges, land)

    @classmethod
    def from_polygons(cls, geom: np.ndarray, geometry) -> Coast:
        """The coast of shapely polygons (grid coordinates), clipped to the domain plus a cell."""
        import shapely

        x0, y0, dx, dy, nx, ny = geom
        box = (x0 - dx, y0 - dy, x0 + (nx + 1) * dx, y0 + (ny + 1) * dy)
        geometry = shapely.clip_by_rect(shapely.make_valid(geometry), *box)
        rings = []
        for part in shapely.get_parts(geometry):
            if part.geom_type == "Polygon":
                rings += [part.exterior, *part.interiors]
            elif part.geom_type in ("MultiPolygon", "GeometryCollection"):
                for p in shapely.get_parts(part):
                    if p.geom_type == "Polygon":
                        rings += [p.exterior, *p.interiors]
        chunks = []
        for ring in rings:
            c = np.asarray(shapely.get_coordinates(ring), dtype=float)
            if len(c) >= 2:
                chunks.append(np.hstack([c[:-1], c[1:]]))
        edges = np.vstack(chunks) if chunks else np.zeros((0, 4))
        edges = edges[(edges[:, 0] != edges[:, 2]) | (edges[:, 1] != edges[:, 3])]
        xc = x0 + (np.arange(int(nx)) + 0.5) * dx
        yc = y0 + (np.arange(int(ny)) + 0.5) * dy
        X, Y = np.meshgrid(xc, yc)
        land = np.asarray(shapely.contains_xy(geometry, X, Y), dtype=np.bool_) if rings else \
            np.zeros((int(ny), int(nx)), dtype=np.bool_)
        return cls._build(geom, np.ascontiguousarray(edges), land)

    @classmethod
    def _build(cls, geom, edges, land) -> Coast:
        geom = np.asarray(geom, dtype=float)
        ptr, idx = _bucket(edges, geom)
        open_x, open_y = _open_faces(edges, ptr, idx, land, geom)
        return cls(geom=geom, edges=edges, ptr=ptr, idx=idx, land=land, open_x=open_x, open_y=open_y)

    # ------------------------------------------------------------------ tests
    def on_land(self, x, y) -> np.ndarray:
        """True where points are on land or outside the domain (exact for the coast's edges)."""
        x, y = np.broadcast_arrays(np.asarray(x, dtype=float), np.asarray(y, dtype=float))
        out = np.empty(x.shape, dtype=np.bool_)
        _on_land_many(np.ascontiguousarray(x).ravel(), np.ascontiguousarray(y).ravel(), self.edges,
                      self.ptr, self.idx, self.land, self.geom, out.reshape(-1))
        return out

    def clear(self, a, b) -> np.ndarray:
        """True where the segments ``a[k] → b[k]`` ((n, 2) arrays) lie in the water: both ends in
        the domain and in the water, and no coast edge crossed."""
        a = np.ascontiguousarray(np.atleast_2d(np.asarray(a, dtype=float)))
        b = np.ascontiguousarray(np.atleast_2d(np.asarray(b, dtype=float)))
        a, b = np.broadcast_arrays(a, b)
        out = np.empty(a.shape[0], dtype=np.bool_)
        _clear_many(np.ascontiguousarray(a), np.ascontiguousarray(b), self.edges, self.ptr,
                    self.idx, self.land, self.geom, out)
        return out

    @property
    def closed_faces(self) -> int:
        """Faces between two water centres that the coast closes (land thinner than a cell)."""
        land = self.land
        wx = ~land[:, 1:] & ~land[:, :-1]
        wy = ~land[1:, :] & ~land[:-1, :]
        return int((wx & ~self.open_x[:, 1:-1]).sum() + (wy & ~self.open_y[1:-1, :]).sum())


# --------------------------------------------------------------------------- building
def _mask_edges(land: np.ndarray, geom) -> np.ndarray:
    """The sides between land and water cells, as edges (the domain's edges are not coast)."""
    x0, y0, dx, dy = geom[:4]
    j, i = np.nonzero(land[:, 1:] != land[:, :-1])  # x-faces at xf[i + 1]
    xe = x0 + (i + 1) * dx
    vert = np.stack([xe, y0 + j * dy, xe, y0 + (j + 1) * dy], 1)
    j, i = np.nonzero(land[1:, :] != land[:-1, :])
    ye = y0 + (j + 1) * dy
    horiz = np.stack([x0 + i * dx, ye, x0 + (i + 1) * dx, ye], 1)
    return np.ascontiguousarray(np.vstack([vert, horiz]).astype(float))


@nb.njit(cache=True)
def _cells_of_edge(e, x0, y0, dx, dy, nx, ny, out, count_only):  # pragma: no cover - compiled
    # the cells whose squares, widened by _EPS cells, the edge meets: row by row, the x-range of
    # the edge inside the row's strip; returns how many (and writes them when not count_only)
    ax, ay, bx, by = e[0], e[1], e[2], e[3]
    ex, ey = _EPS * dx, _EPS * dy
    ylo, yhi = min(ay, by), max(ay, by)
    j0 = max(int(np.floor((ylo - ey - y0) / dy)), 0)
    j1 = min(int(np.floor((yhi + ey - y0) / dy)), ny - 1)
    n = 0
    for j in range(j0, j1 + 1):
        s0 = y0 + j * dy - ey
        s1 = y0 + (j + 1) * dy + ey
        if by != ay:
            ta = (s0 - ay) / (by - ay)
            tb = (s1 - ay) / (by - ay)
            t0, t1 = max(min(ta, tb), 0.0), min(max(ta, tb), 1.0)
            if t0 > t1:
                continue
        else:
            t0, t1 = 0.0, 1.0
        xa = ax + t0 * (bx - ax)
        xb = ax + t1 * (bx - ax)
        i0 = max(int(np.floor((min(xa, xb) - ex - x0) / dx)), 0)
        i1 = min(int(np.floor((max(xa, xb) + ex - x0) / dx)), nx - 1)
        for i in range(i0, i1 + 1):
            if not count_only:
                out[n] = j * nx + i
            n += 1
    return n


@nb.njit(cache=True)
def _bucket(edges, geom):  # pragma: no cover - compiled
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    counts = np.zeros(nx * ny + 1, dtype=np.int64)
    scratch = np.empty(0, dtype=np.int64)
    total = 0
    sizes = np.empty(edges.shape[0], dtype=np.int64)
    for k in range(edges.shape[0]):
        sizes[k] = _cells_of_edge(edges[k], x0, y0, dx, dy, nx, ny, scratch, True)
        total += sizes[k]
    cells = np.empty(total, dtype=np.int64)
    owner = np.empty(total, dtype=np.int64)
    m = 0
    for k in range(edges.shape[0]):
        n = _cells_of_edge(edges[k], x0, y0, dx, dy, nx, ny, cells[m:], False)
        owner[m:m + n] = k
        m += n
    for q in range(total):
        counts[cells[q] + 1] += 1
    ptr = np.cumsum(counts)
    fill = ptr[:-1].copy()
    idx = np.empty(total, dtype=np.int64)
    for q in range(total):  # edges in increasing order within each cell: the same every time
        c = cells[q]
        idx[fill[c]] = owner[q]
        fill[c] += 1
    return ptr, idx


@nb.njit(cache=True, inline="always")
def _orient(ax, ay, bx, by, cx, cy):  # pragma: no cover - compiled
    return (bx - ax) * (cy - ay) - (by - ay) * (cx - ax)


@nb.njit(cache=True, inline="always")
def _crosses(ax, ay, bx, by, e):  # pragma: no cover - compiled
    """Whether segment a → b crosses edge e: the edge's ends on opposite sides of the segment's
    line (an end on the line counts as on its right, so that a chain of edges through a point of
    the segment is crossed once) and a, b strictly on opposite sides of the edge's line (a
    segment that only touches the coast does not cross it: the coast itself is water's edge)."""
    px, py, qx, qy = e[0], e[1], e[2], e[3]
    s1 = _orient(ax, ay, bx, by, px, py) > 0.0
    s2 = _orient(ax, ay, bx, by, qx, qy) > 0.0
    if s1 == s2:
        return False
    o3 = _orient(px, py, qx, qy, ax, ay)
    o4 = _orient(px, py, qx, qy, bx, by)
    return (o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)


@nb.njit(cache=True, inline="always")
def edge_distance(x, y, e):  # pragma: no cover - compiled
    """Distance from the point (x, y) to the edge ``e = (x0, y0, x1, y1)``."""
    ex, ey = e[2] - e[0], e[3] - e[1]
    ll = ex * ex + ey * ey
    t = 0.0 if ll == 0.0 else min(max(((x - e[0]) * ex + (y - e[1]) * ey) / ll, 0.0), 1.0)
    return np.hypot(x - e[0] - t * ex, y - e[1] - t * ey)


@nb.njit(cache=True, inline="always")
def _on_edge(x, y, e):  # pragma: no cover - compiled
    # whether the point lies on the edge (to round-off of its coordinates)
    px, py, qx, qy = e[0], e[1], e[2], e[3]
    scale = max(abs(qx - px), abs(qy - py))
    if abs(_orient(px, py, qx, qy, x, y)) > 1e-12 * scale * scale:
        return False
    return min(px, qx) - 1e-12 * scale <= x <= max(px, qx) + 1e-12 * scale and \
        min(py, qy) - 1e-12 * scale <= y <= max(py, qy) + 1e-12 * scale


@nb.njit(cache=True)
def _hits_in_cell(ax, ay, bx, by, cell, edges, ptr, idx):  # pragma: no cover - compiled
    # how many edges of the cell's bucket the segment crosses
    n = 0
    for q in range(ptr[cell], ptr[cell + 1]):
        if _crosses(ax, ay, bx, by, edges[idx[q]]):
            n += 1
    return n


@nb.njit(cache=True)
def _centre_on_coast(c, cx, cy, edges, ptr, idx):  # pragma: no cover - compiled
    for q in range(ptr[c], ptr[c + 1]):
        if _on_edge(cx, cy, edges[idx[q]]):
            return True
    return False


@nb.njit(cache=True)
def _in_bucket(e, c, ptr, idx):  # pragma: no cover - compiled
    for q in range(ptr[c], ptr[c + 1]):
        if idx[q] == e:
            return True
    return False


@nb.njit(cache=True)
def on_land_one(px, py, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """Whether a point is on land (or outside the domain): the side of its cell's centre, flipped
    by every edge the segment from the centre to the point crosses. A point on the coast itself
    is in the water (a route may touch the coast, at a headland's tip or sliding along it).

    A centre that lies on the coast (a polygon's vertex placed on it) has no side to count from;
    the centre of a neighbouring cell is used instead, counting the edges of both cells' buckets
    (the segment between them stays in the two cells)."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    fi = (px - x0) / dx
    fj = (py - y0) / dy
    if not (0.0 <= fi <= nx and 0.0 <= fj <= ny):
        return True
    i = min(int(fi), nx - 1)
    j = min(int(fj), ny - 1)
    c = j * nx + i
    if ptr[c] == ptr[c + 1]:
        return land[j, i]
    for q in range(ptr[c], ptr[c + 1]):
        if _on_edge(px, py, edges[idx[q]]):
            return False
    cx = x0 + (i + 0.5) * dx
    cy = y0 + (j + 0.5) * dy
    if not _centre_on_coast(c, cx, cy, edges, ptr, idx):
        inside = land[j, i]
        if _hits_in_cell(cx, cy, px, py, c, edges, ptr, idx) % 2 == 1:
            inside = not inside
        return inside
    for k in range(4):
        jn = j + (0, 0, -1, 1)[k]
        iN = i + (-1, 1, 0, 0)[k]
        if not (0 <= jn < ny and 0 <= iN < nx):
            continue
        n = jn * nx + iN
        nxc = x0 + (iN + 0.5) * dx
        nyc = y0 + (jn + 0.5) * dy
        if _centre_on_coast(n, nxc, nyc, edges, ptr, idx):
            continue
        inside = land[jn, iN]
        hits = _hits_in_cell(nxc, nyc, px, py, c, edges, ptr, idx)
        for q in range(ptr[n], ptr[n + 1]):
            e = idx[q]
            if not _in_bucket(e, c, ptr, idx) and _crosses(nxc, nyc, px, py, edges[e]):
                hits += 1
        return inside if hits % 2 == 0 else not inside
    return land[j, i]  # pragma: no cover - a centre and its four neighbours all on the coast


@nb.njit(cache=True)
def edge_through(px, py, edges, ptr, idx, geom):  # pragma: no cover - compiled
    """An edge the point lies on (of its cell's bucket), -1 if none."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    i = min(max(int((px - x0) / dx), 0), nx - 1)
    j = min(max(int((py - y0) / dy), 0), ny - 1)
    c = j * nx + i
    for q in range(ptr[c], ptr[c + 1]):
        if _on_edge(px, py, edges[idx[q]]):
            return idx[q]
    return -1


@nb.njit(cache=True)
def _on_land_many(x, y, edges, ptr, idx, land, geom, out):  # pragma: no cover - compiled
    for k in range(x.size):
        out[k] = on_land_one(x[k], y[k], edges, ptr, idx, land, geom)


@nb.njit(cache=True, inline="always")
def _touch(ax, ay, bx, by, px, py):  # pragma: no cover - compiled
    # where along a → b the point p lies, if it lies on the segment's line within it (else -1)
    if _orient(ax, ay, bx, by, px, py) != 0.0:
        return -1.0
    dx, dy = bx - ax, by - ay
    n = dx * dx + dy * dy
    if n == 0.0:
        return -1.0
    t = ((px - ax) * dx + (py - ay) * dy) / n
    return t if 0.0 <= t <= 1.0 else -1.0


@nb.njit(cache=True)
def enters_land(ax, ay, bx, by, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """Whether segment a → b meets the land's interior (the cells it passes, row by row).

    It does where it crosses an edge properly (each strictly on either side of the other's
    line). Where it only touches the coast — passes through a vertex, runs along an edge, or
    starts or ends on one — the pieces between the points it touches lie wholly on one side, and
    the middle of each is tested."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    ylo, yhi = min(ay, by), max(ay, by)
    ey = _EPS * dy
    ex = _EPS * dx
    j0 = max(int(np.floor((ylo - ey - y0) / dy)), 0)
    j1 = min(int(np.floor((yhi + ey - y0) / dy)), ny - 1)
    touches = [0.0, 1.0]
    touched = False
    for j in range(j0, j1 + 1):
        s0 = y0 + j * dy - ey
        s1 = y0 + (j + 1) * dy + ey
        if by != ay:
            ta = (s0 - ay) / (by - ay)
            tb = (s1 - ay) / (by - ay)
            t0, t1 = max(min(ta, tb), 0.0), min(max(ta, tb), 1.0)
            if t0 > t1:
                continue
        else:
            t0, t1 = 0.0, 1.0
        xa = ax + t0 * (bx - ax)
        xb = ax + t1 * (bx - ax)
        i0 = max(int(np.floor((min(xa, xb) - ex - x0) / dx)), 0)
        i1 = min(int(np.floor((max(xa, xb) + ex - x0) / dx)), nx - 1)
        for i in range(i0, i1 + 1):
            c = j * nx + i
            for q in range(ptr[c], ptr[c + 1]):
                e = edges[idx[q]]
                px, py, qx, qy = e[0], e[1], e[2], e[3]
                o1 = _orient(ax, ay, bx, by, px, py)
                o2 = _orient(ax, ay, bx, by, qx, qy)
                o3 = _orient(px, py, qx, qy, ax, ay)
                o4 = _orient(px, py, qx, qy, bx, by)
                if ((o1 > 0.0 and o2 < 0.0) or (o1 < 0.0 and o2 > 0.0)) and \
                        ((o3 > 0.0 and o4 < 0.0) or (o3 < 0.0 and o4 > 0.0)):
                    return True
                tp = _touch(ax, ay, bx, by, px, py)
                tq = _touch(ax, ay, bx, by, qx, qy)
                if tp >= 0.0:
                    touches.append(tp)
                if tq >= 0.0:
                    touches.append(tq)
                if tp >= 0.0 or tq >= 0.0 or _on_edge(ax, ay, e) or _on_edge(bx, by, e):
                    touched = True
    if not touched:
        return False
    ts = np.sort(np.array(touches))
    for k in range(ts.size - 1):
        if ts[k + 1] > ts[k]:
            tm = 0.5 * (ts[k] + ts[k + 1])
            if on_land_one(ax + tm * (bx - ax), ay + tm * (by - ay), edges, ptr, idx, land, geom):
                return True
    return False


@nb.njit(cache=True)
def clear_one(ax, ay, bx, by, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """Whether the segment a → b lies in the water (ends included; touching the coast, along
    an edge or at a vertex, is in the water)."""
    if on_land_one(ax, ay, edges, ptr, idx, land, geom):
        return False
    if on_land_one(bx, by, edges, ptr, idx, land, geom):
        return False
    return not enters_land(ax, ay, bx, by, edges, ptr, idx, land, geom)


@nb.njit(cache=True)
def _clear_many(a, b, edges, ptr, idx, land, geom, out):  # pragma: no cover - compiled
    for k in range(a.shape[0]):
        out[k] = clear_one(a[k, 0], a[k, 1], b[k, 0], b[k, 1], edges, ptr, idx, land, geom)


@nb.njit(cache=True)
def _open_faces(edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    open_x = np.zeros((ny, nx + 1), dtype=np.bool_)
    open_y = np.zeros((ny + 1, nx), dtype=np.bool_)
    for j in range(ny):
        cy = y0 + (j + 0.5) * dy
        for i in range(1, nx):
            if land[j, i - 1] or land[j, i]:
                continue
            ax = x0 + (i - 0.5) * dx
            bx = x0 + (i + 0.5) * dx
            c0 = j * nx + i - 1
            ok = _hits_in_cell(ax, cy, bx, cy, c0, edges, ptr, idx) == 0 and \
                _hits_in_cell(ax, cy, bx, cy, c0 + 1, edges, ptr, idx) == 0
            open_x[j, i] = ok
    for j in range(1, ny):
        ay = y0 + (j - 0.5) * dy
        by = y0 + (j + 0.5) * dy
        for i in range(nx):
            if land[j - 1, i] or land[j, i]:
                continue
            cx = x0 + (i + 0.5) * dx
            c0 = (j - 1) * nx + i
            ok = _hits_in_cell(cx, ay, cx, by, c0, edges, ptr, idx) == 0 and \
                _hits_in_cell(cx, ay, cx, by, c0 + nx, edges, ptr, idx) == 0
            open_y[j, i] = ok
    return open_x, open_y


@nb.njit(cache=True, inline="always")
def _cross_at(ax, ay, bx, by, e):  # pragma: no cover - compiled
    # the fraction along a → b where it crosses edge e (when _crosses says it does)
    px, py, qx, qy = e[0], e[1], e[2], e[3]
    rx, ry = bx - ax, by - ay
    sx, sy = qx - px, qy - py
    den = rx * sy - ry * sx
    if den == 0.0:
        return 0.5
    return min(max(((px - ax) * sy - (py - ay) * sx) / den, 0.0), 1.0)


@nb.njit(cache=True)
def first_crossing(ax, ay, bx, by, edges, ptr, idx, cells):  # pragma: no cover - compiled
    """The fraction along a → b of its first crossing with an edge of the listed cells' buckets
    (1.0 if none)."""
    return first_crossing_edge(ax, ay, bx, by, edges, ptr, idx, cells)[0]


@nb.njit(cache=True)
def first_crossing_edge(ax, ay, bx, by, edges, ptr, idx, cells):  # pragma: no cover - compiled
    """``(fraction, edge)`` of the first crossing of a → b with an edge of the listed cells'
    buckets (``(1.0, -1)`` if none)."""
    best = 1.0
    which = -1
    for c in cells:
        for q in range(ptr[c], ptr[c + 1]):
            e = edges[idx[q]]
            if _crosses(ax, ay, bx, by, e):
                f = _cross_at(ax, ay, bx, by, e)
                if f < best or which < 0:
                    best = f
                    which = idx[q]
    return best, which


@nb.njit(cache=True)
def wall_fractions(edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """For every water cell and direction (west, east, south, north), how far towards that
    neighbour's centre, as a fraction of the way, the coast begins when the face between them is
    closed (the first crossing of the segment between the centres; 0.5 at the domain's edge and
    where no edge is crossed but the neighbour is land); 1.0 where the face is open. Shape
    (4, ny, nx)."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    out = np.ones((4, ny, nx))
    cells = np.empty(2, dtype=np.int64)
    for j in range(ny):
        cy = y0 + (j + 0.5) * dy
        for i in range(nx):
            if land[j, i]:
                continue
            cx = x0 + (i + 0.5) * dx
            for d in range(4):
                di = -1 if d == 0 else (1 if d == 1 else 0)
                dj = -1 if d == 2 else (1 if d == 3 else 0)
                jj = j + dj
                ii = i + di
                if jj < 0 or jj >= ny or ii < 0 or ii >= nx:
                    out[d, j, i] = 0.5
                    continue
                cells[0] = j * nx + i
                cells[1] = jj * nx + ii
                t = first_crossing(cx, cy, cx + di * dx, cy + dj * dy, edges, ptr, idx, cells)
                if t < 1.0:
                    out[d, j, i] = max(t, 1e-6)
                elif land[jj, ii]:
                    out[d, j, i] = 0.5
    return out

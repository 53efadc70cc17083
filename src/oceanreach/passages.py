"""Passages the coast leaves open but the grid closes: channels narrower than its cells.

A strait a kilometre wide is open water in the shoreline polygons, but on a grid of 3 km cells
no pair of cell centres may see each other through it: the front cannot pass, and the water on
either side is two seas to the planner. That is never decided silently. The water the grid
joins (cell centres linked by open faces, :class:`~oceanreach.coast.Coast`) is compared with the
water the polygons join; where one body of the polygons' water holds two of the grid's, the
passage between them is found on a lattice of a quarter cell (of the paths through the polygons'
water from the smaller side's cells to the other's, with the coast's own segment tests, the one
whose narrowest place is widest) and that narrowest place reported, with the water's width there
(twice its distance to the coast) and the cell size that would resolve it (two cells across).
"""

from __future__ import annotations

import heapq
from dataclasses import dataclass

import numba as nb
import numpy as np

from oceanreach.coast import clear_one, edge_distance

__all__ = ["Passage", "closed_passages", "components_at", "water_components"]

#: points a cell across of the finer lattice searched near the smaller side when the quarter
#: cell lattice finds no way through, and the most points a lattice may have
FINE = 16
MAX_LATTICE = 4_000_000

#: grid components smaller than this many cells (a cove the coast's sandbar cuts off) are not
#: reported as the far side of a passage
MIN_CELLS = 4


@dataclass(frozen=True)
class Passage:
    """A passage between two bodies of the grid's water that the coast's polygons join.

    Attributes
    ----------
    x, y : float
        Where (the middle of the closest pair of cells on either side), in the grid's
        coordinates.
    width : float
        The water's width there (twice the distance from that point to the coast), in the
        grid's length unit; an upper bound when ``at_most`` (a passage too narrow for the
        finest lattice searched, whose spacing that is).
    sides : (int, int)
        The two components of :func:`water_components` it joins.
    at_most : bool
        Whether ``width`` is a bound rather than a measured width.
    """

    x: float
    y: float
    width: float
    sides: tuple[int, int]
    at_most: bool = False

    def describe(self, unit: str = "", digits: int | None = None) -> str:
        """``"about 750 m wide"`` or ``"less than 190 m wide"``."""
        w = f"{self.width:g}" if digits is None else f"{self.width:.{digits}f}"
        return f"{'less than' if self.at_most else 'about'} {w}{unit} wide"

    @property
    def resolve_with(self) -> float:
        """The largest cell size that puts two cells across it."""
        return 0.5 * self.width


@nb.njit(cache=True)
def _label(land, open_x, open_y):  # pragma: no cover - compiled
    # connected components of the water cells through open faces (-1 on land), by flood fill
    ny, nx = land.shape
    out = np.full((ny, nx), -1, dtype=np.int64)
    stack = np.empty(ny * nx, dtype=np.int64)
    n = 0
    for j0 in range(ny):
        for i0 in range(nx):
            if land[j0, i0] or out[j0, i0] >= 0:
                continue
            top = 0
            stack[top] = j0 * nx + i0
            out[j0, i0] = n
            while top >= 0:
                c = stack[top]
                top -= 1
                j = c // nx
                i = c % nx
                # neighbours across open faces
                if i > 0 and open_x[j, i] and out[j, i - 1] < 0:
                    out[j, i - 1] = n
                    top += 1
                    stack[top] = c - 1
                if i < nx - 1 and open_x[j, i + 1] and out[j, i + 1] < 0:
                    out[j, i + 1] = n
                    top += 1
                    stack[top] = c + 1
                if j > 0 and open_y[j, i] and out[j - 1, i] < 0:
                    out[j - 1, i] = n
                    top += 1
                    stack[top] = c - nx
                if j < ny - 1 and open_y[j + 1, i] and out[j + 1, i] < 0:
                    out[j + 1, i] = n
                    top += 1
                    stack[top] = c + nx
            n += 1
    return out, n


def water_components(grid) -> np.ndarray:
    """(ny, nx) the component of each water cell (−1 on land): cells joined through open faces,
    the water the front can cover."""
    coast = grid.coast
    labels, _ = _label(coast.land, coast.open_x, coast.open_y)
    return labels


def components_at(grid, labels: np.ndarray, point) -> frozenset:
    """The components of ``labels`` (:func:`water_components`) a point in the water belongs
    to: its cell's, or, when that cell's centre is on land (the point lies between the coast and
    the centres around it), those of the water centres of the 3 × 3 cells around it that it
    sees across the water. Empty for a point that sees none."""
    j, i = grid.cell_of(*point)
    if labels[j, i] >= 0:
        return frozenset([int(labels[j, i])])
    out = set()
    for jj in range(max(j - 1, 0), min(j + 2, grid.ny)):
        for ii in range(max(i - 1, 0), min(i + 2, grid.nx)):
            if labels[jj, ii] >= 0 and grid.coast.clear(np.asarray(point, dtype=float),
                                                        np.array([grid.xc[ii], grid.yc[jj]]))[0]:
                out.add(int(labels[jj, ii]))
    return frozenset(out)


@nb.njit(cache=True)
def _coast_distance(px, py, edges, ptr, idx, geom, reach):  # pragma: no cover - compiled
    # distance from a point to the coast edges within ``reach`` cells of it (inf if none)
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    i = int(np.floor((px - x0) / dx))
    j = int(np.floor((py - y0) / dy))
    best = np.inf
    for jj in range(max(j - reach, 0), min(j + reach + 1, ny)):
        for ii in range(max(i - reach, 0), min(i + reach + 1, nx)):
            c = jj * nx + ii
            for q in range(ptr[c], ptr[c + 1]):
                best = min(best, edge_distance(px, py, edges[idx[q]]))
    return best


@nb.njit(cache=True)
def _widest(labels, a, b, box, k, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    """The widest way through the water from component ``b`` to component ``a``: on the lattice
    of ``k`` points a cell across, inside the box of cells ``box = (j0, j1, i0, i1)``, each step
    a segment in the water, the path from a point in a cell of ``b`` to one in a cell of ``a``
    whose smallest distance to the coast is largest (a bottleneck search: points taken in order
    of the narrowest place on the best way to them). Returns the path's points (m, 2) from b's
    side and each point's distance to the coast (empty when there is none within the box)."""
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    j0, j1, i0, i1 = box
    W = (i1 - i0) * k
    H = (j1 - j0) * k
    parent = np.full(W * H, -2, dtype=np.int64)  # -2 unseen, -1 a start
    best = np.full(W * H, -1.0)  # the widest bottleneck found to each point
    clear = np.full(W * H, np.nan)  # each point's distance to the coast, when needed
    done = np.zeros(W * H, dtype=np.bool_)
    fx = dx / k
    fy = dy / k
    heap = [(0.0, np.int64(0))]
    heap.pop()
    for q in range(W * H):
        u = q % W
        v = q // W
        if labels[j0 + v // k, i0 + u // k] == b:
            x = x0 + i0 * dx + (u + 0.5) * fx
            y = y0 + j0 * dy + (v + 0.5) * fy
            if clear_one(x, y, x, y, edges, ptr, idx, land, geom):
                clear[q] = _coast_distance(x, y, edges, ptr, idx, geom, 2)
                best[q] = clear[q]
                parent[q] = -1
                heapq.heappush(heap, (-best[q], np.int64(q)))
    goal = -1
    while len(heap) and goal < 0:
        _, q = heapq.heappop(heap)
        if done[q]:
            continue
        done[q] = True
        if labels[j0 + (q // W) // k, i0 + (q % W) // k] == a:
            goal = q
            break
        u = q % W
        v = q // W
        x = x0 + i0 * dx + (u + 0.5) * fx
        y = y0 + j0 * dy + (v + 0.5) * fy
        for s in range(4):
            uu = u + (1, -1, 0, 0)[s]
            vv = v + (0, 0, 1, -1)[s]
            if uu < 0 or uu >= W or vv < 0 or vv >= H:
                continue
            r = vv * W + uu
            if done[r]:
                continue
            xx = x0 + i0 * dx + (uu + 0.5) * fx
            yy = y0 + j0 * dy + (vv + 0.5) * fy
            if np.isnan(clear[r]):
                if not clear_one(x, y, xx, yy, edges, ptr, idx, land, geom):
                    continue
                clear[r] = _coast_distance(xx, yy, edges, ptr, idx, geom, 2)
            elif not clear_one(x, y, xx, yy, edges, ptr, idx, land, geom):
                continue
            w = min(best[q], clear[r])
            if w > best[r]:
                best[r] = w
                parent[r] = q
                heapq.heappush(heap, (-w, np.int64(r)))
    if goal < 0:
        return np.zeros((0, 2)), np.zeros(0)
    n = 0
    q = goal
    while q >= 0:
        n += 1
        q = parent[q]
    out = np.empty((n, 2))
    d = np.empty(n)
    q = goal
    m = n - 1
    while q >= 0:
        out[m, 0] = x0 + i0 * dx + (q % W + 0.5) * fx
        out[m, 1] = y0 + j0 * dy + (q // W + 0.5) * fy
        d[m] = clear[q]
        m -= 1
        q = parent[q]
    return out, d


def closed_passages(grid, among=None) -> list[Passage]:
    """The passages of ``grid`` that its polygons leave open and its cells close (none for a
    grid given as a cell mask: the mask is its own coast).

    ``among`` (optional): the grid components to report passages from (say, the start's), each
    with every other component in the same body of the polygons' water; default all pairs with
    the largest component of each body.
    """
    import shapely

    if grid.geometry is None or not grid.has_land:
        return []
    labels = water_components(grid)
    n = int(labels.max()) + 1
    if n < 2:
        return []
    sizes = np.bincount(labels[labels >= 0], minlength=n)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    # one cell of each component, and the body of the polygons' water it lies in
    flat = labels.ravel()
    first = np.full(n, -1, dtype=np.int64)
    order = np.flatnonzero(flat >= 0)
    first[flat[order[::-1]]] = order[::-1]
    px, py = X.ravel()[first], Y.ravel()[first]
    box = shapely.box(grid.x[0], grid.y[0], grid.x[1], grid.y[1])
    land = shapely.make_valid(grid.geometry)
    bodies = shapely.get_parts(shapely.difference(box, land))
    body = np.full(n, -1, dtype=np.int64)
    for b, part in enumerate(bodies):
        shapely.prepare(part)
        hit = shapely.intersects_xy(part, px, py) & (body < 0)  # (a centre on the coast is water)
        body[hit] = b
    wanted = range(n) if among is None else sorted(set(int(a) for a in among if a >= 0))
    out = []
    coast = grid.coast
    args = (coast.edges, coast.ptr, coast.idx, coast.land, grid._geom)

    for b in np.unique(body[body >= 0]):
        members = [k for k in np.flatnonzero(body == b) if sizes[k] >= MIN_CELLS]
        if len(members) < 2:
            continue
        if among is None:
            main = max(members, key=lambda k: sizes[k])
            pairs = [(main, k) for k in members if k != main]
        else:
            pairs = sorted({(min(a, k), max(a, k)) for a in wanted if a in members
                            for k in members if k != a})
        for a, k in pairs:
            small, large = (k, a) if sizes[k] <= sizes[a] else (a, k)
            passage = _locate(labels, large, small, grid, args)
            if passage is not None:
                out.append(passage)
    return out


def _locate(labels, a, b, grid, args, margin: int = 24) -> Passage | None:
    """The narrowest point of the widest way through the water between components b and a: on
    the lattice of a quarter cell inside b's box widened by ``margin`` cells (then the whole
    grid, then a lattice of ``FINE`` points a cell across in the first box), else (a passage
    narrower than that lattice sees) the middle of their closest cells, width at most its
    spacing."""
    from scipy.spatial import cKDTree

    jj, ii = np.nonzero(labels == b)
    k = 4
    for widen, k in ((margin, 4), (max(grid.nx, grid.ny), 4), (margin, FINE)):
        box = (max(jj.min() - widen, 0), min(jj.max() + widen + 1, grid.ny),
               max(ii.min() - widen, 0), min(ii.max() + widen + 1, grid.nx))
        if (box[1] - box[0]) * (box[3] - box[2]) * k * k > MAX_LATTICE:
            continue
        path, d = _widest(labels, a, b, np.array(box, dtype=np.int64), k, *args)
        if len(path):
            q = int(np.argmin(d))
            return Passage(x=float(path[q, 0]), y=float(path[q, 1]), width=2.0 * float(d[q]),
                           sides=(int(a), int(b)))
    X, Y = np.meshgrid(grid.xc, grid.yc)
    A = np.stack([X[labels == a], Y[labels == a]], 1)
    B = np.stack([X[labels == b], Y[labels == b]], 1)
    if not len(A) or not len(B):
        return None
    d, idx = cKDTree(A).query(B)
    q = int(np.argmin(d))
    mx, my = 0.5 * (A[idx[q]] + B[q])
    return Passage(x=float(mx), y=float(my), width=min(grid.dx, grid.dy) / k, sides=(int(a), int(b)),
                   at_most=True)

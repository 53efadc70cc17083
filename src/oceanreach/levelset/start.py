"""The exact small-time reachable set of a point start, by characteristics.

A point start ``φ0 = |x − s|`` is never negative on a grid, and a disc a few cells wide that
shrinks with the grid caps the convergence at first order (its curvature ~ 1/h). Instead the
front is started at ``t0 + τ`` from the *exact* reachable set at that time, a set of fixed size:
the characteristics of Eq. (3), ``H = F|p| + V·p``,

    dx/dt = F p/|p| + V(x, t),      dp/dt = −(∇V)ᵀ p,      x(t0) = s,  p(t0) = (cos θ, sin θ),

are integrated (RK4) for M initial directions θ. Before caustics form — τ is small — every
extremal reaches the front, so the end points trace the front, and each ray is the optimal route
to its end point with heading ``p/|p|``: the backtracked route follows the ray inside this set.
"""

from __future__ import annotations

from dataclasses import dataclass

import numba as nb
import numpy as np

from oceanreach.coast import clear_one, edge_distance, first_crossing, on_land_one
from oceanreach.errors import FlowError, PlacedError
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.kernels import FASTMATH

__all__ = ["StartFront", "initial_phi", "signed_distance", "start_front"]


def nearest_edges(poly: np.ndarray, points: np.ndarray):
    """For each point, the polygon edge (k, k+1) nearest it and the fraction along it."""
    a = poly
    e = np.roll(poly, -1, axis=0) - a
    ee = np.einsum("ij,ij->i", e, e)
    d = points[:, None, :] - a[None, :, :]  # (n, M, 2)
    w = np.clip(np.einsum("nmi,mi->nm", d, e) / np.where(ee > 0, ee, 1.0), 0.0, 1.0)
    gap = d - w[..., None] * e[None]
    k = np.argmin(np.einsum("nmi,nmi->nm", gap, gap), axis=1)
    return k, w[np.arange(points.shape[0]), k]


@dataclass(frozen=True, kw_only=True, eq=False)
class StartFront:
    """The characteristics from the start over ``[t0, t0 + tau]``.

    ``times`` (n+1,), ``xs`` and ``ps`` (n+1, M, 2): positions and unit costates (headings) of
    the M rays at those times.
    """

    start: tuple[float, float]
    t0: float
    tau: float
    speed: float
    times: np.ndarray
    xs: np.ndarray
    ps: np.ndarray

    @property
    def polygon(self) -> np.ndarray:
        """The front at ``t0 + tau``, (M, 2), counter-clockwise."""
        return self.xs[-1]

    @property
    def stopped(self) -> np.ndarray:
        """(M,) rays that reached the coast and stopped there."""
        return np.all(self.xs[-1] == self.xs[-2], axis=1)

    def _pair(self, k: int, wk: float) -> tuple[int, int, float]:
        # the rays (k, k + 1) a point of the front's edge k at fraction wk lies between, and
        # the weight of the second; a ray stopped at the coast is not mixed with a free one
        # (their mean could cut the coast's corner): the free one alone
        M = self.xs.shape[1]
        k1 = (k + 1) % M
        st = self.stopped
        if st[k] != st[k1]:
            wk = 0.0 if st[k1] else 1.0
        return k, k1, wk

    @property
    def centre(self) -> tuple[float, float]:
        c = self.polygon.mean(axis=0)
        return float(c[0]), float(c[1])

    @property
    def radius(self) -> float:
        return float(np.max(np.hypot(*(self.polygon - np.asarray(self.centre)).T)))

    def arrival(self, x, y) -> np.ndarray:
        """First arrival time at points inside the set: the root of the signed distance to the
        front, interpolated in time by a cubic through four consecutive ray fronts."""
        pts = np.stack([np.asarray(x, dtype=float).ravel(), np.asarray(y, dtype=float).ravel()], 1)
        nodes = np.empty((4, pts.shape[0]), dtype=np.int64)
        dn = np.empty((4, pts.shape[0]))
        j = _bracket_fronts(self.xs, np.asarray(self.start, dtype=float), pts, nodes, dn)
        tn = self.times[nodes]
        ta, tb = self.times[j - 1], self.times[j]
        return _cubic_roots(tn, dn, ta, tb).reshape(np.shape(x))

    def track_until(self, point, t: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The ray that reaches ``point`` at time ``t`` (``t0 < t <= t0 + tau``: a point the
        start front already holds), cut there: times, positions and headings from the start.
        The front at ``t`` is interpolated linearly between the rays' stored times."""
        tn = self.times
        j = int(np.clip(np.searchsorted(tn, t, side="left"), 1, tn.size - 1))
        f = (t - tn[j - 1]) / (tn[j] - tn[j - 1])
        poly = (1.0 - f) * self.xs[j - 1] + f * self.xs[j]
        k, wk = nearest_edges(poly, np.asarray(point, dtype=float).reshape(1, 2))
        k, k1, wk = self._pair(int(k[0]), float(wk[0]))
        xy = (1 - wk) * self.xs[:j, k] + wk * self.xs[:j, k1]
        xy[0] = self.start
        p = (1 - wk) * self.ps[:j + 1, k] + wk * self.ps[:j + 1, k1]
        p_end = (1.0 - f) * p[j - 1] + f * p[j]
        times = np.append(tn[:j], t)
        xy = np.vstack([xy, np.asarray(point, dtype=float)[None]])
        heading = np.arctan2(np.append(p[:j, 1], p_end[1]), np.append(p[:j, 0], p_end[0]))
        return times, xy, heading

    def track(self, point) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The ray ending nearest ``point`` (interpolated between neighbouring rays): times,
        positions (n+1, 2) and headings (n+1,) from the start to the front."""
        poly = self.polygon
        a = poly
        b = np.roll(poly, -1, axis=0)
        e = b - a
        ee = np.einsum("ij,ij->i", e, e)  # zero for rays stopped together at a coast
        w = np.clip(np.einsum("ij,ij->i", np.asarray(point) - a, e) / np.where(ee > 0, ee, 1.0), 0, 1)
        k = int(np.argmin(np.hypot(*(a + w[:, None] * e - np.asarray(point)).T)))
        k, k1, wk = self._pair(k, float(w[k]))
        xy = (1 - wk) * self.xs[:, k] + wk * self.xs[:, k1]
        xy[0] = self.start  # exactly, not up to the interpolation's round-off
        p = (1 - wk) * self.ps[:, k] + wk * self.ps[:, k1]
        return self.times.copy(), xy, np.arctan2(p[:, 1], p[:, 0])


#: a front that folds is halved down to this fraction of two cells' travel (1/512 of a cell: a
#: start tens of metres off a coast on a 3 km grid, in a current faster than the vehicle towards
#: the coast, has a front that folds at an eighth of a cell, where the rays that reach the coast
#: stop and their chord crosses the others)
SMALLEST_FOLDED = 1.0 / 1024.0

_OFFSETS = np.array([[0.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [0.0, 1.0], [0.0, -1.0]])


@nb.njit(cache=True)
def _stencil(x, delta, lo, hi, pts):  # pragma: no cover - compiled
    # pts[:, q, k]: ray k's point and its four neighbours at ±delta, clipped to the domain (a
    # ray that leaves it sees the current at its edge; such a front is not used)
    for k in range(x.shape[0]):
        for q in range(5):
            for c in range(2):
                pts[c, q, k] = min(max(x[k, c] + delta * _OFFSETS[q, c], lo[c]), hi[c])


@nb.njit(cache=True, inline="always")
def _derivatives(u, v, dry, one_sided, ip, im, k, delta):  # pragma: no cover - compiled
    # (∂u, ∂v) along the axis of stencil points ip (+delta) and im (−delta) of ray k: central,
    # or next to land one-sided on the water side, or zero with land on both sides
    if not one_sided or (not dry[ip, k] and not dry[im, k]):
        return (u[ip, k] - u[im, k]) / (2.0 * delta), (v[ip, k] - v[im, k]) / (2.0 * delta)
    if not dry[ip, k]:
        return (u[ip, k] - u[0, k]) / delta, (v[ip, k] - v[0, k]) / delta
    if not dry[im, k]:
        return (u[0, k] - u[im, k]) / delta, (v[0, k] - v[im, k]) / delta
    return 0.0, 0.0


@nb.njit(cache=True)
def _characteristics(u, v, dry, mask_nan, one_sided, p, speed, delta, dx_out, dp_out):  # pragma: no cover
    """The right-hand sides ``dx/dt = F p/|p| + V`` and ``dp/dt = −(∇V)ᵀ p`` of the rays from
    the current at their stencils (u, v: (5, M)). A missing value on a ``dry`` point is still
    water (``mask_nan``); ``one_sided``: next to land, one-sided differences on the water side
    (the coast is no gradient). Returns ``(component, q, k)`` of a missing value in the water,
    or ``(-1, -1, -1)``."""
    M = u.shape[1]
    if mask_nan:
        for comp in (u, v):
            for q in range(5):
                for k in range(M):
                    if not np.isfinite(comp[q, k]) and dry[q, k]:
                        comp[q, k] = 0.0
    for c in range(2):
        comp = u if c == 0 else v
        for q in range(5):
            for k in range(M):
                if not np.isfinite(comp[q, k]):
                    return c, q, k
    for k in range(M):
        # ∂u/∂x, ∂v/∂x, then ∂u/∂y, ∂v/∂y
        dudx, dvdx = _derivatives(u, v, dry, one_sided, 1, 2, k, delta)
        dudy, dvdy = _derivatives(u, v, dry, one_sided, 3, 4, k, delta)
        norm = np.hypot(p[k, 0], p[k, 1])
        dx_out[k, 0] = speed * (p[k, 0] / norm) + u[0, k]
        dx_out[k, 1] = speed * (p[k, 1] / norm) + v[0, k]
        dp_out[k, 0] = -(dudx * p[k, 0] + dvdx * p[k, 1])
        dp_out[k, 1] = -(dudy * p[k, 0] + dvdy * p[k, 1])
    return -1, -1, -1


class _Characteristics:
    """The rays' right-hand side in ``flow`` on ``grid``: the current at each ray's point and
    its four neighbours at ±delta in one call of the flow. A current missing on land (NaN in
    model output) is taken as still water there: rays that reach land are clipped by it, and
    only water points must have a current."""

    def __init__(self, flow: Flow, grid: Grid, M: int, delta: float) -> None:
        self.flow, self.grid, self.delta = flow, grid, delta
        self.pts = np.empty((2, 5, M))
        self.dry = np.zeros((5, M), dtype=np.bool_)
        self.lo = np.array([grid.x[0], grid.y[0]], dtype=float)
        self.hi = np.array([grid.x[1], grid.y[1]], dtype=float)

    def __call__(self, x: np.ndarray, p: np.ndarray, t: float, speed: float):
        grid, pts, dry = self.grid, self.pts, self.dry
        _stencil(x, self.delta, self.lo, self.hi, pts)
        M = x.shape[0]
        u, v = self.flow.velocity(pts[0].ravel(), pts[1].ravel(), t)
        u = np.array(u, dtype=float).reshape(5, M)
        v = np.array(v, dtype=float).reshape(5, M)
        if grid.land is not None:
            dry = grid.dry(pts[0].ravel(), pts[1].ravel()).reshape(5, M)
        a = np.empty((M, 2))
        b = np.empty((M, 2))
        c, q, k = _characteristics(u, v, dry, grid.land is not None, grid.has_land, p, speed,
                                   self.delta, a, b)
        if c >= 0:
            comp = (u, v)[c]
            point = x[k] + self.delta * _OFFSETS[q]
            raise FlowError.not_finite("uv"[c], comp[q, k], point[0], point[1], t)
        return a, b


def _rays(flow, start, t0, tau, speed, M, n, delta, grid, abort=None):
    """The M rays from ``start`` over ``[t0, t0 + tau]`` in n RK4 steps: ``(times, xs, ps)``,
    or None as soon as ``abort(points, t)`` is true of a step's new points."""
    theta = 2 * np.pi * np.arange(M) / M
    x = np.tile(np.asarray(start, dtype=float), (M, 1))
    p = np.stack([np.cos(theta), np.sin(theta)], 1)
    xs = np.empty((n + 1, M, 2))
    ps = np.empty((n + 1, M, 2))
    xs[0], ps[0] = x, p
    h = tau / n
    rhs = _Characteristics(flow, grid, M, delta)

    t = t0
    coast = grid.coast if grid.has_land else None
    stopped = np.zeros(M, dtype=np.bool_)
    for j in range(n):
        a1, b1 = rhs(x, p, t, speed)
        a2, b2 = rhs(x + 0.5 * h * a1, p + 0.5 * h * b1, t + 0.5 * h, speed)
        a3, b3 = rhs(x + 0.5 * h * a2, p + 0.5 * h * b2, t + 0.5 * h, speed)
        a4, b4 = rhs(x + h * a3, p + h * b3, t + h, speed)
        x_new = x + h / 6 * (a1 + 2 * a2 + 2 * a3 + a4)
        p_new = p + h / 6 * (b1 + 2 * b2 + 2 * b3 + b4)
        p_new = p_new / np.hypot(p_new[:, 0], p_new[:, 1])[:, None]
        if coast is not None:
            # a ray that reaches the coast stops there (just short of it)
            _stop_at_coast(x, x_new, p, p_new, stopped, coast.edges, coast.ptr, coast.idx,
                           coast.land, grid._geom)
        x, p = x_new, p_new
        t += h
        xs[j + 1], ps[j + 1] = x, p
        if abort is not None and abort(x, t0 + h * (j + 1)):
            return None
    return t0 + h * np.arange(n + 1), xs, ps


@nb.njit(cache=True)
def _stop_at_coast(x, x_new, p, p_new, stopped, edges, ptr, idx, land, geom):  # pragma: no cover
    # rays whose step crosses the coast end just before it and stay there (with their heading)
    nx = int(geom[4])
    ny = int(geom[5])
    cells = np.empty(64, dtype=np.int64)
    for k in range(x.shape[0]):
        if stopped[k]:
            x_new[k, 0] = x[k, 0]
            x_new[k, 1] = x[k, 1]
            p_new[k, 0] = p[k, 0]
            p_new[k, 1] = p[k, 1]
            continue
        if clear_one(x[k, 0], x[k, 1], x_new[k, 0], x_new[k, 1], edges, ptr, idx, land, geom):
            continue
        # the cells around the step (a step is under a cell long)
        i0 = int(np.floor((min(x[k, 0], x_new[k, 0]) - geom[0]) / geom[2]))
        j0 = int(np.floor((min(x[k, 1], x_new[k, 1]) - geom[1]) / geom[3]))
        m = 0
        for j in range(max(j0 - 1, 0), min(j0 + 3, ny)):
            for i in range(max(i0 - 1, 0), min(i0 + 3, nx)):
                if m < cells.shape[0]:
                    cells[m] = j * nx + i
                    m += 1
        f = first_crossing(x[k, 0], x[k, 1], x_new[k, 0], x_new[k, 1], edges, ptr, idx, cells[:m])
        f = max(f - 1e-3, 0.0)
        x_new[k, 0] = x[k, 0] + f * (x_new[k, 0] - x[k, 0])
        x_new[k, 1] = x[k, 1] + f * (x_new[k, 1] - x[k, 1])
        p_new[k, 0] = p[k, 0]
        p_new[k, 1] = p[k, 1]
        stopped[k] = True


def start_front(flow: Flow, grid: Grid, start, speed: float, t0: float, radius: float,
                *, n: int = 24, obstacles=(), clearance: float = 0.0,
                shrink: bool = True) -> StartFront | None:
    """The start front of size ``radius`` (τ = radius / F), halved until it neither touches
    land nor leaves the domain nor has folded (a caustic), and until its rays stay
    ``clearance`` away from every obstacle (at the rays' own times).

    It is never made smaller than two cells, which the scheme could not resolve: a start that
    close to a coast or the domain's edge keeps a front that overlaps them. Its water part is
    then the exact set where the coast is straight at that scale (the walls only clip it), and
    land cells never take values from it. Only a front that still folds at two cells (a start
    on a coast's corner in a sheared current: the rays that reach the coast stop there and
    their chord crosses the others) is halved further, to 1/512 of a cell at the least;
    arrival times near such a start are then accurate to about a cell.

    ``shrink=False`` asks for the front of the full ``radius`` only: None when it folds, touches
    land or an obstacle, or leaves the domain.
    """
    h = max(grid.dx, grid.dy)
    M = int(max(256, np.ceil(2 * np.pi * radius / (0.25 * min(grid.dx, grid.dy)))))
    delta = 1e-3 * min(grid.dx, grid.dy)
    tau = radius / speed
    smallest = 2.0 * h / speed

    def blocked(x, t):
        # a front whose rays come within a cell of the coast or near an obstacle is not clear:
        # a try that would be halved for it stops there
        if grid.has_land and _near_coast(x, h, grid):
            return True
        return not _clear_of(obstacles, np.array([t]), x[None], clearance)

    while True:
        # a try at more than two cells is halved when it is not clear, as when it folds
        rays = _rays(flow, start, t0, tau, speed, M, n, delta, grid,
                     abort=blocked if not shrink or tau > smallest * (1 + 1e-9) else None)
        if rays is None:
            if not shrink:
                return None
            tau = max(0.5 * tau, smallest)
            continue
        times, xs, ps = rays
        poly = xs[-1]
        if not _simple(poly):
            if not shrink:
                return None
            if tau <= SMALLEST_FOLDED * smallest * (1 + 1e-9):
                raise PlacedError(
                    f"the start front from {{0}} at {{t}} folds even at 1/{0.5 / SMALLEST_FOLDED:g} of "
                    "a cell: the current's gradient (or a corner of the coast at the start) is "
                    "unresolved by the grid there; refine the grid", points=[start], t=t0)
            tau = max(0.5 * tau, smallest) if tau > smallest * (1 + 1e-9) else 0.5 * tau
            continue
        lo = np.array([grid.x[0], grid.y[0]]) + 1.5 * h
        hi = np.array([grid.x[1], grid.y[1]]) - 1.5 * h
        clear = bool(((poly > lo) & (poly < hi)).all()) and not _touches_land(grid, xs, h) \
            and _clear_of(obstacles, times, xs, clearance)
        if not shrink and not clear:
            return None
        if clear or tau <= smallest * (1 + 1e-9):
            break
        tau = max(0.5 * tau, smallest)
    return StartFront(start=tuple(map(float, start)), t0=t0, tau=tau, speed=speed, times=times,
                      xs=xs, ps=ps)


def _clear_of(obstacles, times, xs, clearance: float) -> bool:
    # every ray point at least ``clearance`` from every obstacle at the same time
    tt = np.broadcast_to(times[:, None], xs.shape[:2])
    return all(float(np.min(ob.signed_distance(xs[..., 0], xs[..., 1], tt))) >= clearance
               for ob in obstacles)


def _simple(poly: np.ndarray) -> bool:
    """True while the front traced by the rays (in the order of their initial directions) is a
    simple counter-clockwise curve: no caustic (crossing rays) has formed yet, so every ray
    still reaches the front. (A strong shear may make the front long and thin, not star-shaped,
    and still exact.)"""
    import shapely

    ring = shapely.LinearRing(poly)
    return bool(ring.is_simple and ring.is_ccw)


def _touches_land(grid: Grid, xs: np.ndarray, margin: float) -> bool:
    # whether a ray comes within ``margin`` of the coast (stopped rays are on it)
    return grid.has_land and _near_coast(xs.reshape(-1, 2), margin, grid)


def _near_coast(pts: np.ndarray, margin: float, grid: Grid) -> bool:
    coast = grid.coast
    return bool(_within_of_coast(np.ascontiguousarray(pts, dtype=float), margin, coast.edges, coast.ptr,
                                 coast.idx, coast.land, grid._geom))


@nb.njit(cache=True)
def _within_of_coast(pts, margin, edges, ptr, idx, land, geom):  # pragma: no cover - compiled
    # whether a point lies on land or within ``margin`` of a coast edge
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    for k in range(pts.shape[0]):
        px, py = pts[k, 0], pts[k, 1]
        if on_land_one(px, py, edges, ptr, idx, land, geom):
            return True
        i0 = max(int(np.floor((px - margin - x0) / dx)), 0)
        i1 = min(int(np.floor((px + margin - x0) / dx)), nx - 1)
        j0 = max(int(np.floor((py - margin - y0) / dy)), 0)
        j1 = min(int(np.floor((py + margin - y0) / dy)), ny - 1)
        for j in range(j0, j1 + 1):
            for i in range(i0, i1 + 1):
                c = j * nx + i
                for q in range(ptr[c], ptr[c + 1]):
                    if edge_distance(px, py, edges[idx[q]]) < margin:
                        return True
    return False


@nb.njit(cache=True, fastmath=FASTMATH)
def _menger(ax, ay, bx, by, cx, cy):
    # signed curvature of the circle through three points (positive turning left)
    cross = (bx - ax) * (cy - by) - (by - ay) * (cx - bx)
    den = np.hypot(bx - ax, by - ay) * np.hypot(cx - bx, cy - by) * np.hypot(cx - ax, cy - ay)
    return 2.0 * cross / den if den > 0.0 else 0.0


@nb.njit(cache=True, fastmath=FASTMATH)
def _curvatures(poly):
    # the curvature at each chord (k, k+1): the mean of the circles through its neighbours
    M = poly.shape[0]
    kap = np.empty(M)
    for k in range(M):
        a = poly[(k - 1) % M]
        b = poly[k]
        c = poly[(k + 1) % M]
        d = poly[(k + 2) % M]
        kap[k] = 0.5 * (_menger(a[0], a[1], b[0], b[1], c[0], c[1])
                        + _menger(b[0], b[1], c[0], c[1], d[0], d[1]))
    return kap


@nb.njit(cache=True, fastmath=FASTMATH)
def _distance_one(poly, kap, px, py):
    # signed_distance of one point
    M = poly.shape[0]
    best = np.inf
    best_t = 0.0
    best_k = 0
    inside = False
    for k in range(M):
        ax = poly[k, 0]
        ay = poly[k, 1]
        bx = poly[(k + 1) % M, 0]
        by = poly[(k + 1) % M, 1]
        ex = bx - ax
        ey = by - ay
        ll = ex * ex + ey * ey
        t = 0.0
        if ll > 0.0:
            t = min(max(((px - ax) * ex + (py - ay) * ey) / ll, 0.0), 1.0)
        qx = ax + t * ex - px
        qy = ay + t * ey - py
        d = qx * qx + qy * qy
        if d < best:
            best = d
            best_t = t
            best_k = k
        if (ay > py) != (by > py):
            xc = ax + (py - ay) * ex / (by - ay)
            if px < xc:
                inside = not inside
    k = best_k
    ex = poly[(k + 1) % M, 0] - poly[k, 0]
    ey = poly[(k + 1) % M, 1] - poly[k, 1]
    sag = 0.5 * kap[k] * (ex * ex + ey * ey) * best_t * (1.0 - best_t)
    d = -np.sqrt(best) if inside else np.sqrt(best)
    return d - sag


@nb.njit(cache=True, fastmath=FASTMATH)
def signed_distance(poly, pts):
    """Signed distance of points to the smooth closed curve through the vertices of a
    counter-clockwise polygon (negative inside; even–odd rule).

    The distance to a chord is corrected by the sagitta of the arc through its end points,
    ``κ l² t (1 − t) / 2`` with κ from the neighbouring vertices, so the error falls from
    O(κ l²) to O(κ³ l⁴)."""
    kap = _curvatures(poly)
    out = np.empty(pts.shape[0])
    for q in range(pts.shape[0]):
        out[q] = _distance_one(poly, kap, pts[q, 0], pts[q, 1])
    return out


@nb.njit(cache=True)
def _cubic_roots(tn, dn, ta, tb):
    """For each point q, the root in ``[ta[q], tb[q]]`` of the cubic through ``(tn[:, q],
    dn[:, q])`` (Lagrange form), by 60 bisections (to round-off)."""
    out = np.empty(ta.size)
    for q in range(ta.size):
        a, b = ta[q], tb[q]
        fa = _lagrange(tn[:, q], dn[:, q], a)
        for _ in range(60):
            m = 0.5 * (a + b)
            fm = _lagrange(tn[:, q], dn[:, q], m)
            if np.sign(fm) == np.sign(fa):
                a, fa = m, fm
            else:
                b = m
        out[q] = 0.5 * (a + b)
    return out


@nb.njit(cache=True)
def _lagrange(tn, dn, t):
    out = 0.0
    for a in range(4):
        w = 1.0
        for b in range(4):
            if b != a:
                w *= (t - tn[b]) / (tn[a] - tn[b])
        out += w * dn[a]
    return out


@nb.njit(cache=True, fastmath=FASTMATH)
def _bracket_fronts(xs, start, pts, nodes, dn):
    """For each point, the first stored front that holds it (j ≥ 1; n when none does), by
    bisection (the fronts are nested, so the signed distance falls with j), and the signed
    distances ``dn`` to the four fronts ``nodes`` (j − 2 … j + 1, kept inside 0 … n)."""
    n = xs.shape[0] - 1
    kaps = np.empty((n + 1, xs.shape[1]))
    for j in range(1, n + 1):
        kaps[j] = _curvatures(xs[j])
    first = np.empty(pts.shape[0], dtype=np.int64)
    for q in range(pts.shape[0]):
        px = pts[q, 0]
        py = pts[q, 1]
        lo = 0  # D(lo) > 0 (the point start's front is the start itself)
        hi = n + 1  # D(hi) <= 0, n + 1 standing for "no front"
        while hi - lo > 1:
            mid = (lo + hi) // 2
            if _distance_one(xs[mid], kaps[mid], px, py) <= 0.0:
                hi = mid
            else:
                lo = mid
        j = min(hi, n)
        first[q] = j
        a = min(max(j - 2, 0), n - 3)
        for m in range(4):
            nodes[m, q] = a + m
            if a + m == 0:
                dn[m, q] = np.hypot(px - start[0], py - start[1])
            else:
                dn[m, q] = _distance_one(xs[a + m], kaps[a + m], px, py)
    return first


def initial_phi(front: StartFront, grid: Grid, width: float) -> np.ndarray:
    """Signed distance to the start front, clamped to ``±width``, on the cell centres (ny, nx)."""
    phi = np.full((grid.ny, grid.nx), width)
    poly = front.polygon
    lo = poly.min(axis=0) - width
    hi = poly.max(axis=0) + width
    i0, i1 = np.searchsorted(grid.xc, [lo[0], hi[0]])
    j0, j1 = np.searchsorted(grid.yc, [lo[1], hi[1]])
    X, Y = np.meshgrid(grid.xc[i0:i1], grid.yc[j0:j1])
    d = signed_distance(poly, np.stack([X.ravel(), Y.ravel()], 1)).reshape(X.shape)
    phi[j0:j1, i0:i1] = np.clip(d, -width, width)
    return phi

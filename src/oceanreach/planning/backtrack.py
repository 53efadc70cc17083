"""Backtracking the optimal route from the arrival-time field (Eq. 8, A.4).

On the front at time t the outward normal ``∇φ/|∇φ|`` equals ``∇T/|∇T|``, so the route needs
only the arrival-time field T(x): from the goal at its arrival time, integrate

    dX/dt = F ∇T/|∇T| + V(X, t)

backward in time (classical RK4), and after each step project the point back onto the isochrone
``T(X) = t`` (one Newton step along ∇T, as in Appendix A.2). Two places need care:

* **the start**: T has a cone point there. Inside the start front the route follows the
  characteristic that ends where the backtracked route meets the front (exact, see
  :mod:`oceanreach.levelset.start`);
* **where optimal routes meet**: T has a ridge (a kink). Gradients are taken one-sided towards
  the earlier-reached neighbour wherever the two one-sided slopes disagree, so each route follows
  one of the two branches; a goal on a ridge is flagged (``Route.unique = False``).
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.errors import BacktrackFailure
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.start import signed_distance
from oceanreach.planning.route import Route

__all__ = ["arrival_gradient", "backtrack"]

#: cells between the backtracked point at the start front's time and that front beyond which
#: the route is lost (BacktrackFailure)
MAX_GAP = 2.0



def _axis_gradient(T: np.ndarray, axis: int, h: float) -> np.ndarray:
    """Derivative of T along one axis: centred where smooth, one-sided towards the smaller
    (upwind) neighbour at kinks and next to unreached or land cells, and zero across a channel
    one cell wide (land on both sides: the front cannot have come from either)."""
    T = np.asarray(T, dtype=float)
    out = np.empty_like(T)
    _gradient_kernel(T if axis == 1 else T.T, float(h), out if axis == 1 else out.T)
    return out


@nb.njit(cache=True)
def _gradient_kernel(T, h, out):  # pragma: no cover - compiled
    # _axis_gradient along the last axis (rows of T), element by element
    nan = np.nan
    for a in range(T.shape[0]):
        n = T.shape[1]
        for b in range(n):
            c = T[a, b]
            tm = T[a, b - 1] if b > 0 else nan
            tp = T[a, b + 1] if b < n - 1 else nan
            dm = (c - tm) / h
            dp = (tp - c) / h
            if np.isnan(dp):
                g = dm
            elif np.isnan(dm):
                g = dp
            elif abs(dp - dm) > 0.5 * max(abs(dp), abs(dm)):  # a kink: one-sided, upwind
                g = dm if tm <= tp else dp
            else:
                g = 0.5 * (dm + dp)
            if np.isnan(tm) and np.isnan(tp) and np.isfinite(c):
                g = 0.0
            out[a, b] = g


def arrival_gradient(result: ReachResult) -> tuple[np.ndarray, np.ndarray]:
    """``∇T`` at the cell centres, shapes (ny, nx); NaN where T is unknown."""
    T = result.arrival
    return _axis_gradient(T, 1, result.grid.dx), _axis_gradient(T, 0, result.grid.dy)


def _into_water(grid, p: np.ndarray) -> np.ndarray:
    """The point, moved into the domain and, if it fell into a land cell, onto the nearest
    point of a neighbouring water cell: the front lives in water cells only, so the route
    does too (the coast is the cells' staircase)."""
    p = np.array([np.clip(p[0], grid.x[0], grid.x[1]), np.clip(p[1], grid.y[0], grid.y[1])])
    if grid.land is None:
        return p
    j, i = grid.cell_of(p[0], p[1])
    if not grid.land[j, i]:
        return p
    return into_water_many(grid, p[None])[0]


def into_water_many(grid, p: np.ndarray) -> np.ndarray:
    """Points (n, 2) in the domain, in land cells, each onto the nearest point of a water cell
    among the 5 × 5 cells around it (left where there is none; the first of equally near
    cells, row by row)."""
    i = np.clip(np.floor((p[:, 0] - grid.x[0]) / grid.dx).astype(int), 0, grid.nx - 1)
    j = np.clip(np.floor((p[:, 1] - grid.y[0]) / grid.dy).astype(int), 0, grid.ny - 1)
    off = np.arange(-2, 3)
    ii = i[:, None, None] + off[None, None, :]
    jj = j[:, None, None] + off[None, :, None]
    inside = (ii >= 0) & (ii < grid.nx) & (jj >= 0) & (jj < grid.ny)
    wet = inside & ~grid.land[np.clip(jj, 0, grid.ny - 1), np.clip(ii, 0, grid.nx - 1)]
    eps = 1e-9 * min(grid.dx, grid.dy)
    x0 = grid.x[0] + ii * grid.dx
    y0 = grid.y[0] + jj * grid.dy
    shape = wet.shape
    qx = np.broadcast_to(np.clip(p[:, 0, None, None], x0 + eps, x0 + grid.dx - eps), shape)
    qy = np.broadcast_to(np.clip(p[:, 1, None, None], y0 + eps, y0 + grid.dy - eps), shape)
    d = np.where(wet, np.hypot(qx - p[:, 0, None, None], qy - p[:, 1, None, None]), np.inf)
    d = d.reshape(len(p), -1)
    k = np.argmin(d, axis=1)
    rows = np.arange(len(p))
    found = np.isfinite(d[rows, k])
    out = np.array(p, dtype=float)
    out[found, 0] = qx.reshape(len(p), -1)[rows, k][found]
    out[found, 1] = qy.reshape(len(p), -1)[rows, k][found]
    return out


def causal(T: np.ndarray, grid, speed: float, t_start: float, sweeps: int = 10_000) -> np.ndarray:
    """``T`` without local minima outside the start front (``T <= t_start``, exact from the
    rays): a cell reached no later than all its 8 neighbours is raised to
    ``min over them of T + distance / speed`` (``speed`` = F + max |V|, the fastest the front
    can cross to it), repeated until none is left.

    A reachable cell away from the start is reached along a ray from a neighbour's side, so a
    smooth field has no such minimum and is left exactly as it is. The discrete front can leave
    them in channels a cell or two wide with a strong current along them: a pocket reached
    before all its neighbours, where the gradient of T points nowhere out."""
    T = np.array(T, dtype=float, copy=True)
    ny, nx = T.shape
    hx, hy = grid.dx, grid.dy
    offsets = [(dj, di, np.hypot(di * hx, dj * hy) / speed) for dj in (-1, 0, 1) for di in (-1, 0, 1)
               if dj or di]
    fixed = ~np.isfinite(T) | (T <= t_start)
    big = np.inf
    for _ in range(sweeps):
        P = np.pad(np.where(np.isfinite(T), T, big), 1, constant_values=big)
        lower = np.full_like(T, big)
        least = np.full_like(T, big)
        for dj, di, cost in offsets:
            nb = P[1 + dj:1 + dj + ny, 1 + di:1 + di + nx]
            least = np.minimum(least, nb)
            lower = np.minimum(lower, nb + cost)
        bad = ~fixed & (T <= least) & np.isfinite(least)
        if not bad.any():
            break
        T[bad] = lower[bad]
    return T


def _reanchor(grid, T: np.ndarray, p: np.ndarray, t: float, lag: float) -> np.ndarray:
    """``p``, or — when the field says the front reached ``p`` more than ``lag`` after ``t``
    (the route is ahead of the front, which happens in channels a cell or two wide, where the
    discrete field has local minima the gradient cannot lead out of) — the centre of the
    nearest water cell within two cells reached by ``t`` (the latest such arrival first)."""
    i = int(np.clip((p[0] - grid.x[0]) / grid.dx, 0, grid.nx - 1))
    j = int(np.clip((p[1] - grid.y[0]) / grid.dy, 0, grid.ny - 1))
    here = T[j, i]
    if np.isfinite(here) and here <= t + lag:
        return p
    j0, j1, i0, i1 = max(j - 2, 0), min(j + 3, grid.ny), max(i - 2, 0), min(i + 3, grid.nx)
    block = T[j0:j1, i0:i1]
    ok = np.isfinite(block) & (block <= t)
    if not ok.any():
        return p
    jj, ii = np.nonzero(ok)
    xc, yc = grid.xc[i0 + ii], grid.yc[j0 + jj]
    d = np.hypot(xc - p[0], yc - p[1])
    k = int(np.lexsort((d, -block[jj, ii]))[0])
    return np.array([xc[k], yc[k]])


def _out_of_obstacles(obstacles, p: np.ndarray, t: float, clearance: float) -> np.ndarray:
    """The point, pushed out along the distance gradient of any obstacle it is closer to
    than ``clearance`` at time ``t``: the front never holds points inside an obstacle, so
    the route does not either (where it would, the zero level it is projected onto is the
    edge that a moving obstacle is cutting into the reached set, which no route follows)."""
    for ob in obstacles:
        d = float(ob.signed_distance(p[0], p[1], t))
        if d >= clearance:
            continue
        e = 1e-6 + 1e-3 * clearance
        gx = float(ob.signed_distance(p[0] + e, p[1], t) - ob.signed_distance(p[0] - e, p[1], t))
        gy = float(ob.signed_distance(p[0], p[1] + e, t) - ob.signed_distance(p[0], p[1] - e, t))
        n = np.hypot(gx, gy)
        if n > 0:
            p = p + (clearance - d) * np.array([gx, gy]) / n
    return p


def _bilinear(fields, j, i, tx, ty):
    # bilinear values of cell-centred fields from cell (j, i) at fractions (tx, ty), weighting
    # the finite corners only
    return [_bilinear_one(f, j, i, tx, ty) for f in fields]


@nb.njit(cache=True)
def _bilinear_one(f, j, i, tx, ty):  # pragma: no cover - compiled
    w = ((1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty)
    v = (f[j, i], f[j, i + 1], f[j + 1, i], f[j + 1, i + 1])
    num = 0.0
    den = 0.0
    for k in range(4):
        if np.isfinite(v[k]):
            num += w[k] * v[k]
            den += w[k]
    return num / den if den > 1e-12 else np.nan


@nb.njit(cache=True)
def _levels_at(P, dx, dy, j, i, tx, ty):  # pragma: no cover - compiled
    # φ and its gradient (as _axis_gradient) on the block P, bilinear at cell (j, i) + (tx, ty)
    gx = np.empty_like(P)
    gy = np.empty_like(P)
    _gradient_kernel(P, dx, gx)
    _gradient_kernel(P.T, dy, gy.T)
    return (_bilinear_one(P, j, i, tx, ty), _bilinear_one(gx, j, i, tx, ty),
            _bilinear_one(gy, j, i, tx, ty))


class _Field:
    """Bilinear interpolation of cell-centred fields that ignores NaN corners."""

    def __init__(self, grid, *fields):
        self.grid = grid
        self.fields = fields

    def __call__(self, x: float, y: float):
        g = self.grid
        fx = min(max((x - g.x[0]) / g.dx - 0.5, 0.0), g.nx - 1.0)
        fy = min(max((y - g.y[0]) / g.dy - 0.5, 0.0), g.ny - 1.0)
        i = min(int(fx), g.nx - 2)
        j = min(int(fy), g.ny - 2)
        return _bilinear(self.fields, j, i, fx - i, fy - j)


class _Levels:
    """The level set φ(x, s) kept by the solve among moving obstacles (the reachable set is
    then not monotone in time, and a route may pass a point after the front first reached it):
    values and gradients on the 4 × 4 cells around the point at time s, interpolated
    bilinearly. The route is backtracked on the zero level of φ(·, s) (Eq. 8 as written)."""

    def __init__(self, grid, history):
        self.grid = grid
        self.history = history

    def __call__(self, x: float, y: float, s: float):
        g = self.grid
        fx = min(max((x - g.x[0]) / g.dx - 0.5, 0.0), g.nx - 1.0)
        fy = min(max((y - g.y[0]) / g.dy - 0.5, 0.0), g.ny - 1.0)
        i = min(int(fx), g.nx - 2)
        j = min(int(fy), g.ny - 2)
        j0, i0 = max(j - 1, 0), max(i - 1, 0)
        P = self.history.block(s, slice(j0, min(j + 3, g.ny)), slice(i0, min(i + 3, g.nx)))
        return _levels_at(P, float(g.dx), float(g.dy), j - j0, i - i0, fx - i, fy - j)


class _Untimed:
    # the first-arrival field, the same at every time
    def __init__(self, field: _Field):
        self.field = field

    def __call__(self, x: float, y: float, s: float):
        return self.field(x, y)


def _normals_around(field, goal, offset: float, s: float):
    out = []
    for ox, oy in ((offset, 0), (-offset, 0), (0, offset), (0, -offset)):
        T, gx, gy = field(goal[0] + ox, goal[1] + oy, s)
        if np.isfinite(T) and np.hypot(gx, gy) > 0:
            out.append((T, np.array([gx, gy]) / np.hypot(gx, gy)))
    return out


def _spread(normals) -> float:
    """Largest angle between two of the normals."""
    dots = [float(np.dot(a, b)) for _, a in normals for _, b in normals]
    return float(np.arccos(np.clip(min(dots), -1.0, 1.0))) if dots else 0.0


def _ridge_branch(result: ReachResult, field, goal, s: float) -> tuple[np.ndarray | None, bool]:
    """At a goal where two optimal routes meet (a ridge of T), the normal of the side reached
    first; ``(None, True)`` elsewhere.

    Across a ridge the normal jumps: its spread around the goal stays the same when the probe
    distance doubles, where a smooth field's spread would double with it."""
    h = min(result.grid.dx, result.grid.dy)
    near = _normals_around(field, goal, 0.75 * h, s)
    far = _normals_around(field, goal, 1.5 * h, s)
    if len(near) < 2 or len(far) < 2:
        return None, True
    s_near, s_far = _spread(near), _spread(far)
    if s_near > np.radians(10.0) and s_far < 1.5 * s_near:
        return min(near, key=lambda tn: tn[0])[1], False
    return None, True


def kept_out(xy: np.ndarray, keep_out, lo: int, hi: int) -> np.ndarray:
    """``xy`` (n, 2) with ``keep_out`` applied to the points ``lo`` … ``hi - 1``."""
    out = np.array(xy, dtype=float)
    for k in range(lo, hi):
        out[k] = np.asarray(keep_out(out[k]), dtype=float)
    return out


def backtrack(result: ReachResult, goal, arrival_time: float, *, name: str = "vehicle",
              step: float | None = None, keep_out=None) -> Route:
    """The time-optimal route from ``result.start`` to ``goal`` (Eq. 8); ``keep_out(p) -> p``,
    if given, moves each backtracked point off land that the grid's cells do not resolve (the
    coastline's polygons, :meth:`oceanreach.geo.Coastline.keep_off`)."""
    grid, flow, F, disc = result.grid, result.flow, result.speed, result.disc
    # on the kept level sets when the solve kept them (among moving obstacles, or asked)
    levels = result.history is not None
    if levels:
        field = _Levels(grid, result.history)
    t_disc = disc.t0 + disc.tau
    vmax = flow.max_speed(result.t0, arrival_time) or 0.0
    arrival = result.arrival
    if not levels and arrival_time > t_disc:
        # the causal field and its gradients, once per solve and speed bound
        key = ("causal", F + vmax)
        if key not in result.derived:
            T = causal(arrival, grid, F + vmax, t_disc)
            gx, gy = _axis_gradient(T, 1, grid.dx), _axis_gradient(T, 0, grid.dy)
            result.derived[key] = (T, _Untimed(_Field(grid, T, gx, gy)))
        arrival, field = result.derived[key]
    if step is None:
        step = 0.5 * min(grid.dx, grid.dy) / (F + vmax)

    def vel(p, t):
        # (an intermediate Runge–Kutta point may stray past a wall: take the wall's current)
        x = min(max(p[0], grid.x[0]), grid.x[1])
        y = min(max(p[1], grid.y[0]), grid.y[1])
        return np.array(flow.velocity_at(x, y, t))

    def normal(p, s, fallback):
        _, ax, ay = field(p[0], p[1], s)
        n = np.hypot(ax, ay)
        if not np.isfinite(n) or n == 0.0:
            return fallback
        return np.array([ax, ay]) / n

    if arrival_time <= t_disc:
        # a goal the exact start front already holds: the ray that reaches it
        t_arr, xy, heading = disc.track_until(goal, float(arrival_time))
        if grid.land is not None:
            xy = np.array([xy[0], *(_into_water(grid, q) for q in xy[1:-1]), xy[-1]])
        if keep_out is not None:
            xy = kept_out(xy, keep_out, 1, len(xy) - 1)
        return Route(t=t_arr, xy=xy, heading=heading, speed=F, start=tuple(result.start),
                     goal=tuple(goal), t0=result.t0, arrival_time=float(arrival_time), name=name)
    first, unique = _ridge_branch(result, field, goal, float(arrival_time))
    p = np.array(goal, dtype=float)
    t = float(arrival_time)
    n_prev = first if first is not None else normal(p, t, None)
    if n_prev is None:
        n_prev = np.array(goal) - np.array(result.start)
        n_prev = n_prev / max(np.hypot(*n_prev), 1e-300)
    cell = min(grid.dx, grid.dy)
    lag = 2.0 * cell / F  # ahead of the field by more than this: re-anchor (_reanchor)
    ts, ps = [t], [p.copy()]
    forced = first
    while t > t_disc + 1e-9 * step:
        h = min(step, t - t_disc)  # the last step lands on the start front's time

        def rhs(q, s, forced=forced, n_prev=n_prev):
            n = forced if forced is not None else normal(q, s, n_prev)
            return -(F * n + vel(q, s))

        k1 = rhs(p, t)
        forced = None
        k2 = rhs(p + 0.5 * h * k1, t - 0.5 * h)
        k3 = rhs(p + 0.5 * h * k2, t - 0.5 * h)
        k4 = rhs(p + h * k3, t - h)
        p = p + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        t -= h
        # project onto the isochrone T = t (Appendix A.2)
        Tp, ax, ay = field(p[0], p[1], t)
        g2 = ax * ax + ay * ay
        if np.isfinite(Tp) and g2 > 0:
            # onto T = t, or onto φ(·, t) = 0 when the level sets are kept; never by more
            # than a cell (a kink's one-sided gradient must not fling the point across a gap)
            move = (Tp if levels else Tp - t) * np.array([ax, ay]) / g2
            size = float(np.hypot(*move))
            p = p - (move if size <= cell else move * (cell / size))
        if not levels:
            p = _reanchor(grid, arrival, p, t, lag)
        if result.obstacles:
            p = _out_of_obstacles(result.obstacles, p, t, 0.5 * cell)
        p = _into_water(grid, p)
        if keep_out is not None:
            p = np.asarray(keep_out(p), dtype=float)
        n_prev = normal(p, t, n_prev)
        ts.append(t)
        ps.append(p.copy())
    # inside the start front: the characteristic (the exact optimal route) ending there
    # (its end point, on the front, is replaced by the backtracked point at the same time)
    gap = abs(float(signed_distance(disc.polygon, ps[-1][None])[0]))
    if gap > MAX_GAP * cell:
        raise BacktrackFailure(
            f"route {name!r}: backtracking from the goal reached the start front's time "
            f"{t_disc:g} {gap / cell:.1f} cells away from that front (at ({ps[-1][0]:g}, "
            f"{ps[-1][1]:g})); the arrival-time field cannot be followed there (a passage "
            "narrower than the grid resolves?): refine the grid")
    ray_t, ray_xy, ray_heading = disc.track(ps[-1])
    n_ray = ray_t.size - 1
    ray_t, ray_xy, ray_heading = ray_t[:-1], ray_xy[:-1], ray_heading[:-1]
    if grid.land is not None:  # a ray may cut the corner of a land cell next to the start
        ray_xy = np.array([ray_xy[0], *(_into_water(grid, q) for q in ray_xy[1:])]).reshape(-1, 2)
    if keep_out is not None:  # the start itself stays where it is
        ray_xy = kept_out(ray_xy, keep_out, 1, len(ray_xy))
    t_arr = np.concatenate([ray_t, np.array(ts[::-1])])
    xy = np.concatenate([ray_xy, np.array(ps[::-1])])
    # the reported headings are those that make the stored track consistent with Eq. (1):
    # ĥ = (dX/dt − V)/|…| (second-order differences); on the start ray, the ray's own
    ground = np.gradient(xy, t_arr, axis=0)
    rel = np.array([ground[k] - vel(xy[k], t_arr[k]) for k in range(t_arr.size)])
    heading = np.arctan2(rel[:, 1], rel[:, 0])
    heading[:n_ray] = ray_heading
    return Route(
        t=t_arr, xy=xy, heading=heading, speed=F, start=tuple(result.start), goal=tuple(goal),
        t0=result.t0, arrival_time=float(arrival_time), unique=unique, name=name,
    )

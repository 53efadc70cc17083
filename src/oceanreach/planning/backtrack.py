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
  one of the two branches; a goal on a ridge is flagged (``Route.unique = False``);
* **the coast**: the field is read only from cell centres in sight across the water
  (:mod:`oceanreach.planning.field`), and a step whose chord would cross the coast slides along
  it instead (as a vehicle held off the coast does).

The route is then pulled taut (:mod:`oceanreach.planning.taut`): a straight stretch in the water
replaces the points between its ends where it is faster, and the route bends round the coast's
corners as the exact shortest routes do.

The route's times are then those of a vehicle flying its polyline at speed F
(:func:`oceanreach.planning.fly.fly`): the route is exactly flyable, and its arrival time is its
own. ``info["front_arrival"]`` keeps the time the front reached the goal; the two agree to the
solve's accuracy.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.coast import clear_one, edge_through, first_crossing_edge
from oceanreach.errors import BacktrackFailure
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.start import signed_distance
from oceanreach.planning.field import axis_gradient, sample
from oceanreach.planning.fly import fly
from oceanreach.planning.route import Route
from oceanreach.planning.taut import pulled_taut

__all__ = ["arrival_gradient", "backtrack", "first_arrival"]

#: cells between the backtracked point at the start front's time and that front beyond which
#: the route is lost (BacktrackFailure)
MAX_GAP = 2.0



def arrival_gradient(result: ReachResult) -> tuple[np.ndarray, np.ndarray]:
    """``∇T`` at the cell centres, shapes (ny, nx); NaN where T is unknown."""
    return axis_gradient(result.arrival, result.grid)


def first_arrival(result: ReachResult, point) -> float:
    """The time the front first reached ``point``: the arrival-time field read as the
    backtracking reads it (from the reached cell centres in sight across the water); NaN where
    it sees none."""
    field = result.derived.get("first_arrival")
    if field is None:  # (once per solve: a formation asks it of every candidate's segment)
        field = result.derived["first_arrival"] = _Field(result.grid, result.arrival,
                                                         *arrival_gradient(result))
    return float(field(*map(float, point))[0])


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


@nb.njit(cache=True)
def _bilinear_one(f, j, i, tx, ty):  # pragma: no cover - compiled
    # bilinear value of a cell-centred field from cell (j, i) at fractions (tx, ty), weighting
    # the finite corners only
    w = ((1 - tx) * (1 - ty), tx * (1 - ty), (1 - tx) * ty, tx * ty)
    v = (f[j, i], f[j, i + 1], f[j + 1, i], f[j + 1, i + 1])
    num = 0.0
    den = 0.0
    for k in range(4):
        if np.isfinite(v[k]):
            num += w[k] * v[k]
            den += w[k]
    return num / den if den > 1e-12 else np.nan


class _Field:
    """The arrival-time field and its gradient at a point, read across the water only."""

    def __init__(self, grid, T, gx, gy):
        coast = grid.coast
        self.args = (T, gx, gy)
        self.coast = (coast.edges, coast.ptr, coast.idx, coast.land, grid._geom)

    def __call__(self, x: float, y: float):
        return sample(*self.args, 0, 0, float(x), float(y), *self.coast)


class _Levels:
    """The level set φ(x, s) kept by the solve among moving obstacles (the reachable set is
    then not monotone in time, and a route may pass a point after the front first reached it):
    values and gradients on the 4 × 4 cells around the point at time s, read across the water
    as the arrival-time field is. The route is backtracked on the zero level of φ(·, s)
    (Eq. 8 as written)."""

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
        j1, i1 = min(j + 3, g.ny), min(i + 3, g.nx)
        P = self.history.block(s, slice(j0, j1), slice(i0, i1))
        return _block_sample(self.grid, P, j0, i0, x, y)


def _block_sample(grid, P, j0, i0, x, y):
    # sample() on a block P of the field whose first cell is (j0, i0)
    from oceanreach.planning.field import _gradient_rows

    coast = grid.coast
    j1, i1 = j0 + P.shape[0], i0 + P.shape[1]
    gx = np.empty_like(P)
    gy = np.empty_like(P)
    _gradient_rows(P, float(grid.dx), np.ascontiguousarray(coast.open_x[j0:j1, i0:i1 + 1]), gx)
    gyt = np.empty_like(P.T)
    _gradient_rows(np.ascontiguousarray(P.T), float(grid.dy),
                   np.ascontiguousarray(coast.open_y[j0:j1 + 1, i0:i1].T), gyt)
    gy[:] = gyt.T
    return sample(np.ascontiguousarray(P), gx, gy, j0, i0, float(x), float(y), coast.edges,
                  coast.ptr, coast.idx, coast.land, grid._geom)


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


def _leg(d, u, v, speed):
    # time of the straight leg d at constant heading in the current (u, v)
    L = float(np.hypot(d[0], d[1]))
    if L == 0.0:
        return 0.0
    du = (d[0] * u + d[1] * v) / L
    disc = speed * speed - (u * u + v * v) + du * du
    if disc <= 0.0:
        return np.inf
    s = du + np.sqrt(disc)
    return L / s if s > 0.0 else np.inf


def _flyable(p, q, t, h, vel, speed) -> bool:
    """Whether the chord p → q (backward in time from ``t``, over about ``h``) can be held at
    ``speed`` through the current at its middle (see :mod:`oceanreach.planning.fly`)."""
    d = p - q
    L = float(np.hypot(*d))
    if L == 0.0:
        return True
    u, v = vel(0.5 * (p + q), t - 0.5 * h)
    du = (d[0] * u + d[1] * v) / L
    disc = speed * speed - (u * u + v * v) + du * du
    return disc >= 0.0 and du + np.sqrt(disc) > 0.0


def _clear_of_obstacles(obstacles, t, xy, cell) -> bool:
    """Whether the route (times, points) keeps out of every obstacle (sampled every tenth of a
    cell), as the backtracked route it would replace did (``plan`` checks the route itself)."""
    return all(ob.clearance_along(t, xy, spacing=0.1 * cell).distance >= 0.0 for ob in obstacles)


def _thinned(xy: np.ndarray, durations, spacing: float, holdable, times=None, clear=None):
    """The polyline without points closer than ``spacing`` to the one before (the last step
    onto the start front's time, or one the coast cut short, can be very short; the goal
    stays), and the durations of the stretches merged (NaN when a merged one had none). A point
    stays where the stretch merged over it could not be held (``holdable(a, b)`` false for the
    points' indices) and its duration is unknown, and where that stretch would cross the coast
    (``clear(a, b)`` false: merging across a headland's tip would cut it)."""
    keep = [0]
    merged = []
    acc = 0.0
    for k in range(1, len(xy)):
        acc += np.nan if durations is None else float(durations[k - 1])
        last = k == len(xy) - 1
        gap = np.hypot(*(xy[k] - xy[keep[-1]]))
        if gap == 0.0 and not last and len(keep) == 1:
            continue  # the start again: merged into the next stretch
        if gap == 0.0 and len(keep) > 1:
            # the same point again (a descent onto the centre it stood on): one point, reached
            # by the stretch before it (in the time both took)
            acc += merged.pop()
            keep.pop()
        elif not last and gap < spacing and (clear is None or clear(keep[-1], k + 1)):
            nxt = acc + (np.nan if durations is None else float(durations[k]))
            if np.isfinite(nxt) or holdable(keep[-1], k + 1):
                continue  # merged into the next stretch
        keep.append(k)
        merged.append(acc)
        acc = 0.0
    out = np.asarray(xy)[keep]
    return (out, None if durations is None else np.array(merged),
            None if times is None else np.asarray(times)[keep])


def _fly_until(xy, t0, speed, flow, name, durations, t_end, planned=None, rounds: int = 40):
    """The polyline flown at the fraction a ≤ 1 of ``speed`` that arrives at ``t_end`` (to 1e-9
    of the duration, by bisection on a), at full speed on the stretches the current does not
    let the vehicle hold at a × speed: ``(t, heading, speeds)``, ``speeds`` (n,) the speed from
    each point on (None at full speed throughout)."""
    lo, hi = 0.0, 1.0
    t, heading = fly(xy, t0, speed, flow, name=name, durations=durations, planned=planned)
    best = (t, heading, None)
    span = t_end - t0
    for _ in range(rounds):
        a = 0.5 * (lo + hi)
        try:
            t, heading, used = fly(xy, t0, a * speed, flow, name=name, durations=durations,
                                   planned=planned, full=speed, return_speeds=True)
        except BacktrackFailure:  # too slow to hold the polyline against the current
            lo = a
            continue
        if t[-1] > t_end:
            lo = a
        else:
            hi = a
            best = (t, heading, np.append(used, used[-1]))
        if abs(t[-1] - t_end) <= 1e-9 * span:
            break
    return best


def _reachable_join(front: np.ndarray, ps: list, vel, t: float, speed: float, tries: int = 12):
    """``(k, r)``: the first of the backtracked points from the start front on (``ps[-1 - k]``)
    that a straight leg from some point ``r`` of the front (its vertices) reaches at constant
    heading, in the current at the leg's middle, and the quickest such ``r``; (0, nearest
    vertex) when none of the first ``tries`` is."""
    for k in range(min(tries, len(ps) - 1)):
        b = ps[-1 - k]
        best, where = np.inf, None
        for r in front:
            leg = _leg(b - r, *vel(0.5 * (r + b), t), speed)
            if leg < best:
                best, where = leg, r
        if where is not None:
            return k, where
    b = ps[-1]
    return 0, front[int(np.argmin(np.hypot(*(front - b).T)))]


def _chord_cells(p0, p1, geom) -> np.ndarray:
    # the cells of the box around a chord (the chord stays within them)
    x0, y0, dx, dy, nx, ny = geom
    nx, ny = int(nx), int(ny)
    i0, i1 = sorted(int(np.floor((q - x0) / dx)) for q in (p0[0], p1[0]))
    j0, j1 = sorted(int(np.floor((q - y0) / dy)) for q in (p0[1], p1[1]))
    return np.array([j * nx + i for j in range(max(j0, 0), min(j1, ny - 1) + 1)
                     for i in range(max(i0, 0), min(i1, nx - 1) + 1)], dtype=np.int64)


#: steps in a row without descent after which the route goes on by the cells' centres, and
#: how many cells it goes so
STALL = 4
DESCENT_CELLS = 2


def _clip(p0, p1, coast, geom):
    """``p1``, or — when the chord from ``p0`` (in the water) crosses the coast — the motion
    along the coast: the chord's part along the first edge it crosses (or the edge ``p0`` lies
    on, when it leaves the coast into the land), stopped short of any further crossing; ``p0``
    itself when none of that is clear of the land."""
    edges, ptr, idx, land = coast
    if clear_one(p0[0], p0[1], p1[0], p1[1], edges, ptr, idx, land, geom):
        return p1
    f, k = first_crossing_edge(p0[0], p0[1], p1[0], p1[1], edges, ptr, idx, _chord_cells(p0, p1, geom))
    if k < 0:
        k = edge_through(p0[0], p0[1], edges, ptr, idx, geom)
    if k >= 0:
        e = edges[k, 2:] - edges[k, :2]
        e = e / np.hypot(*e)
        slide = p0 + float(np.dot(p1 - p0, e)) * e
        if clear_one(p0[0], p0[1], slide[0], slide[1], edges, ptr, idx, land, geom):
            return slide
        f2, _ = first_crossing_edge(p0[0], p0[1], slide[0], slide[1], edges, ptr, idx,
                                    _chord_cells(p0, slide, geom))
        q = p0 + max(f2 - 1e-3, 0.0) * (slide - p0)
    else:
        q = p0 + max(f - 1e-3, 0.0) * (p1 - p0)
    return q if clear_one(p0[0], p0[1], q[0], q[1], edges, ptr, idx, land, geom) else p0.copy()


def _descent(grid, T, p, cells: int):
    """From ``p``: the centre of the water cell in reach (the 3 × 3 cells around, seen in a
    straight line) with the earliest arrival, then on from centre to centre through open faces
    to the neighbour with the earliest arrival, ``cells`` times or until none is earlier. Returns
    ``[(centre, T)]`` in order (empty when no centre is in reach)."""
    coast = grid.coast
    j, i = grid.cell_of(p[0], p[1])
    best, best_t = None, np.inf
    for jj in range(max(j - 1, 0), min(j + 2, grid.ny)):
        for ii in range(max(i - 1, 0), min(i + 2, grid.nx)):
            c = np.array([grid.xc[ii], grid.yc[jj]])
            if np.isfinite(T[jj, ii]) and T[jj, ii] < best_t and coast.clear(p, c)[0]:
                best, best_t = (jj, ii), float(T[jj, ii])
    if best is None:
        return []
    out = [(np.array([grid.xc[best[1]], grid.yc[best[0]]]), best_t)]
    j, i = best
    for _ in range(cells):
        nxt = None
        for dj, di, is_open in ((0, -1, coast.open_x[j, i]), (0, 1, coast.open_x[j, i + 1]),
                                (-1, 0, coast.open_y[j, i]), (1, 0, coast.open_y[j + 1, i])):
            jj, ii = j + dj, i + di
            if is_open and np.isfinite(T[jj, ii]) and T[jj, ii] < (best_t if nxt is None else nxt[2]):
                nxt = (jj, ii, float(T[jj, ii]))
        if nxt is None:
            break
        j, i, best_t = nxt
        out.append((np.array([grid.xc[i], grid.yc[j]]), best_t))
    return out


def _steer(p, q, coast, geom, time_at, fallback, turn: float = np.radians(15.0)):
    """The chord p → q turned by the least multiple of ``turn`` to either side that leaves it
    clear of the coast; of the two sides, the end with the earlier arrival time (the descent
    the backtracking follows); ``fallback`` when neither side is clear or earlier."""
    edges, ptr, idx, land = coast
    d = np.asarray(q) - p
    best, best_t = fallback, time_at(fallback)
    for side in (1.0, -1.0):
        for k in range(1, 12):
            a = side * k * turn
            c, s = np.cos(a), np.sin(a)
            r = p + np.array([c * d[0] - s * d[1], s * d[0] + c * d[1]])
            if clear_one(p[0], p[1], r[0], r[1], edges, ptr, idx, land, geom):
                tr = time_at(r)
                if np.isfinite(tr) and not (tr >= best_t):
                    best, best_t = r, tr
                break
    return best


def backtrack(result: ReachResult, goal, arrival_time: float, *, name: str = "vehicle",
              step: float | None = None, arrive_at: float | None = None,
              levels: bool | None = None) -> Route:
    """The time-optimal route from ``result.start`` to ``goal`` (Eq. 8), flown at the vehicle's
    speed (its times and headings those of a vehicle holding it, its arrival time its own).

    ``arrive_at``: a time the route must reach the goal at (a formation's next optimisation
    time, when the group is to be there together): the route is then flown at the one fraction
    of the speed that arrives then (``Route.speeds``; at full speed, and at most a little later,
    when even that is not enough: the solve's accuracy).

    ``levels``: backtrack on the level sets φ(x, t) the solve kept (Eq. 8 as written; needed
    where moving obstacles make the reachable set non-monotone) rather than on the arrival-time
    field; default: when the solve kept them.
    """
    grid, flow, F, disc = result.grid, result.flow, result.speed, result.disc
    coast = grid.coast
    geom = grid._geom
    coast_args = (coast.edges, coast.ptr, coast.idx, coast.land)
    # on the kept level sets when the solve kept them (among moving obstacles, or asked)
    levels = result.history is not None if levels is None else bool(levels) and result.history is not None
    if levels:
        field = _Levels(grid, result.history)
    t_disc = disc.t0 + disc.tau
    vmax = flow.max_speed(result.t0, arrival_time)
    if vmax is None:  # no declared bound: the one the solve's steps used
        vmax = result.stats.get("speed_bound", 0.0)
    if not levels and arrival_time > t_disc:
        # the causal field and its gradients, once per solve and speed bound
        key = ("causal", F + vmax)
        if key not in result.derived:
            T = causal(result.arrival, grid, F + vmax, t_disc)
            gx, gy = axis_gradient(T, grid)
            result.derived[key] = _Untimed(_Field(grid, T, gx, gy))
        field = result.derived[key]
    if step is None:
        step = 0.5 * min(grid.dx, grid.dy) / (F + vmax)
    cell = min(grid.dx, grid.dy)

    def vel(p, t):
        # (an intermediate Runge–Kutta point may stray past a wall or the coast: the current
        # at the nearest water)
        x = min(max(p[0], grid.x[0]), grid.x[1])
        y = min(max(p[1], grid.y[0]), grid.y[1])
        out = np.array(flow.velocity_at(x, y, t))
        if not np.isfinite(out).all():
            x, y = into_water_many(grid, np.array([[x, y]]))[0]
            out = np.array(flow.velocity_at(x, y, t))
        return out

    def normal(p, s, fallback):
        _, ax, ay = field(p[0], p[1], s)
        n = np.hypot(ax, ay)
        if not np.isfinite(n) or n == 0.0:
            return fallback
        return np.array([ax, ay]) / n

    def done(xy, unique=True, durations=None, times=None):
        # (times: the backtracking's own at the points, for the current a merged stretch meets)
        planned = times
        times = np.full(len(xy), result.t0) if times is None else times
        xy, durations, planned = _thinned(
            xy, durations, 0.05 * cell,
            lambda a, b: _flyable(xy[b], xy[a], 0.5 * (times[a] + times[b]), 0.0, vel, F), planned,
            clear=lambda a, b: clear_one(xy[a][0], xy[a][1], xy[b][0], xy[b][1], *coast_args, geom))
        t, heading = fly(xy, result.t0, F, flow, name=name, durations=durations, planned=planned)
        if arrive_at is None:
            # pulled taut where a straight stretch is faster, if that arrives earlier
            taut = pulled_taut(xy, t, flow, F, grid.coast, 0.5 * cell, grid.corners,
                               duration=step)
            if len(taut) != len(xy):
                try:
                    t2, heading2 = fly(taut, result.t0, F, flow, name=name)
                except BacktrackFailure:
                    t2 = None
                if t2 is not None and t2[-1] < t[-1] and _clear_of_obstacles(result.obstacles, t2,
                                                                             taut, cell):
                    xy, t, heading = taut, t2, heading2
        speeds = None
        if arrive_at is not None and t[-1] < arrive_at:
            t, heading, speeds = _fly_until(xy, result.t0, F, flow, name, durations, arrive_at,
                                            planned)
        return Route(t=t, xy=xy, heading=heading, speed=F, speeds=speeds, start=tuple(result.start),
                     goal=tuple(goal), t0=result.t0, arrival_time=float(t[-1]), unique=unique,
                     name=name, info={"front_arrival": float(arrival_time)})

    if arrival_time <= t_disc:
        # a goal the exact start front already holds: the ray that reaches it
        ray_t, xy, _ = disc.track_until(goal, float(arrival_time))
        return done(xy, durations=np.diff(ray_t))
    first, unique = _ridge_branch(result, field, goal, float(arrival_time))
    p = np.array(goal, dtype=float)
    t = float(arrival_time)
    n_prev = first if first is not None else normal(p, t, None)
    if n_prev is None:
        n_prev = np.array(goal) - np.array(result.start)
        n_prev = n_prev / max(np.hypot(*n_prev), 1e-300)
    ts, ps = [t], [p.copy()]
    steps = []  # the integrated duration of the step that gave each point after the first
    forced = first
    stalled = 0  # steps in a row on which the field did not descend
    # (the field a stalled route descends: the first arrivals when on the kept level sets)
    T_field = result.arrival if levels else field.field.args[0]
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
        q = p + h / 6.0 * (k1 + 2 * k2 + 2 * k3 + k4)
        plain = q.copy()  # the integrated motion, before any correction
        t_before = t
        if result.obstacles:
            q = _out_of_obstacles(result.obstacles, q, t, 0.5 * cell)
        wanted = q
        q = _clip(p, q, coast_args, geom)
        if np.hypot(*(q - p)) < 0.25 * np.hypot(*(wanted - p)):
            # the coast stops the step almost at once (at a headland's tip the field's direction
            # may point through the land): turned towards either side until it is clear, the
            # side that reaches the earlier time
            q = _steer(p, wanted, coast_args, geom, lambda x, t=t: field(x[0], x[1], t)[0], q)
        if not _flyable(p, q, t_before, h, vel, F):
            # a correction that the vehicle could not follow (in a current far stronger than
            # it, the ground directions it can hold are a narrow cone): the motion as integrated
            q = _clip(p, plain, coast_args, geom)
        steps.append(h if np.array_equal(q, plain) else np.nan)
        # the route's time at its new point is the front's there (a step that the coast cut
        # short has used less of it), but at least a tenth of a step earlier and at most one
        # and a half (where the field is coarse against a strong current): on the arrival
        # time field its value there; on the kept level sets, the time the front reaches the
        # point from the level set a step earlier, φ / (F |∇φ| + V·∇φ)
        if levels:
            phi, ax, ay = field(q[0], q[1], t - h)
            u, v = vel(q, t - h)
            rate = F * np.hypot(ax, ay) + u * ax + v * ay
            Tq = t - h + phi / rate if np.isfinite(phi) and rate > 0 else np.nan
        else:
            Tq = field(q[0], q[1], t)[0]
        stalled = stalled + 1 if not (Tq < t - 0.1 * h) else 0
        t = min(float(Tq), t - 0.1 * h) if np.isfinite(Tq) else t - h
        t = max(t, t_disc)
        p = q
        ts.append(t)
        ps.append(p.copy())
        if stalled >= STALL:
            # the field read at the point no longer descends (between islets a cell apart the
            # cells around a point may hold times the front brought from either side; a slot
            # between the coast and a sandbar narrower than a cell can hold the route): on to
            # the water cells' centres that the front came from, through open faces, from the
            # latest point of the route that sees one (the points after it are dropped)
            for back in range(len(ps) - 1, max(len(ps) - 1 - 4 * STALL, 0) - 1, -1):
                path = _descent(grid, T_field, ps[back], DESCENT_CELLS)
                if path:
                    del ps[back + 1:], ts[back + 1:], steps[back:]
                    t = ts[-1]
                    for c, tc in path:
                        t = max(min(tc, t - 0.1 * h), t_disc)
                        ts.append(t)
                        ps.append(c.copy())
                        steps.append(np.nan)
                        if t <= t_disc:  # at the start front's time: joined to it from here
                            break
                    p = ps[-1].copy()
                    break
            stalled = 0
        n_prev = normal(p, t, n_prev)
    # inside the start front: the characteristic (the exact optimal route) ending there
    # (its end point, on the front, is replaced by the backtracked point at the same time)
    gap = abs(float(signed_distance(disc.polygon, ps[-1][None])[0]))
    if gap > MAX_GAP * cell:
        raise BacktrackFailure(
            f"route {name!r}: backtracking from the goal reached the start front's time "
            f"{t_disc:g} {gap / cell:.1f} cells away from that front (at ({ps[-1][0]:g}, "
            f"{ps[-1][1]:g})); the arrival-time field cannot be followed there (a passage "
            "narrower than the grid resolves?): refine the grid")
    b = ps[-1]
    if signed_distance(disc.polygon, b[None])[0] <= 0.0:
        # the point lies inside the start front: the ray that reaches it, cut there
        ray_t, ray_xy, _ = disc.track_until(b, float(disc.arrival(b[:1], b[1:])[0]))
        join = [ray_t[-1] - ray_t[-2]]
        ray_t, ray_xy = ray_t[:-1], ray_xy[:-1]
    else:
        # outside it (the front lies there to the solve's accuracy, never more than MAX_GAP
        # cells off): from the ray ending nearest it, on along its normal as the front moves
        # there, at F + V·n; where the front cannot move that way (a current stronger than the
        # vehicle, the point on the front's upstream side), by the quickest straight leg from
        # the front to the first backtracked point the vehicle can reach in a straight line
        ray_t, ray_xy, _ = disc.track(b)
        d = b - ray_xy[-1]
        gap = float(np.hypot(*d))
        u, v = vel(ray_xy[-1], t_disc)
        rate = F + (d[0] * u + d[1] * v) / gap if gap > 0 else F
        if gap <= 1e-9 * cell:
            join = [t_disc - ray_t[-2]]
            ray_t, ray_xy = ray_t[:-1], ray_xy[:-1]
        elif rate > 0:
            join = [gap / rate]
        else:
            k, r = _reachable_join(disc.polygon, ps, vel, t_disc, F)
            ray_t, ray_xy, _ = disc.track(r)
            ps, ts, steps = ps[:len(ps) - k], ts[:len(ts) - k], steps[:len(steps) - k]
            join = [np.nan]
    xy = np.concatenate([ray_xy, np.array(ps[::-1])])
    durations = np.concatenate([np.diff(ray_t), join, steps[::-1]])
    return done(xy, unique, durations, np.concatenate([ray_t, np.array(ts[::-1])]))

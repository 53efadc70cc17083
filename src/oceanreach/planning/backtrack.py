"""Backtracking the optimal route from the arrival-time field (Eq. 8, A.4).

On the front at time t the outward normal ``∇φ/|∇φ|`` equals ``∇T/|∇T|``, so the route needs
only the arrival-time field T(x): from the goal at its arrival time the route is walked back in
time, each step a flight at the vehicle's speed with the heading along ∇T, or where that step
cannot be flown (into the coast or an obstacle, or where the field does not descend) the best
heading that can (:mod:`oceanreach.planning.walk`). Three places need care:

* **the start**: T has a cone point there. Inside the start front the route follows the
  characteristic that ends where the walk meets the front (exact, see
  :mod:`oceanreach.levelset.start`);
* **where optimal routes meet**: T has a ridge (a kink). Gradients are taken one-sided towards
  the earlier-reached neighbour wherever the two one-sided slopes disagree, so each route follows
  one of the two branches; a goal on a ridge is flagged (``Route.unique = False``);
* **the coast**: the field is read only from cell centres in sight across the water
  (:mod:`oceanreach.planning.field`), and no step crosses the coast.

The route is then pulled taut (:mod:`oceanreach.planning.taut`): a straight stretch in the water
replaces the points between its ends where it is faster, and the route bends round the coast's
corners as the exact shortest routes do.

The route's times are then those of a vehicle flying its polyline at speed F
(:func:`oceanreach.planning.fly.fly`): the route is flyable, and its arrival time is its own.
``info["front_arrival"]`` keeps the time the front reached the goal; the two agree to the
solve's accuracy.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.coast import clear_one
from oceanreach.errors import BacktrackFailure, FlowError
from oceanreach.levelset.result import ReachResult
from oceanreach.planning.field import axis_gradient, sample
from oceanreach.planning.fly import TOLERANCE, fly, kept_on_time
from oceanreach.planning.route import Route
from oceanreach.planning.taut import pulled_taut
from oceanreach.planning.walk import Walk

__all__ = ["arrival_gradient", "backtrack", "first_arrival"]

#: how much faster than the vehicle, relatively, the walk's times may be on a stretch and still
#: be its schedule (round-off; beyond it the polyline is flown at F)
HELD = 1e-12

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


def _fly_until(xy, t0, speed, flow, name, t_end, rounds: int = 40):
    """The polyline flown at the fraction a ≤ 1 of ``speed`` that arrives at ``t_end`` (to 1e-9
    of the duration, by bisection on a), at full speed on the stretches the current does not
    let the vehicle hold at a × speed: ``(t, xy, heading, speeds)``, ``speeds`` (n,) the speed
    from each point on (None at full speed, when even that arrives later); None when the
    vehicle cannot fly the polyline at full speed."""
    try:
        t, heading = fly(xy, t0, speed, flow, name=name)
    except BacktrackFailure:
        return None
    best = (t, xy, heading, None)
    if t[-1] >= t_end:  # even at full speed, later: at full speed
        return best
    lo, hi = 0.0, 1.0
    span = t_end - t0
    for _ in range(rounds):
        a = 0.5 * (lo + hi)
        try:
            t, heading, used = fly(xy, t0, a * speed, flow, name=name, full=speed,
                                   return_speeds=True)
        except BacktrackFailure:  # too slow to hold the polyline against the current
            lo = a
            continue
        if t[-1] > t_end:
            lo = a
        else:
            hi = a
            best = (t, xy, heading, np.append(used, used[-1]))
        if abs(t[-1] - t_end) <= 1e-9 * span:
            break
    return best


#: a walk ahead of the start front by at most this many steps joins the front as it is (flown
#: from the start, the route is then that much later than the walk's times); one further ahead is
#: walked again from the goal, later by as much (up to ``WALKS`` times)
AHEAD_STEPS = 2.0

#: walks from the goal, at most
WALKS = 4


def backtrack(result: ReachResult, goal, arrival_time: float, *, name: str = "vehicle",
              step: float | None = None, arrive_at: float | None = None,
              levels: bool | None = None) -> Route:
    """The time-optimal route from ``result.start`` to ``goal`` (Eq. 8), flown at the vehicle's
    speed (its times and headings those of a vehicle holding it, its arrival time its own).

    The route is walked back from the goal (:mod:`oceanreach.planning.walk`), joined to the
    start front's characteristic, thinned, pulled taut where that is faster, and flown forward
    from the start (:func:`oceanreach.planning.fly.fly`). Where the walk met the start front's
    set later than that front (the route is slower there than the front was), the vehicle
    takes the start front's characteristic at the fraction of its speed that brings it to the
    walk at the walk's time (``Route.speeds``), so that it meets the currents when the walk did.

    ``arrive_at``: a time the route must reach the goal at (a formation's next optimisation
    time, when the group is to be there together): the route is then flown at the one fraction
    of the speed that arrives then (``Route.speeds``; at full speed where the current does not
    let the vehicle hold that fraction, and on the walk's times, a little earlier, when no
    fraction arrives then).

    ``levels``: backtrack on the level sets φ(x, t) the solve kept (Eq. 8 as written; needed
    where moving obstacles make the reachable set non-monotone) rather than on the arrival-time
    field; default: when the solve kept them.

    Raises
    ------
    BacktrackFailure
        Where no heading keeps the vehicle off the coast, or the walk does not meet the start
        front's set (a passage narrower than the grid resolves), or the route flown would still
        be under way when the currents end.
    """
    grid, flow, F, disc = result.grid, result.flow, result.speed, result.disc
    coast = grid.coast
    geom = grid._geom
    coast_args = (coast.edges, coast.ptr, coast.idx, coast.land)
    # on the kept level sets when the solve kept them (among moving obstacles, or asked)
    levels = result.history is not None if levels is None else bool(levels) and result.history is not None
    field = _Levels(grid, result.history) if levels else None
    t_disc = disc.t0 + disc.tau
    t_goal = float(arrival_time)
    vmax = flow.max_speed(result.t0, t_goal)
    if vmax is None:  # no declared bound: the one the solve's steps used
        vmax = result.stats.get("speed_bound", 0.0)
    if not levels:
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
    vel, vel_many = _currents(grid, flow)

    def done(xy, times, unique=True):
        # the polyline on the walk's times (thinned), or flown at full speed (as it is, or
        # pulled taut) where that arrives earlier and the vehicle holds every stretch of it
        xy, _, times = _thinned(
            xy, None, 0.05 * cell,
            lambda a, b: _flyable(xy[b], xy[a], 0.5 * (times[a] + times[b]), 0.0, vel, F), times,
            clear=lambda a, b: clear_one(xy[a][0], xy[a][1], xy[b][0], xy[b][1], *coast_args, geom))
        heading, speeds = kept_on_time(xy, times, flow)
        schedule = (times, xy, heading, speeds)
        # the walk's times where the vehicle holds them (never faster than F: a schedule faster
        # on a few short stretches would arrive before the vehicle can); up to TOLERANCE × F (at
        # the edge of the directions a current lets it hold) only where no flight at F holds
        best = schedule if np.max(speeds) <= F * (1.0 + HELD) else None
        edge = schedule if np.max(speeds) <= TOLERANCE * F else None
        if arrive_at is not None:
            # at one fraction of the speed throughout, if that arrives then; a formation's
            # segment that no flight holds is its schedule (the speed through the water it needs
            # is what the flight check reports: the group is then where it cannot be)
            best = _fly_until(xy, result.t0, F, flow, name, arrive_at) or best or schedule
        else:
            taut = pulled_taut(xy, times, flow, F, grid.coast, 0.5 * cell, grid.corners,
                               duration=step)
            for path in (xy, taut) if len(taut) != len(xy) else (xy,):
                try:
                    t2, heading2 = fly(path, result.t0, F, flow, name=name)
                except BacktrackFailure:
                    continue
                if (best is None or t2[-1] < best[0][-1]) and \
                        _clear_of_obstacles(result.obstacles, t2, path, cell):
                    best = (t2, path, heading2, None)
            best = best or edge
        if best is None:
            k = int(np.argmax(speeds))
            raise BacktrackFailure(
                f"the stretch from {{0}} at {{t}} needs {speeds[k] / F:.3g} × the vehicle's speed "
                "through the water on the planned times, and flown at its speed the route meets "
                "currents it cannot hold against: refine the grid", route=name, points=[xy[k]],
                t=times[k])
        t, xy, heading, speeds = best
        if grid.has_land and len(xy) > 1:
            wet = coast.clear(xy[:-1], xy[1:])
            if not wet.all():  # (a route on land is no route, however little of it)
                k = int(np.argmin(wet))
                raise BacktrackFailure(
                    "the route's stretch from {0} at {t} crosses the coast: refine the grid",
                    route=name, points=[xy[k]], t=float(t[k]))
        if speeds is not None and np.all(speeds == F):
            speeds = None
        return Route(t=t, xy=xy, heading=heading, speed=F, speeds=speeds, start=tuple(result.start),
                     goal=tuple(goal), t0=result.t0, arrival_time=float(t[-1]), unique=unique,
                     name=name, info={"front_arrival": float(arrival_time)})

    if arrival_time <= t_disc:
        # a goal the exact start front already holds: the ray that reaches it
        ray_t, xy, _ = disc.track_until(goal, float(arrival_time))
        return done(xy, ray_t)
    first, unique = _ridge_branch(result, field, goal, float(arrival_time))
    towards = np.asarray(goal, dtype=float) - np.asarray(result.start, dtype=float)
    towards = towards / max(float(np.hypot(*towards)), 1e-300)
    try:
        walk = Walk(result, field, levels, step, vel, vel_many)
        return done(*_walked(walk, disc, coast, goal, t_goal, first, towards, step, flow, F, name),
                    unique)
    except BacktrackFailure:
        # walked again on its own time only (where keeping the front's timing led it where it
        # cannot be joined to the start or flown)
        walk = Walk(result, field, levels, step, vel, vel_many, behind=np.inf)
        return done(*_walked(walk, disc, coast, goal, t_goal, first, towards, step, flow, F, name),
                    unique)


def _walked(walk, disc, coast, goal, t_goal, first, towards, step, flow, F, name):
    """The walk from the goal (walked again later where it runs ahead of the front, on past
    the start front's time where that is beyond the coast from it), joined to the start front:
    ``(xy, times)``."""
    walks = []
    through = False
    for _ in range(WALKS):
        try:
            w = walk.run(goal, t_goal, first, towards, through)
        except BacktrackFailure as exc:
            raise exc.named(name) from None
        except FlowError as exc:  # (walked again later, past the currents' end)
            raise _past_the_end(name, exc) from None
        walks.append(w)
        if not through and not np.isfinite(w.t_start_front) and \
                _visible_ray(disc, coast, w.xy[-1]) is None:
            through = True  # (the same walk, on until it meets the start front's set)
            walks.pop()
            continue
        if w.ahead is None or w.ahead <= AHEAD_STEPS * step:
            break
        t_goal += w.ahead
    w = min(walks, key=lambda w: 0.0 if w.ahead is None else w.ahead)
    try:
        return _joined(disc, w, flow, F, name, coast)
    except FlowError as exc:  # (a walk taken later, past the currents' end)
        raise _past_the_end(name, exc) from None


def _past_the_end(name: str, exc: FlowError) -> BacktrackFailure:
    text = str(exc).replace("{", "{{").replace("}", "}}")
    return BacktrackFailure(f"flown at its speed, it would still be under way when the currents "
                            f"end ({text})", route=name)

def _currents(grid, flow):
    """``vel(p, t)`` and ``vel_many(points, t)``: the current, at the nearest water where a
    point is on land (an intermediate Runge–Kutta point may stray past the coast) and at the
    domain's edge beyond it."""

    def vel_many(pts, t):
        pts = np.atleast_2d(np.asarray(pts, dtype=float))
        x = np.clip(pts[:, 0], grid.x[0], grid.x[1])
        y = np.clip(pts[:, 1], grid.y[0], grid.y[1])
        u, v = (np.array(c, dtype=float).reshape(-1) for c in flow.velocity(x, y, t))
        bad = ~(np.isfinite(u) & np.isfinite(v))
        if bad.any() and grid.land is not None:
            w = into_water_many(grid, np.stack([x[bad], y[bad]], axis=1))
            u2, v2 = (np.array(c, dtype=float).reshape(-1) for c in flow.velocity(w[:, 0], w[:, 1], t))
            u[bad], v[bad] = u2, v2
        return np.stack([u, v], axis=1)

    def vel(p, t):
        x = min(max(p[0], grid.x[0]), grid.x[1])
        y = min(max(p[1], grid.y[0]), grid.y[1])
        out = np.array(flow.velocity_at(x, y, t))
        if not np.isfinite(out).all() and grid.land is not None:
            x, y = into_water_many(grid, np.array([[x, y]]))[0]
            out = np.array(flow.velocity_at(x, y, t))
        return out

    return vel, vel_many


def _visible_ray(disc, coast, b):
    """``(times, points)`` of the start front's ray ending nearest ``b`` whose end sees ``b``
    across the water; None when no ray's end sees it."""
    ray_t, ray_xy, _ = disc.track(b)
    if coast.clear(ray_xy[-1], b)[0]:
        return ray_t, ray_xy
    poly = disc.polygon
    order = np.argsort(np.hypot(*(poly - b).T))
    seen = coast.clear(poly[order], np.broadcast_to(b, (len(order), 2)))
    if not seen.any():
        return None
    ray_t, ray_xy, _ = disc.track(poly[order[int(np.argmax(seen))]])
    return ray_t, ray_xy


def _joined(disc, w, flow, speed, name, coast):
    """The walk joined to the start front's characteristic: the polyline from the start and the
    times of its points. Where the walk met the front's set later than the front (it is behind
    it by then), the characteristic is taken slower, to reach the walk on its time; where it is
    a little ahead of the front, a straight stretch from the nearest ray's end joins it, flown at
    the vehicle's speed, and the walk's times are as much later."""
    b = np.asarray(w.xy[-1], dtype=float)
    walk_xy = np.array(w.xy[::-1])
    walk_t = np.array(w.t[::-1])
    if np.isfinite(w.t_start_front) and w.t_start_front > disc.t0:
        ray_t, ray_xy, _ = disc.track_until(b, float(w.t_start_front))
        t0 = ray_t[0]
        if walk_t[0] > ray_t[-1]:  # behind the front: slower on the characteristic
            ray_t = t0 + (ray_t - t0) * (walk_t[0] - t0) / (ray_t[-1] - t0)
        shift = max(ray_t[-1] - walk_t[0], 0.0)
        return np.concatenate([ray_xy[:-1], walk_xy]), np.concatenate([ray_t[:-1], walk_t + shift])
    ray = _visible_ray(disc, coast, b)
    if ray is None:
        raise BacktrackFailure(
            "walked back from the goal, the route reaches the start's time at {0}, outside the "
            "start front and beyond the coast from it: the arrival-time field cannot be followed "
            "there (a passage narrower than the grid resolves?): refine the grid", route=name,
            points=[b])
    ray_t, ray_xy = ray
    if float(np.hypot(*(b - ray_xy[-1]))) <= 1e-9 * max(float(np.hypot(*b)), 1.0):
        t_b = ray_t[-1]
        ray_t, ray_xy = ray_t[:-1], ray_xy[:-1]
    else:
        try:
            t_b = fly(np.array([ray_xy[-1], b]), float(ray_t[-1]), speed, flow, name=name)[0][-1]
        except BacktrackFailure:  # (not held: the schedule then tells the speed it needs)
            t_b = float(ray_t[-1]) + float(np.hypot(*(b - ray_xy[-1]))) / speed
    shift = max(t_b - walk_t[0], 0.0)
    return np.concatenate([ray_xy, walk_xy]), np.concatenate([ray_t, walk_t + shift])

"""Flying a polyline: the times and headings of a vehicle that follows it at its speed.

A route is what a vehicle does: it holds the heading that keeps it on each straight stretch at
its speed through the water F. On a stretch ``a → b`` in the current V the ground speed along
``d̂ = (b − a)/|b − a|`` is

    s = d̂·V + √(F² − |V|² + (d̂·V)²),        heading ĥ = (s d̂ − V) / F,

and the stretch takes ``τ = |b − a| / s``, V the current along it as the vehicle passes (Simpson's
rule on its two ends and its middle, each at the time the vehicle is there: a fixed point in τ,
found in at most ``MIDDLE_ITERATIONS`` rounds). :func:`implied_speed_ratio` integrates the current
along a route the same way, so that a polyline flown here implies exactly its speed through the
water on every stretch.

In a current stronger than the vehicle the directions it can hold over ground are a cone, and an
optimal route runs along its edge (the heading square to the current), where round-off alone can
put a stretch just outside. Such a stretch is flown with the heading square to it, at the speed
through the water it needs, ``|V_⊥|``, up to ``TOLERANCE`` × F: the route then implies that speed
(reported as the largest implied speed ratio). Beyond that the route cannot be flown: it is
wrong, and it is an error to return it.
"""

from __future__ import annotations

import numpy as np

from oceanreach.errors import BacktrackFailure, FlowError

__all__ = ["TOLERANCE", "flight_check", "fly", "implied_speed_ratio", "kept_on_time", "water_speed"]

#: at most this many rounds of the current along a stretch (its middle and end), each at the times
#: the previous one puts the vehicle there
MIDDLE_ITERATIONS = 6

#: the largest speed through the water, as a multiple of the vehicle's, that a stretch at the edge
#: of the directions it can hold may need (the bound the routes are checked against)
TOLERANCE = 1.05


def _ground(d, u, v, speed):
    # ground speed along the unit vector d and the heading that holds it; NaN if none does
    du = d[0] * u + d[1] * v
    disc = speed * speed - (u * u + v * v) + du * du
    if disc < 0.0:
        if disc < (1.0 - TOLERANCE * TOLERANCE) * speed * speed:
            return np.nan, np.nan
        disc = 0.0  # square to the stretch, |V_⊥| through the water (at most TOLERANCE F)
    s = du + np.sqrt(disc)
    if s <= 0.0:
        return np.nan, np.nan
    return s, np.arctan2(s * d[1] - v, s * d[0] - u)


def fly(xy: np.ndarray, t_start: float, speed, flow, *, name: str = "route",
        full: float | None = None, return_speeds: bool = False):
    """Times (n,) and headings (n,) of a vehicle flying the polyline ``xy`` (n, 2) from
    ``t_start`` at ``speed`` through the water (a number, or an array (n - 1,) per stretch).

    ``full``, optional: the vehicle's full speed, when ``speed`` is less (slowed to arrive at a
    given time): a stretch the current does not let it hold at ``speed`` is flown at ``full``.
    ``return_speeds``: also return the speed each stretch was flown at (n - 1,).

    Each stretch is flown at the heading that holds it, which is the heading at its middle
    time; the schedule at the points (``Route.heading``, interpolated linearly in time) is the
    mean of the two stretches' headings around each (the first and last stretch's own at the
    ends), so that it turns with the water to second order in the stretches' length.

    Raises
    ------
    BacktrackFailure
        When a stretch cannot be held: the current across it is stronger than the vehicle, or
        so strong against it that it would pass after the currents end (the plan is wrong
        there).
    """
    try:
        return _fly(xy, t_start, speed, flow, name, full, return_speeds)
    except FlowError as exc:
        text = str(exc).replace("{", "{{").replace("}", "}}")
        raise BacktrackFailure(f"flown at its speed, it would still be under way when the currents "
                               f"end ({text})", route=name) from None


def _fly(xy, t_start, speed, flow, name, full, return_speeds):
    xy = np.asarray(xy, dtype=float)
    n = xy.shape[0]
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (max(n - 1, 0),))
    t = np.empty(n)
    heading = np.zeros(max(n - 1, 1))  # of each stretch
    used = np.array(speeds, dtype=float)
    t[0] = t_start
    for k in range(n - 1):
        a, b = xy[k], xy[k + 1]
        d = b - a
        L = float(np.hypot(d[0], d[1]))
        if L == 0.0:
            raise BacktrackFailure("two consecutive points coincide at {0}, {t}", route=name,
                                   points=[a], t=t[k])
        d = d / L
        F = float(speeds[k])
        s, h, u, v = _held(a, b, d, L, t[k], F, flow)
        if not np.isfinite(s) and full is not None and full > F:
            F = used[k] = float(full)  # where the current demands it, at full speed
            s, h, u, v = _held(a, b, d, L, t[k], F, flow)
        if not np.isfinite(s):
            raise BacktrackFailure(
                f"the stretch from {{0}} to {{1}} at {{t}} cannot be flown at speed {F:g}: across it "
                f"the current there ({u:g}, {v:g}) is stronger than {TOLERANCE:g} × the vehicle, "
                "or so strong against it that it would pass after the currents end", route=name,
                points=[a, b], t=t[k])
        t[k + 1] = t[k] + L / s
        heading[k] = h
    c, sn = np.cos(heading), np.sin(heading)
    at = np.empty(n)
    at[0], at[-1] = heading[0], heading[-1]
    if n > 2:
        at[1:-1] = np.arctan2(sn[:-1] + sn[1:], c[:-1] + c[1:])
    return (t, at, used) if return_speeds else (t, at)


def _held(a, b, d, L, t, F, flow):
    # ground speed and heading of the stretch a → b (direction d, length L) leaving at t at
    # speed F, the current the mean along it as the vehicle passes (Simpson's rule, the middle
    # and the end at the times the vehicle is there: a fixed point in the stretch's duration);
    # NaN if not held
    ua, va = flow.velocity_at(a[0], a[1], t)
    mid = 0.5 * (a + b)
    u, v = ua, va
    s, h = _ground(d, u, v, F)
    for _ in range(MIDDLE_ITERATIONS):
        if not np.isfinite(s):
            break
        s_before = s
        tau = L / s
        try:
            um, vm = flow.velocity_at(mid[0], mid[1], t + 0.5 * tau)
            ub, vb = flow.velocity_at(b[0], b[1], t + tau)
        except FlowError:  # so slow over ground that the vehicle would pass after the currents end
            return np.nan, np.nan, u, v
        u, v = (ua + 4.0 * um + ub) / 6.0, (va + 4.0 * vm + vb) / 6.0
        s, h = _ground(d, u, v, F)
        if abs(s - s_before) <= 1e-12 * s:
            break
    return s, h, u, v


def _water_velocity(a, b, ta, tb, flow):
    # the velocity through the water that takes the vehicle from a at ta to b at tb: the ground
    # displacement minus the water's own under it (the current along the stretch, Simpson's
    # rule), over the duration
    m = 0.5 * (a + b)
    ua, va = flow.velocity_at(a[0], a[1], ta)
    um, vm = flow.velocity_at(m[0], m[1], 0.5 * (ta + tb))
    ub, vb = flow.velocity_at(b[0], b[1], tb)
    dt = tb - ta
    return ((b[0] - a[0]) / dt - (ua + 4.0 * um + ub) / 6.0,
            (b[1] - a[1]) / dt - (va + 4.0 * vm + vb) / 6.0)


def water_speed(a, b, ta: float, tb: float, flow) -> float:
    """The speed through the water that takes a vehicle from ``a`` at ``ta`` to ``b`` at
    ``tb`` on a straight stretch (inf when ``tb <= ta``)."""
    if not tb > ta:
        return float("inf")
    return float(np.hypot(*_water_velocity(np.asarray(a, float), np.asarray(b, float), ta, tb, flow)))


def kept_on_time(xy: np.ndarray, t: np.ndarray, flow):
    """The headings (n,) and speeds through the water (n,) that take a vehicle along the
    polyline ``xy`` at the times ``t``: on each stretch the velocity through the water that
    covers it in its time (the current integrated along it, as :func:`implied_speed_ratio`
    measures it); the schedule at the points as :func:`fly` gives it (the mean of the two
    stretches' headings), ``speeds[k]`` that of the stretch from point k (the last repeated)."""
    xy = np.asarray(xy, dtype=float)
    t = np.asarray(t, dtype=float)
    n = len(t)
    w = np.array([_water_velocity(xy[k], xy[k + 1], t[k], t[k + 1], flow) for k in range(n - 1)])
    heading = np.arctan2(w[:, 1], w[:, 0])
    speeds = np.hypot(w[:, 0], w[:, 1])
    c, s = np.cos(heading), np.sin(heading)
    at = np.empty(n)
    at[0], at[-1] = heading[0], heading[-1]
    if n > 2:
        at[1:-1] = np.arctan2(s[:-1] + s[1:], c[:-1] + c[1:])
    return at, np.append(speeds, speeds[-1])


def implied_speed_ratio(t: np.ndarray, xy: np.ndarray, flow, speed, stretch: float) -> float:
    """The largest speed through the water, as a multiple of ``speed`` (a number, or a function
    of time: the speed scheduled from each point on, averaged over the stretch in time), that the
    route's own times imply over any stretch of at least ``stretch`` (length) along it: the
    ground displacement over the stretch minus the water's own displacement under the vehicle
    (the current integrated along the route, Simpson's rule on each straight leg between two
    points), over its duration.

    For a route flown at its speed this is at most 1 (the mean of vectors of length F is no
    longer than F) up to the quadrature's error. (The current at the stretch's middle alone,
    instead of along it, misjudges stretches that take hours in a tide: a stretch of a 3 km
    cell taking 4.4 h through Surigao Strait reads 1.26 F that way and 0.96 F along the route.)"""
    t = np.asarray(t, dtype=float)
    xy = np.asarray(xy, dtype=float)
    if len(t) < 2:
        return 0.0
    speed_at = speed if callable(speed) else (lambda _t, s=float(speed): s)
    if np.any(np.diff(t) <= 0):
        return float("inf")
    # the water's displacement under the vehicle on each leg, and summed from the start
    ends = np.array([flow.velocity_at(x, y, tt) for (x, y), tt in zip(xy, t, strict=True)], dtype=float)
    mid_xy = 0.5 * (xy[1:] + xy[:-1])
    mid_t = 0.5 * (t[1:] + t[:-1])
    mids = np.array([flow.velocity_at(x, y, tt) for (x, y), tt in zip(mid_xy, mid_t, strict=True)],
                    dtype=float)
    legs = np.diff(t)[:, None] * (ends[:-1] + 4.0 * mids + ends[1:]) / 6.0
    water = np.concatenate([np.zeros((1, 2)), np.cumsum(legs, axis=0)])
    # the speed the vehicle flies at, summed over time from the start (each leg's from its start)
    flown = np.concatenate([[0.0], np.cumsum(np.asarray(speed_at(t[:-1]), dtype=float)
                                               * np.ones(len(t) - 1) * np.diff(t))])
    s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(xy, axis=0).T))])
    worst = 0.0
    j = 0
    for i in range(len(t)):
        j = max(j, i + 1)
        while j < len(t) and s[j] - s[i] < stretch:
            j += 1
        if j >= len(t):
            break
        through = (xy[j] - xy[i] - (water[j] - water[i])) / (t[j] - t[i])
        ratio = float(np.hypot(*through)) / ((flown[j] - flown[i]) / (t[j] - t[i]))
        if not np.isfinite(ratio):  # (no current known under the route: not flyable as far as known)
            return float("inf")
        worst = max(worst, ratio)
    return worst


def flight_check(route, flow, stretch: float) -> dict:
    """What flying ``route`` says of it: the largest speed through the water its times imply
    over a stretch of ``stretch`` or more, as a multiple of its speed (at most ``TOLERANCE``
    for a flyable route), and how its arrival compares with the front's (the solve's own
    arrival at the goal), relative to the duration; the times at which the route's times go
    back, if any."""
    out = {"max_speed_ratio": implied_speed_ratio(route.t, route.xy, flow, route.speed_at, stretch)}
    back = np.flatnonzero(np.diff(route.t) <= 0)
    if back.size:
        # (a formation segment that arrived after the next one starts: the route's times go
        # back there, and no speed ratio is finite)
        out["times_go_back_at"] = [float(route.t[k]) for k in back]
    front = route.info.get("front_arrival")
    if front is not None and route.duration > 0:
        out["arrival_vs_front"] = float((route.arrival_time - front) / (front - route.t0))
    return out

"""The route walked back from the goal, every step a flight at the vehicle's speed (Eq. 8).

From the goal at its arrival time the route is flown backward in time, a step of duration h at a
time, at the vehicle's full speed F,

    dX/dt = F ĥ + V(X, t),

with the heading ĥ along ∇T (Eq. 8; on the level sets the solve kept, along ∇φ), by classical
RK4. Each step is then a stretch the vehicle flies forward in the same time: its heading is one it
holds through the water at its speed, whatever the current. Where that step would cross the coast
or enter an obstacle, or would not bring the route earlier on the field (next to a coast, between
islets a cell apart, where the field's gradient points into the land or nowhere), the heading is
chosen among all directions instead: the one whose step, clear of the coast and the obstacles, ends
where the front came earliest (as a vehicle held off the coast steers). The route keeps its own
time, ``t − h`` after each step; the field only steers it.

The walk ends where the route meets the set the exact start front holds (the characteristics from
the start, :mod:`oceanreach.levelset.start`): a point that front reaches no later than the route's
time there. A route that reaches the start front's set *before* the front does there is ahead of
what any vehicle can do (the front crossed where the route cannot, at sub-cell precision): the
walk reports by how much, and the route is walked again from the goal that much later.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from oceanreach.coast import clear_one
from oceanreach.errors import BacktrackFailure
from oceanreach.levelset.start import signed_distance
from oceanreach.planning.fly import water_speed

__all__ = ["Walk", "Walked"]

#: directions tried where the field's own step is not taken, then refined around the best
DIRECTIONS = 64
REFINE = ((9, 1.0), (9, 0.25), (9, 0.0625))

#: a step of the field's own heading is taken when it brings the route at least this fraction of
#: the step earlier on the field (otherwise the best direction is looked for)
DESCENT = 0.5

#: and the best direction replaces it when that brings the route earlier on the field by at
#: least this fraction of the step more
GAIN = 0.25

#: a step that no direction leaves clear is halved up to this many times
HALVINGS = 4

#: directions tried from a step's end on the coast for a way on
EXITS = 32

#: a walk in a dead end is cut back by at most this many points, to one from which a step leads
#: on for this many steps
ESCAPE = 8
LOOKAHEAD = 4
BEAM = 2
MAX_ESCAPES = 16

#: the route keeps within this many steps behind the front, taking up the fractions of any more
#: by going slower (the first whose stretch the vehicle holds)
BEHIND = 2.0
SLOWER = (1.0, 0.5, 0.25)


@dataclass
class Walked:
    """The walk from the goal: points and times from the goal back (``xy[0]`` the goal), the
    duration of the step that gave each point after the first, and ``t_start_front``: when the
    exact start front reaches the last point (no later than ``t[-1]``). ``ahead``: when not
    None, the walk did not meet the start front's set in time: by how long it was ahead of the
    front there (and the other fields are those so far)."""

    xy: list
    t: list
    steps: list
    t_start_front: float = float("nan")
    ahead: float | None = None
    where: np.ndarray | None = None


class Walk:
    """The backward flight on one solve's field (see the module's docstring).

    ``field(x, y, s)`` → ``(value, ∂x, ∂y)``: the arrival time T (``levels`` false) or the
    level set φ(·, s); ``vel(p, t)`` and ``vel_many(points, t)``: the current (at the nearest
    water where a point is on land)."""

    def __init__(self, result, field, levels: bool, step: float, vel, vel_many,
                 behind: float | None = None):
        self.grid, self.disc, self.flow = result.grid, result.disc, result.flow
        self.F, self.t0 = float(result.speed), float(result.t0)
        self.t_disc = float(self.disc.t0 + self.disc.tau)
        self.obstacles = tuple(result.obstacles)
        self.field, self.levels, self.step = field, levels, float(step)
        self.behind = BEHIND if behind is None else float(behind)  # (steps)
        self.vel, self.vel_many = vel, vel_many
        coast = self.grid.coast
        self.coast_args = (coast.edges, coast.ptr, coast.idx, coast.land, self.grid._geom)
        self.poly = self.disc.polygon
        self.cell = min(self.grid.dx, self.grid.dy)

    # ----------------------------------------------------------------- the field
    def score(self, q, s: float) -> float:
        """When the front reached ``q`` (read at time ``s`` on the level sets: ``s`` plus the
        time the front takes from φ's zero level to ``q``); inf where unknown."""
        value, ax, ay = self.field(float(q[0]), float(q[1]), s)
        if not np.isfinite(value):
            return np.inf
        if not self.levels:
            return float(value)
        g = float(np.hypot(ax, ay))
        if not np.isfinite(g) or g == 0.0:
            return np.inf
        u, v = self.vel(q, s)
        rate = self.F * g + u * ax + v * ay
        return s + float(value) / (rate if rate > 0.0 else self.F * g)

    def normal(self, p, s: float, fallback):
        _, ax, ay = self.field(float(p[0]), float(p[1]), s)
        n = np.hypot(ax, ay)
        if not np.isfinite(n) or n == 0.0:
            return fallback
        return np.array([ax, ay]) / n

    # ----------------------------------------------------------------- steps
    def field_step(self, p, t: float, h: float, n_prev, forced):
        """RK4 over ``h`` back from ``(p, t)`` with the heading along the field's normal (the
        one ``forced``, when given, at the first stage)."""
        F = self.F

        def rhs(q, s, first=False):
            n = forced if first and forced is not None else self.normal(q, s, n_prev)
            return -(F * n + self.vel(q, s))

        k1 = rhs(p, t, True)
        k2 = rhs(p + 0.5 * h * k1, t - 0.5 * h)
        k3 = rhs(p + 0.5 * h * k2, t - 0.5 * h)
        k4 = rhs(p + h * k3, t - h)
        return p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def fixed_steps(self, p, t: float, h: float, dirs: np.ndarray) -> np.ndarray:
        """RK4 over ``h`` back from ``(p, t)`` at each of the fixed headings ``dirs`` (m, 2)."""
        F = self.F
        k1 = -(F * dirs + self.vel(p, t))
        k2 = -(F * dirs + self.vel_many(p + 0.5 * h * k1, t - 0.5 * h))
        k3 = -(F * dirs + self.vel_many(p + 0.5 * h * k2, t - 0.5 * h))
        k4 = -(F * dirs + self.vel_many(p + h * k3, t - h))
        return p + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)

    def clear(self, p, q, t: float, h: float) -> bool:
        """Whether the stretch q → p (flown over [t − h, t]) keeps in the water and out of the
        obstacles (at its ends and middle)."""
        if not clear_one(q[0], q[1], p[0], p[1], *self.coast_args):
            return False
        if not self.obstacles:
            return True
        m = 0.5 * (p + q)
        xs = np.array([q[0], m[0], p[0]])
        ys = np.array([q[1], m[1], p[1]])
        ts = np.array([t - h, t - 0.5 * h, t])
        return all(bool(np.all(ob.signed_distance(xs, ys, ts) >= 0.0)) for ob in self.obstacles)

    def best_direction(self, p, t: float, h: float):
        """The step back from ``(p, t)`` over ``h``, at the fixed heading among all whose step
        is clear (and leaves a way on), that ends where the front came earliest: ``(q,
        score)``, ``(None, inf)`` when no step is clear."""
        found = []  # (score, angle, q) of the clear steps
        angles = np.arange(DIRECTIONS) * (2 * np.pi / DIRECTIONS)
        for n, width in ((None, None), *REFINE):
            if n is not None:
                if not found:
                    break
                a_best = min(found, key=lambda f: f[0])[1]
                w = width * 2 * np.pi / DIRECTIONS
                angles = a_best + np.linspace(-w, w, n)
            qs = self.fixed_steps(p, t, h, np.stack([np.cos(angles), np.sin(angles)], axis=1))
            for a, q in zip(angles, qs, strict=True):
                if np.isfinite(q).all() and self.clear(p, q, t, h):
                    found.append((self.score(q, t - h), float(a), q))
        for s, _, q in sorted(found, key=lambda f: (f[0], f[1])):
            if not np.isfinite(s):
                break
            if self.has_exit(q, t - h, h):
                return q, s
        return None, np.inf

    def near_coast(self, q) -> bool:
        """Whether a coast edge meets the 5 × 5 cells around the one holding ``q``."""
        g = self.grid
        i = int(np.clip(np.floor((q[0] - g.x[0]) / g.dx), 0, g.nx - 1))
        j = int(np.clip(np.floor((q[1] - g.y[0]) / g.dy), 0, g.ny - 1))
        ptr = g.coast.ptr
        for jj in range(max(j - 2, 0), min(j + 3, g.ny)):
            a, b = jj * g.nx + max(i - 2, 0), jj * g.nx + min(i + 3, g.nx)
            if ptr[b] != ptr[a]:
                return True
        return False

    def has_exit(self, q, s: float, h: float) -> bool:
        """Whether some step back from ``(q, s)`` over ``h`` is clear (a step of at most a
        cell, away from the coast and the obstacles, always is)."""
        h = min(h, s - self.t0)
        if h <= 0.0 or (not self.obstacles and not self.near_coast(q)):
            return True
        a = np.arange(EXITS) * (2 * np.pi / EXITS)
        qs = self.fixed_steps(q, s, h, np.stack([np.cos(a), np.sin(a)], axis=1))
        return any(bool(np.isfinite(r).all()) and self.clear(q, r, s, h) for r in qs)

    def along_coast(self, p, t: float, h: float, n):
        """Where the field's own step would cross the coast: the step at the fixed heading
        nearest the field's normal ``n`` on either side that leaves it clear (to 1/256 of the
        directions' spacing), of the two the one that ends where the front came earlier — the
        vehicle held off the coast, sliding along it: ``(q, score)``, ``(None, inf)`` when
        neither side is clear or known."""
        a0 = float(np.arctan2(n[1], n[0]))
        da = 2 * np.pi / DIRECTIONS
        k = np.arange(1, DIRECTIONS // 2 + 1)
        best_q, best_s = None, np.inf
        for side in (1.0, -1.0):
            angles = a0 + side * k * da
            qs = self.fixed_steps(p, t, h, np.stack([np.cos(angles), np.sin(angles)], axis=1))
            ok = [bool(np.isfinite(q).all()) and self.clear(p, q, t, h) for q in qs]
            if not any(ok):
                continue
            j = ok.index(True)
            lo, hi = (a0 if j == 0 else float(angles[j - 1])), float(angles[j])  # blocked, clear
            q = qs[j]
            for _ in range(8):
                mid = 0.5 * (lo + hi)
                qm = self.fixed_steps(p, t, h, np.array([[np.cos(mid), np.sin(mid)]]))[0]
                if np.isfinite(qm).all() and self.clear(p, qm, t, h):
                    hi, q = mid, qm
                else:
                    lo = mid
            # a step that ends on the coast where the current pushes onto it leaves no way on
            # (every step back from there is into the land): turned further off the coast
            for m in range(1, 4 * len(k) + 1):
                if self.has_exit(q, t - h, h):
                    break
                a = hi + side * m * da / 4
                q = self.fixed_steps(p, t, h, np.array([[np.cos(a), np.sin(a)]]))[0]
                if not (np.isfinite(q).all() and self.clear(p, q, t, h)):
                    q = None
                    break
            else:
                q = None
            if q is None:
                continue
            s = self.score(q, t - h)
            if s < best_s:
                best_q, best_s = q, s
        return best_q, best_s

    def step_from(self, p, t: float, s_p: float, n_prev, forced):
        """The next point back from ``(p, t)``, its time, score and the step's duration."""
        h = min(self.step, t - self.t0)
        for _ in range(HALVINGS + 1):
            q = self.field_step(p, t, h, n_prev, forced)
            s_q = np.inf
            clear = bool(np.isfinite(q).all()) and self.clear(p, q, t, h) \
                and self.has_exit(q, t - h, h)
            if clear:
                s_q = self.score(q, t - h)
            elif np.isfinite(q).all():
                n = self.normal(p, t, n_prev) if forced is None else forced
                q, s_q = self.along_coast(p, t, h, n)
                if q is None:
                    q = p
            if not (s_q <= s_p - DESCENT * h):
                # (where the field is flat, as beyond the front's last time, or the best
                # direction gains little, the field's own heading goes on)
                q2, s2 = self.best_direction(p, t, h)
                if s2 < s_q - GAIN * h:
                    q, s_q = q2, s2
            if np.isfinite(s_q):
                t_q = self.on_front(p, q, t, h, s_q)
                return q, t_q, s_q, t - t_q
            if clear:  # in the water, where the field is not known (beyond what the solve saw)
                return q, t - h, s_q, h
            h *= 0.5
        raise BacktrackFailure(
            "at {0}, {t}: no heading keeps the vehicle off the coast and the obstacles there (the "
            "current pushes it onto them faster than it can hold off)", points=[p], t=t)

    def on_front(self, p, q, t: float, h: float, s_q: float) -> float:
        """The route's time at ``q``, the step back from ``(p, t)`` over ``h``: ``t − h``, or
        where the front reached ``q`` more than ``BEHIND`` steps earlier (the route is that far
        behind it), as much earlier as brings it within that of the front, or the nearest to
        that of the times between at which the vehicle holds the stretch at a speed through
        the water no more than its own (the route keeps the front's timing, which decides what
        the currents are when it meets them)."""
        t_q = t - h
        extra = t_q - max(s_q + self.behind * self.step, self.t0)
        if not extra > 0.0:
            return t_q
        for f in SLOWER:
            if water_speed(q, p, t_q - f * extra, t, self.flow) <= self.F:
                return t_q - f * extra
        return t_q

    def rollout(self, q, s: float, h: float, depth: int) -> bool:
        """Whether ``depth`` steps back from ``(q, s)`` can be walked: a search in depth over
        the ``BEAM`` clear steps among ``EXITS`` headings that end where the front came
        earliest, at each level."""
        h = min(h, s - self.t0)
        if depth == 0 or h <= 0.0:
            return True
        a = np.arange(EXITS) * (2 * np.pi / EXITS)
        qs = self.fixed_steps(q, s, h, np.stack([np.cos(a), np.sin(a)], axis=1))
        ok = [r for r in qs if np.isfinite(r).all() and self.clear(q, r, s, h)]
        ok.sort(key=lambda r: self.score(r, s - h))
        return any(self.rollout(r, s - h, h, depth - 1) for r in ok[:BEAM])

    def onward(self, p, t: float):
        """The step back from ``(p, t)`` that ends where the front came earliest among those
        from whose end ``LOOKAHEAD`` more steps can be walked: ``(q, t_q, score, h)``, None
        when there is none."""
        h = min(self.step, t - self.t0)
        a = np.arange(DIRECTIONS) * (2 * np.pi / DIRECTIONS)
        qs = self.fixed_steps(p, t, h, np.stack([np.cos(a), np.sin(a)], axis=1))
        found = [(self.score(q, t - h), i) for i, q in enumerate(qs)
                 if np.isfinite(q).all() and self.clear(p, q, t, h)]
        for s, i in sorted(found):
            if self.rollout(qs[i], t - h, h, LOOKAHEAD):
                return qs[i], t - h, s, h
        return None

    def escape(self, out: Walked):
        """Where the walk has walked into a dead end (a shadow the front leaked into, next to a
        coast the current pushes onto, from which every step back is into the land): cut back
        to the latest of its last ``ESCAPE`` points from which a step leads on for
        ``LOOKAHEAD`` steps, and that step."""
        for back in range(1, min(ESCAPE, len(out.xy) - 1) + 1):
            step = self.onward(out.xy[-1 - back], out.t[-1 - back])
            if step is not None:
                del out.xy[-back:], out.t[-back:], out.steps[-back:]
                return step
        p, t = out.xy[-1], out.t[-1]
        raise BacktrackFailure(
            "at {0}, {t}: no heading keeps the vehicle off the coast and the obstacles there (the "
            "current pushes it onto them faster than it can hold off), nor from the route's last "
            "points", points=[p], t=t)

    # ----------------------------------------------------------------- the start
    def meets_start(self, p, t: float, s_p: float):
        """``(met, t_front)``: whether the route at ``(p, t)`` is in the set the exact start
        front holds, and when that front reaches ``p`` (NaN outside it)."""
        if min(s_p, t) > self.t_disc + self.step:
            return False, np.nan
        if signed_distance(self.poly, np.asarray(p, dtype=float)[None])[0] > 0.0:
            return False, np.nan
        td = float(self.disc.arrival(np.array([p[0]]), np.array([p[1]]))[0])
        return True, td

    # ----------------------------------------------------------------- the walk
    def run(self, goal, t_goal: float, first=None, towards=None, through: bool = False) -> Walked:
        """The walk back from ``goal`` at ``t_goal``; ``first``: the heading of the first step
        (a goal on a ridge of T: the side reached first); ``towards``: the direction to take
        where the field gives none at the goal; ``through``: on past the start front's time
        until the walk meets its set (where it is outside it then with the coast between)."""
        p = np.array(goal, dtype=float)
        t = float(t_goal)
        n_prev = first if first is not None else self.normal(p, t, towards)
        forced = first
        out = Walked(xy=[p.copy()], t=[t], steps=[])
        s_p = self.score(p, t)
        lead_since = None  # where the route began to run ahead of the front
        careful = escapes = 0  # steps left to look ahead on; dead ends escaped
        while True:
            met, td = self.meets_start(p, t, s_p)
            if met:
                out.t_start_front = td
                if td > t:
                    out.ahead = td - t
                    out.where = lead_since if lead_since is not None else p.copy()
                return out
            if t <= self.t_disc and (not through or t - self.t0 <= 1e-9 * (self.t_disc - self.t0)):
                # the start front's time passed, outside its set: ahead of the front (by at
                # least as much)
                out.ahead = max(s_p if np.isfinite(s_p) else self.t_disc, self.t_disc) - t
                out.where = lead_since if lead_since is not None else p.copy()
                return out
            step = self.onward(p, t) if careful else None
            try:
                if step is None:
                    step = self.step_from(p, t, s_p, n_prev, forced)
                careful = max(careful - 1, 0)
            except BacktrackFailure:
                # a dead end: cut back to where a step turns off it, and looking ahead for a while
                escapes += 1
                if escapes > MAX_ESCAPES:
                    raise
                step = self.escape(out)
                careful = 2 * LOOKAHEAD
            q, t, s_p, h = step
            forced = None
            if s_p - t > self.cell / self.F:
                lead_since = p.copy() if lead_since is None else lead_since
            else:
                lead_since = None
            p = q
            out.xy.append(p.copy())
            out.t.append(t)
            out.steps.append(h)
            n_prev = self.normal(p, t, n_prev)

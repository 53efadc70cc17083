"""Dynamic formation control (Section 4, Algorithm 1).

1. The leader's time-optimal route (the core planner).
2. Pattern-optimisation times ``T^1 < … < T^N = T_L*``: N equal intervals or given times
   (Remark 5).
3. For each interval and follower: its short-term reachability front from where it is at
   ``T^i`` to ``T^{i+1}``. When the characteristics from its position do not fold, meet land,
   an obstacle or the domain's edge within the interval they *are* the front, exactly (and each
   ray the optimal segment to its end point); otherwise the level set is evolved on the part of
   the grid the follower can reach in the interval (small and cheap) and the front is the zero
   level of φ at ``T^{i+1}``.
4. The pattern optimisation (Eq. 16–17) over the discretised fronts (:mod:`.search`).
5. The followers' segments by backtracking from the chosen points; the routes are their
   unions (Eq. 18).

Infeasibility (Remark 8): when no combination of points keeps every pair of vehicles within
``[d_min, d_max]`` (a narrow passage), the event is recorded with its time and place and, with
``fallback="relax"``, the bounds are widened by a quarter at a time until a combination exists
(the bounds used are recorded: they are never broken silently); ``fallback="error"`` raises
:class:`FormationInfeasible` instead. With ``regroup=True`` the leader's own front is searched
first (the leader leaves its plan to keep the group, and re-plans).

With ``along`` > 0 the search also checks the bounds, and scores the pattern, at sub-times
inside each interval, on each candidate's optimal segment (:mod:`.tracks`).
"""

from __future__ import annotations

import functools
import itertools
import time as _time
from dataclasses import dataclass, field, replace

import numpy as np

from oceanreach.errors import BacktrackFailure, FlowError, InvalidInput, PlacedError, UnreachableGoal
from oceanreach.formation.scores import RegularPolygon
from oceanreach.formation.search import search, search_centre, search_regular
from oceanreach.formation.tracks import disc_tracks, field_tracks
from oceanreach.grid import Grid
from oceanreach.levelset.solver import check_flow_and_grid, reach, resolve_settings
from oceanreach.levelset.start import StartFront, _rays, start_front
from oceanreach.planning.backtrack import HELD, backtrack, first_arrival
from oceanreach.planning.plan import check_clearance, plan
from oceanreach.planning.route import Route

#: rounds of checking the search's pick on its segments; after them the search keeps to the
#: candidates whose segments are known
VERIFY = 8

__all__ = ["FormationInfeasible", "FormationResult", "Optimisation", "plan_formation"]


class FormationInfeasible(PlacedError):
    """No combination of reachable points satisfies the distance bounds (Remark 8)."""


@dataclass(frozen=True, kw_only=True)
class Optimisation:
    """One pattern optimisation at time ``t``: the leader's point, the chosen follower points,
    their score, the search's size and time, and the bounds it needed."""

    t: float
    leader: tuple
    points: np.ndarray
    score: float
    candidates: tuple
    combinations: int
    feasible: int
    wall_s: float
    fronts_wall_s: float
    exact_fronts: int
    d_min: float
    d_max: float
    relaxed: bool
    regrouped: bool = False  # the leader left its planned route to keep the group (Remark 8)
    planned_leader: tuple = ()  # with ``regrouped``: where the leader's plan had it
    fronts: tuple = ()  # the discretised fronts searched, one (n, 2) array per follower

    def summary(self) -> dict:
        return {"t": self.t, "leader": list(self.leader), "followers": self.points.tolist(),
                "score": self.score, "candidates": list(self.candidates),
                "combinations": self.combinations, "feasible_combinations": self.feasible,
                "search_wall_s": self.wall_s, "fronts_wall_s": self.fronts_wall_s,
                "fronts_by_characteristics": self.exact_fronts, "d_min": self.d_min,
                "d_max": self.d_max, "relaxed": self.relaxed, "regrouped": self.regrouped,
                **({"planned_leader": list(self.planned_leader)} if self.regrouped else {})}


@dataclass(frozen=True, kw_only=True, eq=False)
class FormationResult:
    """The group's routes (leader first, then the followers: the polygon's cyclic order), the
    optimisations, and the score sampled finely along the mission."""

    leader: Route
    followers: list
    optimisations: list
    score: object
    t: np.ndarray
    gamma: np.ndarray
    sides: np.ndarray  # (n_t, m): |p_{k+1} − p_k| in cyclic order
    events: list = field(default_factory=list)
    wall_s: float = 0.0

    @property
    def routes(self) -> list:
        return [self.leader, *self.followers]

    @property
    def gamma_mean(self) -> float:
        """Time mean of the score over the mission (trapezoidal)."""
        span = self.t[-1] - self.t[0]
        return float(np.trapezoid(self.gamma, self.t) / span) if span > 0 else float(self.gamma[0])

    @property
    def gamma_max(self) -> float:
        return float(np.max(self.gamma))

    def to_dataframe(self):
        """γ(t) and the polygon's sides over the mission as a ``pandas.DataFrame`` indexed by
        time: ``gamma``, ``side_1`` … ``side_m``."""
        import pandas as pd

        sides = {f"side_{k + 1}": self.sides[:, k] for k in range(self.sides.shape[1])}
        columns = {"gamma": self.gamma, **sides}
        return pd.DataFrame(columns, index=pd.Index(self.t, name="t"))

    def __repr__(self) -> str:
        return (f"FormationResult({len(self.routes)} vehicles, {len(self.optimisations)} optimisations, "
                f"γ mean {self.gamma_mean:.3g} max {self.gamma_max:.3g}, sides {self.sides.min():.3g}–"
                f"{self.sides.max():.3g}, {len(self.events)} events)")

    def _repr_html_(self) -> str:
        from oceanreach.io.html import table

        rows = [("vehicles", ", ".join(r.name for r in self.routes)),
                ("optimisations", len(self.optimisations)),
                ("γ", f"mean {self.gamma_mean:.3g}, max {self.gamma_max:.3g}"),
                ("sides", f"{self.sides.min():.3g} to {self.sides.max():.3g}"),
                ("leader's arrival", f"{self.leader.arrival_time:.6g}"), ("events", len(self.events))]
        return table("FormationResult", rows)

    @property
    def short(self) -> list:
        """The segments that end short of the point the search chose, where the level set's
        front reached it sooner than the vehicle flying its segment does (a passage the grid
        resolves too coarsely for the group's fronts): one dict per segment, its vehicle, the
        time it ends, how much later it would reach the point and how far short of it it is."""
        out = []
        for r in self.routes:
            for seg in r.info.get("segments", ()):
                if "late_at_point" in seg.info:
                    out.append({"vehicle": r.name, "t": float(seg.arrival_time),
                                "at": [float(v) for v in seg.xy[-1]],
                                "late_s": seg.info["late_at_point"],
                                "short_of_point": seg.info["short_of_point"]})
        return out

    def summary(self) -> dict:
        return {
            "gamma_mean": self.gamma_mean, "gamma_max": self.gamma_max,
            "side_min": float(self.sides.min()), "side_mean": float(self.sides.mean()),
            "side_max": float(self.sides.max()),
            "optimisation_times": [o.t for o in self.optimisations],
            "optimisations": [o.summary() for o in self.optimisations],
            "infeasible": self.events, "short_of_their_points": self.short, "wall_s": self.wall_s,
        }


def _resample(line: np.ndarray, spacing: float, closed: bool) -> np.ndarray:
    """Points every ``spacing`` along a polyline (its vertices when they are closer)."""
    pts = np.asarray(line, dtype=float)
    if closed:
        pts = np.vstack([pts, pts[:1]])
    seg = np.hypot(*np.diff(pts, axis=0).T)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if s[-1] <= 0:
        return pts[:1]
    n = max(int(np.ceil(s[-1] / spacing)), 1)
    q = np.linspace(0.0, s[-1], n, endpoint=not closed)
    return np.stack([np.interp(q, s, pts[:, 0]), np.interp(q, s, pts[:, 1])], axis=1)


def _subgrid(grid: Grid, centre, radius: float) -> Grid:
    """The cells of ``grid`` within ``radius`` of ``centre`` (a box, at least 8 × 8 cells)."""
    i0 = int(np.floor((centre[0] - radius - grid.x[0]) / grid.dx))
    i1 = int(np.ceil((centre[0] + radius - grid.x[0]) / grid.dx))
    j0 = int(np.floor((centre[1] - radius - grid.y[0]) / grid.dy))
    j1 = int(np.ceil((centre[1] + radius - grid.y[0]) / grid.dy))
    i0, j0 = max(i0, 0), max(j0, 0)
    i1, j1 = min(max(i1, i0 + 8), grid.nx), min(max(j1, j0 + 8), grid.ny)
    i0, j0 = max(min(i0, i1 - 8), 0), max(min(j0, j1 - 8), 0)
    # the coast itself when the grid has one (its polygons, clipped to the box by the grid)
    land = grid.geometry if grid.geometry is not None else \
        (None if grid.land is None else grid.land[j0:j1, i0:i1])
    return Grid(x=(grid.x[0] + i0 * grid.dx, grid.x[0] + i1 * grid.dx),
                y=(grid.y[0] + j0 * grid.dy, grid.y[0] + j1 * grid.dy), shape=(i1 - i0, j1 - j0),
                land=land)


def _sees(grid, arrival: np.ndarray, pts: np.ndarray, reached: bool) -> np.ndarray:
    """Which points see, across the water, a cell centre of the four around them that the front
    reached (``reached``), or a water centre it did not reach (not ``reached``)."""
    fi = (pts[:, 0] - grid.x[0]) / grid.dx - 0.5
    fj = (pts[:, 1] - grid.y[0]) / grid.dy - 0.5
    i0, j0 = np.floor(fi).astype(int), np.floor(fj).astype(int)
    seen = np.zeros(len(pts), dtype=bool)
    for dj in (0, 1):
        for di in (0, 1):
            i = np.clip(i0 + di, 0, grid.nx - 1)
            j = np.clip(j0 + dj, 0, grid.ny - 1)
            known = np.isfinite(arrival[j, i])
            which = (known if reached else ~known & ~grid.coast.land[j, i]) & ~seen
            if which.any():
                centres = np.stack([grid.xc[i[which]], grid.yc[j[which]]], 1)
                seen[np.flatnonzero(which)] = grid.coast.clear(pts[which], centres)
    return seen


def _in_sight_of_the_front(grid, arrival: np.ndarray, pts: np.ndarray) -> np.ndarray:
    """Which points see, across the water, a cell centre of the four around them that the front
    reached: the others lie where the level set's zero contour runs past the front's cells (in
    a cove behind a headland thinner than a cell, φ carried across the coast), places no route
    of the solve leads to (the backtracking reads the field from such centres only)."""
    return _sees(grid, arrival, pts, reached=True)


#: initial headings of a vehicle's flights (:meth:`_Front.flights`)
RAYS = 512


class _Front:
    """A follower's short-term front from ``y`` at ``t0`` to ``t1`` and its optimal segments."""

    def __init__(self, flow, grid, y, t0, t1, speed, settings, obstacles, spacing):
        self.t0, self.t1 = t0, t1
        h = max(grid.dx, grid.dy)
        margin = settings.obstacle_margin * h
        vmax = flow.max_speed(t0, t1)
        vmax = 0.0 if vmax is None else float(vmax)
        reach_r = (speed + vmax) * (t1 - t0)
        inside = (grid.x[0] + 2 * h < y[0] - reach_r and y[0] + reach_r < grid.x[1] - 2 * h
                  and grid.y[0] + 2 * h < y[1] - reach_r and y[1] + reach_r < grid.y[1] - 2 * h)
        disc = start_front(flow, grid, y, speed, t0, speed * (t1 - t0), obstacles=obstacles,
                           clearance=margin + h, shrink=False) if inside else None
        if disc is not None:
            self.exact = True
            self.disc = disc
            self.points = self._wet_rays(grid, _resample(disc.polygon, spacing, closed=True))
            return
        if speed * (t1 - t0) < 4.0 * h:
            # too short an interval for the level set to resolve: the rays at t1, where they
            # stay in the water and out of obstacles (they are exact up to the first contact)
            times, xs, ps = _rays(flow, y, t0, t1 - t0, speed, 256, 24, 1e-3 * h, grid)
            self.exact = True
            self.disc = StartFront(start=tuple(map(float, y)), t0=t0, tau=t1 - t0, speed=speed,
                                   times=times, xs=xs, ps=ps)
            pts = _resample(self.disc.polygon, spacing, closed=True)
            keep = ~grid.dry(pts[:, 0], pts[:, 1])
            for ob in obstacles:
                keep &= ob.signed_distance(pts[:, 0], pts[:, 1], t1) > margin
            self.points = self._wet_rays(grid, pts[keep])
            return
        self.exact = False
        radius = (speed + vmax) * (t1 - t0) + (settings.band_width + 4) * h
        sub = _subgrid(grid, y, radius)
        self.result = reach(flow, sub, start=y, speed=speed, t0=t0, t_max=t1,
                            settings=settings.replace(keep_levels=True), obstacles=obstacles)
        import contourpy

        phi = self.result.history.block(t1, slice(None), slice(None))
        phi = np.where(np.isfinite(phi), phi, 1.0)
        lines = contourpy.contour_generator(x=sub.xc, y=sub.yc, z=phi).lines(0.0)
        pts = [_resample(np.asarray(line), spacing, closed=False) for line in lines if len(line) > 1]
        pts = np.vstack(pts) if pts else np.zeros((0, 2))
        if pts.shape[0]:
            pts = pts[~sub.dry(pts[:, 0], pts[:, 1])]
            pts = pts[_in_sight_of_the_front(sub, self.result.arrival, pts)]
        self.points = pts

    @classmethod
    def flights(cls, flow, grid, y, t0, t1, speed, settings, obstacles) -> _Front:
        """The vehicle's flights from ``y`` at its speed over ``[t0, t1]`` along the
        characteristics (Eq. 3's rays, ``RAYS`` initial headings), their end points the
        candidates: where a tidal passage a few cells wide lets the level set's front run ahead
        of what a vehicle can fly, so that no segment backtracked to its points can be flown,
        these are points the vehicle does reach at ``t1``, each by its ray (optimal up to the
        first caustic, a flight at its speed in any case). Rays that reach the coast, or come
        within the obstacles' margin, are no candidates."""
        self = cls.__new__(cls)
        self.t0, self.t1, self.exact = t0, t1, True
        self.disc = _fan(flow, grid, y, t0, t1, speed, RAYS)
        times, xs = self.disc.times, self.disc.xs
        keep = ~self.disc.stopped & ~grid.dry(xs[-1, :, 0], xs[-1, :, 1])
        margin = settings.obstacle_margin * max(grid.dx, grid.dy)
        for ob in obstacles:
            tt = np.broadcast_to(times[:, None], xs.shape[:2])
            keep &= np.min(ob.signed_distance(xs[..., 0], xs[..., 1], tt), axis=0) > margin
        self.points = xs[-1][keep]
        return self

    def _wet_rays(self, grid, pts: np.ndarray) -> np.ndarray:
        # on an exact front a point between a ray stopped by a coast and a free one is reached
        # by neither: its interpolated ray would cut the corner of the land
        if grid.land is None or len(pts) == 0:
            return pts
        tr = disc_tracks(self.disc, pts, np.linspace(self.t0, self.t1, 33))
        return pts[~grid.dry(tr[..., 0], tr[..., 1]).any(axis=1)]

    def tracks(self, points, times) -> np.ndarray:
        """Positions (n, S, 2) at ``times`` on the optimal segments ending at ``points``."""
        if self.exact:
            return disc_tracks(self.disc, points, times)
        return field_tracks(self.result, points, self.t1, times)

    def segment(self, z, name: str) -> Route:
        if self.exact:
            t, xy, heading = self.disc.track(z)
            return Route(t=t, xy=xy, heading=heading, speed=self.disc.speed, start=tuple(xy[0]),
                         goal=tuple(map(float, z)), t0=self.t0, arrival_time=self.t1, name=name)
        # a point the front reached well before t1 and left behind (on the coast, where the
        # reachable set has stopped growing: no water around it still unreached) is backtracked
        # from when it was reached, and waited at
        grid = self.result.grid
        t = first_arrival(self.result, z)
        cell = min(grid.dx, grid.dy)
        behind = not _sees(grid, self.result.arrival, np.asarray(z, dtype=float)[None], reached=False)[0]
        t = t if behind and np.isfinite(t) and t < self.t1 - cell / self.result.speed else self.t1
        # (on the kept level sets only among obstacles: here they were kept for the contour)
        seg = backtrack(self.result, tuple(map(float, z)), t, name=name, arrive_at=self.t1,
                        levels=bool(self.result.obstacles))
        return _on_time(seg, self.t1, min(grid.dx, grid.dy))


def _on_time(seg: Route, t1: float, cell: float) -> Route:
    """``seg`` as the vehicle flies it up to ``t1``, when the group is to be together.

    A point of a level-set front (the zero contour at ``t1``) is reached by the front a little
    sooner than by the vehicle flying its backtracked polyline at its speed through the current:
    in open water by the front's truncation error, along a coast by up to a cell of travel. The
    vehicle is then short of the point at ``t1``, and the segment ends where it is (the next one
    starts there and then). A point it reaches more than a cell's travel (``cell`` / speed)
    later is not on its front: the level set ran ahead of what a vehicle can fly there (in a
    tidal passage a few cells wide, where a vehicle that is late misses the tide), and a segment
    the vehicle could only hold faster than its speed is no segment either."""
    if seg.speeds is not None and np.max(seg.speeds) > seg.speed * (1.0 + HELD):
        k = int(np.argmax(seg.speeds))
        raise BacktrackFailure(
            f"the segment needs {seg.speeds[k] / seg.speed:.3g} × the vehicle's speed through the "
            "water from {0} at {t}", route=seg.name, points=[seg.xy[k]], t=float(seg.t[k]))
    late = seg.arrival_time - t1
    if late <= 1e-9 * (t1 - seg.t0):
        return seg
    if late > cell / seg.speed:
        raise BacktrackFailure(
            f"flown at its speed, the segment to {{0}} arrives {late:.3g} after {{t}}, when the "
            "front reached it: more than a cell's travel", route=seg.name, points=[seg.xy[-1]], t=t1)
    short = _cut(seg, seg.t0, t1)
    gap = float(np.hypot(*(np.asarray(seg.xy[-1]) - short.xy[-1])))
    return replace(short, info={**seg.info, "late_at_point": float(late), "short_of_point": gap})


class _Fronts:
    """A vehicle's fronts over one interval at its speed and at the slower speeds it may take
    (Remark 3), searched as one set of points; each point's track and segment are its front's."""

    def __init__(self, fronts):
        self.fronts = [f for f in fronts if len(f.points)] or fronts[:1]
        self.points = np.vstack([f.points for f in self.fronts])
        self.owner = np.concatenate([np.full(len(f.points), i) for i, f in enumerate(self.fronts)])
        self.exact = sum(f.exact for f in self.fronts)  # how many are exact (characteristics)

    def tracks(self, index, times) -> np.ndarray:
        """Positions (n, S, 2) at ``times`` on the segments ending at the points ``index``."""
        index = np.asarray(index, dtype=int)
        out = np.empty((len(index), np.size(times), 2))
        for i, f in enumerate(self.fronts):
            sel = self.owner[index] == i
            if sel.any():
                out[sel] = f.tracks(self.points[index[sel]], times)
        return out

    def segment(self, i: int, z, name: str) -> Route:
        """The segment to the point ``i`` (at ``z``, its track's end)."""
        return self.fronts[self.owner[i]].segment(z, name)


def _times(t0: float, t_arrival: float, N, times) -> np.ndarray:
    if times is not None:
        T = np.asarray(times, dtype=float).ravel()
        if T.size < 1 or not np.isfinite(T).all():
            raise InvalidInput(f"times = {times!r}: need one or more finite optimisation times")
        if not (np.diff(T) > 0).all() or T[0] <= t0 or T[-1] > t_arrival + 1e-12:
            raise InvalidInput(
                f"times = {T.tolist()}: must increase, after the release t0 = {t0:g} and not after "
                f"the leader's arrival {t_arrival:g}")
        if T[-1] < t_arrival:
            T = np.append(T, t_arrival)
        return T
    if isinstance(N, bool) or not isinstance(N, int | np.integer) or N < 1:
        raise InvalidInput(f"N = {N!r}: need a whole number of intervals >= 1")
    return t0 + (t_arrival - t0) * np.arange(1, N + 1) / N


def plan_formation(flow, grid, *, leader_start, leader_goal, followers, speed, t0: float = 0.0,
                   N: int | None = 3, times=None, score=None, d_min: float = 0.0,
                   d_max: float = np.inf, fallback: str = "relax", settings=None, obstacles=(),
                   spacing: float | None = None, samples_per_interval: int = 40,
                   reference: str = "leader", progress=None, along: int = 0,
                   regroup: bool = False, max_delay: float = 0.25, slow=()) -> FormationResult:
    """Algorithm 1: the leader's time-optimal route, and followers that keep the pattern.

    Parameters
    ----------
    leader_start, leader_goal : (x, y)
    followers : sequence of (x, y)
        The followers' start points, in the polygon's cyclic order after the leader.
    speed : float or sequence
        Speed through the water, one for all or one per vehicle (leader first).
    N : int, or ``times``
        N equal intervals of the leader's mission, or the optimisation times themselves.
    score : callable
        ``score(P (..., m, 2)) -> (...)``; default :class:`RegularPolygon` (λ_side 1, λ_angle 0).
    d_min, d_max : float
        Bounds on the distance between every pair of vehicles at the optimisation times.
    fallback : "relax" or "error"
        What to do when no combination satisfies the bounds: widen them as little as is
        feasible (d_min × 0.8^x, d_max × 1.25^x, x found to 1/32), or raise.
    spacing : float
        Spacing of the points of the discretised fronts; default a quarter of a cell.
    reference : "leader" or "centre"
        "centre" (Remark 1): the time-optimal route is planned for the group's centre of mass
        (from the centroid of all starts to ``leader_goal``), every vehicle — the first one
        included — gets a short-term front, and the search picks the most regular polygon whose
        centroid is within two front spacings of the centre's point (``d_min``/``d_max`` then
        also bound each vehicle's distance from the centre). Vectorised, not compiled: slower.
    progress : callable(k, n), optional
        Called after each of the ``n`` optimisations (``k`` = 1 … n).
    along : int
        Sub-times inside each interval (besides its end) at which the search also checks the
        bounds and scores the pattern, on each candidate's optimal segment: a combination's
        score is then the root mean square of γ over the interval's sub-times, not only its
        value at the end (0, the default: at the optimisation times only, Eq. 17 as written).
        The candidates' positions come from vectorised tracks (:mod:`oceanreach.formation.tracks`);
        the bounds of the combination found are checked on its backtracked segments themselves,
        and where they fail the search is repeated with the segments' positions.
        With ``reference="centre"`` only the optimisation times are checked.
    regroup : bool
        (Off by default.) When no combination keeps the bounds (Remark 8), search the leader's own short-term
        front too: the leader goes to the point that makes the bounds feasible at the least
        score plus departure from its plan, re-plans its time-optimal route from there, and
        the optimisations go on at the same interval (the mission may take longer). A regroup
        may cost the leader at most one interval more than holding still, there are at most as
        many regroups as planned optimisations, and the leader may arrive at most
        ``max_delay`` × its optimal duration late (a group that cannot pass a narrow passage
        together stops waiting). Only when that fails too does ``fallback`` apply.
    slow : sequence of float
        Remark 3, relaxing time-optimality for a better formation: fractions in (0, 1) of each
        vehicle's speed at which it may also go through an interval. Each follower's fronts at
        those speeds are searched with its full-speed front (and, in a regroup, the leader's),
        so a vehicle that is ahead can hold back; a vehicle on a slowed segment goes at that
        speed for the whole interval, and its route's ``speeds`` schedule records it. A fraction
        a leaves the vehicle (1 − a) F × interval behind at the interval's end, so values near
        1 matter. Default ``()``: every segment is time-optimal (Eq. 17 as written).
    """
    wall0 = _time.perf_counter()
    settings = resolve_settings(settings)
    if fallback not in ("relax", "error"):
        raise InvalidInput(f"fallback = {fallback!r}: choose 'relax' or 'error'")
    if isinstance(along, bool) or not isinstance(along, int | np.integer) or along < 0:
        raise InvalidInput(f"along = {along!r}: need a whole number of sub-times >= 0")
    try:
        max_delay = float(max_delay)
    except (TypeError, ValueError):
        raise InvalidInput(f"max_delay = {max_delay!r}: need a number >= 0") from None
    if not (max_delay >= 0.0):
        raise InvalidInput(f"max_delay = {max_delay!r}: need a number >= 0 (a fraction of the "
                           "leader's optimal duration)")
    slow = () if slow is None else slow
    try:
        slow = tuple(float(a) for a in np.atleast_1d(np.asarray(slow, dtype=float)))
    except (TypeError, ValueError):
        raise InvalidInput(f"slow = {slow!r}: need fractions of the speed in (0, 1)") from None
    if not all(0.0 < a < 1.0 for a in slow):
        raise InvalidInput(f"slow = {list(slow)!r}: each fraction of the speed must be in (0, 1) "
                           "(1 is the full speed, always searched)")
    check_flow_and_grid(flow, grid)
    followers = [grid.check_point(f"followers[{k}]", p) for k, p in enumerate(followers)]
    if not followers:
        raise InvalidInput("followers: need at least one follower start point")
    m = len(followers) + 1
    speeds = np.broadcast_to(np.asarray(speed, dtype=float), (m,)) if np.ndim(speed) == 0 else \
        np.asarray(speed, dtype=float)
    if speeds.shape != (m,):
        raise InvalidInput(f"speed: one value or one per vehicle ({m}), got {np.shape(speed)}")
    for k, F in enumerate(speeds):
        if not (np.isfinite(F) and F > 0):
            raise InvalidInput(f"speed[{k}] = {float(F)!r}: the vehicle speed must be a finite number > 0")
    try:
        d_min, d_max = float(d_min), float(d_max)
    except (TypeError, ValueError):
        raise InvalidInput(f"d_min, d_max = {d_min!r}, {d_max!r}: need numbers") from None
    if not (0.0 <= d_min < d_max):
        raise InvalidInput(f"d_min = {d_min!r}, d_max = {d_max!r}: need 0 <= d_min < d_max")
    score = RegularPolygon() if score is None else score
    if not callable(score):
        raise InvalidInput(f"score = {score!r}: need a callable of the vertex positions")
    h = min(grid.dx, grid.dy)
    spacing = 0.25 * h if spacing is None else float(spacing)
    finder = search_regular if isinstance(score, RegularPolygon) else search

    if reference not in ("leader", "centre"):
        raise InvalidInput(f"reference = {reference!r}: choose 'leader' or 'centre'")
    leader_start = grid.check_point("leader_start", leader_start)
    if reference == "centre":
        # every vehicle is searched; the reference point is the centre's
        followers = [leader_start, *followers]
        speeds = np.concatenate([speeds[:1], speeds])
        centroid = tuple(np.mean(np.array(followers), axis=0))
        leader = plan(flow, grid, start=centroid, goal=leader_goal, speed=float(speeds[0]), t0=t0,
                      settings=settings, obstacles=obstacles, name="centre", simulate=False)

        def finder(score, C, fronts, lo, hi, keep=None, tie=0.0, tol=2.0 * spacing, **_):
            # (the centre's search checks the optimisation times only)
            return search_centre(score, C, fronts, lo, hi, tol=tol, keep=keep, tie=tie)
        along = 0
    else:
        leader = plan(flow, grid, start=leader_start, goal=leader_goal, speed=float(speeds[0]),
                      t0=t0, settings=settings, obstacles=obstacles, name="leader", simulate=False)
    T = list(_times(float(t0), leader.arrival_time, N, times))
    t_span = float(flow.time_span()[1])  # (a trap is looked for up to the next time, within it)
    land = grid.land is not None and bool(np.any(grid.land))  # (flights: where fronts meet a coast)
    interval = (T[-1] - float(t0)) / len(T)  # the optimisation interval kept after a regroup
    regroup = regroup and reference == "leader"
    n_planned, n_regroups = len(T), 0
    planned = leader  # the leader's time-optimal route from its start
    route_L, route_from, leader_parts = leader, float(t0), []  # the leader's plan in force
    where = [np.asarray(p, dtype=float) for p in followers]
    segments = [[] for _ in followers]
    optimisations, events = [], []
    t_prev = float(t0)
    k_opt = 0
    while k_opt < len(T):
        t_next = float(T[k_opt])
        if progress is not None and k_opt:
            progress(k_opt, len(T))
        w0 = _time.perf_counter()
        fronts = [_Fronts([_Front(flow, grid, tuple(where[k]), t_prev, t_next, a * float(speeds[k + 1]),
                                  settings, obstacles, spacing) for a in (1.0, *slow)])
                  for k in range(len(followers))]
        sub = t_prev + (t_next - t_prev) * np.arange(1, along + 2) / (along + 1)
        sub[-1] = t_next
        # the candidates' tracks, computed when a search needs them: a point farther than the
        # upper bound from the leader's end point is no candidate (NaN rows are pruned)
        tracks = [np.full((len(f.points), sub.size, 2), np.nan) for f in fronts] if along else None
        filled = [0] * len(fronts)

        def ensure(end, hi, fronts=fronts, tracks=tracks, filled=filled, sub=sub):
            for k, f in enumerate(fronts):
                todo = np.isnan(tracks[k][:, -1, 0])
                if filled[k]:  # a second need (a regroup, a relaxation): all the rest at once
                    need = np.flatnonzero(todo)
                else:
                    d = np.hypot(f.points[:, 0] - end[0], f.points[:, 1] - end[1])
                    need = np.flatnonzero(todo & (d <= hi))
                if need.size:
                    tracks[k][need] = f.tracks(need, sub)
                    filled[k] += 1
        fronts_wall = _time.perf_counter() - w0
        L = route_L.position_at(t_next)
        L_track = route_L.position_at(sub)
        lo, hi, relaxed = d_min, d_max, False
        # ties: within the score's resolution on fronts sampled every `spacing`, keep the
        # formation's orientation (offsets from the leader) as it is
        L_now = route_L.position_at(t_prev)
        keep = np.array([w - L_now for w in where])
        size = float(np.mean(np.hypot(keep[:, 0], keep[:, 1])))
        tie = 0.5 * spacing / size if size > 0 else 0.0

        segs = {}  # (follower, candidate) -> its backtracked segment

        # a segment's end must leave the vehicle a way off the coast up to the next time
        horizon = min(float(T[k_opt + 1]), t_span) if k_opt + 1 < len(T) else None

        def segment_of(k, z, fronts=fronts, segs=segs, tracks=tracks, t_next=t_next, horizon=horizon):
            # the search returns the candidates' points (their tracks' last positions)
            ends = fronts[k].points if tracks is None else tracks[k][:, -1]
            i = int(np.flatnonzero((ends == z).all(axis=1))[0])
            if (k, i) not in segs:
                try:
                    seg = fronts[k].segment(i, z, name=f"follower-{k + 1}")
                except BacktrackFailure:  # no segment to it the follower can fly
                    seg = None
                if seg is not None and horizon is not None and not _free(
                        flow, grid, seg.xy[-1], t_next, horizon, speeds[k + 1]):
                    seg = None  # a trap: from there, the current puts it ashore
                segs[(k, i)] = seg
            return i, segs[(k, i)]

        def run(lo, hi, L=L, L_track=L_track, fronts=fronts, tracks=tracks, keep=keep, tie=tie,
                sub=sub, segs=segs, probe=False):
            # with tracks, the chosen combination's bounds are checked on its backtracked
            # segments themselves (the tracks follow the arrival field, which two optimal ways
            # round an island can tell apart from the backtracking); where they fail, the
            # candidates' tracks become the segments' positions and the search is done again.
            # After VERIFY rounds, the search is made among the candidates whose segments are
            # known. A probe (the regroup's scan of the leader's points) takes the tracks as
            # they are
            if tracks is not None:
                ensure(L_track[-1], hi)
            for _ in range(VERIFY):
                res = finder(score, L, [f.points for f in fronts], lo, hi, keep=keep, tie=tie,
                             tracks=tracks, leader_track=L_track if tracks is not None else None)
                if tracks is None or res.points is None or probe:
                    return res
                true = []
                for k in range(len(fronts)):
                    i, seg = segment_of(k, res.points[k])
                    if seg is None:  # (a point no segment reaches: out of the search)
                        pos = np.full_like(tracks[k][i], np.nan)
                    else:
                        pos = seg.position_at(sub)
                        pos[-1] = seg.xy[-1]  # (the point, or where the vehicle is short of it)
                    true.append((i, pos))
                if _within(np.stack([L_track, *(p for _, p in true)], axis=1), lo, hi):
                    return res
                for k, (i, pos) in enumerate(true):
                    tracks[k][i] = pos
            known = [sorted(i for (q, i), s in segs.items() if q == k and s is not None)
                     for k in range(len(fronts))]
            return finder(score, L, [tracks[k][known[k], -1] for k in range(len(fronts))], lo, hi,
                          keep=keep, tie=tie, tracks=[tracks[k][known[k]] for k in range(len(fronts))],
                          leader_track=L_track)

        res = run(lo, hi)
        leader_seg, regrouped = None, False
        if res.points is None:
            events.append({"t": t_next, "leader": [float(L[0]), float(L[1])],
                           "d_min": d_min, "d_max": d_max,
                           "candidates": list(res.candidates)})
            if land:
                # the followers' flights too, and the search again
                _add_flights(fronts, tracks, sub.size, [
                    _Front.flights(flow, grid, tuple(where[k]), t_prev, t_next, float(speeds[k + 1]),
                                   settings, obstacles) for k in range(len(fronts))])
                res = run(lo, hi)
                events[-1]["flights"] = res.points is not None
            if regroup and res.points is None:
                w1 = _time.perf_counter()
                lead = _Fronts([_Front(flow, grid, tuple(L_now), t_prev, t_next, a * float(speeds[0]),
                                       settings, obstacles, spacing) for a in (1.0, *slow)])

                def verified(j, lead=lead, sub=sub, run=run):
                    # the pattern along the leader's own segment, not its track
                    z = lead.points[j]
                    try:
                        seg = lead.segment(j, z, name="leader")
                    except BacktrackFailure:  # a point the leader has no segment to it can fly
                        return None
                    res_z = run(d_min, d_max, L=z, L_track=seg.position_at(sub), tie=0.0) if along \
                        else run(d_min, d_max, L=z)
                    return (seg, res_z) if res_z.points is not None else None

                got = _regroup(functools.partial(run, probe=True), lead, sub if along else None, L,
                               d_min, d_max, float(speeds[0]) * (t_next - t_prev), verified)
                if got is not None:
                    seg, res_z = got
                    z = tuple(map(float, seg.xy[-1]))
                    # what the leader gained on its goal over the interval (the interval itself
                    # on its plan; 0 had it stood still). A regroup may cost the leader at most
                    # one more interval, the mission may grow by at most max_delay of the
                    # leader's optimal duration, and there are at most as many regroups as
                    # planned optimisations: a group cannot wait in front of a passage for ever
                    new = None
                    if res_z.points is not None and n_regroups < n_planned:
                        try:
                            new = plan(flow, grid, start=z, goal=leader_goal, speed=float(speeds[0]),
                                       t0=t_next, settings=settings, obstacles=obstacles,
                                       name="leader", simulate=False)
                        except UnreachableGoal:  # from there, not within the flow's time span
                            events[-1]["leader_goal_unreachable"] = True
                        except BacktrackFailure as exc:  # from there, no route it can fly
                            events[-1]["leader_route_failed"] = str(exc)
                    if new is not None:
                        gain = (route_L.arrival_time - t_prev) - (new.arrival_time - t_next)
                        events[-1]["leader_gain"] = float(gain)
                        late = new.arrival_time - planned.arrival_time
                        if gain > -interval and late <= max_delay * (planned.arrival_time - float(t0)):
                            n_regroups += 1
                            res, leader_seg, new_route, regrouped = res_z, seg, new, True
                            events[-1].update({"regrouped": True, "leader_moved_to": list(z)})
                fronts_wall += _time.perf_counter() - w1
            if res.points is None and fallback == "error":
                raise FormationInfeasible(
                    f"at {{t}} (leader at {{0}}) no reachable points keep every pair of vehicles "
                    f"within [{d_min:g}, {d_max:g}] (candidates per follower "
                    f"{list(res.candidates)}); widen the bounds, slow a follower, or use "
                    "fallback='relax'", points=[L], t=t_next)
            if res.points is None:
                got = _least_relaxation(run, d_min, d_max)
                if got is None:
                    if tracks is not None:
                        ensure(L_track[-1], np.inf)
                    _try_each(fronts, tracks, segs, segment_of, L)
                    got = _least_relaxation(run, d_min, d_max)
                if got is None:
                    raise FormationInfeasible(
                        "at {t} a follower has no segment it can fly to any point of its fronts, nor "
                        "a flight that keeps off the coast (the current sets it ashore): refine "
                        "the grid", t=t_next)
                res, lo, hi = got
                relaxed = True
                events[-1].update({"relaxed_d_min": lo, "relaxed_d_max": hi})
        for k in range(len(fronts)):
            seg = segment_of(k, res.points[k])[1]
            if seg is None:
                raise FormationInfeasible(
                    "at {t} no segment it can fly reaches the point chosen for it, {0}: refine "
                    "the grid", route=f"follower-{k + 1}", points=[res.points[k]], t=t_next)
            if obstacles:  # every segment is checked against every obstacle (loudly)
                seg = replace(seg, clearances=check_clearance(seg, obstacles, grid))
            segments[k].append(seg)
            where[k] = np.asarray(seg.xy[-1], dtype=float)
        if leader_seg is not None:
            # the leader keeps the group: its segment to the chosen point, then a new
            # time-optimal route from there; the optimisations go on at the same interval
            if obstacles:
                leader_seg = replace(leader_seg, clearances=check_clearance(leader_seg, obstacles, grid))
            if t_prev > route_from:
                leader_parts.append(_cut(route_L, route_from, t_prev))
            leader_parts.append(leader_seg)
            route_L, route_from = new_route, t_next
            T = T[:k_opt + 1] + _relaid(t_next, route_L.arrival_time, interval)
        P_lead = route_L.position_at(t_next)  # (after a regroup, the new route's start)
        optimisations.append(Optimisation(
            t=t_next, leader=(float(P_lead[0]), float(P_lead[1])), points=np.array(where),
            score=res.score, candidates=res.candidates, combinations=res.combinations,
            feasible=res.feasible, wall_s=res.wall_s, fronts_wall_s=fronts_wall,
            exact_fronts=sum(f.exact for f in fronts), d_min=lo, d_max=hi, relaxed=relaxed,
            regrouped=regrouped, planned_leader=(float(L[0]), float(L[1])) if regrouped else (),
            fronts=tuple(f.points for f in fronts)))
        t_prev = t_next
        k_opt += 1
    if leader_parts:
        leader_parts.append(_cut(route_L, route_from, route_L.arrival_time))
        joined = _join(leader_parts, leader_start, float(speeds[0]), "leader", float(t0))
        joined = replace(joined, goal=planned.goal, info={**planned.info, "segments": leader_parts,
                                                          "planned": planned})
        if obstacles:
            joined = replace(joined, clearances=check_clearance(joined, obstacles, grid))
        leader = joined
    T = np.asarray(T)
    routes = [_join(segs, followers[k], float(speeds[k + 1]), f"follower-{k + 1}", float(t0))
              for k, segs in enumerate(segments)]
    if reference == "centre":
        # the first vehicle is the 'leader' of the polygon's order; the centre's route is kept
        centre = leader
        leader = replace(routes[0], name="leader", info={**routes[0].info, "centre": centre})
        routes = [replace(r, name=f"follower-{k}") for k, r in enumerate(routes[1:], start=1)]

    # the score along the whole mission, not only at the optimisation times
    edges = np.concatenate([[float(t0)], T])
    ts = np.unique(np.concatenate([np.linspace(a, b, samples_per_interval + 1)
                                   for a, b in itertools.pairwise(edges)]))
    P = np.stack([r.position_at(ts) for r in [leader, *routes]], axis=1)  # (n_t, m, 2)
    gamma = np.asarray(score(P), dtype=float)
    sides = np.linalg.norm(np.roll(P, -1, axis=1) - P, axis=-1)
    if progress is not None:
        progress(len(T), len(T))
    return FormationResult(leader=leader, followers=routes, optimisations=optimisations, score=score,
                           t=ts, gamma=gamma, sides=sides, events=events,
                           wall_s=_time.perf_counter() - wall0)


def _add_flights(fronts: list, tracks, sub_times: int, flights: list) -> None:
    """Each follower's flights (:meth:`_Front.flights`: points it reaches at the interval's end,
    where the level set's points are ones it reaches only later) added to its fronts' candidates,
    in place; the fronts' own points keep their indices (and their tracks, when ``tracks``)."""
    for k, more in enumerate(flights):
        n_old = len(fronts[k].points)
        fronts[k] = _Fronts([*(f for f in fronts[k].fronts if len(f.points)), more])
        if tracks is not None:
            tracks[k] = np.concatenate([tracks[k][:n_old],
                                        np.full((len(more.points), sub_times, 2), np.nan)])


def _try_each(fronts: list, tracks, segs: dict, segment_of, L) -> None:
    """For each follower none of whose candidates the search tried has a segment it can fly:
    its candidates one by one, nearest the leader's point ``L`` first, until one has (the search
    then keeps to the candidates whose segments are known, and can use it)."""
    for k in range(len(fronts)):
        if any(seg is not None for (q, _), seg in segs.items() if q == k):
            continue
        ends = fronts[k].points if tracks is None else tracks[k][:, -1]
        near = np.hypot(ends[:, 0] - L[0], ends[:, 1] - L[1])
        for i in np.argsort(np.where(np.isfinite(near), near, np.inf), kind="stable"):
            if not np.isfinite(near[i]) or segment_of(k, ends[i])[1] is not None:
                break


def _fan(flow, grid, y, t0: float, t1: float, speed: float, rays: int) -> StartFront:
    """The characteristics from ``y`` over ``[t0, t1]`` at ``speed`` for ``rays`` initial
    headings, in steps of at most half a cell (the coast is checked on each step)."""
    h = min(grid.dx, grid.dy)
    vmax = flow.max_speed(t0, t1)
    vmax = 0.0 if vmax is None else float(vmax)
    n = max(24, int(np.ceil((speed + vmax) * (t1 - t0) / (0.5 * h))))
    start = tuple(map(float, y))
    times, xs, ps = _rays(flow, start, t0, t1 - t0, float(speed), rays, n, 1e-3 * h, grid)
    return StartFront(start=start, t0=t0, tau=t1 - t0, speed=speed, times=times, xs=xs, ps=ps)


def _free(flow, grid, y, t0: float, t1: float, speed: float, rays: int = 64) -> bool:
    """Whether a vehicle at ``y`` at ``t0`` has a flight at its speed (a ray, one of ``rays``
    initial headings) that keeps off the coast until ``t1``: a point a current faster than the
    vehicle sets on a coast is no place for it to be (from there, every way leads ashore)."""
    if grid.land is None or not t1 > t0:
        return True
    try:
        fan = _fan(flow, grid, y, t0, t1, speed, rays)
    except FlowError:  # (rays that leave the currents: not a coast that stops them)
        return True
    return not bool(fan.stopped.all())


def _least_relaxation(run, d_min: float, d_max: float):
    """The search at the least relaxation of the bounds that is feasible: ``(res, lo, hi)``, or
    None. A quarter at a time (d_min × 0.8^x, d_max × 1.25^x), then bisected to a 32nd of that
    step, so that a group that had to spread spreads no more than it must (and can close up
    again); at last without bounds."""

    def bounds(x):
        return d_min * 0.8 ** x, d_max * 1.25 ** x

    for k in range(1, 41):
        res = run(*bounds(k))
        if res.points is not None:
            a, b = k - 1.0, float(k)
            for _ in range(5):
                res_m = run(*bounds(0.5 * (a + b)))
                if res_m.points is not None:
                    b, res = 0.5 * (a + b), res_m
                else:
                    a = 0.5 * (a + b)
            return (res, *bounds(b))
    res = run(0.0, np.inf)
    return None if res.points is None else (res, 0.0, np.inf)


def _within(P: np.ndarray, lo: float, hi: float) -> bool:
    """Every pair of the vehicles at positions ``P`` (S, m, 2) within ``[lo, hi]`` at every
    time."""
    d = np.linalg.norm(P[:, :, None, :] - P[:, None, :, :], axis=-1)
    a, b = np.triu_indices(P.shape[1], k=1)
    return bool(np.all((d[:, a, b] >= lo) & (d[:, a, b] <= hi)))


def _regroup(run, lead: _Fronts, sub, L, d_min: float, d_max: float, reach: float, verified):
    """Remark 8, when the followers cannot keep the pattern with the leader where its plan has
    it: the leader's own short-term front is searched too. Every point of it is tried as the
    leader's; the one kept minimises ``γ + |z − L| / reach`` (the pattern's score plus how far
    the leader strays from its plan, against the distance it can go through the water in the
    interval), among those that ``verified(j)`` accepts (``j`` the point's index; the pattern
    checked on the leader's backtracked segment, which its track only approximates). Returns
    what ``verified`` returned for that point, or None when no point of the leader's front
    makes the bounds feasible (or none of the best ``VERIFY`` passes the check)."""
    pts = lead.points
    if len(pts) == 0:
        return None
    tr = lead.tracks(np.arange(len(pts)), sub) if sub is not None else None
    scale = max(reach, 1e-300)
    cost = np.hypot(pts[:, 0] - L[0], pts[:, 1] - L[1]) / scale
    order = np.argsort(cost)
    scores, refused = {}, set()
    for _ in range(VERIFY):
        best, best_j = np.inf, None
        for j in order:
            if cost[j] >= best:  # the score is >= 0: no later point can do better
                break
            if j in refused:
                continue
            if j not in scores:
                res = run(d_min, d_max, L=pts[j], L_track=tr[j] if tr is not None else None, tie=0.0)
                scores[j] = res.score if res.points is not None else np.inf
            if scores[j] + cost[j] < best:
                best, best_j = scores[j] + cost[j], j
        if best_j is None:
            return None
        got = verified(best_j)
        if got is not None:
            return got
        refused.add(best_j)
    return None


def _relaid(t_from: float, t_arrival: float, interval: float) -> list:
    """The optimisation times after a regroup at ``t_from``: equal intervals, none longer than
    ``interval``, up to the leader's new arrival."""
    n = max(1, int(np.ceil((t_arrival - t_from) / interval - 1e-6)))
    return list(t_from + (t_arrival - t_from) * np.arange(1, n + 1) / n)


def _cut(route: Route, ta: float, tb: float) -> Route:
    """The part of ``route`` between times ``ta`` and ``tb`` (end points interpolated)."""
    inner = (route.t > ta) & (route.t < tb)
    t = np.concatenate([[ta], route.t[inner], [tb]])
    xy = route.position_at(t)
    j = np.clip(np.searchsorted(route.t, t, side="right") - 1, 0, route.t.size - 1)
    return Route(t=t, xy=xy, heading=route.heading[j], speed=route.speed,
                 speeds=None if route.speeds is None else route.speed_at(t), start=tuple(xy[0]),
                 goal=tuple(xy[-1]), t0=ta, arrival_time=tb, name=route.name,
                 clearances=route.clearances)


def _join(segments, start, speed, name, t0) -> Route:
    """Eq. (18): a follower's route as the union of its segments (with a speed schedule when
    some segment goes slower than ``speed``)."""
    t = [segments[0].t]
    xy = [segments[0].xy]
    hd = [segments[0].heading]
    sp = [segments[0].speed_at(segments[0].t)]
    for s in segments[1:]:
        t.append(s.t[1:])
        xy.append(s.xy[1:])
        hd.append(s.heading[1:])
        sp[-1][-1] = s.speed_at(s.t[0])  # from the junction on, the next segment's speed
        sp.append(s.speed_at(s.t[1:]))
    speeds = np.concatenate(sp)
    clear = ()
    if segments[0].clearances:
        clear = tuple(min((s.clearances[j] for s in segments), key=lambda c: c.distance)
                      for j in range(len(segments[0].clearances)))
    route = Route(t=np.concatenate(t), xy=np.concatenate(xy), heading=np.concatenate(hd),
                  speed=speed, speeds=speeds if np.any(speeds != speed) else None,
                  start=tuple(map(float, start)), goal=tuple(map(float, segments[-1].xy[-1])),
                  t0=t0, arrival_time=float(segments[-1].arrival_time), name=name, clearances=clear)
    return replace(route, info={"segments": segments})

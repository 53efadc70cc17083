"""Seeded random start–goal pairs among real coasts, and what every route must satisfy.

Used by the default test suite (a few dozen pairs on a coarse grid) and by
``validation/random_routes.py`` (a thousand on the 3 km grid). For each pair the planner either
returns a route or raises one :class:`~oceanreach.PlanningError` whose message names the goal
(never another exception). Every route returned is checked:

* ``on_land``: its polyline, densified to ``spacing`` (100 m), has no point inside the coast's
  polygons (the ones it was planned on: GSHHG at full resolution in the geographic scenarios),
  and no stretch meets their interior;
* ``speed``: the speed through the water its own times imply over any stretch of a cell or more
  is at most 1.05 × the vehicle's (``oceanreach.planning.fly.TOLERANCE``);
* ``bound``: it arrives no sooner than the straight-line distance over F + max |V| (the bound
  no vehicle can beat);
* ``front``: its arrival against the solve's own at the goal.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import numpy as np
import shapely

import oceanreach as orc
from oceanreach.planning.fly import TOLERANCE, implied_speed_ratio


@dataclass
class Tally:
    """What a batch of pairs gave."""

    pairs: int = 0
    routes: int = 0
    errors: dict = field(default_factory=dict)  # exception type → count
    messages: list = field(default_factory=list)  # one per error: (type, message)
    on_land: int = 0  # routes with a point or stretch on land
    too_fast: int = 0  # routes whose times imply more than TOLERANCE × F
    below_bound: int = 0  # routes arriving before distance / (F + max |V|)
    worst_ratio: float = 0.0
    front: list = field(default_factory=list)  # (route − front) / (front − t0)
    failures: list = field(default_factory=list)  # the routes that failed a check: what, where
    wall: float = 0.0

    def add(self, other: Tally) -> None:
        self.pairs += other.pairs
        self.routes += other.routes
        for k, v in other.errors.items():
            self.errors[k] = self.errors.get(k, 0) + v
        self.messages += other.messages
        self.on_land += other.on_land
        self.too_fast += other.too_fast
        self.below_bound += other.below_bound
        self.worst_ratio = max(self.worst_ratio, other.worst_ratio)
        self.front += other.front
        self.failures += other.failures
        self.wall += other.wall


def water_points(grid, n: int, rng, margin: float = 0.0) -> np.ndarray:
    """``n`` points uniformly in the grid's water (exact coast test), ``margin`` inside its box."""
    out = []
    while len(out) < n:
        x = rng.uniform(grid.x[0] + margin, grid.x[1] - margin, 4 * n)
        y = rng.uniform(grid.y[0] + margin, grid.y[1] - margin, 4 * n)
        wet = ~grid.coast.on_land(x, y)
        out += list(zip(x[wet], y[wet], strict=True))
    return np.array(out[:n])


def goals_near(grid, start, n: int, radius: float, rng) -> np.ndarray:
    """``n`` water points within ``radius`` of ``start`` (uniform in the disc, in the box)."""
    out = []
    while len(out) < n:
        r = radius * np.sqrt(rng.uniform(0.01, 1.0, 4 * n))
        a = rng.uniform(0, 2 * np.pi, 4 * n)
        x, y = start[0] + r * np.cos(a), start[1] + r * np.sin(a)
        inside = (x > grid.x[0]) & (x < grid.x[1]) & (y > grid.y[0]) & (y < grid.y[1])
        x, y = x[inside], y[inside]
        wet = ~grid.coast.on_land(x, y)
        out += list(zip(x[wet], y[wet], strict=True))
    return np.array(out[:n])


def densified(xy: np.ndarray, spacing: float) -> np.ndarray:
    """The polyline's points with points added so that none is more than ``spacing`` apart."""
    pts = [xy[:1]]
    for a, b in itertools.pairwise(xy):
        m = max(int(np.ceil(np.hypot(*(b - a)) / spacing)), 1)
        pts.append(a + (b - a) * (np.arange(1, m + 1)[:, None] / m))
    return np.vstack(pts)


def check(route, flow, land, cell: float, spacing: float, vmax: float, tally: Tally) -> None:
    """The checks of the module's docstring on one route, counted into ``tally``."""
    tally.routes += 1
    where = {"start": [float(v) for v in route.start], "goal": [float(v) for v in route.goal]}
    if land is not None:
        pts = densified(route.xy, spacing)
        line = shapely.LineString(route.xy)
        wet = shapely.contains_xy(land, pts[:, 0], pts[:, 1])
        if wet.any() or shapely.relate_pattern(line, land, "T********"):
            tally.on_land += 1
            first = pts[np.flatnonzero(wet)[0]] if wet.any() else None
            tally.failures.append({"check": "on land", **where,
                                   "at": None if first is None else [float(v) for v in first]})
    ratio = implied_speed_ratio(route.t, route.xy, flow, route.speed_at, cell)
    tally.worst_ratio = max(tally.worst_ratio, ratio)
    if ratio > TOLERANCE:
        tally.too_fast += 1
        tally.failures.append({"check": "too fast", **where, "ratio": float(ratio)})
    straight = float(np.hypot(*(np.asarray(route.goal) - np.asarray(route.start))))
    bound = straight / (route.speed + vmax)
    if route.arrival_time - route.t0 < bound * (1 - 1e-12):
        tally.below_bound += 1
        tally.failures.append({"check": "below the bound", **where, "duration": float(route.duration),
                               "bound": float(bound)})
    front = route.info["front_arrival"]
    tally.front.append((route.arrival_time - front) / (front - route.t0))


def run_pairs(flow, grid, starts, goals_of, speed: float, *, t0: float = 0.0, t_max=None,
              settings=None, spacing: float, vmax: float) -> Tally:
    """Plan from each start to its goals (``goals_of[k]``: one forward solve per start, as
    ``orc.plan_many`` does, each goal's route backtracked on its own so that an error is that
    goal's) and check every route. Any exception other than a PlanningError propagates (it is
    a bug). A goal the front did not reach counts as ``enclosed`` when the grid's water there
    is not joined to the start's, else as ``unreached``."""
    from oceanreach.passages import components_at, water_components
    from oceanreach.planning.backtrack import backtrack

    land = grid.geometry
    if land is not None:
        land = shapely.make_valid(land)
        shapely.prepare(land)
    labels = water_components(grid)
    cell = min(grid.dx, grid.dy)
    tally = Tally()

    def error(name, message, n=1):
        tally.errors[name] = tally.errors.get(name, 0) + n
        tally.messages.append((name, message))

    for start, goals in zip(starts, goals_of, strict=True):
        tally.pairs += len(goals)
        t = time.perf_counter()
        goals = [tuple(g) for g in goals]
        try:
            result = orc.reach(flow, grid, start=tuple(start), goals=goals, speed=speed, t0=t0,
                               t_max=t_max, settings=settings)
        except orc.UnreachableGoal as exc:
            result = exc.result
            if result is None:
                error(type(exc).__name__, str(exc), len(goals))
                tally.wall += time.perf_counter() - t
                continue
        except orc.PlanningError as exc:
            error(type(exc).__name__, str(exc), len(goals))
            tally.wall += time.perf_counter() - t
            continue
        home = components_at(grid, labels, start)
        for goal, t_arr in zip(result.goals, result.goal_times, strict=True):
            if not np.isfinite(t_arr):
                key = "enclosed" if not (components_at(grid, labels, goal) & home) else "unreached"
                tally.errors[key] = tally.errors.get(key, 0) + 1
                continue
            try:
                route = backtrack(result, goal, t_arr)
            except orc.PlanningError as exc:
                error(type(exc).__name__, str(exc))
                continue
            check(route, flow, land, cell, spacing, vmax, tally)
        tally.wall += time.perf_counter() - t
    return tally

"""``plan`` and ``plan_many``: forward front, then backtracking (Section 2.2)."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from oceanreach.errors import InvalidInput, ObstacleViolation, UnreachableGoal, shown
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.inputs import MAX_SPEED, MAX_TIME, check_speed_and_times
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.settings import Settings
from oceanreach.levelset.solver import _check_obstacles, check_flow_and_grid, reach, resolve_settings
from oceanreach.planning.backtrack import backtrack
from oceanreach.planning.route import Route
from oceanreach.planning.simulate import miss_distance

__all__ = ["MAX_SPEED", "MAX_TIME", "plan", "plan_many"]

#: A goal within this fraction of the domain's larger side from the start is the start.
SAME_POINT = 1e-9


def plan(
    flow: Flow,
    grid: Grid,
    *,
    start: tuple[float, float],
    goal: tuple[float, float],
    speed: float,
    t0: float = 0.0,
    t_max: float | None = None,
    settings: Settings | str | None = None,
    obstacles: Sequence = (),
    name: str = "vehicle",
    simulate: bool = True,
) -> Route:
    """The time-optimal route from ``start`` (released at ``t0``) to ``goal``.

    Parameters
    ----------
    flow, grid
        Current and planning grid.
    start, goal : (x, y)
        Anywhere in the water (not only on grid nodes). A goal within 1e-9 of the domain's
        larger side from the start is the start: the route is then of zero length, one point
        (the start) at ``t0``, heading 0 (none is flown), arriving at ``t0`` (whatever the
        current: the vehicle is there at release), and no solve is run.
    speed : float
        Vehicle speed through the water, > 0 and at most :data:`MAX_SPEED` (1e6, in the
        grid's length unit per time unit), such that a cell is crossed in at least a million
        round-off units of ``t0``.
    t0 : float
        Release time, ``|t0| <= 1e12`` (:data:`MAX_TIME`).
    t_max : float, optional
        Latest arrival considered (see :func:`oceanreach.levelset.reach`), later than ``t0``
        and ``|t_max| <= 1e12``.
    settings : Settings or preset name
        ``"default"`` (second order; meets 0.1 % on the benchmark at 201×101), ``"fast"``,
        ``"accurate"``, or a :class:`Settings`.
    obstacles : sequence of Obstacle
        Forbidden regions, possibly moving (:mod:`oceanreach.obstacles`). The route avoids
        them; its clearance from each (at the same time) is in ``route.clearances``.
    simulate : bool
        Re-simulate the heading schedule open-loop and store the miss distance.

    Raises
    ------
    PlanningError
        Bad input (named), :class:`UnreachableGoal`, or :class:`ObstacleViolation` when a
        route enters an obstacle (a failure of the solve, never silently returned).
    """
    check_flow_and_grid(flow, grid)
    goal = grid.check_point("goal", goal)
    return plan_many(flow, grid, start=start, goals=[goal], speed=speed, t0=t0, t_max=t_max,
                     settings=settings, obstacles=obstacles, names=[name], simulate=simulate)[0]


def plan_many(
    flow: Flow,
    grid: Grid,
    *,
    start: tuple[float, float],
    goals: Sequence[tuple[float, float]],
    speed: float,
    t0: float = 0.0,
    t_max: float | None = None,
    settings: Settings | str | None = None,
    obstacles: Sequence = (),
    names: Sequence[str] | None = None,
    simulate: bool = True,
    unreachable: str = "raise",
    progress=None,
) -> list[Route]:
    """Routes from one start and release time to several goals, sharing one forward solve.

    Each route's ``info["reach"]`` holds the shared :class:`ReachResult`; with obstacles,
    ``route.clearances`` the smallest clearance from each. ``unreachable="skip"`` puts None in
    the place of a goal the front does not reach by ``t_max`` instead of raising
    :class:`UnreachableGoal` (the other routes are still returned). ``progress(t, steps)`` is
    called as the front advances. A goal at the start is a route of zero length (see
    :func:`plan`); when every goal is, no solve is run and ``info`` holds no ``"reach"``.
    """
    if unreachable not in ("raise", "skip"):
        raise InvalidInput(f"unreachable = {unreachable!r}: choose 'raise' or 'skip'")
    check_flow_and_grid(flow, grid)
    F, t0 = check_speed_and_times(grid, speed, t0, t_max)
    start = grid.check_point("start", start)
    goals = [grid.check_point(f"goals[{k}]", g) for k, g in enumerate(goals)]
    if not goals:
        raise InvalidInput("goals = []: need at least one goal (x, y)")
    names = _names(names, len(goals))
    here = [_same_point(grid, start, g) for g in goals]
    away = [k for k, h in enumerate(here) if not h]
    result = None
    if away:
        result = _solve(flow, grid, start, goals, away, F, t0, t_max, settings, obstacles,
                        progress, unreachable)
        obstacles = result.obstacles
    else:  # no solve: what it would have checked
        resolve_settings(settings)
        flow.check_span(t0, t0)
        obstacles = _check_obstacles(obstacles, start, goals, t0, t0)
    solved = iter(zip(result.goals, result.goal_times, strict=True)) if result else iter(())
    routes = []
    for name, goal, h in zip(names, goals, here, strict=True):
        if h:
            route = _zero_route(start, goal, F, t0, name, simulate, result)
        else:
            goal, t_arr = next(solved)
            if not np.isfinite(t_arr):
                routes.append(None)
                continue
            route = backtrack(result, goal, t_arr, name=name)
            route = replace(route, miss_distance=miss_distance(route, flow) if simulate else float("nan"),
                            info={**route.info, "reach": result})
        routes.append(replace(route, clearances=check_clearance(route, obstacles, grid)))
    return routes


def _solve(flow, grid, start, goals, away, F, t0, t_max, settings, obstacles, progress,
           unreachable) -> ReachResult:
    # the shared forward solve to the goals[k] for k in away; with unreachable="skip", as far
    # as it went
    try:
        return reach(flow, grid, start=start, speed=F, t0=t0, goals=[goals[k] for k in away],
                     t_max=t_max, settings=settings, obstacles=obstacles, progress=progress)
    except UnreachableGoal as exc:
        if unreachable == "raise" or exc.result is None:
            if len(away) == len(goals):
                raise
            raise _renumbered(exc, away) from None
        return exc.result


def _renumbered(exc: UnreachableGoal, away: list[int]) -> UnreachableGoal:
    # the solve's error with its goals numbered as the caller's (goals at the start left out)
    message = re.sub(r"goals\[(\d+)\]", lambda m: f"goals[{away[int(m.group(1))]}]", str(exc))
    return UnreachableGoal(message, result=exc.result, goals=[away[k] for k in exc.goals],
                           enclosed=[away[k] for k in exc.enclosed], passage=exc.passage,
                           stopped=exc.stopped)


def _names(names, n: int) -> list[str]:
    if names is None:
        return [f"vehicle-{k + 1}" for k in range(n)] if n > 1 else ["vehicle"]
    names = list(names)
    if len(names) != n:
        raise InvalidInput(f"names = {shown(names)}: {len(names)} names for {n} goals; give one "
                           "name a goal")
    return names


def _same_point(grid: Grid, start, goal) -> bool:
    side = max(grid.x[1] - grid.x[0], grid.y[1] - grid.y[0])
    return bool(np.hypot(goal[0] - start[0], goal[1] - start[1]) <= SAME_POINT * side)


def _zero_route(start, goal, F: float, t0: float, name: str, simulate: bool, result) -> Route:
    """The route of a goal at the start: one point, the start at ``t0``, arriving then."""
    miss = float(np.hypot(goal[0] - start[0], goal[1] - start[1])) if simulate else float("nan")
    return Route(t=np.array([t0]), xy=np.array([start], dtype=float), heading=np.zeros(1), speed=F,
                 start=start, goal=goal, t0=t0, arrival_time=t0, miss_distance=miss, name=name,
                 info={} if result is None else {"reach": result})


#: a route may graze an obstacle by this fraction of a cell (backtracking's own error) before
#: it counts as entering it
CLEARANCE_TOLERANCE = 0.1


def check_clearance(route: Route, obstacles, grid: Grid) -> tuple:
    """The route's smallest clearance from each obstacle at the same time, sampled every
    tenth of a cell along the route (and the obstacle's own motion), refined to the minimum.

    Raises :class:`ObstacleViolation` when the route enters an obstacle by more than
    ``CLEARANCE_TOLERANCE`` cells.
    """
    h = min(grid.dx, grid.dy)
    out = tuple(ob.clearance_along(route.t, route.xy, spacing=0.1 * h) for ob in obstacles)
    bad = [c for c in out if c.distance < -CLEARANCE_TOLERANCE * h]
    if bad:
        c = min(bad, key=lambda c: c.distance)
        raise ObstacleViolation(
            f"route {route.name!r} enters obstacle {c.obstacle!r} by {-c.distance:.3g} at "
            f"t = {c.t:g}, (x, y) = ({c.x:g}, {c.y:g}); the grid may be too coarse for the "
            "obstacle (refine it, or raise Settings.obstacle_margin)", route=route)
    return out

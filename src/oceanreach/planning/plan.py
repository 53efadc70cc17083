"""``plan`` and ``plan_many``: forward front, then backtracking (Section 2.2)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

import numpy as np

from oceanreach.errors import InvalidInput, ObstacleViolation, UnreachableGoal
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.settings import Settings
from oceanreach.levelset.solver import check_flow_and_grid, reach
from oceanreach.planning.backtrack import backtrack
from oceanreach.planning.route import Route
from oceanreach.planning.simulate import miss_distance

__all__ = ["plan", "plan_many"]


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
        Anywhere in the water (not only on grid nodes).
    speed : float
        Vehicle speed through the water, > 0.
    t_max : float, optional
        Latest arrival considered (see :func:`oceanreach.levelset.reach`).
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
    called as the front advances.
    """
    if unreachable not in ("raise", "skip"):
        raise InvalidInput(f"unreachable = {unreachable!r}: choose 'raise' or 'skip'")
    goals = list(goals)  # (flow, grid and settings are checked by reach)
    if names is None:
        names = [f"vehicle-{k + 1}" for k in range(len(goals))] if len(goals) > 1 else ["vehicle"]
    try:
        result: ReachResult = reach(flow, grid, start=start, speed=speed, t0=t0, goals=goals,
                                    t_max=t_max, settings=settings, obstacles=obstacles,
                                    progress=progress)
    except UnreachableGoal as exc:
        if unreachable == "raise" or exc.result is None:
            raise
        result = exc.result
    routes = []
    for name, goal, t_arr in zip(names, result.goals, result.goal_times, strict=True):
        if not np.isfinite(t_arr):
            routes.append(None)
            continue
        route = backtrack(result, goal, t_arr, name=name)
        miss = miss_distance(route, flow) if simulate else float("nan")
        clearances = check_clearance(route, result.obstacles, grid)
        routes.append(replace(route, miss_distance=miss, clearances=clearances,
                              info={**route.info, "reach": result}))
    return routes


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

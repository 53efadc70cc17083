"""``plan`` and ``plan_many``: forward front, then backtracking (Section 2.2)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import replace

from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.settings import Settings
from oceanreach.levelset.solver import reach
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
    simulate : bool
        Re-simulate the heading schedule open-loop and store the miss distance.

    Raises
    ------
    PlanningError
        Bad input (named), or :class:`UnreachableGoal`.
    """
    goal = grid.check_point("goal", goal)
    return plan_many(flow, grid, start=start, goals=[goal], speed=speed, t0=t0, t_max=t_max,
                     settings=settings, names=[name], simulate=simulate)[0]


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
    names: Sequence[str] | None = None,
    simulate: bool = True,
) -> list[Route]:
    """Routes from one start and release time to several goals, sharing one forward solve.

    Each route's ``info["reach"]`` holds the shared :class:`ReachResult`.
    """
    if isinstance(settings, str):
        settings = Settings.preset(settings)
    goals = list(goals)
    if names is None:
        names = [f"vehicle-{k + 1}" for k in range(len(goals))] if len(goals) > 1 else ["vehicle"]
    result: ReachResult = reach(flow, grid, start=start, speed=speed, t0=t0, goals=goals,
                                t_max=t_max, settings=settings)
    routes = []
    for name, goal, t_arr in zip(names, result.goals, result.goal_times, strict=True):
        route = backtrack(result, goal, t_arr, name=name)
        miss = miss_distance(route, flow) if simulate else float("nan")
        routes.append(replace(route, miss_distance=miss, info={"reach": result}))
    return routes

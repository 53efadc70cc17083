"""The forward reachability solve: fractional steps (Eq. A.1–A.3) on a narrow band.

``reach`` evolves ``φ_t + F|∇φ| + V·∇φ = 0`` (Eq. 3) from a point start, records for every cell
the first time the front reaches it, and stops when every goal is reached (or at ``t_max``).
"""

from __future__ import annotations

import time as _time
from collections.abc import Callable, Sequence

import numba as nb
import numpy as np

from oceanreach.errors import FlowError, InvalidInput, UnreachableGoal
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset import band as _band
from oceanreach.levelset import kernels as K
from oceanreach.levelset.history import History
from oceanreach.levelset.inputs import check_speed_and_times
from oceanreach.levelset.obstacles import ObstacleCells, carve
from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.sampling import FlowSampler
from oceanreach.levelset.settings import PRESETS, Settings
from oceanreach.levelset.start import initial_phi, signed_distance, start_front
from oceanreach.levelset.step import NORMAL_KIND, advance, first_half_step
from oceanreach.levelset.walls import blocked_sums, padded_fractions, reach_codes, wall_cells

__all__ = ["check_flow_and_grid", "reach", "resolve_settings"]

#: Bands of fewer cells are updated on one thread: below it the work of a kernel call (some
#: microseconds) does not pay for waking the other threads, and a thread that has to wait for
#: a busy core stalls every call. Measured on two cores: the double gyre at 201×101 (a band of
#: 3 600 cells) takes 60 ms on two threads and 70 ms on one, at 101×51 (1 700 cells) 24 and
#: 26 ms; but the formation's short solves (bands of a few thousand cells between other work)
#: took 15 % longer with 1 000 than with 5 000 here, and as long with 3 000. With the other
#: core busy, two threads took 2.4–2.7 times as long as one.
PARALLEL_BAND = 3_000


def check_flow_and_grid(flow, grid) -> None:
    """Raise :class:`InvalidInput` naming ``flow`` or ``grid`` when it is not of its kind."""
    if not isinstance(flow, Flow):
        hint = (" (for a callable fn(x, y, t) -> (u, v), pass oceanreach.flows.FunctionFlow(fn))"
                if callable(flow) else "")
        raise InvalidInput(f"flow = {flow!r}: need an oceanreach flow (oceanreach.flows: Uniform, "
                           f"FunctionFlow, KinematicDoubleGyre, GriddedFlow, ...){hint}")
    if not isinstance(grid, Grid):
        raise InvalidInput(f"grid = {grid!r}: need an oceanreach.Grid(x=(x0, x1), y=(y0, y1), "
                           "shape=(nx, ny))")


def resolve_settings(settings) -> Settings:
    """The settings given, a preset by name, or (None) the default ones; anything else is named."""
    if settings is None:
        return Settings()
    if isinstance(settings, str):
        return Settings.preset(settings)
    if not isinstance(settings, Settings):
        raise InvalidInput(f"settings = {settings!r}: need an oceanreach.Settings (e.g. "
                           "Settings(cfl=0.5), Settings.preset('fast').replace(...)) or a preset "
                           f"name, one of {sorted(PRESETS)}")
    return settings


def _obstacle_list(obstacles) -> list:
    if obstacles is None:
        return []
    try:
        return list(obstacles)
    except TypeError:
        raise InvalidInput(f"obstacles = {obstacles!r}: need a list of Obstacle") from None


def _start_radius(grid: Grid, settings: Settings) -> float:
    """Size of the start front: ``start_radius`` cells, and at least ``start_fraction`` of the
    domain's smaller side, so that it does not shrink with the grid."""
    h = max(grid.dx, grid.dy)
    side = min(grid.x[1] - grid.x[0], grid.y[1] - grid.y[0])
    return max(settings.start_radius * h, settings.start_fraction * side)


def reach(
    flow: Flow,
    grid: Grid,
    *,
    start: tuple[float, float],
    speed: float,
    t0: float = 0.0,
    goals: Sequence[tuple[float, float]] = (),
    t_max: float | None = None,
    settings: Settings | None = None,
    obstacles: Sequence = (),
    progress: Callable[[float, int], None] | None = None,
) -> ReachResult:
    """Evolve the reachability front from ``start`` released at ``t0``.

    Parameters
    ----------
    flow, grid
        The current and the planning grid.
    start : (x, y)
        Start point (anywhere in the water).
    speed : float
        Vehicle speed through the water, F > 0.
    goals : sequence of (x, y)
        The solve stops once the front has reached all of them (and the cells around them).
    t_max : float, optional
        Latest time; default ``t0 + 20 · diagonal / F``. A goal not reached by then raises
        :class:`UnreachableGoal`. Without goals the front is evolved to ``t_max``.
    settings : Settings
        Schemes and numerical parameters; default ``Settings()``.
    obstacles : sequence of Obstacle
        Forbidden regions, possibly moving (:mod:`oceanreach.obstacles`): inside them the front
        has no normal speed and moves with the obstacle (Eq. 9–11), so it never enters them.
    progress : callable(t, steps), optional
        Called after each step.
    """
    check_flow_and_grid(flow, grid)
    settings = resolve_settings(settings)
    F, t0 = check_speed_and_times(grid, speed, t0, t_max)
    start = grid.check_point("start", start)
    goals = [grid.check_point(f"goals[{k}]", g) for k, g in enumerate(goals)]
    if not goals and t_max is None:
        raise InvalidInput("reach() without goals needs t_max (the time to evolve the front to)")
    diag = float(np.hypot(grid.x[1] - grid.x[0], grid.y[1] - grid.y[0]))
    given = t_max is not None
    if t_max is None:
        t_max = t0 + 20.0 * diag / F
        span_end = flow.time_span()[1]
        for ob in _obstacle_list(obstacles):
            if hasattr(ob, "time_span"):
                span_end = min(span_end, ob.time_span()[1])
        if np.isfinite(span_end):
            if not span_end > t0:
                raise FlowError(f"t0 = {t0:g}: the release is at or after the end of the flow's "
                                f"data (t = {span_end:g}); release earlier, or give currents that "
                                "last longer")
            t_max = min(t_max, span_end)
    t_max = float(t_max)  # (a given one checked with the speed, a default one later than t0)
    flow.check_span(t0, t_max)
    obstacles = _check_obstacles(obstacles, start, goals, t0, t_max)

    wall0 = _time.perf_counter()
    g = K.GHOST
    ny, nx = grid.ny, grid.nx
    dx, dy = grid.dx, grid.dy
    h = min(dx, dy)
    width = settings.band_width * max(dx, dy)

    # ---- initial condition: signed distance to the exact small-time front, clamped to the band
    margin = settings.obstacle_margin * max(dx, dy)
    disc = start_front(flow, grid, start, F, t0, _start_radius(grid, settings),
                       obstacles=obstacles, clearance=margin + max(dx, dy))
    water = np.zeros((ny + 2 * g, nx + 2 * g), dtype=bool)
    water[g:-g, g:-g] = grid.water
    coast = grid.coast
    codes = reach_codes(coast)
    blocked = blocked_sums(coast)
    frac = padded_fractions(coast)
    phi0 = initial_phi(disc, grid, width)
    buffers = np.full((4, ny + 2 * g, nx + 2 * g), K.LAND_VALUE)
    buffers[0, g:-g, g:-g] = np.where(grid.water, phi0, K.LAND_VALUE)
    sj, si = grid.cell_of(*start)
    _band.hide_unseen(buffers[0], codes, blocked, sj + g, si + g, width, dx, dy)
    buffers[1:] = buffers[0]
    phi0 = buffers[0, g:-g, g:-g]
    inband = water & (np.abs(buffers[0]) < width)
    spans = _band.spans_from_mask(inband)
    edges = _band.edge_cells(spans, inband, codes)
    dist = np.full(water.shape, np.inf)
    hidden = np.zeros(water.shape, dtype=bool)

    arrival = np.full((ny, nx), np.nan)
    inside = (phi0 <= 0.0) & grid.water
    X, Y = np.meshgrid(grid.xc, grid.yc)
    arrival[inside] = disc.arrival(X[inside], Y[inside])

    radius = max(settings.normal.stencil, settings.advection.stencil)
    goal_weights = np.array([_usable_corners(grid, gpt) for gpt in goals], dtype=np.bool_).reshape(-1, 4)
    goal_time = [np.nan] * len(goals)
    goal_phi = []
    for k, (gx, gy) in enumerate(goals):
        if signed_distance(disc.polygon, np.array([[gx, gy]]))[0] <= 0.0 and \
                bool(coast.clear(np.array(start), np.array([gx, gy]))[0]):
            goal_time[k] = float(disc.arrival(np.array([gx]), np.array([gy]))[0])
        goal_phi.append(K.bilinear_padded(buffers[0], gx, gy, grid.x[0], grid.y[0], dx, dy, nx, ny,
                                          goal_weights[k]))
    goal_blocks = [_goal_block(grid, gpt) for gpt in goals]
    # goals in water the grid does not join to the start's are never reached: not waited for
    enclosed_goals = _enclosed(grid, start, goals)

    sampler = FlowSampler(flow, grid, tolerance=settings.flow_tolerance)
    sampler.cover(spans)
    uf = np.zeros(sampler.stack_u[0].shape)
    vf = np.zeros(sampler.stack_v[0].shape)
    kind = NORMAL_KIND[settings.normal.name]
    stage_a = np.array([a for a, _ in settings.integrator.stages])
    stage_b = np.array([b for _, b in settings.integrator.stages])
    geom = np.array([grid.x[0], grid.y[0], dx, dy, nx, ny], dtype=float)
    goal_xy = np.array(goals, dtype=float).reshape(-1, 2)
    goal_phi = np.array(goal_phi, dtype=float)
    goal_time = np.array(goal_time, dtype=float)
    trigger = settings.rebuild_distance * max(dx, dy)
    packed = ObstacleCells(obstacles, grid, margin)
    swept_mask = np.zeros(water.shape, dtype=bool)

    speeds = [0.0]  # the largest current bound of any step (for the backtracking's step)

    def time_step(t):
        # the CFL step with F + |V| (Eq. A.2's advection), √2 F (a full step of normal
        # motion across a diagonal) and the obstacles' speeds, never past t_max
        vmax = sampler.speed_bound(t, t + h / F)
        speeds[0] = max(speeds[0], vmax)
        # inside obstacles the front moves at their own speed only (Eq. 11)
        vobs = packed.max_speed(t, t + h / F) if packed else 0.0
        dt = settings.cfl * h / max(F + vmax, np.sqrt(2.0) * F, vobs)
        if settings.max_step is not None:
            dt = min(dt, settings.max_step)
        return min(dt, t_max - t)

    t = t0 + disc.tau
    level = buffers[0].copy()  # the level set at the time levels, for the records
    # among moving obstacles the routes need φ(x, t) itself (see levelset.history)
    keep = settings.keep_levels
    if keep is None:
        keep = any(not getattr(o, "steady", False) for o in obstacles)
    history = History((ny, nx)) if keep else None
    if history is not None:
        history.record(t, level, spans, full=True)
    dt = time_step(t)
    threads = nb.get_num_threads()

    def band_size(spans) -> int:
        # the band's cells; the kernels then run on as many threads as it pays for
        n = int(np.sum(spans[:, 2] - spans[:, 1]))
        nb.set_num_threads(threads if n >= PARALLEL_BAND else 1)
        return n

    try:
        band_cells = band_size(spans)
        wall, wall_codes = wall_cells(spans, codes, radius)
        frozen, frozen_info = packed.at(t, inband)
        cur = first_half_step(buffers, 0, spans, dt, F, dx, dy, kind, stage_a, stage_b, frozen,
                              frozen_info, wall, wall_codes, frac, uf, vf)
        steps = 0
        rebuilds = 0
        cell_steps = 0
        extra_steps = 0
        stop_reason = "t_max"
        while True:
            if goals and all(np.isfinite(v) or e for v, e in zip(goal_time, enclosed_goals,
                                                                 strict=True)):
                if extra_steps >= 40 or all((np.isfinite(arrival[b]) | ~grid.water[b]).all()
                                            for b, e in zip(goal_blocks, enclosed_goals, strict=True)
                                            if not e):
                    stop_reason = "goals reached"
                    break
                extra_steps += 1
            if t >= t_max - 1e-12 * max(1.0, abs(t_max)):
                break
            if band_cells == 0:
                stop_reason = "front stopped"
                break
            dt_next = time_step(t + dt)
            slots, weights = sampler.at(t + 0.5 * dt)
            # inside the obstacles: the band at mid-step (advection), every water cell at the
            # step's end (off the band too: there the frozen stage raises φ, which carves the
            # obstacle out of a region reached long ago)
            (carried, carried_vel), (frozen, frozen_info) = packed.step(t + 0.5 * dt, t + dt, inband)
            cur, edge_min = advance(buffers, cur, level, spans, edges, uf, vf, sampler.stack_u,
                                    sampler.stack_v, slots, weights, arrival, goal_xy, goal_phi,
                                    goal_time, geom, t, dt, dt_next, F, kind, stage_a, stage_b,
                                    carried, carried_vel, frozen, frozen_info, wall, wall_codes,
                                    frac, goal_weights)
            cell_steps += band_cells
            t += dt
            dt = dt_next
            steps += 1
            carved = 0
            if packed:
                carved = carve(buffers, level, frozen, frozen_info, inband, water, swept_mask)
            swept = carved == 2
            if history is not None:
                history.record(t, level, spans, full=carved > 0)
            if progress is not None:
                progress(t, steps)
            # rebuild the band before the front comes within a stencil of its edge (or when an
            # obstacle has cut a new piece of front off the band)
            if edge_min < trigger or swept:
                if swept:  # the band and the newly cut cells
                    old = _band.spans_from_mask((inband | swept_mask) & water)
                    swept_mask[:] = False
                else:
                    old = spans
                spans, inband = _band.reinitialise(buffers, cur, water, old, dist, dx, dy, width,
                                                   codes, blocked, hidden)
                edges = _band.edge_cells(spans, inband, codes)
                band_cells = band_size(spans)
                wall, wall_codes = wall_cells(spans, codes, radius)
                sampler.cover(spans)
                rebuilds += 1

    finally:
        nb.set_num_threads(threads)

    wall = _time.perf_counter() - wall0
    result = ReachResult(
        grid=grid, flow=flow, start=start, speed=F, t0=t0, t_end=t, arrival=arrival,
        goals=list(goals), goal_times=[float(v) for v in goal_time], disc=disc,
        settings=settings, obstacles=tuple(obstacles), history=history,
        stats={
            "steps": steps, "rebuilds": rebuilds, "active_cell_steps": cell_steps,
            "flow_samples": sampler.samples, "flow_resamples": sampler.resampled,
            "flow_samples_shared": sampler.shared, "wall_s": wall,
            "stop": stop_reason,
            "dt_last": float(dt),
            "speed_bound": float(speeds[0]),
        },
    )
    missing = [k for k, v in enumerate(goal_time) if not np.isfinite(v)]
    if missing:
        enclosed = [k for k in missing if enclosed_goals[k]]
        if enclosed:
            passage = _closed_passage(grid, start, goals[enclosed[0]])
            pts = ", ".join(f"goals[{k}] = ({goals[k][0]:g}, {goals[k][1]:g})" for k in enclosed)
            note = "" if passage is None else (
                f" (the coast's polygons join it through a passage at ({passage.x:g}, {passage.y:g}) "
                f"{passage.describe()}, narrower than the grid resolves: use cells of at most "
                f"{passage.resolve_with:g})")
            raise UnreachableGoal(f"{pts}: enclosed: the water there is not joined to the start's "
                                  f"on this grid, and no t_max can reach it{note}",
                                  result=result, goals=missing, enclosed=enclosed, passage=passage)
        pts = ", ".join(f"goals[{k}] = ({goals[k][0]:g}, {goals[k][1]:g})" for k in missing)
        if stop_reason == "front stopped":
            raise UnreachableGoal(
                f"{pts}: enclosed: the front filled all the water it can reach (closed off by land, "
                "obstacles or the current) and stopped, so no t_max can reach it",
                result=result, goals=missing, stopped=True)
        limit = f"t_max = {t_max:g}" if given else (
            f"t_max = {t_max:g} (the default: the end of the flow's data, or 20 times the domain's "
            "diagonal at the vehicle's speed)")
        raise UnreachableGoal(f"{pts}: not reached by {limit}; a later t_max or a faster vehicle "
                              "may reach it", result=result, goals=missing)
    return result


def _enclosed(grid: Grid, start, goals) -> list[bool]:
    """For each goal, whether the water it lies in is not joined to the start's on the grid
    (cell centres linked through open faces): the front can never reach it."""
    if not goals or not grid.has_land:
        return [False] * len(goals)
    from oceanreach.passages import components_at, water_components

    labels = water_components(grid)
    home = components_at(grid, labels, start)
    return [not (components_at(grid, labels, g) & home) for g in goals]


def _closed_passage(grid: Grid, start, goal):
    # the passage the grid closes between the start's water and the goal's (what would open
    # it), or None when the coast's polygons do not join them either
    from oceanreach.passages import closed_passages, components_at, water_components

    labels = water_components(grid)
    home, there = components_at(grid, labels, start), components_at(grid, labels, goal)
    found = [p for p in closed_passages(grid, among=sorted(home)) if set(p.sides) & there]
    return found[0] if found else None


def _check_obstacles(obstacles, start, goals, t0: float, t_max: float) -> list:
    """The obstacles as a list, after checking that each has the interface the solve uses,
    is defined over the planning window, does not cover the start at the release time, and,
    when it never moves, does not cover a goal."""
    obstacles = _obstacle_list(obstacles)
    need = ("kernel", "position", "velocity", "max_speed", "signed_distance", "shape")
    for k, ob in enumerate(obstacles):
        missing = [a for a in need if not hasattr(ob, a)]
        if missing:
            raise InvalidInput(f"obstacles[{k}] = {ob!r}: not an obstacle (see oceanreach.obstacles."
                               f"Obstacle); it lacks {', '.join(missing)}")
        name = getattr(ob, "name", f"obstacles[{k}]")
        if hasattr(ob, "check_span"):
            ob.check_span(t0, t_max)
        d = float(np.asarray(ob.signed_distance(start[0], start[1], t0)))
        if d <= 0.0:
            raise InvalidInput(
                f"start = ({start[0]:g}, {start[1]:g}) lies inside obstacle {name!r} at the "
                f"release time t0 = {t0:g} (by {-d:.3g}); start outside every obstacle")
        if getattr(ob, "steady", False):
            for j, gpt in enumerate(goals):
                if float(np.asarray(ob.signed_distance(gpt[0], gpt[1], t0))) <= 0.0:
                    raise InvalidInput(
                        f"goals[{j}] = ({gpt[0]:g}, {gpt[1]:g}) lies inside the fixed obstacle "
                        f"{name!r}: it can never be reached; move the goal out of it")
    return obstacles


def _usable_corners(grid: Grid, point) -> list[bool]:
    """Which of the four cell centres around a point (the bilinear block, corners 00, 10, 01,
    11) the straight segment from the point reaches without crossing the coast."""
    fx = min(max((point[0] - grid.x[0]) / grid.dx - 0.5, 0.0), grid.nx - 1.0)
    fy = min(max((point[1] - grid.y[0]) / grid.dy - 0.5, 0.0), grid.ny - 1.0)
    i = min(int(fx), grid.nx - 2)
    j = min(int(fy), grid.ny - 2)
    corners = np.array([[grid.xc[i + a], grid.yc[j + b]] for b in (0, 1) for a in (0, 1)])
    return list(grid.coast.clear(np.tile(np.asarray(point, dtype=float), (4, 1)), corners))


def _goal_block(grid: Grid, goal) -> tuple[slice, slice]:
    """The 4 × 4 cells around a goal whose arrival times its heading is computed from."""
    fx = (goal[0] - grid.x[0]) / grid.dx - 0.5
    fy = (goal[1] - grid.y[0]) / grid.dy - 0.5
    i = int(np.floor(fx))
    j = int(np.floor(fy))
    return (slice(max(j - 1, 0), min(j + 3, grid.ny)), slice(max(i - 1, 0), min(i + 3, grid.nx)))

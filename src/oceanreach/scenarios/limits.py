"""The work a scenario implies, estimated before it starts, against limits a user can raise.

- cells of the planning grid: ``planning.max_cells`` (checked by the schema);
- memory: ``planning.max_memory`` in GB (``--max-memory``), by default 80 % of the machine's:
  the grid's cells at :data:`~oceanreach.scenarios.schema.BYTES_PER_CELL`, and an ocean-model
  run's snapshots;
- time steps: an ocean-model run's (``flow.max_steps``), and a solve's (``planning.max_steps``):
  the steps a vehicle takes to cross from its start to its goal, ``distance / (cfl · cell) ·
  (F + |V|max) / F``, a lower bound of the work (a route longer than the straight line takes
  more).
"""

from __future__ import annotations

import math
import os

import numpy as np

from oceanreach.scenarios import schema as S

__all__ = ["check_memory", "check_steps", "memory_limit"]


def memory_limit(spec: S.Spec) -> float:
    """Bytes a run may use: ``planning.max_memory`` GB, else 80 % of the machine's memory."""
    if spec.planning.max_memory is not None:
        return spec.planning.max_memory * 1e9
    try:
        return 0.8 * os.sysconf("SC_PAGE_SIZE") * os.sysconf("SC_PHYS_PAGES")
    except (ValueError, OSError, AttributeError):
        return 8e9


def check_memory(spec: S.Spec, cells: int, what: str) -> None:
    """Refuse a grid of ``cells`` whose solve would take more memory than allowed: the cells at
    :data:`~oceanreach.scenarios.schema.BYTES_PER_CELL`, and the level sets a solve among moving
    obstacles keeps (up to :data:`~oceanreach.levelset.history.BUDGET`)."""
    from oceanreach.levelset.history import BUDGET

    moving = any(o.motion.kind != "fixed" for o in spec.obstacles)
    kept = BUDGET if moving else 0.0
    need = cells * S.BYTES_PER_CELL + kept
    allowed = memory_limit(spec)
    if need > allowed:
        more = f" and {kept / 1e9:.3g} GB of kept level sets (moving obstacles)" if kept else ""
        raise S.ScenarioError(
            f"{what}: {cells:.3g} cells take about {need / 1e9:.3g} GB to solve ({S.BYTES_PER_CELL} "
            f"bytes a cell{more}), more than the {allowed / 1e9:.3g} GB allowed; use coarser cells, "
            "or raise planning.max_memory (--max-memory GB)")


def check_steps(problem) -> None:
    """Refuse vehicles that would take more than ``planning.max_steps`` steps to cross (the
    problem's spec is in metres and seconds in geographic runs)."""
    from oceanreach.levelset.settings import Settings

    spec, grid, flow = problem.spec, problem.grid, problem.flow
    settings = Settings.preset(spec.planning.preset)
    cell = min(grid.dx, grid.dy)
    legs = [(f"vehicles[{k}]", v) for k, v in enumerate(spec.vehicles)]
    legs += [(f"formations[{k}].leader", f.leader) for k, f in enumerate(spec.formations)]
    for where, v in legs:
        distance = math.dist(v.start, v.goal)
        crossing = distance / v.speed
        vmax = flow.max_speed(v.release, v.release + crossing)
        vmax = 0.0 if vmax is None or not np.isfinite(vmax) else float(vmax)
        steps = distance / (settings.cfl * cell) * (v.speed + vmax) / v.speed
        if steps > spec.planning.max_steps:
            unit = 86400.0 if problem.geo else 1.0
            raise S.ScenarioError(
                f"{where}: crossing at speed {v.speed:g} through currents up to {vmax:.3g} takes at "
                f"least {steps:.3g} time steps of {settings.cfl * cell / (v.speed + vmax) / unit:.3g}"
                f"{' days' if problem.geo else ''}, more than planning.max_steps = "
                f"{spec.planning.max_steps:.3g}; use coarser cells, or raise planning.max_steps")


"""The time step of the ocean model, from its advective, Coriolis and viscous limits."""

from __future__ import annotations

import numpy as np

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean.parameters import Numerics, Physics

__all__ = ["stable_dt"]


def stable_dt(grid: Grid, physics: Physics, numerics: Numerics, velocity_scale: float) -> float:
    """Largest time step allowed by the limits (time units).

    - advective (explicit TVD fluxes): ``dt (U/dx + U/dy) <= cfl``;
    - Coriolis (explicit rotation, AB2 is only weakly stable for it): ``dt |f|max <= cfl``;
    - viscous, only if ``numerics.viscous_cfl`` is set: ``dt <= viscous_cfl Re h² / 4``.

    Parameters
    ----------
    velocity_scale : float
        The largest speed expected in the run (velocity units).
    """
    if numerics.dt is not None:
        return float(numerics.dt)
    fmax = float(np.max(np.abs(physics.coriolis(np.asarray(grid.y)))))
    rate = velocity_scale * (1.0 / grid.dx + 1.0 / grid.dy) + fmax
    if not rate > 0.0:
        raise InvalidInput(
            f"Numerics.velocity_scale = {numerics.velocity_scale!r}: the flow starts at rest "
            "with no moving boundary and f = 0; give a velocity_scale > 0 or a fixed dt"
        )
    dt = numerics.cfl / rate
    if numerics.viscous_cfl is not None:
        h2 = min(grid.dx, grid.dy) ** 2
        dt = min(dt, numerics.viscous_cfl * physics.re * h2 / 4.0)
    return dt

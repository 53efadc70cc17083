"""Settings of the forward level-set solve, with presets."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from oceanreach.errors import InvalidInput
from oceanreach.levelset.schemes import (
    ENO2,
    EULER,
    GODUNOV1,
    MC,
    RK2,
    RK3,
    WENO5,
    AdvectionScheme,
    NormalScheme,
    TimeIntegrator,
    resolve,
)

__all__ = ["PRESETS", "Settings"]


@dataclass(frozen=True, kw_only=True)
class Settings:
    """How the reachability front is computed.

    Attributes
    ----------
    normal : NormalScheme
        Scheme for the normal-motion term ``F|∇φ|`` (``GODUNOV1``, ``ENO2``, ``WENO5``).
    advection : AdvectionScheme
        Scheme for ``V·∇φ`` (``MC``: TVD with the monotonised-central limiter).
    integrator : TimeIntegrator
        SSP Runge–Kutta method used inside each fractional step (``EULER``, ``RK2``, ``RK3``).
    cfl : float
        Time step ``Δt = cfl · min(Δx, Δy) / (F + max|V|)``.
    band_width : float
        Half-width of the narrow band, in cells; at least :attr:`rebuild_distance` + 3, so that
        the band is not rebuilt at every step.
    start_radius, start_fraction : float
        Size of the exact small-time start front (computed by characteristics): at least
        ``start_radius`` cells and ``start_fraction`` of the domain's smaller side, so that it
        stays the same size as the grid is refined.
    flow_tolerance : float
        Relative accuracy of the time interpolation of smooth unsteady flows.
    obstacle_margin : float
        Cells whose centre is closer than this many cells to an obstacle are inside it for the
        front (Eq. 9–11). The discrete front stops at those centres, so one cell keeps the front
        and its routes outside the exact region; 0 takes the region as it is (routes may then
        cut up to a cell into it).
    keep_levels : bool or None
        Keep the level set φ(x, t) at every step (float32, thinned to 1 GB at most) and
        backtrack routes on its zero level instead of on the arrival-time field. None: only
        among moving obstacles, where the reachable set is not monotone in time and the
        arrival-time field no longer tells where the front was.
    max_step : float or None
        Longest time step (time units of the flow), below the CFL step when smaller; None: the
        CFL step alone.
    """

    normal: NormalScheme = ENO2
    advection: AdvectionScheme = MC
    integrator: TimeIntegrator = RK2
    cfl: float = 0.8
    band_width: float = 12.0
    start_radius: float = 3.0
    start_fraction: float = 0.05
    flow_tolerance: float = 1e-5
    obstacle_margin: float = 1.0
    keep_levels: bool | None = None
    max_step: float | None = None

    def __post_init__(self) -> None:
        object.__setattr__(self, "normal", resolve("normal", self.normal))
        object.__setattr__(self, "advection", resolve("advection", self.advection))
        object.__setattr__(self, "integrator", resolve("integrator", self.integrator))
        if not 0.0 < float(self.cfl) <= 1.0:
            raise InvalidInput(f"Settings.cfl = {self.cfl!r}: must be in (0, 1]")
        need = self.rebuild_distance + 3.0
        if not float(self.band_width) >= need:
            raise InvalidInput(
                f"Settings.band_width = {self.band_width!r}: must be at least {need:g} cells for "
                f"the {self.normal.name} scheme with {self.advection.name} advection and "
                f"{self.integrator.name}"
            )
        if not float(self.start_radius) >= 1.0:
            raise InvalidInput(f"Settings.start_radius = {self.start_radius!r}: must be >= 1 cell")
        if not 0.0 <= float(self.start_fraction) < 0.5:
            raise InvalidInput(f"Settings.start_fraction = {self.start_fraction!r}: must be in [0, 0.5)")
        if not 0.0 <= float(self.obstacle_margin) <= 4.0:
            raise InvalidInput(f"Settings.obstacle_margin = {self.obstacle_margin!r}: must be in "
                               "[0, 4] cells")
        if self.max_step is not None and not (math.isfinite(float(self.max_step))
                                              and float(self.max_step) > 0):
            raise InvalidInput(f"Settings.max_step = {self.max_step!r}: must be None or a time > 0")
        if self.keep_levels not in (None, True, False):
            raise InvalidInput(f"Settings.keep_levels = {self.keep_levels!r}: must be None, True or False")
        if not 0.0 < float(self.flow_tolerance) < 1.0:
            raise InvalidInput(f"Settings.flow_tolerance = {self.flow_tolerance!r}: must be in (0, 1)")

    @property
    def rebuild_distance(self) -> float:
        """How near the front (in cells) the band's edge may come before the band is rebuilt:
        the cells one step reads ahead of the front, and a cell and a half.

        Against the current the advection's upwind side is ahead of the front, and each
        Runge–Kutta stage reads the stencil anew on the previous stage, so a step of advection
        reads ``stages × stencil`` cells ahead, the normal motion ``stages × (stencil − 1)``
        (its upwind side is behind; only the ENO/WENO choice of stencil looks ahead). A band
        rebuilt later lets its clamped edge, where φ is no longer a distance, into the front's
        own update: against a current of 0.4 F that gained 2–9 cells of travel per 400 cells,
        more on finer grids."""
        stages = len(self.integrator.stages)
        return stages * (self.advection.stencil + self.normal.stencil - 1) + 1.5

    @classmethod
    def preset(cls, name: str) -> Settings:
        """``"fast"`` (first order), ``"default"`` (second order) or ``"accurate"`` (WENO5, RK3)."""
        try:
            return PRESETS[name]
        except KeyError:
            raise InvalidInput(f"preset = {name!r}: choose one of {sorted(PRESETS)}") from None

    def replace(self, **changes) -> Settings:
        return replace(self, **changes)


PRESETS = {
    "fast": Settings(normal=GODUNOV1, integrator=EULER),
    "default": Settings(),
    "accurate": Settings(normal=WENO5, integrator=RK3, cfl=0.4, band_width=20.0),
}

"""Parameters of the ocean model: the physics of Eq. (23) and the numerics.

Everything is nondimensional, as in the paper (Section 5.1): lengths in units of the basin
size, velocities in units of the velocity scale, times in their ratio.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["MAX_CELLS", "MAX_N", "Numerics", "Physics"]

#: the most cells per unit length of the embedded configurations (the paper's runs use 60–64)
MAX_N = 1024
#: the most cells of an embedded configuration's grid (the strait at n = 1024 is 11,264 x 1,024
#: cells; one float64 field of 20 million cells is 160 MB, and a step works on about twenty)
MAX_CELLS = 20_000_000


def _finite(owner: str, name: str, value, *, positive: bool = False) -> None:
    try:
        ok = bool(np.isfinite(float(value)))
    except (TypeError, ValueError):
        ok = False
    if not ok or (positive and float(value) <= 0):
        need = "a finite number > 0" if positive else "a finite number"
        raise InvalidInput(f"{owner}.{name} = {value!r}: must be {need}")


@dataclass(frozen=True, kw_only=True)
class Physics:
    """Coefficients of Eq. (23).

    Parameters
    ----------
    re : float
        Reynolds number Re > 0 (the viscosity is 1/Re).
    f0, beta : float
        Coriolis parameter on the beta-plane, ``f = f0 + beta * y``.
    wind_amplitude : float
        The strength ``a`` of the wind stress.
    wind_stress : callable, optional
        ``wind_stress(x, y) -> (tau_x, tau_y)`` on arrays of positions; None for no forcing.
    """

    re: float
    f0: float = 0.0
    beta: float = 0.0
    wind_amplitude: float = 0.0
    wind_stress: Callable[[np.ndarray, np.ndarray], tuple[np.ndarray, np.ndarray]] | None = None

    def __post_init__(self) -> None:
        _finite("Physics", "re", self.re, positive=True)
        for name in ("f0", "beta", "wind_amplitude"):
            _finite("Physics", name, getattr(self, name))

    def coriolis(self, y: np.ndarray) -> np.ndarray:
        """``f(y) = f0 + beta y`` (1 / time)."""
        return self.f0 + self.beta * np.asarray(y, dtype=float)


@dataclass(frozen=True, kw_only=True)
class Numerics:
    """Time stepping of the semi-implicit projection method.

    The advection, Coriolis and wind terms are explicit, second-order Adams–Bashforth (AB2,
    forward Euler on the first step); the diffusion is implicit, backward Euler; the pressure
    is an incremental projection. Overall first order in time; a steady state is the exact
    steady solution of the spatial discretisation (independent of ``dt``).

    Parameters
    ----------
    dt : float, optional
        A fixed time step. None: :func:`oceanreach.ocean.timestep.stable_dt` with ``cfl``.
    cfl : float
        Courant number of the advective limit, and fraction of ``1 / |f|max`` (Coriolis).
    velocity_scale : float, optional
        The speed the time step is built for. None: the largest boundary speed (lid, inflow)
        or initial speed.
    viscous_cfl : float, optional
        If given, also ``dt <= viscous_cfl * Re h² / 4`` (the explicit-diffusion limit; not
        needed for stability since diffusion is implicit, an accuracy cap).
    """

    dt: float | None = None
    cfl: float = 0.5
    velocity_scale: float | None = None
    viscous_cfl: float | None = None

    def __post_init__(self) -> None:
        for name in ("dt", "velocity_scale", "viscous_cfl"):
            if getattr(self, name) is not None:
                _finite("Numerics", name, getattr(self, name), positive=True)
        _finite("Numerics", "cfl", self.cfl, positive=True)
        if self.cfl > 1.0:
            raise InvalidInput(f"Numerics.cfl = {self.cfl!r}: must be in (0, 1]")

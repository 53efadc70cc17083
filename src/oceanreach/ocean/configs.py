"""Configurations of the ocean model: factories returning a ready :class:`OceanModel`."""

from __future__ import annotations

import numpy as np

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean.boundaries import Boundaries, Boundary
from oceanreach.ocean.model import OceanModel
from oceanreach.ocean.parameters import MAX_N, Numerics, Physics
from oceanreach.ocean.strait import strait

__all__ = ["cavity", "channel", "double_gyre", "strait"]  # strait: its own module, strait.py


def _check_n(name: str, n) -> int:
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 4 <= n <= MAX_N:
        raise InvalidInput(f"{name} n = {str(n)[:20]}: must be an integer from 4 to {MAX_N} (cells "
                           "per unit length)")
    return int(n)


def cavity(re: float, n: int, *, numerics: Numerics | None = None) -> OceanModel:
    """Lid-driven square cavity: the unit square, lid ``u = 1`` on top, no-slip elsewhere.

    Parameters
    ----------
    re : float
        Reynolds number (lid speed x side / viscosity), > 0.
    n : int
        Cells along each side, >= 4.
    numerics : Numerics, optional
        Time stepping (default: CFL 0.5 at the lid speed).
    """
    n = _check_n("cavity", n)
    return OceanModel(grid=Grid(x=(0, 1), y=(0, 1), shape=(n, n)),
                      boundaries=Boundaries(north=Boundary(kind="noslip", wall_speed=1.0)),
                      physics=Physics(re=re), numerics=numerics)


def channel(re: float, n: int, *, length: float = 2.0, numerics: Numerics | None = None) -> OceanModel:
    """Plane Poiseuille flow: a channel of unit width and ``length``, parabolic inflow.

    Inflow ``u = 6 y (1 - y)`` (mean 1, maximum 1.5) at the west side, outflow at the east,
    no-slip walls at the south and north; ``n`` cells across, ``round(n * length)`` along. The
    exact steady solution is that parabola everywhere, with ``p_x = -12 / Re``.
    """
    n = _check_n("channel", n)
    if not (np.isfinite(length) and length > 0):
        raise InvalidInput(f"channel length = {length!r}: must be a finite number > 0")
    nx = max(4, round(n * length))
    return OceanModel(
        grid=Grid(x=(0, length), y=(0, 1), shape=(nx, n)),
        boundaries=Boundaries(west=Boundary(kind="inflow", profile=lambda y: 6 * y * (1 - y)),
                              east=Boundary(kind="outflow")),
        physics=Physics(re=re), numerics=numerics)


def _double_gyre_wind(x: np.ndarray, y: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Paper Section 5.1: ``tau_x = -cos(2 pi y) / (2 pi)``, ``tau_y = 0``."""
    return -np.cos(2 * np.pi * y) / (2 * np.pi) + 0 * x, np.zeros_like(y + x)


def double_gyre(n: int = 64, *, re: float = 150.0, beta: float = 1e3, wind_amplitude: float = 1e3,
                numerics: Numerics | None = None) -> OceanModel:
    """Wind-driven double gyre of Section 5.1 (Eq. 23), from rest, in the unit square.

    ``f = beta y`` (f0 = 0), ``tau = (-cos(2 pi y) / (2 pi), 0)`` with strength
    ``wind_amplitude``, free-slip south and north walls, no-slip west and east walls; the paper
    uses ``n = 64`` and ``dt = 1e-4`` (the default here). Not yet validated against the paper's
    Fig. 5 (only smoke-tested). Measured (validation/double_gyre_release.py): the flow spins up
    without settling (max |V| 24 at t = 0.1, 103 at t = 1, 221 at t = 3) and ``dt = 1e-4``
    becomes unstable between t = 1.1 and 1.2 (Courant number ≈ 0.7).
    """
    n = _check_n("double_gyre", n)
    return OceanModel(
        grid=Grid(x=(0, 1), y=(0, 1), shape=(n, n)),
        boundaries=Boundaries(south=Boundary(kind="freeslip"), north=Boundary(kind="freeslip")),
        physics=Physics(re=re, beta=beta, wind_amplitude=wind_amplitude, wind_stress=_double_gyre_wind),
        numerics=Numerics(dt=1e-4) if numerics is None else numerics)

"""Boundary conditions of the ocean model, one per side of the rectangle.

Four kinds (``Boundary.kind``):

``"noslip"``
    A wall: zero normal velocity, tangential velocity equal to ``wall_speed`` (a moving lid).
``"freeslip"``
    A wall: zero normal velocity, zero tangential stress (zero normal gradient of the
    tangential velocity).
``"inflow"``
    A prescribed inward normal velocity ``profile(s)`` (``s`` the coordinate along the side:
    y on the west/east sides, x on the south/north sides) and zero tangential velocity.
``"outflow"``
    Zero normal gradient of both velocity components; the pressure is ``p = 0`` there (a
    Dirichlet condition of the pressure Poisson equation).

Land cells (``Grid.land``) are no-slip walls.

An inflow side may also carry a time-varying part: its inward speed is then
``profile(s) + modulation(t) * modulated_profile(s)``, with one ``Boundaries.modulation`` for all
sides (a tide entering one side and leaving another). The steady and the modulated profiles must
each bring zero net volume into a domain without an outflow side.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Literal, get_args

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["Boundaries", "Boundary", "BoundaryKind"]

BoundaryKind = Literal["noslip", "freeslip", "inflow", "outflow"]
KINDS: tuple[str, ...] = get_args(BoundaryKind)
SIDES: tuple[str, ...] = ("west", "east", "south", "north")


@dataclass(frozen=True, kw_only=True)
class Boundary:
    """The condition on one side of the domain.

    Parameters
    ----------
    kind : {"noslip", "freeslip", "inflow", "outflow"}
        See the module docstring.
    wall_speed : float
        Tangential velocity of a no-slip wall, along +x on the south/north sides and along +y on
        the west/east sides (velocity units; 1 for the lid of the driven cavity).
    profile : callable, optional
        For ``"inflow"`` only: ``profile(s) -> speed``, the velocity *into* the domain at the
        coordinates ``s`` (array, length units) along the side (velocity units).
    modulated_profile : callable, optional
        For ``"inflow"`` only: ``modulated_profile(s) -> speed``, the shape of the time-varying
        part of the inward speed, multiplied by ``Boundaries.modulation(t)`` (velocity units).
    """

    kind: BoundaryKind = "noslip"
    wall_speed: float = 0.0
    profile: Callable[[np.ndarray], np.ndarray] | None = None
    modulated_profile: Callable[[np.ndarray], np.ndarray] | None = None

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise InvalidInput(f"Boundary.kind = {self.kind!r}: must be one of {', '.join(KINDS)}")
        if not np.isfinite(self.wall_speed):
            raise InvalidInput(f"Boundary.wall_speed = {self.wall_speed!r}: must be finite")
        if self.wall_speed != 0.0 and self.kind != "noslip":
            raise InvalidInput(
                f"Boundary.wall_speed = {self.wall_speed!r} with kind = {self.kind!r}: a wall speed "
                "needs kind = 'noslip'"
            )
        if (self.kind == "inflow") != (self.profile is not None):
            raise InvalidInput(
                f"Boundary.profile = {self.profile!r} with kind = {self.kind!r}: a profile is "
                "required for kind = 'inflow' and allowed only there"
            )
        if self.modulated_profile is not None and self.kind != "inflow":
            raise InvalidInput(
                f"Boundary.modulated_profile = {self.modulated_profile!r} with kind = {self.kind!r}: "
                "a time-varying inflow needs kind = 'inflow'"
            )

    @property
    def tangential_ghost(self) -> tuple[float, float]:
        """``(sign, offset)`` of the ghost value ``sign * q_inside + offset`` of the tangential
        velocity across the side, for a grid spacing-independent second-order wall condition."""
        if self.kind in ("freeslip", "outflow"):
            return 1.0, 0.0  # zero normal gradient
        return -1.0, 2.0 * self.wall_speed  # the mean of inside and ghost is the wall value

    def inflow_speed(self, s: np.ndarray) -> np.ndarray:
        """Steady inward normal velocity at the coordinates ``s`` along the side (zero for walls)."""
        return self._evaluate("profile", s)

    def modulated_speed(self, s: np.ndarray) -> np.ndarray:
        """Shape of the time-varying inward velocity at ``s`` (zero without a modulated profile)."""
        return self._evaluate("modulated_profile", s)

    def _evaluate(self, name: str, s: np.ndarray) -> np.ndarray:
        function = getattr(self, name)
        if self.kind != "inflow" or function is None:
            return np.zeros_like(s, dtype=float)
        speed = np.broadcast_to(np.asarray(function(s), dtype=float), np.shape(s)).copy()
        if not np.all(np.isfinite(speed)):
            raise InvalidInput(f"Boundary.{name} returned non-finite speeds: {speed!r}")
        return speed


@dataclass(frozen=True, kw_only=True)
class Boundaries:
    """One :class:`Boundary` per side; every side defaults to a no-slip wall at rest.

    ``modulation(t) -> float`` (model time units), with ``|modulation| <= 1``, multiplies the
    ``modulated_profile`` of every side (the time step is built for ``|profile| +
    |modulated_profile|``); it is required exactly when some side has a modulated profile.
    """

    west: Boundary = Boundary()
    east: Boundary = Boundary()
    south: Boundary = Boundary()
    north: Boundary = Boundary()
    modulation: Callable[[float], float] | None = None

    def __post_init__(self) -> None:
        for side in SIDES:
            value = getattr(self, side)
            if not isinstance(value, Boundary):
                raise InvalidInput(f"Boundaries.{side} = {value!r}: must be a Boundary")
        shaped = [side for side in SIDES if getattr(self, side).modulated_profile is not None]
        if (self.modulation is None) != (not shaped):
            raise InvalidInput(
                f"Boundaries.modulation = {self.modulation!r} with modulated profiles on "
                f"{shaped or 'no side'}: a modulation needs a side with a modulated_profile, and "
                "a modulated_profile needs a modulation"
            )

    @property
    def unsteady(self) -> bool:
        """True if the boundary inflow varies in time (a modulation is set)."""
        return self.modulation is not None

    @property
    def has_outflow(self) -> bool:
        """True if some side is an outflow (the pressure then has a Dirichlet condition)."""
        return any(getattr(self, side).kind == "outflow" for side in SIDES)

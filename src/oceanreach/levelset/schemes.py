"""Numerical schemes as values, each with its declared order, and their registries.

Strings are resolved here only (``NORMAL["eno2"]``); the solver takes the values.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from oceanreach.errors import InvalidInput
from oceanreach.levelset import kernels

__all__ = [
    "ADVECTION", "ENO2", "EULER", "GODUNOV1", "INTEGRATORS", "MC", "NORMAL", "RK2", "RK3", "WENO5",
    "AdvectionScheme", "NormalScheme", "TimeIntegrator", "resolve",
]


@dataclass(frozen=True)
class NormalScheme:
    """Upwind discretisation of ``F|∇φ|`` (Eq. A.1, A.3)."""

    name: str
    order: int
    kernel: Callable
    stencil: int  # cells read on each side


@dataclass(frozen=True)
class AdvectionScheme:
    """Discretisation of ``V·∇φ`` with face-centred velocities (Eq. A.2)."""

    name: str
    order: int
    kernel: Callable
    stencil: int


@dataclass(frozen=True)
class TimeIntegrator:
    """Strong-stability-preserving Runge–Kutta method in Shu–Osher form.

    ``stages[q] = (a, b)``: ``u⁽q⁾ = a uⁿ + b (u⁽q⁻¹⁾ + h L(u⁽q⁻¹⁾))``.
    """

    name: str
    order: int
    stages: tuple[tuple[float, float], ...]


GODUNOV1 = NormalScheme("godunov1", 1, kernels.normal_godunov1, 1)
ENO2 = NormalScheme("eno2", 2, kernels.normal_eno2, 2)
WENO5 = NormalScheme("weno5", 5, kernels.normal_weno5, 3)
MC = AdvectionScheme("mc", 2, kernels.advect_mc, 2)

EULER = TimeIntegrator("euler", 1, ((0.0, 1.0),))
RK2 = TimeIntegrator("rk2", 2, ((0.0, 1.0), (0.5, 0.5)))
RK3 = TimeIntegrator("rk3", 3, ((0.0, 1.0), (0.75, 0.25), (1.0 / 3.0, 2.0 / 3.0)))

NORMAL = {s.name: s for s in (GODUNOV1, ENO2, WENO5)}
ADVECTION = {s.name: s for s in (MC,)}
INTEGRATORS = {s.name: s for s in (EULER, RK2, RK3)}


def resolve(kind: str, value):
    """A scheme value from a name (the CLI/YAML edge) or the value itself."""
    registry = {"normal": NORMAL, "advection": ADVECTION, "integrator": INTEGRATORS}[kind]
    if isinstance(value, str):
        try:
            return registry[value.lower()]
        except KeyError:
            raise InvalidInput(
                f"{kind} = {value!r}: unknown scheme; choose one of {sorted(registry)}"
            ) from None
    if value not in registry.values():
        raise InvalidInput(f"{kind} = {value!r}: choose one of {sorted(registry)}")
    return value

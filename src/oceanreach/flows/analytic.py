"""Analytic flows: uniform, any callable, rigid rotation and the kinematic double gyre."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from oceanreach.errors import FlowError, InvalidInput, PlanningError, brief, shown
from oceanreach.flows.base import Flow

__all__ = ["FunctionFlow", "KinematicDoubleGyre", "RigidRotation", "Uniform"]


def _finite(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{name} = {value!r}: need a number") from None
    if not np.isfinite(v):
        raise InvalidInput(f"{name} = {value!r}: need a finite number")
    return v


@dataclass(frozen=True, kw_only=True)
class Uniform(Flow):
    """A steady current of the same velocity ``(u, v)`` everywhere."""

    u: float = 0.0
    v: float = 0.0
    steady = True

    def __post_init__(self) -> None:
        object.__setattr__(self, "u", _finite("Uniform.u", self.u))
        object.__setattr__(self, "v", _finite("Uniform.v", self.v))

    def velocity(self, x, y, t):
        shape = np.broadcast_shapes(np.shape(x), np.shape(y))
        return np.full(shape, self.u), np.full(shape, self.v)

    def max_speed(self, t0, t1):
        return float(np.hypot(self.u, self.v))


class FunctionFlow(Flow):
    """A flow given by a callable ``fn(x, y, t) -> (u, v)`` on arrays.

    Parameters
    ----------
    fn : callable
        Velocity at broadcastable arrays ``x``, ``y`` and a float ``t``.
    steady : bool
        Declare that ``fn`` does not depend on ``t`` (one snapshot serves the whole solve).
    time_scale : float, optional
        Shortest time scale of ``fn`` in t; lets the solver sample it on a lattice instead of
        at every step.
    max_speed : float, optional
        Bound on ``|V|``; when omitted the solver bounds the speed from its samples.

    Raises
    ------
    FlowError
        From :meth:`velocity`, naming this flow, when ``fn`` raises (chained to its error; an
        oceanreach error passes as it is), returns something other than a pair, or returns
        complex values, non-numbers or arrays that do not broadcast to the points' shape.
    """

    def __init__(
        self,
        fn: Callable,
        *,
        steady: bool = False,
        time_scale: float | None = None,
        max_speed: float | None = None,
    ) -> None:
        if not callable(fn):
            raise InvalidInput(f"FunctionFlow(fn={fn!r}): fn must be callable as fn(x, y, t)")
        self.fn = fn
        self.steady = bool(steady)
        if time_scale is not None and not (_finite("time_scale", time_scale) > 0):
            raise InvalidInput(f"FunctionFlow.time_scale = {time_scale!r}: must be > 0")
        self.time_scale = time_scale
        if max_speed is not None and not (_finite("max_speed", max_speed) >= 0):
            raise InvalidInput(f"FunctionFlow.max_speed = {max_speed!r}: must be >= 0")
        self._max_speed = max_speed

    def velocity(self, x, y, t):
        shape = np.broadcast_shapes(np.shape(x), np.shape(y))
        u, v = self._pair(self._call(x, y, t))
        return self._component("u", u, shape), self._component("v", v, shape)

    def _call(self, x, y, t):
        try:
            return self.fn(x, y, t)
        except PlanningError:
            raise
        except Exception as exc:
            raise FlowError(f"{self!r} raised {brief(exc, 60)} at t = {str(t)[:24]}; fn(x, y, t) "
                            "must return the current (u, v) at the points") from exc

    def _pair(self, out):
        try:
            u, v = out
        except (TypeError, ValueError) as exc:
            got = (f"a {type(out).__name__} of {len(out)}" if hasattr(out, "__len__")
                   else f"{shown(out)} ({type(out).__name__})")
            raise FlowError(f"{self!r} returned {got}; fn(x, y, t) must return a pair (u, v)") from exc
        return u, v

    def _component(self, name: str, value, shape) -> np.ndarray:
        # one returned component as a float array of the points' shape
        if np.iscomplexobj(value):
            raise FlowError(f"{self!r} returned complex values for {name} (dtype "
                            f"{np.asarray(value).dtype}); a current is real: return the real part "
                            "if the imaginary one is round-off")
        try:
            a = np.asarray(value, dtype=float)
        except (TypeError, ValueError) as exc:
            raise FlowError(f"{self!r} returned {name} = {shown(value)}: need numbers") from exc
        try:
            return np.broadcast_to(a, shape)
        except ValueError as exc:
            raise FlowError(f"{self!r} returned {name} of shape {a.shape} for points of shape {shape}; "
                            "fn(x, y, t) must return arrays that broadcast to the points' shape") from exc

    def max_speed(self, t0, t1):
        return self._max_speed

    def __repr__(self) -> str:
        return f"FunctionFlow({getattr(self.fn, '__name__', self.fn)!s}, steady={self.steady})"


@dataclass(frozen=True, kw_only=True)
class RigidRotation(Flow):
    """Solid-body rotation at angular velocity ``omega`` (counter-clockwise) about ``center``:
    ``V = omega * k × (x - center)``. ``radius`` bounds the domain for :meth:`max_speed`."""

    omega: float
    center: tuple[float, float] = (0.0, 0.0)
    radius: float = 1.0
    steady = True

    def velocity(self, x, y, t):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        shape = np.broadcast_shapes(x.shape, y.shape)
        u = -self.omega * (y - self.center[1])
        v = self.omega * (x - self.center[0])
        return np.broadcast_to(u, shape), np.broadcast_to(v, shape)

    def max_speed(self, t0, t1):
        return abs(self.omega) * self.radius


@dataclass(frozen=True, kw_only=True)
class KinematicDoubleGyre(Flow):
    """The time-periodic double gyre of Shadden, Lekien & Marsden (2005) on [0, 2] × [0, 1].

    Stream function ``ψ = A sin(π f(x, t)) sin(π y)``, ``f = a x² + b x`` with
    ``a = ε sin(ω t)``, ``b = 1 − 2 ε sin(ω t)``; ``u = −∂ψ/∂y``, ``v = ∂ψ/∂x``.
    """

    A: float = 0.1
    eps: float = 0.25
    omega: float = 2 * np.pi / 10

    def __post_init__(self) -> None:
        for name in ("A", "eps", "omega"):
            object.__setattr__(self, name, _finite(f"KinematicDoubleGyre.{name}", getattr(self, name)))

    @property
    def steady(self) -> bool:  # type: ignore[override]
        return self.eps == 0.0 or self.omega == 0.0

    @property
    def time_scale(self) -> float | None:  # type: ignore[override]
        return None if self.steady else 1.0 / abs(self.omega)

    def velocity(self, x, y, t):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        s = self.eps * np.sin(self.omega * t)
        f = (s * x + (1.0 - 2.0 * s)) * x
        dfdx = 2.0 * s * x + (1.0 - 2.0 * s)
        pa = np.pi * self.A
        u = -pa * np.sin(np.pi * f) * np.cos(np.pi * y)
        v = pa * np.cos(np.pi * f) * np.sin(np.pi * y) * dfdx
        return u, v

    def sampler(self, x, y, components=("u", "v")):
        """As :meth:`Flow.sampler`; the parts that depend on y alone are computed once, so that
        on a grid (``x`` a row, ``y`` a column) each call costs one product per point."""
        from oceanreach.flows.base import _components

        pick = _components(components)
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        pa = np.pi * self.A
        cy, sy = -pa * np.cos(np.pi * y), pa * np.sin(np.pi * y)

        def at(t):
            s = self.eps * np.sin(self.omega * t)
            pif = np.pi * ((s * x + (1.0 - 2.0 * s)) * x)
            parts = []
            for q in pick:  # only the components asked for
                if q == 0:
                    parts.append(np.sin(pif) * cy)
                else:
                    parts.append((np.cos(pif) * (2.0 * s * x + (1.0 - 2.0 * s))) * sy)
            return tuple(parts)

        return at

    def max_speed(self, t0, t1):
        # |V|² ≤ (πA)² [sin²(πf)cos²(πy) + cos²(πf)sin²(πy) |f_x|²] ≤ (πA)² max|f_x|², and on
        # 0 ≤ x ≤ 2, |f_x| = |1 + ε sin(ωt)(2x − 2)| ≤ 1 + 2|ε|.
        return float(np.pi * abs(self.A) * (1.0 + 2.0 * abs(self.eps)))

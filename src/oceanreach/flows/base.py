"""The one interface every flow implements.

A flow gives the current ``V(x, t) = (u, v)`` at arrays of points and a time, a bound on its
speed (for the CFL time step), and says how it varies in time, so that the level-set solver
can sample it on the grid as seldom as accuracy allows:

* ``steady``: one snapshot serves the whole solve;
* ``time_knots(t0, t1)``: times between which the flow is *linear* in time (a gridded forecast
  interpolated linearly between its records); sampling there and interpolating is exact;
* ``time_scale``: the shortest time scale of a smooth unsteady flow; the solver samples it on a
  lattice fine enough for cubic interpolation in time to meet its tolerance;
* none of these: the flow is sampled afresh at every step (at ``t + dt/2``, Eq. A.2).
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

__all__ = ["Flow"]


def _components(components) -> tuple[int, ...]:
    """Indices (0 for u, 1 for v) of a tuple of component names."""
    from oceanreach.errors import InvalidInput

    try:
        return tuple({"u": 0, "v": 1}[c] for c in components)
    except (KeyError, TypeError):
        raise InvalidInput(f"components = {components!r}: need a tuple of 'u' and 'v'") from None


class Flow(ABC):
    """Abstract current field ``V(x, y, t) -> (u, v)``."""

    #: True when the flow does not depend on time.
    steady: bool = False
    #: Shortest time scale of a smooth unsteady flow (same unit as t), or None.
    time_scale: float | None = None
    #: True when sampling costs the same per point whatever the points' layout (a gridded
    #: flow); the solver then samples only the faces near the front. False (the default) for
    #: flows evaluated far more cheaply on a grid's rows and columns (broadcast), which it
    #: samples on boxes around the front.
    samples_by_point: bool = False

    @abstractmethod
    def velocity(self, x, y, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Velocity components at points ``(x, y)`` (broadcastable arrays) and time ``t``.

        Returns two float arrays of the broadcast shape of ``x`` and ``y``.
        """

    def sampler(self, x, y, components: tuple[str, ...] = ("u", "v")):
        """The velocity at fixed points ``(x, y)`` as a function of time: ``at(t)`` returns the
        arrays of ``components`` (``"u"``, ``"v"``), in that order.

        The level-set solver samples the flow on the same faces again and again; a flow that
        can prepare something for a fixed set of points (a gridded flow: the interpolation
        weights) overrides this. The default calls :meth:`velocity`.
        """
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        pick = _components(components)
        return lambda t: tuple(self.velocity(x, y, t)[q] for q in pick)

    def velocity_at(self, x: float, y: float, t: float) -> tuple[float, float]:
        """:meth:`velocity` at one point, as two floats (the backtracking asks for it point by
        point; a flow may answer faster than through arrays)."""
        u, v = self.velocity(np.array([float(x)]), np.array([float(y)]), t)
        return float(np.ravel(u)[0]), float(np.ravel(v)[0])

    def max_speed(self, t0: float, t1: float) -> float | None:
        """An upper bound of ``|V|`` over the domain for ``t0 <= t <= t1``, or None if unknown."""
        return None

    def time_knots(self, t0: float, t1: float) -> np.ndarray | None:
        """Times in ``[t0, t1]`` (plus one on each side when they exist) between which the flow
        is linear in time, or None when it is not piecewise linear in time."""
        return None

    def time_span(self) -> tuple[float, float]:
        """Times at which the flow is defined."""
        return (-np.inf, np.inf)

    def check_span(self, t0: float, t1: float) -> None:
        """Raise :class:`~oceanreach.errors.FlowError` if ``[t0, t1]`` is not covered."""
        from oceanreach.errors import FlowError

        lo, hi = self.time_span()
        slack = 1e-9 * (hi - lo) if np.isfinite(hi - lo) else 0.0  # round-off of summed steps
        if t0 < lo - slack or t1 > hi + slack:
            raise FlowError(
                f"time {t0:g}..{t1:g} is outside the flow's time span [{lo:g}, {hi:g}]; "
                "choose t0 and t_max inside it"
            )

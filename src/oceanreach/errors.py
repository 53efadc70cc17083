"""The exception hierarchy of oceanreach.

Every error a user can cause derives from :class:`PlanningError`, and its message names the
field, the offending value and what would be valid.
"""

from __future__ import annotations

__all__ = ["BacktrackFailure", "FlowError", "InvalidInput", "ObstacleViolation", "PlacedError",
           "PlanningError", "UnreachableGoal", "brief", "shown"]


def brief(exc: BaseException, most: int = 120) -> str:
    """An exception of a library as one short line: its type and the start of its message."""
    text = " ".join(str(exc).split())
    text = text if len(text) <= most else text[:most - 3] + "..."
    return f"{type(exc).__name__}: {text}" if text else type(exc).__name__


def shown(value, most: int = 60) -> str:
    """``repr(value)`` for a message, cut to ``most`` characters (``...`` marking the cut)."""
    text = repr(value)
    return text if len(text) <= most else text[:most - 3] + "..."


class PlanningError(Exception):
    """Base class of every error oceanreach raises on purpose."""


class InvalidInput(PlanningError, ValueError):
    """An argument is out of its valid range (a speed <= 0, a start on land, ...)."""


class FlowError(PlanningError, ValueError):
    """A flow cannot be evaluated where or when it is needed (NaN, outside its span)."""

    @classmethod
    def not_finite(cls, component: str, value: float, x: float, y: float, t: float) -> FlowError:
        """The error for a missing current where the vehicle may go."""
        return cls(
            f"flow component {component} is {value} at (x, y) = ({x:g}, {y:g}), t = {t:g}, a "
            "water point; currents must be finite in the water (fill or mask the missing values)"
        )


class UnreachableGoal(PlanningError):
    """A goal was not reached by the front before ``t_max``.

    ``result`` holds the forward solve as far as it went (its arrival-time field), or None;
    ``goals`` the indices of the goals not reached, ``enclosed`` those of them in water the grid
    does not join to the start's, and ``passage`` the narrowest passage the grid closes there
    (a :class:`~oceanreach.passages.Passage`), or None: what a caller needs to say it again in
    its user's units. ``stopped``: the front filled the water it can reach and stopped (no
    later ``t_max`` reaches the goals either).
    """

    def __init__(self, message: str, *, result=None, goals=(), enclosed=(), passage=None,
                 stopped: bool = False) -> None:
        super().__init__(message)
        self.result = result
        self.goals = tuple(goals)
        self.enclosed = tuple(enclosed)
        self.passage = passage
        self.stopped = stopped


class ObstacleViolation(PlanningError):
    """A computed route enters an obstacle: a failure of the solve (too coarse a grid for the
    obstacle), never returned as a result. ``route`` holds the offending route."""

    def __init__(self, message: str, *, route=None) -> None:
        super().__init__(message)
        self.route = route


class PlacedError(PlanningError):
    """An error at places and a time of the solve's grid: the message is ``why`` with its places
    ``{0}``, ``{1}``, ... (``points``, in the grid's units) and its time ``{t}`` written in;
    :meth:`restated` writes them in a caller's units (lon/lat and dates in a geographic run);
    ``route`` names the route, if any.
    """

    def __init__(self, why: str, *, route: str | None = None, points=(), t: float | None = None,
                 position=None, time=None) -> None:
        self.why, self.route, self.t = why, route, t
        self.points = tuple((float(x), float(y)) for x, y in points)
        self._position = position or (lambda x, y: f"({x:g}, {y:g})")
        self._time = time or (lambda t: f"t = {t:g}")
        super().__init__(str(self))

    def __str__(self) -> str:
        places = [self._position(x, y) for x, y in self.points]
        when = "" if self.t is None else self._time(self.t)
        text = self.why.format(*places, t=when)
        return text if self.route is None else f"route {self.route!r}: {text}"

    def named(self, route: str) -> PlacedError:
        """The same failure, of the route ``route``."""
        return type(self)(self.why, route=route, points=self.points, t=self.t,
                          position=self._position, time=self._time)

    def restated(self, position, time) -> PlacedError:
        """The same failure with places written by ``position(x, y)`` and the time by
        ``time(t)``."""
        return type(self)(self.why, route=self.route, points=self.points, t=self.t,
                          position=position, time=time)


class BacktrackFailure(PlacedError):
    """Backtracking lost the front: the route's point at the start front's time is not on that
    front (a failure of the solve, never returned as a result). A :class:`PlacedError`."""

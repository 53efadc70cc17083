"""Obstacle motions: where an obstacle's reference point is at time t, and how fast it moves.

Every motion gives ``position(t)`` and ``velocity(t)`` (vectorised over t: shape ``(..., 2)``),
the time span it is defined on, and a bound on its speed over an interval (the level-set time
step must resolve the obstacle's motion as well as the current's).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from collections.abc import Callable

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["ConstantVelocity", "Fixed", "Motion", "Path", "Patrol", "Timetable"]


def _point(where: str, value) -> np.ndarray:
    try:
        p = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise InvalidInput(f"{where} = {value!r}: need a point (x, y)") from None
    if p.shape != (2,) or not np.isfinite(p).all():
        raise InvalidInput(f"{where} = {value!r}: need a point (x, y) of two finite numbers")
    return p


def _number(where: str, value, *, positive: bool = False) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{where} = {value!r}: need a number") from None
    if not np.isfinite(v) or (positive and v <= 0.0):
        raise InvalidInput(f"{where} = {value!r}: need a finite number{' > 0' if positive else ''}")
    return v


class Motion(ABC):
    """Trajectory of an obstacle's reference point."""

    @abstractmethod
    def position(self, t) -> np.ndarray:
        """Position at times ``t``, shape ``np.shape(t) + (2,)``."""

    @abstractmethod
    def velocity(self, t) -> np.ndarray:
        """Velocity at times ``t``, shape ``np.shape(t) + (2,)``."""

    def time_span(self) -> tuple[float, float]:
        """Times at which the motion is defined."""
        return (-np.inf, np.inf)

    def state(self, t: float) -> tuple[float, float, float, float]:
        """``(x, y, u, v)`` at one time (the level-set solve asks twice a step)."""
        p = self.position(float(t))
        v = self.velocity(float(t))
        return float(p[0]), float(p[1]), float(v[0]), float(v[1])

    @abstractmethod
    def max_speed(self, t0: float, t1: float) -> float:
        """An upper bound of ``|velocity|`` over ``[t0, t1]``."""

    @property
    def steady(self) -> bool:
        """True when the obstacle never moves."""
        return False

    #: True for motions whose :meth:`max_speed` is the same over every interval
    constant_speed = False

    @property
    def speed_bound(self) -> float | None:
        """A bound of ``|velocity|`` at all times, when there is one as tight as
        :meth:`max_speed` over any interval (the solve then asks once); else None."""
        return self.max_speed(-np.inf, np.inf) if self.constant_speed else None


class Fixed(Motion):
    """A stationary obstacle at ``position`` (default the origin: then a polygon's vertices
    are absolute coordinates)."""

    constant_speed = True

    def __init__(self, position=(0.0, 0.0)) -> None:
        self.p = _point("Fixed.position", position)

    def __repr__(self) -> str:
        return f"Fixed(position={tuple(self.p.tolist())})"

    def position(self, t):
        return np.broadcast_to(self.p, (*np.shape(t), 2)).copy()

    def velocity(self, t):
        return np.zeros((*np.shape(t), 2))

    def max_speed(self, t0, t1):
        return 0.0


    def state(self, t):
        return float(self.p[0]), float(self.p[1]), 0.0, 0.0

    @property
    def steady(self) -> bool:
        return True


class ConstantVelocity(Motion):
    """At ``position`` at time ``t0``, moving at ``velocity`` (before and after)."""

    constant_speed = True

    def __init__(self, position, velocity, t0: float = 0.0) -> None:
        self.p = _point("ConstantVelocity.position", position)
        self.v = _point("ConstantVelocity.velocity", velocity)
        self.t0 = _number("ConstantVelocity.t0", t0)

    def __repr__(self) -> str:
        return (f"ConstantVelocity(position={tuple(self.p.tolist())}, "
                f"velocity={tuple(self.v.tolist())}, t0={self.t0!r})")

    def position(self, t):
        dt = np.asarray(t, dtype=float) - self.t0
        return self.p + dt[..., None] * self.v

    def velocity(self, t):
        return np.broadcast_to(self.v, (*np.shape(t), 2)).copy()

    def max_speed(self, t0, t1):
        return float(np.hypot(*self.v))


    def state(self, t):
        dt = float(t) - self.t0
        vx, vy = float(self.v[0]), float(self.v[1])
        return float(self.p[0]) + vx * dt, float(self.p[1]) + vy * dt, vx, vy


class Patrol(Motion):
    """Back and forth along the waypoints ``points`` (two or more) at ``speed``.

    At time ``t0`` the obstacle is at ``points[start]``, moving towards the next waypoint (the
    previous one when ``start`` is the last); at the ends it turns back, so it goes
    ``p0 → p1 → … → p_{n-1} → … → p1 → p0 → …`` for ever (and before ``t0`` likewise).
    """

    constant_speed = True

    def __init__(self, points, speed: float, start: int = 0, t0: float = 0.0) -> None:
        try:
            pts = np.asarray(points, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInput(f"Patrol.points = {points!r}: need a list of (x, y) points") from None
        if pts.ndim != 2 or pts.shape[1] != 2 or pts.shape[0] < 2:
            raise InvalidInput(
                f"Patrol.points: a patrol needs at least two (x, y) waypoints, got shape {pts.shape}")
        if not np.isfinite(pts).all():
            raise InvalidInput("Patrol.points: every coordinate must be finite")
        seg = np.hypot(*np.diff(pts, axis=0).T)
        if (seg <= 0.0).any():
            k = int(np.argmax(seg <= 0.0))
            raise InvalidInput(f"Patrol.points[{k}] and [{k + 1}] coincide: consecutive waypoints "
                               "must differ")
        self.speed = _number("Patrol.speed", speed, positive=True)
        n = pts.shape[0]
        if isinstance(start, bool) or not isinstance(start, int | np.integer) or not 0 <= start < n:
            raise InvalidInput(f"Patrol.start = {start!r}: need a waypoint index in 0 … {n - 1}")
        self.points = pts
        self.start = int(start)
        self.t0 = _number("Patrol.t0", t0)
        # the closed cycle p0 … p_{n-1} … p0, by arc length
        self._cycle = np.vstack([pts, pts[-2::-1]])
        self._s = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(self._cycle, axis=0).T))])
        self._length = self._s[-1]
        # start at points[start]: on the outbound leg, except at the last waypoint (turning)
        self._s0 = self._s[self.start]

    def __repr__(self) -> str:
        return (f"Patrol(points={self.points.tolist()!r}, speed={self.speed!r}, "
                f"start={self.start}, t0={self.t0!r})")

    def _arc(self, t):
        return np.mod(self._s0 + self.speed * (np.asarray(t, dtype=float) - self.t0), self._length)

    def position(self, t):
        s = self._arc(t)
        return np.stack([np.interp(s, self._s, self._cycle[:, 0]),
                         np.interp(s, self._s, self._cycle[:, 1])], axis=-1)

    def velocity(self, t):
        s = self._arc(t)
        k = np.clip(np.searchsorted(self._s, s, side="right") - 1, 0, self._s.size - 2)
        d = self._cycle[k + 1] - self._cycle[k]
        return self.speed * d / np.hypot(d[..., 0], d[..., 1])[..., None]

    def max_speed(self, t0, t1):
        return self.speed



class Timetable(Motion):
    """Positions at given times, linearly interpolated; defined from the first to the last
    time (planning outside it is an error)."""

    def __init__(self, times, positions) -> None:
        try:
            t = np.asarray(times, dtype=float)
            p = np.asarray(positions, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInput("Timetable: times must be numbers and positions (x, y) pairs") from None
        if t.ndim != 1 or t.size < 2:
            raise InvalidInput(f"Timetable.times: need at least two times, got {t.size}")
        if p.shape != (t.size, 2):
            raise InvalidInput(
                f"Timetable.positions: need one (x, y) per time, shape ({t.size}, 2), got {p.shape}")
        if not (np.isfinite(t).all() and np.isfinite(p).all()):
            raise InvalidInput("Timetable: times and positions must be finite")
        if not (np.diff(t) > 0).all():
            k = int(np.argmax(np.diff(t) <= 0))
            raise InvalidInput(f"Timetable.times[{k + 1}] = {t[k + 1]!r}: times must increase")
        self.times = t
        self.positions = p
        self._v = np.diff(p, axis=0) / np.diff(t)[:, None]

    def __repr__(self) -> str:
        return f"Timetable(times={self.times.tolist()!r}, positions={self.positions.tolist()!r})"

    def time_span(self):
        return float(self.times[0]), float(self.times[-1])

    def position(self, t):
        t = np.asarray(t, dtype=float)
        return np.stack([np.interp(t, self.times, self.positions[:, 0]),
                         np.interp(t, self.times, self.positions[:, 1])], axis=-1)

    def velocity(self, t):
        t = np.asarray(t, dtype=float)
        k = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0, self._v.shape[0] - 1)
        return self._v[k]

    def max_speed(self, t0, t1):
        lo = max(int(np.searchsorted(self.times, t0, side="right")) - 1, 0)
        hi = min(int(np.searchsorted(self.times, t1, side="left")), self._v.shape[0])
        v = self._v[lo:max(hi, lo + 1)]
        return float(np.max(np.hypot(v[:, 0], v[:, 1])))


class Path(Motion):
    """Any trajectory ``fn(t) -> (x, y)``; the velocity from ``velocity(t)`` when given, else by
    central differences. Its speed bound samples the velocity (give ``max_speed`` when the
    trajectory has features shorter than a hundredth of the planning window)."""

    def __init__(self, fn: Callable, velocity: Callable | None = None,
                 max_speed: float | None = None) -> None:
        if not callable(fn):
            raise InvalidInput(f"Path.fn = {fn!r}: need a callable fn(t) -> (x, y)")
        if velocity is not None and not callable(velocity):
            raise InvalidInput(f"Path.velocity = {velocity!r}: need a callable velocity(t) -> (u, v)")
        self.fn = fn
        self._vel = velocity
        self._max = None if max_speed is None else _number("Path.max_speed", max_speed, positive=True)

    def __repr__(self) -> str:
        return f"Path({getattr(self.fn, '__name__', self.fn)!r})"

    def _call(self, f, t, what):
        t = np.asarray(t, dtype=float)
        out = np.array([np.asarray(f(float(s)), dtype=float) for s in t.ravel()])
        if out.shape != (t.size, 2) or not np.isfinite(out).all():
            raise InvalidInput(f"Path.{what}(t) must return two finite numbers (x, y) for every t; "
                               f"got {out[:1].tolist()!r} for t = {t.ravel()[:1].tolist()}")
        return out.reshape((*t.shape, 2))

    def position(self, t):
        return self._call(self.fn, t, "fn")

    def velocity(self, t):
        if self._vel is not None:
            return self._call(self._vel, t, "velocity")
        t = np.asarray(t, dtype=float)
        d = 1e-6 * np.maximum(1.0, np.abs(t))
        return (self.position(t + d) - self.position(t - d)) / (2 * d)[..., None]

    def max_speed(self, t0, t1):
        if self._max is not None:
            return self._max
        v = self.velocity(np.linspace(t0, t1, 101))
        return float(1.25 * np.max(np.hypot(v[:, 0], v[:, 1])))

"""An obstacle: a rigid shape carried by a motion (Section 3).

``Obstacle(shape, motion)`` occupies ``Ψ(t) = position(t) + shape`` and moves with the
velocity ``V_Ψ(x, t) = motion.velocity(t)`` (a translation). It is a forbidden region: it does
not change the currents; vehicles may not enter it. The level-set solve (Eq. 9–11) freezes the
front's normal motion inside it and carries the front with it; routes are checked against its
exact boundary at the same time (:meth:`Obstacle.clearance_along`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from oceanreach.errors import InvalidInput
from oceanreach.obstacles.motions import ConstantVelocity, Fixed, Motion
from oceanreach.obstacles.shapes import Circle, Shape

__all__ = ["Clearance", "Obstacle", "circle"]


@dataclass(frozen=True, kw_only=True)
class Clearance:
    """The smallest signed distance between a route and an obstacle's boundary at the same
    time (negative: the route is inside), where and when it occurs."""

    obstacle: str
    distance: float
    t: float
    x: float
    y: float

    def summary(self) -> dict:
        return {"obstacle": self.obstacle, "clearance": self.distance, "t": self.t,
                "x": self.x, "y": self.y}


@dataclass(frozen=True, eq=False)
class Obstacle:
    """A forbidden region: ``shape`` (relative to a reference point) moved by ``motion``.

    Parameters
    ----------
    shape : Shape
        :class:`Circle`, :class:`Ellipse` or :class:`Polygon`.
    motion : Motion
        :class:`Fixed` (default: at the origin), :class:`ConstantVelocity`, :class:`Patrol`,
        :class:`Timetable` or :class:`Path`.
    name : str
        Used in messages, summaries and figures.
    """

    shape: Shape
    motion: Motion = field(default_factory=Fixed)
    name: str = "obstacle"

    def __post_init__(self) -> None:
        if not isinstance(self.shape, Shape):
            raise InvalidInput(f"Obstacle {self.name!r}: shape = {self.shape!r} is not a Circle, "
                               "Ellipse or Polygon")
        if not isinstance(self.motion, Motion):
            raise InvalidInput(f"Obstacle {self.name!r}: motion = {self.motion!r} is not a Fixed, "
                               "ConstantVelocity, Patrol, Timetable or Path")

    # ---- kinematics
    def position(self, t) -> np.ndarray:
        return self.motion.position(t)

    def velocity(self, t) -> np.ndarray:
        return self.motion.velocity(t)

    def max_speed(self, t0: float, t1: float) -> float:
        return self.motion.max_speed(t0, t1)

    @property
    def speed_bound(self) -> float | None:
        """A bound of the speed at all times, or None (see :attr:`Motion.speed_bound`)."""
        return self.motion.speed_bound

    def state(self, t: float) -> tuple[float, float, float, float]:
        """Position and velocity at one time, as plain floats ``(x, y, u, v)``."""
        return self.motion.state(t)

    def time_span(self) -> tuple[float, float]:
        return self.motion.time_span()

    @property
    def steady(self) -> bool:
        return self.motion.steady

    def check_span(self, t0: float, t1: float) -> None:
        lo, hi = self.time_span()
        if t0 < lo - 1e-9 * max(1.0, abs(lo)) or t1 > hi + 1e-9 * max(1.0, abs(hi)):
            raise InvalidInput(
                f"obstacle {self.name!r}: its motion is defined for t in [{lo:g}, {hi:g}]; "
                f"planning needs [{t0:g}, {t1:g}] (extend its timetable or lower t_max)")

    # ---- geometry
    def signed_distance(self, x, y, t) -> np.ndarray:
        """Signed distance of points to the boundary at times ``t`` (broadcast with x, y):
        negative inside."""
        x, y, t = np.broadcast_arrays(np.asarray(x, float), np.asarray(y, float), np.asarray(t, float))
        if self.steady:
            c = self.position(0.0)
            return self.shape.signed_distance(x - c[0], y - c[1])
        c = self.position(t)
        return self.shape.signed_distance(x - c[..., 0], y - c[..., 1])

    def contains(self, x, y, t) -> np.ndarray:
        return self.signed_distance(x, y, t) < 0.0

    def outline(self, t: float, n: int = 128) -> np.ndarray:
        """The boundary at time ``t``, (m, 2), closed."""
        return self.shape.outline(n) + self.position(float(t))

    def cells(self, grid, t: float, margin: float = 0.0) -> np.ndarray:
        """The grid cells inside the obstacle at time ``t``: a bool mask (ny, nx), True where
        the cell centre is closer than ``margin`` (a length) to the region (0: inside it)."""
        X, Y = np.meshgrid(grid.xc, grid.yc)
        return self.signed_distance(X, Y, float(t)) < float(margin)

    def kernel(self):
        return self.shape.kernel()

    # ---- routes
    def clearance_along(self, t, xy, *, spacing: float) -> Clearance:
        """Minimum clearance of the polyline ``xy`` (n, 2) traversed at times ``t`` (n,), linear
        between points, with the obstacle at the same time: sampled so that neither the route
        nor the obstacle moves more than ``spacing`` between samples, then refined by golden
        section around the smallest sample."""
        t = np.asarray(t, dtype=float)
        xy = np.asarray(xy, dtype=float)
        if t.size == 0:
            raise InvalidInput("clearance_along: empty route")
        if t.size == 1:
            d = float(self.signed_distance(xy[0, 0], xy[0, 1], t[0]))
            return Clearance(obstacle=self.name, distance=d, t=float(t[0]), x=float(xy[0, 0]),
                             y=float(xy[0, 1]))
        seg = np.hypot(*np.diff(xy, axis=0).T)
        dt = np.diff(t)
        vob = self.max_speed(float(t[0]), float(t[-1]))
        counts = np.maximum(1, np.ceil((seg + vob * dt) / spacing)).astype(int)
        ts = np.concatenate([np.linspace(t[k], t[k + 1], counts[k], endpoint=False)
                             for k in range(dt.size)] + [t[-1:]])

        def at(s):
            s = np.atleast_1d(s)
            return np.interp(s, t, xy[:, 0]), np.interp(s, t, xy[:, 1])

        px, py = at(ts)
        d = self.signed_distance(px, py, ts)
        k = int(np.argmin(d))
        lo, hi = ts[max(k - 1, 0)], ts[min(k + 1, ts.size - 1)]
        g = 0.5 * (np.sqrt(5.0) - 1.0)
        for _ in range(40):  # golden section on the bracket of the smallest sample
            a = hi - g * (hi - lo)
            b = lo + g * (hi - lo)
            da = float(self.signed_distance(*at(a), a)[0])
            db = float(self.signed_distance(*at(b), b)[0])
            if da < db:
                hi = b
            else:
                lo = a
        tm = 0.5 * (lo + hi)
        xm, ym = at(tm)
        dm = float(self.signed_distance(xm, ym, tm)[0])
        if d[k] < dm:
            tm, xm, ym, dm = ts[k], px[k:k + 1], py[k:k + 1], float(d[k])
        return Clearance(obstacle=self.name, distance=dm, t=float(tm), x=float(xm[0]), y=float(ym[0]))


def circle(center, radius: float, velocity=(0.0, 0.0), *, t0: float = 0.0,
           name: str = "obstacle") -> Obstacle:
    """A disc of ``radius`` centred at ``center`` at time ``t0``, moving at ``velocity``."""
    v = np.asarray(velocity, dtype=float)
    motion = Fixed(center) if v.shape == (2,) and not v.any() else ConstantVelocity(center, velocity, t0)
    return Obstacle(Circle(radius), motion, name)

"""Obstacle shapes: circle, ellipse, polygon, in coordinates relative to a reference point.

A shape is rigid; its *motion* (:mod:`oceanreach.obstacles.motions`) places the reference point.
Each shape gives its exact signed distance (negative inside), the radius of a circle about the
reference point that holds it (for bounding boxes), an outline for drawing, and the packed
parameters the level-set kernel evaluates it from (``kind``, ``params``, ``vertices``).
"""

from __future__ import annotations

from abc import ABC, abstractmethod
from dataclasses import dataclass

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["ELLIPSE", "POLYGON", "Circle", "Ellipse", "Polygon", "Shape"]

#: kernel codes of the shape kinds
ELLIPSE = 0
POLYGON = 1


def _positive(where: str, value) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise InvalidInput(f"{where} = {value!r}: need a positive number") from None
    if not (np.isfinite(v) and v > 0.0):
        raise InvalidInput(f"{where} = {value!r}: need a finite number > 0")
    return v


class Shape(ABC):
    """A rigid region around the origin (its reference point)."""

    @abstractmethod
    def signed_distance(self, x, y) -> np.ndarray:
        """Exact signed distance of points ``(x, y)`` (relative to the reference point) to the
        boundary: negative inside, positive outside."""

    @property
    @abstractmethod
    def extent(self) -> float:
        """Radius of a circle about the reference point that contains the shape."""

    @abstractmethod
    def outline(self, n: int = 128) -> np.ndarray:
        """Boundary points, (m, 2), counter-clockwise, closed (first point repeated)."""

    @abstractmethod
    def kernel(self) -> tuple[int, np.ndarray, np.ndarray]:
        """``(kind, params (4,), vertices (m, 2))`` for the compiled mask kernel."""


@dataclass(frozen=True)
class Ellipse(Shape):
    """An ellipse of semi-axes ``a`` (along the direction ``angle``, radians from +x) and ``b``."""

    a: float
    b: float
    angle: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "a", _positive(f"{type(self).__name__}.a", self.a))
        object.__setattr__(self, "b", _positive(f"{type(self).__name__}.b", self.b))
        try:
            angle = float(self.angle)
        except (TypeError, ValueError):
            angle = np.nan
        if not np.isfinite(angle):
            raise InvalidInput(f"Ellipse.angle = {self.angle!r}: need a finite angle in radians")
        object.__setattr__(self, "angle", angle)

    @property
    def extent(self) -> float:
        return max(self.a, self.b)

    def _local(self, x, y):
        c, s = np.cos(self.angle), np.sin(self.angle)
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        return c * x + s * y, -s * x + c * y

    def signed_distance(self, x, y) -> np.ndarray:
        u, v = self._local(x, y)
        if self.a == self.b:
            return np.hypot(u, v) - self.a
        return _ellipse_distance(u, v, self.a, self.b)

    def outline(self, n: int = 128) -> np.ndarray:
        s = np.linspace(0.0, 2 * np.pi, n + 1)
        u, v = self.a * np.cos(s), self.b * np.sin(s)
        c, si = np.cos(self.angle), np.sin(self.angle)
        return np.stack([c * u - si * v, si * u + c * v], axis=1)

    def kernel(self):
        return ELLIPSE, np.array([self.a, self.b, np.cos(self.angle), np.sin(self.angle)]), \
            np.zeros((0, 2))


class Circle(Ellipse):
    """A disc of radius ``radius``."""

    def __init__(self, radius: float) -> None:
        r = _positive("Circle.radius", radius)
        super().__init__(r, r, 0.0)

    @property
    def radius(self) -> float:
        return self.a

    def __repr__(self) -> str:
        return f"Circle(radius={self.a!r})"


def _ellipse_distance(u, v, a, b):
    """Exact signed distance to the ellipse ``(u/a)² + (v/b)² = 1`` (Eberly's method).

    By symmetry the point is taken to the first quadrant, with a ≥ b. The nearest boundary
    point is ``(a² u / (s + a² − b²), b² v / s)`` for the root s of
    ``G(s) = (a u / (s + a² − b²))² + (b v / s)² − 1``, monotone for s > 0 (s = t + b² in
    Eberly's notation: working in s avoids the cancellation of t + b² next to the major axis).
    The root is bracketed by ``[b v, b²]`` inside and ``[b², b² + a |p|]`` outside and found by
    bisection of log s (to round-off). On the major axis (v = 0) the nearest point is the
    vertex (a, 0), or, inside and closer to the centre than ``(a² − b²) / a``, off the axis in
    closed form.
    """
    u = np.abs(np.asarray(u, dtype=float))
    v = np.abs(np.asarray(v, dtype=float))
    u, v = np.broadcast_arrays(u, v)
    if b > a:
        a, b = b, a
        u, v = v, u
    shape = u.shape
    u = u.ravel()
    v = v.ravel()
    inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
    d = np.abs(u - a)  # the axis case at or beyond the evolute's cusp
    off = v > 0.0
    if off.any():
        uo, vo, ino = u[off], v[off], inside[off]
        lo = np.where(ino, b * vo, b * b)
        hi = np.where(ino, b * b, b * b + a * np.hypot(uo, vo))
        c = a * a - b * b
        with np.errstate(under="ignore"):
            for _ in range(100):
                sm = np.sqrt(lo * hi)
                g = (a * uo / (sm + c)) ** 2 + (b * vo / sm) ** 2 - 1.0
                lo = np.where(g > 0.0, sm, lo)
                hi = np.where(g > 0.0, hi, sm)
        sm = np.sqrt(lo * hi)
        d[off] = np.hypot(uo - a * a * uo / (sm + c), vo - b * b * vo / sm)
    axis = ~off & inside & (u < (a * a - b * b) / a)
    if axis.any():
        x0 = a * a * u[axis] / (a * a - b * b)
        y0 = b * np.sqrt(np.clip(1.0 - (x0 / a) ** 2, 0.0, None))
        d[axis] = np.hypot(u[axis] - x0, y0)
    return np.where(inside, -d, d).reshape(shape)


class Polygon(Shape):
    """A simple polygon with ``vertices`` (m, 2), m ≥ 3, relative to the reference point (with
    the default :class:`~oceanreach.obstacles.Fixed` motion at the origin they are absolute)."""

    def __init__(self, vertices) -> None:
        try:
            v = np.asarray(vertices, dtype=float)
        except (TypeError, ValueError):
            raise InvalidInput(f"Polygon.vertices = {vertices!r}: need a list of (x, y) pairs") from None
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise InvalidInput(f"Polygon.vertices: need at least 3 (x, y) pairs, got shape {v.shape}")
        if not np.isfinite(v).all():
            raise InvalidInput("Polygon.vertices: every coordinate must be finite")
        if np.allclose(v[0], v[-1]):
            v = v[:-1]  # a closing vertex repeated
        if v.shape[0] < 3:
            raise InvalidInput(f"Polygon.vertices: need at least 3 distinct vertices, got {v.shape[0]}")
        import shapely

        poly = shapely.Polygon(v)
        if not poly.is_valid or poly.area <= 0.0:
            raise InvalidInput(
                "Polygon.vertices: the polygon must be simple (no self-intersections) and have "
                f"a positive area ({shapely.is_valid_reason(poly)})"
            )
        if not poly.exterior.is_ccw:
            v = v[::-1]
        self.vertices = v.copy()
        self.vertices.setflags(write=False)
        self._poly = shapely.Polygon(v)

    def __repr__(self) -> str:
        return f"Polygon({self.vertices.tolist()!r})"

    @property
    def extent(self) -> float:
        return float(np.max(np.hypot(self.vertices[:, 0], self.vertices[:, 1])))

    def signed_distance(self, x, y) -> np.ndarray:
        import shapely

        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        x, y = np.broadcast_arrays(x, y)
        px, py = x.ravel(), y.ravel()
        a = self.vertices
        b = np.roll(a, -1, axis=0)
        e = b - a
        best = np.full(px.shape, np.inf)
        for k in range(a.shape[0]):  # m edges, vectorised over the points
            wx, wy = px - a[k, 0], py - a[k, 1]
            s = np.clip((wx * e[k, 0] + wy * e[k, 1]) / (e[k] @ e[k]), 0.0, 1.0)
            best = np.minimum(best, np.hypot(wx - s * e[k, 0], wy - s * e[k, 1]))
        inside = shapely.contains_xy(self._poly, px, py)
        return np.where(inside, -best, best).reshape(x.shape)

    def outline(self, n: int = 128) -> np.ndarray:
        return np.vstack([self.vertices, self.vertices[:1]])

    def kernel(self):
        return POLYGON, np.zeros(4), self.vertices.copy()

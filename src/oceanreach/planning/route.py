"""The Route: a time-optimal path with its heading schedule."""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

__all__ = ["Route"]


@dataclass(frozen=True, kw_only=True, eq=False)
class Route:
    """A vehicle's route: positions and headings over time.

    Attributes
    ----------
    t : ndarray, shape (n,)
        Times, increasing from ``t0`` to ``arrival_time``.
    xy : ndarray, shape (n, 2)
        Positions at ``t``.
    heading : ndarray, shape (n,)
        Heading (direction of the vehicle's own velocity relative to the water) at ``t``, in
        radians counter-clockwise from +x.
    speed : float
        The vehicle's speed through the water (its full speed).
    speeds : ndarray, shape (n,), or None
        A speed schedule, for routes that go slower than ``speed`` in places (a formation's
        vehicles that slow down to keep the pattern, Remark 3; a route kept on the front's
        timing, to meet a tidal current when the front did): ``speeds[k]`` is the speed
        through the water from ``t[k]`` to ``t[k + 1]``. None: ``speed`` throughout.
    start, goal : (float, float)
    t0 : float
        Release time.
    arrival_time : float
        Time the vehicle reaches the goal flying the route at its speed (the route's own; at
        least the optimal arrival time). ``info["front_arrival"]``, when the route was
        backtracked from a solve, is the time the front reached the goal: the two agree to the
        solve's accuracy.
    miss_distance : float
        Distance from the goal at ``arrival_time`` of the vehicle simulated open-loop with this
        heading schedule in the flow (Eq. 1); NaN when not simulated.
    unique : bool
        False when the goal lies where two optimal routes meet (a ridge of the arrival-time
        field); this route is then one of the optimal ones.
    clearances : tuple of Clearance
        With obstacles: for each, the smallest distance between the route and the obstacle's
        boundary at the same time, and where and when it occurs.
    name : str
    """

    t: np.ndarray
    xy: np.ndarray
    heading: np.ndarray
    speed: float
    start: tuple[float, float]
    goal: tuple[float, float]
    t0: float
    arrival_time: float
    speeds: np.ndarray | None = None
    miss_distance: float = float("nan")
    unique: bool = True
    clearances: tuple = ()
    name: str = "vehicle"
    info: dict = field(default_factory=dict)

    @property
    def duration(self) -> float:
        """Travel time ``arrival_time - t0``."""
        return float(self.arrival_time - self.t0)

    @property
    def length(self) -> float:
        """Length of the path over ground."""
        return float(np.sum(np.hypot(*np.diff(self.xy, axis=0).T)))

    @property
    def x(self) -> np.ndarray:
        return self.xy[:, 0]

    @property
    def y(self) -> np.ndarray:
        return self.xy[:, 1]

    @cached_property
    def _unit_heading(self) -> tuple[np.ndarray, np.ndarray]:
        return np.cos(self.heading), np.sin(self.heading)

    def heading_at(self, t) -> np.ndarray:
        """Heading at times ``t`` (interpolating the unit heading vector linearly)."""
        cos, sin = self._unit_heading
        return np.arctan2(np.interp(t, self.t, sin), np.interp(t, self.t, cos))

    def speed_at(self, t) -> np.ndarray:
        """Speed through the water at times ``t`` (the schedule's value from the last point
        at or before ``t``)."""
        t = np.asarray(t, dtype=float)
        if self.speeds is None:
            return np.full(t.shape, float(self.speed))
        k = np.clip(np.searchsorted(self.t, t, side="right") - 1, 0, self.t.size - 1)
        return np.asarray(self.speeds, dtype=float)[k]

    def position_at(self, t) -> np.ndarray:
        """Position at times ``t`` (linear between stored points), shape (..., 2)."""
        t = np.asarray(t, dtype=float)
        return np.stack([np.interp(t, self.t, self.xy[:, 0]), np.interp(t, self.t, self.xy[:, 1])], -1)

    def summary(self) -> dict:
        """A JSON-ready summary of this route."""
        return {
            "name": self.name,
            "start": [float(v) for v in self.start],
            "goal": [float(v) for v in self.goal],
            "speed": float(self.speed),
            **({"min_speed": float(np.min(self.speeds))} if self.speeds is not None else {}),
            "t0": float(self.t0),
            "arrival_time": float(self.arrival_time),
            **({"front_arrival_time": float(self.info["front_arrival"])}
               if "front_arrival" in self.info else {}),
            "duration": self.duration,
            "length": self.length,
            "miss_distance": float(self.miss_distance),
            **({"flight": self.info["flight"]} if "flight" in self.info else {}),
            "unique": bool(self.unique),
            **({"clearances": [c.summary() for c in self.clearances]} if self.clearances else {}),
        }

    def to_dataframe(self):
        """The stored points as a ``pandas.DataFrame``: ``t``, ``x``, ``y``, ``heading``
        (radians from +x) and ``speed`` (through the water, from each point on)."""
        import pandas as pd

        return pd.DataFrame({"t": self.t, "x": self.xy[:, 0], "y": self.xy[:, 1], "heading": self.heading,
                             "speed": self.speed_at(self.t)})

    def __repr__(self) -> str:
        return (
            f"Route({self.name!r}, start={self.start}, goal={self.goal}, t0={self.t0:g}, "
            f"arrival_time={self.arrival_time:.6g}, length={self.length:.6g}, n={self.t.size})"
        )

    def _repr_html_(self) -> str:
        from oceanreach.io.html import table

        flight = self.info.get("flight") or {}
        rows = [("start", self.start), ("goal", self.goal), ("release t0", f"{self.t0:.6g}"),
                ("arrival time", f"{self.arrival_time:.6g}"),
                ("duration", f"{self.arrival_time - self.t0:.6g}"), ("length", f"{self.length:.6g}"),
                ("speed", f"{self.speed:g}"), ("points", self.t.size)]
        if np.isfinite(self.miss_distance):
            rows.append(("miss distance (heading schedule flown)", f"{self.miss_distance:.3g}"))
        if "max_speed_ratio" in flight:
            rows.append(("largest speed through the water / F", f"{flight['max_speed_ratio']:.4g}"))
        return table(f"Route {self.name!r}", rows)

"""Results of the forward solve: the start disc and the arrival-time field."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from oceanreach.flows.base import Flow
from oceanreach.grid import Grid

__all__ = ["ReachResult", "StartDisc"]


@dataclass(frozen=True, kw_only=True)
class StartDisc:
    """The small-time reachable set of a point start: at ``t0 + tau`` the disc of radius
    ``radius = F tau`` around ``centre``, the start drifted by the flow.

    Inside it the vehicle's displacement is ``V̄ τ + F τ ĥ`` with the mean drift
    ``V̄ = (centre − start) / tau``, exact for a current uniform in space.
    """

    start: tuple[float, float]
    centre: tuple[float, float]
    radius: float
    tau: float
    t0: float
    speed: float

    @property
    def drift(self) -> np.ndarray:
        return (np.asarray(self.centre) - np.asarray(self.start)) / self.tau

    def arrival(self, x, y) -> np.ndarray:
        """First arrival time at points inside the disc: the least τ ≥ 0 with
        ``|d − V̄ τ| = F τ``, ``d = x − start``."""
        vx, vy = self.drift
        dxs = np.asarray(x, dtype=float) - self.start[0]
        dys = np.asarray(y, dtype=float) - self.start[1]
        F = self.speed
        a = vx * vx + vy * vy - F * F
        b = dxs * vx + dys * vy
        c = dxs * dxs + dys * dys
        if abs(a) < 1e-12 * F * F:
            tau = np.where(b > 0, c / np.where(b > 0, 2 * b, 1.0), 0.0)
        else:
            disc = np.sqrt(np.maximum(b * b - a * c, 0.0))
            r1 = (b - disc) / a
            r2 = (b + disc) / a
            big = np.inf
            r1 = np.where(r1 >= 0, r1, big)
            r2 = np.where(r2 >= 0, r2, big)
            tau = np.minimum(r1, r2)
            tau = np.where(np.isfinite(tau), tau, 0.0)
        return self.t0 + np.clip(tau, 0.0, self.tau)

    def heading(self, x, y, t) -> float:
        """Optimal heading (radians) to reach (x, y) at time t from inside the disc."""
        tau = max(t - self.t0, 1e-300)
        vx, vy = self.drift
        return float(np.arctan2(y - self.start[1] - vy * tau, x - self.start[0] - vx * tau))


@dataclass(frozen=True, kw_only=True, eq=False)
class ReachResult:
    """The forward solve: arrival times on the grid, goal arrival times and statistics."""

    grid: Grid
    flow: Flow
    start: tuple[float, float]
    speed: float
    t0: float
    t_end: float
    arrival: np.ndarray  # (ny, nx), NaN where never reached
    goals: list
    goal_times: list
    disc: StartDisc
    settings: object
    stats: dict = field(default_factory=dict)

    @property
    def arrival_time(self):
        """The arrival-time field as an ``xarray.DataArray`` (dims y, x)."""
        import xarray as xr

        return xr.DataArray(
            self.arrival,
            dims=("y", "x"),
            coords={"x": ("x", self.grid.xc), "y": ("y", self.grid.yc)},
            name="arrival_time",
            attrs={
                "long_name": "first arrival time of the reachability front",
                "units": getattr(self.flow, "time_units", "time unit of the flow"),
                "t0": self.t0,
                "speed": self.speed,
                "start_x": self.start[0],
                "start_y": self.start[1],
                "note": "NaN where the front never arrived (land, or not reached by t_end)",
            },
        )

    def fronts(self, times) -> list[list[np.ndarray]]:
        """Reachability fronts ``T(x) = t`` for each requested time: lists of (n, 2) polylines."""
        import contourpy

        T = self.arrival.copy()
        unreached = ~np.isfinite(T) & self.grid.water
        T[unreached] = self.t_end + 1.0
        mask = ~self.grid.water
        gen = contourpy.contour_generator(
            x=self.grid.xc, y=self.grid.yc, z=np.ma.masked_array(T, mask=mask),
            line_type=contourpy.LineType.Separate,
        )
        out = []
        for t in np.atleast_1d(times):
            if t > self.t_end:
                raise ValueError(f"time {t:g} is after the end of the solve ({self.t_end:g})")
            out.append([np.asarray(line) for line in gen.lines(float(t))])
        return out

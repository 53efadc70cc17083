"""Results of the forward solve: the arrival-time field, goal times, statistics."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.start import StartFront

__all__ = ["ReachResult"]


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
    disc: StartFront  # the exact small-time front the solve started from
    settings: object
    obstacles: tuple = ()  # the obstacles the front avoided
    history: object = None  # φ(x, t) snapshots (levelset.history.History) among moving obstacles
    stats: dict = field(default_factory=dict)
    #: fields derived from ``arrival`` for the backtracking, kept for the next route from the
    #: same solve (:func:`oceanreach.planning.backtrack.backtrack`)
    derived: dict = field(default_factory=dict, repr=False)

    def __repr__(self) -> str:
        reached = np.isfinite(self.arrival) & self.grid.water
        times = ", ".join("unreached" if t is None or not np.isfinite(t) else f"{t:.6g}"
                          for t in self.goal_times)
        start = tuple(float(v) for v in self.start)
        return (f"ReachResult({self.grid.nx}×{self.grid.ny} cells, start={start}, "
                f"speed={self.speed:g}, t0={self.t0:g}, t_end={self.t_end:.6g}, reached "
                f"{100.0 * reached.sum() / max(int(self.grid.water.sum()), 1):.0f} % of the water, "
                f"goal times [{times}])")

    def _repr_html_(self) -> str:
        from oceanreach.io.html import table

        reached = np.isfinite(self.arrival) & self.grid.water
        rows = [("grid", f"{self.grid.nx} × {self.grid.ny} cells"),
                ("start", tuple(float(v) for v in self.start)), ("speed", f"{self.speed:g}"),
                ("t0", f"{self.t0:g}"), ("t_end", f"{self.t_end:.6g}"),
                ("water reached", f"{100.0 * reached.sum() / max(int(self.grid.water.sum()), 1):.1f} %")]
        rows += [(f"goal {tuple(float(v) for v in g)}",
                  "unreached" if t is None or not np.isfinite(t) else f"arrives at {t:.6g}")
                 for g, t in zip(self.goals, self.goal_times, strict=True)]
        return table("ReachResult", rows)

    def to_xarray(self):
        """The arrival-time field and six fronts as a CF-1.8 ``xarray.Dataset`` (what
        ``reach.nc`` holds for one solve, see :func:`oceanreach.io.outputs.reach_dataset`)."""
        from oceanreach.io.outputs import reach_dataset

        return reach_dataset([{"label": "solve", "result": self, "vehicles": [],
                               "obstacles": bool(self.obstacles)}])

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

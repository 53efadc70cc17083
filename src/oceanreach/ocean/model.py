"""The ocean model: grid + boundaries + physics + numerics -> a run as an xarray Dataset.

>>> grid = Grid(x=(0, 1), y=(0, 1), shape=(32, 32))
>>> model = OceanModel(grid=grid, boundaries=Boundaries(north=Boundary(wall_speed=1.0)),
...                    physics=Physics(re=100.0))
>>> ds = model.run(10.0, save_every=1.0)      # u, v, p at cell centres, dims (time, y, x)
"""

from __future__ import annotations

import math
from dataclasses import asdict

import numpy as np
import xarray as xr

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean.boundaries import SIDES, Boundaries
from oceanreach.ocean.parameters import Numerics, Physics
from oceanreach.ocean.projection import divergence
from oceanreach.ocean.stepper import State, Stepper
from oceanreach.ocean.timestep import stable_dt

__all__ = ["OceanModel", "centred"]


def centred(grid: Grid, state: State) -> dict[str, np.ndarray]:
    """``u``, ``v``, ``p`` at the cell centres, shape (ny, nx), NaN on land."""
    u = 0.5 * (state.u[:, :-1] + state.u[:, 1:])
    v = 0.5 * (state.v[:-1] + state.v[1:])
    return {name: np.where(grid.water, a, np.nan) for name, a in (("u", u), ("v", v), ("p", state.p))}


def _boundary_speed(grid: Grid, boundaries: Boundaries) -> float:
    speed = 0.0
    for side in SIDES:
        b = getattr(boundaries, side)
        s = grid.yc if side in ("west", "east") else grid.xc
        inflow = np.abs(b.inflow_speed(s)) + np.abs(b.modulated_speed(s))  # |modulation| <= 1
        speed = max(speed, abs(b.wall_speed), float(np.max(inflow, initial=0.0)))
    return speed


def _check_balance(grid: Grid, boundaries: Boundaries) -> None:
    """A domain without outflow must receive as much water as it loses (incompressibility)."""
    if boundaries.has_outflow:
        return
    b = boundaries
    for part in ("inflow_speed", "modulated_speed"):  # each must balance for all t
        net = (np.sum(getattr(b.west, part)(grid.yc)[grid.water[:, 0]]) * grid.dy
               + np.sum(getattr(b.east, part)(grid.yc)[grid.water[:, -1]]) * grid.dy
               + np.sum(getattr(b.south, part)(grid.xc)[grid.water[0]]) * grid.dx
               + np.sum(getattr(b.north, part)(grid.xc)[grid.water[-1]]) * grid.dx)
        if abs(net) > 1e-12 * max(1.0, _boundary_speed(grid, b)):
            what = "net inflow" if part == "inflow_speed" else "net modulated inflow"
            raise InvalidInput(
                f"Boundaries: {what} {net:g} into a domain with no outflow side; an "
                "incompressible flow needs zero net inflow or an 'outflow' side"
            )


class OceanModel:
    """The embedded 2-D Navier–Stokes ocean model of Eq. (23) on a C-grid.

    Parameters
    ----------
    grid : oceanreach.Grid
        Cells of the rectangle (``shape = (nx, ny)``, at least 4 each), optional land mask.
    boundaries : Boundaries
        One condition per side.
    physics : Physics
        Re, Coriolis beta-plane, wind stress.
    numerics : Numerics, optional
        Time step (fixed, or from the stability limits at the velocity scale).
    u, v : ndarray, optional
        Initial faces, shapes (ny, nx + 1) and (ny + 1, nx); rest by default. Projected to be
        divergence-free; boundary values are imposed.

    Attributes
    ----------
    stepper : Stepper
        The operators, factorised once at construction.
    state : State
        The current state; :meth:`run` advances it.
    """

    def __init__(self, *, grid: Grid, boundaries: Boundaries, physics: Physics,
                 numerics: Numerics | None = None, u: np.ndarray | None = None,
                 v: np.ndarray | None = None) -> None:
        if not isinstance(grid, Grid):
            raise InvalidInput(f"OceanModel.grid = {grid!r}: must be an oceanreach.Grid")
        for name, value, cls in (("boundaries", boundaries, Boundaries), ("physics", physics, Physics)):
            if not isinstance(value, cls):
                raise InvalidInput(f"OceanModel.{name} = {value!r}: must be a {cls.__name__}")
        for name, value, shape in (("u", u, (grid.ny, grid.nx + 1)), ("v", v, (grid.ny + 1, grid.nx))):
            if value is not None and np.shape(value) != shape:
                raise InvalidInput(f"OceanModel.{name} has shape {np.shape(value)}; need {shape}")
        numerics = Numerics() if numerics is None else numerics
        _check_balance(grid, boundaries)
        scale = numerics.velocity_scale
        if scale is None:
            initial = max(float(np.max(np.abs(a), initial=0.0)) for a in (u, v) if a is not None) \
                if (u is not None or v is not None) else 0.0
            scale = max(_boundary_speed(grid, boundaries), initial)
        self.grid, self.boundaries, self.physics, self.numerics = grid, boundaries, physics, numerics
        self.velocity_scale = scale
        self.dt = stable_dt(grid, physics, numerics, scale)
        self.stepper = Stepper.build(grid, boundaries, physics, self.dt)
        self.state = self.stepper.initial_state(u, v)

    def attrs(self) -> dict:
        """Model parameters for ``Dataset.attrs`` (netCDF-safe scalars and strings)."""
        phys = {k: v for k, v in asdict(self.physics).items() if k != "wind_stress"}
        out = {f"physics_{k}": float(v) for k, v in phys.items()}
        # a name, not repr(): the repr of a function holds its memory address, which would
        # change the attrs (and the cache keys built from them) from one run to the next
        ws = self.physics.wind_stress
        out["physics_wind_stress"] = "none" if ws is None else (
            f"{getattr(ws, '__module__', '')}.{getattr(ws, '__qualname__', type(ws).__name__)}")
        for side in SIDES:
            b = getattr(self.boundaries, side)
            out[f"boundary_{side}"] = b.kind
            out[f"boundary_{side}_wall_speed"] = float(b.wall_speed)
        g = self.boundaries.modulation
        if g is not None:  # only then, so that the attrs of steady runs are unchanged
            out["boundary_modulation"] = (
                f"{getattr(g, '__module__', '')}.{getattr(g, '__qualname__', type(g).__name__)}")
        out.update(dt=self.dt, velocity_scale=float(self.velocity_scale), cfl=float(self.numerics.cfl),
                   time_scheme="AB2 explicit (advection, Coriolis, wind) + backward Euler diffusion "
                               "+ incremental projection",
                   advection="TVD, MC limiter", diffusion="second-order central",
                   nondimensional="true")
        return out

    def work(self, t_end: float, save_every: float | None = None) -> tuple[int, int, float]:
        """What :meth:`run` to ``t_end`` would do: ``(steps, snapshots, bytes)``, the bytes
        those snapshots of ``u``, ``v``, ``p`` take in memory (float64)."""
        steps = max(0, math.ceil((t_end - self.state.t) / self.dt - 1e-9))
        every = steps if save_every is None else max(1, round(save_every / self.dt))
        snapshots = 1 + (steps // max(every, 1) + (steps % max(every, 1) != 0) if steps else 0)
        return steps, snapshots, 3.0 * 8.0 * snapshots * self.grid.nx * self.grid.ny

    def run(self, t_end: float, save_every: float | None = None, *, progress=None) -> xr.Dataset:
        """Advance the model to ``t_end`` and return the saved snapshots; ``progress(k, n)``,
        if given, is called about a hundred times over the ``n`` steps.

        Parameters
        ----------
        t_end : float
            End time (model time units). The run takes ``ceil((t_end - t) / dt)`` steps of the
            fixed ``dt``, so it may end up to one step past ``t_end`` (see ``time``).
        save_every : float, optional
            Interval between snapshots, rounded to a whole number of steps (at least one).
            None: only the initial and final states.

        Returns
        -------
        xarray.Dataset
            ``u``, ``v``, ``p`` at cell centres, dims ``(time, y, x)``; ``div_max``, the largest
            cell divergence, dims ``(time,)``; parameters in ``attrs``.
        """
        if not np.isfinite(t_end) or t_end < self.state.t:
            raise InvalidInput(f"run t_end = {t_end!r}: must be finite and >= t = {self.state.t:g}")
        if save_every is not None and not (np.isfinite(save_every) and save_every > 0):
            raise InvalidInput(f"run save_every = {save_every!r}: must be a finite number > 0")
        n_steps = max(0, math.ceil((t_end - self.state.t) / self.dt - 1e-9))
        every = n_steps if save_every is None else max(1, round(save_every / self.dt))
        snapshots = [self.state]
        tick = max(1, n_steps // 100)
        for k in range(1, n_steps + 1):
            self.state = self.stepper.advance(self.state)
            if k % max(every, 1) == 0 or k == n_steps:
                snapshots.append(self.state)
            if progress is not None and (k % tick == 0 or k == n_steps):
                progress(k, n_steps)
        return self._dataset(snapshots)

    def _dataset(self, snapshots: list[State]) -> xr.Dataset:
        grid = self.grid
        fields = [centred(grid, s) for s in snapshots]
        meta = {"u": ("eastward velocity", "1"), "v": ("northward velocity", "1"),
                "p": ("kinematic pressure (up to a constant in closed basins)", "1")}
        data = {name: (("time", "y", "x"), np.stack([f[name] for f in fields]),
                       {"long_name": meta[name][0], "units": meta[name][1]}) for name in meta}
        div = [float(np.max(np.abs(divergence(grid, s.u, s.v)))) for s in snapshots]
        data["div_max"] = ("time", np.array(div), {"long_name": "max |cell divergence|", "units": "1"})
        coords = {
            "x": ("x", grid.xc, {"long_name": "x of cell centres", "units": "1"}),
            "y": ("y", grid.yc, {"long_name": "y of cell centres", "units": "1"}),
            "time": ("time", np.array([s.t for s in snapshots]),
                     {"long_name": "time (nondimensional)", "units": "1"}),
        }
        return xr.Dataset(data, coords=coords, attrs=self.attrs())

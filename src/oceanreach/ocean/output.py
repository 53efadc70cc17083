"""A model run's Dataset as a planner flow, and as a NetCDF file written atomically.

>>> import oceanreach as orc
>>> from oceanreach.ocean import cavity
>>> from oceanreach.ocean.output import to_flow, write_netcdf
>>> ds = cavity(re=100.0, n=16).run(2.0, save_every=0.25)
>>> flow = to_flow(ds)                          # GriddedFlow over the whole unit square
>>> route = orc.plan(flow, orc.Grid(x=(0, 1), y=(0, 1), shape=(32, 32)),
...                  start=(0.3, 0.3), goal=(0.7, 0.7), speed=2.0)
>>> write_netcdf(ds, "runs/cavity.nc")          # read back with read_netcdf
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import xarray as xr

from oceanreach.errors import InvalidInput
from oceanreach.files import atomic_path
from oceanreach.flows.gridded import GriddedFlow
from oceanreach.ocean.boundaries import KINDS, SIDES

__all__ = ["read_netcdf", "to_flow", "with_walls", "write_netcdf"]

# CF convention the model's attrs follow (units, long_name on every variable).
CONVENTIONS = "CF-1.8"


def _boundary(ds: xr.Dataset, side: str) -> tuple[str, float]:
    kind = ds.attrs.get(f"boundary_{side}")
    if kind not in KINDS:
        raise InvalidInput(
            f"dataset attrs['boundary_{side}'] = {kind!r}: need one of {', '.join(KINDS)} (a run "
            "of OceanModel sets it); for other data pass walls=False"
        )
    return str(kind), float(ds.attrs.get(f"boundary_{side}_wall_speed", 0.0))


def _spacing(c: np.ndarray, name: str) -> float:
    d = np.diff(c)
    if c.size < 2 or not np.allclose(d, d[0], rtol=1e-9, atol=0.0) or d[0] <= 0:
        raise InvalidInput(f"coordinate {name!r}: need uniform, increasing cell centres (a model run)")
    return float(d[0])


def with_walls(ds: xr.Dataset) -> xr.Dataset:
    """``u`` and ``v`` extended from the cell centres to the sides of the domain.

    The model stores velocities at cell centres, half a cell inside the walls; a planning grid
    over the same rectangle samples the flow on its cell faces, the outermost of which lie on the
    walls. One line of values is added on each side, from the side's boundary condition
    (``attrs['boundary_<side>']``):

    - ``noslip``: normal 0, tangential ``wall_speed``;
    - ``freeslip``: normal 0, tangential copied from the first cell (zero normal gradient);
    - ``inflow``/``outflow``: both copied from the first cell (the profile is not stored).

    Corners take the value of the south/north side (they are singular for a moving lid).

    Parameters
    ----------
    ds : xarray.Dataset
        A run of :meth:`OceanModel.run`: ``u``, ``v`` on ``(time, y, x)`` or ``(y, x)``, uniform
        cell-centre coordinates, the boundary attrs.

    Returns
    -------
    xarray.Dataset
        ``u`` and ``v`` on ``nx + 2`` by ``ny + 2`` points, coordinates running from wall to
        wall; the attrs of ``ds`` and of its variables.
    """
    for name in ("u", "v"):
        if name not in ds.data_vars:
            raise InvalidInput(f"dataset has no variable {name!r}; it has {sorted(map(str, ds.data_vars))}")
    x, y = ds["x"].values.astype(float), ds["y"].values.astype(float)
    hx, hy = _spacing(x, "x"), _spacing(y, "y")
    sides = {side: _boundary(ds, side) for side in SIDES}
    u = ds["u"].transpose(..., "y", "x").values
    v = ds["v"].transpose(..., "y", "x").values
    u = np.concatenate([u[..., :1], u, u[..., -1:]], axis=-1)
    v = np.concatenate([v[..., :1], v, v[..., -1:]], axis=-1)
    for side, col in (("west", 0), ("east", -1)):
        kind, wall_speed = sides[side]
        if kind in ("noslip", "freeslip"):
            u[..., col] = 0.0
        if kind == "noslip":
            v[..., col] = wall_speed
        elif kind == "inflow":
            v[..., col] = 0.0
    u = np.concatenate([u[..., :1, :], u, u[..., -1:, :]], axis=-2)
    v = np.concatenate([v[..., :1, :], v, v[..., -1:, :]], axis=-2)
    for side, row in (("south", 0), ("north", -1)):
        kind, wall_speed = sides[side]
        if kind in ("noslip", "freeslip"):
            v[..., row, :] = 0.0
        if kind == "noslip":
            u[..., row, :] = wall_speed
        elif kind == "inflow":
            u[..., row, :] = 0.0
    xw = np.concatenate([[x[0] - hx / 2], x, [x[-1] + hx / 2]])
    yw = np.concatenate([[y[0] - hy / 2], y, [y[-1] + hy / 2]])
    dims = (*[d for d in ds["u"].dims if d not in ("y", "x")], "y", "x")
    coords = {"x": ("x", xw, ds["x"].attrs), "y": ("y", yw, ds["y"].attrs)}
    if "time" in dims:
        coords["time"] = ds["time"]
    data = {name: (dims, a, ds[name].attrs) for name, a in (("u", u), ("v", v))}
    return xr.Dataset(data, coords=coords, attrs=ds.attrs)


def to_flow(ds: xr.Dataset, *, walls: bool = True) -> GriddedFlow:
    """A run of the ocean model as a :class:`~oceanreach.flows.GriddedFlow`.

    Parameters
    ----------
    ds : xarray.Dataset
        ``u``, ``v`` at cell centres on ``(time, y, x)`` (:meth:`OceanModel.run`), or read back
        with :func:`read_netcdf`.
    walls : bool
        Extend the velocities to the sides of the domain with the boundary conditions
        (:func:`with_walls`), so that a planning grid over the model's rectangle (any number of
        cells) lies inside the flow. False: the flow covers the cell centres only.

    Returns
    -------
    GriddedFlow
        Bilinear in space, linear in time between the saved snapshots; its time span is that
        of the run (plan with ``t0`` inside it).
    """
    if not isinstance(ds, xr.Dataset):
        raise InvalidInput(f"to_flow(ds={type(ds).__name__}): ds must be an xarray.Dataset")
    return GriddedFlow(with_walls(ds) if walls else ds)


def write_netcdf(ds: xr.Dataset, path: str | os.PathLike) -> Path:
    """Write ``ds`` to the NetCDF file ``path`` atomically.

    The file is written beside ``path`` under a temporary name and moved onto ``path`` in one
    step (``os.replace``): a crash leaves no half-written file, and an older file at ``path``
    stays intact. Parent folders are created. ``Conventions = "CF-1.8"`` is added to the global
    attrs when absent; the model's variables already carry ``units`` and ``long_name``.

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    if not isinstance(ds, xr.Dataset):
        raise InvalidInput(f"write_netcdf(ds={type(ds).__name__}): ds must be an xarray.Dataset")
    for key, value in ds.attrs.items():
        if not isinstance(value, str | int | float | np.number | np.ndarray) or isinstance(value, bool):
            raise InvalidInput(
                f"dataset attrs[{key!r}] = {value!r}: NetCDF attributes must be strings or numbers"
            )
    path = Path(path)
    out = ds.copy(deep=False)
    out.attrs = {"Conventions": CONVENTIONS, **ds.attrs}
    with atomic_path(path) as tmp:
        out.to_netcdf(tmp, format="NETCDF4")
    return path


def read_netcdf(path: str | os.PathLike) -> xr.Dataset:
    """Load a file written by :func:`write_netcdf` into memory (the file is closed again)."""
    with xr.open_dataset(path) as ds:
        return ds.load()

"""Small generated ocean-current files in the layouts users bring, for the tests.

Each writer evaluates an :class:`Analytic` field on its grid and writes a NetCDF file of at most a few
hundred kB::

    u(t, z, lat, lon) = U(t, lat, lon) p_u(z),   U = a + b (lon - lon0) + c (lat - lat0) + d t

(likewise ``v`` with ``V`` and ``p_v``), ``t`` in days since ``t0``, ``lon`` in [-180, 180). The
profiles ``p`` hold one value per level and are constant on its layer, so the thickness-weighted depth
mean is ``U sum_k h_k p_k / sum_k h_k`` over the wet layers: tests derive it by hand. Below 400 m the
profiles take values far from the others, so a level that should weigh nothing shows. Land (a box) is
NaN at every level; elsewhere a level is wet when its centre lies above the sea floor, which is deep
except in a shallow box. The parameters are written into the file's attributes.
"""

from __future__ import annotations

import os
from dataclasses import asdict, dataclass
from pathlib import Path

import numpy as np
import xarray as xr

from oceanreach.files import atomic_path


def _wrap(lon):
    # longitudes in [-180, 180), those already there kept bit for bit (the files' own convention,
    # written here independently of the reader under test)
    lon = np.asarray(lon, dtype=float)
    return np.where((lon >= -180.0) & (lon < 180.0), lon, (lon + 180.0) % 360.0 - 180.0)

__all__ = [
    "CF",
    "CMEMS",
    "HYCOM",
    "Analytic",
    "write_cf_like",
    "write_cmems_like",
    "write_hycom_like",
]

#: m. Copernicus-Marine-like level centres: the layer edges (halfway between) are 0, 10, 22.5, 45,
#: 80, 125, 200, 300, 400, 525, 675, so 400 m is an edge.
CMEMS_LEVELS = (5.0, 15.0, 30.0, 60.0, 100.0, 150.0, 250.0, 350.0, 450.0, 600.0)
#: m. HYCOM-like levels, 400 m being one of them (as in GOFS 3.1): edges 0, 5, 15, 35, 75, 150, 250,
#: 350, 450, 750, 1250.
HYCOM_LEVELS = (0.0, 10.0, 20.0, 50.0, 100.0, 200.0, 300.0, 400.0, 500.0, 1000.0)
PROFILE_U = (1.0, 0.8, 0.6, 0.5, 0.4, 0.3, 0.2, 0.1, -3.0, -3.0)
PROFILE_V = (0.5, 0.5, 0.4, 0.4, 0.3, 0.2, 0.1, 0.0, 2.0, 2.0)


@dataclass(frozen=True, kw_only=True)
class Analytic:
    """A current ``U(t, lat, lon) p(z)`` with a land box and a shallow box (see the module docstring).

    Attributes
    ----------
    levels : tuple of float
        Level centres, m, positive down.
    profile_u, profile_v : tuple of float
        Dimensionless factor of each level.
    coef_u, coef_v : (a, b, c, d)
        m/s, m/s per degree of lon, m/s per degree of lat, m/s per day.
    lon0, lat0 : float
        Degrees; ``lon0`` in [-180, 180).
    t0 : str
        ISO date of ``t = 0`` (UTC).
    land, shallow : (west, east, south, north)
        Degrees, lon in [-180, 180); boxes with bounds included.
    shallow_floor, deep_floor : float
        Sea-floor depth in the shallow box and elsewhere, m.
    """

    levels: tuple[float, ...]
    profile_u: tuple[float, ...] = PROFILE_U
    profile_v: tuple[float, ...] = PROFILE_V
    coef_u: tuple[float, float, float, float]
    coef_v: tuple[float, float, float, float]
    lon0: float
    lat0: float
    t0: str = "2024-03-01"
    land: tuple[float, float, float, float]
    shallow: tuple[float, float, float, float]
    shallow_floor: float
    deep_floor: float = 5000.0

    def days(self, time) -> np.ndarray:
        """Days since ``t0`` of datetime64 ``time``."""
        return (np.asarray(time, dtype="datetime64[ns]") - np.datetime64(self.t0)) / np.timedelta64(1, "D")

    def horizontal(self, lon, lat, time) -> tuple[np.ndarray, np.ndarray]:
        """``U``, ``V`` (m/s) at broadcastable ``lon``, ``lat`` (degrees) and datetime64 ``time``."""
        dlon = _wrap(lon) - self.lon0
        dlat = np.asarray(lat, dtype=float) - self.lat0
        t = self.days(time)
        return tuple(a + b * dlon + c * dlat + d * t for a, b, c, d in (self.coef_u, self.coef_v))

    def floor(self, lon, lat) -> np.ndarray:
        """Sea-floor depth (m) at broadcastable ``lon``, ``lat``; 0 on land."""
        lon, lat = _wrap(lon), np.asarray(lat, dtype=float)

        def inside(box):
            west, east, south, north = box
            return (lon >= west) & (lon <= east) & (lat >= south) & (lat <= north)

        floor = np.where(inside(self.shallow), self.shallow_floor, self.deep_floor)
        return np.where(inside(self.land), 0.0, floor)

    def fields(self, lon, lat, time) -> tuple[np.ndarray, np.ndarray]:
        """``u``, ``v`` (m/s) on ``(time, depth, lat, lon)`` from 1-D coordinates; NaN below the floor."""
        lon2, lat2 = np.meshgrid(lon, lat)
        big_u, big_v = self.horizontal(lon2[None], lat2[None], np.asarray(time)[:, None, None])
        wet = np.asarray(self.levels)[:, None, None] < self.floor(lon2, lat2)[None]
        out = []
        for big, profile in ((big_u, self.profile_u), (big_v, self.profile_v)):
            p = np.asarray(profile)[None, :, None, None]
            out.append(np.where(wet[None], big[:, None] * p, np.nan))
        return out[0], out[1]

    def attrs(self) -> dict:
        """The parameters as NetCDF attributes."""
        out = {
            f"analytic_{k}": (np.asarray(v, dtype=float) if k != "t0" else v) for k, v in asdict(self).items()
        }
        out["analytic"] = (
            "u = (a + b (lon - lon0) + c (lat - lat0) + d t) profile_u(level), t in days since t0, "
            "(a, b, c, d) = analytic_coef_u; likewise v; NaN on the land box and where level >= floor"
        )
        return out


CMEMS = Analytic(
    levels=CMEMS_LEVELS,
    coef_u=(0.3, 0.02, -0.01, 0.05),
    coef_v=(-0.2, 0.01, 0.03, -0.04),
    lon0=121.0,
    lat0=10.0,
    land=(119.5, 120.0, 9.0, 9.5),
    shallow=(122.5, 123.0, 11.0, 11.5),
    shallow_floor=110.0,
)
#: Coefficients are multiples of 0.01 and the grid steps 1 degree and 3 h (0.125 day), so u, v are
#: multiples of 0.001 m/s and survive HYCOM's int16 packing (scale_factor 0.001) exactly.
HYCOM = Analytic(
    levels=HYCOM_LEVELS,
    coef_u=(0.3, 0.01, -0.02, 0.08),
    coef_v=(-0.2, 0.02, 0.01, -0.08),
    lon0=-120.0,
    lat0=35.0,
    land=(-126.0, -124.0, 33.0, 34.0),
    shallow=(-116.0, -114.0, 37.0, 38.0),
    shallow_floor=250.0,
)
CF = Analytic(
    levels=CMEMS_LEVELS,
    coef_u=(0.25, -0.01, 0.02, 0.1),
    coef_v=(0.1, 0.02, -0.01, 0.05),
    lon0=-15.0,
    lat0=45.0,
    land=(-18.0, -17.0, 41.0, 42.0),
    shallow=(-12.0, -11.0, 47.0, 48.0),
    shallow_floor=110.0,
)


def _times(field, times, step, n):
    if times is None:
        return np.datetime64(field.t0, "ns") + np.arange(n) * np.timedelta64(step, "h")
    return np.asarray(times, dtype="datetime64[ns]")


def _write(ds, path, encoding):
    path = Path(path)
    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, encoding=encoding)
    return path


def _axis(standard_name, units, **extra):
    return {"standard_name": standard_name, "long_name": standard_name, "units": units, **extra}


def write_cmems_like(
    path: str | os.PathLike, *, lon=None, lat=None, times=None, static_path: str | os.PathLike | None = None
) -> Path:
    """Write a Copernicus-Marine-like file: ``uo``, ``vo`` (m s-1, float32) on (time, depth, latitude,
    longitude), daily records, :data:`CMEMS_LEVELS`, the field :data:`CMEMS`.

    Parameters
    ----------
    path : path
        The file to write.
    lon, lat : array_like, optional
        Degrees; default 118 to 125 by 0.25 (29) and 8 to 13 by 0.25 (21).
    times : array_like of datetime64, optional
        Default 6 daily records from ``CMEMS.t0``.
    static_path : path, optional
        Also write the static file with ``deptho`` (sea-floor depth, m; NaN on land) there.

    Returns
    -------
    pathlib.Path
    """
    lon = np.arange(118.0, 125.001, 0.25) if lon is None else np.asarray(lon, dtype=float)
    lat = np.arange(8.0, 13.001, 0.25) if lat is None else np.asarray(lat, dtype=float)
    time = _times(CMEMS, times, 24, 6)
    u, v = CMEMS.fields(lon, lat, time)
    dims = ("time", "depth", "latitude", "longitude")
    coords = {
        "time": ("time", time, {"standard_name": "time", "axis": "T"}),
        "depth": ("depth", np.asarray(CMEMS.levels), _axis("depth", "m", positive="down", axis="Z")),
        "latitude": ("latitude", lat, _axis("latitude", "degrees_north", axis="Y")),
        "longitude": ("longitude", lon, _axis("longitude", "degrees_east", axis="X")),
    }
    ds = xr.Dataset(
        {
            "uo": (dims, u.astype(np.float32), _axis("eastward_sea_water_velocity", "m s-1")),
            "vo": (dims, v.astype(np.float32), _axis("northward_sea_water_velocity", "m s-1")),
        },
        coords=coords,
        attrs={"title": "Copernicus-Marine-like test currents (generated)", **CMEMS.attrs()},
    )
    if static_path is not None:
        floor = CMEMS.floor(*np.meshgrid(lon, lat))
        deptho = np.where(floor > 0, floor, np.nan).astype(np.float32)
        static = xr.Dataset(
            {"deptho": (("latitude", "longitude"), deptho, _axis("sea_floor_depth_below_geoid", "m"))},
            coords={k: coords[k] for k in ("latitude", "longitude")},
        )
        _write(static, static_path, None)
    return _write(ds, path, {"time": {"units": "seconds since 1970-01-01 00:00:00", "dtype": "float64"}})


def write_hycom_like(path: str | os.PathLike, *, lon=None, lat=None, times=None) -> Path:
    """Write a HYCOM-like file: ``water_u``, ``water_v`` (m/s, int16 packed with scale_factor 0.001,
    _FillValue -30000) on (time, depth, lat, lon), longitudes 0–360, time in hours since 2000-01-01,
    3-hourly records, :data:`HYCOM_LEVELS`, the field :data:`HYCOM`.

    Parameters
    ----------
    path : path
        The file to write.
    lon, lat : array_like, optional
        Degrees, lon in 0..360; default 230 to 249 by 1 (20) and 30 to 41 by 1 (12).
    times : array_like of datetime64, optional
        Default 4 records 3 h apart from ``HYCOM.t0``.

    Returns
    -------
    pathlib.Path
    """
    lon = np.arange(230.0, 250.0, 1.0) if lon is None else np.asarray(lon, dtype=float)
    lat = np.arange(30.0, 42.0, 1.0) if lat is None else np.asarray(lat, dtype=float)
    time = _times(HYCOM, times, 3, 4)
    u, v = HYCOM.fields(lon, lat, time)
    dims = ("time", "depth", "lat", "lon")
    ds = xr.Dataset(
        {
            "water_u": (dims, u, {"long_name": "Eastward Water Velocity", "units": "m/s"}),
            "water_v": (dims, v, {"long_name": "Northward Water Velocity", "units": "m/s"}),
        },
        coords={
            "time": ("time", time, {"long_name": "Valid Time", "axis": "T"}),
            "depth": ("depth", np.asarray(HYCOM.levels), {"units": "m", "positive": "down", "axis": "Z"}),
            "lat": ("lat", lat, {"units": "degrees_north", "axis": "Y"}),
            "lon": ("lon", lon, {"units": "degrees_east", "axis": "X"}),
        },
        attrs={"title": "HYCOM-like test currents (generated)", **HYCOM.attrs()},
    )
    packed = {"dtype": "int16", "scale_factor": 0.001, "add_offset": 0.0, "_FillValue": -30000}
    encoding = {
        "water_u": packed,
        "water_v": packed,
        "time": {"units": "hours since 2000-01-01 00:00:00", "calendar": "gregorian", "dtype": "float64"},
    }
    return _write(ds, path, encoding)


def write_cf_like(
    path: str | os.PathLike, *, depth: bool = True, units: str = "cm/s", lon=None, lat=None, times=None
) -> Path:
    """Write a CF file known only by its standard names: ``eastward_current``, ``northward_current``.

    Dimensions ``(time, z, y, x)``: ``z`` holds heights (m, ``positive = "up"``, the negated
    :data:`CMEMS_LEVELS`), ``y`` latitudes north to south, ``x`` longitudes; time in seconds since
    1970. The field is :data:`CF`.

    Parameters
    ----------
    path : path
        The file to write.
    depth : bool
        False writes a 2-D surface file instead (no ``z``; standard names
        ``surface_eastward_sea_water_velocity``, ...; the values of the first level).
    units : str
        ``"cm/s"`` (values x 100) or a spelling of m/s.
    lon, lat : array_like, optional
        Degrees; default -20 to -10 by 0.5 (21) and 50 down to 40 by 0.5 (21).
    times : array_like of datetime64, optional
        Default 3 records 6 h apart from ``CF.t0``.

    Returns
    -------
    pathlib.Path
    """
    lon = np.arange(-20.0, -9.999, 0.5) if lon is None else np.asarray(lon, dtype=float)
    lat = np.arange(50.0, 39.999, -0.5) if lat is None else np.asarray(lat, dtype=float)
    time = _times(CF, times, 6, 3)
    u, v = CF.fields(lon, lat, time)
    scale = 100.0 if units.strip().startswith("cm") else 1.0
    coords = {
        "time": ("time", time, {"standard_name": "time"}),
        "y": ("y", lat, {"standard_name": "latitude", "units": "degrees_north"}),
        "x": ("x", lon, {"standard_name": "longitude", "units": "degrees_east"}),
    }
    prefix, dims = "", ("time", "z", "y", "x")
    if depth:
        coords["z"] = (
            "z",
            -np.asarray(CF.levels),
            {"standard_name": "height", "units": "m", "positive": "up"},
        )
    else:
        prefix, dims, u, v = "surface_", ("time", "y", "x"), u[:, 0], v[:, 0]
    ds = xr.Dataset(
        {
            "eastward_current": (
                dims,
                scale * u,
                {"standard_name": f"{prefix}eastward_sea_water_velocity", "units": units},
            ),
            "northward_current": (
                dims,
                scale * v,
                {"standard_name": f"{prefix}northward_sea_water_velocity", "units": units},
            ),
        },
        coords=coords,
        attrs={"title": "CF test currents (generated)", "Conventions": "CF-1.8", **CF.attrs()},
    )
    return _write(ds, path, {"time": {"units": "seconds since 1970-01-01", "dtype": "float64"}})

"""Ocean currents from the files users bring, as depth-mean ``(time, lat, lon)`` fields in m/s.

:func:`open_currents` reads a Copernicus Marine, HYCOM or CF file (NetCDF or Zarr) lazily, normalises it
(``u`` east, ``v`` north, m/s; longitudes in [-180, 180) and latitudes ascending), subsets it and takes
the vertical mean a yo-yo glider feels: paper, Section 5.3.2, the mean of the horizontal currents from
the surface to 400 m or to the bottom, whichever is shallower. :func:`regrid` puts the result on the
cells of a planning grid without letting land bleed into the sea.
"""

from __future__ import annotations

import os
import warnings
from datetime import UTC, datetime
from functools import partial
from pathlib import Path

import numpy as np
import xarray as xr
from scipy import ndimage

from oceanreach.errors import InvalidInput, brief, shown

__all__ = ["MAX_SPEED", "open_currents", "regrid"]

#: m/s. The fastest ocean currents (Gulf Stream, Agulhas, tidal races) stay below ~3 m/s: a speed
#: above this is a units mistake (cm/s labelled m/s), an unmasked fill value or a corrupt file.
MAX_SPEED = 10.0

_LAYOUTS = {"copernicus-marine": ("uo", "vo"), "hycom": ("water_u", "water_v")}
#: CF standard names of the total horizontal current, in order of preference.
_EAST = (
    "eastward_sea_water_velocity",
    "surface_eastward_sea_water_velocity",
    "eastward_sea_water_velocity_assuming_no_tide",
)
_NORTH = tuple(name.replace("eastward", "northward") for name in _EAST)
#: role -> (dimension names, standard names, units) that identify it (lower case).
_ROLES = {
    "time": ({"time", "t", "time_counter"}, {"time"}, set()),
    "depth": ({"depth", "deptht", "depthu", "depthv", "lev", "level", "z"}, {"depth", "height"}, set()),
    "lat": ({"lat", "latitude"}, {"latitude"}, {"degrees_north", "degree_north", "degrees_n", "degree_n"}),
    "lon": ({"lon", "longitude"}, {"longitude"}, {"degrees_east", "degree_east", "degrees_e", "degree_e"}),
}
_LON = {"standard_name": "longitude", "units": "degrees_east", "long_name": "longitude"}
_LAT = {"standard_name": "latitude", "units": "degrees_north", "long_name": "latitude"}


def open_currents(
    path, *, u=None, v=None, region=None, time=None, depth=(0.0, 400.0), bottom=None, chunks="auto"
) -> xr.Dataset:
    """Open an ocean-current file as depth-mean currents ``u``, ``v`` (m/s) on ``(time, lat, lon)``.

    Parameters
    ----------
    path : str, os.PathLike, list of them, or xarray.Dataset
        A NetCDF file, a Zarr folder, files read as one (:func:`xarray.open_mfdataset`, combined
        by their coordinates), an OPeNDAP URL (``https://...``), or an already open dataset. The
        layout is detected: Copernicus Marine (``uo``, ``vo``), HYCOM (``water_u``, ``water_v``),
        else the variables whose
        ``standard_name`` is ``eastward_sea_water_velocity`` / ``northward_sea_water_velocity`` (or
        their ``surface_`` and ``_assuming_no_tide`` variants).
    u, v : str, optional
        Names of the eastward and northward variables, overriding the detection (give both).
    region : (west, east, south, north), optional
        Degrees; longitudes either as -180..180 or 0..360. The selection keeps one grid cell more on
        each side, so interpolating anywhere inside the region works. It must lie inside the file
        and not cross the antimeridian.
    time : (start, end), optional
        ``datetime``, ``numpy.datetime64`` or ISO strings (UTC); one record before ``start`` and one
        after ``end`` are kept, for interpolation in time. The window must lie inside the file,
        unless it has one time record or none: a steady field, kept whatever the window.
    depth : (top, bottom)
        Depth interval of the mean, m, positive down (paper, Section 5.3.2: 0–400 m).
    bottom : xarray.DataArray, optional
        Sea-floor depth (m, positive down) on the file's lon/lat grid, such as ``deptho`` of the
        Copernicus Marine static data set; it caps the interval at ``min(depth[1], bottom)``. NaN
        there leaves the interval as it is. Without it, the levels below the sea floor (NaN) cap it.
    chunks : "auto", dict, int or None
        Dask chunks for :func:`xarray.open_dataset`; None reads without Dask (in-memory datasets
        are chunked too unless None).

    Returns
    -------
    xarray.Dataset
        ``u`` (eastward) and ``v`` (northward), m/s, float64, on ``(time, lat, lon)`` (``(lat, lon)``
        when the file has no time), NaN on land, lazy (Dask) until computed. Attributes name the
        source file, layout and variables, and the averaging (``cell_methods = "depth: mean"``, a
        scalar ``depth`` coordinate with bounds ``depth_bnds``).

    Notes
    -----
    The mean over ``[z0, z1] = [depth[0], min(depth[1], bottom)]`` weighs each level by the thickness
    of its layer inside the interval; layer edges lie halfway between level centres, the first at
    the surface and the last as far below the deepest centre as the edge above it::

        u_mean = sum_k h_k u_k / sum_k h_k,   h_k = max(0, min(e_{k+1}, z1) - max(e_k, z0))

    with the sums over the levels where ``u_k`` is finite. A column with no finite level stays NaN
    (land). A file without a depth dimension is used as it is.

    The selection is read once to check it: a NaN at a point and level that has values at other
    times (a gap in the sea, not land) and speeds above :data:`MAX_SPEED` raise
    :class:`~oceanreach.errors.InvalidInput`.
    """
    ds, source = _open(path, chunks)
    layout, names = _detect(ds, u, v, source)
    top, deepest = _depth_interval(depth)
    raw = _normalise(ds, names, source)
    raw = _select(raw, region, time, source)
    if chunks is not None and raw.u.chunks is None:
        raw = raw.chunk(chunks)
    for var, name in zip(("u", "v"), names, strict=True):
        raw[var] = raw[var].astype(np.float64) * _speed_factor(ds[name], source)
    weights = None
    if "depth" in raw.dims:
        raw, weights = _levels(raw, top, deepest, bottom, source)
    _check(raw, weights, names, str(ds[names[0]].attrs.get("units", "")), source)
    return _assemble(ds, raw, weights, names, layout, source, top, deepest, bottom is not None)


def regrid(ds: xr.Dataset, lon, lat, *, land=None) -> xr.Dataset:
    """Currents of :func:`open_currents` at target points, e.g. the cells of a planning grid.

    Land is first filled with the nearest sea value (per record, nearest in approximate distance),
    then ``u`` and ``v`` are interpolated bilinearly in lon/lat, and NaN is put back where ``land``
    is True: a sea point next to the coast gets sea values only, never a mix with land.

    Parameters
    ----------
    ds : xarray.Dataset
        ``u``, ``v`` on ``lat``, ``lon`` (ascending 1-D coordinates) and optionally ``time``.
    lon, lat : array_like, shape (ny, nx)
        Degrees of the target points (longitudes -180..180 or 0..360). When ``lon`` is a DataArray on
        dimensions ``(y, x)``, its coordinates (e.g. projected x, y in m) are kept.
    land : array_like of bool, shape (ny, nx), optional
        True on the target points that are land; they get NaN.

    Returns
    -------
    xarray.Dataset
        ``u``, ``v`` (east, north; the units of ``ds``) on ``(time, y, x)`` with 2-D coordinates
        ``lon``, ``lat``; lazy when ``ds`` is (one task per chunk of records).
    """
    for var in ("u", "v"):
        if not isinstance(ds, xr.Dataset) or var not in ds or not {"lat", "lon"} <= set(ds[var].dims):
            raise InvalidInput(
                f"regrid(ds): need a Dataset with variables u, v on dimensions (lat, lon), as "
                f"open_currents returns; got {type(ds).__name__} "
                f"{sorted(map(str, ds.data_vars)) if isinstance(ds, xr.Dataset) else ''}"
            )
    tlon, tlat = (np.asarray(c, dtype=float) for c in (lon, lat))
    if tlon.ndim != 2 or tlon.shape != tlat.shape or not np.all(np.isfinite(tlon) & np.isfinite(tlat)):
        raise InvalidInput(
            f"regrid(lon, lat): need two finite 2-D arrays of one shape (ny, nx); got shapes "
            f"{tlon.shape} and {tlat.shape}"
        )
    tlon = _wrap(tlon)
    mask = None
    if land is not None:
        mask = np.asarray(land)
        if mask.dtype != bool or mask.shape != tlon.shape:
            raise InvalidInput(
                f"regrid(land=...): need a bool array of shape {tlon.shape} (True on land); got "
                f"dtype {mask.dtype}, shape {mask.shape}"
            )
    axes = []
    for name, src, target in (("lon", ds.lon.values, tlon), ("lat", ds.lat.values, tlat)):
        src = np.asarray(src, dtype=float)
        if src.size < 2 or not np.all(np.diff(src) > 0):
            raise InvalidInput(f"regrid(ds): coordinate {name} must be ascending with >= 2 points")
        tol = 1e-3 * np.min(np.diff(src))
        if target.min() < src[0] - tol or target.max() > src[-1] + tol:
            raise InvalidInput(
                f"regrid: target {name} spans {target.min():g} to {target.max():g} degrees, outside "
                f"the currents' {name} {src[0]:g} to {src[-1]:g}; open a larger region"
            )
        axes.append(_locate(src, np.clip(target, src[0], src[-1])))
    dlon, dlat = np.diff(ds.lon.values).mean(), np.diff(ds.lat.values).mean()
    coslat = max(np.cos(np.deg2rad(float(ds.lat.values.mean()))), 0.01)
    kernel = partial(_fill_and_interpolate, axes=axes, land=mask, sampling=(dlat, dlon * coslat))
    fields = [ds[var] for var in ("u", "v")]
    if fields[0].chunks is not None:
        fields = [f.chunk({"lat": -1, "lon": -1}) for f in fields]
    out_u, out_v = xr.apply_ufunc(
        kernel,
        *fields,
        input_core_dims=[["lat", "lon"]] * 2,
        output_core_dims=[["y", "x"]] * 2,
        dask="parallelized",
        output_dtypes=[np.float64, np.float64],
        dask_gufunc_kwargs={"output_sizes": {"y": tlon.shape[0], "x": tlon.shape[1]}},
    )
    out = xr.Dataset({"u": out_u.assign_attrs(ds.u.attrs), "v": out_v.assign_attrs(ds.v.attrs)})
    out = out.assign_coords(lon=(("y", "x"), tlon, _LON), lat=(("y", "x"), tlat, _LAT))
    if isinstance(lon, xr.DataArray) and lon.dims == ("y", "x"):
        out = out.assign_coords({k: c for k, c in lon.coords.items() if k not in ("lon", "lat")})
    out = out.assign_coords({k: ds.coords[k] for k in ("depth", "depth_bnds") if k in ds.coords})
    out.attrs = {
        **ds.attrs,
        "regridding": "land filled with the nearest sea value, bilinear in lon/lat, target land NaN",
    }
    return out


# -- reading and normalising -------------------------------------------------------------------------


def _open(path, chunks):
    if isinstance(path, xr.Dataset):
        return path, str(path.encoding.get("source", "<xarray.Dataset>"))
    if isinstance(path, str) and path.startswith(("http://", "https://")):
        try:
            return xr.open_dataset(path, chunks=chunks), path
        except (OSError, ValueError, TypeError, ImportError) as exc:
            raise InvalidInput(f"open_currents(path={shown(path)}): cannot open it as OPeNDAP (is the "
                               f"server reachable from here? offline, download the file): "
                               f"{brief(exc)}") from None
    if isinstance(path, list | tuple):
        return _open_many([Path(p) for p in path], chunks)
    if not isinstance(path, str | os.PathLike):
        raise InvalidInput(
            f"open_currents(path={path!r}): need a NetCDF file, a Zarr folder, a list of files, an "
            "OPeNDAP URL or an xarray.Dataset"
        )
    p = Path(path)
    if not p.exists():
        raise InvalidInput(f"open_currents(path={str(p)!r}): no such file or folder")
    try:
        return xr.open_dataset(p, chunks=chunks, engine="zarr" if p.is_dir() else None), str(p)
    except (OSError, ValueError, TypeError, ImportError) as exc:
        raise InvalidInput(
            f"open_currents(path={shown(str(p))}): cannot read it as NetCDF or Zarr "
            f"(a Zarr folder needs the zarr package: pip install oceanreach[zarr]): {brief(exc)}"
        ) from exc


def _open_many(paths: list, chunks):
    """Files read as one dataset, combined by their coordinates (a forecast cut in days)."""
    if not paths:
        raise InvalidInput("open_currents(path=[]): need at least one file")
    for p in paths:
        if not p.exists():
            raise InvalidInput(f"open_currents(path=[..., {str(p)!r}, ...]): no such file or folder")
    source = f"{paths[0]} and {len(paths) - 1} more" if len(paths) > 1 else str(paths[0])
    try:
        return xr.open_mfdataset(paths, combine="by_coords", chunks=chunks if chunks is not None else {},
                                 data_vars="minimal", coords="minimal", compat="override",
                                 join="exact"), source
    except (OSError, ValueError, TypeError, ImportError) as exc:
        raise InvalidInput(f"open_currents(path={source}): cannot read the files as one dataset "
                           f"(they must share the grid and follow one another in time): {exc}") from None


def _detect(ds, u, v, source):
    """The layout name and the names of the eastward and northward variables."""
    present = [
        f"{n} ({da.attrs['standard_name']})" if "standard_name" in da.attrs else str(n)
        for n, da in ds.data_vars.items()
    ]
    if (u is None) != (v is None):
        raise InvalidInput(f"open_currents(u={u!r}, v={v!r}): name both variables, or neither")
    if u is not None:
        for role, name in (("u", u), ("v", v)):
            if name not in ds.data_vars:
                raise InvalidInput(
                    f"open_currents({role}={name!r}): no such variable in {source}; it has {present}"
                )
        return "named", (u, v)
    for layout, pair in _LAYOUTS.items():
        if all(name in ds.data_vars for name in pair):
            return layout, pair
    for east, north in zip(_EAST, _NORTH, strict=True):
        found = [
            [str(n) for n, da in ds.data_vars.items() if da.attrs.get("standard_name") == sn]
            for sn in (east, north)
        ]
        if len(found[0]) == 1 and len(found[1]) == 1:
            return "cf", (found[0][0], found[1][0])
        if len(found[0]) > 1 or len(found[1]) > 1:
            raise InvalidInput(
                f"{source}: several variables have standard_name {east} or {north} "
                f"({found[0] + found[1]}); pick them with u=..., v=..."
            )
    raise InvalidInput(
        f"{source}: no ocean currents found; expected uo/vo (Copernicus Marine), water_u/water_v "
        f"(HYCOM) or variables with standard_name {_EAST[0]} / {_NORTH[0]} (or the surface_ ones), "
        f"but the file has {present}; name them with u=..., v=..."
    )


def _role(obj, dim):
    coord = obj.coords[dim] if dim in obj.coords else None
    attrs = coord.attrs if coord is not None else {}
    standard_name = str(attrs.get("standard_name", "")).lower()
    units = str(attrs.get("units", "")).lower().replace(" ", "")
    for role, (names, standard_names, unit_names) in _ROLES.items():
        if str(dim).lower() in names or standard_name in standard_names or units in unit_names:
            return role
    if str(attrs.get("axis", "")).upper() == "T" or (coord is not None and coord.dtype.kind == "M"):
        return "time"
    if str(attrs.get("axis", "")).upper() == "Z" or "positive" in attrs:
        return "depth"
    return None


def _roles(obj, name, source):
    """Rename map ``{dim: role}`` of ``obj[name]`` and its unknown dimensions of size 1."""
    da = obj[name] if isinstance(obj, xr.Dataset) else obj
    dims = ", ".join(f"{d}: {n}" for d, n in da.sizes.items())
    found = {dim: _role(obj, dim) for dim in da.dims}
    roles = {
        dim: role for dim, role in found.items() if role and not (role == "depth" and da.sizes[dim] == 1)
    }
    if not {"lat", "lon"} <= set(roles.values()):
        raise InvalidInput(
            f"variable {name!r} in {source} has dimensions ({dims}): no longitude and latitude among "
            "them; need a regular lon/lat grid (dimensions named lon/longitude and lat/latitude, or "
            "with units degrees_east/degrees_north); curvilinear model grids are not supported"
        )
    if len(set(roles.values())) < len(roles):
        raise InvalidInput(f"variable {name!r} in {source} has two dimensions of one kind: {roles}")
    for dim in da.dims:
        if dim not in roles and da.sizes[dim] != 1:
            raise InvalidInput(
                f"variable {name!r} in {source} has dimensions ({dims}); expected time, depth, "
                f"latitude, longitude in any order (time and depth optional), but {dim!r} is none "
                f"of them: give it a standard name or units, or pick one index (ds.isel({dim}=0))"
            )
        if dim in roles and roles[dim] != "time" and dim not in obj.coords:
            raise InvalidInput(f"dimension {dim!r} of {name!r} in {source} has no coordinate values")
    return roles, [dim for dim in da.dims if dim not in roles]


def _normalise(ds, names, source):
    """Variables ``u``, ``v`` with dimensions renamed to time, depth, lat, lon (unsorted)."""
    roles, singles = _roles(ds, names[0], source)
    if set(ds[names[1]].dims) != set(ds[names[0]].dims):
        raise InvalidInput(
            f"{source}: {names[0]!r} has dimensions {ds[names[0]].dims} but "
            f"{names[1]!r} has {ds[names[1]].dims}; they must match"
        )
    raw = ds[list(names)].reset_coords(drop=True).isel(dict.fromkeys(singles, 0), drop=True)
    raw = raw.rename({names[0]: "u", names[1]: "v"}).rename(roles)
    return raw.drop_vars([c for c in raw.coords if c not in raw.dims])


def _speed_factor(da, source):
    """Factor from the units of ``da`` to m/s (any speed UDUNITS spells: "m s-1", "meter
    second-1" as ROMS writes it, "m sec-1", "mm/s", "knots", ...)."""
    import pint

    from oceanreach.scenarios.units import factor

    units = str(da.attrs.get("units", ""))
    try:
        scale = factor(units, "m/s") if units.strip() else None
    except pint.errors.DimensionalityError:
        scale = None
    if scale is None:
        raise InvalidInput(
            f"variable {da.name!r} in {source} has units {units!r}; need a speed (e.g. 'm s-1', "
            f"'m/s', 'cm/s', 'knots'): set ds[{str(da.name)!r}].attrs['units']"
        )
    return scale


def _wrap(lon):
    """Longitudes in [-180, 180); those already there are kept bit for bit."""
    lon = np.asarray(lon, dtype=float)
    return np.where((lon >= -180.0) & (lon < 180.0), lon, (lon + 180.0) % 360.0 - 180.0)


def _window(c, lo, hi):
    """Indices into ascending ``c`` covering ``[lo, hi]`` plus one point beyond each end."""
    return max(np.searchsorted(c, lo, "left") - 1, 0), min(np.searchsorted(c, hi, "right"), c.size - 1)


def _sorted(values, name, source):
    order = np.argsort(values, kind="stable")
    repeats = np.flatnonzero(values[order][1:] == values[order][:-1])
    if repeats.size:
        raise InvalidInput(f"{source}: coordinate {name} repeats the value {values[order][repeats[0]]}")
    return values[order], order


def _indexer(index):
    """A slice when ``index`` is a contiguous run (cheaper for lazy and Dask arrays)."""
    if index.size and np.array_equal(index, np.arange(index[0], index[0] + index.size)):
        return slice(int(index[0]), int(index[0]) + index.size)
    return index


def _select(raw, region, time, source):
    """Sort lon (wrapped to [-180, 180)), lat and time ascending and subset them."""
    for name in ("lon", "lat"):
        if raw[name].size < 2 or not np.all(np.isfinite(raw[name].values.astype(float))):
            raise InvalidInput(f"{source}: coordinate {name} needs at least 2 finite values")
    lon, lon_index = np.unique(_wrap(raw.lon.values), return_index=True)  # drops 180 when -180 exists
    lat, lat_index = _sorted(raw.lat.values.astype(float), "lat", source)
    index, values = {"lon": lon_index, "lat": lat_index}, {"lon": lon, "lat": lat}
    if region is not None:
        west, east, south, north = _region(region)
        tol = 1e-3 * min(np.diff(lon).min(), np.diff(lat).min())
        if west < lon[0] - tol or east > lon[-1] + tol or south < lat[0] - tol or north > lat[-1] + tol:
            raise InvalidInput(
                f"region={tuple(region)!r} (as lon {west:g} to {east:g}, lat {south:g} to {north:g}) is "
                f"not inside {source}, which covers lon {lon[0]:g} to {lon[-1]:g}, lat {lat[0]:g} to "
                f"{lat[-1]:g} (degrees, longitudes as -180..180)"
            )
        for name, lo, hi in (("lon", west, east), ("lat", south, north)):
            i0, i1 = _window(values[name], lo, hi)
            index[name], values[name] = index[name][i0 : i1 + 1], values[name][i0 : i1 + 1]
    if "time" in raw.dims:
        if "time" not in raw.coords:
            raise InvalidInput(f"{source}: the time dimension has no coordinate values")
        values["time"], index["time"] = _sorted(raw.time.values, "time", source)
        if time is not None and raw.sizes["time"] > 1:  # (one record is a steady field: any time)
            index["time"], values["time"] = _time_window(values["time"], index["time"], time, source)
    raw = raw.isel({dim: _indexer(i) for dim, i in index.items()})
    return raw.assign_coords({dim: (dim, c, raw[dim].attrs) for dim, c in values.items()})


def _region(region):
    try:
        west, east, south, north = (float(c) for c in region)
    except (TypeError, ValueError):
        raise InvalidInput(f"region={region!r}: need (west, east, south, north) in degrees") from None
    if not (np.isfinite([west, east, south, north]).all() and -90 <= south < north <= 90):
        raise InvalidInput(f"region={region!r}: need finite values with -90 <= south < north <= 90")
    if not 0 < east - west <= 360:
        raise InvalidInput(f"region={region!r}: need west < east (and at most 360 degrees apart)")
    lo = float(_wrap(west))
    if lo + (east - west) > 180.0 + 1e-9:
        raise InvalidInput(
            f"region={region!r} crosses the antimeridian (180 degrees), but longitudes are put in "
            "[-180, 180): pick a region on one side of it"
        )
    return lo, lo + (east - west), south, north


def _as_datetime64(value, what):
    if isinstance(value, datetime) and value.tzinfo is not None:
        value = value.astimezone(UTC).replace(tzinfo=None)
    if isinstance(value, str) and value.upper().endswith("Z"):
        value = value[:-1]
    try:
        t = np.datetime64(value)
    except (TypeError, ValueError):
        t = np.datetime64("NaT")
    if np.isnat(t):
        raise InvalidInput(
            f"open_currents(time=...): {what} = {value!r} is not a date; use a datetime, "
            "numpy.datetime64 or an ISO string such as '2024-03-01T06:00'"
        )
    return t


def _time_window(times, index, window, source):
    try:
        start, end = window
    except (TypeError, ValueError):
        raise InvalidInput(f"open_currents(time={window!r}): need (start, end)") from None
    start, end = _as_datetime64(start, "start"), _as_datetime64(end, "end")
    if times.dtype.kind != "M":
        raise InvalidInput(
            f"open_currents(time=...): the time coordinate of {source} holds "
            f"{times.dtype} values, not dates; convert it or leave time=None"
        )
    if start > end or start < times[0] or end > times[-1]:
        raise InvalidInput(
            f"open_currents(time=({_fmt(start)}, {_fmt(end)})): need start <= end within the span "
            f"of {source}, {_fmt(times[0])} to {_fmt(times[-1])} ({times.size} records)"
        )
    i0, i1 = _window(times, start, end)
    return index[i0 : i1 + 1], times[i0 : i1 + 1]


# -- the depth mean and the checks --------------------------------------------------------------------


def _depth_interval(depth):
    try:
        top, deepest = (float(z) for z in depth)
    except (TypeError, ValueError):
        raise InvalidInput(f"open_currents(depth={depth!r}): need (top, bottom) in m") from None
    if not (np.isfinite(deepest) and 0.0 <= top < deepest):
        raise InvalidInput(f"open_currents(depth={depth!r}): need 0 <= top < bottom (m, positive down)")
    return top, deepest


def _levels(raw, top, deepest, bottom, source):
    """Keep the levels whose layers meet ``[top, deepest]``; their weights (layer thickness inside
    the interval, m) on ``depth`` or, with ``bottom``, on ``(depth, lat, lon)``."""
    attrs = raw.depth.attrs
    if str(attrs.get("units", "m")).lower() not in ("m", "meter", "meters", "metre", "metres"):
        raise InvalidInput(f"{source}: depth has units {attrs['units']!r}; need m")
    z = raw.depth.values.astype(float) * (-1.0 if attrs.get("positive") == "up" else 1.0)
    if not np.all(np.isfinite(z)) or z.min() < 0:
        raise InvalidInput(
            f"{source}: depth levels {z} must be finite, m below the surface (positive "
            "down; heights need the attribute positive='up')"
        )
    z, order = _sorted(z, "depth", source)
    mid = 0.5 * (z[1:] + z[:-1])
    edges = np.concatenate([[0.0], mid, [2.0 * z[-1] - mid[-1]]])
    if edges[-1] < deepest:
        raise InvalidInput(
            f"open_currents(depth=({top:g}, {deepest:g})): the levels of {source} reach only to "
            f"{edges[-1]:g} m (deepest level {z[-1]:g} m); pass depth=({top:g}, {edges[-1]:g}) or a "
            "file with deeper levels"
        )
    keep = np.flatnonzero((edges[1:] > top) & (edges[:-1] < deepest))
    raw = raw.isel(depth=_indexer(order[keep])).assign_coords(depth=("depth", z[keep]))
    upper, lower = edges[keep], edges[keep + 1]
    if bottom is None:
        h = np.minimum(lower, deepest) - np.maximum(upper, top)
        return raw, xr.DataArray(h, dims="depth")
    floor = np.fmin(_bottom(bottom, raw.lat.values, raw.lon.values, source), deepest)
    h = np.minimum(lower[:, None, None], floor) - np.maximum(upper, top)[:, None, None]
    return raw, xr.DataArray(np.maximum(h, 0.0), dims=("depth", "lat", "lon"))


def _bottom(bottom, lat, lon, source):
    """Sea-floor depth (m) on the ``(lat, lon)`` points of the selection."""
    if not isinstance(bottom, xr.DataArray):
        raise InvalidInput(
            f"open_currents(bottom={type(bottom).__name__}): need an xarray.DataArray "
            "of sea-floor depth (m, positive down) on lat/lon, e.g. deptho"
        )
    roles, singles = _roles(bottom, bottom.name or "bottom", "bottom")
    b = bottom.isel(dict.fromkeys(singles, 0), drop=True).rename(roles).reset_coords(drop=True)
    if set(b.dims) != {"lat", "lon"}:
        raise InvalidInput(f"open_currents(bottom=...): dimensions {bottom.dims}; need only lat and lon")
    if str(b.attrs.get("units", "m")).lower() not in ("m", "meter", "meters", "metre", "metres"):
        raise InvalidInput(f"open_currents(bottom=...): units {b.attrs['units']!r}; need m")
    b_lon, lon_index = np.unique(_wrap(b.lon.values), return_index=True)
    b_lat, lat_index = _sorted(b.lat.values.astype(float), "lat", "bottom")
    b = b.isel(lon=lon_index, lat=lat_index).assign_coords(lon=b_lon, lat=b_lat)
    tol = 1e-3 * min(np.diff(lon).min(), np.diff(lat).min())
    try:
        b = b.sel(lat=lat, lon=lon, method="nearest", tolerance=tol).transpose("lat", "lon")
    except KeyError:
        raise InvalidInput(
            f"open_currents(bottom=...): its grid (lon {b_lon[0]:g} to {b_lon[-1]:g}, lat {b_lat[0]:g} "
            f"to {b_lat[-1]:g}) does not hold every point of {source}; need the file's own grid"
        ) from None
    values = np.asarray(b.values, dtype=float)
    if np.nanmin(values, initial=0.0) < 0:
        raise InvalidInput(
            f"open_currents(bottom=...): sea-floor depth {np.nanmin(values):g} m < 0; "
            "need depth positive down (pass -elevation)"
        )
    return values


def _fmt(value):
    return str(value)[:19] if isinstance(value, np.datetime64) else f"{value:g}"


def _where(raw, point):
    """``"time 2024-03-01T00:00:00, depth 30 m, lat 11, lon 121.5"`` for indices ``point``."""
    units = {"depth": " m", "lat": "", "lon": "", "time": ""}
    return ", ".join(f"{d} {_fmt(raw[d].values[i])}{units[d]}" for d, i in point.items())


def _check(raw, weights, names, units, source):
    """Raise on speeds above :data:`MAX_SPEED` and on NaN in the sea (reads the selection once)."""
    import dask

    speed = np.hypot(raw.u, raw.v)
    lazy = [speed.max()]
    if "time" in raw.dims and raw.sizes["time"] > 1:
        used = True if weights is None else weights > 0
        lazy += [raw[var].isnull().any("time") & raw[var].notnull().any("time") & used for var in "uv"]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # all-NaN (land) slices
        top_speed, *gaps = dask.compute(*lazy)
    top_speed = float(top_speed)
    if np.isnan(top_speed):
        raise InvalidInput(f"{source}: every current in the selection is NaN (land); pick a region with sea")
    if not top_speed <= MAX_SPEED:
        at = speed.fillna(-1.0).argmax(...)
        where = _where(raw, {d: int(i) for d, i in at.items()})
        raise InvalidInput(
            f"{source}: the current of {names[0]!r}, {names[1]!r} reaches {top_speed:g} m/s at {where}; "
            f"ocean currents stay below {MAX_SPEED:g} m/s: are the units right (units={units!r}; "
            "data in cm/s need units='cm/s')?"
        )
    for var, name, gap in zip("uv", names, gaps or (None, None), strict=True):
        if gap is not None and gap.any():
            point = {d: int(i[0]) for d, i in zip(gap.dims, np.nonzero(gap.values), strict=True)}
            t = int(np.flatnonzero(raw[var].isel(point).isnull().values)[0])
            where = _where(raw, point)
            raise InvalidInput(
                f"{source}: variable {name!r} is NaN at time {_fmt(raw.time.values[t])}, {where}, but "
                f"has values there at other times ({int(gap.sum())} point(s) like this); currents must be "
                "finite in the sea (land is NaN at every time): fill the gap or mask the point at all times"
            )


def _assemble(ds, raw, weights, names, layout, source, top, deepest, with_bottom):
    dims = [d for d in ("time", "lat", "lon") if d in raw.dims]
    out = xr.Dataset(coords={d: raw[d] for d in dims})
    for var, name, sn in (("u", names[0], _EAST[0]), ("v", names[1], _NORTH[0])):
        da = raw[var]
        if weights is not None:
            total = (weights * da.notnull()).sum("depth")
            da = (da.fillna(0.0) * weights).sum("depth") / total.where(total > 0)
        attrs = {"standard_name": sn, "units": "m s-1"}
        if weights is not None:
            attrs["long_name"] = f"{sn.replace('_', ' ')}, mean over {top:g} to {deepest:g} m (or the floor)"
            attrs["cell_methods"] = "depth: mean"
        else:
            source_sn = str(ds[name].attrs.get("standard_name", ""))
            attrs["standard_name"] = source_sn if source_sn in _EAST + _NORTH else sn
            attrs["long_name"] = str(ds[name].attrs.get("long_name", sn.replace("_", " ")))
        out[var] = da.transpose(*dims).assign_attrs(attrs)
    out.lon.attrs, out.lat.attrs = dict(_LON), dict(_LAT)
    if "time" in dims:
        out.time.attrs = {"standard_name": "time", "long_name": "time"}
    out.attrs = {
        "Conventions": "CF-1.8",
        "source_file": source,
        "source_layout": layout,
        "source_variables": f"{names[0]}, {names[1]}",
    }
    if weights is None:
        out.attrs["depth_averaging"] = "none: the file has no depth dimension, used as it is"
        return out
    out = out.assign_coords(
        depth=(
            (),
            0.5 * (top + deepest),
            {"standard_name": "depth", "units": "m", "positive": "down", "bounds": "depth_bnds"},
        ),
        depth_bnds=(("bnds",), np.array([top, deepest]), {"units": "m"}),
    )
    floor = "min(depth_max, bottom, the deepest finite level)" if with_bottom else "the deepest finite level"
    out.attrs.update(
        depth_min=top,
        depth_max=deepest,
        depth_averaging=(
            f"thickness-weighted mean over [depth_min, {floor}] m; layer edges halfway between the "
            f"levels ({raw.sizes['depth']} used: {', '.join(f'{z:g}' for z in raw.depth.values)} m); "
            "NaN levels weigh nothing; all-NaN columns (land) stay NaN"
        ),
    )
    return out


# -- regridding -------------------------------------------------------------------------------------


def _locate(c, q):
    """Cell index ``i`` (``c[i] <= q <= c[i+1]``) and fraction along it, for q inside ascending ``c``."""
    i = np.clip(np.searchsorted(c, q, side="right") - 1, 0, c.size - 2)
    return i, (q - c[i]) / (c[i + 1] - c[i])


def _fill_and_interpolate(u, v, *, axes, land, sampling):
    """Records ``(..., nlat, nlon)`` -> ``(..., ny, nx)``: nearest-sea fill, bilinear, target land NaN."""
    (ix, fx), (iy, fy) = axes
    lead = u.shape[:-2]
    u, v = (a.reshape(-1, *a.shape[-2:]).astype(np.float64) for a in (u, v))
    out = np.full((2, u.shape[0], *fx.shape), np.nan)
    sea_before, nearest = None, None
    for k in range(u.shape[0]):
        sea = np.isfinite(u[k]) & np.isfinite(v[k])
        if not sea.any():
            continue
        fields = (u[k], v[k])
        if not sea.all():
            if sea_before is None or not np.array_equal(sea, sea_before):  # land rarely changes
                nearest = ndimage.distance_transform_edt(
                    ~sea, sampling=sampling, return_distances=False, return_indices=True
                )
                sea_before = sea
            fields = tuple(f[nearest[0], nearest[1]] for f in fields)
        for c, f in enumerate(fields):
            out[c, k] = (1 - fy) * ((1 - fx) * f[iy, ix] + fx * f[iy, ix + 1]) + fy * (
                (1 - fx) * f[iy + 1, ix] + fx * f[iy + 1, ix + 1]
            )
    if land is not None:
        out[:, :, land] = np.nan
    return out[0].reshape(*lead, *fx.shape), out[1].reshape(*lead, *fx.shape)


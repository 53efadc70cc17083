"""CF-1.8 conventions for the NetCDF outputs: UDUNITS units, a grid mapping and lon/lat for
geographic runs, times since the start date, and encodings the checkers accept.

What the field's tools need of a file, and where it comes from:

* units UDUNITS parses: ``"1"`` for nondimensional quantities, ``"m"``, ``"m s-1"``, and for
  times of a geographic run ``"seconds since <start date>"`` (so that the times are dates);
* a projection as a grid mapping variable (``crs``, the attributes of pyproj's
  ``CRS.to_cf()``), the projected coordinates named as such (``projection_x_coordinate``), and
  2-D ``lon``/``lat`` auxiliary coordinates: GDAL then places the grid, cf_xarray finds
  lon/lat;
* no ``_FillValue`` on coordinate or integer variables, strings as character arrays (the
  classic model's strings; vlen strings are refused by some checkers).
"""

from __future__ import annotations

import numpy as np

__all__ = ["encoding", "georeference", "udunits"]

#: the scenario's unit names → UDUNITS
_UDUNITS = {"nondimensional": "1", "m/s": "m s-1"}


def udunits(units: dict, start_date=None) -> dict:
    """``units`` (``{"length", "time", "speed"}`` as the summary names them) in UDUNITS;
    with ``start_date`` (numpy datetime64, UTC), times as seconds since it."""
    out = {k: _UDUNITS.get(v, v) for k, v in units.items() if k in ("length", "time", "speed")}
    if start_date is not None:
        out["time"] = f"seconds since {_iso(start_date)}"
    return out


def _iso(date) -> str:
    text = str(np.datetime64(date, "s")).replace("T", " ")
    return f"{text} UTC"


def georeference(ds, projection, *, grid_vars=()):
    """``ds`` with the grid mapping ``crs`` of ``projection`` (a
    :class:`~oceanreach.geo.LocalProjection`), its ``x``/``y`` named as projected
    coordinates, and 2-D ``lon``/``lat`` of the cell centres; ``grid_vars``, the variables on
    (…, y, x), point to both."""
    lon, lat = projection.inverse(*np.meshgrid(ds["x"].values, ds["y"].values))
    crs = {k: v for k, v in projection.crs.to_cf().items() if v is not None}
    ds = ds.assign_coords(
        lon=(("y", "x"), np.asarray(lon, float), {"standard_name": "longitude", "units": "degrees_east",
                                                  "long_name": "longitude of the cell centre"}),
        lat=(("y", "x"), np.asarray(lat, float), {"standard_name": "latitude", "units": "degrees_north",
                                                  "long_name": "latitude of the cell centre"}))
    ds["crs"] = ((), np.int32(0), crs)
    for name, axis in (("x", "X"), ("y", "Y")):
        ds[name].attrs.update(standard_name=f"projection_{name}_coordinate", units="m", axis=axis)
    for name in grid_vars:
        ds[name].attrs.update(grid_mapping="crs", coordinates="lat lon")
    for var in ds.data_vars.values():  # geometries (CF 7.5) and their variables: projected too
        if "node_coordinates" in var.attrs or "geometry" in var.attrs:
            var.attrs["grid_mapping"] = "crs"
    return ds


def encoding(ds) -> dict:
    """The encoding of every variable of ``ds`` for :meth:`xarray.Dataset.to_netcdf`: no fill
    value on coordinates and integers, NaN as the float fill value, strings as characters."""
    out = {}
    for name, var in ds.variables.items():
        kind = var.dtype.kind
        if kind in "OUS":
            out[name] = {"dtype": "S1"}
        elif name in ds.coords or kind in "iub":
            out[name] = {"_FillValue": None}
        elif kind == "f":
            out[name] = {"_FillValue": np.nan}
    return out

"""The geographic layer: the only place in oceanreach where longitude and latitude exist.

>>> from oceanreach.geo import Coastline, GeoRegion, parse_position
>>> region = GeoRegion(lon=(117, 130), lat=(5, 18), resolution=3000.0)
>>> grid = region.grid(land=Coastline.load(region, "h"))      # metres, land mask at 3 km
>>> start = region.projection.forward(*parse_position("9°57'N 129°3'E"))

Positions come in as lon/lat (:func:`parse_position`), are projected to metres by a
:class:`LocalProjection` (transverse Mercator centred on the region), planned on a
:class:`~oceanreach.grid.Grid`, and go back out as lon/lat files (:func:`write_geojson`,
:func:`write_gpx`, :func:`write_kml`). Submodules are imported on first use (pyproj and shapely
load only then).
"""

import importlib

__all__ = [
    "LICENCE", "MAX_SCALE_ERROR", "Coastline", "CoastlineDataMissing", "GeoRegion", "LocalProjection",
    "format_position", "parse_position", "write_geojson", "write_gpx", "write_kml",
]

_WHERE = {
    "LICENCE": "coastline", "Coastline": "coastline", "CoastlineDataMissing": "coastline",
    "GeoRegion": "projection", "LocalProjection": "projection", "MAX_SCALE_ERROR": "projection",
    "format_position": "positions", "parse_position": "positions",
    "write_geojson": "export", "write_gpx": "export", "write_kml": "export",
}


def __getattr__(name: str):
    if name in _WHERE:
        return getattr(importlib.import_module(f"oceanreach.geo.{_WHERE[name]}"), name)
    raise AttributeError(f"module 'oceanreach.geo' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted(__all__)

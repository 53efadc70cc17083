"""Routes to GeoJSON and GPX, in lon/lat with wall-clock times (UTC).

Times: a route's ``t`` is in seconds of model time. ``release`` is the date (UTC) of the
earliest release ``t0`` among the routes written together; a vertex at time ``t`` is dated
``release + (t - t0_min)``. (For a :class:`~oceanreach.flows.GriddedFlow` read from a file
with dates, the release of routes planned with ``t0`` is ``flow.time_origin + t0`` seconds.)
Times are written to the millisecond, as ISO 8601 with a ``Z``.
"""

from __future__ import annotations

import datetime as _dt
import json
import xml.etree.ElementTree as ET
from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from oceanreach.errors import InvalidInput
from oceanreach.files import atomic_write
from oceanreach.geo.projection import LocalProjection

if TYPE_CHECKING:
    from oceanreach.planning.route import Route

__all__ = ["GPX_NAMESPACE", "MAX_VERTICES", "write_geojson", "write_gpx"]

GPX_NAMESPACE = "http://www.topografix.com/GPX/1/1"
#: Routes with more vertices than this are thinned (evenly in index, endpoints kept).
MAX_VERTICES = 2000
# 1e-6 degree is 0.11 m: the precision RFC 7946 (section 11.2) suggests.
_DECIMALS = 6


def _release(release) -> np.datetime64:
    """``release`` as datetime64[ms], UTC (naive datetimes and datetime64 are taken as UTC)."""
    if isinstance(release, _dt.datetime):
        if release.tzinfo is not None:
            release = release.astimezone(_dt.UTC).replace(tzinfo=None)
        return np.datetime64(release, "ms")
    if isinstance(release, np.datetime64) and not np.isnat(release):
        return release.astype("datetime64[ms]")
    raise InvalidInput(
        f"release = {release!r}: need the release date as a numpy.datetime64 or a datetime, "
        "e.g. numpy.datetime64('2009-02-05T00:00')"
    )


def _routes(routes) -> list:
    routes = [routes] if hasattr(routes, "xy") else list(routes)
    if not routes:
        raise InvalidInput("routes = []: need at least one Route to write")
    for r in routes:
        if not hasattr(r, "xy"):
            raise InvalidInput(f"routes holds {type(r).__name__!r}; need oceanreach Route objects")
    return routes


def _thin(n: int, max_vertices: int) -> np.ndarray:
    """Indices of at most ``max_vertices`` of ``n`` vertices, evenly spread, endpoints kept."""
    if n <= max_vertices:
        return np.arange(n)
    return np.unique(np.round(np.linspace(0, n - 1, max_vertices)).astype(np.int64))


def _iso(dates: np.ndarray) -> list[str]:
    return [s + "Z" for s in np.datetime_as_string(dates, unit="ms")]


class _Track:
    """One route in lon/lat with dates, thinned."""

    def __init__(self, route, projection: LocalProjection, release: np.datetime64, t_ref: float,
                 max_vertices: int) -> None:
        keep = _thin(len(route.t), max_vertices)
        if keep.size == 1:  # a LineString needs two positions (RFC 7946 §3.1.4)
            keep = np.repeat(keep, 2)
        t = np.asarray(route.t, dtype=float)[keep]
        xy = np.asarray(route.xy, dtype=float)[keep]
        lon, lat = projection.inverse(xy[:, 0], xy[:, 1])
        self.lon, self.lat = np.round(np.atleast_1d(lon), _DECIMALS), np.round(np.atleast_1d(lat), _DECIMALS)
        self.start = [round(float(v), _DECIMALS) for v in projection.inverse(*route.start)]
        self.goal = [round(float(v), _DECIMALS) for v in projection.inverse(*route.goal)]

        def date(s):
            return release + np.round((np.asarray(s, dtype=float) - t_ref) * 1e3).astype("timedelta64[ms]")

        self.times = _iso(date(t))
        # a speed schedule (a formation's vehicle slowing down): the speed from each vertex on
        self.speeds = None if route.speeds is None else [float(v) for v in route.speed_at(t)]
        self.departure, self.arrival = _iso(date([route.t0, route.arrival_time]))
        self.route = route


def _tracks(routes, projection, release, max_vertices) -> list[_Track]:
    if not isinstance(projection, LocalProjection):
        raise InvalidInput(
            f"projection = {projection!r}: need the LocalProjection the routes were planned in"
        )
    if int(max_vertices) < 2:
        raise InvalidInput(f"max_vertices = {max_vertices!r}: need at least 2 (the endpoints)")
    routes = _routes(routes)
    release = _release(release)
    t_ref = min(float(r.t0) for r in routes)
    return [_Track(r, projection, release, t_ref, int(max_vertices)) for r in routes]


def _point(lonlat, **properties) -> dict:
    return {"type": "Feature", "geometry": {"type": "Point", "coordinates": lonlat}, "properties": properties}


def write_geojson(path, routes: Route | Sequence[Route], projection: LocalProjection, release,
                  *, max_vertices: int = MAX_VERTICES) -> dict:
    """Write routes as a GeoJSON FeatureCollection (RFC 7946: WGS84 lon/lat, 6 decimals).

    One LineString Feature per route, with properties ``name``, ``speed_m_s``,
    ``start_lon``, ``start_lat``, ``goal_lon``, ``goal_lat``, ``departure`` and ``arrival``
    (ISO 8601 UTC), ``duration_s``, ``length_m`` and ``coordTimes`` (one ISO time per vertex,
    the convention of togeojson and Mapbox), and for a route with a speed schedule
    ``coordSpeeds_m_s`` (the speed through the water from each vertex on); then a Point
    Feature for each route's start and goal (properties ``name``, ``route``, ``role``
    "start"/"goal", ``time``).

    Parameters
    ----------
    path : str or PathLike
        Written atomically (a crash leaves no partial file).
    routes : Route or sequence of Route
        Positions in metres in ``projection``.
    projection : LocalProjection
        The projection of the planning grid (``region.projection``).
    release : numpy.datetime64 or datetime.datetime
        Date of the earliest ``t0`` of the routes (naive values are UTC).
    max_vertices : int
        Longer routes are thinned to this many vertices (endpoints kept).

    Returns
    -------
    dict
        The document written.
    """
    features, points = [], []
    for tr in _tracks(routes, projection, release, max_vertices):
        r = tr.route
        features.append({
            "type": "Feature",
            "geometry": {"type": "LineString",
                         "coordinates": [[float(a), float(b)] for a, b in zip(tr.lon, tr.lat, strict=True)]},
            "properties": {
                "name": str(r.name), "speed_m_s": float(r.speed),
                "start_lon": tr.start[0], "start_lat": tr.start[1],
                "goal_lon": tr.goal[0], "goal_lat": tr.goal[1],
                "departure": tr.departure, "arrival": tr.arrival,
                "duration_s": float(r.duration), "length_m": float(r.length),
                "coordTimes": tr.times,
                **({"coordSpeeds_m_s": tr.speeds} if tr.speeds is not None else {}),
            },
        })
        points.append(_point(tr.start, name=f"{r.name} start", route=str(r.name), role="start",
                             time=tr.departure))
        points.append(_point(tr.goal, name=f"{r.name} goal", route=str(r.name), role="goal",
                             time=tr.arrival))
    doc = {"type": "FeatureCollection", "features": features + points}
    text = json.dumps(doc, allow_nan=False, ensure_ascii=False) + "\n"
    with atomic_write(path, "wb") as fh:  # bytes: RFC 8259 text is UTF-8 whatever the locale
        fh.write(text.encode("utf-8"))
    return doc


def _gpx_lon(lon: float) -> str:
    # GPX's longitudeType is [-180, 180): 180°E is written as -180
    return f"{-180.0 if lon >= 180.0 else lon:.{_DECIMALS}f}"


def write_gpx(path, routes: Route | Sequence[Route], projection: LocalProjection, release,
              *, max_vertices: int = MAX_VERTICES) -> None:
    """Write routes as GPX 1.1 (namespace :data:`GPX_NAMESPACE`, ``creator="oceanreach"``).

    A ``<wpt>`` at each goal (with its arrival ``<time>`` and ``<name>``), then one ``<trk>`` per
    route: ``<name>`` and a ``<trkseg>`` of ``<trkpt lat lon><time>…Z</time></trkpt>``. Parameters
    as for :func:`write_geojson`; written atomically.
    """
    tracks = _tracks(routes, projection, release, max_vertices)
    root = ET.Element("gpx", {
        "version": "1.1", "creator": "oceanreach", "xmlns": GPX_NAMESPACE,
        "xmlns:xsi": "http://www.w3.org/2001/XMLSchema-instance",
        "xsi:schemaLocation": f"{GPX_NAMESPACE} {GPX_NAMESPACE}/gpx.xsd",
    })
    # GPX 1.1 orders the children: metadata, wpt*, rte*, trk*
    for tr in tracks:
        wpt = ET.SubElement(root, "wpt", {"lat": f"{tr.goal[1]:.{_DECIMALS}f}", "lon": _gpx_lon(tr.goal[0])})
        ET.SubElement(wpt, "time").text = tr.arrival
        ET.SubElement(wpt, "name").text = f"{tr.route.name} goal"
    for tr in tracks:
        trk = ET.SubElement(root, "trk")
        ET.SubElement(trk, "name").text = str(tr.route.name)
        seg = ET.SubElement(trk, "trkseg")
        for lon, lat, time in zip(tr.lon, tr.lat, tr.times, strict=True):
            pt = ET.SubElement(seg, "trkpt", {"lat": f"{lat:.{_DECIMALS}f}", "lon": _gpx_lon(lon)})
            ET.SubElement(pt, "time").text = time
    ET.indent(root)
    text = '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    with atomic_write(path, "wb") as fh:
        fh.write(text.encode("utf-8"))

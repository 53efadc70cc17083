"""Routes to GeoJSON, GPX and KML, in lon/lat with wall-clock times (UTC).

GeoJSON: one geometry type per file, as GIS layers have it: the routes (LineStrings) or their
start and goal points. GPX 1.1: ``<metadata>``, the goals as waypoints, each route as a
``<rte>`` (what a planned route is in GPX; a track, ``<trk>``, is what was recorded, written
too on request). KML 2.2: a folder of routes (LineStrings with their TimeSpan) and a folder of
their starts and goals.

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

__all__ = ["GPX_NAMESPACE", "KML_NAMESPACE", "MAX_VERTICES", "write_geojson", "write_gpx", "write_kml"]

GPX_NAMESPACE = "http://www.topografix.com/GPX/1/1"
KML_NAMESPACE = "http://www.opengis.net/kml/2.2"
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


def _line(tr: _Track) -> dict:
    r = tr.route
    return {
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
    }


def write_geojson(path, routes: Route | Sequence[Route], projection: LocalProjection, release,
                  *, layer: str = "routes", max_vertices: int = MAX_VERTICES) -> dict:
    """Write routes as a GeoJSON FeatureCollection (RFC 7946: WGS84 lon/lat, 6 decimals) of
    one geometry type.

    ``layer="routes"``: one LineString Feature per route, with properties ``name``,
    ``speed_m_s``, ``start_lon``, ``start_lat``, ``goal_lon``, ``goal_lat``, ``departure`` and
    ``arrival`` (ISO 8601 UTC), ``duration_s``, ``length_m`` and ``coordTimes`` (one ISO time per
    vertex, the convention of togeojson and Mapbox), and for a route with a speed schedule
    ``coordSpeeds_m_s`` (the speed through the water from each vertex on).
    ``layer="points"``: a Point Feature for each route's start and goal (properties ``name``,
    ``route``, ``role`` "start"/"goal", ``time``).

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
    layer : "routes" or "points"
    max_vertices : int
        Longer routes are thinned to this many vertices (endpoints kept).

    Returns
    -------
    dict
        The document written.
    """
    if layer not in ("routes", "points"):
        raise InvalidInput(f"layer = {layer!r}: choose 'routes' (lines) or 'points' (starts and goals)")
    features = []
    for tr in _tracks(routes, projection, release, max_vertices):
        r = tr.route
        if layer == "points":
            features.append(_point(tr.start, name=f"{r.name} start", route=str(r.name), role="start",
                                   time=tr.departure))
            features.append(_point(tr.goal, name=f"{r.name} goal", route=str(r.name), role="goal",
                                   time=tr.arrival))
            continue
        features.append(_line(tr))
    doc = {"type": "FeatureCollection", "features": features}
    text = json.dumps(doc, allow_nan=False, ensure_ascii=False) + "\n"
    with atomic_write(path, "wb") as fh:  # bytes: RFC 8259 text is UTF-8 whatever the locale
        fh.write(text.encode("utf-8"))
    return doc


def _gpx_lon(lon: float) -> str:
    # GPX's longitudeType is [-180, 180): 180°E is written as -180
    return f"{-180.0 if lon >= 180.0 else lon:.{_DECIMALS}f}"


def write_gpx(path, routes: Route | Sequence[Route], projection: LocalProjection, release,
              *, tracks: bool = False, max_vertices: int = MAX_VERTICES) -> None:
    """Write routes as GPX 1.1 (namespace :data:`GPX_NAMESPACE`, ``creator="oceanreach"``).

    ``<metadata>`` (name, description, the routes' bounds), a ``<wpt>`` at each goal (with its
    arrival ``<time>`` and ``<name>``), then one ``<rte>`` per route: ``<name>``, ``<desc>``
    (speed, departure, arrival) and ``<rtept lat lon><time>…Z</time></rtept>``; with ``tracks``
    also one ``<trk>`` per route (a ``<trkseg>`` of the same points). Other parameters as for
    :func:`write_geojson`; written atomically.
    """
    tracks_ = _tracks(routes, projection, release, max_vertices)
    root = ET.Element("gpx", {
        "version": "1.1", "creator": "oceanreach", "xmlns": GPX_NAMESPACE,
        "xmlns:xsi": "http://www.w3.org/2001/XMLSchema-instance",
        "xsi:schemaLocation": f"{GPX_NAMESPACE} {GPX_NAMESPACE}/gpx.xsd",
    })
    # GPX 1.1 orders the children: metadata, wpt*, rte*, trk*
    meta = ET.SubElement(root, "metadata")
    ET.SubElement(meta, "name").text = "oceanreach routes"
    ET.SubElement(meta, "desc").text = ("time-optimal routes planned by level-set reachability; "
                                        "times are the planned passage times (UTC)")
    lon = np.concatenate([tr.lon for tr in tracks_])
    lat = np.concatenate([tr.lat for tr in tracks_])
    ET.SubElement(meta, "bounds", {"minlat": f"{lat.min():.{_DECIMALS}f}", "minlon": _gpx_lon(lon.min()),
                                   "maxlat": f"{lat.max():.{_DECIMALS}f}", "maxlon": _gpx_lon(lon.max())})
    for tr in tracks_:
        wpt = ET.SubElement(root, "wpt", {"lat": f"{tr.goal[1]:.{_DECIMALS}f}", "lon": _gpx_lon(tr.goal[0])})
        ET.SubElement(wpt, "time").text = tr.arrival
        ET.SubElement(wpt, "name").text = f"{tr.route.name} goal"
    for tr in tracks_:
        rte = ET.SubElement(root, "rte")
        ET.SubElement(rte, "name").text = str(tr.route.name)
        ET.SubElement(rte, "desc").text = (f"speed {float(tr.route.speed):g} m/s, departs {tr.departure}, "
                                           f"arrives {tr.arrival}")
        _gpx_points(rte, "rtept", tr)
    for tr in tracks_ if tracks else ():
        trk = ET.SubElement(root, "trk")
        ET.SubElement(trk, "name").text = str(tr.route.name)
        _gpx_points(ET.SubElement(trk, "trkseg"), "trkpt", tr)
    ET.indent(root)
    text = '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    with atomic_write(path, "wb") as fh:
        fh.write(text.encode("utf-8"))


def _gpx_points(parent, tag: str, tr: _Track) -> None:
    for lon, lat, time in zip(tr.lon, tr.lat, tr.times, strict=True):
        pt = ET.SubElement(parent, tag, {"lat": f"{lat:.{_DECIMALS}f}", "lon": _gpx_lon(lon)})
        ET.SubElement(pt, "time").text = time


def write_kml(path, routes: Route | Sequence[Route], projection: LocalProjection, release,
              *, max_vertices: int = MAX_VERTICES) -> None:
    """Write routes as KML 2.2 (Google Earth): a Document with a Folder ``routes`` of one
    Placemark per route (a LineString, its ``TimeSpan`` from departure to arrival, the speed in
    its description) and a Folder ``points`` of one per start and goal (a Point with its
    ``TimeStamp``). Parameters as for
    :func:`write_geojson`; written atomically."""
    tracks_ = _tracks(routes, projection, release, max_vertices)
    root = ET.Element("kml", {"xmlns": KML_NAMESPACE})
    doc = ET.SubElement(root, "Document")
    ET.SubElement(doc, "name").text = "oceanreach routes"
    lines = ET.SubElement(doc, "Folder")  # (a folder is a layer: one geometry type in each)
    ET.SubElement(lines, "name").text = "routes"
    for tr in tracks_:
        mark = ET.SubElement(lines, "Placemark")
        ET.SubElement(mark, "name").text = str(tr.route.name)
        ET.SubElement(mark, "description").text = (f"speed {float(tr.route.speed):g} m/s, "
                                                   f"{tr.route.duration / 86400.0:.4f} days")
        span = ET.SubElement(mark, "TimeSpan")
        ET.SubElement(span, "begin").text = tr.departure
        ET.SubElement(span, "end").text = tr.arrival
        line = ET.SubElement(mark, "LineString")
        ET.SubElement(line, "tessellate").text = "1"
        ET.SubElement(line, "coordinates").text = " ".join(
            f"{a:.{_DECIMALS}f},{b:.{_DECIMALS}f}" for a, b in zip(tr.lon, tr.lat, strict=True))
    points = ET.SubElement(doc, "Folder")
    ET.SubElement(points, "name").text = "points"
    for tr in tracks_:
        for role, lonlat, time in (("start", tr.start, tr.departure), ("goal", tr.goal, tr.arrival)):
            mark = ET.SubElement(points, "Placemark")
            ET.SubElement(mark, "name").text = f"{tr.route.name} {role}"
            ET.SubElement(ET.SubElement(mark, "TimeStamp"), "when").text = time
            ET.SubElement(ET.SubElement(mark, "Point"), "coordinates").text = \
                f"{lonlat[0]:.{_DECIMALS}f},{lonlat[1]:.{_DECIMALS}f}"
    ET.indent(root)
    text = '<?xml version="1.0" encoding="UTF-8"?>\n' + ET.tostring(root, encoding="unicode") + "\n"
    with atomic_write(path, "wb") as fh:
        fh.write(text.encode("utf-8"))

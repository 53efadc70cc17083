"""GeoJSON, GPX and KML written, then read back with json/shapely, xml.etree, gpxpy and GDAL (pyogrio)."""

import datetime as dt
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import shapely
import shapely.geometry

from oceanreach.errors import InvalidInput
from oceanreach.geo.export import (
    GPX_NAMESPACE,
    KML_NAMESPACE,
    MAX_VERTICES,
    write_geojson,
    write_gpx,
    write_kml,
)
from oceanreach.geo.projection import GeoRegion
from oceanreach.planning.route import Route

REGION = GeoRegion(lon=(123.0, 125.0), lat=(9.0, 11.0), resolution=2000.0)
PROJ = REGION.projection
RELEASE = np.datetime64("2009-02-05T00:00:00")
NS = {"gpx": GPX_NAMESPACE}


def _route(name="glider-1", n=60, t0=0.0, duration=86_400.0, phase=0.0):
    t = t0 + np.linspace(0.0, duration, n)
    s = np.linspace(0.0, 1.0, n)
    xy = np.column_stack([-60e3 + 120e3 * s, 30e3 * np.sin(np.pi * s + phase)])
    return Route(t=t, xy=xy, heading=np.zeros(n), speed=0.5, start=tuple(xy[0]), goal=tuple(xy[-1]),
                 t0=t0, arrival_time=float(t[-1]), name=name)


def _iso_to_datetime64(s):
    assert s.endswith("Z")
    return np.datetime64(s[:-1])


def test_geojson_round_trip(tmp_path):
    routes = [_route("a"), _route("b", t0=3600.0, duration=40_000.0, phase=0.5)]
    path = tmp_path / "routes.geojson"
    write_geojson(path, routes, PROJ, RELEASE)
    doc = json.loads(path.read_text(encoding="utf-8"))
    assert doc["type"] == "FeatureCollection"
    lines = doc["features"]
    assert {f["geometry"]["type"] for f in lines} == {"LineString"}
    points = write_geojson(tmp_path / "points.geojson", routes, PROJ, RELEASE, layer="points")["features"]
    assert {f["geometry"]["type"] for f in points} == {"Point"}
    assert [f["properties"]["name"] for f in lines] == ["a", "b"] and len(points) == 4
    for feature, route in zip(lines, routes, strict=True):
        geom = shapely.geometry.shape(feature["geometry"])
        coords = np.asarray(geom.coords)
        lon, lat = PROJ.inverse(route.x, route.y)
        # lon, lat order, rounded to 1e-6 degree (0.11 m)
        np.testing.assert_allclose(coords[:, 0], lon, atol=5.1e-7)
        np.testing.assert_allclose(coords[:, 1], lat, atol=5.1e-7)
        assert np.all((coords[:, 0] > 122) & (coords[:, 0] < 126) & (coords[:, 1] > 8) & (coords[:, 1] < 12))
        props = feature["properties"]
        times = np.array([_iso_to_datetime64(s) for s in props["coordTimes"]])
        assert len(times) == len(coords) and np.all(np.diff(times) > np.timedelta64(0, "ms"))
        # dates: release is the earliest t0 (route a's 0 s); route b leaves an hour later
        assert times[0] == RELEASE + np.timedelta64(int(route.t0), "s")
        assert _iso_to_datetime64(props["departure"]) == times[0]
        assert _iso_to_datetime64(props["arrival"]) == times[-1]
        assert props["duration_s"] == pytest.approx(route.duration)
        assert props["speed_m_s"] == 0.5
        assert (props["start_lon"], props["start_lat"]) == pytest.approx((lon[0], lat[0]), abs=1e-6)
        assert (props["goal_lon"], props["goal_lat"]) == pytest.approx((lon[-1], lat[-1]), abs=1e-6)
    goal_b = next(p for p in points if p["properties"]["name"] == "b goal")
    assert goal_b["properties"]["role"] == "goal"
    assert goal_b["geometry"]["coordinates"] == [lines[1]["properties"]["goal_lon"],
                                                 lines[1]["properties"]["goal_lat"]]


def test_geojson_thins_long_routes_and_keeps_endpoints(tmp_path):
    long, short = _route("long", n=5001), _route("short", n=MAX_VERTICES)
    doc = write_geojson(tmp_path / "r.geojson", [long, short], PROJ, RELEASE)
    coords = [np.asarray(f["geometry"]["coordinates"]) for f in doc["features"][:2]]
    assert len(coords[0]) <= MAX_VERTICES and len(coords[1]) == MAX_VERTICES
    lon, lat = PROJ.inverse(long.x[[0, -1]], long.y[[0, -1]])
    np.testing.assert_allclose(coords[0][[0, -1]], np.column_stack([lon, lat]), atol=5.1e-7)
    assert len(doc["features"][0]["properties"]["coordTimes"]) == len(coords[0])


def test_release_as_a_datetime_with_a_time_zone(tmp_path):
    manila = dt.timezone(dt.timedelta(hours=8))
    doc = write_geojson(tmp_path / "r.geojson", _route(), PROJ, dt.datetime(2009, 2, 5, 8, 0, tzinfo=manila))
    assert doc["features"][0]["properties"]["departure"] == "2009-02-05T00:00:00.000Z"
    assert doc["features"][0]["properties"]["arrival"] == "2009-02-06T00:00:00.000Z"


def test_gpx(tmp_path):
    routes = [_route("a"), _route("b", phase=0.5)]
    path = tmp_path / "routes.gpx"
    write_gpx(path, routes, PROJ, RELEASE)
    root = ET.parse(path).getroot()
    assert root.tag == f"{{{GPX_NAMESPACE}}}gpx"
    assert root.get("version") == "1.1" and root.get("creator") == "oceanreach"
    # GPX 1.1 schema order: metadata, wpt, rte (planned routes), trk (on request)
    kinds = [child.tag.split("}")[1] for child in root]
    assert kinds == ["metadata", "wpt", "wpt", "rte", "rte"]
    bounds = root.find("gpx:metadata/gpx:bounds", NS)
    lon_all, lat_all = PROJ.inverse(np.concatenate([r.x for r in routes]),
                                    np.concatenate([r.y for r in routes]))
    assert float(bounds.get("minlon")) == pytest.approx(lon_all.min(), abs=1e-6)
    assert float(bounds.get("maxlat")) == pytest.approx(lat_all.max(), abs=1e-6)
    for rte, route in zip(root.findall("gpx:rte", NS), routes, strict=True):
        assert rte.find("gpx:name", NS).text == route.name
        pts = rte.findall("gpx:rtept", NS)
        lon, lat = PROJ.inverse(route.x, route.y)
        np.testing.assert_allclose([float(p.get("lon")) for p in pts], lon, atol=5.1e-7)
        np.testing.assert_allclose([float(p.get("lat")) for p in pts], lat, atol=5.1e-7)
        times = np.array([_iso_to_datetime64(p.find("gpx:time", NS).text) for p in pts])
        assert times[0] == RELEASE and np.all(np.diff(times) > np.timedelta64(0, "ms"))
    wpt = root.findall("gpx:wpt", NS)[1]
    assert wpt.find("gpx:name", NS).text == "b goal"
    assert _iso_to_datetime64(wpt.find("gpx:time", NS).text) == RELEASE + np.timedelta64(86_400, "s")
    write_gpx(path, routes, PROJ, RELEASE, tracks=True)
    assert [child.tag.split("}")[1] for child in ET.parse(path).getroot()][-2:] == ["trk", "trk"]


def test_gpx_with_gpxpy(tmp_path):
    import gpxpy

    path = tmp_path / "routes.gpx"
    write_gpx(path, [_route("a")], PROJ, RELEASE, tracks=True)
    gpx = gpxpy.parse(path.read_text(encoding="utf-8"))
    assert gpx.name == "oceanreach routes" and gpx.bounds is not None
    assert len(gpx.routes) == 1 and len(gpx.routes[0].points) == 60 and gpx.routes[0].name == "a"
    assert gpx.routes[0].points[-1].time.isoformat() == "2009-02-06T00:00:00+00:00"
    assert len(gpx.tracks) == 1 and len(gpx.tracks[0].segments[0].points) == 60
    assert gpx.waypoints[0].name == "a goal"


@pytest.mark.parametrize(("write", "kwargs", "layers"), [
    (write_geojson, {}, {"routes": ("LineString", 2)}),
    (write_geojson, {"layer": "points"}, {"routes": ("Point", 4)}),
    (write_gpx, {"tracks": True}, {"waypoints": ("Point", 2), "routes": ("LineString", 2),
                                   "tracks": ("MultiLineString", 2), "route_points": ("Point", 120)}),
    (write_kml, {}, {"routes": ("LineString", 2), "points": ("Point", 4)}),
])
def test_gdal_reads_every_layer_with_one_geometry_type(tmp_path, write, kwargs, layers):
    import pyogrio
    import pyogrio.raw

    path = tmp_path / f"routes.{write.__name__.split('_')[1]}"
    write(path, [_route("a"), _route("b", phase=0.5)], PROJ, RELEASE, **kwargs)
    for name, (kind, count) in layers.items():
        _, _, geometry, _ = pyogrio.raw.read(path, layer=name)
        assert {g.geom_type for g in shapely.from_wkb(geometry)} == {kind} and len(geometry) == count
        # (GDAL's KML driver declares no layer type; the others declare the one they hold)
        assert pyogrio.read_info(path, layer=name)["geometry_type"] == ("Unknown" if path.suffix == ".kml"
                                                                         else kind)


def test_kml(tmp_path):
    path = tmp_path / "routes.kml"
    routes = [_route("a"), _route("b", t0=3600.0, duration=40_000.0)]
    write_kml(path, routes, PROJ, RELEASE)
    ns = {"k": KML_NAMESPACE}
    marks = ET.parse(path).getroot().findall("k:Document/k:Folder/k:Placemark", ns)
    assert [m.find("k:name", ns).text for m in marks] == ["a", "b", "a start", "a goal", "b start", "b goal"]
    coords = np.array([c.split(",") for c in marks[1].find("k:LineString/k:coordinates", ns).text.split()],
                      dtype=float)
    lon, lat = PROJ.inverse(routes[1].x, routes[1].y)
    np.testing.assert_allclose(coords, np.column_stack([lon, lat]), atol=5.1e-7)
    assert marks[1].find("k:TimeSpan/k:begin", ns).text == "2009-02-05T01:00:00.000Z"
    assert marks[5].find("k:TimeStamp/k:when", ns).text == "2009-02-05T12:06:40.000Z"


@pytest.mark.parametrize(("kwargs", "match"), [
    (dict(release="2009-02-05"), "release = '2009-02-05'"),
    (dict(release=np.datetime64("NaT")), "release"),
    (dict(routes=[]), "routes = \\[\\]"),
    (dict(routes=[(0, 0)]), "Route"),
    (dict(projection=None), "projection = None"),
    (dict(max_vertices=1), "max_vertices = 1"),
])
@pytest.mark.parametrize("write", [write_geojson, write_gpx, write_kml])
def test_errors_leave_no_file(tmp_path, write, kwargs, match):
    args = dict(routes=[_route()], projection=PROJ, release=RELEASE) | kwargs
    max_vertices = args.pop("max_vertices", MAX_VERTICES)
    with pytest.raises(InvalidInput, match=match):
        write(tmp_path / "out", args["routes"], args["projection"], args["release"],
              max_vertices=max_vertices)
    assert list(tmp_path.iterdir()) == []


def test_a_single_vertex_route_is_still_a_line(tmp_path):
    xy = np.array([[1000.0, 2000.0]])
    route = Route(t=np.array([0.0]), xy=xy, heading=np.zeros(1), speed=0.5, start=tuple(xy[0]),
                  goal=tuple(xy[0]), t0=0.0, arrival_time=0.0, name="still")
    doc = write_geojson(tmp_path / "r.geojson", route, PROJ, RELEASE)
    line = shapely.geometry.shape(doc["features"][0]["geometry"])
    assert line.geom_type == "LineString" and len(line.coords) == 2

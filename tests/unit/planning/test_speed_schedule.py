"""A route's speed schedule (a vehicle that slows down): the open-loop simulation, the CSV,
the GeoJSON and the joined formation routes follow it."""

import csv
import json

import numpy as np

import oceanreach as orc
from oceanreach.formation.control import _cut, _join
from oceanreach.geo.export import write_geojson
from oceanreach.geo.projection import GeoRegion
from oceanreach.io.outputs import write_routes_csv
from oceanreach.planning.simulate import miss_distance, simulate


def _halting(n=21):
    """East in still water at 1.0 until t = 1, then at 0.25 until t = 2."""
    t = np.linspace(0.0, 2.0, n)
    x = np.where(t <= 1.0, t, 1.0 + 0.25 * (t - 1.0))
    speeds = np.where(t < 1.0, 1.0, 0.25)
    return orc.Route(t=t, xy=np.stack([x, np.zeros_like(t)], 1), heading=np.zeros(n), speed=1.0,
                     speeds=speeds, start=(0.0, 0.0), goal=(1.25, 0.0), t0=0.0, arrival_time=2.0,
                     name="halting")


def test_speed_at_is_the_schedule_from_each_point_on():
    r = _halting()
    np.testing.assert_array_equal(r.speed_at([0.0, 0.95, 1.0, 1.5, 2.0, 3.0]),
                                  [1.0, 1.0, 0.25, 0.25, 0.25, 0.25])
    plain = orc.Route(t=r.t, xy=r.xy, heading=r.heading, speed=0.5, start=r.start, goal=r.goal,
                      t0=0.0, arrival_time=2.0)
    np.testing.assert_array_equal(plain.speed_at([0.0, 1.5]), [0.5, 0.5])
    assert r.summary()["min_speed"] == 0.25 and "min_speed" not in plain.summary()


def test_the_open_loop_vehicle_follows_the_schedule():
    still = orc.flows.Uniform(u=0.0, v=0.0)
    r = _halting()
    t, xy = simulate(r, still)
    np.testing.assert_array_equal(t, r.t)
    np.testing.assert_allclose(xy, r.xy, atol=1e-9)
    assert miss_distance(r, still) < 1e-9
    # at the full speed throughout it would overshoot by 0.75
    full = orc.Route(t=r.t, xy=r.xy, heading=r.heading, speed=1.0, start=r.start, goal=r.goal,
                     t0=0.0, arrival_time=2.0)
    assert abs(miss_distance(full, still) - 0.75) < 1e-9


def test_the_csv_gives_the_speed_of_every_point(tmp_path):
    r = _halting()
    plain = orc.Route(t=r.t, xy=r.xy, heading=r.heading, speed=0.5, start=r.start, goal=r.goal,
                      t0=0.0, arrival_time=2.0, name="plain")
    write_routes_csv(tmp_path / "routes.csv", [r, plain])
    with (tmp_path / "routes.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    got = {name: np.array([float(w["speed"]) for w in rows if w["vehicle"] == name])
           for name in ("halting", "plain")}
    np.testing.assert_array_equal(got["halting"], r.speed_at(r.t))
    np.testing.assert_array_equal(got["plain"], np.full(r.t.size, 0.5))


def test_geojson_has_the_speeds_of_a_scheduled_route_only(tmp_path):
    proj = GeoRegion(lon=(123.0, 125.0), lat=(9.0, 11.0), resolution=2000.0).projection
    r = _halting()
    r = orc.Route(t=r.t * 3600.0, xy=r.xy * 1e4, heading=r.heading, speed=1.0, speeds=r.speeds,
                  start=(0.0, 0.0), goal=(1.25e4, 0.0), t0=0.0, arrival_time=7200.0, name="halting")
    plain = orc.Route(t=r.t, xy=r.xy, heading=r.heading, speed=1.0, start=r.start, goal=r.goal,
                      t0=0.0, arrival_time=7200.0, name="plain")
    doc = write_geojson(tmp_path / "r.geojson", [r, plain], proj, np.datetime64("2009-02-05T00:00"))
    lines = {f["properties"]["name"]: f["properties"] for f in doc["features"]
             if f["geometry"]["type"] == "LineString"}
    assert lines["halting"]["coordSpeeds_m_s"] == list(r.speed_at(r.t))
    assert "coordSpeeds_m_s" not in lines["plain"]
    assert json.loads((tmp_path / "r.geojson").read_text())["features"][0]["properties"] == lines["halting"]


def _segment(t0, t1, speed, x0):
    t = np.linspace(t0, t1, 5)
    xy = np.stack([x0 + speed * (t - t0), np.zeros_like(t)], 1)
    return orc.Route(t=t, xy=xy, heading=np.zeros_like(t), speed=speed, start=tuple(xy[0]),
                     goal=tuple(xy[-1]), t0=t0, arrival_time=t1)


def test_joined_segments_keep_each_segment_s_speed():
    segs = [_segment(0.0, 1.0, 1.0, 0.0), _segment(1.0, 2.0, 0.5, 1.0), _segment(2.0, 3.0, 1.0, 1.5)]
    r = _join(segs, (0.0, 0.0), 1.0, "f", 0.0)
    np.testing.assert_array_equal(r.speed_at([0.0, 0.99, 1.0, 1.99, 2.0, 3.0]), [1, 1, 0.5, 0.5, 1, 1])
    assert miss_distance(r, orc.flows.Uniform(u=0.0, v=0.0)) < 1e-9
    # all at full speed: no schedule
    assert _join([segs[0], _segment(1.0, 2.0, 1.0, 1.0)], (0.0, 0.0), 1.0, "f", 0.0).speeds is None
    # a cut keeps the schedule of its part
    part = _cut(r, 0.5, 2.5)
    np.testing.assert_array_equal(part.speed_at([0.5, 1.25, 2.25]), [1.0, 0.5, 1.0])

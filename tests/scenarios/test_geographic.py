"""Geographic scenarios end to end: lon/lat in, a local metric grid inside, lon/lat files out
(CSV, GeoJSON, GPX), currents from a Copernicus-Marine-like file, coastline land."""

import csv
import json
import xml.etree.ElementTree as ET

import numpy as np
import pytest
import xarray as xr
from pyproj import Geod
from shapely.geometry import shape

from oceanreach.cli.main import main
from oceanreach.scenarios import build, validate
from support import current_files as testing
from support.cf import cf_verdict

OPEN_SEA = {
    "name": "open-sea", "units": "SI", "start_date": "2026-02-05T00:00:00Z",
    "domain": {"lon": [130.0, 132.0], "lat": [12.0, 14.0], "resolution": "4 km", "land": "none"},
    "flow": {"kind": "uniform", "u": "10 cm/s", "v": 0.0},
    "vehicles": [{"name": "glider", "start": "13°N 130°30'E", "goal": "13°N 131°30'E",
                  "speed": "25 cm/s", "release": "12 h"}],
}


@pytest.fixture(scope="module")
def open_sea(tmp_path_factory):
    folder = tmp_path_factory.mktemp("geo")
    path = folder / "open-sea.yaml"
    import yaml

    path.write_text(yaml.safe_dump(OPEN_SEA), encoding="utf-8")
    assert main(["run", str(path), "--out", str(folder / "out"), "--quiet"]) == 0
    return folder / "out"


def test_downstream_time_is_distance_over_speed_plus_current(open_sea):
    s = json.loads((open_sea / "summary.json").read_text())
    (r,) = s["geographic"]["routes"]
    _, _, d = Geod(ellps="WGS84").inv(130.5, 13.0, 131.5, 13.0)
    # along a parallel the route is not quite a straight line of the map, and the map's scale
    # differs from 1 by (x / R)^2 / 2 < 1e-4 here; the level set is second order (4 km cells
    # on a 108 km route): 0.3 % covers both
    assert r["duration_days"] * 86400 == pytest.approx(d / 0.35, rel=3e-3)
    assert r["departure"] == "2026-02-05T12:00:00.000Z"
    assert s["vehicles"][0]["t0"] == 43200.0


def test_geojson_gpx_and_csv_agree_in_lon_lat(open_sea):
    doc = json.loads((open_sea / "routes.geojson").read_text())
    assert doc["type"] == "FeatureCollection"
    (line,) = doc["features"]
    points = json.loads((open_sea / "points.geojson").read_text())["features"]
    assert [p["properties"]["role"] for p in points] == ["start", "goal"]
    assert (open_sea / "routes.kml").read_text().count("<Placemark>") == 3
    geom = shape(line["geometry"])
    assert geom.is_valid and geom.length > 0.9  # degrees of longitude
    lon, lat = np.asarray(line["geometry"]["coordinates"]).T
    assert lon[0] == pytest.approx(130.5, abs=1e-6) and lat[0] == pytest.approx(13.0, abs=1e-6)
    times = np.array([c.removesuffix("Z") for c in line["properties"]["coordTimes"]], dtype="datetime64[ms]")
    assert np.all(np.diff(times) > np.timedelta64(0, "ms"))
    with (open_sea / "routes.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert list(rows[0]) == ["vehicle", "t", "x", "y", "heading", "lon", "lat", "bearing", "speed"]
    assert float(rows[0]["lon"]) == pytest.approx(lon[0], abs=1e-6)
    assert float(rows[-1]["lat"]) == pytest.approx(lat[-1], abs=1e-6)
    t = np.array([float(r["t"]) for r in rows])
    start = np.datetime64("2026-02-05T00:00:00")
    assert times[-1] == start + np.timedelta64(round(t[-1] * 1e3), "ms")
    # heading east (0 rad) is a bearing of 90° up to the meridian convergence (< 1° here)
    assert abs(float(rows[len(rows) // 2]["bearing"]) - 90.0) < 1.0
    ns = {"g": "http://www.topografix.com/GPX/1/1"}
    gpx = ET.parse(open_sea / "routes.gpx").getroot()
    pts = gpx.findall("g:rte/g:rtept", ns)
    assert len(pts) == len(lon)
    assert float(pts[-1].get("lon")) == pytest.approx(lon[-1], abs=1e-6)
    assert pts[0].find("g:time", ns).text.endswith("Z")


def test_netcdf_is_cf_and_georeferenced(open_sea):
    import cf_xarray  # noqa: F401 (the .cf accessor)
    import rasterio

    path = open_sea / "reach.nc"
    assert cf_verdict(path) == {"errors": [], "warnings": []}
    with xr.open_dataset(path) as ds:
        ds = ds.load()
    assert ds["x"].attrs["units"] == "m"
    # times are dates: the route's arrival, read back from the field at the goal's cell
    s = json.loads((open_sea / "summary.json").read_text())
    (r,) = s["geographic"]["routes"]
    lon, lat = ds.cf["longitude"], ds.cf["latitude"]
    k = np.unravel_index(np.argmin(np.hypot(lon.values - 131.5, lat.values - 13.0)), lon.shape)
    arrival = ds["arrival_time"].isel(solve=0).values[k]
    assert abs(arrival - np.datetime64(r["arrival"].removesuffix("Z"))) < np.timedelta64(2, "h")
    assert ds["t0"].values[0] == np.datetime64("2026-02-05T12:00:00")
    with rasterio.open(f"netcdf:{path}:arrival_time") as src:  # GDAL places the grid
        assert src.crs.to_dict()["proj"] == "tmerc"
        west, south, east, north = src.bounds
        assert (west, east) == pytest.approx((ds["x"].values[0] - 2000, ds["x"].values[-1] + 2000))
        assert (south, north) == pytest.approx((ds["y"].values[0] - 2000, ds["y"].values[-1] + 2000))


def test_scenario_as_run(open_sea):
    spec = validate(__import__("yaml").safe_load((open_sea / "scenario.yaml").read_text()))
    assert spec.vehicles[0].speed == 0.25 and spec.vehicles[0].start == pytest.approx((130.5, 13.0))


def test_currents_file_reaches_the_planner_rotated_and_in_time(tmp_path):
    path = tmp_path / "cmems.nc"
    times = np.datetime64("2024-03-01T00:00") + np.arange(4) * np.timedelta64(1, "D")
    testing.write_cmems_like(path, lon=np.arange(122.0, 127.01, 0.25), lat=np.arange(8.0, 11.01, 0.25),
                             times=times)
    spec = validate({
        "name": "cmems", "units": "SI", "start_date": "2024-03-01T12:00:00Z",
        "domain": {"lon": [123.0, 126.0], "lat": [8.5, 10.5], "resolution": "10 km"},
        "flow": {"kind": "currents", "path": str(path)},
        "vehicles": [{"name": "g", "start": "9°05'N 123°40'E", "goal": "9°30'N 125°10'E",
                      "speed": "25 cm/s"}],
    })
    problem = build(spec)
    grid, geo = problem.grid, problem.geo
    assert grid.land is not None and 0.2 < grid.land.mean() < 0.6  # Bohol, Leyte, Mindanao
    from oceanreach.geo.currents import open_currents

    mean = open_currents(path).compute()
    j, i = np.argwhere(grid.water)[len(np.argwhere(grid.water)) // 2]
    x, y = grid.xc[i], grid.yc[j]
    lon, lat = geo.projection.inverse(x, y)
    t = 12 * 3600.0  # 2024-03-02T00:00, a record of the file
    at = mean.sel(time="2024-03-02T00:00").interp(lon=lon, lat=lat)
    ue, vn = float(at.u), float(at.v)
    ux, uy = geo.projection.vectors_to_grid(lon, lat, ue, vn)
    u, v = problem.flow.velocity(np.array([x]), np.array([y]), t)
    # the field is linear in lon and lat, so both bilinear interpolations are exact
    assert u[0] == pytest.approx(float(ux), abs=1e-9) and v[0] == pytest.approx(float(uy), abs=1e-9)
    assert np.hypot(u[0], v[0]) == pytest.approx(np.hypot(ue, vn), rel=1e-12)  # a rotation


def test_a_start_on_land_names_the_point(tmp_path, capsys):
    import yaml

    doc = {**OPEN_SEA, "domain": {"lon": [123.0, 126.0], "lat": [8.5, 10.5], "resolution": "5 km"},
           "vehicles": [{**OPEN_SEA["vehicles"][0], "start": "9°50'N 124°10'E",  # inland Bohol
                         "goal": "9°30'N 125°10'E"}]}
    path = tmp_path / "land.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    assert "vehicles[0].start = 9°50.0'N 124°10.0'E: on land" in capsys.readouterr().err


def test_a_goal_beyond_a_passage_the_grid_closes_names_it_in_lon_lat(tmp_path, capsys):
    """San Juanico Strait (Samar–Leyte) is open water in the full-resolution polygons, but less
    than a kilometre wide: a 3 km grid cannot see through it, so a goal in Carigara Bay is
    enclosed from a start in San Pedro Bay; the error says where the passage is, how wide, and
    the resolution that resolves it."""
    import yaml

    doc = {**OPEN_SEA, "domain": {"lon": [124.6, 125.4], "lat": [10.8, 11.6], "resolution": "3 km"},
           "vehicles": [{**OPEN_SEA["vehicles"][0], "start": "11°00'N 125°04'E",
                         "goal": "11°27.5'N 124°46'E"}]}
    path = tmp_path / "strait.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1  # one line, no traceback
    assert "glider's goal 11°27.5'N 124°46.0'E: in water the grid does not join" in err
    from oceanreach.geo import parse_position

    where = err.split("through a passage at ")[1].split(" about ")[0]
    lon, lat = parse_position(where)
    assert 124.9 < lon < 125.05 and 11.3 < lat < 11.5  # in the strait
    width = float(err.split(" about ")[1].split(" m wide")[0])
    assert 20 < width < 1500  # GSHHG f: the strait's narrowest places are 50–200 m wide
    assert f"use domain.resolution <= {width / 2:.0f} m" in err
    assert not (tmp_path / "o").exists()


def test_a_passage_wide_enough_for_the_grid_is_passed(tmp_path):
    """The same mission on a 100 m grid goes through San Juanico Strait, off the polygons, at
    the vehicle's speed."""
    import yaml

    doc = {**OPEN_SEA, "domain": {"lon": [124.85, 125.1], "lat": [11.15, 11.5], "resolution": "100 m"},
           "vehicles": [{**OPEN_SEA["vehicles"][0], "start": "11°12'N 125°02'E",
                         "goal": "11°27.5'N 124°53'E"}],
           "outputs": {"figure": False, "animation": False}}
    path = tmp_path / "strait.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "o"), "--quiet"]) == 0
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    (r,) = s["geographic"]["routes"]
    assert r["on_land_m"] == 0.0
    (v,) = s["vehicles"]
    assert v["flight"]["max_speed_ratio"] <= 1.05


def test_a_file_of_the_box_check_prints_is_enough(tmp_path, capsys):
    import re

    import yaml

    doc = {"name": "boxed", "units": "SI", "start_date": "2024-03-01T06:00:00Z",
           "domain": {"lon": [123.0, 126.0], "lat": [8.5, 10.5], "resolution": "10 km"},
           "flow": {"kind": "currents", "path": "cmems.nc"}, "planning": {"t_max": "6 days"},
           "vehicles": [{"name": "g", "start": "9°05'N 123°40'E", "goal": "9°30'N 125°10'E",
                         "speed": "25 cm/s"}]}
    path = tmp_path / "boxed.yaml"
    path.write_text(yaml.safe_dump(doc), encoding="utf-8")
    assert main(["check", str(path)]) == 2  # the file is not there yet: the box is printed first
    out = capsys.readouterr().out
    box = {k: float(v) for k, v in re.findall(r"--(\w+-\w+) (-?[\d.]+)\b", out)}
    dates = re.findall(r"--(start|end)-datetime (\S+)", out)
    # the points of a 1/12° file that lie inside the box, as a subsetting tool cuts them
    step = 1 / 12

    def inside(lo, hi):
        return np.arange(np.ceil(box[lo] / step), np.floor(box[hi] / step) + 1) * step

    lon = inside("minimum-longitude", "maximum-longitude")
    lat = inside("minimum-latitude", "maximum-latitude")
    (_, t0), (_, t1) = dates
    times = np.arange(np.datetime64(t0, "h"), np.datetime64(t1, "h") + 1, np.timedelta64(6, "h"))
    testing.write_cmems_like(tmp_path / "cmems.nc", lon=lon, lat=lat, times=times)
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 0


@pytest.fixture(scope="module")
def forecast(tmp_path_factory):
    """A CMEMS-like forecast: one file, and the same cut into days (as daily downloads are)."""
    folder = tmp_path_factory.mktemp("forecast")
    times = np.datetime64("2024-03-01T00:00") + np.arange(9) * np.timedelta64(1, "D")
    testing.write_cmems_like(folder / "whole.nc", lon=np.arange(122.0, 127.01, 0.25),
                             lat=np.arange(8.0, 11.01, 0.25), times=times)
    with xr.open_dataset(folder / "whole.nc") as ds:
        for k in range(0, 9, 3):
            ds.isel(time=slice(k, k + 3)).to_netcdf(folder / f"day-{k}.nc")
        ds.to_zarr(folder / "whole.zarr", zarr_format=2)  # (consolidated metadata is format 2)
    return folder


def _mission(path, folder, out):
    import yaml

    doc = {"name": "forecast", "units": "SI", "start_date": "2024-03-01T12:00:00Z",
           "domain": {"lon": [123.0, 126.0], "lat": [8.5, 10.5], "resolution": "10 km"},
           "flow": {"kind": "currents", "path": path},
           "vehicles": [{"name": "g", "start": "9°05'N 123°40'E", "goal": "9°30'N 125°10'E",
                         "speed": "25 cm/s"}], "outputs": {"figure": False}}
    scenario = folder / f"{out}.yaml"
    scenario.write_text(yaml.safe_dump(doc), encoding="utf-8")
    return main(["run", str(scenario), "--out", str(folder / out), "--quiet"])


@pytest.mark.parametrize("path", ["day-*.nc", ["day-0.nc", "day-3.nc", "day-6.nc"], "whole.zarr"])
def test_a_glob_a_list_and_zarr_read_as_the_one_file(forecast, path):
    name = "glob" if isinstance(path, str) and "*" in path else "list" if isinstance(path, list) else "zarr"
    assert _mission("whole.nc", forecast, f"whole-{name}") == 0
    assert _mission(path, forecast, name) == 0
    got, whole = (forecast / n / "routes.csv" for n in (name, f"whole-{name}"))
    assert got.read_bytes() == whole.read_bytes()


def test_an_opendap_url_that_cannot_be_reached_is_one_line(forecast, capsys):
    assert _mission("https://127.0.0.1:9/thredds/dodsC/nothing", forecast, "url") == 2
    err = capsys.readouterr().err
    assert "cannot open it as OPeNDAP" in err and err.count("\n") == 1


def test_a_gap_in_the_currents_is_named_not_filled(forecast, capsys):
    with xr.open_dataset(forecast / "whole.nc") as ds:
        gap = ds.load()
    name = next(n for n in gap.data_vars if "eastward" in gap[n].attrs.get("standard_name", ""))
    gap[name][{"time": 2, "latitude": 5, "longitude": 8}] = np.nan  # at sea, in one record only
    gap.to_netcdf(forecast / "gap.nc")
    assert _mission("gap.nc", forecast, "gap") == 2
    err = capsys.readouterr().err
    assert f"variable {name!r} is NaN at time 2024-03-03" in err and "but has values there at other" in err
    assert err.count("\n") == 1


@pytest.mark.parametrize(("make", "message"), [
    (lambda p: p.mkdir(), "flow.bottom = 'bottom': not a NetCDF file"),
    (lambda p: xr.Dataset({"a": ("x", [1.0]), "b": ("x", [2.0])}).to_netcdf(p),
     "flow.bottom = 'bottom': need a variable deptho (the sea-floor depth, m), or a file of one "
     "variable; it holds a, b"),
])
def test_a_bad_bottom_file_names_the_key(forecast, make, message, capsys):
    import yaml

    make(forecast / "bottom")
    path = forecast / "bottom-mission.yaml"
    mission = {"name": "bottom", "units": "SI", "start_date": "2024-03-01T12:00:00Z",
               "domain": {"lon": [123.0, 126.0], "lat": [8.5, 10.5], "resolution": "10 km"},
               "flow": {"kind": "currents", "path": "whole.nc", "bottom": "bottom"},
               "vehicles": [{"name": "g", "start": "9°05'N 123°40'E", "goal": "9°30'N 125°10'E",
                             "speed": "25 cm/s"}], "outputs": {"figure": False}}
    path.write_text(yaml.safe_dump(mission), encoding="utf-8")
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert message in err and err.count("\n") == 1, err
    import shutil

    shutil.rmtree(forecast / "bottom") if (forecast / "bottom").is_dir() else (forecast / "bottom").unlink()


def test_a_glob_that_matches_nothing(forecast, capsys):
    assert _mission("nothing-*.nc", forecast, "none") == 2
    assert "flow.path = 'nothing-*.nc': no file matches" in capsys.readouterr().err


def test_a_run_from_a_file_redraws_and_runs_again_from_its_own_folder(forecast, tmp_path, monkeypatch):
    assert _mission("whole.nc", forecast, "redraw") == 0
    out = forecast / "redraw"
    kept = __import__("yaml").safe_load((out / "scenario.yaml").read_text())
    assert kept["flow"]["path"] == str(forecast / "whole.nc")
    monkeypatch.chdir(tmp_path)  # from elsewhere
    assert main(["plot", str(out)]) == 0
    assert main(["run", str(out / "scenario.yaml"), "--out", str(tmp_path / "again"), "--quiet"]) == 0
    assert (tmp_path / "again" / "routes.csv").read_bytes() == (out / "routes.csv").read_bytes()


def test_a_backtracking_failure_is_said_in_lon_lat_and_dates(tmp_path, capsys, monkeypatch):
    import sys

    import yaml

    from oceanreach.errors import BacktrackFailure

    problem = build(validate(OPEN_SEA), base=tmp_path)
    x, y = problem.geo.projection.forward(131.0, 13.0)

    def failing(problem, report):
        raise BacktrackFailure("walked back to {0} at {t}: lost", route="glider", points=[(x, y)],
                               t=86400.0 + 1800.0)

    monkeypatch.setattr(sys.modules["oceanreach.scenarios.run"], "_plan", failing)
    path = tmp_path / "open-sea.yaml"
    path.write_text(yaml.safe_dump(OPEN_SEA), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet"]) == 1
    err = capsys.readouterr().err
    assert err == ("oceanreach: failed: route 'glider': walked back to 13°00.0'N 131°00.0'E at "
                   "2026-02-06T00:30Z: lost\n"), err


def test_a_start_front_or_formation_failure_is_said_in_lon_lat_and_dates(tmp_path, capsys, monkeypatch):
    """Any error at places of the grid (a start front that folds, a formation with no feasible
    pattern), not only a backtracking failure: exit 2 (the input's), in lon/lat and dates."""
    import sys

    import yaml

    from oceanreach.errors import PlacedError
    from oceanreach.formation import FormationInfeasible

    problem = build(validate(OPEN_SEA), base=tmp_path)
    x, y = problem.geo.projection.forward(131.0, 13.0)
    path = tmp_path / "open-sea.yaml"
    path.write_text(yaml.safe_dump(OPEN_SEA), encoding="utf-8")
    errors = (PlacedError("the start front from {0} at {t} folds", points=[(x, y)], t=1800.0),
              FormationInfeasible("at {t} (leader at {0}) no reachable points", points=[(x, y)], t=1800.0))
    for k, error in enumerate(errors):
        def failing(problem, report, error=error):
            raise error

        monkeypatch.setattr(sys.modules["oceanreach.scenarios.run"], "_plan", failing)
        assert main(["run", str(path), "--out", str(tmp_path / f"out{k}"), "--quiet"]) == 2
        err = capsys.readouterr().err
        assert "13°00.0'N 131°00.0'E" in err and "2026-02-05T00:30Z" in err, err

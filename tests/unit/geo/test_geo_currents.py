"""open_currents and regrid on generated Copernicus-Marine-, HYCOM- and CF-like files.

The files hold ``u = U(t, lat, lon) p(z)`` with U linear and p constant on each layer
(tests/support/current_files.py), so every depth mean below is derived by hand from the layer edges.
"""

import importlib.util
from datetime import datetime

import dask.array as dsa
import numpy as np
import pytest
import xarray as xr

from oceanreach.errors import InvalidInput
from oceanreach.flows.gridded import GriddedFlow
from oceanreach.geo.currents import MAX_SPEED, open_currents, regrid
from support import current_files as testing

P_U = np.array(testing.PROFILE_U)
P_V = np.array(testing.PROFILE_V)
# Copernicus-Marine-like levels 5, 15, 30, 60, 100, 150, 250, 350, 450, 600 m: layer edges halfway,
# 0, 10, 22.5, 45, 80, 125, 200, 300, 400, 525, 675. Over 0-400 m the layers inside weigh:
H_CMEMS = np.array([10, 12.5, 22.5, 35, 45, 75, 100, 100])  # sum 400; 450 and 600 m weigh nothing
# Shallow box, floor 110 m: levels 5..100 m wet (centre above the floor), 150 m and below NaN.
H_SHALLOW = np.array([10, 12.5, 22.5, 35, 45])  # NaN levels weigh nothing: [0, 125] m
H_SHALLOW_BOTTOM = np.array([10, 12.5, 22.5, 35, 30])  # bottom=deptho caps it: [0, 110] m
# HYCOM-like levels 0, 10, 20, 50, 100, 200, 300, 400, 500, 1000 m: edges 0, 5, 15, 35, 75, 150,
# 250, 350, 450, ...; 400 m is a level, whose layer [350, 450] is half inside 0-400 m.
H_HYCOM = np.array([5, 10, 20, 40, 75, 100, 100, 50])  # sum 400
H_HYCOM_SHALLOW = np.array([5, 10, 20, 40, 75, 100])  # floor 250 m: levels 0..200 wet, [0, 250] m

F32 = {"rtol": 0, "atol": 1e-7}  # uo, vo stored as float32: 2**-24 relative on |u| < 1 m/s
F64 = {"rtol": 0, "atol": 1e-14}  # round-off only (HYCOM int16 packing holds these values exactly)


def mean(h, p):
    return (h * p[: h.size]).sum() / h.sum()


def analytic(field, ds):
    """U, V of ``field`` on the (time, lat, lon) grid of ``ds``."""
    t, lat, lon = ds.time.values[:, None, None], ds.lat.values[None, :, None], ds.lon.values[None, None, :]
    return field.horizontal(lon, lat, t)


def index(ds, lon, lat):
    return {"lon": int(np.argmin(abs(ds.lon.values - lon))), "lat": int(np.argmin(abs(ds.lat.values - lat)))}


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("currents")
    return {
        "cmems": testing.write_cmems_like(d / "cmems.nc", static_path=d / "cmems_static.nc"),
        "static": d / "cmems_static.nc",
        "hycom": testing.write_hycom_like(d / "hycom.nc"),
        "cf": testing.write_cf_like(d / "cf.nc"),
        "cf2d": testing.write_cf_like(d / "cf2d.nc", depth=False, units="m s-1"),
        "dir": d,
    }


@pytest.fixture
def cmems_ds(files):
    with xr.open_dataset(files["cmems"]) as ds:
        return ds.load()


# -- layouts --------------------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("name", "layout", "variables"),
    [
        ("cmems", "copernicus-marine", "uo, vo"),
        ("hycom", "hycom", "water_u, water_v"),
        ("cf", "cf", "eastward_current, northward_current"),
    ],
)
def test_layout_detected_and_normalised(files, name, layout, variables):
    assert files[name].stat().st_size < 1e6
    ds = open_currents(files[name])
    assert ds.attrs["source_layout"] == layout
    assert ds.attrs["source_variables"] == variables
    assert ds.attrs["source_file"] == str(files[name])
    for var, sn in (("u", "eastward_sea_water_velocity"), ("v", "northward_sea_water_velocity")):
        assert ds[var].dims == ("time", "lat", "lon")
        assert ds[var].attrs["standard_name"] == sn
        assert ds[var].attrs["units"] == "m s-1"
        assert ds[var].attrs["cell_methods"] == "depth: mean"
        assert isinstance(ds[var].data, dsa.Array)  # lazy until computed
    assert np.all(np.diff(ds.lon) > 0) and np.all(np.diff(ds.lat) > 0)
    assert ds.lon.min() >= -180 and ds.lon.max() < 180
    assert ds.lon.attrs["units"] == "degrees_east" and ds.lat.attrs["units"] == "degrees_north"
    np.testing.assert_array_equal(ds.depth_bnds, [0.0, 400.0])
    assert ds.depth.attrs["bounds"] == "depth_bnds"


def test_hycom_longitudes_0_360_and_hours_since_2000(files):
    with xr.open_dataset(files["hycom"], decode_times=False) as raw:
        assert raw.time.attrs["units"].startswith("hours since 2000-01-01")
        hours = raw.time.values
        assert raw.lon.min() == 230  # the file is 0-360
    ds = open_currents(files["hycom"])
    np.testing.assert_array_equal(ds.lon, np.arange(-130.0, -110.0))
    expected = np.datetime64("2000-01-01T00:00", "ns") + (hours * 3600).astype("timedelta64[s]")
    np.testing.assert_array_equal(ds.time.values, expected)
    assert ds.time.values[0] == np.datetime64("2024-03-01T00:00")
    # A region in either convention selects the same cells.
    a = open_currents(files["hycom"], region=(235, 245, 32, 36))
    b = open_currents(files["hycom"], region=(-125, -115, 32, 36))
    xr.testing.assert_identical(a.drop_attrs(deep=False), b.drop_attrs(deep=False))
    np.testing.assert_array_equal(a.lon, np.arange(-126.0, -113.0))


def test_global_0_360_file_wraps_across_greenwich(files):
    path = testing.write_hycom_like(files["dir"] / "global.nc", lon=np.arange(0.0, 360.0, 10.0))
    ds = open_currents(path).compute()
    np.testing.assert_array_equal(ds.lon, np.arange(-180.0, 180.0, 10.0))
    u, _ = analytic(testing.HYCOM, ds)
    deep = testing.HYCOM.floor(*np.meshgrid(ds.lon, ds.lat)) > 1000
    np.testing.assert_allclose(ds.u.values[:, deep], (u * mean(H_HYCOM, P_U))[:, deep], **F64)
    near = open_currents(path, region=(-15, 15, 32, 36))  # cells from both ends of the file
    np.testing.assert_array_equal(near.lon, [-20.0, -10.0, 0.0, 10.0, 20.0])
    np.testing.assert_array_equal(near.u, ds.u.sel(lon=near.lon, lat=near.lat))


# -- the depth mean -------------------------------------------------------------------------------


def test_cmems_depth_mean_is_the_thickness_weighted_mean(files):
    ds = open_currents(files["cmems"]).compute()
    u, v = analytic(testing.CMEMS, ds)
    floor = testing.CMEMS.floor(*np.meshgrid(ds.lon, ds.lat))
    deep, shallow = floor > 1000, floor == 110
    assert deep.sum() > 400 and shallow.sum() == 9
    np.testing.assert_allclose(ds.u.values[:, deep], (u * mean(H_CMEMS, P_U))[:, deep], **F32)
    np.testing.assert_allclose(ds.v.values[:, deep], (v * mean(H_CMEMS, P_V))[:, deep], **F32)
    np.testing.assert_allclose(ds.u.values[:, shallow], (u * mean(H_SHALLOW, P_U))[:, shallow], **F32)
    np.testing.assert_allclose(ds.v.values[:, shallow], (v * mean(H_SHALLOW, P_V))[:, shallow], **F32)
    assert np.isnan(ds.u.values[:, floor == 0]).all() and np.isnan(ds.v.values[:, floor == 0]).all()
    assert np.isfinite(ds.u.values[:, floor > 0]).all()
    assert ds.attrs["depth_min"] == 0 and ds.attrs["depth_max"] == 400


def test_bottom_caps_the_interval_in_shallow_columns(files):
    with xr.open_dataset(files["static"]) as static:
        ds = open_currents(files["cmems"], bottom=static.deptho.load()).compute()
    plain = open_currents(files["cmems"]).compute()
    u, v = analytic(testing.CMEMS, ds)
    floor = testing.CMEMS.floor(*np.meshgrid(ds.lon, ds.lat))
    shallow = floor == 110
    np.testing.assert_allclose(ds.u.values[:, shallow], (u * mean(H_SHALLOW_BOTTOM, P_U))[:, shallow], **F32)
    np.testing.assert_allclose(ds.v.values[:, shallow], (v * mean(H_SHALLOW_BOTTOM, P_V))[:, shallow], **F32)
    xr.testing.assert_equal(ds.u.where(~shallow), plain.u.where(~shallow))  # deep and land unchanged


def test_hycom_depth_mean_with_400_m_as_a_level(files):
    ds = open_currents(files["hycom"]).compute()
    u, v = analytic(testing.HYCOM, ds)
    floor = testing.HYCOM.floor(*np.meshgrid(ds.lon, ds.lat))
    deep, shallow = floor > 1000, floor == 250
    np.testing.assert_allclose(ds.u.values[:, deep], (u * mean(H_HYCOM, P_U))[:, deep], **F64)
    np.testing.assert_allclose(ds.v.values[:, deep], (v * mean(H_HYCOM, P_V))[:, deep], **F64)
    np.testing.assert_allclose(ds.u.values[:, shallow], (u * mean(H_HYCOM_SHALLOW, P_U))[:, shallow], **F64)
    assert np.isnan(ds.u.values[:, floor == 0]).all()


def test_cf_file_in_cm_per_s_with_heights_and_latitudes_north_to_south(files):
    with xr.open_dataset(files["cf"]) as raw:
        assert raw.y.values[0] > raw.y.values[-1] and raw.z.attrs["positive"] == "up"
        assert raw.eastward_current.attrs["units"] == "cm/s"
    ds = open_currents(files["cf"]).compute()
    u, v = analytic(testing.CF, ds)
    deep = testing.CF.floor(*np.meshgrid(ds.lon, ds.lat)) > 1000
    np.testing.assert_allclose(ds.u.values[:, deep], (u * mean(H_CMEMS, P_U))[:, deep], **F64)
    np.testing.assert_allclose(ds.v.values[:, deep], (v * mean(H_CMEMS, P_V))[:, deep], **F64)


def test_depth_interval_between_level_centres(files):
    # depth=(20, 100): [20, 22.5] of the 15 m layer, [22.5, 45], [45, 80], and [80, 100] of the 100 m one.
    h = np.array([2.5, 22.5, 35, 20])
    ds = open_currents(files["cmems"], depth=(20, 100), region=(118, 119, 12, 13)).compute()
    u, _ = analytic(testing.CMEMS, ds)
    np.testing.assert_allclose(ds.u.values, u * (h * P_U[1:5]).sum() / 80, **F32)
    np.testing.assert_array_equal(ds.depth_bnds, [20.0, 100.0])


def test_file_without_depth_is_used_as_it_is(files):
    ds = open_currents(files["cf2d"]).compute()
    u, v = analytic(testing.CF, ds)
    sea = testing.CF.floor(*np.meshgrid(ds.lon, ds.lat)) > 0
    np.testing.assert_allclose(ds.u.values[:, sea], (u * P_U[0])[:, sea], **F64)
    np.testing.assert_allclose(ds.v.values[:, sea], (v * P_V[0])[:, sea], **F64)
    assert ds.u.attrs["standard_name"] == "surface_eastward_sea_water_velocity"
    assert "cell_methods" not in ds.u.attrs and "depth" not in ds.coords
    assert ds.attrs["depth_averaging"].startswith("none")


# -- subsetting -----------------------------------------------------------------------------------


def test_region_keeps_one_cell_beyond_each_edge(files):
    ds = open_currents(files["cmems"], region=(119.1, 120.4, 9.1, 10.9))  # grid step 0.25 degrees
    np.testing.assert_array_equal(ds.lon, np.arange(119.0, 120.51, 0.25))
    np.testing.assert_array_equal(ds.lat, np.arange(9.0, 11.01, 0.25))
    on_nodes = open_currents(files["cmems"], region=(119.0, 120.0, 9.0, 10.0))
    np.testing.assert_array_equal(on_nodes.lon, np.arange(118.75, 120.251, 0.25))
    edge = open_currents(files["cmems"], region=(118.0, 119.0, 8.0, 9.0))  # no cell beyond the file
    assert edge.lon.values[0] == 118.0 and edge.lat.values[0] == 8.0


@pytest.mark.parametrize(
    ("region", "message"),
    [
        ((0.0, 1.0, 0.0, 1.0), "covers lon 118 to 125, lat 8 to 13"),
        ((124.0, 126.0, 9.0, 10.0), "covers lon 118 to 125"),
        ((120.0, 119.0, 9.0, 10.0), "west < east"),
        ((170.0, 190.0, 9.0, 10.0), "antimeridian"),
        ((119.0, 120.0, 10.0, 95.0), "north <= 90"),
        ((119.0, 120.0), "(west, east, south, north)"),
    ],
)
def test_region_errors(files, region, message):
    with pytest.raises(InvalidInput, match=message.replace("(", r"\(").replace(")", r"\)")):
        open_currents(files["cmems"], region=region)


def test_time_window_keeps_one_record_each_side(files):
    days = np.datetime64("2024-03-01") + np.arange(6).astype("timedelta64[D]")
    for window in [
        ("2024-03-02T12:00", "2024-03-03T12:00Z"),
        (datetime(2024, 3, 2, 12), datetime(2024, 3, 3, 12)),
        (np.datetime64("2024-03-02T12"), np.datetime64("2024-03-03T12:00")),
    ]:
        ds = open_currents(files["cmems"], time=window)
        np.testing.assert_array_equal(ds.time.values, days[1:4])
    ds = open_currents(files["cmems"], time=("2024-03-01", "2024-03-06")).compute()
    np.testing.assert_array_equal(ds.time.values, days)
    u, _ = analytic(testing.CMEMS, ds)  # the values follow their records
    np.testing.assert_allclose(ds.u.values[:, 20, 2], u[:, 20, 2] * mean(H_CMEMS, P_U), **F32)


@pytest.mark.parametrize(
    ("window", "message"),
    [
        (("2024-04-01", "2024-04-02"), "2024-03-01T00:00:00 to 2024-03-06T00:00:00"),
        (("2024-02-28", "2024-03-02"), "within the span"),
        (("2024-03-03", "2024-03-02"), "start <= end"),
        (("yesterday", "2024-03-02"), "'yesterday' is not a date"),
        ("2024-03-02", "need \\(start, end\\)"),
    ],
)
def test_time_errors(files, window, message):
    with pytest.raises(InvalidInput, match=message):
        open_currents(files["cmems"], time=window)


def test_in_memory_dataset_and_chunks_none(files, cmems_ds):
    lazy = open_currents(cmems_ds)
    assert isinstance(lazy.u.data, dsa.Array)
    eager = open_currents(files["cmems"], chunks=None)
    assert isinstance(eager.u.data, np.ndarray)
    xr.testing.assert_allclose(lazy.u.compute(), eager.u, **F32)


# -- bad files ------------------------------------------------------------------------------------


def test_missing_variables_lists_those_present(cmems_ds):
    ds = cmems_ds.rename(uo="east", vo="north")
    for var in ("east", "north"):
        ds[var].attrs = {"units": "m s-1"}
    ds["thetao"] = ds.east.assign_attrs(standard_name="sea_water_potential_temperature")
    with pytest.raises(InvalidInput, match=r"uo/vo.*water_u/water_v.*'east', 'north', 'thetao \(sea_water"):
        open_currents(ds)
    with pytest.raises(InvalidInput, match=r"v='northward'\): no such variable.*'east'"):
        open_currents(ds, u="east", v="northward")
    with pytest.raises(InvalidInput, match="name both variables"):
        open_currents(ds, u="east")
    named = open_currents(ds, u="east", v="north")
    assert named.attrs["source_layout"] == "named"


@pytest.mark.parametrize("units", ["furlongs", "", "m", "m s-2", "degrees_north", "m/"])
def test_units_not_a_speed(cmems_ds, units):
    cmems_ds.vo.attrs["units"] = units
    with pytest.raises(InvalidInput, match=f"'vo'.*units '{units}'; need a speed"):
        open_currents(cmems_ds)


@pytest.mark.parametrize(("units", "scale"), [
    ("m/s", 1.0), ("meters per second", 1.0), ("m.s-1", 1.0), ("m s**-1", 1.0), ("cm s-1", 100.0),
    ("centimeters/second", 100.0), ("meter second-1", 1.0), ("m sec-1", 1.0), ("mm/s", 1000.0),
    ("knots", 3600.0 / 1852.0),
])
def test_unit_spellings(cmems_ds, units, scale):
    ds = cmems_ds.assign(uo=cmems_ds.uo.astype(float) * scale, vo=cmems_ds.vo.astype(float) * scale)
    ds.uo.attrs["units"] = ds.vo.attrs["units"] = units
    out = open_currents(ds, region=(118, 119, 12, 13)).compute()
    u, _ = analytic(testing.CMEMS, out)
    np.testing.assert_allclose(out.u, u * mean(H_CMEMS, P_U), **F32)


def test_nan_in_the_sea_names_variable_time_and_place(cmems_ds):
    at = index(cmems_ds.rename(latitude="lat", longitude="lon"), 121.5, 11.0)
    cmems_ds.uo[3, 2, at["lat"], at["lon"]] = np.nan  # 2024-03-04, 30 m: a gap, not land
    with pytest.raises(
        InvalidInput, match=r"'uo' is NaN at time 2024-03-04T00:00:00, depth 30 m, lat 11, lon 121.5"
    ):
        open_currents(cmems_ds)


def test_nan_below_the_levels_used_is_ignored(cmems_ds):
    cmems_ds.uo[3, 9, 0, 0] = np.nan  # 600 m, outside 0-400 m
    open_currents(cmems_ds)


def test_speed_above_the_bound_is_a_units_mistake(cmems_ds):
    ds = cmems_ds.assign(uo=cmems_ds.uo * 100.0)  # cm/s labelled m s-1
    ds.uo.attrs["units"] = "m s-1"
    with pytest.raises(InvalidInput, match=rf"reaches \d+.* m/s at .*below {MAX_SPEED:g} m/s.*units='m s-1'"):
        open_currents(ds)


def test_wrong_dimensions(cmems_ds):
    members = xr.concat([cmems_ds, cmems_ds], dim="member")
    with pytest.raises(InvalidInput, match=r"'uo'.*\(member: 2, time: 6.*'member' is none of them"):
        open_currents(members)
    projected = cmems_ds.rename(latitude="y", longitude="x")
    for c in ("x", "y"):
        projected[c].attrs = {"units": "m"}
    with pytest.raises(InvalidInput, match="no longitude and latitude"):
        open_currents(projected)
    with pytest.raises(InvalidInput, match="'uo' has dimensions"):
        open_currents(cmems_ds.assign(vo=cmems_ds.vo.isel(depth=0)))


def test_bad_paths_depth_and_bottom(files, cmems_ds):
    with pytest.raises(InvalidInput, match="no such file"):
        open_currents(files["dir"] / "missing.nc")
    text = files["dir"] / "notes.nc"
    text.write_text("not a netcdf file")
    with pytest.raises(InvalidInput, match="cannot read it as NetCDF"):
        open_currents(text)
    with pytest.raises(InvalidInput, match=r"reach only to 675 m \(deepest level 600 m\)"):
        open_currents(cmems_ds, depth=(0, 1000))
    with pytest.raises(InvalidInput, match="0 <= top < bottom"):
        open_currents(cmems_ds, depth=(400, 0))
    with xr.open_dataset(files["static"]) as static:
        deptho = static.deptho.load()
    with pytest.raises(InvalidInput, match="need depth positive down"):
        open_currents(cmems_ds, bottom=-deptho)
    with pytest.raises(InvalidInput, match="does not hold every point"):
        open_currents(cmems_ds, bottom=deptho.isel(longitude=slice(0, 10)))


def test_zarr_folder(files, cmems_ds):
    folder = files["dir"] / "cmems.zarr"
    if importlib.util.find_spec("zarr") is None:
        folder.mkdir()
        with pytest.raises(InvalidInput, match="needs the zarr package"):
            open_currents(folder)
    else:
        cmems_ds.to_zarr(folder)
        xr.testing.assert_allclose(open_currents(folder).u, open_currents(cmems_ds).u)


# -- regrid ---------------------------------------------------------------------------------------


def linear_ds(lon, lat, times, land=None, chunks=None):
    t = np.arange(len(times))[:, None, None]
    u = 0.2 + 0.03 * lon[None, None, :] - 0.05 * lat[None, :, None] + 0.01 * t
    v = -0.1 + 0.02 * lon[None, None, :] + 0.04 * lat[None, :, None] - 0.02 * t
    if land is not None:
        u, v = np.where(land, np.nan, u), np.where(land, np.nan, v)
    ds = xr.Dataset(
        {"u": (("time", "lat", "lon"), u, {"units": "m s-1"}), "v": (("time", "lat", "lon"), v)},
        coords={"time": times, "lat": lat, "lon": lon},
    )
    return ds.chunk(chunks) if chunks else ds


def target_grid(rng, lon_range, lat_range, shape=(7, 9)):
    """A rotated, slightly irregular planning grid's lon/lat (like a projection's cells)."""
    a, b = np.meshgrid(np.linspace(0, 1, shape[1]), np.linspace(0, 1, shape[0]))
    lon = lon_range[0] + (lon_range[1] - lon_range[0]) * (0.8 * a + 0.2 * b)
    lat = lat_range[0] + (lat_range[1] - lat_range[0]) * (0.7 * b + 0.3 * a * a)
    return lon + rng.uniform(-0.01, 0.01, lon.shape), lat


def test_regrid_reproduces_a_linear_field_exactly():
    lon = np.array([-3.0, -2.6, -1.5, -1.0, 0.2, 1.0, 2.5])  # non-uniform on purpose
    lat = np.array([40.0, 40.4, 41.5, 42.0, 43.1])
    times = np.datetime64("2024-03-01") + np.arange(3).astype("timedelta64[h]")
    tlon, tlat = target_grid(np.random.default_rng(3), (-2.9, 2.4), (40.1, 42.9))
    for chunks in (None, {"time": 1}):
        out = regrid(linear_ds(lon, lat, times, chunks=chunks), tlon, tlat)
        assert out.u.dims == ("time", "y", "x") and out.lon.dims == ("y", "x")
        assert isinstance(out.u.data, dsa.Array) == (chunks is not None)
        k = np.arange(3)[:, None, None]
        np.testing.assert_allclose(out.u, 0.2 + 0.03 * tlon - 0.05 * tlat + 0.01 * k, rtol=0, atol=1e-14)
        np.testing.assert_allclose(out.v, -0.1 + 0.02 * tlon + 0.04 * tlat - 0.02 * k, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(out.lon, tlon)
    np.testing.assert_array_equal(out.time, times)


def test_regrid_land_never_bleeds_into_the_sea():
    lon, lat = np.arange(0.0, 5.01, 0.5), np.arange(10.0, 13.01, 0.5)
    land = (lon[None, :] >= 1.5) & (lon[None, :] <= 3.0) & (lat[:, None] >= 11.0) & (lat[:, None] <= 12.0)
    ds = xr.Dataset(
        {
            "u": (("time", "lat", "lon"), np.where(land, np.nan, 0.7)[None].repeat(2, 0)),
            "v": (("time", "lat", "lon"), np.where(land, np.nan, -0.3)[None].repeat(2, 0)),
        },
        coords={"time": np.arange(2.0), "lat": lat, "lon": lon},
    )
    tlon, tlat = np.meshgrid(np.arange(0.0, 5.0, 0.1), np.arange(10.0, 13.0, 0.1))
    target_land = (tlon >= 1.7) & (tlon <= 2.8) & (tlat >= 11.2) & (tlat <= 11.8)
    out = regrid(ds, tlon, tlat, land=target_land)
    assert np.isnan(out.u.values[:, target_land]).all() and np.isnan(out.v.values[:, target_land]).all()
    # Sea points between a sea node and a land node get the sea value, not a mix with 0 or NaN.
    np.testing.assert_array_equal(out.u.values[:, ~target_land], 0.7)
    np.testing.assert_array_equal(out.v.values[:, ~target_land], -0.3)
    np.testing.assert_array_equal(regrid(ds, tlon, tlat).u, 0.7)  # no mask: filled everywhere


def test_regrid_of_an_opened_file_matches_the_analytic_mean(files):
    ds = open_currents(files["cmems"], region=(120.5, 125.0, 8.0, 13.0))
    tlon, tlat = target_grid(np.random.default_rng(5), (120.6, 124.9), (8.1, 12.9))
    # Targets whose four nodes (0.25 degrees apart) are all deep sea.
    deep = np.all(
        [testing.CMEMS.floor(tlon + a, tlat + b) > 1000 for a in (-0.25, 0.25) for b in (-0.25, 0.25)], 0
    )
    assert deep.sum() > 30
    out = regrid(ds, xr.DataArray(tlon, dims=("y", "x"), coords={"x": np.arange(9.0) * 3e3}), tlat)
    np.testing.assert_array_equal(out.x, np.arange(9.0) * 3e3)
    u, v = testing.CMEMS.horizontal(tlon[None], tlat[None], ds.time.values[:, None, None])
    np.testing.assert_allclose(out.u.values[:, deep], (u * mean(H_CMEMS, P_U))[:, deep], **F32)
    np.testing.assert_allclose(out.v.values[:, deep], (v * mean(H_CMEMS, P_V))[:, deep], **F32)
    assert out.u.attrs["cell_methods"] == "depth: mean" and out.attrs["source_layout"] == "copernicus-marine"


def test_regrid_errors():
    lon, lat = np.arange(0.0, 5.01, 0.5), np.arange(10.0, 13.01, 0.5)
    ds = linear_ds(lon, lat, np.arange(2.0))
    tlon, tlat = np.meshgrid(np.arange(0.0, 5.0, 0.5), np.arange(10.0, 13.0, 0.5))
    with pytest.raises(
        InvalidInput, match=r"target lon spans -1 to 3.5 degrees, outside the currents' lon 0 to 5"
    ):
        regrid(ds, tlon - 1.0, tlat)
    with pytest.raises(InvalidInput, match="one shape"):
        regrid(ds, tlon, tlat[:-1])
    with pytest.raises(InvalidInput, match="bool array of shape"):
        regrid(ds, tlon, tlat, land=np.zeros(tlon.shape))
    with pytest.raises(InvalidInput, match="variables u, v"):
        regrid(ds.rename(u="uo"), tlon, tlat)


def test_results_feed_gridded_flow(files):
    ds = open_currents(files["hycom"])
    flow = GriddedFlow(ds, x="lon", y="lat")  # straight on lon/lat ...
    assert flow.time_origin == np.datetime64("2024-03-01T00:00")
    u, v = flow.velocity(np.array([-121.0]), np.array([31.0]), 3 * 3600.0)
    ref = ds.sel(lon=-121.0, lat=31.0).isel(time=1).compute()
    np.testing.assert_allclose([u[0], v[0]], [ref.u, ref.v], rtol=0, atol=1e-14)
    tlon, tlat = np.meshgrid(np.arange(-121.0, -117.0), np.arange(31.0, 33.0))
    out = regrid(ds, tlon, tlat).assign_coords(x=np.arange(4) * 1e5, y=np.arange(2) * 1e5)
    u, _ = GriddedFlow(out).velocity(np.array([1e5]), np.array([1e5]), 0.0)  # ... or on a planning grid
    np.testing.assert_allclose(u, ds.u.sel(lon=-120.0, lat=32.0).isel(time=0), rtol=0, atol=1e-14)

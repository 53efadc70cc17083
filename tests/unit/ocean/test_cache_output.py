"""Cached model runs and the run -> flow / NetCDF helpers, on a tiny lid-driven cavity."""

import numpy as np
import pytest
import xarray as xr

import oceanreach as orc
from oceanreach.ocean import cavity
from oceanreach.ocean.cache import cache_key, cached_run, default_cache_dir
from oceanreach.ocean.output import read_netcdf, to_flow, with_walls, write_netcdf

PARAMS = {"re": 100.0, "n": 8}
T_END, SAVE_EVERY = 1.0, 0.25  # 16 steps of dt = 0.0625 (CFL 0.5 at the lid speed, h = 1/8)


class Counting:
    """A factory that counts how often the model is built (each build is one run)."""

    def __init__(self):
        self.calls = 0
        self.__name__ = self.__qualname__ = "tiny_cavity"
        self.__module__ = __name__

    def __call__(self, **params):
        self.calls += 1
        return cavity(**params)


@pytest.fixture(scope="module")
def run():
    return cavity(**PARAMS).run(T_END, save_every=SAVE_EVERY)


def test_second_call_reads_the_cache(tmp_path):
    factory = Counting()
    first = cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path)
    second = cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path)
    assert factory.calls == 1
    assert first.identical(second)
    assert len(list(tmp_path.glob("*.nc"))) == 1 and not list(tmp_path.glob(".*"))


def test_a_changed_parameter_or_time_reruns(tmp_path):
    factory = Counting()
    cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path)
    cached_run(factory, {**PARAMS, "re": 200.0}, T_END, SAVE_EVERY, cache_dir=tmp_path)
    cached_run(factory, PARAMS, 2 * T_END, SAVE_EVERY, cache_dir=tmp_path)
    cached_run(factory, PARAMS, T_END, None, cache_dir=tmp_path)
    assert factory.calls == 4
    # 100 and 100.0 build the same model: one key
    cached_run(factory, {"re": 100, "n": 8}, T_END, SAVE_EVERY, cache_dir=tmp_path)
    assert factory.calls == 4


def test_key_covers_config_params_times_and_version(monkeypatch):
    key = cache_key(cavity, PARAMS, T_END, SAVE_EVERY)
    assert key == cache_key(cavity, dict(reversed(PARAMS.items())), T_END, SAVE_EVERY)
    assert key != cache_key(orc.ocean.double_gyre, PARAMS, T_END, SAVE_EVERY)
    assert key != cache_key(cavity, PARAMS, T_END, 0.5)
    monkeypatch.setattr(orc, "__version__", "0.0.0-other")
    assert key != cache_key(cavity, PARAMS, T_END, SAVE_EVERY)


def test_unhashable_parameter_is_refused(tmp_path):
    with pytest.raises(orc.InvalidInput, match="params"):
        cached_run(Counting(), {**PARAMS, "numerics": object()}, T_END, SAVE_EVERY, cache_dir=tmp_path)


@pytest.mark.parametrize("damage", ["garbage", "truncated", "other key"])
def test_a_damaged_cache_file_is_recomputed(tmp_path, damage):
    factory = Counting()
    good = cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path)
    (path,) = tmp_path.glob("*.nc")
    if damage == "garbage":
        path.write_bytes(b"not a netcdf file")
    elif damage == "truncated":
        path.write_bytes(path.read_bytes()[:200])
    else:
        write_netcdf(good.assign_attrs(cache_key="0" * 64), path)
    with pytest.warns(RuntimeWarning, match="cache file"):
        again = cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path)
    assert factory.calls == 2
    assert again.identical(good)
    assert cached_run(factory, PARAMS, T_END, SAVE_EVERY, cache_dir=tmp_path).identical(good)
    assert factory.calls == 2


def test_default_cache_dir_from_environment(monkeypatch, tmp_path):
    monkeypatch.setenv("OCEANREACH_CACHE", str(tmp_path / "c"))
    assert default_cache_dir() == tmp_path / "c"
    monkeypatch.delenv("OCEANREACH_CACHE")
    assert default_cache_dir().parts[-2:] == (".cache", "oceanreach")


def test_netcdf_round_trip_keeps_fields_coords_and_attrs(run, tmp_path):
    path = write_netcdf(run, tmp_path / "sub" / "cavity.nc")
    back = read_netcdf(path)
    for name in ("u", "v", "p", "div_max"):
        np.testing.assert_array_equal(back[name].values, run[name].values)  # float64, lossless
        assert back[name].attrs == run[name].attrs
    for name in ("time", "x", "y"):
        np.testing.assert_array_equal(back[name].values, run[name].values)
        assert back[name].attrs == run[name].attrs
    assert back.attrs == {"Conventions": "CF-1.8", **run.attrs}
    for da in (*back.data_vars.values(), *back.coords.values()):
        assert {"units", "long_name"} <= set(da.attrs), da.name
    assert [p.name for p in path.parent.iterdir()] == ["cavity.nc"]  # no temporary left


def test_a_failed_write_leaves_the_old_file(run, tmp_path):
    path = write_netcdf(run, tmp_path / "cavity.nc")
    with pytest.raises(orc.InvalidInput, match="attrs"):
        write_netcdf(run.assign_attrs(bad={"a": 1}), path)
    assert read_netcdf(path).identical(read_netcdf(write_netcdf(run, tmp_path / "again.nc")))


def test_walls_carry_the_boundary_conditions(run):
    walled = with_walls(run)
    assert walled.x.values[[0, -1]].tolist() == [0.0, 1.0]
    assert walled.y.values[[0, -1]].tolist() == [0.0, 1.0]
    last = walled.isel(time=-1)
    np.testing.assert_array_equal(last.u.isel(y=-1, x=slice(1, -1)), 1.0)  # the lid
    np.testing.assert_array_equal(last.u.isel(x=0, y=slice(0, -1)), 0.0)   # west wall (corner: lid)
    np.testing.assert_array_equal(last.v.isel(y=slice(1, -1), x=0), 0.0)   # no slip
    xr.testing.assert_equal(last.u.isel(x=slice(1, -1), y=slice(1, -1)), run.u.isel(time=-1))


def test_to_flow_plans_a_route_in_the_cavity(run):
    flow = to_flow(run)
    assert flow.time_span() == (0.0, T_END)
    u, _ = flow.velocity(np.array([0.5, 0.0]), np.array([1.0, 0.5]), 0.5)
    assert u.tolist() == [1.0, 0.0]
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(32, 32))
    route = orc.plan(flow, grid, start=(0.3, 0.3), goal=(0.7, 0.7), speed=2.0, settings="fast")
    # still water: 0.5657 / 2 = 0.283; the cavity's weak recirculation changes it by little
    assert 0.2 < route.duration < 0.4, route.duration
    assert np.hypot(*(route.xy[-1] - (0.7, 0.7))) < 1 / 32
    assert route.miss_distance < 0.05


def test_key_covers_a_configurations_revision():
    def config(**kw):
        return cavity(**kw)

    key = cache_key(config, PARAMS, T_END, SAVE_EVERY)
    config.revision = 2  # its runs changed (say, a new initial state) with the same parameters
    assert cache_key(config, PARAMS, T_END, SAVE_EVERY) != key
    assert orc.ocean.strait.revision == 2  # the conduit's eddy replaced the transverse bump

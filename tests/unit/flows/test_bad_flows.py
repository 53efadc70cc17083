"""Flows refuse bad values with one FlowError naming the variable, the value and the place."""

import re

import numpy as np
import pytest
import xarray as xr

import oceanreach as orc
from oceanreach.errors import FlowError, InvalidInput
from oceanreach.flows import FunctionFlow
from oceanreach.flows.gridded import GriddedFlow

X = np.array([0.0, 1.0, 2.0, 3.0])
Y = np.array([0.0, 1.0, 2.0])
T = np.array([0.0, 10.0, 20.0])


def records(t=T):
    """u = 0.1 + 0.01 x, v = -0.05 + 0.02 y + 0.001 t on (time, y, x)."""
    tt, yy, xx = np.meshgrid(t, Y, X, indexing="ij")
    return xr.Dataset({"u": (("time", "y", "x"), 0.1 + 0.01 * xx),
                       "v": (("time", "y", "x"), -0.05 + 0.02 * yy + 0.001 * tt)},
                      coords={"time": t, "y": Y, "x": X})


def with_values(ds, name, index, value):
    a = ds[name].values.copy()
    a[index] = value
    return ds.assign({name: (ds[name].dims, a)})


def land_of_the_corner():
    """The node (x, y) = (0, 0) is land, NaN in both components at every time."""
    land = np.zeros((Y.size, X.size), dtype=bool)
    land[0, 0] = True
    ds = with_values(records(), "u", (slice(None), 0, 0), np.nan)
    return with_values(ds, "v", (slice(None), 0, 0), np.nan), land


# ---- finding 1: NaN at a sea node is filled silently; a column of +inf is ignored -------------

def test_nan_at_a_sea_node_of_the_land_mask_is_named():
    ds, land = land_of_the_corner()
    ds = with_values(ds, "u", (1, 2, 3), np.nan)  # a sea node, (x, y) = (3, 2), in record t = 10
    with pytest.raises(FlowError, match=re.escape(
            "GriddedFlow variable 'u' is nan at (x, y) = (3, 2), t = 10, a sea node of land=")):
        GriddedFlow(ds, land=land)


def test_the_land_mask_may_be_a_variable_of_the_dataset():
    ds, land = land_of_the_corner()
    ds = ds.assign(mask=(("y", "x"), land))
    ds = with_values(ds, "v", (2, 1, 2), -np.inf)
    with pytest.raises(FlowError, match=re.escape(
            "GriddedFlow variable 'v' is -inf at (x, y) = (2, 1), t = 20, a sea node of land='mask'")):
        GriddedFlow(ds, land="mask")


@pytest.mark.filterwarnings("error")
def test_nan_on_masked_land_is_the_land_of_nan_in_the_file():
    ds, land = land_of_the_corner()
    masked, by_nan = GriddedFlow(ds, land=land), GriddedFlow(ds)
    rng = np.random.default_rng(1)
    px, py = rng.uniform(0, 3, 200), rng.uniform(0, 2, 200)
    for t in (0.0, 5.0, 20.0):
        for a, b in zip(masked.velocity(px, py, t), by_nan.velocity(px, py, t), strict=True):
            np.testing.assert_array_equal(a, b)
    # a node the mask calls land is land, whatever it holds
    finite = with_values(with_values(ds, "u", (slice(None), 0, 0), 5.0), "v", (slice(None), 0, 0), 5.0)
    np.testing.assert_array_equal(GriddedFlow(finite, land=land).velocity(px, py, 5.0)[0],
                                  by_nan.velocity(px, py, 5.0)[0])
    assert GriddedFlow(finite, land=land).max_speed(0.0, 20.0) == by_nan.max_speed(0.0, 20.0)
    assert GriddedFlow(ds, land=land).scaled(2.0).max_speed(0.0, 20.0) == 2.0 * by_nan.max_speed(0.0, 20.0)


def test_a_column_of_inf_is_refused():
    """Before: the column was taken for land (a plan's arrival times were those without it and
    max_speed was 0.05)."""
    ds = with_values(records(), "u", (slice(None), slice(None), 2), np.inf)
    with pytest.raises(FlowError, match=re.escape(
            "GriddedFlow variable 'u' is inf at (x, y) = (2, 0), t = 0 (3 such node(s) in this record); "
            "currents must be finite (land is NaN")):
        GriddedFlow(ds)


def test_inf_in_a_renamed_variable_of_a_dated_file_names_both():
    ds = with_values(records(), "v", (2, 0, 1), -np.inf).rename(u="uo", v="vo")
    ds = ds.assign_coords(time=np.datetime64("2024-03-01T00:00", "ns") + (T * 3600).astype("timedelta64[s]"))
    with pytest.raises(FlowError, match=re.escape(
            "GriddedFlow variable 'vo' (v) is -inf at (x, y) = (1, 0), t = 72000 "
            "(2024-03-01T20:00:00")):
        GriddedFlow(ds, u="uo", v="vo")


def test_lazy_data_are_checked_record_by_record_when_loaded():
    ds = with_values(records(), "u", (2, 1, 1), np.inf).chunk({"time": 1})
    flow = GriddedFlow(ds)  # (reading the whole file to check it is not the constructor's job)
    u, _ = flow.velocity(np.array([0.5, 1.5]), np.array([0.5, 0.5]), 0.0)
    assert np.isfinite(u).all()
    with pytest.raises(FlowError, match=re.escape("variable 'u' is inf at (x, y) = (1, 1), t = 20")):
        flow.velocity(np.array([0.5, 1.5]), np.array([0.5, 0.5]), 15.0)


def test_inf_in_a_steady_flow_names_no_time():
    ds = with_values(records(), "u", (0, 2, 0), np.inf).isel(time=0, drop=True)
    with pytest.raises(FlowError, match=re.escape(
            "variable 'u' is inf at (x, y) = (0, 2) of the steady field")):
        GriddedFlow(ds)


@pytest.mark.parametrize(("land", "pattern"), [
    (np.zeros((4, 3), dtype=bool), r"^GriddedFlow land: shape \(4, 3\); need \(y, x\) = \(3, 4\)"),
    (np.full((3, 4), 0.5), r"^GriddedFlow land: values .*need booleans \(True on land\)"),
    ("mask", r"^GriddedFlow land='mask': no such variable; the dataset has \['u', 'v'\]"),
    (3, r"^GriddedFlow land = 3: need None, a variable name or an array of bool"),
])
def test_a_bad_land_mask_is_named(land, pattern):
    with pytest.raises(InvalidInput, match=pattern):
        GriddedFlow(records(), land=land)


# ---- finding 2: a complex-valued FunctionFlow gives only a ComplexWarning ---------------------

@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(("fn", "component"), [
    (lambda x, y, t: (x + 1j * y, 0.0 * x), "u"),
    (lambda x, y, t: (0.0 * x, np.exp(1j * x) + 0 * y), "v"),
])
def test_complex_values_are_refused(fn, component):
    flow = FunctionFlow(fn)
    with pytest.raises(FlowError, match=re.escape(
            f"FunctionFlow(<lambda>, steady=False) returned complex values for {component} "
            "(dtype complex128)")):
        flow.velocity(np.linspace(0, 1, 5), np.linspace(0, 1, 5), 0.0)


@pytest.mark.filterwarnings("error")
def test_a_plan_in_a_complex_flow_is_refused():
    def fn(x, y, t):
        return 0.1 + 0j * x + 0 * y, 0.0 * x + 0 * y

    with pytest.raises(FlowError, match=r"returned complex values for u"):
        orc.plan(FunctionFlow(fn), orc.Grid(x=(0, 1), y=(0, 1), shape=(20, 20)), start=(0.2, 0.2),
                 goal=(0.8, 0.8), speed=1.0)


# ---- finding 5: wrong shapes give a bare numpy error; the callable's own errors pass unwrapped -

def test_arrays_of_the_wrong_shape_are_named():
    def sliced(x, y, t):
        return np.zeros(3), np.zeros(3)

    with pytest.raises(FlowError, match=re.escape(
            "FunctionFlow(sliced, steady=False) returned u of shape (3,) for points of shape (5,)")) as info:
        FunctionFlow(sliced).velocity(np.zeros(5), np.zeros(5), 0.0)
    assert isinstance(info.value.__cause__, ValueError)


@pytest.mark.parametrize(("returned", "pattern"), [
    (0.5, r"returned 0\.5 \(float\); fn\(x, y, t\) must return a pair \(u, v\)"),
    ((1.0, 2.0, 3.0), r"returned a tuple of 3; fn\(x, y, t\) must return a pair \(u, v\)"),
    (("fast", 0.0), r"returned u = 'fast': need numbers"),
])
def test_a_result_that_is_not_two_arrays_of_numbers_is_named(returned, pattern):
    with pytest.raises(FlowError, match=r"^FunctionFlow\(<lambda>, steady=False\) " + pattern):
        FunctionFlow(lambda x, y, t: returned).velocity(np.zeros(2), np.zeros(2), 0.0)


def test_an_error_of_the_callable_is_wrapped_and_chained():
    cause = KeyError("the record for this hour is not in the table " * 5)

    def lookup(x, y, t):
        raise cause

    with pytest.raises(FlowError) as info:
        FunctionFlow(lookup).velocity(np.zeros(2), np.zeros(2), 7.5)
    msg = str(info.value)
    assert msg.startswith("FunctionFlow(lookup, steady=False) raised KeyError: 'the record for")
    assert "at t = 7.5" in msg
    echoed = msg.split("raised KeyError: ")[1].split(" at t = ")[0]
    assert len(echoed) <= 60 and echoed.endswith("...")
    assert info.value.__cause__ is cause


def test_an_error_of_the_callable_is_named_by_plan():
    def broken(x, y, t):
        return 1 / 0

    with pytest.raises(FlowError, match=r"^FunctionFlow\(broken, steady=False\) raised "
                                        r"ZeroDivisionError: division by zero at t = "):
        orc.plan(FunctionFlow(broken), orc.Grid(x=(0, 1), y=(0, 1), shape=(20, 20)), start=(0.2, 0.2),
                 goal=(0.8, 0.8), speed=1.0)


def test_an_oceanreach_error_of_the_callable_passes_as_it_is():
    inner = GriddedFlow(records())

    def outside(x, y, t):
        return inner.velocity(x + 10.0, y, t)

    with pytest.raises(FlowError, match=r"^point \(x=10, y=0\) is outside the flow's extent"):
        FunctionFlow(outside).velocity(np.zeros(2), np.zeros(2), 0.0)

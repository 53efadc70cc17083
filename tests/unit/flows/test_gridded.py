"""GriddedFlow: bilinear-in-space, linear-in-time interpolation of an xarray Dataset."""

import numpy as np
import pytest
import xarray as xr

from oceanreach.errors import FlowError, InvalidInput
from oceanreach.flows.gridded import GriddedFlow

X = np.array([-2.0, -1.3, 0.0, 0.4, 1.7, 3.0])  # non-uniform on purpose
Y = np.linspace(10.0, 14.0, 5)
T = np.array([0.0, 10.0, 25.0, 30.0, 40.0])
TOL = {"rtol": 1e-13, "atol": 1e-12}  # round-off only; the fields are O(10)


def lin_u(x, y, t):
    return 0.5 + 2.0 * x - 3.0 * y + 0.25 * t + 0.1 * x * y


def lin_v(x, y, t):
    return -1.0 + 0.75 * x + 1.5 * y - 0.125 * t


def make_ds(fu=lin_u, fv=lin_v, x=X, y=Y, t=T):
    tt = np.asarray(t, dtype=float)[:, None, None]
    yy, xx = y[None, :, None], x[None, None, :]
    return xr.Dataset(
        {
            "u": (("time", "y", "x"), np.broadcast_to(fu(xx, yy, tt), (len(t), len(y), len(x)))),
            "v": (("time", "y", "x"), np.broadcast_to(fv(xx, yy, tt), (len(t), len(y), len(x)))),
        },
        coords={"time": t, "y": y, "x": x},
    )


def random_points(rng, n=200):
    return rng.uniform(X[0], X[-1], n), rng.uniform(Y[0], Y[-1], n)


def test_bilinear_field_reproduced_at_random_points_and_times():
    flow = GriddedFlow(make_ds())
    assert not flow.steady
    assert flow.extent == ((-2.0, 3.0), (10.0, 14.0))
    rng = np.random.default_rng(1)
    times = np.concatenate([T, rng.uniform(T[0], T[-1], 20)])
    for t in times:
        px, py = random_points(rng)
        u, v = flow.velocity(px, py, t)
        np.testing.assert_allclose(u, lin_u(px, py, t), **TOL)
        np.testing.assert_allclose(v, lin_v(px, py, t), **TOL)
    cx, cy = np.array([X[0], X[-1], X[0], X[-1]]), np.array([Y[0], Y[0], Y[-1], Y[-1]])
    u, v = flow.velocity(cx, cy, T[-1])
    np.testing.assert_allclose(u, lin_u(cx, cy, T[-1]), **TOL)
    np.testing.assert_allclose(v, lin_v(cx, cy, T[-1]), **TOL)


@pytest.mark.parametrize("xshape", [(1, 9), (9,)])
def test_broadcast_grid_inputs(xshape):
    flow = GriddedFlow(make_ds())
    qx = np.linspace(X[0], X[-1], 9).reshape(xshape)
    qy = np.linspace(Y[0], Y[-1], 7)[:, None]
    u, v = flow.velocity(qx, qy, 17.5)
    assert u.shape == v.shape == (7, 9)
    np.testing.assert_allclose(u, lin_u(qx, qy, 17.5), **TOL)
    np.testing.assert_allclose(v, lin_v(qx, qy, 17.5), **TOL)
    u0, v0 = flow.velocity(0.2, 11.0, 3.0)
    assert u0.shape == v0.shape == ()
    assert u0 == pytest.approx(lin_u(0.2, 11.0, 3.0), rel=1e-14)


def test_time_knots_and_span():
    flow = GriddedFlow(make_ds())
    assert flow.time_span() == (0.0, 40.0)
    np.testing.assert_array_equal(flow.time_knots(12.0, 28.0), [10.0, 25.0, 30.0])
    np.testing.assert_array_equal(flow.time_knots(10.0, 25.0), [0.0, 10.0, 25.0, 30.0])
    np.testing.assert_array_equal(flow.time_knots(0.0, 40.0), T)
    np.testing.assert_array_equal(flow.time_knots(-5.0, 5.0), [0.0, 10.0])
    np.testing.assert_array_equal(flow.time_knots(33.0, 99.0), [30.0, 40.0])
    np.testing.assert_array_equal(flow.time_knots(26.0, 26.0), [25.0, 30.0])
    with pytest.raises(InvalidInput, match="t0=5"):
        flow.time_knots(5.0, 1.0)


def test_linear_between_knots_for_arbitrary_data():
    rng = np.random.default_rng(2)
    ds = make_ds()
    ds["u"] = ds.u.copy(data=rng.normal(size=ds.u.shape))
    ds["v"] = ds.v.copy(data=rng.normal(size=ds.v.shape))
    flow = GriddedFlow(ds)
    px, py = random_points(rng, 50)
    k0, k1 = flow.time_knots(11.0, 24.0)[:2]
    assert (k0, k1) == (10.0, 25.0)
    u0, v0 = flow.velocity(px, py, k0)
    u1, v1 = flow.velocity(px, py, k1)
    for t in (11.0, 17.0, 24.0):
        a = (t - k0) / (k1 - k0)
        u, v = flow.velocity(px, py, t)
        np.testing.assert_allclose(u, (1 - a) * u0 + a * u1, rtol=0, atol=1e-14)
        np.testing.assert_allclose(v, (1 - a) * v0 + a * v1, rtol=0, atol=1e-14)


def test_max_speed_over_overlapping_records_bounds_the_flow():
    rng = np.random.default_rng(3)
    ds = make_ds()
    ds["u"] = ds.u.copy(data=rng.normal(size=ds.u.shape) * np.arange(1, 6)[:, None, None])
    flow = GriddedFlow(ds)
    node = np.hypot(ds.u.values, ds.v.values).max(axis=(1, 2))
    assert flow.max_speed(12.0, 18.0) == node[1:3].max()  # records at 10 and 25
    assert flow.max_speed(10.0, 10.0) == node[1]
    assert flow.max_speed(0.0, 40.0) == node.max()
    bound = flow.max_speed(12.0, 18.0)
    px, py = random_points(rng, 500)
    for t in np.linspace(12.0, 18.0, 7):
        assert np.hypot(*flow.velocity(px, py, t)).max() <= bound


def test_steady_dataset_without_time():
    ds = make_ds().isel(time=1, drop=True)
    flow = GriddedFlow(ds)
    assert flow.steady
    assert flow.time_span() == (-np.inf, np.inf)
    assert flow.time_knots(0.0, 1e9) is None
    assert flow.time_origin is None
    px, py = random_points(np.random.default_rng(4))
    for t in (-1e9, 0.0, 1e9):
        u, v = flow.velocity(px, py, t)
        np.testing.assert_allclose(u, lin_u(px, py, 10.0), **TOL)
        np.testing.assert_allclose(v, lin_v(px, py, 10.0), **TOL)
    assert flow.max_speed(0.0, 1.0) == np.hypot(ds.u.values, ds.v.values).max()


def test_single_record_is_steady():
    flow = GriddedFlow(make_ds().isel(time=[2]))
    assert flow.steady
    u, _ = flow.velocity(0.5, 12.5, 1e6)
    assert u == pytest.approx(lin_u(0.5, 12.5, 25.0), rel=1e-14)


def land_flow():
    """u = 1 + 2x + 3y, v = 2 - x + y/2 on x = 0..3, y = 0..2, land on the 2x2 nodes x, y <= 1
    and, for u only, at node (3, 2), which makes that node land for both components."""
    x, y = np.arange(4.0), np.arange(3.0)
    u = 1 + 2 * x[None, :] + 3 * y[:, None]
    v = 2 - x[None, :] + 0.5 * y[:, None]
    u[:2, :2] = v[:2, :2] = np.nan
    u[2, 3] = np.nan
    ds = xr.Dataset({"u": (("y", "x"), u), "v": (("y", "x"), v)}, coords={"x": x, "y": y})
    return GriddedFlow(ds)


def fu(x, y):
    return 1 + 2 * x + 3 * y


def fv(x, y):
    return 2 - x + 0.5 * y


# point: its sea corners and their bilinear weights before renormalisation
SEA_NEIGHBOURS = [
    ((1.5, 0.5), [((2, 0), 1 / 4), ((2, 1), 1 / 4)]),  # the x = 1 corners are land
    ((1.5, 1.5), [((2, 1), 1 / 4), ((1, 2), 1 / 4), ((2, 2), 1 / 4)]),  # (1, 1) is land
    ((1.25, 1.75), [((2, 1), 1 / 16), ((1, 2), 9 / 16), ((2, 2), 3 / 16)]),
    ((2.5, 1.5), [((2, 1), 1 / 4), ((3, 1), 1 / 4), ((2, 2), 1 / 4)]),  # (3, 2): u is NaN
    ((2.0, 1.0), [((2, 1), 1.0)]),  # a sea node next to land
    ((2.5, 0.5), [((2, 0), 1 / 4), ((3, 0), 1 / 4), ((2, 1), 1 / 4), ((3, 1), 1 / 4)]),
]


@pytest.mark.filterwarnings("error")
@pytest.mark.parametrize(("point", "corners"), SEA_NEIGHBOURS)
def test_land_corners_do_not_poison_sea_points(point, corners):
    w = np.array([c[1] for c in corners])
    w /= w.sum()
    eu = sum(wi * fu(*node) for wi, (node, _) in zip(w, corners, strict=True))
    ev = sum(wi * fv(*node) for wi, (node, _) in zip(w, corners, strict=True))
    u, v = land_flow().velocity(*point, 0.0)
    assert u == pytest.approx(eu, rel=1e-14, abs=0)
    assert v == pytest.approx(ev, rel=1e-14, abs=0)


@pytest.mark.filterwarnings("error")
def test_fully_land_points_are_nan():
    flow = land_flow()
    u, v = flow.velocity(np.array([0.5, 0.0, 1.0]), np.array([0.5, 0.0, 0.25]), 0.0)
    assert np.isnan(u).all() and np.isnan(v).all()
    # the speed bound ignores land and the half-land node (3, 2), whose |V| would be the largest
    assert flow.max_speed(0.0, 0.0) == np.hypot(fu(2.0, 2.0), fv(2.0, 2.0))


def test_datetime64_time_coordinate():
    origin = np.datetime64("2024-03-01T00:00", "ns")
    hours = np.array([0, 6, 12])
    ds = make_ds(t=hours * 3600.0)
    ds = ds.assign_coords(time=origin + hours.astype("timedelta64[h]"))
    flow = GriddedFlow(ds)
    assert isinstance(flow.time_origin, np.datetime64)
    assert flow.time_origin == origin
    assert flow.time_span() == (0.0, 43200.0)
    np.testing.assert_array_equal(flow.time_knots(0.0, 30000.0), [0.0, 21600.0, 43200.0])
    s = (np.datetime64("2024-03-01T03:20") - flow.time_origin) / np.timedelta64(1, "s")
    assert s == 12000.0
    u, v = flow.velocity(0.1, 13.0, s)
    assert u == pytest.approx(lin_u(0.1, 13.0, s), rel=1e-14)
    assert v == pytest.approx(lin_v(0.1, 13.0, s), rel=1e-14)
    with pytest.raises(FlowError, match=r"t = 50000 .*\[0, 43200\].*seconds since 2024-03-01"):
        flow.velocity(0.0, 12.0, 50000.0)


@pytest.mark.parametrize("dims", [("y",), ("x", "y"), ("time", "y")])
def test_decreasing_coordinates_are_sorted(dims):
    ds = make_ds()
    flipped = ds.isel({d: slice(None, None, -1) for d in dims})
    assert flipped.y.values[0] > flipped.y.values[-1]
    flow, ref = GriddedFlow(flipped), GriddedFlow(ds)
    assert flow.extent == ((-2.0, 3.0), (10.0, 14.0))
    assert flow.time_span() == (0.0, 40.0)
    px, py = random_points(np.random.default_rng(5))
    u, v = flow.velocity(px, py, 27.0)
    np.testing.assert_allclose(u, lin_u(px, py, 27.0), **TOL)
    np.testing.assert_allclose(v, lin_v(px, py, 27.0), **TOL)
    ur, vr = ref.velocity(px, py, 27.0)
    np.testing.assert_array_equal(u, ur)
    np.testing.assert_array_equal(v, vr)


def test_out_of_extent_and_span_errors_name_the_value():
    flow = GriddedFlow(make_ds())
    with pytest.raises(FlowError, match=r"x=3\.5, y=12\).*x in \[-2, 3\], y in \[10, 14\]"):
        flow.velocity(np.array([0.0, 3.5]), 12.0, 5.0)
    with pytest.raises(FlowError, match=r"y=9\.5\)"):
        flow.velocity(np.zeros((1, 3)), np.array([[12.0], [9.5]]), 5.0)
    with pytest.raises(FlowError, match=r"t = 41 is outside .*\[0, 40\]"):
        flow.velocity(0.0, 12.0, 41.0)
    with pytest.raises(FlowError, match=r"t = -0\.5 "):
        flow.velocity(0.0, 12.0, -0.5)
    with pytest.raises(InvalidInput, match=r"shape \(3,\).*shape \(2,\)"):
        flow.velocity(np.zeros(3), np.full(2, 12.0), 5.0)


def test_invalid_datasets():
    ds = make_ds()
    with pytest.raises(InvalidInput, match=r"u='uo'.*\['u', 'v'\]"):
        GriddedFlow(ds, u="uo")
    with pytest.raises(InvalidInput, match=r"'lon'.*\('time', 'y', 'x'\)"):
        GriddedFlow(ds, x="lon")
    with pytest.raises(InvalidInput, match=r"'x' has 1 point"):
        GriddedFlow(ds.isel(x=[2]))
    with pytest.raises(InvalidInput, match=r"'depth'"):
        GriddedFlow(ds.expand_dims(depth=[0.0, 5.0]))
    with pytest.raises(InvalidInput, match=r"'y' repeats the value 12"):
        GriddedFlow(ds.isel(y=[0, 2, 2, 3]))
    with pytest.raises(InvalidInput, match=r"xarray\.Dataset"):
        GriddedFlow(ds.u)


def assert_same_flow(flow, ref):
    px, py = random_points(np.random.default_rng(6))
    for t in (0.0, 12.0, 40.0):
        np.testing.assert_array_equal(flow.velocity(px, py, t), ref.velocity(px, py, t))
    assert flow.max_speed(0.0, 40.0) == ref.max_speed(0.0, 40.0)


def test_lazy_netcdf_matches_eager(tmp_path):
    ds = make_ds()
    ds.to_netcdf(tmp_path / "flow.nc")
    with xr.open_dataset(tmp_path / "flow.nc") as lazy:
        assert_same_flow(GriddedFlow(lazy), GriddedFlow(ds))


def test_dask_backed_matches_eager():
    pytest.importorskip("dask")
    ds = make_ds()
    assert_same_flow(GriddedFlow(ds.chunk({"time": 1})), GriddedFlow(ds))


def test_lookup_table_locates_like_a_binary_search():
    # random coordinates, and the edge-padded centres of model output (half cells at the ends)
    from oceanreach.flows.gridded import _Axis

    rng = np.random.default_rng(7)
    coords = [np.unique(rng.uniform(-5, 5, rng.integers(3, 60))) for _ in range(60)]
    coords.append(np.concatenate([[0.0], (np.arange(60) + 0.5) / 60, [1.0]]))
    for c in coords:
        q = np.concatenate([rng.uniform(c[0], c[-1], 400), c])
        i, f = _Axis(c).locate(q)
        np.testing.assert_array_equal(i, np.clip(np.searchsorted(c, q, side="right") - 1, 0, c.size - 2))
        np.testing.assert_allclose(c[i] + f * (c[i + 1] - c[i]), q, rtol=0, atol=1e-12)


def test_sampler_at_fixed_points_equals_velocity():
    rng = np.random.default_rng(3)
    flow = GriddedFlow(make_ds())
    x, y = random_points(rng)
    at = flow.sampler(x, y)
    for t in (0.0, 3.7, 25.0, 39.9):
        for a, b in zip(at(t), flow.velocity(x, y, t), strict=True):
            np.testing.assert_array_equal(a, b)
        np.testing.assert_allclose(at(t)[0], lin_u(x, y, t), **TOL)


@pytest.mark.parametrize("components", [("u",), ("v",), ("u", "v"), ("v", "u")])
@pytest.mark.parametrize("flow_of", [lambda: GriddedFlow(make_ds()), land_flow])
def test_points_on_grid_rows_give_the_values_of_scattered_points(flow_of, components):
    # a row of x by a column of y takes the row-by-row path; the same points as a flat list
    # the general one: the two agree to the last bit, with and without land
    flow = flow_of()
    (x0, x1), (y0, y1) = flow.extent
    qx = np.linspace(x0, x1, 23)[None, :]
    qy = np.linspace(y0, y1, 17)[:, None]
    X2, Y2 = np.broadcast_arrays(qx, qy)
    t = 0.5 * sum(flow.time_span()) if not flow.steady else 0.0
    rows = flow.sampler(qx, qy, components)(t)
    flat = flow.sampler(X2.ravel(), Y2.ravel(), components)(t)
    for a, b in zip(rows, flat, strict=True):
        assert a.shape == (17, 23)
        np.testing.assert_array_equal(a, b.reshape(17, 23))
    assert np.isnan(rows[0]).any() == (flow_of is land_flow)


@pytest.mark.parametrize("flow_of", [lambda: GriddedFlow(make_ds()), land_flow])
def test_an_array_of_points_gives_a_sampler_s_values(flow_of):
    # a 1-D array of points takes its own path: the values of a fresh sampler to the last bit
    # (NaN where all corners are land), and the sampler's errors (a NaN point is outside)
    flow = flow_of()
    (x0, x1), (y0, y1) = flow.extent
    rng = np.random.default_rng(11)
    px = np.concatenate([[x0, x1], rng.uniform(x0, x1, 500)])
    py = np.concatenate([[y1, y0], rng.uniform(y0, y1, 500)])
    lo, hi = flow.time_span() if not flow.steady else (0.0, 1.0)
    for t in (lo, hi, 0.6 * lo + 0.4 * hi):
        for a, b in zip(flow.velocity(px, py, t), flow.sampler(px, py)(t), strict=True):
            assert a.shape == (502,)
            np.testing.assert_array_equal(a, b)
    assert np.isnan(flow.velocity(px, py, lo)[0]).any() == (flow_of is land_flow)
    for bad in ([x0, np.nan], [x0, x1 + 1.0]):
        with pytest.raises(FlowError, match=r"point \(x=.*\) is outside the flow's extent"):
            flow.velocity(np.array(bad), np.array([y0, y0]), lo)


@pytest.mark.parametrize("flow_of", [lambda: GriddedFlow(make_ds()), land_flow])
def test_one_point_gives_the_value_of_many(flow_of):
    # one point (a scalar, or an array of one) takes its own path: the same values to the last
    # bit as the same points in one array, NaN where all corners are land, and the same errors
    flow = flow_of()
    (x0, x1), (y0, y1) = flow.extent
    rng = np.random.default_rng(7)
    px = np.concatenate([[x0, x1, x0, x1], rng.uniform(x0, x1, 300)])
    py = np.concatenate([[y0, y0, y1, y1], rng.uniform(y0, y1, 300)])
    lo, hi = flow.time_span() if not flow.steady else (0.0, 1.0)
    for t in (lo, hi, 0.3 * lo + 0.7 * hi):
        many = flow.velocity(px, py, t)
        for k in range(px.size):
            one = flow.velocity(px[k], py[k], t)
            arr = flow.velocity(px[k:k + 1], py[k:k + 1], t)
            for c in range(2):
                assert np.ndim(one[c]) == 0 and arr[c].shape == (1,)
                np.testing.assert_array_equal([one[c]], [many[c][k]])
                np.testing.assert_array_equal(arr[c], many[c][k:k + 1])
    assert np.isnan(flow.velocity(px, py, lo)[0]).any() == (flow_of is land_flow)
    with pytest.raises(FlowError, match=r"point \(x=.*\) is outside the flow's extent"):
        flow.velocity(x1 + 1.0, y0, lo)


@pytest.mark.parametrize("flow_of", [lambda: GriddedFlow(make_ds()), land_flow])
def test_velocity_at_one_point_alternating_times(flow_of):
    # velocity_at keeps the records of the latest interval asked for: points asked for at
    # alternating times get the values of the array evaluation at each time, bit for bit
    flow = flow_of()
    (x0, x1), (y0, y1) = flow.extent
    rng = np.random.default_rng(11)
    px, py = rng.uniform(x0, x1, 200), rng.uniform(y0, y1, 200)
    lo, hi = flow.time_span() if not flow.steady else (0.0, 1.0)
    times = [lo, hi, 0.3 * lo + 0.7 * hi, 0.3 * lo + 0.7 * hi, 0.9 * lo + 0.1 * hi]
    many = [flow.velocity(px, py, t) for t in times]
    for k in range(px.size):
        q = k % len(times)
        u, v = flow.velocity_at(px[k], py[k], times[q])
        assert type(u) is float and type(v) is float
        np.testing.assert_array_equal([u, v], [many[q][0][k], many[q][1][k]])


@pytest.mark.parametrize("order", ["increasing", "random"])
def test_velocity_at_many_times_between_the_same_records(order):
    # velocity_at keeps the latest interval between two records (an integrator's stages fall
    # inside it): at any times, in any order, the values of the array evaluation, bit for bit
    ds = make_ds()
    ds["u"] = ds["u"].copy()
    ds["u"][:, :2, :2] = np.nan  # land: the sea weights renormalised, NaN where all is land
    flow = GriddedFlow(ds)
    (x0, x1), (y0, y1) = flow.extent
    lo, hi = flow.time_span()
    assert flow._tc.size > 3
    rng = np.random.default_rng(5)
    ts = np.concatenate([rng.uniform(lo, hi, 300), flow._tc])  # records themselves too
    ts = np.sort(ts) if order == "increasing" else rng.permutation(ts)
    px, py = rng.uniform(x0, x1, ts.size), rng.uniform(y0, y1, ts.size)
    for x, y, t in zip(px, py, ts, strict=True):
        u, v = flow.velocity_at(x, y, t)
        want = flow.velocity(np.array([x, x]), np.array([y, y]), t)
        np.testing.assert_array_equal([u, v], [want[0][0], want[1][0]])


def test_a_sampler_called_again_gives_the_values_of_a_fresh_one():
    # a sampler called more than once keeps its points' corners and weights (and the sea
    # weights of the first record's land mask): its values are those of a fresh evaluation to
    # the last bit, at the records and between them, also for a record whose land differs
    rng = np.random.default_rng(11)
    ds = make_ds()
    u = ds["u"].values.copy()
    v = ds["v"].values.copy()
    u[:, :2, :2] = v[:, :2, :2] = np.nan  # land in every record
    u[3, 4, 5] = np.nan  # and in record 3 only
    ds = ds.assign(u=(("time", "y", "x"), u), v=(("time", "y", "x"), v))
    x, y = random_points(rng, 500)
    x = np.concatenate([x, [X[0], X[1], X[-1]]])
    y = np.concatenate([y, [Y[0], Y[1], Y[-1]]])
    flow = GriddedFlow(ds)
    at = flow.sampler(x, y)
    times = [0.0, 10.0, 25.0, 27.5, 30.0, 35.0, 3.7, 40.0, 25.0]
    for t in times + times:
        fresh = GriddedFlow(ds).velocity(x, y, t)
        for a, b in zip(at(t), fresh, strict=True):
            np.testing.assert_array_equal(a, b)
    assert np.isnan(at(0.0)[0][-3])  # the corner (X[0], Y[0]) is land: NaN, not a number
    near = (x >= X[4]) & (y >= Y[3])  # the cell next to the node that is land in record 3
    assert np.isnan(at(30.0)[0][-1])  # the node itself
    near[-1] = False
    assert np.isfinite(at(30.0)[0][near]).all()
    assert not np.array_equal(at(30.0)[0][near], GriddedFlow(make_ds()).velocity(x[near], y[near], 30.0)[0])


def test_max_speed_of_successive_windows_is_that_of_a_fresh_flow():
    # successive calls reuse the records of the latest window while t0 and t1 stay between
    # the same records: each bound is the one a fresh flow gives (records' own times included)
    rng = np.random.default_rng(5)
    ds = make_ds()
    flow = GriddedFlow(ds)
    t0s = np.concatenate([T, rng.uniform(-5.0, 45.0, 200)])
    for t0 in t0s:
        for t1 in (t0, t0 + 0.5, t0 + 3.0, t0 + 12.0, *T[T >= t0]):
            assert flow.max_speed(t0, t1) == GriddedFlow(ds).max_speed(t0, t1), (t0, t1)


def test_scaled_multiplies_both_components_and_keeps_the_rest():
    ds = make_ds()
    u = ds["u"].values.copy()
    u[:, 1, 2] = np.nan  # land stays land
    flow = GriddedFlow(ds.assign(u=(ds["u"].dims, u)))
    twice = flow.scaled(2.0)
    rng = np.random.default_rng(5)
    x, y = random_points(rng)
    x[0], y[0] = X[2], Y[1]  # on the land node
    for t in (0.0, 12.5, 40.0):
        (u, v), (u2, v2) = flow.velocity(x, y, t), twice.velocity(x, y, t)
        np.testing.assert_array_equal(u2, 2.0 * u)  # a power of two: exact (NaN where NaN)
        np.testing.assert_array_equal(v2, 2.0 * v)
        assert np.isnan(u[0])
    assert twice.time_knots(0.0, 40.0).tolist() == flow.time_knots(0.0, 40.0).tolist()
    assert twice.max_speed(0.0, 40.0) == 2.0 * flow.max_speed(0.0, 40.0)

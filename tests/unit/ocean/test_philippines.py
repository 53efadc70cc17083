"""The synthetic Philippine ocean and the time-varying boundary inflow it needs, on tiny grids.

The configuration runs here on a synthetic mask (a meridional island chain with two gaps) in a
4° box at 25 km; the full run on the GSHHG coastline is ``validation/philippines_model.py``.
"""

import math

import numpy as np
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean import Boundaries, Boundary, OceanModel, Physics, to_flow
from oceanreach.ocean.parameters import Numerics
from oceanreach.ocean.philippines import (
    EARTH_RADIUS,
    M2_PERIOD,
    OMEGA,
    PhilippinesSetup,
    philippines,
    philippines_currents,
)

pytest.importorskip("oceanreach.geo.projection")
from oceanreach.geo.projection import GeoRegion

BOX = {"lon": (120.0, 124.0), "lat": (10.0, 14.0), "resolution": 25e3}
# NEC through the east side, Kuroshio and Mindanao Current east of the chain: only the tide
# (and eddies) cross the chain, so its net transport is exactly the tidal exchange
FORCING = {"nec_lat": (11.0, 13.0), "kuroshio_lon": (122.6, 123.6), "mindanao_lon": (122.6, 123.6),
           "itf_fraction": 0.0, "min_basin_cells": 3}
GAPS = ((11.2, 11.8), (12.6, 13.1))  # latitudes of the two straits through the chain


def chain_mask(lon_chain: float = 122.0) -> tuple[np.ndarray, int]:
    """Land: a one-cell meridional chain at ``lon_chain`` with two gaps; also its column."""
    region = GeoRegion(lon=BOX["lon"], lat=BOX["lat"], resolution=BOX["resolution"])
    lon, lat = region.cell_lonlat(region.grid())
    column = int(np.argmin(np.abs(lon[lon.shape[0] // 2] - lon_chain)))
    land = np.zeros(lon.shape, dtype=bool)
    land[:, column] = True
    for lo, hi in GAPS:
        land[(lat[:, column] > lo) & (lat[:, column] < hi), column] = False
    return land, column


def small(**overrides):
    land, column = chain_mask()
    params = {**BOX, **FORCING, "spinup": 0.0, **overrides}
    return philippines(land=land, **params), column


def test_nondimensional_numbers_follow_from_the_dimensional_ones():
    s = PhilippinesSetup()
    # phi0 = 11.5°N; by hand: 2 Ω sin(11.5°) = 2.9076e-5 1/s, 2 Ω cos(11.5°) / R = 2.2432e-11 1/(m s)
    assert s.lat0 == 11.5
    assert s.f0 == pytest.approx(2.9076e-5, rel=1e-4)
    assert s.beta == pytest.approx(2.2432e-11, rel=1e-4)
    n = s.nondimensional()
    L, U = 1e5, 1.0
    assert n["re"] == pytest.approx(U * L / 1e3, rel=1e-15)  # 100
    assert n["f0"] == pytest.approx(s.f0 * L / U, rel=1e-15)
    assert n["beta"] == pytest.approx(s.beta * L**2 / U, rel=1e-15)
    assert n["wind_amplitude"] == pytest.approx(0.1 * L / (1025.0 * 400.0 * U**2), rel=1e-15)
    # the Munk width (nu / beta)^(1/3) is the same in either unit system (≈ 35 km)
    munk = (1e3 / s.beta) ** (1 / 3)
    assert munk == pytest.approx(L * (1 / (n["re"] * n["beta"])) ** (1 / 3), rel=1e-12)
    assert 30e3 < munk < 40e3
    # the beta-plane is the tangent of 2 Ω sin(phi) at phi0: 1° (111 km) north it exceeds f by
    # f0 (1°)² / 2 (1° in radians) = 4.4e-9 1/s, 1.4e-4 of f, up to the cubic term (3 % of that)
    d = math.radians(1.0)
    exact = 2 * OMEGA * math.sin(math.radians(12.5))
    assert s.f0 + s.beta * EARTH_RADIUS * d - exact == pytest.approx(s.f0 * d**2 / 2, rel=0.05)
    # the model carries them, and its time step divides the snapshot interval
    model, _ = small()
    m = model.setup.nondimensional()
    assert model.physics.re == m["re"] and model.physics.beta == m["beta"]
    assert model.physics.f0 == m["f0"] and model.physics.wind_amplitude == m["wind_amplitude"]
    assert model.dt * model.setup.time_scale == pytest.approx(1800.0, rel=1e-12)  # 3600 / 2
    assert model.stepper.modulation.factor.period == pytest.approx(M2_PERIOD / 1e5, rel=1e-15)


def test_wind_is_from_the_north_east_and_stronger_to_the_north():
    model, _ = small()
    wind = model.physics.wind_stress
    x = np.array([0.0, 0.0])
    y = np.array([-1.5, 1.5])  # about 1.35° south and north of the centre
    tx, ty = wind(x, y)
    # blowing towards the south-west (on the central meridian the grid axes are east/north)
    np.testing.assert_allclose(tx, ty, rtol=1e-12)
    assert np.all(tx < 0)
    # magnitude 1 + 0.5 (phi - phi0) / 2° (half the 4° span)
    lat = model.projection.inverse(0.0 * x, y * 1e5)[1]
    np.testing.assert_allclose(np.hypot(tx, ty), 1 + 0.5 * (lat - 12.0) / 2.0, rtol=1e-9)


def _net_boundary_flux(model) -> float:
    s, g = model.state, model.grid
    return float((s.u[:, 0].sum() - s.u[:, -1].sum()) * g.dy + (s.v[0].sum() - s.v[-1].sum()) * g.dx)


def test_fluxes_balance_and_the_flow_stays_divergence_free():
    model, _ = small()
    g = model.grid
    nec = -model.state.u[:, -1].sum() * g.dy  # tide = sin(0) = 0 at the start
    # 0.25 m/s over 2° of latitude less half of each 0.5° cosine ramp: 1.5° of 111.2 km
    assert nec == pytest.approx(0.25 * 1.5 * 111.2e3 / 1e5, rel=0.01)
    for _ in range(12):  # through a quarter tidal period
        model.state = model.stepper.advance(model.state)
        # round-off of sums of ~30 face values of size 0.25
        assert abs(_net_boundary_flux(model)) < 1e-14
        div = np.abs((model.state.u[:, 1:] - model.state.u[:, :-1]) / g.dx
                     + (model.state.v[1:] - model.state.v[:-1]) / g.dy)[g.water]
        assert div.max() < 1e-12  # measured 3e-15 (|u| ~ 0.3, dx = 0.25)
    s = model.state
    kuroshio = s.v[-1].sum() * g.dx  # northward out of the north side
    mindanao = -s.v[0].sum() * g.dx  # southward out of the south side
    assert kuroshio == pytest.approx(0.35 * nec, rel=1e-12)
    assert mindanao == pytest.approx(0.65 * nec, rel=1e-12)
    tide = model.setup.tide_transport / 1e5  # nondimensional: m²/s / (U L)
    phase = math.sin(2 * math.pi * s.t / model.stepper.modulation.factor.period)
    assert -s.u[:, 0].sum() * g.dy == pytest.approx(tide * phase, rel=1e-12)  # out of the west side


def _best_period(t: np.ndarray, q: np.ndarray) -> float:
    """Period of the sinusoid (with a linear trend) that fits ``q(t)`` best, scanned over
    0.7–1.3 of the M2 period by steps of 0.1 %."""
    periods = np.linspace(0.7, 1.3, 601) * M2_PERIOD / 1e5
    residual = []
    for period in periods:
        w = 2 * np.pi / period
        A = np.column_stack([np.ones_like(t), t, np.cos(w * t), np.sin(w * t)])
        residual.append(np.linalg.lstsq(A, q, rcond=None)[1].sum())
    return float(periods[np.argmin(residual)])


def test_tidal_exchange_crosses_the_chain_with_the_m2_period():
    model, column = small()
    g, T = model.grid, model.setup.time_scale
    period = model.stepper.modulation.factor.period
    lat = model.projection.inverse(g.xf[column] * 1e5 + 0 * g.yc, g.yc * 1e5)[1]
    gap = (lat > GAPS[0][0]) & (lat < GAPS[0][1])
    times, total, strait = [], [], []
    while model.state.t < 5 * period:  # 62 h, 125 steps
        model.state = model.stepper.advance(model.state)
        u = model.state.u[:, column]
        times.append(model.state.t)
        total.append(u.sum() * g.dy)
        strait.append(u[gap].sum() * g.dy)
    times, total, strait = np.array(times), np.array(total), np.array(strait)
    # the whole tidal exchange crosses the chain (the sides west of it are walls): -tide, exact
    tide = model.setup.tide_transport / 1e5 * np.sin(2 * np.pi * times / period)
    np.testing.assert_allclose(total, -tide, atol=1e-13)
    # one strait takes a share that oscillates at the M2 period, on top of a drifting mean
    # (eddies): the frequency of the best least-squares fit a + b t + c cos(w t) + d sin(w t)
    measured = _best_period(times, strait) * T
    assert measured == pytest.approx(M2_PERIOD, rel=0.01)  # the scan's step is 0.1 %
    q = strait - np.polyval(np.polyfit(times, strait, 1), times)
    assert np.ptp(q) > 0.2 * np.ptp(total)  # a real share, not round-off


def test_land_has_zero_velocity_and_nan_output():
    model, _ = small()
    ds = model.run(7200.0)
    water, s = model.grid.water, model.state
    land_u = np.zeros(s.u.shape, dtype=bool)  # faces touching a land cell
    land_u[:, :-1] |= ~water
    land_u[:, 1:] |= ~water
    land_v = np.zeros(s.v.shape, dtype=bool)
    land_v[:-1] |= ~water
    land_v[1:] |= ~water
    assert land_u.any() and np.all(s.u[land_u] == 0.0) and np.all(s.v[land_v] == 0.0)
    last = ds.isel(time=-1)
    assert np.all(np.isnan(last.u.values[~water])) and np.all(np.isfinite(last.u.values[water]))
    np.testing.assert_array_equal(ds.land.values.astype(bool), ~water)


def test_output_is_in_metres_and_seconds(tmp_path):
    land, _ = chain_mask()
    params = {**BOX, **FORCING, "spinup": 2 * 3600.0, "duration": 3 * 3600.0, "land": land}
    ds = philippines_currents(cache_dir=tmp_path, **params)
    assert ds.u.dims == ("time", "y", "x") and ds.u.dtype == np.float32
    np.testing.assert_allclose(ds.time, [0.0, 3600.0, 7200.0, 10800.0])  # since the spin-up
    units = {"x": "m", "y": "m", "time": "s", "u": "m s-1", "v": "m s-1", "div_max": "s-1",
             "lon": "degrees_east", "lat": "degrees_north", "land": "1"}
    for name, unit in units.items():
        assert ds[name].attrs["units"] == unit and ds[name].attrs["long_name"]
    assert ds.lon.dims == ("y", "x") and 119.5 < float(ds.lon.min()) < float(ds.lon.max()) < 124.5
    assert float(ds.x[1] - ds.x[0]) == pytest.approx(25e3)
    assert ds.attrs["setup_spinup"] == 7200.0 and ds.attrs["setup_nec_lat_min"] == 11.0
    assert ds.attrs["dt_seconds"] == 1800.0 and ds.attrs["physics_re"] == pytest.approx(100.0)
    assert "synthetic" in ds.attrs["title"].lower()
    speed = np.hypot(ds.u, ds.v)
    assert 0.05 < float(speed.max()) < 2.0  # m/s: the 0.25 m/s NEC, not U = 1 nondimensional
    # a planner flow in metres and seconds
    flow = to_flow(ds)
    j, i = 7, 15
    u, v = flow.velocity(float(ds.x[i]), float(ds.y[j]), 3600.0)
    assert u == pytest.approx(float(ds.u[1, j, i]), rel=1e-6)
    assert v == pytest.approx(float(ds.v[1, j, i]), rel=1e-6)
    again = philippines_currents(cache_dir=tmp_path, **params)  # read back from the cache
    assert again.attrs["cache_key"] == ds.attrs["cache_key"]
    np.testing.assert_array_equal(again.u.values, ds.u.values)


@pytest.mark.parametrize(
    ("make", "match"),
    [
        (lambda: philippines(land=chain_mask()[0], colour="blue", **BOX), "unknown parameter 'colour'"),
        (lambda: philippines_currents(tide="M2"), "unknown parameter 'tide'"),
        (lambda: PhilippinesSetup(kuroshio_fraction=0.7, itf_fraction=0.4), "kuroshio_fraction"),
        (lambda: PhilippinesSetup(viscosity=0.0), "viscosity"),
        (lambda: PhilippinesSetup(nec_lat=(15.0, 12.0)), "nec_lat"),
        (lambda: philippines(land=np.zeros((3, 3), bool), **BOX), "land has shape"),
        (lambda: philippines(land=chain_mask()[0], **BOX, nec_lat=(20.0, 21.0)), "nec_lat"),
        (lambda: Boundaries(modulation=math.sin), "modulation"),
        (lambda: Boundary(kind="noslip", modulated_profile=np.ones_like), "modulated_profile"),
    ],
)
def test_invalid_inputs_name_the_field(make, match):
    with pytest.raises(InvalidInput, match=match):
        make()


def _plug(west: float, east: float) -> OceanModel:
    return OceanModel(
        grid=Grid(x=(0, 2), y=(0, 1), shape=(16, 8)),
        boundaries=Boundaries(
            west=Boundary(kind="inflow", profile=np.zeros_like, modulated_profile=lambda y: west + 0 * y),
            east=Boundary(kind="inflow", profile=np.zeros_like, modulated_profile=lambda y: east + 0 * y),
            south=Boundary(kind="freeslip"), north=Boundary(kind="freeslip"), modulation=math.sin),
        physics=Physics(re=10.0), numerics=Numerics(dt=0.05))


def test_modulated_inflow_gives_the_exact_oscillating_plug_flow():
    # u = sin(t), v = 0, p_x = -cos(t) solves Eq. (23) between free-slip walls: each step must
    # reproduce it to round-off (the boundary values and diffusion terms at t^{n+1})
    model = _plug(1.0, -1.0)
    for _ in range(40):
        model.state = model.stepper.advance(model.state)
        np.testing.assert_allclose(model.state.u, math.sin(model.state.t), atol=1e-12)
        np.testing.assert_allclose(model.state.v, 0.0, atol=1e-12)
    assert model.attrs()["boundary_modulation"] == "math.sin"
    with pytest.raises(InvalidInput, match="net modulated inflow"):
        _plug(1.0, -0.5)

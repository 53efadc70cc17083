"""The strait of Section 5.2 (1:3 sudden expansion) on coarse grids.

The long run on the paper's 660 x 60 grid, with the reattachment lengths, is
``validation/strait_expansion.py``.
"""

import numpy as np
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.ocean import StraitSetup, reattachment_lengths, strait
from oceanreach.ocean.strait import flux_through


def test_land_mask_is_the_conduit_and_the_expansion():
    model = strait(n=18)
    grid = model.grid
    assert grid.shape == (198, 18)
    water = grid.water
    # conduit: rows 6..11 (y in [1/3, 2/3]) wet for x < 1, the 18 first columns
    assert water[6:12, :18].all() and not water[:6, :18].any() and not water[12:, :18].any()
    assert np.count_nonzero(water[:, 0]) * grid.dy == pytest.approx(1 / 3)
    # expansion at x = 1: full width from column 18 (x in [1, 1 + 1/18]) on
    assert water[:, 18:].all()
    assert grid.xf[18] == pytest.approx(1.0)


def test_initial_perturbation_breaks_the_mirror_symmetry():
    calm = strait(n=18, perturbation=0.0).state
    # the potential flow of the inflow is mirror-symmetric about y = 1/2 to round-off
    assert np.abs(calm.u - calm.u[::-1]).max() < 1e-12
    assert np.abs(calm.v + calm.v[::-1]).max() < 1e-12
    eddy = strait(n=18)
    # the eddy is divergence-free as it is, so the projection keeps it whole: u faster on one
    # side of the conduit by the amplitude 0.05 (its discrete curl on the faces)
    gap = eddy.state.u - calm.u
    assert gap.max() == pytest.approx(0.05, rel=0.05) and gap.min() == pytest.approx(-0.05, rel=0.05)
    assert np.abs(gap[:, 19:]).max() < 1e-3  # in the conduit only (x <= 1: 18 columns)


def _asymmetry(model) -> float:
    # the largest |u(y) - u(1 - y)| over the largest |u| between x = 1.5 and 6
    u = 0.5 * (model.state.u[:, :-1] + model.state.u[:, 1:])[:, (model.grid.xc >= 1.5) & (model.grid.xc <= 6)]
    return float(np.abs(u - u[::-1]).max() / np.abs(u).max())


def test_the_jet_breaks_to_one_side_and_the_other_sign_is_its_mirror_image():
    """Re_h = 250 on 198 x 18 cells: unperturbed, the jet stays symmetric to round-off; with the
    eddy its asymmetry grows (measured 0.196 at t = 6 and 0.538 at t = 10), at t = 6 the first
    zone on the south wall longer than on the north (2.70 and 1.14 H) and the other way round for
    the opposite eddy: its flow is the mirror image (measured to 3.3e-13)."""
    runs = {a: strait(n=18, perturbation=a) for a in (0.05, -0.05, 0.0)}
    grown = []
    for t in (6.0, 10.0):
        for m in runs.values():
            m.run(t)
        assert _asymmetry(runs[0.0]) < 1e-10
        grown.append(_asymmetry(runs[0.05]))
        if t == 6.0:
            a, b = reattachment_lengths(runs[0.05]), reattachment_lengths(runs[-0.05])
            assert a["south"][0][1] > a["north"][0][1] + 1.0
            assert b["north"][0][1] == pytest.approx(a["south"][0][1], abs=1e-9)
        up, down = runs[0.05].state.u, runs[-0.05].state.u
        assert np.abs(up - down[::-1]).max() < 1e-9 * np.abs(up).max()
    assert 0.1 < grown[0] < grown[1]


def test_skewed_inflow_is_odd_and_carries_the_same_flux():
    plain, skewed = strait(n=18, perturbation=0.0), strait(n=18, perturbation=0.0, skew=0.1)
    u0, u1 = plain.state.u[:, 0], skewed.state.u[:, 0]
    wet = u0 > 0
    # uniform U = 1 in the conduit, tilted by ±10 %: faster on one side, slower on the other
    np.testing.assert_allclose(u0[wet], 1.0, rtol=0, atol=1e-14)
    tilt = u1[wet] - 1.0
    assert tilt.max() > 0.05 and tilt.min() < -0.05
    np.testing.assert_allclose(tilt, -tilt[::-1], rtol=0, atol=1e-14)  # odd about y = 1/2
    assert flux_through(skewed, 0) == pytest.approx(flux_through(plain, 0), abs=1e-14)


def test_spinup_starts_the_clock_on_a_developed_flow():
    spun = strait(n=12, spinup=0.5)
    assert spun.state.t == 0.0 and spun.state.step == 0
    ran = strait(n=12)
    ran.run(0.5)
    np.testing.assert_array_equal(spun.state.u, ran.state.u)  # the same state, the clock reset
    ds = spun.run(0.1, save_every=0.1)
    np.testing.assert_allclose(ds.time, [0.0, 0.1], atol=1e-12)
    assert ds.attrs["strait_spinup"] == 0.5


def test_run_conserves_mass_and_stays_divergence_free():
    model = strait(n=18)
    ds = model.run(2.0, save_every=1.0)
    assert ds.u.dims == ("time", "y", "x") and ds.v.dims == ("time", "y", "x")
    assert ds.u.shape == (3, 18, 198)
    np.testing.assert_allclose(ds.time, [0.0, 1.0, 2.0], atol=1e-9)
    assert ds.attrs["strait_re"] == 250.0 and ds.attrs["physics_re"] == pytest.approx(750.0)
    assert np.isnan(ds.u.isel(time=-1).values[0, 0])  # land
    assert np.isfinite(ds.u.isel(time=-1).values[:, 18:]).all()
    # round-off: |div| ~ 1e-16 U / dx, U ~ 1.5, dx = 1/18; measured 3e-15, 4e-15. The initial
    # projection starts from rest behind the inflow face (div = U / dx = 18 there, a Poisson
    # right-hand side div / dt = 9e3), so its round-off is larger: measured 2.5e-12
    assert float(ds.div_max[0]) < 1e-10
    assert float(ds.div_max[1:].max()) < 1e-13
    inflow = flux_through(model, 0)
    assert inflow == pytest.approx(1 / 3, abs=1e-14)
    # every column carries the inflow, the outflow included (discretely divergence-free)
    fluxes = model.state.u.sum(axis=0) * model.grid.dy
    assert np.abs(fluxes - inflow).max() < 1e-12  # measured 1e-15
    assert flux_through(model, -1) == pytest.approx(inflow, abs=1e-12)
    zones = reattachment_lengths(model)
    assert zones["south"] and zones["north"]  # corner eddies behind both steps


def test_inflow_develops_towards_the_parabola_in_a_long_conduit():
    # entrance length ~ 0.05 Re_h h = 0.33 at Re_h = 20: developed well before x = 2.
    # Re_h = 250 with the paper's 1-long conduit is far from developed: the peak at the
    # expansion is 1.27 on 24 cells per unit length (validation run: see its table).
    model = strait(n=24, re=20.0, length=3.0, conduit_length=2.0, perturbation=0.0)
    model.run(4.0)
    before = model.state.u.copy()
    model.run(5.0)
    assert np.abs(model.state.u - before).max() < 1e-4  # steady: measured ~1e-6
    grid = model.grid
    rows = slice(8, 16)  # the 8 conduit rows
    eta = (grid.yc[rows] - 1 / 3) * 3
    exact = 6 * eta * (1 - eta)  # mean 1, max 1.5
    profile = model.state.u[rows, 36]  # x = 1.5
    # discretisation error about 1.5 (cell / width)^2 = 0.023 for 8 cells (Poiseuille test)
    assert np.abs(profile - exact).max() < 0.03, profile
    assert profile.max() == pytest.approx(1.5 * (1 - (1 / 8) ** 2), abs=0.03)


@pytest.mark.parametrize(
    ("overrides", "words"),
    [
        ({"nn": 60}, "unknown parameter 'nn'"),
        ({"n": 20}, "conduit_width"),
        ({"n": 3}, "strait n = 3"),
        ({"n": True}, "strait n = True"),
        ({"n": 60.0}, "strait n = 60.0"),
        ({"re": 0.0}, "strait re = 0.0"),
        ({"re": "high"}, "strait re = 'high'"),
        ({"dt": -1e-3}, "strait dt = -0.001"),
        ({"perturbation": np.nan}, "strait perturbation = nan"),
        ({"t_end": 0.0}, "strait t_end = 0.0"),
        ({"conduit_width": 1.5}, "conduit_width = 1.5"),
        ({"conduit_length": 12.0}, "conduit_length = 12.0"),
        ({"skew": 1.0}, "strait skew = 1.0"),
        ({"spinup": -1.0}, "strait spinup = -1.0"),
    ],
)
def test_bad_overrides_name_the_key(overrides, words):
    with pytest.raises(InvalidInput, match=words.replace("(", r"\(").replace(".", r"\.")):
        strait(**overrides)


def test_default_setup_is_the_papers():
    setup = StraitSetup()
    assert setup.shape == (660, 60) and setup.conduit_rows == (20, 40)
    assert setup.re == 250.0 and setup.dt == 2e-3

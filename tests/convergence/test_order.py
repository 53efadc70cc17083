"""Measured order of convergence of the arrival time, per scheme preset, in a uniform current.

Exact solution. In a steady uniform current V with |V| < F the set reachable at τ is the disc of
radius F τ centred at s + V τ, so every point g = s + V T* + F T* (cos α, sin α) is reached
first at exactly T*, whatever α. Eight such goals (α = 0.3 + k π/4) are solved at once and the
error of a grid is the RMS of their arrival-time errors (one goal alone is noisy: its error
changes with its position inside its cell, and can change sign between grids).

The order is the slope of log(error) against log(h), fitted over the grids of a study, and the
local order log2(e(h) / e(h/2)) of the finest pair. Studies:

* ``preset``: the presets as they are (the start front is 3 cells or 5 % of the domain,
  whichever is larger: here 0.05 on every grid but the coarsest);
* ``r0``: the start front held at a fixed radius R0 = 0.06 (start_radius = R0 / h cells), with
  the preset's band half-width, the narrowest it allows (``Settings.rebuild_distance`` + 3
  cells: rebuilt most often) and 8 cells wider;
* ``norebuild``: fixed R0 and a band wider than the domain (band_width = 2 n cells), so the
  band is never rebuilt.

Findings (default CFL 0.8), RMS error over the 8 goals (fit over the study's grids; local =
finest pair; errors on h = 1/50, 1/100, 1/200, 1/400):

==========  ========  ====  =====  ==========================================
study       preset    fit   local  RMS error
==========  ========  ====  =====  ==========================================
preset      fast      0.98   1.02   9.21e-3  4.80e-3  2.37e-3
preset      default   2.07   2.02   1.25e-3  2.89e-4  7.12e-5
preset      accurate  2.03   1.98   2.72e-4  6.43e-5  1.63e-5
r0          fast      1.03   1.01   9.21e-3  4.37e-3  2.15e-3  1.07e-3
r0          default   2.12   2.00   1.25e-3  2.38e-4  5.90e-5  1.47e-5
r0          accurate  2.18   2.03   2.72e-4  6.09e-5  1.23e-5  2.99e-6
r0-narrow   fast      1.01   1.01   8.83e-3  4.33e-3  2.15e-3  1.07e-3
r0-narrow   default   2.03   1.99   1.03e-3  2.34e-4  5.88e-5  1.48e-5
r0-narrow   accurate  2.08   2.06   2.17e-4  6.07e-5  1.25e-5  2.99e-6
r0-wide     fast      1.09   1.01   1.04e-2  4.43e-3  2.16e-3  1.07e-3
r0-wide     default   2.23   2.02   1.61e-3  2.56e-4  6.08e-5  1.50e-5
r0-wide     accurate  2.24   2.05   3.13e-4  6.09e-5  1.24e-5  3.00e-6
norebuild   fast      1.14   1.06   1.08e-2  4.64e-3  2.23e-3
norebuild   default   2.49   2.27   1.97e-3  3.02e-4  6.27e-5
norebuild   accurate  2.44   2.31   3.67e-4  6.13e-5  1.24e-5
==========  ========  ====  =====  ==========================================

"fast" (Godunov, Euler) is first order, "default" (ENO2, SSP-RK2) and "accurate" (WENO5,
SSP-RK3) second order: the splitting, the MC advection and the band rebuild are second order,
so WENO5 lowers the constant, not the order. Two things made this so: the start front of fixed
size computed by characteristics (a disc of 3 cells, shrinking with h, capped every preset
below first order), and the rebuild's curvature correction of the chords and quadratic
crossings (distances to the chords of a convex front are too large by their sagitta, O(h²) per
rebuild, O(h) over a solve). The band is rebuilt before a step reads its clamped edge
(``Settings.rebuild_distance``), so even the narrowest band the settings allow keeps the order.
"""

import numpy as np
import pytest

import oceanreach as orc

F = 1.0
V = np.array([0.3, 0.2])
START = np.array([0.35, 0.35])
T_STAR = 0.35
ALPHAS = 0.3 + np.arange(8) * np.pi / 4
GOALS = [tuple(START + V * T_STAR + F * T_STAR * np.array([np.cos(a), np.sin(a)])) for a in ALPHAS]
R0 = 0.06
PRESETS = ("fast", "default", "accurate")

STUDIES = {
    # name: (grids, start radius fixed in physical units?, band half-width in cells or None)
    "preset": ((50, 100, 200), False, None),
    "r0": ((50, 100, 200, 400), True, None),
    "r0-narrow": ((50, 100, 200, 400), True, "narrow"),
    "r0-wide": ((50, 100, 200, 400), True, "wide"),
    "norebuild": ((50, 100, 200), True, "domain"),
}

# Measured (at the commit that rebuilds the band before a step reads its edge): fitted order,
# local order of the finest pair, RMS error on the finest grid. Asserted: fit ≥ measured − 0.1 and
# local ≥ measured − 0.15 (the order is a derived quantity of a few errors: a 0.1 margin is a
# 7 % change of an error ratio of 2), and e(finest) ≤ 1.5 × measured.
MEASURED = {
    ("preset", "fast"): (0.98, 1.02, 2.37e-3),
    ("preset", "default"): (2.07, 2.02, 7.12e-5),
    ("preset", "accurate"): (2.03, 1.98, 1.63e-5),
    ("r0", "fast"): (1.03, 1.01, 1.07e-3),
    ("r0", "default"): (2.12, 2.00, 1.47e-5),
    ("r0", "accurate"): (2.18, 2.03, 2.99e-6),
    ("r0-narrow", "fast"): (1.01, 1.01, 1.07e-3),
    ("r0-narrow", "default"): (2.03, 1.99, 1.48e-5),
    ("r0-narrow", "accurate"): (2.08, 2.06, 2.99e-6),
    ("r0-wide", "fast"): (1.09, 1.01, 1.07e-3),
    ("r0-wide", "default"): (2.23, 2.02, 1.50e-5),
    ("r0-wide", "accurate"): (2.24, 2.05, 3.00e-6),
    ("norebuild", "fast"): (1.14, 1.06, 2.23e-3),
    ("norebuild", "default"): (2.49, 2.27, 6.27e-5),
    ("norebuild", "accurate"): (2.44, 2.31, 1.24e-5),
}


def settings_for(study, preset, n):
    _, fixed_r0, band = STUDIES[study]
    h = 1.0 / n
    base = orc.Settings.preset(preset)
    changes = {}
    if fixed_r0:
        changes["start_radius"] = R0 / h
    if band == "domain":
        changes["band_width"] = 2.0 * n
    elif band == "narrow":
        changes["band_width"] = base.rebuild_distance + 3.0
    elif band == "wide":
        changes["band_width"] = base.band_width + 8.0
    return base.replace(**changes)


def rms_error(study, preset, n):
    for g in GOALS:  # each goal solves |g − s − V T*| = F T*, well inside the domain
        assert np.hypot(*(np.asarray(g) - START - V * T_STAR)) == pytest.approx(F * T_STAR, rel=1e-14)
        assert 0.05 < min(g) and max(g) < 0.95
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(n, n))
    res = orc.reach(orc.flows.Uniform(u=V[0], v=V[1]), grid, start=tuple(START), goals=GOALS,
                    speed=F, settings=settings_for(study, preset, n))
    if STUDIES[study][2] == "domain":
        assert res.stats["rebuilds"] == 0
    e = np.asarray(res.goal_times) - T_STAR
    return float(np.sqrt(np.mean(e ** 2))), float(np.mean(e)), res.stats["rebuilds"]


@pytest.fixture(scope="module")
def errors():
    out = {}
    for study, (grids, _, _) in STUDIES.items():
        for preset in PRESETS:
            rows = [rms_error(study, preset, n) for n in grids]
            h = 1.0 / np.asarray(grids, dtype=float)
            e = np.array([r[0] for r in rows])
            fit = float(np.polyfit(np.log(h), np.log(e), 1)[0])
            local = float(np.log(e[-2] / e[-1]) / np.log(h[-2] / h[-1]))
            out[study, preset] = {"grids": grids, "rms": e, "mean": [r[1] for r in rows],
                                  "rebuilds": [r[2] for r in rows], "fit": fit, "local": local}
    return out


def test_report(errors):
    print("\narrival-time convergence, RMS error over 8 goals on the isochrone T* = 0.35")
    print(f"{'study':10s} {'preset':9s} {'fit':>5s} {'local':>6s}  errors (h = 1/n)  [rebuilds]")
    for (study, preset), row in errors.items():
        errs = "  ".join(f"n={n}:{e:.2e}" for n, e in zip(row["grids"], row["rms"], strict=True))
        print(f"{study:10s} {preset:9s} {row['fit']:5.2f} {row['local']:6.2f}  {errs}  "
              f"{row['rebuilds']}")
    assert set(errors) == set(MEASURED)


@pytest.mark.parametrize(("study", "preset"), sorted(MEASURED))
def test_measured_order(errors, study, preset):
    row = errors[study, preset]
    fit, local, finest = MEASURED[study, preset]
    assert row["fit"] >= fit - 0.1
    assert row["local"] >= local - 0.15
    assert row["rms"][-1] <= 1.5 * finest
    # the fronts are late, never early: the bias has one sign on every grid
    if study != "norebuild":
        assert all(m > 0 for m in row["mean"])


@pytest.mark.parametrize("preset", ["default", "accurate"])
def test_without_rebuilds_second_order_schemes_are_second_order(errors, preset):
    assert errors["norebuild", preset]["fit"] >= 2.0


@pytest.mark.parametrize("preset", PRESETS)
def test_presets_reach_the_order_their_schemes_declare(errors, preset):
    """The order of a preset is the least of its schemes' declared orders (normal term, time
    integrator, advection); the measured order on the finest pair may fall short by 0.1."""
    st = orc.Settings.preset(preset)
    declared = min(st.normal.order, st.integrator.order, st.advection.order)
    assert errors["preset", preset]["local"] >= declared - 0.1

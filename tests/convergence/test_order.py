"""Measured order of convergence of the arrival time, per scheme preset, in a uniform current.

Exact solution. In a steady uniform current V with |V| < F the set reachable at τ is the disc of
radius F τ centred at s + V τ, so every point g = s + V T* + F T* (cos α, sin α) is reached
first at exactly T*, whatever α. Eight such goals (α = 0.3 + k π/4) are solved at once and the
error of a grid is the RMS of their arrival-time errors (one goal alone is noisy: its error
changes with its position inside its cell, and can change sign between grids).

The order is the slope of log(error) against log(h), fitted over the grids of a study, and the
local order log2(e(h) / e(h/2)) of the finest pair. Studies:

* ``cells``: the presets as they are: the start disc is 3 cells wide on every grid, so the
  start's cone point is resolved no better as h → 0;
* ``r0``: the start disc held at a fixed physical radius R0 = 0.06 (start_radius = R0 / h
  cells: 3, 6, 12, 24), with the band half-width at the default (12 cells), 8 and 16 cells;
* ``norebuild``: fixed R0 and a band wider than the domain (band_width = 2 n cells), so the
  band is never rebuilt.

Findings (commit aeeb6fe), RMS error over the 8 goals (fit over the study's grids; local =
finest pair; errors on h = 1/50, 1/100, 1/200, 1/400):

==========  ========  ====  =====  ==========================================
study       preset    fit   local  RMS error
==========  ========  ====  =====  ==========================================
cells       fast      0.69  0.72   1.24e-2  7.77e-3  4.73e-3
cells       default   0.84  0.84   1.78e-3  9.94e-4  5.54e-4
cells       accurate  0.69  0.70   4.75e-4  2.95e-4  1.82e-4
r0          fast      1.14  1.01   1.24e-2  4.74e-3  2.30e-3  1.14e-3
r0          default   1.48  1.06   1.78e-3  3.98e-4  1.64e-4  7.87e-5
r0          accurate  1.08  1.08   4.75e-4  2.07e-4  1.05e-4  4.96e-5
r0-band8    fast      1.06  1.01   1.06e-2  4.77e-3  2.35e-3  1.17e-3
r0-band8    default   1.19  0.98   1.53e-3  5.28e-4  2.49e-4  1.26e-4
r0-band8    accurate  1.03  1.05   7.38e-4  3.62e-4  1.80e-4  8.68e-5
r0-band16   fast      1.21  1.02   1.46e-2  4.86e-3  2.29e-3  1.13e-3
r0-band16   default   1.67  1.14   2.02e-3  3.57e-4  1.32e-4  5.95e-5
r0-band16   accurate  1.17  1.06   4.12e-4  1.44e-4  7.28e-5  3.50e-5
norebuild   fast      1.44  1.44   2.01e-2  7.41e-3  2.73e-3
norebuild   default   2.58  2.50   2.28e-3  3.62e-4  6.40e-5
norebuild   accurate  2.48  2.31   3.83e-4  6.13e-5  1.24e-5
==========  ========  ====  =====  ==========================================

The start disc of fixed width in cells costs a fraction of an order (≈ 0.7–0.85 for every
preset). With R0 fixed every preset still converges at about first order as h → 0 (finest-pair
local orders ≈ 1.0–1.1), while without band rebuilds ENO2/RK2 and WENO5/RK3 converge at about
second order: the rebuild (levelset/band.py, reinitialise) limits the order. Each rebuild gives
the cells of the band that are not corners of a crossing block their distance to the
marching-squares chords of the front; for a convex front that distance is too large by up to
the chords' sagitta, O(h² κ), so the front is delayed by O(h²) per rebuild, and there are
O(1/h) rebuilds. A wider band means fewer rebuilds and a smaller error, not a higher order.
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
    "cells": ((50, 100, 200), False, None),
    "r0": ((50, 100, 200, 400), True, None),
    "r0-band8": ((50, 100, 200, 400), True, 8.0),
    "r0-band16": ((50, 100, 200, 400), True, 16.0),
    "norebuild": ((50, 100, 200), True, "domain"),
}

# Measured (commit aeeb6fe): fitted order, local order of the finest pair, RMS error on the
# finest grid. Asserted: fit ≥ measured − 0.1 and local ≥ measured − 0.15 (the order is a
# derived quantity of a few errors: a 0.1 margin is a 7 % change of an error ratio of 2), and
# e(finest) ≤ 1.5 × measured.
MEASURED = {
    ("cells", "fast"): (0.69, 0.72, 4.73e-3),
    ("cells", "default"): (0.84, 0.84, 5.54e-4),
    ("cells", "accurate"): (0.69, 0.70, 1.82e-4),
    ("r0", "fast"): (1.14, 1.01, 1.14e-3),
    ("r0", "default"): (1.48, 1.06, 7.87e-5),
    ("r0", "accurate"): (1.08, 1.08, 4.96e-5),
    ("r0-band8", "fast"): (1.06, 1.01, 1.17e-3),
    ("r0-band8", "default"): (1.19, 0.98, 1.26e-4),
    ("r0-band8", "accurate"): (1.03, 1.05, 8.68e-5),
    ("r0-band16", "fast"): (1.21, 1.02, 1.13e-3),
    ("r0-band16", "default"): (1.67, 1.14, 5.95e-5),
    ("r0-band16", "accurate"): (1.17, 1.06, 3.50e-5),
    ("norebuild", "fast"): (1.44, 1.44, 2.73e-3),
    ("norebuild", "default"): (2.58, 2.50, 6.40e-5),
    ("norebuild", "accurate"): (2.48, 2.31, 1.24e-5),
}


def settings_for(study, preset, n):
    _, fixed_r0, band = STUDIES[study]
    h = 1.0 / n
    changes = {}
    if fixed_r0:
        changes["start_radius"] = R0 / h
    if band == "domain":
        changes["band_width"] = 2.0 * n
    elif band is not None:
        changes["band_width"] = band
    return orc.Settings.preset(preset).replace(**changes)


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


@pytest.mark.xfail(strict=True, reason=(
    "band rebuilds (levelset/band.py reinitialise: chord distances) add an O(h) delay; the "
    "default preset converges at ~1.06 on the finest pair instead of 2"))
def test_default_preset_is_second_order_with_the_default_band(errors):
    assert errors["r0", "default"]["local"] >= 1.8

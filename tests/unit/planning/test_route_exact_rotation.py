"""plan() in a solid-body rotation V = ω k × (x − c): the exact route and heading schedule.

Exact solution. In the frame rotating with the water the vehicle goes straight at F from s − c
to q = R(−ω T*)(g − c), T* the first root of |R(−ω t)(g − c) − (s − c)| = F t. Back in the
fixed frame the route is

    x(t) = c + R(ω t) [(s − c) + (q − (s − c)) t / T*],

and its velocity relative to the water, dx/dt − V(x) = R(ω t)(q − (s − c)) / T*, has magnitude F
and turns at ω: the heading is θ(t) = θ0 + ω t, θ0 the direction of q − (s − c).
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import oceanreach as orc

OMEGA = 1.0
CENTER = np.array([0.0, 0.0])
F = 0.5
START = np.array([0.5, 0.0])
GOAL = np.array([-0.2, 0.55])
N = 101


def rot(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def f(t):
    return np.hypot(*(rot(-OMEGA * t) @ (GOAL - CENTER) - (START - CENTER))) - F * t


def first_root():
    ts = np.linspace(0.0, 10.0, 10001)
    fv = np.array([f(t) for t in ts])
    k = int(np.argmax(fv <= 0.0))
    return brentq(f, ts[k - 1], ts[k], xtol=1e-15)


T_STAR = first_root()  # 0.987301
Q = rot(-OMEGA * T_STAR) @ (GOAL - CENTER)
LEG = Q - (START - CENTER)  # |LEG| = F T*
THETA0 = np.arctan2(LEG[1], LEG[0])


def exact_position(t):
    t = np.asarray(t, dtype=float)
    rel = (START - CENTER)[None, :] + np.outer(t / T_STAR, LEG)
    c, s = np.cos(OMEGA * t), np.sin(OMEGA * t)
    return CENTER + np.stack([c * rel[:, 0] - s * rel[:, 1], s * rel[:, 0] + c * rel[:, 1]], -1)


# Measured (CFL 0.8, default preset, N = 101, h ≈ 0.0198; the route flown at F, its heading at
# each point the mean of the headings that hold the stretches on either side): max heading
# error 4.7e-3 rad over the route but its first and last 5 points (the chords of stretches half
# a cell long turn the backtracked points' scatter of 0.01 cell into that); max distance from the
# exact route at the same times 0.011 cell; open-loop miss distance 1.05e-5. Tolerances 1.5×.
MEASURED = {"heading": 4.7e-3, "track_cells": 0.011, "miss": 1.05e-5}


@pytest.fixture(scope="module")
def route():
    grid = orc.Grid(x=(-1, 1), y=(-1, 1), shape=(N, N))
    flow = orc.flows.RigidRotation(omega=OMEGA, center=tuple(CENTER), radius=np.sqrt(2.0))
    return grid, orc.plan(flow, grid, start=tuple(START), goal=tuple(GOAL), speed=F)


def test_heading_turns_with_the_water(route):
    """Checked after twice the start disc's time τ: inside [t0, t0 + τ] the route is the
    straight small-time track (a constant heading, exact only for a current uniform near the
    start; here the exact heading turns by ω τ ≈ 0.12 rad there), and the first few points past
    it carry the kink where that track joins the backtracked one."""
    _grid, r = route
    tau = r.info["reach"].disc.tau
    keep = (r.t >= 2 * tau) & (np.arange(r.t.size) < r.t.size - 5)
    dh = np.angle(np.exp(1j * (r.heading - (THETA0 + OMEGA * r.t))))[keep]
    print(f"rotation route: heading error max {np.abs(dh).max():.3e} rad over {dh.size} points; "
          f"heading turns by {OMEGA * T_STAR:.3f} rad along the route")
    assert dh.size > 50
    assert np.abs(dh).max() <= 1.5 * MEASURED["heading"]


def test_route_follows_the_rotated_straight_leg(route):
    grid, r = route
    dev = np.hypot(*(r.xy - exact_position(r.t)).T) / grid.dx
    # the curved exact route bulges away from the straight segment s–g by many cells, so
    # matching it is not the same as being near the chord
    chord = (GOAL - START) / np.linalg.norm(GOAL - START)
    exact = exact_position(np.linspace(0.0, T_STAR, 200))
    bulge = np.abs((exact - START) @ np.array([-chord[1], chord[0]])).max() / grid.dx
    print(f"rotation route: max deviation {dev.max():.3f} cells (exact route bulges {bulge:.1f} "
          "cells from the chord)")
    assert bulge > 5
    assert dev.max() <= 1.5 * MEASURED["track_cells"]


def test_open_loop_miss_distance(route):
    _grid, r = route
    print(f"rotation route: miss distance {r.miss_distance:.3e}")
    assert r.miss_distance <= 1.5 * MEASURED["miss"]

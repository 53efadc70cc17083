"""reach() in a solid-body rotation V = ω k × (x − c) against the exact arrival times.

Exact solution. In the frame rotating with the water at ω about c the current vanishes, so there
the vehicle moves straight at F and the set reachable at t (released at t0 = 0) is the disc of
radius F t around s − c. Back in the fixed frame it is the disc of radius F t centred at the
rotated start c + R(ω t)(s − c). A fixed point x is reached first at the least t > 0 with

    f(t) = |R(−ω t)(x − c) − (s − c)| − F t = 0.

(f(0) = |x − s| > 0; the root is found by a fine scan for the first sign change, then brentq or
bisection to round-off.)
"""

import itertools

import numpy as np
import pytest
from scipy.optimize import brentq

import oceanreach as orc

OMEGA = 1.0
CENTER = np.array([0.0, 0.0])
F = 0.5
START = np.array([0.5, 0.0])
GOAL = np.array([-0.2, 0.55])
N = 101  # on [-1, 1]²: h ≈ 0.0198


def rot(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def f_goal(t, x=GOAL):
    return np.hypot(*(rot(-OMEGA * t) @ (x - CENTER) - (START - CENTER))) - F * t


def exact_goal_time():
    ts = np.linspace(0.0, 10.0, 10001)  # step 1e-3
    fv = np.array([f_goal(t) for t in ts])
    k = int(np.argmax(fv <= 0.0))
    assert k > 0
    return brentq(f_goal, ts[k - 1], ts[k], xtol=1e-15)


def front_distance(X, Y, t):
    """Signed distance from the points to the exact reachable disc at time(s) t: f(t) itself,
    since R(−ω t) is an isometry (negative inside)."""
    c, s = np.cos(OMEGA * t), np.sin(OMEGA * t)
    px, py = X - CENTER[0], Y - CENTER[1]
    sx, sy = START - CENTER
    return np.hypot(c * px + s * py - sx, -s * px + c * py - sy) - F * t


def exact_field(X, Y, t_end):
    """First root of f for every point (vectorised scan + bisection); inf if none by t_end."""
    ts = np.arange(0.0, t_end + 1e-3, 1e-3)
    lo = np.full(X.shape, np.nan)
    prev = front_distance(X, Y, ts[0])
    for t_prev, t in itertools.pairwise(ts):
        cur = front_distance(X, Y, t)
        new = np.isnan(lo) & (prev > 0) & (cur <= 0)
        lo[new] = t_prev
        prev = cur
    found = np.isfinite(lo)
    a = np.where(found, lo, 0.0)
    b = a + 1e-3
    for _ in range(60):
        m = 0.5 * (a + b)
        pos = front_distance(X, Y, m) > 0
        a = np.where(pos, m, a)
        b = np.where(pos, b, m)
    return np.where(found, 0.5 * (a + b), np.inf)


T_GOAL = exact_goal_time()  # 0.987301...; still water would give |g − s| / F = 1.780449

# Measured (merged normal steps, CFL 0.8, default preset, N = 101), over reached cells more than 5
# cells from the start: goal time error 2.82e-4; front position error at the recorded times
# 1.18e-3 (0.06 cell); time error where well-conditioned 3.15e-3. Tolerances 1.5× these.
MEASURED = {"goal": 2.82e-4, "position": 1.18e-3, "field": 3.15e-3}


@pytest.fixture(scope="module")
def solved():
    grid = orc.Grid(x=(-1, 1), y=(-1, 1), shape=(N, N))
    flow = orc.flows.RigidRotation(omega=OMEGA, center=tuple(CENTER), radius=np.sqrt(2.0))
    res = orc.reach(flow, grid, start=tuple(START), goals=[tuple(GOAL)], speed=F)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    return grid, res, X, Y, exact_field(X, Y, res.t_end + 0.05)


def test_goal_time_is_first_entry_into_rotated_disc(solved):
    _grid, res, *_ = solved
    err = abs(res.goal_times[0] - T_GOAL)
    print(f"rotation: goal error {err:.3e} (T_exact = {T_GOAL:.6f})")
    assert err <= 1.5 * MEASURED["goal"]


def test_front_position_at_recorded_times(solved):
    """At its recorded arrival time every reached cell lies on the exact front: |f(T_num)| is
    the distance from the cell to the exact disc at that time. This holds where the arrival
    time itself is ill-conditioned: outside r = F/ω the current beats the vehicle, and behind
    the start the front runs nearly tangent to a cell for a long time (f stays within 1e-3
    over 0.3 time units), so a small position error there is a large time error."""
    grid, res, X, Y, _Te = solved
    far = np.hypot(X - START[0], Y - START[1]) > 5 * grid.dx
    reached = np.isfinite(res.arrival) & far
    pos = np.abs(front_distance(X[reached], Y[reached], res.arrival[reached]))
    print(f"rotation: front position error at recorded times: max {pos.max():.3e} "
          f"({pos.max() / grid.dx:.3f} cells), mean {pos.mean():.3e}")
    assert reached.sum() > 1500
    assert pos.max() <= 1.5 * MEASURED["position"]


def test_arrival_field_where_well_conditioned(solved):
    """Arrival times where the exact front sweeps over the cell at least at F/2 (|∂f/∂t| at the
    exact time ≥ F/2 = 0.25, so a position error δ makes a time error of at most about 4δ:
    4 × 1.18e-3 ≈ 4.7e-3 bounds the measured 3.2e-3)."""
    grid, res, X, Y, Te = solved
    far = np.hypot(X - START[0], Y - START[1]) > 5 * grid.dx
    reached = np.isfinite(res.arrival) & far
    assert np.isfinite(Te[reached]).all()
    e = 1e-6
    x, y, te = X[reached], Y[reached], Te[reached]
    rate = np.abs(front_distance(x, y, te + e) - front_distance(x, y, te - e)) / (2 * e)
    good = rate >= 0.5 * F
    err = np.abs(res.arrival[reached] - te)[good]
    print(f"rotation: well-conditioned field {err.size} of {reached.sum()} cells, "
          f"max error {err.max():.3e}, mean {err.mean():.3e}")
    assert err.size > 0.8 * reached.sum()
    assert err.max() <= 1.5 * MEASURED["field"]


def test_every_reached_cell_is_exactly_reachable_by_the_end(solved):
    """A cell the solver marks reached has an exact first arrival no later than the end of the
    solve (the exact set at t_end contains the numerical one up to the position error, and the
    ill-conditioned cells were reached exactly even earlier)."""
    _grid, res, _X, _Y, Te = solved
    reached = np.isfinite(res.arrival)
    assert (Te[reached] <= res.t_end).all()


def test_start_disc_centre_is_rotated_start(solved):
    """The start front is the disc of radius F τ about the start carried by the rotation for τ,
    R(ω τ)(s − c) + c (in the rotating frame the vehicle goes straight). Its rays are
    integrated by RK4 in n = 24 steps of δ = τ/n, whose phase error is n (ω δ)⁵/120 per unit
    radius; with |s − c| + F τ that bounds the centre's error (measured 3.9e-12 against a bound
    of 4.8e-12)."""
    _, res, *_ = solved
    d = res.disc
    n = d.times.size - 1
    bound = n * (OMEGA * d.tau / n) ** 5 / 120 * (np.hypot(*(START - CENTER)) + res.speed * d.tau)
    expect = rot(OMEGA * d.tau) @ (START - CENTER) + CENTER
    assert d.centre == pytest.approx(tuple(expect), abs=bound)

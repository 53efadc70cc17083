"""plan() in a current uniform in space but varying in time, against the exact arrival time.

Exact solution. With V(t) = (a cos ωt, b sin ωt) the same everywhere, a vehicle released at s at
t0 with headings ĥ(t) is at x(t) = s + D(t) + F ∫ ĥ, D(t) = ∫_{t0}^{t} V:

    D(t) = (a/ω (sin ωt − sin ωt0),  b/ω (cos ωt0 − cos ωt)).

|F ∫ ĥ| ≤ F (t − t0) with equality for a constant heading, so the reachable set at t is the disc
of radius F (t − t0) centred at s + D(t), and the arrival time at g is the root of

    f(T) = |g − s − D(T)| − F (T − t0) = 0,

unique because f(t0) = |g − s| > 0 and f'(T) ≤ |V| − F < 0 (|V| ≤ max(a, b) = 0.4 < F = 1).
"""

import numpy as np
import pytest
from scipy.optimize import brentq

import oceanreach as orc

A, B, OMEGA = 0.4, 0.3, 3.0
F = 1.0
T0 = 0.3
START = (0.25, 0.3)
GOAL = (0.8, 0.75)
N = 101


def drift(t):
    return np.array([A / OMEGA * (np.sin(OMEGA * t) - np.sin(OMEGA * T0)),
                     B / OMEGA * (np.cos(OMEGA * T0) - np.cos(OMEGA * t))])


def exact_arrival():
    d = np.subtract(GOAL, START)
    return brentq(lambda T: np.hypot(*(d - drift(T))) - F * (T - T0), T0, T0 + 10.0, xtol=1e-15)


T_EXACT = exact_arrival()  # 0.997228...; for scale: still water gives 1.010634, the current
# frozen at t0 gives 0.829947, so a tolerance of 2e-3 tells these apart.

# Measured (merged normal steps, CFL 0.8, default preset, N = 101): |T − T_exact| = 3.63e-4 with and
# without a declared time scale; tolerance 1.5× that.
MEASURED_ERR = 3.63e-4
# The two sampling modes differ by the cubic time interpolation of the lattice only:
# measured |T_lattice − T_every_step| = 8.5e-8; tolerance 2× that (well inside the a-priori bound
# tol · max|V| · (T − t0) / (F − max|V|) ≈ 4.7e-6 that the sampler's tolerance 1e-5 promises).
MEASURED_MODE_DIFF = 8.5e-8


def fn(x, y, t):
    return A * np.cos(OMEGA * t), B * np.sin(OMEGA * t)


@pytest.fixture(scope="module")
def routes():
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(N, N))
    out = {}
    for mode, ts in (("lattice", 1.0 / OMEGA), ("every-step", None)):
        flow = orc.flows.FunctionFlow(fn, time_scale=ts, max_speed=max(A, B))
        out[mode] = orc.plan(flow, grid, start=START, goal=GOAL, speed=F, t0=T0, settings="default",
                             simulate=False)
    return grid, out


@pytest.mark.parametrize("mode", ["lattice", "every-step"])
def test_arrival_time_solves_drifted_disc_equation(routes, mode):
    _, out = routes
    err = abs(out[mode].arrival_time - T_EXACT)
    print(f"[{mode}] arrival error {err:.3e} (T_exact = {T_EXACT:.6f})")
    assert err <= 1.5 * MEASURED_ERR
    assert out[mode].t[0] == T0


def test_sampling_modes_agree(routes):
    _, out = routes
    diff = abs(out["lattice"].arrival_time - out["every-step"].arrival_time)
    print(f"lattice vs every-step: {diff:.3e}")
    assert diff <= 2.0 * MEASURED_MODE_DIFF


def test_every_step_mode_samples_once_per_step(routes):
    """Without time_scale (and with a declared max_speed, so the CFL bound needs no sample) the
    flow is sampled once per step, at the step's mid-time."""
    _, out = routes
    stats = out["every-step"].info["reach"].stats
    assert stats["flow_samples"] == stats["steps"]


def test_lattice_mode_samples_the_lattice_nodes_only(routes):
    """With time_scale τ the flow is sampled on the lattice k Δ, Δ = τ (tol / 0.07)^(1/4), and the
    cubic interpolation at a mid-time t uses nodes n − 1 … n + 2, n = floor(t / Δ): the number of
    samples is the number of distinct nodes over all mid-times (and the samples taken again when
    the band outgrew a sample's box, counted apart). Every step has the same
    Δt = cfl h / (F + max_speed) (t_max is far), starting at t0 + τ_disc."""
    grid, out = routes
    res = out["lattice"].info["reach"]
    st = res.settings
    spacing = (1.0 / OMEGA) * (st.flow_tolerance / 0.07) ** 0.25
    dt = st.cfl * min(grid.dx, grid.dy) / (F + max(A, B))
    t = T0 + res.disc.tau
    nodes = set()
    for _ in range(res.stats["steps"]):
        n = int(np.floor((t + 0.5 * dt) / spacing))
        nodes.update(range(n - 1, n + 3))
        t += dt
    assert res.stats["flow_samples"] - res.stats["flow_resamples"] == len(nodes)
    assert res.stats["flow_samples"] < res.stats["steps"] / 2

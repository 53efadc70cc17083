"""Same inputs, same answer: bit for bit whatever the thread count; and a tiny change of the
inputs changes the answer by as little (no jump hidden in the solve or the routes).

The cases cross the parallel band update (forced on for any band), land given as polygons in a
current (walls, sliding, pulling taut) and the double gyre.
"""

import sys

import numba as nb
import numpy as np
import pytest
import shapely

import oceanreach as orc

solver = sys.modules["oceanreach.levelset.solver"]

ISLANDS = shapely.union_all([
    shapely.Polygon([(0.62, 0.26), (0.95, 0.43), (0.7, 0.74)]),
    shapely.affinity.rotate(shapely.box(1.18, 0.34, 1.42, 0.58), 27.0, origin="centroid"),
])
CASES = {
    "islands": (lambda: orc.flows.Uniform(u=0.12, v=-0.05), ISLANDS, (0.2, 0.52), (1.8, 0.3), 0.3),
    "gyre": (lambda: orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=0.6283), None,
             (0.3, 0.3), (1.7, 0.7), 0.2),
}


def _plan(case, start=None):
    flow, land, s, g, F = CASES[case]
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(160, 80))
    if land is not None:
        grid = grid.with_land(land)
    return orc.plan(flow(), grid, start=s if start is None else start, goal=g, speed=F)


@pytest.mark.skipif(nb.config.NUMBA_NUM_THREADS < 2, reason="one thread only on this machine")
@pytest.mark.parametrize("case", sorted(CASES))
def test_one_thread_and_two_give_the_same_bits(monkeypatch, case):
    monkeypatch.setattr(solver, "PARALLEL_BAND", 0)  # every band update in parallel
    before = nb.get_num_threads()
    try:
        out = []
        for threads in (1, 2, 1, 2):
            nb.set_num_threads(threads)
            r = _plan(case)
            out.append((r.t, r.xy, r.heading, r.info["reach"].arrival))
    finally:
        nb.set_num_threads(before)
    for other in out[1:]:
        for a, b in zip(out[0], other, strict=True):
            assert a.shape == b.shape
            np.testing.assert_array_equal(a, b)  # NaN where NaN, every other bit the same


@pytest.mark.parametrize("case", sorted(CASES))
def test_a_tiny_change_of_the_start_changes_the_arrival_as_little(case):
    """The start moved by 1e-9 of the domain: the arrival moves by about as much (measured at
    most 5.7e-10 relative; a jump — a route switching sides, a corner taken or not — would be
    1e-4 or more)."""
    s = CASES[case][2]
    a = _plan(case)
    b = _plan(case, start=(s[0] + 2e-9, s[1] - 1e-9))
    for key in ("front", "route"):
        ta = a.info["front_arrival"] if key == "front" else a.arrival_time
        tb = b.info["front_arrival"] if key == "front" else b.arrival_time
        rel = abs(tb - ta) / (ta - a.t0)
        print(f"{case} {key}: relative change {rel:.2e}")
        assert rel < 1e-8


@pytest.mark.skipif(nb.config.NUMBA_NUM_THREADS < 2, reason="one thread only on this machine")
def test_a_formation_on_one_thread_and_two_gives_the_same_bits(monkeypatch):
    """Algorithm 1 with its parallel search (and every band update in parallel) among islands
    in the double gyre: the routes and γ the same to the last bit."""
    from oceanreach.formation import plan_formation

    monkeypatch.setattr(solver, "PARALLEL_BAND", 0)
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(120, 60)).with_land(
        shapely.Point(1.0, 0.45).buffer(0.08))
    flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=0.6283)
    before = nb.get_num_threads()
    try:
        out = []
        for threads in (1, 2):
            nb.set_num_threads(threads)
            g = plan_formation(flow, grid, leader_start=(0.3, 0.3), leader_goal=(1.7, 0.7),
                               followers=[(0.35, 0.3), (0.325, 0.3 + 0.05 * np.sqrt(3) / 2)],
                               speed=0.2, N=5, d_max=0.15, along=2)
            out.append([g.gamma] + [a for r in g.routes for a in (r.t, r.xy, r.heading)])
    finally:
        nb.set_num_threads(before)
    for a, b in zip(out[0], out[1], strict=True):
        np.testing.assert_array_equal(a, b)

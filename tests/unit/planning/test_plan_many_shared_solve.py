"""plan_many: one forward solve for several goals, with the same answers as separate plan() calls.

Why equal: the goals only decide when the solve stops; the time steps (fixed by the CFL bound
and t_max, the same for every call), the band rebuilds (triggered by the front alone) and the
update of each cell do not depend on them. So every goal's arrival time, and the arrival time
of every cell the shorter solve reached, must agree to round-off (here: exactly).
"""

import numpy as np
import pytest

import oceanreach as orc

GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(80, 80))
FLOW = orc.flows.Uniform(u=0.3, v=-0.1)
START = (0.3, 0.5)
GOALS = [(0.8, 0.7), (0.5, 0.15), (0.15, 0.85), (0.62, 0.5)]
F = 1.0


@pytest.fixture(scope="module")
def shared_and_single():
    shared = orc.plan_many(FLOW, GRID, start=START, goals=GOALS, speed=F, simulate=False)
    single = [orc.plan(FLOW, GRID, start=START, goal=g, speed=F, simulate=False) for g in GOALS]
    return shared, single


def test_one_solve_serves_all_goals(shared_and_single):
    shared, _ = shared_and_single
    assert len(shared) == len(GOALS)
    res = shared[0].info["reach"]
    assert all(r.info["reach"] is res for r in shared)
    assert res.goals == [tuple(map(float, g)) for g in GOALS]
    assert [r.goal for r in shared] == res.goals
    assert [r.info["front_arrival"] for r in shared] == res.goal_times
    assert [r.name for r in shared] == [f"vehicle-{k + 1}" for k in range(len(GOALS))]


def test_arrival_times_equal_separate_plans(shared_and_single):
    shared, single = shared_and_single
    got = np.array([r.arrival_time for r in shared])
    want = np.array([r.arrival_time for r in single])
    np.testing.assert_allclose(got, want, rtol=1e-12, atol=0)


def test_shared_field_extends_each_single_field(shared_and_single):
    shared, single = shared_and_single
    big = shared[0].info["reach"].arrival
    for r in single:
        small = r.info["reach"].arrival
        known = np.isfinite(small)
        assert known.sum() > 100
        np.testing.assert_allclose(big[known], small[known], rtol=1e-12, atol=0)
    # the shared solve ran until the last goal: it knows at least as many cells as any single one
    assert np.isfinite(big).sum() >= max(np.isfinite(r.info["reach"].arrival).sum() for r in single)


def test_routes_of_one_solve_share_its_backtracking_field(shared_and_single):
    """The causal arrival-time field and its gradients are derived once per solve (and speed
    bound) and serve every route backtracked from it: the same routes as from a fresh copy."""
    from dataclasses import replace

    from oceanreach.planning.backtrack import backtrack

    shared, _ = shared_and_single
    res = shared[0].info["reach"]
    # the causal field (the coast's corners belong to the grid: Grid.corners)
    assert list(res.derived) == [("causal", F + FLOW.max_speed(res.t0, res.t_end))]
    for route in shared:
        fresh = replace(res, derived={})
        again = backtrack(fresh, route.goal, route.info["front_arrival"])
        np.testing.assert_array_equal(again.xy, route.xy)
        np.testing.assert_array_equal(again.heading, route.heading)

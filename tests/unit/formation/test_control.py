"""Algorithm 1 end to end on problems with known answers."""

import itertools

import numpy as np
import pytest

import oceanreach as orc
from oceanreach.formation import FormationInfeasible, RegularPolygon, plan_formation

GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(128, 128))
H = 1 / 128
SIDE = 0.05
LEADER = (0.2, 0.2)
FOLLOWERS = [(0.25, 0.2), (0.225, 0.2 + SIDE * np.sqrt(3) / 2)]  # an equilateral triangle


@pytest.fixture(scope="module")
def uniform():
    flow = orc.flows.Uniform(u=3.0, v=1.0)
    return plan_formation(flow, GRID, leader_start=LEADER, leader_goal=(0.8, 0.8),
                          followers=FOLLOWERS, speed=20.0, N=4, d_max=0.15, along=0)


def test_in_a_uniform_current_the_formation_translates_rigidly(uniform):
    """Every vehicle can keep its offset from the leader exactly (all move with the same velocity
    F ĥ + V); the search finds that within the fronts' sampling (a quarter of a cell): measured
    offsets within 0.33 cells, γ below 0.027 (its value for a side 0.07 cell off), at all times."""
    g = uniform
    offsets0 = np.array(FOLLOWERS) - np.array(LEADER)
    for r, o0 in zip(g.followers, offsets0, strict=True):
        off = r.position_at(g.t) - g.leader.position_at(g.t)
        assert np.max(np.hypot(*(off - o0).T)) < 0.5 * H
    assert g.gamma[0] < 1e-12 and g.gamma_max < 0.03
    assert np.all(np.abs(g.sides - SIDE) < 0.5 * H)


def test_routes_are_consistent(uniform):
    g = uniform
    assert [r.name for r in g.routes] == ["leader", "follower-1", "follower-2"]
    assert len(g.optimisations) == 4
    np.testing.assert_allclose([o.t for o in g.optimisations],
                               g.leader.arrival_time * np.arange(1, 5) / 4, rtol=1e-12)
    for r, start in zip(g.followers, FOLLOWERS, strict=True):
        assert r.t[0] == 0.0 and r.t[-1] == pytest.approx(g.leader.arrival_time)
        np.testing.assert_allclose(r.xy[0], start, atol=1e-12)
        assert np.all(np.diff(r.t) > 0)
        # the vehicle moves at F through the water along every segment (uniform current); where
        # a backtracked segment meets its start front's ray the point is moved onto the ray, a
        # jump of a few hundredths of a cell (measured speeds 17.1–20.5 at those samples)
        v = np.diff(r.xy, axis=0) / np.diff(r.t)[:, None] - np.array([3.0, 1.0])
        err = np.abs(np.hypot(*v.T) - 20.0) / 20.0
        assert np.mean(err < 0.02) > 0.95 and np.all(err < 0.2)
    for o in g.optimisations:
        P = np.vstack([o.leader, o.points])
        d = [np.hypot(*(P[a] - P[b])) for a in range(3) for b in range(a + 1, 3)]
        assert max(d) <= 0.15 and not o.relaxed
        assert o.combinations == int(np.prod(o.candidates)) and o.feasible <= o.combinations
    s = g.summary()
    assert s["gamma_mean"] == pytest.approx(g.gamma_mean) and s["infeasible"] == []


def test_an_unsatisfiable_bound_is_detected():
    """d_max below the side the followers can reach in one interval: no combination exists."""
    flow = orc.flows.Uniform(u=0.0, v=0.0)
    kw = dict(leader_start=LEADER, leader_goal=(0.8, 0.8), speed=(20.0, 2.0, 2.0), N=3,
              d_max=0.06)
    with pytest.raises(FormationInfeasible, match=r"at t = .* no reachable points keep every pair"):
        plan_formation(flow, GRID, followers=FOLLOWERS, fallback="error", **kw)
    g = plan_formation(flow, GRID, followers=FOLLOWERS, **kw)
    assert g.events and g.events[0]["d_max"] == 0.06 and g.events[0]["relaxed_d_max"] > 0.06
    assert g.optimisations[0].relaxed
    # relaxed no more than needed: 1.25^(1/32) (0.7 %) tighter, no combination exists
    from oceanreach.formation.search import search_regular

    for o in g.optimisations:
        if o.relaxed:
            assert search_regular(RegularPolygon(), o.leader, o.fronts, o.d_min, o.d_max).points is not None
            assert search_regular(RegularPolygon(), o.leader, o.fronts, o.d_min,
                                  o.d_max / 1.25 ** (1 / 32)).points is None


@pytest.mark.parametrize(("kw", "message"), [
    ({"N": 0}, "N = 0: need a whole number"),
    ({"N": None, "times": [0.02, 0.01]}, "times = .*must increase"),
    ({"speed": -1.0}, r"speed\[0\] = -1.0"),
    ({"fallback": "ignore"}, "fallback = 'ignore'"),
    ({"d_min": 0.2, "d_max": 0.1}, "need 0 <= d_min < d_max"),
    ({"followers": [(2.0, 0.5)]}, r"followers\[0\]"),
])
def test_bad_input(kw, message):
    args = dict(leader_start=LEADER, leader_goal=(0.8, 0.8), followers=FOLLOWERS, speed=20.0, N=3)
    args.update(kw)
    with pytest.raises(orc.InvalidInput, match=message):
        plan_formation(orc.flows.Uniform(), GRID, **args)


def test_score_is_pluggable():
    from oceanreach.formation import FixedOffsets

    flow = orc.flows.Uniform(u=0.0, v=2.0)
    offsets = np.array(FOLLOWERS) - np.array(LEADER)
    g = plan_formation(flow, GRID, leader_start=LEADER, leader_goal=(0.8, 0.5), followers=FOLLOWERS,
                       speed=20.0, N=3, score=FixedOffsets(offsets))
    assert g.gamma_max < 0.5 * H / SIDE  # offsets kept to half a cell
    assert isinstance(g.score, FixedOffsets) and not isinstance(g.score, RegularPolygon)


def test_local_baseline_keeps_the_pattern_in_a_uniform_current():
    """Appendix B's scheme: in a uniform current every vehicle meets the same current, so the
    predictor (the centre's heading) lands exactly where the vehicle should be: the pattern is
    kept to round-off."""
    from oceanreach.formation import local_formation

    flow = orc.flows.Uniform(u=3.0, v=1.0)
    g = local_formation(flow, GRID, starts=[LEADER, *FOLLOWERS], goal=(0.8, 0.8), speed=20.0)
    assert g.gamma_max < 1e-6
    np.testing.assert_allclose(g.sides, SIDE, atol=1e-6)
    centre = g.leader.info["centre"]
    assert g.leader.arrival_time == pytest.approx(centre.arrival_time)


def test_centre_of_mass_reference():
    """Remark 1 in a uniform current: the centroid follows the centre's optimal route and the
    triangle is kept (every vehicle moves with the same velocity). With the centroid pinned to
    two front spacings the search has fewer combinations to choose from: measured γ ≤ 0.038."""
    flow = orc.flows.Uniform(u=3.0, v=1.0)
    g = plan_formation(flow, GRID, leader_start=LEADER, leader_goal=(0.8, 0.8), followers=FOLLOWERS,
                       speed=20.0, N=3, reference="centre")
    centre = g.leader.info["centre"]
    P = np.stack([r.position_at(g.t) for r in g.routes], axis=1)
    miss = np.hypot(*(P.mean(axis=1) - centre.position_at(g.t)).T)
    assert np.max(miss) < 2 * 0.25 * H + 1e-12  # within the search's tolerance, two spacings
    assert g.gamma_max < 0.05
    assert [r.name for r in g.routes] == ["leader", "follower-1", "follower-2"]
    np.testing.assert_allclose(g.leader.xy[0], LEADER, atol=1e-12)


def test_a_narrow_passage_is_detected():
    """Remark 8: land everywhere between x = 0.35 and 0.65 but a channel 0.04 wide. With every
    pair of vehicles 0.06 to 0.085 apart, three vehicles cannot be in the channel together:
    ordered along it, neighbours are at least sqrt(0.06² − 0.04²) apart along it, so the outer
    two are at least 0.089 apart. Neither the followers nor the leader (regrouping) can keep the
    bounds there: the event is detected, and relaxed."""
    grid = GRID.with_land(lambda X, Y: (X > 0.35) & (X < 0.65) & (np.abs(Y - 0.5) > 0.02))
    still = orc.flows.Uniform(u=0.0, v=0.0)
    kw = dict(leader_start=(0.2, 0.5), leader_goal=(0.8, 0.5),
              followers=[(0.14, 0.5 - 0.03), (0.14, 0.5 + 0.03)], speed=1.0, N=10,
              d_min=0.06, d_max=0.085)
    with pytest.raises(FormationInfeasible, match=r"no reachable points keep every pair of vehicles "
                                                  r"within \[0.06, 0.085\]"):
        plan_formation(still, grid, fallback="error", **kw)
    g = plan_formation(still, grid, along=8, regroup=True, **kw)
    # (the leader may regroup the others at the channel's mouth; once well inside, with the
    # followers behind it, nothing keeps the bounds)
    inside = [o for o in g.optimisations if 0.45 < o.leader[0] < 0.6]
    assert inside and all(o.relaxed for o in inside)
    for o in g.optimisations:
        P = np.vstack([o.leader, o.points])
        d = [np.hypot(*(P[a] - P[b])) for a in range(3) for b in range(a + 1, 3)]
        assert o.relaxed or (0.06 - 1e-12 <= min(d) and max(d) <= 0.085 + 1e-12)
    for r in g.routes:  # the group still goes through, in water
        assert all(grid.is_water(x, y) for x, y in r.xy)


@pytest.mark.parametrize("u, v, cut", [(0.0, 0.0, False), (0.0, 0.7, True)])
def test_every_formation_route_is_flown_at_its_speed_through_a_narrow_passage(u, v, cut):
    """The passage of the test above, in still water and in a current across it (0.7 F),
    regrouping and relaxing: every route's times go forward, each segment ends where and when
    the next begins, and flown at its speed through the current every stretch of a cell needs
    at most F through the water (measured: 1 + 6.3e-14). Across the current the level set's
    front runs ahead of the vehicle along the channel's walls: 7 segments reach their points
    0.4–6.7 % of the interval later than the front did, and end where the vehicle is at the
    interval's end (they once arrived after the next segment had started)."""
    from oceanreach.planning.fly import flight_check

    grid = GRID.with_land(lambda X, Y: (X > 0.35) & (X < 0.65) & (np.abs(Y - 0.5) > 0.02))
    flow = orc.flows.Uniform(u=u, v=v)
    g = plan_formation(flow, grid, leader_start=(0.2, 0.5), leader_goal=(0.8, 0.5),
                       followers=[(0.14, 0.5 - 0.03), (0.14, 0.5 + 0.03)], speed=1.0, N=10,
                       d_min=0.06, d_max=0.085, along=8, regroup=True)
    for r in g.routes:
        assert np.all(np.diff(r.t) > 0), r.name
        assert flight_check(r, flow, H)["max_speed_ratio"] <= 1.0 + 1e-9, r.name
    late = 0
    for r in g.followers:
        segs = r.info["segments"]
        late += sum("late_at_point" in seg.info for seg in segs)
        for a, b in itertools.pairwise(segs):
            assert a.arrival_time <= b.t0 and np.array_equal(a.xy[-1], b.xy[0])
    assert (late > 0) == cut
    assert len(g.short) == late and len(g.summary()["short_of_their_points"]) == late
    assert all(0 < c["short_of_point"] < 2 * H and c["late_s"] > 0 for c in g.short)


def test_obstacles_apply_to_every_front():
    """A fixed disc right on the followers' way: every follower segment keeps clear of it."""
    from oceanreach.obstacles import circle

    disc = circle((0.45, 0.3), 0.05, name="disc")
    g = plan_formation(orc.flows.Uniform(u=0.0, v=0.0), GRID, leader_start=LEADER,
                       leader_goal=(0.8, 0.5), followers=FOLLOWERS, speed=20.0, N=5, d_max=0.3,
                       obstacles=[disc])
    for r in g.routes:
        (c,) = r.clearances
        assert c.distance > 0.0
    assert min(np.min(disc.signed_distance(r.xy[:, 0], r.xy[:, 1], 0.0)) for r in g.routes) > 0.0


def test_candidate_tracks_follow_the_backtracked_segments():
    """The positions the search scores inside an interval are those of the segments the
    followers then fly: on a level-set front (a uniform current, the front meeting the domain's
    edge) and on an exact one (still water, the rays). Measured: within 0.10 cells."""
    from oceanreach.formation.control import _Front
    from oceanreach.levelset.settings import Settings

    for flow, y, exact in ((orc.flows.Uniform(u=3.0, v=1.0), (0.25, 0.2), False),
                           (orc.flows.Uniform(u=0.0, v=0.0), (0.5, 0.5), True)):
        f = _Front(flow, GRID, y, 0.0, 0.0093, 20.0, Settings(), (), 0.25 * H)
        assert f.exact == exact
        sub = 0.0093 * np.arange(1, 10) / 9
        tracks = f.tracks(f.points, sub)
        np.testing.assert_array_equal(tracks[:, -1], f.points)
        for j in range(0, len(f.points), 11):
            seg = f.segment(f.points[j], "follower")
            assert np.max(np.hypot(*(seg.position_at(sub) - tracks[j]).T)) < 0.15 * H


def test_followers_that_cannot_keep_up_are_waited_for():
    """Followers at 65 % of the leader's speed in still water: at the leader's planned points no
    combination is within d_max, so the leader regroups (its own front is searched) and the
    bounds hold at every optimisation and along the mission; the leader arrives later than its
    time-optimal arrival (measured: 1.42 times later), by at most max_delay. Without regrouping
    the bounds must be relaxed, and with the default max_delay = 0.25 too."""
    still = orc.flows.Uniform(u=0.0, v=0.0)
    kw = dict(leader_start=LEADER, leader_goal=(0.5, 0.2), followers=FOLLOWERS,
              speed=(20.0, 13.0, 13.0), N=6, d_max=0.08)
    g = plan_formation(still, GRID, along=8, regroup=True, max_delay=1.5, **kw)
    planned = g.leader.info["planned"]
    assert any(o.regrouped for o in g.optimisations) and not any(o.relaxed for o in g.optimisations)
    assert planned.arrival_time < g.leader.arrival_time <= 2.5 * planned.arrival_time
    np.testing.assert_allclose(g.leader.xy[-1], (0.5, 0.2), atol=1e-12)
    assert np.all(np.diff(g.leader.t) > 0) and g.leader.t[0] == 0.0
    # the search keeps d_max at 9 sub-times per interval (measured: sides ≤ 0.07999 throughout)
    assert g.sides.max() <= 0.08 * 1.01
    for o in g.optimisations:
        P = np.vstack([o.leader, o.points])
        assert max(np.hypot(*(P[a] - P[b])) for a in range(3) for b in range(a + 1, 3)) <= 0.08 + 1e-12
    blind = plan_formation(still, GRID, along=8, **kw)
    assert any(o.relaxed for o in blind.optimisations)
    assert blind.leader.arrival_time == planned.arrival_time
    capped = plan_formation(still, GRID, along=8, regroup=True, **kw)
    assert any(o.relaxed for o in capped.optimisations)
    assert capped.leader.arrival_time <= 1.25 * planned.arrival_time


def test_the_bounds_along_an_interval_are_checked_on_the_segments_themselves(monkeypatch):
    """The candidates' tracks only guide the search: the combination it picks is checked on the
    backtracked segments, and searched again where they break the bounds. Here the
    tracks are wrong (every vehicle at its end point all the interval) in a current that
    oscillates once per interval with an amplitude growing away from the leader's line: at the
    optimisation times the triangle is back, in between it is stretched. No optimisation may
    then claim the bounds (unrelaxed) while its segments break them at a sub-time."""
    from oceanreach.formation import control

    def jumping(self, points, times):
        return np.repeat(np.asarray(points, dtype=float)[:, None, :], len(times), axis=1)

    monkeypatch.setattr(control._Front, "tracks", jumping)
    interval = 0.3 / 20.0 / 6  # the leader's straight route at F = 20, in N = 6 intervals
    A = 1.6 * np.pi / interval  # a drift of 0.05 half-way through an interval at 0.05 off the line

    def tide(x, y, t):
        return A * np.clip(y - 0.2, -0.06, 0.06) * np.sin(2 * np.pi * t / interval), np.zeros_like(y)

    flow = orc.flows.FunctionFlow(tide)
    g = plan_formation(flow, GRID, leader_start=LEADER, leader_goal=(0.5, 0.2), followers=FOLLOWERS,
                       speed=20.0, N=6, d_max=0.08, along=8)
    edges = np.concatenate([[0.0], [o.t for o in g.optimisations]])
    checked = 0
    for o, a, b in zip(g.optimisations, edges[:-1], edges[1:], strict=True):
        sub = a + (b - a) * np.arange(1, 10) / 9
        P = np.stack([r.position_at(sub) for r in g.routes], axis=1)
        sides = np.linalg.norm(np.roll(P, -1, axis=1) - P, axis=-1)
        if not o.relaxed:
            checked += 1
            assert sides.max() <= o.d_max * (1 + 1e-9)
    assert checked >= 2  # measured: 2 of the 6 keep d_max; without the check d_max is broken by 0.035


def test_a_regroup_from_where_the_goal_cannot_be_reached_in_time_is_not_taken(monkeypatch):
    """A regroup needs the leader's new route from its new point; when that goal is not
    reachable there (say, before the currents end), the regroup is not taken: the event says
    so and the bounds are relaxed instead, with no error."""
    from oceanreach.formation import control

    real = control.plan
    calls = []

    def plan(*args, **kw):
        calls.append(kw.get("t0"))
        if len(calls) > 1:  # every re-plan after a regroup
            raise orc.UnreachableGoal("goals[0]: goal not reachable by t_max")
        return real(*args, **kw)

    monkeypatch.setattr(control, "plan", plan)
    still = orc.flows.Uniform(u=0.0, v=0.0)
    g = plan_formation(still, GRID, leader_start=LEADER, leader_goal=(0.5, 0.2), followers=FOLLOWERS,
                       speed=(20.0, 13.0, 13.0), N=6, d_max=0.08, along=8, regroup=True, max_delay=1.5)
    assert len(calls) > 1
    assert not any(o.regrouped for o in g.optimisations) and any(o.relaxed for o in g.optimisations)
    assert any(e.get("leader_goal_unreachable") for e in g.events)
    assert g.leader.arrival_time == g.optimisations[-1].t


def test_followers_ahead_slow_down_to_keep_the_pattern():
    """Remark 3: followers twice as fast as the leader, in still water. At their full speed
    their fronts are twice as far out as the leader goes, so no point keeps the triangle; at
    half their speed the triangle translates rigidly with the leader, and the search finds
    that: offsets kept within the fronts' sampling, every follower segment at 10, and each
    follower's open-loop simulation with its heading and speed schedule ends where its route
    does."""
    from dataclasses import replace

    from oceanreach.planning.simulate import miss_distance

    still = orc.flows.Uniform(u=0.0, v=0.0)
    kw = dict(leader_start=LEADER, leader_goal=(0.8, 0.8), followers=FOLLOWERS,
              speed=(10.0, 20.0, 20.0), N=4, d_max=0.15)
    fast = plan_formation(still, GRID, **kw)
    slowed = plan_formation(still, GRID, slow=(0.75, 0.5), **kw)
    # (measured 0.74; at full speed, but for the fraction of a per cent a flown segment slows by to
    # arrive with the others, where the front it was planned on came later than its route does)
    assert fast.gamma_max > 0.5
    assert all(r.speeds is None or r.speeds.min() > 0.99 * r.speed for r in fast.followers)
    offsets0 = np.array(FOLLOWERS) - np.array(LEADER)
    for r, o0 in zip(slowed.followers, offsets0, strict=True):
        off = r.position_at(slowed.t) - slowed.leader.position_at(slowed.t)
        assert np.max(np.hypot(*(off - o0).T)) < 0.5 * H
        # at 10 (less the 0.3 % a flown segment slows by to arrive with the others)
        np.testing.assert_allclose(r.speed_at(r.t), 10.0, rtol=5e-3)
        assert r.speed == 20.0 and r.summary()["min_speed"] == pytest.approx(10.0, rel=5e-3)
        # (measured 0.083 and 0.097 cells: the headings turn between two points at each
        # junction); at the full speed throughout it would end 0.85 beyond
        assert miss_distance(r, still) < 0.15 * H
        assert miss_distance(replace(r, speeds=None), still) > 0.8
    assert slowed.gamma_max < 0.03  # (measured 0.020)
    assert slowed.leader.speeds is None and slowed.leader.arrival_time == fast.leader.arrival_time


@pytest.mark.parametrize("slow", [(1.0,), (0.0,), (0.5, float("nan")), ("fast",)])
def test_slow_must_be_fractions_of_the_speed(slow):
    with pytest.raises(orc.InvalidInput, match=r"slow = .*fraction"):
        plan_formation(orc.flows.Uniform(), GRID, leader_start=LEADER, leader_goal=(0.8, 0.8),
                       followers=FOLLOWERS, speed=20.0, N=3, slow=slow)


def test_a_regroup_takes_the_best_leader_point_that_its_own_segment_confirms():
    """The leader's points are scanned on their tracks; the best one is checked on the leader's
    backtracked segment. When that check refuses it, the next best is taken (not none)."""
    from types import SimpleNamespace

    from oceanreach.formation.control import _regroup
    from oceanreach.formation.search import SearchResult

    pts = np.array([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])
    lead = SimpleNamespace(points=pts, tracks=None)
    scores = {0.0: 0.5, 1.0: 0.1, 2.0: 0.2, 3.0: np.inf}  # by the point's x

    def run(lo, hi, L, L_track=None, tie=0.0):
        g = scores[float(L[0])]
        return SearchResult(points=None if np.isinf(g) else np.zeros((2, 2)), score=g, candidates=(1, 1),
                            combinations=1, feasible=int(np.isfinite(g)), wall_s=0.0)

    asked = []

    def verified(j):
        asked.append(j)
        return None if j == 1 else ("segment", j)

    # cost = distance from the plan's point (0, 0) / reach 10: scores + costs 0.5, 0.2, 0.4, inf
    assert _regroup(run, lead, None, (0.0, 0.0), 0.0, 1.0, 10.0, verified) == ("segment", 2)
    assert asked == [1, 2]
    asked.clear()
    assert _regroup(run, lead, None, (0.0, 0.0), 0.0, 1.0, 10.0, lambda j: asked.append(j)) is None
    assert asked == [1, 2, 0]  # every feasible point refused: no regroup


def test_flights_are_flown_at_the_speed_and_stay_off_the_coast():
    """A vehicle's flights (the fallback where no segment to its front's points can be flown)
    in a sheared current beside an island: every candidate is the end of a ray that stays in the
    water, and its segment, flown at the vehicle's speed, implies at most F through the water
    (measured: 1 + 9.5e-15; 205 of the 512 rays reach the island) and ends at the
    interval's end at the candidate itself."""
    from oceanreach.formation.control import _Front
    from oceanreach.levelset.settings import Settings
    from oceanreach.planning.fly import implied_speed_ratio

    land = np.zeros((128, 128), dtype=bool)
    land[60:68, 40:48] = True  # a square island east of the start
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(128, 128), land=land)
    flow = orc.flows.FunctionFlow(lambda x, y, t: (1.5 + 4.0 * (y - 0.5), 0.0 * x), max_speed=3.5)
    f = _Front.flights(flow, grid, (0.3, 0.5), 0.0, 0.01, 20.0, Settings(), ())
    assert f.exact and 250 < len(f.points) < 512  # the rays that reach the island are dropped
    assert not grid.dry(f.points[:, 0], f.points[:, 1]).any()
    for j in range(0, len(f.points), 97):
        seg = f.segment(f.points[j], "follower")
        assert seg.arrival_time == 0.01
        np.testing.assert_array_equal(seg.xy[-1], f.points[j])
        assert not grid.dry(seg.xy[:, 0], seg.xy[:, 1]).any()
        assert implied_speed_ratio(seg.t, seg.xy, flow, 20.0, H) <= 1.0 + 1e-9

"""Score functions (Eq. 13–15) and the exhaustive pattern search (Eq. 16–17)."""

import itertools

import numpy as np
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.formation import FixedOffsets, RegularPolygon, gamma_angle, gamma_side, search
from oceanreach.formation.search import search_regular

RNG = np.random.default_rng(7)


def regular(m, radius=1.0, angle=0.0, centre=(0.0, 0.0)):
    a = angle + 2 * np.pi * np.arange(m) / m
    return np.stack([centre[0] + radius * np.cos(a), centre[1] + radius * np.sin(a)], axis=1)


@pytest.mark.parametrize("m", [3, 4, 5, 6])
def test_regular_polygons_score_zero(m):
    shapes = zip(RNG.uniform(0.1, 5, 20), RNG.uniform(0, 6, 20), RNG.uniform(-3, 3, (20, 2)), strict=True)
    P = np.stack([regular(m, r, a, c) for r, a, c in shapes])
    assert np.all(gamma_side(P) < 1e-12) and np.all(gamma_angle(P) < 1e-12)
    assert np.all(RegularPolygon(1.0, 0.5)(P) < 1e-12)


def test_scores_lie_in_zero_one():
    P = RNG.uniform(-1, 1, (5000, 4, 2))
    for g in (gamma_side(P), gamma_angle(P), RegularPolygon(0.7, 0.9)(P)):
        assert np.all((g >= 0) & (g <= 1)) and g.max() > 0.5


@pytest.mark.parametrize("eps", [1e-1, 1e-2, 1e-4])
def test_degenerate_polygons_score_near_one(eps):
    # one side shrinking: sides 1, eps, sqrt(1 + eps²); the differences of consecutive sides are
    # 1 − eps and sqrt(1 + eps²) − eps (the larger): γ_side = 1 − eps / sqrt(1 + eps²)
    tri = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, eps]])
    assert gamma_side(tri) == pytest.approx(1 - eps / np.hypot(1, eps), rel=1e-12)
    # a squeezed rhombus: centroid distances 1, eps, 1, eps: γ_angle = 1 − eps (sides all equal)
    rh = np.array([[1.0, 0.0], [0.0, eps], [-1.0, 0.0], [0.0, -eps]])
    assert gamma_angle(rh) == pytest.approx(1 - eps, rel=1e-12)
    assert gamma_side(rh) < 1e-12  # why λ_angle > 0 is needed for four vehicles (Remark 6)


def test_fixed_offsets():
    score = FixedOffsets([(0.0, 1.0), (0.0, -1.0)])  # a line abreast
    P = np.array([[2.0, 3.0], [2.0, 4.0], [2.0, 2.0]])
    assert score(P) == 0.0
    P[1, 0] += 0.5
    assert score(P) == pytest.approx(0.5)
    with pytest.raises(InvalidInput, match="FixedOffsets"):
        FixedOffsets([(0.0, 0.0)])


def brute(score, L, fronts, d_min, d_max):
    best, arg = np.inf, None
    for combo in itertools.product(*fronts):
        V = np.vstack([L, *combo])
        d = [np.hypot(*(V[a] - V[b])) for a in range(len(V)) for b in range(a + 1, len(V))]
        if min(d) < d_min or max(d) > d_max:
            continue
        g = float(score(V[None])[0])
        if g < best:
            best, arg = g, np.array(combo)
    return best, arg


@pytest.mark.parametrize("nf", [1, 2, 3])
def test_search_is_the_brute_force_optimum(nf):
    score = RegularPolygon(1.0, 0.5)
    L = np.array([0.0, 0.0])
    fronts = [RNG.uniform(-1, 1, (int(RNG.integers(5, 12)), 2)) for _ in range(nf)]
    for d_min, d_max in ((0.0, np.inf), (0.2, 1.2)):
        res = search(score, L, fronts, d_min, d_max)
        want, arg = brute(score, L, fronts, d_min, d_max)
        assert res.score == pytest.approx(want, abs=1e-15)
        np.testing.assert_array_equal(res.points, arg)
        assert res.combinations == int(np.prod(res.candidates))


def test_pruning_does_not_change_the_optimum_when_the_bounds_do_not_bind():
    score = RegularPolygon()
    L = np.zeros(2)
    fronts = [RNG.uniform(-1, 1, (30, 2)) for _ in range(3)]
    free = search(score, L, fronts)
    loose = search(score, L, fronts, 0.0, 2 * np.sqrt(8))  # larger than any distance here
    np.testing.assert_array_equal(free.points, loose.points)
    assert free.score == loose.score


def test_no_feasible_combination():
    res = search(RegularPolygon(), np.zeros(2), [np.array([[5.0, 0.0]]), np.array([[0.0, 5.0]])],
                 0.0, 1.0)
    assert res.points is None and res.candidates == (0, 0)


def test_ties_keep_the_orientation():
    # two followers on circles around their spots: an exactly regular triangle exists at the
    # present orientation and at its mirror image; the present one is chosen
    score = RegularPolygon()
    L = np.zeros(2)
    tri = regular(3, 1.0, 0.0)[1:] - regular(3, 1.0, 0.0)[0]  # offsets of a unit-side triangle
    mirror = tri * np.array([1.0, -1.0])
    fronts = [np.array([tri[0], mirror[0]]), np.array([mirror[1], tri[1]])]
    res = search(score, L, fronts, keep=tri, tie=1e-9)
    np.testing.assert_allclose(res.points, tri)
    res = search(score, L, fronts, keep=mirror, tie=1e-9)
    np.testing.assert_allclose(res.points, mirror)


@pytest.mark.parametrize("nf", [1, 2, 3])
def test_compiled_search_is_the_same(nf):
    from oceanreach.formation.search import search_regular

    score = RegularPolygon(1.0, 0.5)
    L = np.array([0.1, -0.2])
    fronts = [RNG.uniform(-1, 1, (int(RNG.integers(8, 30)), 2)) for _ in range(nf)]
    keep = RNG.uniform(-1, 1, (nf, 2))
    for d_min, d_max in ((0.0, np.inf), (0.2, 1.2)):
        for kw in ({}, {"keep": keep, "tie": 0.05}):
            a = search(score, L, fronts, d_min, d_max, **kw)
            b = search_regular(score, L, fronts, d_min, d_max, **kw)
            np.testing.assert_array_equal(a.points, b.points)
            assert a.score == b.score and a.candidates == b.candidates
            assert b.feasible <= a.feasible  # branch and bound scores fewer


def brute_along(score, L_track, tracks, d_min, d_max):
    # every combination, bounds at every sub-time, root mean square of the score over them;
    # returns the least score and the end points of every combination that attains it (two
    # vehicles make a regular "polygon" whatever their distance: all feasible pairs tie)
    scored = []
    for combo in itertools.product(*[range(len(t)) for t in tracks]):
        V = np.stack([L_track, *[t[c] for t, c in zip(tracks, combo, strict=True)]], axis=1)  # (S, m, 2)
        d = np.hypot(*(V[:, :, None, :] - V[:, None, :, :]).transpose(3, 0, 1, 2))
        iu = np.triu_indices(V.shape[1], 1)
        if d[:, iu[0], iu[1]].min() < d_min or d[:, iu[0], iu[1]].max() > d_max:
            continue
        g = float(np.sqrt(np.mean(np.asarray(score(V)) ** 2)))
        scored.append((g, np.array([t[c][-1] for t, c in zip(tracks, combo, strict=True)])))
    if not scored:
        return np.inf, []
    best = min(g for g, _ in scored)
    return best, [a for g, a in scored if g <= best + 1e-14]


@pytest.mark.parametrize("nf", [1, 2, 3])
def test_search_along_the_interval_is_the_brute_force_optimum(nf):
    """With candidate tracks (positions at S sub-times), both searches return the combination
    whose bounds hold at every sub-time and whose root-mean-square score is least."""
    from oceanreach.formation.search import search_regular

    score = RegularPolygon(1.0, 0.5)
    S = 4
    L_track = np.cumsum(RNG.uniform(-0.2, 0.2, (S, 2)), axis=0)
    tracks = [L_track + np.cumsum(RNG.uniform(-0.3, 0.3, (int(RNG.integers(5, 10)), S, 2)), axis=1)
              for _ in range(nf)]
    fronts = [t[:, -1] for t in tracks]
    for d_min, d_max in ((0.0, np.inf), (0.1, 1.0)):
        want, best = brute_along(score, L_track, tracks, d_min, d_max)
        for finder in (search, search_regular):
            res = finder(score, L_track[-1], fronts, d_min, d_max, tracks=tracks, leader_track=L_track)
            if not best:
                assert res.points is None
                continue
            assert res.score == pytest.approx(want, abs=1e-14)
            assert any(np.array_equal(res.points, a) for a in best)


def test_a_bound_broken_inside_the_interval_excludes_a_candidate():
    """Two candidates end at the same point; one gets there from more than d_max away from the
    leader: only the other is feasible along the interval (both are at the end alone)."""
    from oceanreach.formation.search import search_regular

    score = RegularPolygon()
    L_track = np.array([[0.0, 0.0], [0.5, 0.0], [1.0, 0.0]])
    near = np.array([[0.0, 1.0], [0.5, 1.0], [1.0, 1.0]])
    far = np.array([[0.0, 3.0], [0.5, 3.0], [1.0, 1.0]])
    ok = np.array([[0.5, 0.8], [1.0, 0.8], [1.5, 0.8]])
    for finder in (search, search_regular):
        end_only = finder(score, L_track[-1], [np.array([far[-1], ok[-1]]), near[-1:]], 0.0, 1.5)
        assert end_only.points is not None
        res = finder(score, L_track[-1], [np.array([far[-1], ok[-1]]), near[-1:]], 0.0, 1.5,
                     tracks=[np.array([far, ok]), near[None]], leader_track=L_track)
        np.testing.assert_array_equal(res.points, [ok[-1], near[-1]])


def test_a_follower_without_candidates_is_infeasible_not_an_error():
    # (after a search among the segments already known, a follower may have none)
    empty = np.empty((0, 3, 2))
    some = np.tile([1.0, 0.0], (4, 3, 1))
    res = search_regular(RegularPolygon(1.0, 0.0), (0.0, 0.0), [empty[:, -1], some[:, -1]], 0.0, 2.0,
                         tracks=[empty, some], leader_track=np.zeros((3, 2)))
    assert res.points is None and res.candidates == (0, 4)

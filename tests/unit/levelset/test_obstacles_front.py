"""Obstacles in the front (Eq. 9–11): exact answers in still water, and the checks around them.

The geodesic around a disc (centre C, radius R) from S to P, both outside it, is the straight
segment when that misses the disc, else tangent + arc + tangent:
``sqrt(|S−C|² − R²) + sqrt(|P−C|² − R²) + R (θ − acos(R/|S−C|) − acos(R/|P−C|))`` with θ the
angle SCP. In still water the arrival time is that length over F.
"""

import numpy as np
import pytest

import oceanreach as orc
from oceanreach.obstacles import ConstantVelocity, Obstacle, Polygon, circle

STILL = orc.flows.Uniform(u=0.0, v=0.0)
S = np.array([0.4, 0.5])
C = np.array([1.0, 0.5])
R = 0.2


def geodesic(P, S=S, C=C, R=R):
    P = np.asarray(P, float)
    dS, dP = np.linalg.norm(S - C), np.linalg.norm(P - C)
    theta = np.arccos(np.dot((P - C) / dP, (S - C) / dS))
    arc = theta - np.arccos(R / dS) - np.arccos(R / dP)
    if arc <= 0:
        return float(np.linalg.norm(P - S))
    return float(np.sqrt(dS**2 - R**2) + np.sqrt(dP**2 - R**2) + R * arc)


def grid(n):
    return orc.Grid(x=(0, 2), y=(0, 1), shape=(n, (n + 1) // 2))


# goals off the wake's axis (on it, the two wrapping fronts meet in a kink)
GOALS = [(1.5, 0.75), (1.25, 0.3)]


def test_fixed_disc_tangent_arc_tangent_first_order():
    """Measured (default preset, margin 1 cell): errors +1.01, +0.98, +1.01 cells at (1.5, 0.75)
    and +1.22, +1.21, +1.33 cells at (1.25, 0.3) on 101, 201, 401 cells: the front sees the
    disc one cell larger (the margin), so the error is one cell, first order."""
    errs = []
    for n in (101, 201, 401):
        g = grid(n)
        res = orc.reach(STILL, g, start=tuple(S), goals=GOALS, speed=1.0, obstacles=[circle(C, R)])
        e = np.array(res.goal_times) - [geodesic(p) for p in GOALS]
        assert np.all(e > 0.0)  # never shorter than the exact time: the disc is never cut
        assert np.all(e < 1.6 * g.dx)
        errs.append(e)
    order = np.log2(errs[0] / errs[2]) / 2
    assert np.all(order > 0.85)


def test_the_margin_is_what_the_front_sees():
    """Margin 0 freezes the cells whose centre is inside: the error falls by about the margin
    (measured at 201 cells: +0.68 and +0.81 cells with margin 0, +0.98 and +1.21 with 1)."""
    g = grid(201)
    exact = [geodesic(p) for p in GOALS]
    e = {}
    for m in (0.0, 1.0):
        res = orc.reach(STILL, g, start=tuple(S), goals=GOALS, speed=1.0, obstacles=[circle(C, R)],
                        settings=orc.Settings(obstacle_margin=m))
        e[m] = (np.array(res.goal_times) - exact) / g.dx
    assert np.all(e[0.0] > 0.0) and np.all(e[0.0] < 0.9)
    assert np.all(e[1.0] - e[0.0] > 0.2) and np.all(e[1.0] - e[0.0] < 1.0)


def test_overlapping_discs_wrap_as_their_union():
    """Two discs (r = 0.15) at (0.9, 0.5) and (1.1, 0.5): around their union the geodesic from
    (0.3, 0.5) to (1.7, 0.5) is tangent, quarter arc less the tangent angle, the common tangent
    of length 0.2, and the mirror image: 2 sqrt(d² − r²) + 2 r (π/2 − acos(r/d)) + 0.2, d = 0.6.
    Measured error +1.24, +1.73 cells (101, 201; the goal is on the wake's axis)."""
    r, d = 0.15, 0.6
    exact = 2 * np.sqrt(d * d - r * r) + 2 * r * (np.pi / 2 - np.arccos(r / d)) + 0.2
    errs = []
    for n in (101, 201):
        g = grid(n)
        res = orc.reach(STILL, g, start=(0.3, 0.5), goals=[(1.7, 0.5)], speed=1.0,
                        obstacles=[circle((0.9, 0.5), r), circle((1.1, 0.5), r)])
        errs.append(res.goal_times[0] - exact)
        assert 0.0 < errs[-1] < 2.5 * g.dx
    assert errs[1] < errs[0]


def test_an_obstacle_that_moves_away_changes_nothing():
    """A disc far ahead that flees faster than the front never comes within the band: the
    arrival field is identical, bit for bit."""
    g = grid(101)
    runaway = Obstacle(Polygon([(-0.05, -0.05), (0.05, -0.05), (0.05, 0.05), (-0.05, 0.05)]),
                       ConstantVelocity((1.6, 0.5), (0.6, 0.0)), "runaway")
    free = orc.reach(STILL, g, start=tuple(S), speed=1.0, t_max=0.5)
    with_ob = orc.reach(STILL, g, start=tuple(S), speed=1.0, t_max=0.5, obstacles=[runaway])
    np.testing.assert_array_equal(free.arrival, with_ob.arrival)


def test_disc_across_the_route_only_during_a_window():
    """A disc (r = 0.1) moving north at 1 along x = 1 crosses the straight route
    (0.3, 0.5) → (1.7, 0.5) (F = 1, 1.4 long) exactly when the vehicle would be there
    (t = 0.7). Bounds: never faster than 1.4; never slower than the feasible plan 'stop at
    x = 0.85 (0.15 from the disc's path) until the disc's lower edge has passed y = 0.5 at
    t = 0.8 (plus a cell of margin), then go on', 1.65 + 0.01. The same disc 0.5 earlier
    has crossed before the vehicle arrives and changes the time by less than a cell."""
    g = grid(201)
    h = g.dx
    goal = (1.7, 0.5)

    def disc(t_cross):
        return Obstacle(orc.obstacles.Circle(0.1), ConstantVelocity((1.0, 0.5), (0.0, 1.0), t_cross))

    late = orc.plan(STILL, g, start=(0.3, 0.5), goal=goal, speed=1.0, obstacles=[disc(0.7)])
    assert 1.4 + 2 * h < late.arrival_time < 1.65 + h
    assert late.clearances[0].distance > 0.0
    early = orc.plan(STILL, g, start=(0.3, 0.5), goal=goal, speed=1.0, obstacles=[disc(0.2)])
    assert abs(early.arrival_time - 1.4) < h
    assert early.clearances[0].distance > 0.0


def test_square_moving_west_is_never_entered():
    """Fig. 1: still water, a square of side 0.2 moving west at 0.5 towards the start. At every
    kept time level the level set is positive at the centres more than a cell inside the
    square (the front wraps around it), and away from its path the front is the obstacle-free
    one to a tenth of a cell (the band is rebuilt at other times, which moves the front by
    measured 0.056 cells at most)."""
    g = grid(201)
    square = Obstacle(Polygon([(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)]),
                      ConstantVelocity((1.3, 0.5), (-0.5, 0.0)), "square")
    res = orc.reach(STILL, g, start=(0.4, 0.5), speed=0.5, t_max=2.0, obstacles=[square])
    free = orc.reach(STILL, g, start=(0.4, 0.5), speed=0.5, t_max=2.0)
    X, Y = np.meshgrid(g.xc, g.yc)
    H = res.history
    assert len(H) > 50
    for k in range(0, len(H), 5):
        t, frame = H.times[k], H.frame(k)
        deep = square.signed_distance(X, Y, t) < -g.dx
        assert np.all(frame[deep] > 0.0)
    far = X < 0.75  # where the square is only once the front has passed
    ok = far & np.isfinite(free.arrival)
    np.testing.assert_allclose(res.arrival[ok], free.arrival[ok], atol=0.1 * g.dx / 0.5)
    # and it did change the front behind the square
    behind = (np.abs(Y - 0.5) < 0.05) & (X > 1.0) & (X < 1.2)
    assert np.all(res.arrival[behind] > free.arrival[behind] + 0.05)


def test_start_inside_an_obstacle_is_an_error():
    with pytest.raises(orc.InvalidInput, match=r"start = \(1, 0.5\) lies inside obstacle 'disc'"):
        orc.plan(STILL, grid(51), start=(1.0, 0.5), goal=(1.8, 0.5), speed=1.0,
                 obstacles=[circle(C, R, name="disc")])


def test_goal_inside_a_fixed_obstacle_is_an_error():
    with pytest.raises(orc.InvalidInput, match=r"goals\[0\] = \(1.05, 0.5\) lies inside the fixed obstacle"):
        orc.plan(STILL, grid(51), start=(0.2, 0.5), goal=(1.05, 0.5), speed=1.0,
                 obstacles=[circle(C, R, name="disc")])


def test_not_an_obstacle_is_an_error():
    with pytest.raises(orc.InvalidInput, match=r"obstacles\[0\] = 3: not an obstacle"):
        orc.reach(STILL, grid(51), start=(0.2, 0.5), goals=[(1.5, 0.5)], speed=1.0, obstacles=[3])


def test_a_route_that_enters_an_obstacle_fails_loudly():
    """The check after backtracking: a path through the disc is an error, never a result;
    grazing it by less than a tenth of a cell is allowed."""
    from oceanreach.planning.plan import check_clearance

    g = grid(101)
    disc = circle(C, R, name="disc")
    t = np.linspace(0.0, 1.2, 25)

    def route(y):
        xy = np.stack([0.4 + t, np.full_like(t, y)], 1)
        return orc.Route(t=t, xy=xy, heading=np.zeros_like(t), speed=1.0, start=tuple(xy[0]),
                         goal=tuple(xy[-1]), t0=0.0, arrival_time=1.2)

    with pytest.raises(orc.ObstacleViolation, match=r"enters obstacle 'disc' by 0.1 at t = 0.6"):
        check_clearance(route(0.6), [disc], g)
    (c,) = check_clearance(route(0.5 + R + 0.01), [disc], g)
    assert c.distance == pytest.approx(0.01, abs=1e-9) and c.t == pytest.approx(0.6, abs=1e-6)
    (c,) = check_clearance(route(0.5 + R - 0.05 * g.dx), [disc], g)
    assert c.distance == pytest.approx(-0.05 * g.dx, abs=1e-9)


def test_routes_keep_clear_and_report_it():
    routes = orc.plan_many(STILL, grid(201), start=tuple(S), goals=GOALS, speed=1.0,
                           obstacles=[circle(C, R, name="disc")])
    for r in routes:
        (c,) = r.clearances
        assert c.obstacle == "disc" and c.distance > 0.0
        assert r.summary()["clearances"][0]["clearance"] == c.distance


def test_kept_level_sets():
    g = grid(51)
    assert orc.reach(STILL, g, start=tuple(S), goals=[(1.5, 0.5)], speed=1.0).history is None
    res = orc.reach(STILL, g, start=tuple(S), goals=[(1.5, 0.5)], speed=1.0,
                    settings=orc.Settings(keep_levels=True))
    H = res.history
    assert len(H) == res.stats["steps"] + 1 and H.times[0] == pytest.approx(res.disc.t0 + res.disc.tau)
    # in still water φ is near the front the signed distance to the disc of radius F t (while
    # the disc is inside the domain, t < 0.4): measured 0.081 cells at most within a cell of it
    X, Y = np.meshgrid(g.xc, g.yc)
    t = H.times[int(np.searchsorted(H.times, 0.38))]
    phi = H.block(t, slice(None), slice(None))
    d = np.hypot(X - S[0], Y - S[1]) - t
    near = np.abs(d) < g.dx
    assert near.sum() > 50
    np.testing.assert_allclose(phi[near], d[near], rtol=0, atol=0.1 * g.dx)
    with pytest.raises(orc.InvalidInput, match=r"Settings\.keep_levels = 'yes'"):
        orc.Settings(keep_levels="yes")


@pytest.mark.parametrize("budget", [1.0e9, 6.0e5])
def test_kept_steps_are_the_level_set_itself(monkeypatch, budget):
    """The kept steps (band values on top of full snapshots) are, bit for bit, float32 copies
    of the level set at every kept time, here while a square sweeps over reached cells (kept
    whole) and the band is rebuilt; also when the budget thins the steps out."""
    from oceanreach.levelset import history, solver
    from oceanreach.levelset.kernels import GHOST

    copies = {}

    class Checked(history.History):
        def __init__(self, shape):
            super().__init__(shape, budget=budget)

        def record(self, t, level, spans=None, full=False):
            copies[float(t)] = level[GHOST:-GHOST, GHOST:-GHOST].astype(np.float32)
            super().record(t, level, spans, full)

    monkeypatch.setattr(solver, "History", Checked)
    g = grid(101)
    square = Obstacle(Polygon([(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)]),
                      ConstantVelocity((1.3, 0.5), (-0.5, 0.0)), "square")
    res = orc.reach(STILL, g, start=(0.4, 0.5), speed=0.5, t_max=2.0, obstacles=[square])
    H = res.history
    assert res.stats["rebuilds"] > 5
    assert (H.stride > 1) == (budget < 1e9) and len(H) > 20
    kinds = {"full": 0, "band": 0}
    for k, t in enumerate(H.times):
        kinds["band" if H._kept[k][1] is not None else "full"] += 1
        np.testing.assert_array_equal(H.frame(k), copies[t].astype(float))
        # a block is the same cells of the frame
        np.testing.assert_array_equal(H._block(k, slice(10, 17), slice(40, 45)), H.frame(k)[10:17, 40:45])
    assert kinds["band"] > 2 * kinds["full"] > 0
    # the few cells the backtracking asks for (a compiled path) are those of the whole field,
    # at the kept times, between them and beyond them
    rng = np.random.default_rng(2)
    ts = np.concatenate([H.times[::7], rng.uniform(H.times[0] - 0.1, H.times[-1] + 0.1, 40)])
    for t in ts:
        whole = H.block(t, slice(None), slice(None))
        for j, i in rng.integers(0, 97, (6, 2)):
            np.testing.assert_array_equal(H.block(t, slice(j, j + 4), slice(i, i + 4)),
                                          whole[j:j + 4, i:i + 4])
        np.testing.assert_array_equal(H.block(t, slice(99, 101), slice(0, 3)), whole[99:101, 0:3])

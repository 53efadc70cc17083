"""Obstacle shapes, motions, the Obstacle wrapper and the compiled cell lists of the level-set solve.

Every reference value is derived independently of the code under test: closed forms worked by hand
(in the comments), brute-force geometry (dense boundary sampling, shapely), or direct enumeration
of all cell centres.
"""

import numpy as np
import pytest
import shapely

import oceanreach as orc
from oceanreach.errors import InvalidInput
from oceanreach.levelset.kernels import GHOST
from oceanreach.levelset.obstacles import ObstacleCells
from oceanreach.obstacles import (
    Circle,
    ConstantVelocity,
    Ellipse,
    Fixed,
    Obstacle,
    Path,
    Patrol,
    Polygon,
    Timetable,
    circle,
)

RNG = np.random.default_rng(20240611)


# ---------------------------------------------------------------- shapes
def test_circle_signed_distance_is_norm_minus_radius():
    r = 0.37
    x, y = RNG.uniform(-1, 1, (2, 500))
    ref = np.sqrt(x * x + y * y) - r
    np.testing.assert_allclose(Circle(r).signed_distance(x, y), ref, rtol=0, atol=1e-12)
    # by hand: on the boundary (3-4-5 triangle scaled), the centre, and far away
    d = Circle(0.5).signed_distance([0.3, 0.0, 3.0], [0.4, 0.0, 4.0])
    np.testing.assert_allclose(d, [0.0, -0.5, 4.5], rtol=0, atol=1e-12)


def brute_ellipse(a, b, angle, x, y, n=200_000):
    """Min distance to n boundary samples, sign from the implicit inequality, and the resolution.

    Samples are exact boundary points, so the brute distance is never below the true one; the true
    foot point lies on an arc between two samples of length <= max(a, b)·2π/n, so some sample is
    within half of it: 0 <= brute − exact <= max(a, b)·π/n (= 4.7e-6 for a = 0.3, n = 2e5)."""
    th = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    c, s = np.cos(angle), np.sin(angle)
    bx, by = c * a * np.cos(th) - s * b * np.sin(th), s * a * np.cos(th) + c * b * np.sin(th)
    d = np.array([np.min(np.hypot(px - bx, py - by)) for px, py in zip(x, y, strict=True)])
    u, v = c * x + s * y, -s * x + c * y
    inside = (u / a) ** 2 + (v / b) ** 2 < 1.0
    return d, inside, max(a, b) * np.pi / n


# the on-axis points below take the closed-form branch; the bisection, which runs on them too before
# being overridden, divides 0/0 there
@pytest.mark.parametrize("a, b", [(0.3, 0.1), (0.1, 0.3)], ids=["a>b", "a<b-swap"])
def test_ellipse_signed_distance_against_brute_force(a, b):
    angle = 0.4
    c, s = np.cos(angle), np.sin(angle)
    x, y = RNG.uniform(-0.45, 0.45, (2, 30))
    k = np.linspace(0.05, 0.95, 10)  # points strictly inside, along rays through the centre
    phi = RNG.uniform(0, 2 * np.pi, 10)
    lu, lv = k * a * np.cos(phi), k * b * np.sin(phi)
    # points exactly on the major axis, inside below the evolute's cusp (A² − B²)/A = 0.2667:
    # with sq a power of two, sq·cos and sq·sin are exact, so the local minor coordinate is exactly 0
    sq = np.array([0.0, 0.0625, -0.125, 0.25])
    ax, ay = (sq * c, sq * s) if a > b else (-sq * s, sq * c)
    x = np.concatenate([x, c * lu - s * lv, ax])
    y = np.concatenate([y, s * lu + c * lv, ay])
    d = Ellipse(a, b, angle).signed_distance(x, y)
    ref, inside, res = brute_ellipse(a, b, angle, x, y)
    np.testing.assert_array_equal(d < 0, inside)
    gap = ref - np.abs(d)
    assert gap.min() >= -1e-12 and gap.max() <= res + 1e-12, (gap.min(), gap.max(), res)
    # closed form on the axis (worked by hand): foot (A²u/(A²−B²), B·sqrt(1 − x0²/A²)) gives
    # d² = B²(1 − u²/(A² − B²))
    A, B = max(a, b), min(a, b)
    np.testing.assert_allclose(d[-4:], -B * np.sqrt(1 - sq**2 / (A * A - B * B)), rtol=0, atol=1e-12)


@pytest.mark.parametrize("angle, x, y, u", [
    (0.4, -0.14 * np.cos(0.4), -0.14 * np.sin(0.4), 0.14),  # local v = -7e-18 after rotation
    (0.0, 0.1, 1e-16, 0.1),  # v = 1e-16
], ids=["rotated-axis", "v=1e-16"])
def test_ellipse_near_major_axis_inside(angle, x, y, u):
    # the distance is 1-Lipschitz, so it is within |v| <= 1e-16 of the on-axis closed form above
    d = Ellipse(0.3, 0.1, angle).signed_distance(x, y)
    np.testing.assert_allclose(d, -0.1 * np.sqrt(1 - u**2 / 0.08), rtol=0, atol=1e-12)


L_SHAPE = [(0, 0), (2, 0), (2, 1), (1, 1), (1, 2), (0, 2)]


@pytest.mark.parametrize("verts", [L_SHAPE, L_SHAPE[::-1]], ids=["ccw", "cw"])
def test_polygon_signed_distance_against_shapely(verts):
    p = Polygon(verts)
    v = p.vertices  # reoriented counter-clockwise: positive shoelace area (the L has area 3)
    assert 0.5 * np.sum(v[:, 0] * np.roll(v[:, 1], -1) - np.roll(v[:, 0], -1) * v[:, 1]) == pytest.approx(3.0)
    x, y = RNG.uniform(-0.5, 2.5, (2, 400))
    ref_poly = shapely.Polygon(L_SHAPE)
    pts = shapely.points(x, y)
    ref = np.where(shapely.contains(ref_poly, pts), -1, 1) * shapely.distance(ref_poly.exterior, pts)
    np.testing.assert_allclose(p.signed_distance(x, y), ref, rtol=0, atol=1e-12)  # both exact
    assert (ref < 0).sum() > 50 and (ref > 0).sum() > 50
    # by hand: in the notch (0.5 from both notch edges), inside (0.5 / 0.2 from the outer edges),
    # beyond the corner (√5 to the vertices (2, 1) and (1, 2))
    d = p.signed_distance([1.5, 0.5, 0.2, 3.0], [1.5, 0.5, 1.5, 3.0])
    np.testing.assert_allclose(d, [0.5, -0.5, -0.2, np.sqrt(5.0)], rtol=0, atol=1e-12)


@pytest.mark.parametrize("verts", [
    [(0, 0), (1, 0)],  # fewer than 3
    [(0, 0), (1, 1), (1, 0), (0, 1)],  # bow-tie
    [(0, 0), (1, 0), (np.nan, 1)],
], ids=["two", "bowtie", "nan"])
def test_polygon_invalid_input(verts):
    with pytest.raises(InvalidInput, match=r"Polygon\.vertices"):
        Polygon(verts)


def test_polygon_two_vertices_closed_ring():
    with pytest.raises(InvalidInput, match=r"Polygon\.vertices"):
        Polygon([(0, 0), (1, 0), (0, 0)])


# ---------------------------------------------------------------- motions
T34 = np.linspace(-3.0, 8.0, 12).reshape(3, 4)


def test_fixed():
    m = Fixed((0.5, -1.5))
    assert m.steady and m.max_speed(0, 10) == 0.0
    np.testing.assert_array_equal(m.position(T34), np.broadcast_to([0.5, -1.5], (3, 4, 2)))
    np.testing.assert_array_equal(m.velocity(T34), np.zeros((3, 4, 2)))


def test_constant_velocity():
    m = ConstantVelocity((1.0, -2.0), (0.5, 0.25), t0=3.0)
    assert not m.steady
    pos = m.position(T34)
    assert pos.shape == (3, 4, 2)
    np.testing.assert_allclose(pos[..., 0], 1.0 + 0.5 * (T34 - 3.0), rtol=0, atol=1e-14)
    np.testing.assert_allclose(pos[..., 1], -2.0 + 0.25 * (T34 - 3.0), rtol=0, atol=1e-14)
    np.testing.assert_allclose(m.position([3.0, 7.0, -1.0]), [(1, -2), (3, -1), (-1, -3)], atol=1e-14)
    np.testing.assert_array_equal(m.velocity(T34), np.broadcast_to([0.5, 0.25], (3, 4, 2)))


# P0 → P1 is 3 long (along +x), P1 → P2 is 4 long (along +y); the cycle P0 P1 P2 P1 P0 is 14 long,
# at speed 2 it takes 7. Arc length from t0 = 1: s = s0 + 2 (t − 1) mod 14 (s0 = 0, or 7 at P2).
PTS = [(0, 0), (3, 0), (3, 4)]
PATROL_CASES = {  # start: [(t − t0, position, velocity)]
    0: [(0.0, (0, 0), (2, 0)), (0.75, (1.5, 0), (2, 0)), (1.5, (3, 0), (0, 2)), (2.5, (3, 2), (0, 2)),
        (3.5, (3, 4), (0, -2)), (4.5, (3, 2), (0, -2)), (6.0, (2, 0), (-2, 0)), (7.0, (0, 0), (2, 0))],
    2: [(0.0, (3, 4), (0, -2)), (1.0, (3, 2), (0, -2)), (3.0, (1, 0), (-2, 0)), (3.5, (0, 0), (2, 0)),
        (4.0, (1, 0), (2, 0)), (5.5, (3, 1), (0, 2)), (7.0, (3, 4), (0, -2))],
}


@pytest.mark.parametrize("start", [0, 2])
def test_patrol_positions_velocities_and_period(start):
    m = Patrol(PTS, 2.0, start=start, t0=1.0)
    dt, pos, vel = (np.array(c, dtype=float) for c in zip(*PATROL_CASES[start], strict=True))
    for k in (-2, 0, 1, 3):  # a full back-and-forth cycle takes 7 (before t0 too)
        t = 1.0 + dt + 7.0 * k
        np.testing.assert_allclose(m.position(t), pos, rtol=0, atol=1e-12)
        np.testing.assert_allclose(m.velocity(t), vel, rtol=0, atol=1e-12)
    assert m.max_speed(0, 100) == 2.0


@pytest.mark.parametrize("kwargs, field", [
    ({"points": [(0, 0)], "speed": 1.0}, r"Patrol\.points"),
    ({"points": [(0, 0), (1, 1), (1, 1)], "speed": 1.0}, r"Patrol\.points\[1\] and \[2\] coincide"),
    ({"points": PTS, "speed": 0.0}, r"Patrol\.speed"),
    ({"points": PTS, "speed": -1.0}, r"Patrol\.speed"),
    ({"points": PTS, "speed": 1.0, "start": 3}, r"Patrol\.start"),
    ({"points": PTS, "speed": 1.0, "start": -1}, r"Patrol\.start"),
    ({"points": PTS, "speed": 1.0, "start": 1.0}, r"Patrol\.start"),
])
def test_patrol_invalid_input(kwargs, field):
    with pytest.raises(InvalidInput, match=field):
        Patrol(**kwargs)


def test_timetable():
    m = Timetable([0.0, 2.0, 5.0], [(0, 0), (4, 2), (4, -4)])
    assert m.time_span() == (0.0, 5.0)
    # by hand: t = 1 halfway along the first leg; t = 3.5 halfway along the second (2 + 0.5·(−6) = −1)
    np.testing.assert_allclose(m.position([0.0, 1.0, 2.0, 3.5, 5.0]),
                               [(0, 0), (2, 1), (4, 2), (4, -1), (4, -4)], rtol=0, atol=1e-14)
    # per segment: (4, 2)/2 and (0, −6)/3
    np.testing.assert_allclose(m.velocity(np.array([[0.5, 1.9], [2.5, 4.9]])),
                               [[(2, 1), (2, 1)], [(0, -2), (0, -2)]], rtol=0, atol=1e-14)
    assert m.max_speed(0.0, 5.0) == pytest.approx(np.sqrt(5.0))
    assert m.max_speed(3.0, 4.0) == pytest.approx(2.0)


@pytest.mark.parametrize("times, positions, field", [
    ([0, 2, 2], [(0, 0), (1, 0), (2, 0)], r"Timetable\.times\[2\]"),
    ([0, 3, 1], [(0, 0), (1, 0), (2, 0)], r"Timetable\.times\[2\]"),
    ([0, 1, 2], [(0, 0), (1, 0)], r"Timetable\.positions"),
])
def test_timetable_invalid_input(times, positions, field):
    with pytest.raises(InvalidInput, match=field):
        Timetable(times, positions)


def test_path_velocity_given_and_finite_differences():
    def fn(t):
        return np.cos(t), np.sin(t)

    def vel(t):
        return -np.sin(t), np.cos(t)

    t = np.linspace(-10.0, 10.0, 12).reshape(3, 4)
    exact = np.stack([-np.sin(t), np.cos(t)], axis=-1)
    np.testing.assert_allclose(Path(fn).position(t), np.stack([np.cos(t), np.sin(t)], -1), atol=1e-15)
    np.testing.assert_allclose(Path(fn, velocity=vel).velocity(t), exact, rtol=0, atol=1e-15)
    # central differences with step δ = 1e-6·max(1, |t|) <= 1e-5: truncation δ²/6 ~ 2e-11,
    # round-off ~ 1e-16/δ ~ 1e-10; 1e-6 leaves a wide margin but catches a one-sided or wrong step
    np.testing.assert_allclose(Path(fn).velocity(t), exact, rtol=0, atol=1e-6)


def test_path_nan_is_invalid():
    m = Path(lambda t: (np.nan, t))
    with pytest.raises(InvalidInput, match=r"Path\.fn"):
        m.position([0.0, 1.0])
    with pytest.raises(InvalidInput, match=r"Path\.fn"):
        m.velocity(0.5)


# ---------------------------------------------------------------- obstacle
def test_moving_circle_signed_distance():
    ob = Obstacle(Circle(0.2), ConstantVelocity((1.0, 0.5), (0.3, -0.1), t0=2.0))
    x, y = RNG.uniform(0, 2, (2, 50))
    for t in (0.0, 2.0, 3.5, 10.0):
        cx, cy = 1.0 + 0.3 * (t - 2.0), 0.5 - 0.1 * (t - 2.0)
        np.testing.assert_allclose(ob.signed_distance(x, y, t), np.hypot(x - cx, y - cy) - 0.2, atol=1e-12)
    t = RNG.uniform(0, 10, 50)  # a time per point
    ref = np.hypot(x - 1.0 - 0.3 * (t - 2.0), y - 0.5 + 0.1 * (t - 2.0)) - 0.2
    np.testing.assert_allclose(ob.signed_distance(x, y, t), ref, rtol=0, atol=1e-12)


# The route goes (0, 0) → (2, 0) over t in [0, 4] (velocity (0.5, 0)); the disc centre is (1, y0) at
# t = 0 moving at (0, −0.2). Relative position r(t) = r0 + w t with r0 = (−1, −y0), w = (0.5, 0.2):
# closest at t* = −r0·w/|w|² = (0.5 + 0.2 y0)/0.29, distance |r0 × w|/|w| = |0.5 y0 − 0.2|/√0.29.
@pytest.mark.parametrize("y0, radius", [(1.0, 0.25), (0.5, 0.3)])  # clear: 0.3/√.29; inside: 0.05/√.29
def test_clearance_along_moving_disc(y0, radius):
    ob = circle((1.0, y0), radius, velocity=(0.0, -0.2))
    c = ob.clearance_along([0.0, 4.0], [(0.0, 0.0), (2.0, 0.0)], spacing=0.05)
    tstar = (0.5 + 0.2 * y0) / 0.29
    expected = abs(0.5 * y0 - 0.2) / np.sqrt(0.29) - radius
    assert (expected < 0) == (y0 == 0.5)
    assert c.distance == pytest.approx(expected, abs=1e-6)  # golden section resolves values to ~1e-16
    # the minimum is flat (quadratic in t), so its location is only resolved to ~sqrt(eps)
    assert c.t == pytest.approx(tstar, abs=1e-6) and c.x == pytest.approx(0.5 * tstar, abs=1e-6)
    assert c.y == 0.0


def test_circle_helper_motion():
    ob = circle((0.3, 0.7), 0.1, velocity=(0, 0))
    assert isinstance(ob.motion, Fixed) and ob.steady
    np.testing.assert_array_equal(ob.position(5.0), [0.3, 0.7])
    moving = circle((0.3, 0.7), 0.1, velocity=(1, 0), t0=1.0)
    assert isinstance(moving.motion, ConstantVelocity) and not moving.steady
    np.testing.assert_allclose(moving.position(3.0), [2.3, 0.7], atol=1e-15)


# ---------------------------------------------------------------- compiled cell lists
GRID = orc.Grid(x=(0, 2), y=(0, 1), shape=(80, 40))
H = GRID.dx  # = dy = 0.025
PADDED = (GRID.ny + 2 * GHOST, GRID.nx + 2 * GHOST)
XC, YC = np.meshgrid(GRID.xc, GRID.yc)  # (ny, nx), as the padded [J, I] minus GHOST
MOVING_CIRCLE = Obstacle(Circle(0.2113), ConstantVelocity((0.6, 0.45), (0.3, -0.2)))  # at t=1.3: (0.99, 0.19)
POLYGON = Obstacle(Polygon([(1.21, 0.13), (1.83, 0.17), (1.79, 0.43), (1.47, 0.41), (1.44, 0.86),
                            (1.19, 0.84)]))  # non-convex, Fixed at the origin: absolute vertices
T = 1.3


def listed(obstacles, margin, inband=None, band_only=True):
    inband = np.ones(PADDED, dtype=bool) if inband is None else inband
    cells, info = ObstacleCells(obstacles, GRID, margin).at(T, inband, band_only=band_only)
    assert len({tuple(c) for c in cells.tolist()}) == len(cells)  # each cell once
    return cells - GHOST, info  # as unpadded (j, i)


def mask_of(cells):
    m = np.zeros(XC.shape, dtype=bool)
    m[cells[:, 0], cells[:, 1]] = True
    return m


@pytest.mark.parametrize("ob", [MOVING_CIRCLE, POLYGON], ids=["circle", "polygon"])
def test_cells_exact_shapes(ob):
    margin = H
    d = ob.signed_distance(XC, YC, T)
    # well-posed: no centre within round-off of the threshold or of the boundary
    assert np.abs(d - margin).min() > 1e-9 and np.abs(d).min() > 1e-9
    cells, info = listed([ob], margin)
    np.testing.assert_array_equal(mask_of(cells), d < margin)
    np.testing.assert_array_equal(info[:, :2], np.broadcast_to(ob.velocity(T), (len(cells), 2)))
    # both distances are exact (point–segment / |p − c| − r), so only round-off separates them
    np.testing.assert_allclose(info[:, 2], margin - d[cells[:, 0], cells[:, 1]], rtol=0, atol=1e-12)


def test_cells_ellipse():
    # The kernel uses the first-order distance (q − 1)/|∇q| of q = |(u/a, v/b)|. Outside, q − 1 is
    # convex and vanishes at the foot point y, so 0 >= (q − 1)(p) − |∇q(p)| |p − y|: the estimate
    # is <= the exact distance (never misses a cell), exact on the axes and off by a fraction of a
    # cell elsewhere at distance ~ h. So cells farther than margin + 0.2 h must not be listed.
    ob = Obstacle(Ellipse(0.3, 0.1, 0.4), Fixed((1.013, 0.487)))
    margin = H
    d = ob.signed_distance(XC, YC, T)
    assert np.abs(d - margin).min() > 1e-9
    got = mask_of(listed([ob], margin)[0])
    assert got[d < margin - 0.2 * H].all() and not got[d > margin + 0.2 * H].any()
    assert got[d < margin].all()  # the one-sided bound above


def test_cells_overlapping_take_the_deeper_obstacle():
    a = Obstacle(Circle(0.2), ConstantVelocity((0.8, 0.5), (0.4, 0.1)))  # at T: (1.32, 0.63)
    b = Obstacle(Circle(0.15), ConstantVelocity((1.81, 0.16), (-0.2, 0.3)))  # at T: (1.55, 0.55)
    margin = H
    da, db = a.signed_distance(XC, YC, T), b.signed_distance(XC, YC, T)
    both = (da < margin) & (db < margin)
    assert both.sum() > 20 and np.abs(da - db)[both].min() > 1e-9  # overlap, no ties
    cells, info = listed([a, b], margin)
    np.testing.assert_array_equal(mask_of(cells), (da < margin) | (db < margin))
    j, i = cells[:, 0], cells[:, 1]
    deeper_a = (da < db)[j, i]
    np.testing.assert_array_equal(info[:, :2], np.where(deeper_a[:, None], a.velocity(T), b.velocity(T)))
    assert deeper_a[both[j, i]].any() and not deeper_a[both[j, i]].all()
    np.testing.assert_allclose(info[:, 2], margin - np.minimum(da, db)[j, i], rtol=0, atol=1e-12)


def test_cells_band_only():
    margin = H
    d = MOVING_CIRCLE.signed_distance(XC, YC, T)
    inband = np.ones(PADDED, dtype=bool)
    inband[:, : GHOST + 40] = False  # off the band: x < 1, the left part of the disc (centre 0.99)
    band = inband[GHOST:-GHOST, GHOST:-GHOST]
    assert ((d < margin) & ~band).sum() > 20 and ((d < margin) & band).sum() > 20
    oc = ObstacleCells([MOVING_CIRCLE], GRID, margin)
    for _ in range(2):  # the scratch arrays are reset between calls
        cells, _ = oc.at(T, inband, band_only=True)
        np.testing.assert_array_equal(mask_of(cells - GHOST), (d < margin) & band)
        cells, _ = oc.at(T, inband, band_only=False)
        np.testing.assert_array_equal(mask_of(cells - GHOST), d < margin)


def test_obstacle_cells_on_the_grid():
    # a disc of radius 0.3 centred on a cell corner of a 0.1 grid holds the centres at offsets
    # (±0.05, ±0.05) 0.071, (±0.05, ±0.15) and (±0.15, ±0.05) 0.158, (±0.15, ±0.15) 0.212,
    # (±0.05, ±0.25) and (±0.25, ±0.05) 0.255, (±0.15, ±0.25) and (±0.25, ±0.15) 0.292:
    # 4 + 8 + 4 + 8 + 8 = 32 cells; moving at (1, 0)
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(20, 10))
    ob = Obstacle(Circle(0.3), ConstantVelocity((0.5, 0.5), (1.0, 0.0)))
    for t in (0.0, 0.5):
        mask = ob.cells(grid, t)
        assert mask.shape == (10, 20) and mask.sum() == 32
        X, Y = np.meshgrid(grid.xc, grid.yc)
        assert np.allclose(X[mask].mean(), 0.5 + t) and np.allclose(Y[mask].mean(), 0.5)
    # with a margin of 0.06 those at (±0.25, ±0.25), (±0.05, ±0.35), (±0.35, ±0.05), 0.354, join
    assert ob.cells(grid, 0.0, margin=0.02).sum() == 32
    assert ob.cells(grid, 0.0, margin=0.06).sum() == 32 + 12


def test_speed_bounds_at_all_times():
    # asked once by the solve: the motions whose speed never changes give it, the others None
    from oceanreach.obstacles import Fixed, Patrol, Timetable

    assert Fixed((1.0, 2.0)).speed_bound == 0.0
    assert ConstantVelocity((0.0, 0.0), (3.0, 4.0)).speed_bound == 5.0
    assert Patrol([(0.0, 0.0), (1.0, 0.0)], 0.7).speed_bound == 0.7
    assert Timetable([0.0, 1.0, 2.0], [(0.0, 0.0), (1.0, 0.0), (1.0, 3.0)]).speed_bound is None

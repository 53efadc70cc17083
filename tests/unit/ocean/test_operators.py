"""Orders of the spatial operators on smooth exact fields (three or more grids each).

The error of an operator is the max over the faces the momentum equation advances of
``|discrete(q) - exact(q)|``; the order between grids ``n`` and ``2n`` is ``log2(e_n / e_2n)``.
"""

import numpy as np
import pytest

from oceanreach.grid import Grid
from oceanreach.ocean import Boundaries, Boundary, advection, diffusion
from oceanreach.ocean.advection import mc_slope
from oceanreach.ocean.staggering import UNKNOWN, frames
from oceanreach.ocean.stepper import coriolis

PI = np.pi
GRIDS = (16, 32, 64, 128)


def box(n, kind):
    grid = Grid(x=(0, 1), y=(0, 1), shape=(n, n))
    sides = {s: Boundary(kind=kind) for s in ("west", "east", "south", "north")}
    return grid, frames(grid, Boundaries(**sides))


def orders(errors):
    e = np.asarray(errors)
    return np.log2(e[:-1] / e[1:])


@pytest.mark.parametrize(("kind", "tangential"), [("noslip", np.sin), ("freeslip", np.cos)])
def test_diffusion_is_second_order(kind, tangential):
    # u = sin(pi x) T(pi y) meets the wall condition of the kind (T = sin: u = 0 on the
    # wall; T = cos: u_y = 0), and its mirror image across the wall is the ghost rule exactly,
    # so the truncation error is O(h^2) up to the wall rows. Both components (v in its frame).
    errors = {"u": [], "v": []}
    for n in GRIDS:
        grid, (fu, fv) = box(n, kind)
        for name, frame, (a, b) in (("u", fu, (grid.xf, grid.yc)), ("v", fv, (grid.yf, grid.xc))):
            A, B = np.meshgrid(a, b)  # frame coordinates: along, across the component
            q = np.sin(PI * A) * tangential(PI * B)
            L, bnd = diffusion.laplacian(frame)
            mask = frame.kind == UNKNOWN
            errors[name].append(np.abs(L @ q[mask] + bnd + 2 * PI**2 * q[mask]).max())
    for name, e in errors.items():
        # measured 1.99-2.00 on 16..128; 1.95 leaves room for nothing but the h^4 term
        assert np.all(orders(e) > 1.95), (name, e)
        assert diffusion.order == 2


def test_advection_is_second_order_on_taylor_green():
    # Taylor-Green cell u = sin(pi x) cos(pi y), v = -cos(pi x) sin(pi y) in a free-slip box:
    # divergence-free, so -(d(u^2)/dx + d(uv)/dy) = -(u u_x + v u_y), and the same for v.
    eu, ev, mean_u = [], [], []
    for n in GRIDS:
        grid, (fu, fv) = box(n, "freeslip")
        X, Y = np.meshgrid(grid.xf, grid.yc)
        Xv, Yv = np.meshgrid(grid.xc, grid.yf)
        u, v = np.sin(PI * X) * np.cos(PI * Y), -np.cos(PI * Xv) * np.sin(PI * Yv)
        exact_u = -PI * np.sin(PI * X) * np.cos(PI * X)  # -(u u_x + v u_y), simplified
        exact_v = -PI * np.sin(PI * Yv) * np.cos(PI * Yv)
        du = np.abs(advection.advection(fu, u, v) - exact_u)[fu.kind == UNKNOWN]
        dv = np.abs(advection.advection(fv, v.T, u.T).T - exact_v)[(fv.kind == UNKNOWN).T]
        eu.append(du.max())
        ev.append(dv.max())
        mean_u.append(du.mean())
    # measured max-norm orders 2.00, 2.00, 2.00 (the MC limiter's clipping at the extrema of
    # this field costs no order here); 1.9 allows for the first pair's h^3 term
    assert np.all(orders(eu) > 1.9), eu
    assert np.all(orders(ev) > 1.9), ev
    assert np.all(orders(mean_u) > 1.9), mean_u
    np.testing.assert_allclose(eu, ev, rtol=1e-9)  # the field is symmetric under x <-> y
    assert advection.order == 2


def test_advection_of_a_uniform_stream_is_zero():
    # a uniform u with v = 0 between walls at rest has no momentum flux divergence (exact)
    _, (fu, _) = box(8, "freeslip")
    u = np.full((8, 9), 0.7)
    u[:, [0, -1]] = 0.7
    out = advection.advection(fu, u, np.zeros((9, 8)))
    assert np.abs(out[:, 2:-2]).max() < 1e-14


def test_mc_slope_limits():
    q = np.array([0.0, 1.0, 3.0, 3.5, 3.0, 3.0])
    s = mc_slope(q[:-2], q[1:-1], q[2:])
    # central where smooth: (3 - 0)/2 = 1.5 <= 2 * 1; capped at 2 * 0.5 = 1; zero at the
    # extremum and next to the flat part
    np.testing.assert_allclose(s, [1.5, 1.0, 0.0, 0.0], atol=0)


def test_coriolis_is_exact_for_linear_fields():
    # the four-point averages are exact for linear fields; f = f0 + beta y at the face rows
    grid = Grid(x=(0, 2), y=(0, 1), shape=(10, 6))
    Xu, Yu = np.meshgrid(grid.xf, grid.yc)
    Xv, Yv = np.meshgrid(grid.xc, grid.yf)
    lin_u = lambda x, y: 0.3 - 0.5 * x + 2.0 * y  # noqa: E731
    lin_v = lambda x, y: -1.0 + 0.25 * x + 0.75 * y  # noqa: E731
    f0, beta = 2.0, 3.0
    cu, cv = coriolis((f0 + beta * grid.yc)[:, None], (f0 + beta * grid.yf)[:, None],
                      lin_u(Xu, Yu), lin_v(Xv, Yv))
    np.testing.assert_allclose(cu[:, 1:-1], ((f0 + beta * Yu) * lin_v(Xu, Yu))[:, 1:-1], atol=1e-13)
    np.testing.assert_allclose(cv[1:-1], (-(f0 + beta * Yv) * lin_u(Xv, Yv))[1:-1], atol=1e-13)

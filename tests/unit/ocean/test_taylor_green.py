"""Decaying Taylor–Green cell in a free-slip box: an exact solution of the full Eq. (23).

With f = 0 and no wind, u = sin(pi x) cos(pi y) E(t), v = -cos(pi x) sin(pi y) E(t),
E = exp(-2 pi^2 t / Re), solves the Navier–Stokes equations (the advection is balanced by a
pressure gradient) and meets free-slip walls on the unit square. It exercises every part of the
step: TVD advection, implicit diffusion, the incremental projection, AB2. With dt = 2 h^2 the
first-order time error is O(h^2) too, so the error converges at second order.
"""

import numpy as np

from oceanreach.grid import Grid
from oceanreach.ocean import Boundaries, Boundary, Numerics, OceanModel, Physics

PI, RE, T_END = np.pi, 10.0, 0.25


def error(n):
    grid = Grid(x=(0, 1), y=(0, 1), shape=(n, n))
    walls = Boundaries(**{s: Boundary(kind="freeslip") for s in ("west", "east", "south", "north")})
    X, Y = np.meshgrid(grid.xf, grid.yc)
    Xv, Yv = np.meshgrid(grid.xc, grid.yf)
    u0, v0 = np.sin(PI * X) * np.cos(PI * Y), -np.cos(PI * Xv) * np.sin(PI * Yv)
    dt = T_END / round(T_END * n**2 / 2)
    model = OceanModel(grid=grid, boundaries=walls, physics=Physics(re=RE), numerics=Numerics(dt=dt),
                       u=u0, v=v0)
    model.run(T_END)
    assert abs(model.state.t - T_END) < 1e-12
    decay = np.exp(-2 * PI**2 * T_END / RE)
    return max(np.abs(model.state.u - decay * u0).max(), np.abs(model.state.v - decay * v0).max())


def test_taylor_green_converges_at_second_order():
    e = np.array([error(n) for n in (16, 32, 64)])
    # measured 2.97e-3, 7.87e-4, 2.02e-4 (amplitude 0.61): orders 1.91, 1.97
    order = np.log2(e[:-1] / e[1:])
    assert np.all(order > 1.85), (e, order)
    assert e[-1] < 2.2e-4

"""Plane Poiseuille flow: the exact parabola u = 6 y (1 - y), v = 0, p_x = -12 / Re.

The channel (unit width, length 1, Re = 10) has the exact parabola as inflow, an outflow at
the east and no-slip walls; from rest it reaches a steady state (the last 2 time units change
u by < 1e-15), which is the steady solution of the spatial discretisation since the time
scheme is exact at steady state. Its error against the parabola converges at second order
(the ghost-cell wall condition is first-order accurate locally, second order globally).
"""

import numpy as np

from oceanreach.ocean import channel, divergence

RE = 10.0


def steady_error(n):
    model = channel(RE, n, length=1.0)
    model.run(4.0)
    before = model.state.u.copy()
    model.run(6.0)
    grid, state = model.grid, model.state
    exact = 6 * grid.yc * (1 - grid.yc)
    grad_p = (state.p[:, 1:] - state.p[:, :-1]) / grid.dx
    return {
        "change": np.abs(state.u - before).max(),
        "u": np.abs(state.u - exact[:, None]).max(),
        "v": np.abs(state.v).max(),
        # p_x beyond x = 1/4: the inflow parabola is not the discrete profile, which leaves an
        # inlet layer a few cells thin where p_x is off by O(1/Re) on every grid (0.17 at the
        # first face for n = 16, 32, 64), vanishing in any integral norm
        "p_x": np.abs(grad_p[:, n // 4:] + 12 / RE).max(),
        "div": np.abs(divergence(grid, state.u, state.v)).max(),
    }


def test_poiseuille_converges_at_second_order():
    results = [steady_error(n) for n in (16, 32, 64)]
    for r in results:
        assert r["change"] < 1e-12  # steady: measured 4e-16 .. 7e-16
        assert r["div"] < 1e-12  # round-off (measured 3e-15 .. 1.4e-14, U / h <= 96)
    e = np.array([r["u"] for r in results])
    # measured max errors 4.76e-3, 1.33e-3, 3.49e-4 (about 1.5 h^2); orders 1.84, 1.93
    order = np.log2(e[:-1] / e[1:])
    assert order[0] > 1.8 and order[1] > 1.9, (e, order)
    assert e[-1] < 3.6e-4
    # v vanishes and p_x tends to -12/Re at the same rate: measured orders 1.84, 1.85 (v) and
    # 1.80, 1.87 (p_x; errors 1.75e-2, 5.03e-3, 1.38e-3)
    for key in ("v", "p_x"):
        e = np.array([r[key] for r in results])
        assert np.all(np.log2(e[:-1] / e[1:]) > 1.75), (key, e)

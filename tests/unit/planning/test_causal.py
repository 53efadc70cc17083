"""The arrival-time field the routes follow has no local minimum away from the start."""

import numpy as np

import oceanreach as orc
from oceanreach.planning.backtrack import causal

GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(64, 64))


def _exact(speed=0.2, v=(0.05, 0.0), start=(0.2, 0.5)):
    # uniform current: T(x) solves |x - x0 - V T| = F T
    X, Y = np.meshgrid(GRID.xc, GRID.yc)
    dx, dy = X - start[0], Y - start[1]
    a = speed**2 - v[0] ** 2 - v[1] ** 2
    b = dx * v[0] + dy * v[1]
    return (-b + np.sqrt(b * b + a * (dx * dx + dy * dy))) / a


def test_a_smooth_field_is_left_exactly_as_it_is():
    T = _exact()
    assert np.array_equal(causal(T, GRID, 0.25, t_start=0.1), T)


def test_a_pocket_reached_too_early_is_raised_out_of():
    T = _exact()
    pocket = T.copy()
    pocket[30, 40] -= 0.5  # reached before all its neighbours
    pocket[30, 41] = pocket[30, 40]  # a two-cell pocket
    fixed = causal(pocket, GRID, 0.25, t_start=0.1)
    other = np.ones_like(T, dtype=bool)
    other[30, 40:42] = False
    assert np.array_equal(fixed[other], T[other])
    P = np.pad(fixed, 1, constant_values=np.inf)
    for j, i in ((30, 40), (30, 41)):
        nb = P[j:j + 3, i:i + 3].copy()
        nb[1, 1] = np.inf
        assert fixed[j, i] > nb.min()  # no longer a minimum: the gradient leads out


def test_max_step_caps_the_time_step():
    flow = orc.flows.Uniform(u=0.1)
    free = orc.plan(flow, GRID, start=(0.2, 0.5), goal=(0.8, 0.5), speed=0.2, simulate=False)
    capped = orc.plan(flow, GRID, start=(0.2, 0.5), goal=(0.8, 0.5), speed=0.2, simulate=False,
                      settings=orc.Settings(max_step=0.01))
    s_free, s_cap = free.info["reach"].stats, capped.info["reach"].stats
    assert s_cap["steps"] > s_free["steps"] and s_cap["dt_last"] <= 0.01
    # the same answer to the scheme's accuracy (2 T / 64² for the second-order default here)
    assert abs(capped.arrival_time - free.arrival_time) < 2e-3 * free.arrival_time

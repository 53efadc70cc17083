"""The exact small-time start front: halved near land, or refused at full size."""

import numpy as np

import oceanreach as orc
from oceanreach.levelset.start import start_front


def _grid():
    land = np.zeros((50, 100), dtype=bool)
    land[20:30, 55:65] = True  # an island centred on (1.2, 0.5)
    return orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(100, 50), land=land)


def test_full_size_front_or_none():
    grid, still = _grid(), orc.flows.Uniform(u=0.0, v=0.0)
    # far from the island: the disc of the full radius, exactly F t
    disc = start_front(still, grid, (0.5, 0.5), 0.2, 0.0, 0.15, shrink=False)
    assert disc is not None and disc.tau == 0.15 / 0.2
    r = np.hypot(*(disc.polygon - [0.5, 0.5]).T)
    np.testing.assert_allclose(r, 0.15, rtol=1e-12)
    # 0.1 from the island's west coast: the disc of radius 0.15 would touch it
    assert start_front(still, grid, (1.0, 0.5), 0.2, 0.0, 0.15, shrink=False) is None
    halved = start_front(still, grid, (1.0, 0.5), 0.2, 0.0, 0.15)
    assert halved.tau < 0.15 / 0.2
    assert np.hypot(*(halved.polygon - [1.0, 0.5]).T).max() < 0.1


def _counting(flow):
    # the flow, counting the calls of its velocity (four per RK4 step of the rays)
    calls = []

    class Counted(orc.flows.FunctionFlow):
        def velocity(self, x, y, t):
            calls.append(t)
            return flow.velocity(x, y, t)

    return Counted(flow.velocity), calls


def test_a_try_that_touches_land_or_an_obstacle_stops_early_with_the_same_front(monkeypatch):
    """A try of more than two cells whose rays touch land (or come near an obstacle) is halved
    as soon as they do; the front found is the one of tries run to their end."""
    from oceanreach.levelset import start
    from oceanreach.obstacles import Circle, Fixed, Obstacle

    grid = _grid()
    gyre = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)
    rock = Obstacle(Circle(0.05), Fixed((0.5, 0.75)), name="rock")
    cases = [((1.02, 0.5), ()), ((0.5, 0.6), (rock,))]
    full = start._rays
    for point, obstacles in cases:
        flow, calls = _counting(gyre)
        early = start_front(flow, grid, point, 0.2, 0.0, 0.15, obstacles=obstacles, clearance=0.02)
        n_early = len(calls)
        monkeypatch.setattr(start, "_rays", lambda *a, abort=None: full(*a))
        calls.clear()
        late = start_front(flow, grid, point, 0.2, 0.0, 0.15, obstacles=obstacles, clearance=0.02)
        monkeypatch.setattr(start, "_rays", full)
        assert early.tau == late.tau < 0.15 / 0.2
        np.testing.assert_array_equal(early.xs, late.xs)
        np.testing.assert_array_equal(early.ps, late.ps)
        assert n_early < len(calls)

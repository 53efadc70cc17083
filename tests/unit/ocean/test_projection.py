"""The projection makes the discrete divergence zero to round-off, with land and outflow.

Bound: ``max |div| < 1e-10 * U / h`` with U the velocity scale; the measured values are
1e-15 .. 1e-13 (a few hundred ulps of U / h), so the bound is five orders above them.
"""

import numpy as np
import pytest

from oceanreach.grid import Grid
from oceanreach.ocean import Boundaries, Boundary, OceanModel, Physics, cavity, channel, divergence
from oceanreach.ocean.stepper import Stepper


def islands(grid):
    X, Y = np.meshgrid(grid.xc, grid.yc)
    block = (np.abs(X - 0.4) < 0.12) & (np.abs(Y - 0.5) < 0.2)
    wall = np.abs(X - 0.75) < 0.05  # splits the box into two basins when the sides are walls
    return block | wall


def bound(grid, speed):
    return 1e-10 * speed / min(grid.dx, grid.dy)


@pytest.mark.parametrize("east", ["noslip", "outflow"])
def test_projection_of_a_random_field(east):
    # two basins (closed: each pinned; or the east one open to the outflow), a land block
    grid = Grid(x=(0, 1), y=(0, 1), shape=(24, 20))
    grid = grid.with_land(islands(grid))
    boundaries = Boundaries(east=Boundary(kind=east))
    stepper = Stepper.build(grid, boundaries, Physics(re=50.0), dt=0.01)
    rng = np.random.default_rng(3)
    u, v = rng.normal(size=(20, 25)), rng.normal(size=(21, 24))
    state = stepper.initial_state(u, v)  # fills the boundary values, then projects
    assert np.abs(divergence(grid, state.u, state.v)).max() < bound(grid, 3.0)
    # the known faces keep their values: zero normal velocity on land and walls
    assert np.all(state.u[:, 0] == 0) and np.all(state.v[[0, -1]] == 0)
    land = ~grid.water
    assert np.all(state.u[:, 1:-1][land[:, :-1] | land[:, 1:]] == 0)


def test_divergence_stays_at_round_off_during_runs():
    # cavity with islands, and a channel past an obstacle (inflow + outflow), 40 steps each
    grid = Grid(x=(0, 1), y=(0, 1), shape=(24, 24))
    grid = grid.with_land(islands(grid))
    lid = OceanModel(grid=grid, boundaries=Boundaries(north=Boundary(wall_speed=1.0)),
                     physics=Physics(re=200.0))
    ds = lid.run(40 * lid.dt)
    assert ds.div_max.max() < bound(grid, 1.0)
    model = channel(100.0, 16, length=2.0)
    obstacle = model.grid.with_land(lambda X, Y: (X - 0.6) ** 2 + (Y - 0.45) ** 2 < 0.15**2)
    model = OceanModel(grid=obstacle, boundaries=model.boundaries, physics=model.physics)
    ds = model.run(40 * model.dt, save_every=10 * model.dt)
    assert ds.sizes["time"] == 5
    assert float(ds.div_max.max()) < bound(obstacle, 1.5)
    assert np.isfinite(ds.u.values[-1][obstacle.water]).all()


def test_cavity_run_dataset():
    model = cavity(100.0, 8)
    ds = model.run(10 * model.dt, save_every=5 * model.dt)
    assert ds.u.dims == ("time", "y", "x") and ds.sizes == {"time": 3, "y": 8, "x": 8}
    for name in ("u", "v", "x", "y", "time"):
        assert {"units", "long_name"} <= set(ds[name].attrs), name
    assert ds.attrs["physics_re"] == 100.0 and ds.attrs["boundary_north_wall_speed"] == 1.0
    assert ds.attrs["dt"] == model.dt
    np.testing.assert_allclose(ds.time, [0, 5 * model.dt, 10 * model.dt], rtol=1e-12)
    assert float(ds.div_max.max()) < bound(model.grid, 1.0)

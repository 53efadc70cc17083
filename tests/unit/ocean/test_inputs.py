"""User mistakes raise InvalidInput naming the field and the value."""

import numpy as np
import pytest

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid
from oceanreach.ocean import Boundaries, Boundary, Numerics, OceanModel, Physics, cavity, channel


@pytest.mark.parametrize(
    ("make", "words"),
    [
        (lambda: cavity(0.0, 16), "Physics.re = 0.0"),
        (lambda: cavity(-5, 16), "Physics.re = -5"),
        (lambda: cavity(100.0, 3), "n = 3"),
        (lambda: cavity(100.0, 8.5), "n = 8.5"),
        (lambda: channel(10.0, 8, length=-1.0), "length = -1.0"),
        (lambda: Boundary(kind="periodic"), "Boundary.kind = 'periodic'"),
        (lambda: Boundary(kind="inflow"), "profile"),
        (lambda: Boundary(kind="outflow", profile=lambda s: s), "profile"),
        (lambda: Boundary(kind="freeslip", wall_speed=1.0), "wall_speed = 1.0"),
        (lambda: Boundaries(west="noslip"), "Boundaries.west = 'noslip'"),
        (lambda: Numerics(cfl=1.5), "Numerics.cfl = 1.5"),
        (lambda: Numerics(dt=0.0), "Numerics.dt = 0.0"),
        (lambda: Physics(re=10.0, beta=np.nan), "Physics.beta = nan"),
        (lambda: cavity(100.0, 8).run(-1.0), "t_end = -1.0"),
        (lambda: cavity(100.0, 8).run(1.0, save_every=0), "save_every = 0"),
    ],
)
def test_invalid_inputs(make, words):
    with pytest.raises(InvalidInput, match=words.replace("(", r"\(").replace(".", r"\.")):
        make()


def test_inflow_without_outflow_is_rejected():
    grid = Grid(x=(0, 1), y=(0, 1), shape=(8, 8))
    with pytest.raises(InvalidInput, match="net inflow"):
        OceanModel(grid=grid, boundaries=Boundaries(west=Boundary(kind="inflow", profile=np.ones_like)),
                   physics=Physics(re=10.0))


def test_fluid_at_rest_needs_a_velocity_scale():
    grid = Grid(x=(0, 1), y=(0, 1), shape=(8, 8))
    with pytest.raises(InvalidInput, match="velocity_scale"):
        OceanModel(grid=grid, boundaries=Boundaries(), physics=Physics(re=10.0))
    model = OceanModel(grid=grid, boundaries=Boundaries(), physics=Physics(re=10.0),
                       numerics=Numerics(velocity_scale=2.0, cfl=0.4))
    assert model.dt == pytest.approx(0.4 / (2.0 * 16))

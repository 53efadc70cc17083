"""Open-loop re-simulation: a vehicle carried out of the flow's domain misses by inf, not by
an error; a release time a round-off before a forecast's first record is that record."""

import numpy as np
import xarray as xr

import oceanreach as orc
from oceanreach.planning.simulate import miss_distance

TIMES = np.linspace(0.0, 1.0, 11)
X = Y = np.linspace(0.0, 1.0, 5)


def forecast(u):
    shape = (TIMES.size, Y.size, X.size)
    return orc.flows.GriddedFlow(xr.Dataset(
        {"u": (("time", "y", "x"), np.full(shape, u)), "v": (("time", "y", "x"), np.zeros(shape))},
        coords={"time": TIMES, "x": X, "y": Y}))


def test_leaving_the_domain_misses_by_inf():
    # heading straight at the east edge at 1 + 0.5 (current): out of the data at t = 0.2
    t = np.linspace(0.0, 0.5, 11)
    route = orc.Route(t=t, xy=np.stack([0.7 + 1.5 * t, np.full_like(t, 0.5)], 1),
                      heading=np.zeros_like(t), speed=1.0, start=(0.7, 0.5), goal=(1.45, 0.5),
                      t0=0.0, arrival_time=0.5)
    assert miss_distance(route, forecast(0.5)) == np.inf
    # the same schedule inside the domain hits its own end point
    inside = orc.Route(t=t, xy=route.xy * 0.5, heading=np.zeros_like(t), speed=0.25,
                       start=(0.35, 0.25), goal=(0.35 + 0.375 * 0.5, 0.25), t0=0.0,
                       arrival_time=0.5)
    assert miss_distance(inside, forecast(0.125)) < 1e-9


def test_release_a_round_off_before_the_first_record():
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(40, 40))
    r = orc.plan(forecast(0.2), grid, start=(0.2, 0.5), goal=(0.6, 0.5), speed=1.0, t0=-1e-13)
    assert np.isfinite(r.arrival_time)

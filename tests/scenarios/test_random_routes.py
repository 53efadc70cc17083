"""Random routes among the Philippine islands, on a coarse grid: every route off the coast it was
planned on (GSHHG at full resolution), flown at the vehicle's speed, no sooner than the straight
line allows, and every failure one named error (tests/support/random_routes.py; the thousand
pairs on the 3 km grid are ``validation/random_routes.py``).

Five starts drawn in the water of the registered ``philippines-glider`` domain on a 15 km grid
(seed 0), ten goals within 400 km of each: 50 pairs, in still water and in a steady uniform
current of 0.3 m/s towards the south-west (a glider at 0.5 m/s).
"""

import numpy as np
import pytest

import oceanreach as orc
from oceanreach.scenarios.build import build
from oceanreach.scenarios.catalogue import load
from support.random_routes import goals_near, run_pairs, water_points


@pytest.fixture(scope="module")
def pairs():
    spec, _, base = load("philippines-glider", [
        "domain.resolution=15 km", "flow={kind: uniform}", "outputs.animation=false"])
    grid = build(spec, base=base).grid
    rng = np.random.default_rng(0)
    starts = water_points(grid, 5, rng, margin=2 * grid.dx)
    goals = [goals_near(grid, s, 10, 400e3, rng) for s in starts]
    return grid, starts, goals


@pytest.mark.parametrize("current", [(0.0, 0.0), (-0.21, -0.21)])
def test_every_route_is_off_the_coast_flyable_and_never_too_fast(pairs, current):
    grid, starts, goals = pairs
    flow = orc.flows.Uniform(u=current[0], v=current[1])
    settings = orc.Settings.preset("default")
    tally = run_pairs(flow, grid, starts, goals, 0.5, t_max=44 * 86400.0, settings=settings,
                      spacing=100.0, vmax=float(np.hypot(*current)))
    print(f"{current}: {tally.routes} routes of {tally.pairs}, errors {tally.errors}, worst "
          f"speed ratio {tally.worst_ratio:.4f}, route vs front median "
          f"{np.median(tally.front):+.4f}, {tally.wall:.1f} s")
    for kind, message in tally.messages:
        print(f"  {kind}: {message}")
    assert tally.pairs == 50
    assert tally.on_land == 0 and tally.too_fast == 0 and tally.below_bound == 0
    # the failures are the enclosed goals only (water the 15 km grid does not join to the
    # start's; counted, with the passage, by the solver): no route the backtracking lost
    assert set(tally.errors) <= {"enclosed"}
    assert tally.routes + tally.errors.get("enclosed", 0) == tally.pairs
    assert tally.routes >= 45

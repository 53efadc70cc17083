"""The Python API refuses bad input with one InvalidInput naming the field, the value and what
would be valid: grid shapes, grid sizes, speeds and times; a start equal to the goal is a route
of zero length."""

import re

import numpy as np
import pytest
from shapely.geometry import Point

import oceanreach as orc

GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(50, 50))  # h = 0.02
STILL = orc.flows.Uniform()
START, GOAL = (0.2, 0.2), (0.5, 0.5)


def plan(**kw):
    args = {"flow": STILL, "grid": GRID, "start": START, "goal": GOAL, "speed": 1.0, "simulate": False}
    args.update(kw)
    flow, grid = args.pop("flow"), args.pop("grid")
    return orc.plan(flow, grid, **args)


# ---- finding 3: Grid(shape=(4.7, 4.2)) silently becomes (4, 4) ---------------------------------

@pytest.mark.parametrize(("shape", "shown"), [
    ((4.7, 4.2), "4.7 (float)"), ((10, 4.0), "4.0 (float)"), ((True, 10), "True (bool)"),
    ((10, np.bool_(False)), "np.False_ (bool)"), ((float("nan"), 10), "nan (float)"),
    (("10", 10), "'10' (str)"),
])
def test_grid_shape_must_be_two_integers(shape, shown):
    with pytest.raises(orc.InvalidInput, match=re.escape(
            f"Grid.shape = {shape!r}: need two integers (nx, ny) >= 4; got {shown}")):
        orc.Grid(x=(0, 1), y=(0, 1), shape=shape)


@pytest.mark.parametrize("shape", [(-5, 10), (10, 10, 10), (10,), 10])
def test_grid_shape_of_negative_or_other_counts(shape):
    with pytest.raises(orc.InvalidInput, match=r"^Grid\.shape = .*: need (two integers|at least 4)"):
        orc.Grid(x=(0, 1), y=(0, 1), shape=shape)


def test_numpy_integers_are_integers():
    assert orc.Grid(x=(0, 1), y=(0, 1), shape=(np.int64(8), np.int32(6))).shape == (8, 6)


def test_a_long_shape_is_shortened_in_the_message():
    with pytest.raises(orc.InvalidInput) as info:
        orc.Grid(x=(0, 1), y=(0, 1), shape=tuple(range(1000)))
    echoed = str(info.value).split("Grid.shape = ")[1].split(": ")[0]
    assert len(echoed) <= 60 and echoed.endswith("...")


# ---- finding 4: Grid(shape=(20000, 20000)) raises nothing; the solve ran out of time and memory --

def test_a_grid_past_max_cells_is_refused_with_the_estimate():
    with pytest.raises(orc.InvalidInput) as info:
        orc.Grid(x=(0, 1), y=(0, 1), shape=(20000, 20000))
    msg = str(info.value)
    assert msg.startswith("Grid.shape = (20000, 20000): 400,000,000 cells, more than "
                          "max_cells = 25,000,000;")
    assert "one float64 field takes 2.98 GiB" in msg
    assert "a solve about 64.1 GiB" in msg
    assert "pass max_cells=400000000" in msg


def test_polygons_on_a_grid_past_max_cells_are_not_rasterised_first():
    with pytest.raises(orc.InvalidInput, match=r"^Grid\.shape = \(20000, 20000\): 400,000,000 cells"):
        orc.Grid(x=(0, 1), y=(0, 1), shape=(20000, 20000), land=Point(0.5, 0.5).buffer(0.1))


def test_max_cells_can_be_raised_and_is_kept_by_with_land():
    with pytest.raises(orc.InvalidInput, match=r"^Grid\.shape = \(101, 100\): 10,100 cells, more "
                                               r"than max_cells = 10,000"):
        orc.Grid(x=(0, 1), y=(0, 1), shape=(101, 100), max_cells=10_000)
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(101, 100), max_cells=10_100)
    land = grid.with_land(np.zeros((100, 101), dtype=bool))
    assert land.max_cells == 10_100 and land.shape == (101, 100)
    assert orc.Grid(x=(0, 1), y=(0, 1), shape=(10, 10)).max_cells == 25_000_000


@pytest.mark.parametrize("max_cells", [0, -1, 2.5, True, "many", float("inf")])
def test_bad_max_cells(max_cells):
    with pytest.raises(orc.InvalidInput, match=re.escape(
            f"Grid.max_cells = {max_cells!r}: need an integer >= 16")):
        orc.Grid(x=(0, 1), y=(0, 1), shape=(10, 10), max_cells=max_cells)


# ---- finding 6: speed=1e308 gives a shapely GEOSException ------------------------------------

@pytest.mark.parametrize("speed", [1e308, 1e7, 2e6])
def test_an_absurd_speed_is_refused(speed):
    with pytest.raises(orc.InvalidInput, match=rf"^speed = {re.escape(repr(speed))}: more than 1e\+06, "):
        plan(speed=speed)
    with pytest.raises(orc.InvalidInput, match=rf"^speed = {re.escape(repr(speed))}: more than 1e\+06, "):
        orc.plan_many(STILL, GRID, start=START, goals=[GOAL], speed=speed)


def test_the_largest_speed_accepted_plans():
    route = plan(speed=1e6)
    assert route.arrival_time == pytest.approx(np.hypot(0.3, 0.3) / 1e6, rel=1e-2)


@pytest.mark.parametrize("t0", [1e13, -2e12])
def test_a_release_time_past_1e12_is_refused(t0):
    with pytest.raises(orc.InvalidInput, match=rf"^t0 = {re.escape(repr(t0))}: more than 1e\+12 "):
        plan(t0=t0)


@pytest.mark.parametrize("t_max", [float("inf"), 5e12])
def test_t_max_must_be_finite_and_at_most_1e12(t_max):
    with pytest.raises(orc.InvalidInput, match=rf"^t_max = {re.escape(repr(t_max))}: "):
        plan(t_max=t_max)


def test_a_time_step_lost_in_the_round_off_of_t0_is_refused():
    """Before: ZeroDivisionError (speed 1e3) or "t_max must be later than t0" (1e6) at t0 = 1e12,
    whose round-off unit (1.2e-4) is near a cell's crossing time."""
    for speed in (1e3, 1e6):
        with pytest.raises(orc.InvalidInput, match=rf"^speed = {speed!r} with t0 = 1e\+12: a cell "
                                                   r"is crossed in .*round-off"):
            plan(speed=speed, t0=1e12)


@pytest.mark.parametrize(("kw", "pattern"), [
    ({"start": (float("inf"), 0.2)}, r"^start = \(inf, 0\.2\): coordinates must be finite"),
    ({"goal": (0.5, -float("inf"))}, r"^goal = \(0\.5, -inf\): coordinates must be finite"),
])
def test_start_and_goal_must_be_finite(kw, pattern):
    with pytest.raises(orc.InvalidInput, match=pattern):
        plan(**kw)


# ---- finding 7: a start equal to the goal returned a 1.47-unit loop --------------------------

@pytest.mark.parametrize("flow", [orc.flows.Uniform(u=2.0), STILL], ids=["current-past-speed", "still"])
def test_start_equal_to_goal_is_a_route_of_zero_length(flow):
    route = plan(flow=flow, start=(0.5, 0.5), goal=(0.5, 0.5), t0=3.0, simulate=True)
    assert route.length == 0.0 and route.duration == 0.0
    assert route.arrival_time == 3.0 and route.t.tolist() == [3.0]
    assert route.xy.tolist() == [[0.5, 0.5]]
    assert route.miss_distance == 0.0
    frame = route.to_dataframe()
    assert frame.shape == (1, 5) and frame["t"].tolist() == [3.0]
    assert route.summary()["length"] == 0.0
    assert route.position_at(3.0).tolist() == [0.5, 0.5]


def test_a_goal_within_1e_9_of_the_domain_of_the_start_is_the_start():
    route = plan(flow=orc.flows.Uniform(u=2.0), start=(0.5, 0.5), goal=(0.5 + 5e-10, 0.5))
    assert route.length == 0.0 and route.arrival_time == 0.0 and route.goal == (0.5 + 5e-10, 0.5)
    assert plan(start=(0.5, 0.5), goal=(0.5 + 2e-9, 0.5)).length > 0.0


def test_plan_many_shares_its_solve_with_a_zero_route():
    zero, other = orc.plan_many(STILL, GRID, start=START, goals=[START, GOAL], speed=1.0, simulate=False)
    assert zero.length == 0.0 and zero.arrival_time == 0.0
    assert zero.info["reach"] is other.info["reach"]
    assert other.arrival_time == pytest.approx(np.hypot(0.3, 0.3), rel=1e-2)


def test_a_zero_route_is_still_checked_against_the_inputs():
    ship = orc.obstacles.circle((0.5, 0.5), 0.1, name="ship")
    with pytest.raises(orc.InvalidInput, match=r"^start = \(0\.5, 0\.5\) lies inside obstacle 'ship'"):
        plan(start=(0.5, 0.5), goal=(0.5, 0.5), obstacles=[ship])
    with pytest.raises(orc.InvalidInput, match=r"^speed = -1: "):
        plan(start=(0.5, 0.5), goal=(0.5, 0.5), speed=-1)
    with pytest.raises(orc.InvalidInput, match=r"^t_max = 1\.0: must be later than t0 = 2\.0"):
        plan(start=(0.5, 0.5), goal=(0.5, 0.5), t0=2.0, t_max=1.0)
    far = orc.obstacles.circle((0.9, 0.9), 0.05, name="buoy")
    route = plan(start=(0.5, 0.5), goal=(0.5, 0.5), obstacles=[far])
    assert route.clearances[0].distance == pytest.approx(np.hypot(0.4, 0.4) - 0.05)


def test_a_goal_left_unreached_beside_a_zero_route_keeps_its_number():
    with pytest.raises(orc.UnreachableGoal, match=r"^goals\[1\] = \(0\.5, 0\.5\): .*by t_max = 0\.1") as info:
        orc.plan_many(STILL, GRID, start=START, goals=[START, GOAL], speed=1.0, t_max=0.1)
    assert info.value.goals == (1,)
    zero, unreached = orc.plan_many(STILL, GRID, start=START, goals=[START, GOAL], speed=1.0, t_max=0.1,
                                    unreachable="skip", simulate=False)
    assert zero.length == 0.0 and unreached is None


def test_plan_many_needs_goals_and_one_name_a_goal():
    with pytest.raises(orc.InvalidInput, match=r"^goals = \[\]: need at least one goal"):
        orc.plan_many(STILL, GRID, start=START, goals=[], speed=1.0)
    with pytest.raises(orc.InvalidInput, match=r"^names = \['a'\]: 1 names for 2 goals"):
        orc.plan_many(STILL, GRID, start=START, goals=[GOAL, (0.6, 0.6)], speed=1.0, names=["a"])


# ---- a release after the currents end names the release, not a t_max never given ------------

def test_a_release_after_the_data_names_the_release():
    import xarray as xr

    x = y = np.linspace(0.0, 1.0, 11)
    still = np.zeros((2, 11, 11))
    ds = xr.Dataset({"u": (("time", "y", "x"), still), "v": (("time", "y", "x"), still)},
                    coords={"time": [0.0, 1.0], "y": y, "x": x})
    with pytest.raises(orc.errors.FlowError, match=re.escape(
            "t0 = 5: the release is at or after the end of the flow's data (t = 1)")) as info:
        plan(flow=orc.flows.GriddedFlow(ds), t0=5.0)
    assert "t_max" not in str(info.value)


def test_a_route_of_zero_length_simulates_to_itself():
    route = plan(goal=START)
    t, xy = orc.simulate(route, STILL)
    assert t.tolist() == [0.0] and xy.tolist() == [list(START)]


def test_reach_checks_the_speed_as_plan_does():
    with pytest.raises(orc.errors.InvalidInput, match=r"speed = 1e\+308: more than 1e\+06"):
        orc.reach(STILL, GRID, start=START, goals=[GOAL], speed=1e308)

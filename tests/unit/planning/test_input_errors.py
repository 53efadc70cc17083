"""Bad inputs raise PlanningError subclasses whose message names the field and the value."""

import re

import numpy as np
import pytest

import oceanreach as orc

GRID = orc.Grid(x=(0, 1), y=(0, 1), shape=(50, 50))  # h = 0.02
LAND_GRID = GRID.with_land(lambda X, Y: X > 0.8)
STILL = orc.flows.Uniform()
START, GOAL = (0.2, 0.2), (0.5, 0.5)


def plan(**kw):
    args = {"flow": STILL, "grid": GRID, "start": START, "goal": GOAL, "speed": 1.0}
    args.update(kw)
    flow, grid = args.pop("flow"), args.pop("grid")
    return orc.plan(flow, grid, **args)


@pytest.mark.parametrize(("speed", "shown"), [(0, "0"), (-1, "-1"), (float("nan"), "nan"),
                                              (float("inf"), "inf"), ("fast", "'fast'")])
def test_bad_speed(speed, shown):
    with pytest.raises(orc.InvalidInput, match=rf"^speed = {re.escape(shown)}: "):
        plan(speed=speed)


@pytest.mark.parametrize(("kw", "pattern"), [
    ({"start": (1.2, 0.2)}, r"^start = \(1\.2, 0\.2\) lies outside the grid: x must be in \[0, 1\]"),
    ({"start": (0.9, 0.2), "grid": LAND_GRID}, r"^start = \(0\.9, 0\.2\) lies on land"),
    ({"goal": (0.9, 0.5), "grid": LAND_GRID}, r"^goal = \(0\.9, 0\.5\) lies on land"),
    ({"goal": (0.5, -0.5)}, r"^goal = \(0\.5, -0\.5\) lies outside the grid: .* y in \[0, 1\]"),
    ({"start": (float("nan"), 0.2)}, r"^start = \(nan, 0\.2\): coordinates must be finite"),
    ({"goal": (0.5,)}, r"^goal = \(0\.5,\): need a pair of numbers"),
])
def test_bad_points(kw, pattern):
    with pytest.raises(orc.InvalidInput, match=pattern):
        plan(**kw)


def test_bad_goal_of_plan_many_is_named_by_index():
    with pytest.raises(orc.InvalidInput, match=r"^goals\[1\] = \(0\.95, 0\.5\) lies on land"):
        orc.plan_many(STILL, LAND_GRID, start=START, goals=[GOAL, (0.95, 0.5)], speed=1.0)


@pytest.mark.parametrize("t_max", [1.5, 2.0, float("nan")])
def test_t_max_not_after_t0(t_max):
    with pytest.raises(orc.InvalidInput, match=rf"^t_max = {t_max!r}: must be later than t0 = 2\.0"):
        plan(t0=2.0, t_max=t_max)


def test_nan_current_in_the_water_names_the_location():
    """u = NaN for x > 0.71. The faces are sampled row by row (y first): the first bad face is
    the west face x = 0.72 (the first face x = i h > 0.71) of the bottom row, y = h/2 = 0.01; the
    first sample is taken at the start of the solve, t0 + τ = 3 h / F = 0.06."""
    def fn(x, y, t):
        return np.where(x > 0.71, np.nan, 0.1) + 0.0 * y, 0.0 * x + 0.0 * y

    with pytest.raises(orc.FlowError) as info:
        plan(flow=orc.flows.FunctionFlow(fn))
    msg = str(info.value)
    assert isinstance(info.value, orc.PlanningError)
    assert msg.startswith("flow component u is nan at (x, y) = (0.72, 0.01), t = 0.06")


def test_nan_current_on_land_is_accepted():
    """Faces touching land carry no flow, so NaN there (x > 0.79: land begins at the cell
    centred at 0.81, its west face is x = 0.80) must not matter."""
    def fn(x, y, t):
        return np.where(x > 0.79, np.nan, 0.1) + 0.0 * y, 0.0 * x + 0.0 * y

    r = plan(flow=orc.flows.FunctionFlow(fn, steady=True, max_speed=0.1), grid=LAND_GRID,
             simulate=False)
    assert np.isfinite(r.arrival_time)


def test_land_mask_of_wrong_shape():
    with pytest.raises(orc.InvalidInput, match=re.escape(
            "Grid.land has shape (50, 40); it must be (ny, nx) = (40, 50)")):
        orc.Grid(x=(0, 1), y=(0, 1), shape=(50, 40), land=np.zeros((50, 40), dtype=bool))


@pytest.mark.parametrize("shape", [(2, 2), (3, 50), (50, 3)])
def test_grid_too_small(shape):
    with pytest.raises(orc.InvalidInput, match=re.escape(f"Grid.shape = {shape!r}: need at least 4")):
        orc.Grid(x=(0, 1), y=(0, 1), shape=shape)


@pytest.mark.parametrize(("kw", "pattern"), [
    ({"x": (1, 0)}, r"^Grid\.x = \(1, 0\): need finite"),
    ({"y": (0, float("inf"))}, r"^Grid\.y = \(0, inf\): need finite"),
])
def test_grid_bad_extent(kw, pattern):
    args = {"x": (0, 1), "y": (0, 1), "shape": (10, 10)}
    args.update(kw)
    with pytest.raises(orc.InvalidInput, match=pattern):
        orc.Grid(**args)


def test_unknown_preset():
    with pytest.raises(orc.InvalidInput,
                       match=re.escape("preset = 'nope': choose one of ['accurate', 'default', 'fast']")):
        plan(settings="nope")


def test_all_errors_are_planning_errors():
    assert issubclass(orc.InvalidInput, orc.PlanningError)
    assert issubclass(orc.FlowError, orc.PlanningError)
    assert issubclass(orc.UnreachableGoal, orc.PlanningError)


@pytest.mark.parametrize(("t0", "pattern"), [(float("nan"), r"^t0 = nan: the release time must be finite"),
                                             ("noon", r"^t0 = 'noon': need a number")])
def test_bad_release_time(t0, pattern):
    with pytest.raises(orc.InvalidInput, match=pattern):
        plan(t0=t0)


def test_bad_t_max_type():
    with pytest.raises(orc.InvalidInput, match=r"^t_max = 'later': need a number"):
        plan(t_max="later")


def test_reach_without_goals_needs_t_max():
    with pytest.raises(orc.InvalidInput, match=r"^reach\(\) without goals needs t_max"):
        orc.reach(STILL, GRID, start=START, speed=1.0)


def test_a_flow_or_grid_of_another_kind_is_named():
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(20, 20))

    def fn(x, y, t):
        return 0.0 * x, 0.0 * y

    with pytest.raises(orc.InvalidInput, match=r"^flow = <function .*: need an oceanreach flow .*"
                                                r"pass oceanreach\.flows\.FunctionFlow\(fn\)\)$"):
        orc.plan(fn, grid, start=(0.2, 0.2), goal=(0.8, 0.8), speed=1.0)
    with pytest.raises(orc.InvalidInput, match=r"^flow = 0\.3: need an oceanreach flow .*\)$"):
        orc.plan(0.3, grid, start=(0.2, 0.2), goal=(0.8, 0.8), speed=1.0)
    with pytest.raises(orc.InvalidInput, match=r"^grid = \(0, 1\): need an oceanreach\.Grid"):
        orc.plan(orc.flows.Uniform(u=0.1, v=0.0), (0, 1), start=(0.2, 0.2), goal=(0.8, 0.8), speed=1.0)


def test_a_formation_with_a_flow_of_another_kind_is_named():
    from oceanreach.formation import plan_formation

    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(20, 20))
    with pytest.raises(orc.InvalidInput, match=r"^flow = 'gyre': need an oceanreach flow"):
        plan_formation("gyre", grid, leader_start=(0.2, 0.2), leader_goal=(0.8, 0.8),
                       followers=[(0.25, 0.2)], speed=1.0)


def test_settings_and_obstacles_of_another_kind_are_named():
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(20, 20))
    flow = orc.flows.Uniform(u=0.1, v=0.0)
    kw = dict(start=(0.2, 0.2), goal=(0.8, 0.8), speed=1.0)
    with pytest.raises(orc.InvalidInput, match=re.escape(
            "settings = {'cfl': 0.5}: need an oceanreach.Settings (e.g. Settings(cfl=0.5), "
            "Settings.preset('fast').replace(...)) or a preset name, one of "
            "['accurate', 'default', 'fast']")):
        orc.plan(flow, grid, settings={"cfl": 0.5}, **kw)
    with pytest.raises(orc.InvalidInput, match=r"^obstacles = 3: need a list of Obstacle$"):
        orc.plan(flow, grid, obstacles=3, **kw)

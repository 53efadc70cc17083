"""oceanreach.viz: every plot returns its Axes, composes into a given Axes, and draws what it
should (counted as artists, no pixel comparisons); save_figure writes atomically."""

import matplotlib

matplotlib.use("Agg")

import os
import subprocess
import sys

import matplotlib.pyplot as plt
import numpy as np
import pytest
from matplotlib.axes import Axes
from matplotlib.contour import ContourSet
from matplotlib.quiver import Quiver

import oceanreach as orc
from oceanreach import viz

PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"
ROUTE_GID = "oceanreach-route"
FRONT_GID = "oceanreach-fronts"


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def gyre():
    """Two routes from one forward solve in the double gyre, on a small 61×31 grid."""
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(61, 31))
    flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)
    routes = orc.plan_many(flow, grid, start=(0.3, 0.3), goals=[(1.7, 0.7), (1.5, 0.2)],
                           speed=0.2, simulate=False)
    return routes[0].info["reach"], routes


@pytest.fixture(scope="module")
def island():
    """A steady uniform current past a square island."""
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(61, 31)).with_land(
        lambda x, y: (np.abs(x - 1.0) < 0.2) & (np.abs(y - 0.5) < 0.2)
    )
    flow = orc.flows.Uniform(u=0.05, v=0.0)
    route = orc.plan(flow, grid, start=(0.3, 0.5), goal=(1.7, 0.5), speed=0.2, simulate=False)
    return route.info["reach"], route


def route_lines(ax):
    return [line for line in ax.get_lines() if line.get_gid() == ROUTE_GID]


def colorbar_labels(ax):
    """Labels of the colour bars drawn beside ``ax`` (as inset axes)."""
    return [a.get_ylabel() for a in ax.child_axes]


def front_sets(ax):
    return [c for c in ax.collections if isinstance(c, ContourSet) and c.get_gid() == FRONT_GID]


# ---------------------------------------------------------------------------- return values
@pytest.mark.parametrize("name", ["flow", "land", "fronts", "route", "arrival", "plan"])
def test_every_plot_returns_axes(gyre, island, name):
    result, routes = gyre
    calls = {
        "flow": lambda: viz.plot_flow(result.flow, result.grid, 0.0),
        "land": lambda: viz.plot_land(island[0].grid),
        "fronts": lambda: viz.plot_fronts(result, [1.0, 2.0]),
        "route": lambda: viz.plot_route(routes[0]),
        "arrival": lambda: viz.plot_arrival_time(result),
        "plan": lambda: viz.plot_plan(result, routes),
    }
    ax = calls[name]()
    assert isinstance(ax, Axes)


@pytest.mark.parametrize("name", ["flow", "land", "fronts", "route", "arrival", "plan"])
def test_given_axes_are_drawn_into(gyre, island, name):
    result, routes = gyre
    fig, ax = plt.subplots()
    figures = plt.get_fignums()
    calls = {
        "flow": lambda: viz.plot_flow(result.flow, result.grid, 0.0, ax=ax),
        "land": lambda: viz.plot_land(island[0].grid, ax=ax),
        "fronts": lambda: viz.plot_fronts(result, [1.0, 2.0], ax=ax),
        "route": lambda: viz.plot_route(routes[0], ax=ax),
        "arrival": lambda: viz.plot_arrival_time(result, ax=ax),
        "plan": lambda: viz.plot_plan(result, routes, ax=ax),
    }
    assert calls[name]() is ax
    assert plt.get_fignums() == figures  # no new figure
    assert ax.has_data() or ax.collections
    assert all(a is ax or a.get_figure() is fig for a in fig.axes)


def test_plots_compose_on_one_axes(gyre):
    result, routes = gyre
    ax = viz.plot_flow(result.flow, result.grid, result.t0)
    viz.plot_fronts(result, [1.0, 2.0, 3.0], ax=ax)
    for route in routes:
        viz.plot_route(route, ax=ax)
    assert len(route_lines(ax)) == len(routes)
    assert len(front_sets(ax)) == 1
    assert ax.get_aspect() == 1.0


# ---------------------------------------------------------------------------- composite
def test_plot_plan_draws_one_line_per_route_and_the_fronts(gyre):
    result, routes = gyre
    times = [1.0, 2.0, 3.0, 4.0]
    ax = viz.plot_plan(result, routes, times=times)
    lines = route_lines(ax)
    assert len(lines) == len(routes)
    for line, route in zip(lines, routes, strict=True):
        np.testing.assert_allclose(np.column_stack(line.get_data()), route.xy)
    assert len({line.get_color() for line in lines}) == len(routes)  # one colour per vehicle
    (fronts,) = front_sets(ax)
    np.testing.assert_allclose(fronts.levels, times)
    assert len(fronts.get_paths()) == len(times)
    assert all(len(path.vertices) > 0 for path in fronts.get_paths())
    # start (circle) and goal (star) markers for each route
    assert sum(line.get_marker() == "*" for line in ax.get_lines()) == len(routes)
    assert sum(line.get_marker() == "o" for line in ax.get_lines()) >= len(routes)
    # legend names every route
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    for route in routes:
        assert any(route.name in label for label in labels)
    assert ax.get_xlabel() == "x" and ax.get_ylabel() == "y"
    assert ax.get_aspect() == 1.0


def test_plot_plan_defaults(gyre):
    result, routes = gyre
    ax = viz.plot_plan(result, routes)
    (fronts,) = front_sets(ax)
    levels = np.asarray(fronts.levels)
    last = max(r.arrival_time for r in routes)
    assert 3 <= levels.size <= 9
    assert levels[0] > result.t0 and levels[-1] <= last
    np.testing.assert_allclose(np.diff(levels), levels[1] - levels[0])
    title = ax.get_title()
    assert "F = 0.2" in title and "t0 = 0" in title and "fronts every" in title
    # the colour bar of the current is labelled
    assert colorbar_labels(ax) == ["current speed (flow units)"]


def test_plot_plan_takes_one_route_and_a_title(island):
    result, route = island
    ax = viz.plot_plan(result, route, times=[2.0, 4.0], title="Past the island",
                       flow_time="middle")
    assert ax.get_title() == "Past the island"
    assert len(route_lines(ax)) == 1
    assert front_sets(ax)[0].levels.tolist() == [2.0, 4.0]


# ---------------------------------------------------------------------------- single plots
def test_plot_flow_colour_bar_uses_the_flow_units(gyre):
    result, _ = gyre

    class WithUnits(orc.flows.Uniform):
        units = "m/s"

    for flow, label in [(result.flow, "current speed (flow units)"),
                        (WithUnits(u=0.1, v=0.05), "current speed (m/s)")]:
        ax = viz.plot_flow(flow, result.grid, 0.0)
        assert colorbar_labels(ax) == [label]
    ax = viz.plot_flow(result.flow, result.grid, 0.0, colorbar=False)
    assert colorbar_labels(ax) == []


def test_plot_flow_arrows_and_nan_currents(island):
    result, _ = island
    grid = result.grid

    def partly_nan(x, y, t):
        u = np.where(x > 1.8, np.nan, 0.1 + 0 * y)
        return u, 0.02 * np.sin(np.pi * x) + 0 * y

    flow = orc.flows.FunctionFlow(partly_nan, steady=True)
    ax = viz.plot_flow(flow, grid, 0.0)  # streamlines with NaN (and land) replaced by 0
    assert ax.collections
    ax = viz.plot_flow(flow, grid, 0.0, streamlines=False)
    assert any(isinstance(c, Quiver) for c in ax.collections)


def test_plot_land_only_draws_land(island, gyre):
    ax = viz.plot_land(island[0].grid)
    assert len(ax.collections) == 1
    ax = viz.plot_land(gyre[0].grid)  # no land
    assert len(ax.collections) == 0


def test_plot_fronts_labels_and_colour(gyre):
    result, _ = gyre
    ax = viz.plot_fronts(result, [1.0, 2.0], color="white", linewidth=0.5)
    (fronts,) = front_sets(ax)
    np.testing.assert_allclose(fronts.get_linewidths(), 0.5)
    assert all(tuple(c) == (1.0, 1.0, 1.0, 1.0) for c in fronts.get_edgecolors())
    texts = [t.get_text() for t in ax.texts]
    assert texts and all(t.startswith("t=") for t in texts)
    with pytest.raises(ValueError, match="after the end"):
        viz.plot_fronts(result, [result.t_end + 1.0])


def test_plot_route_colours_markers_and_headings(gyre):
    _, routes = gyre
    ax = viz.plot_route(routes[0], heading_every=20)
    viz.plot_route(routes[1], ax=ax, label="second", markers=False)
    first, second = route_lines(ax)
    assert first.get_color() != second.get_color()
    assert second.get_label() == "second"
    assert routes[0].name in first.get_label()
    assert [line.get_marker() for line in ax.get_lines()].count("*") == 1
    (arrows,) = [c for c in ax.collections if isinstance(c, Quiver)]
    assert arrows.N == len(range(0, len(routes[0].t), 20))
    ax = viz.plot_route(routes[0], color="k")
    assert matplotlib.colors.same_color(route_lines(ax)[0].get_color(), "k")


def test_plot_arrival_time_colour_bar(gyre):
    result, _ = gyre
    ax = viz.plot_arrival_time(result)
    assert any(isinstance(c, ContourSet) and c.filled for c in ax.collections)
    assert colorbar_labels(ax) == ["arrival time"]


# ---------------------------------------------------------------------------- saving
def test_save_figure_writes_a_png_atomically(gyre, tmp_path):
    result, routes = gyre
    ax = viz.plot_plan(result, routes)
    path = tmp_path / "new" / "folder" / "plan.png"
    assert viz.save_figure(ax.figure, path, dpi=60) == path
    assert path.read_bytes()[:8] == PNG_SIGNATURE
    assert os.listdir(path.parent) == ["plan.png"]  # no temporary file left
    # overwriting, and an Axes stands for its figure
    viz.save_figure(ax, str(path), dpi=50)
    assert path.read_bytes()[:8] == PNG_SIGNATURE
    assert os.listdir(path.parent) == ["plan.png"]


def test_save_figure_failure_leaves_the_old_file(tmp_path):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    path = tmp_path / "fig.png"
    path.write_bytes(b"old")

    def broken(fh, **kwargs):
        fh.write(b"\x89PNG half")
        raise RuntimeError("disk on fire")

    fig.savefig = broken
    with pytest.raises(RuntimeError, match="disk on fire"):
        viz.save_figure(fig, path)
    assert path.read_bytes() == b"old"
    assert os.listdir(tmp_path) == ["fig.png"]


# ---------------------------------------------------------------------------- isolation
def test_core_package_does_not_import_viz_or_matplotlib():
    code = ("import sys, oceanreach; "
            "bad = [m for m in ('oceanreach.viz', 'matplotlib') if m in sys.modules]; "
            "print(bad); sys.exit(1 if bad else 0)")
    env = dict(os.environ)
    src = os.path.dirname(os.path.dirname(orc.__file__))
    env["PYTHONPATH"] = src + os.pathsep + env.get("PYTHONPATH", "")
    done = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True)
    assert done.returncode == 0, done.stdout + done.stderr

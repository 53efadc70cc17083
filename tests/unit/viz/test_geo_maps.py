"""oceanreach.viz on geographic scenarios: coastline polygons, a lon/lat graticule labelled for a
known region, a scale bar of the right ground length, dates and cm/s; and every public plot
function draws into a given axes and returns it (no pixel comparisons)."""

import matplotlib

matplotlib.use("Agg")

from types import SimpleNamespace

import matplotlib.pyplot as plt
import numpy as np
import pyproj
import pytest
import shapely
from matplotlib.axes import Axes
from matplotlib.patches import PathPatch
from matplotlib.path import Path

import oceanreach as orc
from oceanreach import viz
from oceanreach.geo import Coastline, GeoRegion
from oceanreach.obstacles import Circle, Obstacle
from oceanreach.obstacles.motions import ConstantVelocity
from oceanreach.scenarios.build import Geo
from oceanreach.viz import labels as L
from oceanreach.viz.geo import GRATICULE_GID, SCALE_BAR_GID, graticule_step, lat_label, lon_label
from oceanreach.viz.plots import speed_range

WGS84 = pyproj.Geod(ellps="WGS84")


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    plt.close("all")


@pytest.fixture(scope="module")
def geo():
    """The Bohol Sea box (123–126°E, 8.5–10.5°N) at 10 km, with an island holding a lake."""
    region = GeoRegion(lon=(123.0, 126.0), lat=(8.5, 10.5), resolution=10e3)
    island = shapely.Polygon([(124.0, 9.6), (124.6, 9.6), (124.6, 10.1), (124.0, 10.1)],
                             holes=[[(124.2, 9.75), (124.3, 9.75), (124.3, 9.85), (124.2, 9.85)]])
    west, south, east, north = region.domain_bounds
    coast = Coastline(land=shapely.MultiPolygon([island]), region=region, resolution="h",
                      bounds=(west - 0.25, south - 0.25, east + 0.25, north + 0.25))
    return Geo(region=region, projection=region.projection, coastline=coast,
               start_date=np.datetime64("2026-02-05T00:00", "ms"))


def _arrival(r_x, r_y, current, speed):
    """First arrival time in a uniform ``current`` from the origin: the front at time T is the
    circle of radius F T about U T, so T solves |r - U T| = F T (F > |U|), the positive root of
    (F² - |U|²) T² + 2 (r·U) T - |r|² = 0."""
    ru = r_x * current[0] + r_y * current[1]
    a = speed**2 - current @ current
    return (-ru + np.sqrt(ru**2 + a * (r_x**2 + r_y**2))) / a


@pytest.fixture(scope="module")
def plan(geo):
    """Two routes at 25 cm/s across a uniform 5 cm/s eastward current, past the island, and the
    forward solve they share, built from the exact solution rather than by the planner: the
    arrival time of :func:`_arrival` (NaN on land) and straight routes, the time-optimal ones in
    a uniform current."""
    from oceanreach.levelset.result import ReachResult
    from oceanreach.planning.route import Route

    grid = geo.region.grid(land=geo.coastline)
    current, speed = np.array([0.05, 0.0]), 0.25
    start = np.array(geo.projection.forward(123.4, 9.2), dtype=float)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    T = np.where(grid.land, np.nan, _arrival(X - start[0], Y - start[1], current, speed))
    routes = []
    for name, p in (("glider", (125.5, 9.3)), ("glider-2", (123.8, 10.3))):
        goal = np.array(geo.projection.forward(*p), dtype=float)
        arrival = float(_arrival(*(goal - start), current, speed))
        ground = (goal - start) / arrival
        water = ground - current  # the heading: velocity through the water, |water| = F
        t = np.linspace(0.0, arrival, 40)
        heading = np.full(t.size, np.arctan2(water[1], water[0]))
        routes.append(Route(t=t, xy=start + np.outer(t, ground), heading=heading, speed=speed,
                            start=tuple(start), goal=tuple(goal), t0=0.0, arrival_time=arrival, name=name))
    result = ReachResult(grid=grid, flow=orc.flows.Uniform(u=0.05, v=0.0), start=tuple(start), speed=speed,
                         t0=0.0, t_end=1.05 * max(r.arrival_time for r in routes), arrival=T,
                         goals=[r.goal for r in routes], goal_times=[r.arrival_time for r in routes],
                         disc=None, settings=None)
    return result, routes


# ---------------------------------------------------------------------------- graticule
def test_lon_lat_labels():
    labels = [lon_label(v) for v in (124.0, -75.0, 0.0, 180.0, -180.0)]
    assert labels == ["124°E", "75°W", "0°", "180°", "180°"]
    assert lon_label(123.5, 0.5) == "123°30'E"
    assert lon_label(236.0) == "124°W"  # wrapped into [-180, 180)
    assert [lat_label(v) for v in (9.0, -33.0, 0.0)] == ["9°N", "33°S", "0°"]
    assert lat_label(-33.25, 0.25) == "33°15'S"
    assert lat_label(10.0, 0.5) == "10°N"  # whole degrees drop the minutes


@pytest.mark.parametrize(("span", "step"), [(0.8, 0.25), (3.1, 0.5), (6.0, 1.0), (13.5, 2.0), (30.0, 5.0)])
def test_graticule_step_follows_the_extent(span, step):
    assert graticule_step(span) == step


def test_graticule_of_a_known_region(geo):
    proj, region = geo.projection, geo.region
    ax = viz.graticule(None, proj, region)
    assert isinstance(ax, Axes)
    x0, x1, y0, y1 = region.extent
    assert ax.get_xlim() == (x0, x1) and ax.get_ylim() == (y0, y1)
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert labels == ["123°E", "123°30'E", "124°E", "124°30'E", "125°E", "125°30'E", "126°E"]
    assert [t.get_text() for t in ax.get_yticklabels()] == ["8°30'N", "9°N", "9°30'N", "10°N", "10°30'N"]
    # each tick sits where its meridian / parallel crosses the bottom / left edge
    lon, _ = proj.inverse(ax.get_xticks(), np.full(len(labels), y0))
    np.testing.assert_allclose(lon, np.arange(123.0, 126.01, 0.5), atol=1e-6)
    _, lat = proj.inverse(np.full(5, x0), ax.get_yticks())
    np.testing.assert_allclose(lat, np.arange(8.5, 10.51, 0.5), atol=1e-6)
    lines = [line for line in ax.get_lines() if line.get_gid() == GRATICULE_GID]
    assert len(lines) == 7 + 5
    # a meridian's line is that meridian: every vertex inverse-projects to its longitude
    lon, _ = proj.inverse(*lines[0].get_data())
    np.testing.assert_allclose(lon, 123.0, atol=1e-9)
    assert ax.get_xlabel() == "" and ax.get_ylabel() == ""


def test_set_view_redraws_the_graticule_for_a_zoom(geo):
    ax = viz.decorate_map(None, geo)
    x, y = geo.projection.forward(124.5, 9.5)
    viz.set_view(ax, geo, (x - 30e3, x + 30e3, y - 20e3, y + 20e3))  # about 0.55° across
    labels = [t.get_text() for t in ax.get_xticklabels()]
    assert "124°30'E" in labels and "124°15'E" in labels  # 0.25° lines now
    assert sum(a.get_gid() == SCALE_BAR_GID for a in ax.artists) == 1


# ---------------------------------------------------------------------------- scale bar
def test_scale_bar_measures_ground_distance(geo):
    proj = geo.projection
    ax = viz.graticule(None, proj, geo.region)
    assert viz.scale_bar(ax, proj, length_km=100) is ax
    (bar,) = [a for a in ax.artists if a.get_gid() == SCALE_BAR_GID]
    assert bar.length_km == 100
    assert bar.size_bar.get_children()[0].get_width() == pytest.approx(bar.length_m)
    # the bar's map length, laid out east-west across the centre, is 100 km on the ellipsoid
    (x0, x1), (y0, y1) = ax.get_xlim(), ax.get_ylim()
    xc, yc = 0.5 * (x0 + x1), 0.5 * (y0 + y1)
    lon, lat = proj.inverse([xc - bar.length_m / 2, xc + bar.length_m / 2], [yc, yc])
    _, _, metres = WGS84.inv(lon[0], lat[0], lon[1], lat[1])
    # the scale factor k = 1 + x² / 2R² of the projection grows along the bar, which is drawn at
    # the centre's k: over a bar of length L about the centre its mean exceeds that by L² / 24R²
    # (1.03e-5 for 100 km), the bar's only departure from the ground length
    assert metres == pytest.approx(100e3, rel=1.5e-5)
    assert metres < 100e3 * (1 + 1e-7)  # and never a longer bar than the ground length


def test_scale_bar_default_length_is_round(geo):
    ax = viz.graticule(None, geo.projection, geo.region)  # about 330 km across
    viz.scale_bar(ax, geo.projection)
    (bar,) = [a for a in ax.artists if a.get_gid() == SCALE_BAR_GID]
    assert bar.length_km == 50


# ---------------------------------------------------------------------------- land
def test_coastline_polygons_replace_the_grid_mask(geo, plan):
    result, _ = plan
    ax = viz.plot_coastline(geo.coastline, geo.projection)
    (patch,) = [p for p in ax.patches if isinstance(p, PathPatch)]
    codes = patch.get_path().codes
    assert np.sum(codes == Path.MOVETO) == 2  # the island and its lake
    # a map draws the polygons, not the cells of the mask
    ax = viz.plot_land(result.grid, geo=geo)
    assert len(ax.collections) == 0 and len(ax.patches) == 1
    assert sum(a.get_gid() == SCALE_BAR_GID for a in ax.artists) == 1
    viz.plot_land(result.grid, ax=ax, geo=geo)  # decorating twice adds nothing
    assert len(ax.patches) == 1 and sum(a.get_gid() == SCALE_BAR_GID for a in ax.artists) == 1


# ---------------------------------------------------------------------------- words
def test_dates_durations_and_speeds(geo):
    assert L.date_text(2.5 * 86400, geo) == "2026-02-07 12:00 UTC"
    assert L.when(2.5 * 86400, geo) == "2026-02-07 12:00 UTC (day 2.5)"
    assert L.when(8.1) == "t = 8.1"
    assert [L.duration_short(s) for s in (86400, 1.5 * 86400, 12 * 3600, 1800)] == ["1 d", "1.5 d", "12 h",
                                                                                    "30 min"]
    assert L.duration_words(86400) == "1 day" and L.duration_words(6 * 3600) == "6 hours"
    assert L.speed_text(0.25, geo) == "25 cm/s" and L.speed_text(0.25) == "0.25"
    assert L.time_step(6.67 * 86400, 6, geo) == 86400
    assert L.time_step(30 * 3600, 6, geo) == 6 * 3600


def test_uniform_current_gets_a_sensible_colour_range(geo, plan):
    grid = plan[0].grid
    assert speed_range(orc.flows.Uniform(u=0.05, v=0.0), grid, [0.0], geo) == pytest.approx((0.0, 10.0))
    assert speed_range(orc.flows.Uniform(u=0.3, v=0.4), grid, [0.0]) == pytest.approx((0.0, 1.0))


def test_plan_map_says_what_and_when(geo, plan):
    result, routes = plan
    ax = viz.plot_plan(result, routes, geo=geo)
    title = ax.get_title()
    assert "F = 25 cm/s" in title and "released 2026-02-05 00:00 UTC" in title
    assert "fronts every" in title and ("day" in title or "hour" in title)
    assert [a.get_ylabel() for a in ax.child_axes] == ["current speed (cm/s)"]
    (mesh,) = [c for c in (*ax.images, *ax.collections) if c.get_gid() == "oceanreach-flow-speed"]
    assert mesh.get_clim() == pytest.approx((0.0, 10.0))
    assert all(t.get_text().endswith((" d", " h")) for t in ax.texts)  # fronts: time since release
    legend = [t.get_text() for t in ax.get_legend().get_texts()]
    assert any("arrives 2026-02" in t and "UTC" in t for t in legend)
    assert ax.get_xticklabels()[0].get_text().endswith("E") and ax.get_xlabel() == ""
    assert sum(a.get_gid() == SCALE_BAR_GID for a in ax.artists) == 1


# ---------------------------------------------------------------------------- composition
def _formation(routes):
    """A formation result as :func:`oceanreach.scenarios.figures.redraw` rebuilds one."""
    leader = routes[0]
    half = leader.t[len(leader.t) // 2]
    opt = SimpleNamespace(t=half, leader=leader.position_at(half), fronts=[],
                          points=np.array([r.position_at(half) for r in routes[1:]]))
    t = np.linspace(leader.t0, leader.arrival_time, 5)
    return SimpleNamespace(leader=leader, routes=list(routes), optimisations=[opt], t=t,
                           gamma=np.linspace(0, 0.1, 5), sides=np.full((5, len(routes)), 2e4),
                           gamma_mean=0.05, gamma_max=0.1)


def _obstacle(geo):
    x, y = geo.projection.forward(124.6, 9.2)
    return Obstacle(Circle(20e3), ConstantVelocity((float(x), float(y)), (-0.5, 0.0)), "patrol")


PLOTS = {
    "flow": lambda g, res, routes, ax: viz.plot_flow(res.flow, res.grid, 0.0, ax=ax, geo=g),
    "land": lambda g, res, routes, ax: viz.plot_land(res.grid, ax=ax, geo=g),
    "fronts": lambda g, res, routes, ax: viz.plot_fronts(res.result, [86400.0, 2 * 86400.0], ax=ax, geo=g),
    "route": lambda g, res, routes, ax: viz.plot_route(routes[0], ax=ax, geo=g),
    "arrival": lambda g, res, routes, ax: viz.plot_arrival_time(res.result, ax=ax, geo=g),
    "plan": lambda g, res, routes, ax: viz.plot_plan(res.result, routes, ax=ax, geo=g),
    "obstacles": lambda g, res, routes, ax: viz.plot_obstacles([_obstacle(res.geo)], 0.0, ax=ax),
    "avoidance-panel": lambda g, res, routes, ax: viz.plot_avoidance_panel(
        res.flow, res.grid, routes, [_obstacle(res.geo)], 86400.0, ax=ax, blind=routes, geo=g),
    "formation-map": lambda g, res, routes, ax: viz.plot_formation_map(_formation(routes), res.flow, res.grid,
                                                                       ax=ax, geo=g),
    "coastline": lambda g, res, routes, ax: viz.plot_coastline(g.coastline, g.projection, ax=ax),
    "decorate": lambda g, res, routes, ax: viz.decorate_map(ax, g, res.grid),
}


# maps of every plot; plain axes only for those test_plots.py does not already cover
CASES = [(name, True) for name in sorted(PLOTS)] + [(name, False) for name in
                                                   ("avoidance-panel", "formation-map", "obstacles")]


@pytest.mark.parametrize(("name", "on_map"), CASES, ids=[f"{n}-{'map' if m else 'plain'}" for n, m in CASES])
def test_every_plot_draws_into_the_given_axes(geo, plan, name, on_map):
    result, routes = plan
    # the plots read the solve from ``res``; ``res.geo`` places the obstacle in the map's metres
    # even on plain axes
    res = SimpleNamespace(flow=result.flow, grid=result.grid, geo=geo, result=result)
    draw = PLOTS[name]
    assert isinstance(draw(geo if on_map else None, res, routes, None), Axes)
    _, ax = plt.subplots()
    figures = plt.get_fignums()
    assert draw(geo if on_map else None, res, routes, ax) is ax
    assert plt.get_fignums() == figures
    assert ax.has_data() or ax.collections or ax.patches


def test_plot_wrapping_draws_into_the_given_axes():
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(41, 21))
    disc = Obstacle(Circle(0.12), ConstantVelocity((1.3, 0.5), (-0.5, 0.0)), "disc")
    res = orc.reach(orc.flows.Uniform(u=0.0, v=0.0), grid, start=(0.4, 0.5), speed=0.5, t_max=1.0,
                    obstacles=[disc])
    _, ax = plt.subplots()
    assert viz.plot_wrapping(res, [0.5, 1.0], ax=ax) is ax


def test_multi_panel_figures_draw_into_given_axes(geo, plan):
    result, routes = plan
    obstacle = _obstacle(geo)
    times = [86400.0, 2 * 86400.0]
    fig, axes = plt.subplots(1, 2)
    assert viz.plot_avoidance(result.flow, result.grid, routes, [obstacle], times, blind=routes, geo=geo,
                              axes=axes) is fig
    assert [ax.get_title() for ax in axes] == [f"({k + 1}) {L.when(t, geo)}" for k, t in enumerate(times)]
    with pytest.raises(ValueError, match="need 4"):
        viz.plot_avoidance(result.flow, result.grid, routes, [obstacle], times, axes=axes, panels="pairs")
    fig = viz.plot_avoidance(result.flow, result.grid, routes, [obstacle], times, geo=geo)
    assert len([a for a in fig.axes if a.get_title()]) == 2  # one panel per time on maps (Fig. 18)
    fig, (ax, cx) = plt.subplots(1, 2)
    fig_of = viz.plot_formation(_formation(routes), result.flow, result.grid, geo=geo, axes=[ax, None, cx])
    assert fig_of is fig
    assert cx.get_ylabel() == "side length (km)" and cx.get_xlabel().startswith("days after release")
    lo, hi = ax.get_xlim()
    assert hi - lo < result.grid.x[1] - result.grid.x[0]  # the map zooms to the group

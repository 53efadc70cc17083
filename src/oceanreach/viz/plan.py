"""The composite figure of a plan (flow, fronts, routes) and atomic figure files."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D

from oceanreach.files import atomic_write
from oceanreach.viz import labels as L
from oceanreach.viz.plots import plot_flow, plot_fronts, plot_obstacles
from oceanreach.viz.routes import plot_route
from oceanreach.viz.style import ROUTE_GID, frame, new_axes, route_color

__all__ = ["plot_plan", "save_figure"]


def _default_times(result, routes, n: int = 6, geo=None) -> np.ndarray:
    """About ``n`` evenly spaced front times at a round step (a round number of hours or days
    on maps), from t0 up to the last arrival."""
    t0 = float(result.t0)
    arrivals = [float(r.arrival_time) for r in routes if np.isfinite(r.arrival_time)]
    arrivals += [float(t) for t in result.goal_times if t is not None and np.isfinite(t)]
    t_last = max(arrivals) if arrivals else float(np.nanmax(result.arrival))
    t_last = min(t_last, float(result.t_end))
    span = t_last - t0
    if not span > 0:
        return np.array([t_last])
    step = L.time_step(span, n, geo)
    k = np.arange(1, int(np.floor(span / step * (1 + 1e-9))) + 1)
    return t0 + step * k


def _describe_times(times: np.ndarray, t0: float, geo=None) -> str:
    if times.size == 0:
        return ""
    if times.size >= 3:
        d = np.diff(times)
        if np.allclose(d, d[0], rtol=1e-6, atol=0):
            return (f"fronts every {L.duration_words(d[0])}" if geo is not None
                    else f"fronts every {L.fmt(d[0])}")
    if geo is not None:
        return "fronts " + ", ".join(L.duration_short(t - t0) for t in times) + " after release"
    return "fronts at t = " + ", ".join(L.fmt(t) for t in times)


def _title(result, times, tf: float, geo) -> str:
    t0 = float(result.t0)
    when = _describe_times(times, t0, geo)
    steady = getattr(result.flow, "steady", False)
    if geo is None:
        parts = [f"Time-optimal routes, F = {L.fmt(result.speed)}, release t0 = {L.fmt(t0)}"]
        parts += [when] if when else []
        parts.append("steady current" if steady else f"current at t = {L.fmt(tf)}")
        return parts[0] + "; " + "; ".join(parts[1:])
    release = L.date_text(t0, geo) if L.start_date(geo) is not None else L.when(t0, geo)
    second = [when] if when else []
    second.append("steady current" if steady else f"current on {L.when(tf, geo)}")
    return (f"Time-optimal routes, F = {L.speed_text(result.speed, geo)}, released {release}\n"
            + "; ".join(second))


def plot_plan(result, routes, times=None, ax=None, title=None, flow_time=None, streamlines=True, *,
              geo=None, obstacles=None):
    """The composite: current speed, reachability fronts, routes and their start/goal markers.

    Parameters
    ----------
    result : oceanreach.ReachResult
        The forward solve shared by the routes (``routes[0].info["reach"]``).
    routes : Route or sequence of Route
        Routes to draw, one colour each.
    times : sequence of float, optional
        Times of the fronts. By default about six evenly spaced times at a round step
        (1, 2, 2.5 or 5 times a power of ten; on maps a round number of hours or days) after
        ``t0`` up to the last arrival.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    title : str, optional
        Title; by default it says what is drawn and when, e.g.
        "Time-optimal routes, F = 0.2, release t0 = 0; fronts every 1", or on a map
        "Time-optimal routes, F = 25 cm/s, released 2026-02-05 00:00 UTC" over
        "fronts every 1 day; steady current".
    flow_time : float or "middle", optional
        Time of the current drawn: ``result.t0`` by default, or "middle" for half-way between
        ``t0`` and the last front.
    streamlines : bool, optional
        Streamlines (True) or arrows (False) for the current.
    geo : object, optional
        The geographic frame (``problem.geo``): a map with coastline polygons, graticule and
        scale bar, speeds in cm/s, fronts labelled with the time since release, dates.
    obstacles : sequence of oceanreach.obstacles.Obstacle, optional
        Drawn where they are at the time of the current drawn.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    from oceanreach.planning.route import Route

    if isinstance(routes, Route):
        routes = [routes]
    routes = list(routes)
    grid = result.grid
    ax = new_axes(ax, grid)
    times = (_default_times(result, routes, geo=geo) if times is None
             else np.unique(np.atleast_1d(np.asarray(times, dtype=float))))
    t0 = float(result.t0)
    if flow_time is None:
        tf = t0
    elif isinstance(flow_time, str):
        if flow_time != "middle":
            raise ValueError(f"flow_time = {flow_time!r}: give a time or 'middle'")
        tf = 0.5 * (t0 + float(times.max() if times.size else t0))
    else:
        tf = float(flow_time)

    plot_flow(result.flow, grid, tf, ax=ax, streamlines=streamlines, lighten=0.25, geo=geo)
    if obstacles:
        plot_obstacles(obstacles, tf, ax=ax)
    if times.size:
        plot_fronts(result, times, ax=ax, geo=geo)
    for k, route in enumerate(routes):
        plot_route(route, ax=ax, color=route_color(k), geo=geo)

    ax.set_title(_title(result, times, tf, geo) if title is None else title, fontsize=11)
    handles = [line for line in ax.get_lines() if line.get_gid() == ROUTE_GID]
    if routes:
        handles += [
            Line2D([], [], marker="o", ms=7, mfc="white", mec="black", mew=1.5, ls="none",
                   label="start"),
            Line2D([], [], marker="*", ms=12, mfc="0.5", mec="black", mew=0.8, ls="none",
                   label="goal"),
        ]
    if times.size:
        handles.append(Line2D([], [], color="black", lw=0.8, label=(
            "front (labelled with the time since release)" if geo is not None
            else "front (labelled with its time)")))
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12 if geo is None else -0.07),
                  ncol=min(len(handles), 4), fontsize=8, frameon=False)
    frame(ax, grid)
    return ax


# ---------------------------------------------------------------------------- output


def save_figure(fig, path, dpi=150, **savefig_kwargs):
    """Write a figure atomically: to a temporary file in the same folder, then rename it.

    A crash while writing leaves no half-written file at ``path`` (an older file there stays
    intact). The parent folder is created when missing.

    Parameters
    ----------
    fig : matplotlib.figure.Figure or matplotlib.axes.Axes
        The figure to write (an Axes stands for its figure).
    path : str or os.PathLike
        Destination; its suffix picks the format (``.png`` when it has none).
    dpi : float, optional
        Resolution of raster formats.
    **savefig_kwargs
        Passed on to :meth:`matplotlib.figure.Figure.savefig` (``bbox_inches="tight"`` unless
        given).

    Returns
    -------
    pathlib.Path
        The path written.
    """
    fig = getattr(fig, "figure", fig) if not hasattr(fig, "savefig") else fig
    path = Path(os.fspath(path))
    fmt = savefig_kwargs.pop("format", None) or (path.suffix[1:].lower() or "png")
    savefig_kwargs.setdefault("bbox_inches", "tight")
    with atomic_write(path, "wb") as fh:
        fig.savefig(fh, format=fmt, dpi=dpi, **savefig_kwargs)
    return path

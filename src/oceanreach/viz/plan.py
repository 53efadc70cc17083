"""The composite figure of a plan (flow, fronts, routes) and atomic figure files."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
from matplotlib.lines import Line2D

from oceanreach.files import atomic_write
from oceanreach.viz.plots import (
    _ROUTE_GID,
    ROUTE_COLORS,
    _axes,
    _fmt,
    _frame,
    plot_flow,
    plot_fronts,
    plot_route,
)

__all__ = ["plot_plan", "save_figure"]


def _nice_step(span: float, n: int) -> float:
    """The round number (1, 2, 2.5 or 5 times a power of ten) nearest to ``span / n``."""
    raw = span / n
    exp = np.floor(np.log10(raw))
    candidates = np.array([1.0, 2.0, 2.5, 5.0, 10.0]) * 10.0**exp
    return float(candidates[np.argmin(np.abs(np.log(candidates / raw)))])


def _default_times(result, routes, n: int = 6) -> np.ndarray:
    """About ``n`` evenly spaced front times at a round step, from t0 up to the last arrival."""
    t0 = float(result.t0)
    arrivals = [float(r.arrival_time) for r in routes if np.isfinite(r.arrival_time)]
    arrivals += [float(t) for t in result.goal_times if t is not None and np.isfinite(t)]
    t_last = max(arrivals) if arrivals else float(np.nanmax(result.arrival))
    t_last = min(t_last, float(result.t_end))
    span = t_last - t0
    if not span > 0:
        return np.array([t_last])
    step = _nice_step(span, n)
    k = np.arange(1, int(np.floor(span / step * (1 + 1e-9))) + 1)
    return t0 + step * k


def _describe_times(times: np.ndarray) -> str:
    if times.size == 0:
        return ""
    if times.size >= 3:
        d = np.diff(times)
        if np.allclose(d, d[0], rtol=1e-6, atol=0):
            return f"fronts every {_fmt(d[0])}"
    return "fronts at t = " + ", ".join(_fmt(t) for t in times)


# ---------------------------------------------------------------------------- land & flow


def plot_plan(result, routes, times=None, ax=None, title=None, flow_time=None, streamlines=True):
    """The composite: current speed, reachability fronts, routes and their start/goal markers.

    Parameters
    ----------
    result : oceanreach.ReachResult
        The forward solve shared by the routes (``routes[0].info["reach"]``).
    routes : Route or sequence of Route
        Routes to draw, one colour each.
    times : sequence of float, optional
        Times of the fronts. By default about six evenly spaced times at a round step
        (1, 2, 2.5 or 5 times a power of ten) after ``t0`` up to the last arrival.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    title : str, optional
        Title; by default it says what is drawn and when, e.g.
        "Time-optimal routes, F = 0.2, release t0 = 0; fronts every 1".
    flow_time : float or "middle", optional
        Time of the current drawn: ``result.t0`` by default, or "middle" for half-way between
        ``t0`` and the last front.
    streamlines : bool, optional
        Streamlines (True) or arrows (False) for the current.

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
    ax = _axes(ax, grid)
    times = (_default_times(result, routes) if times is None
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

    plot_flow(result.flow, grid, tf, ax=ax, streamlines=streamlines, lighten=0.25)
    if times.size:
        plot_fronts(result, times, ax=ax)
    for k, route in enumerate(routes):
        plot_route(route, ax=ax, color=ROUTE_COLORS[k % len(ROUTE_COLORS)])

    if title is None:
        parts = [f"Time-optimal routes, F = {_fmt(result.speed)}, release t0 = {_fmt(t0)}"]
        when = _describe_times(times)
        if when:
            parts.append(when)
        if getattr(result.flow, "steady", False):
            parts.append("steady current")
        else:
            parts.append(f"current at t = {_fmt(tf)}")
        title = parts[0] + "; " + "; ".join(parts[1:])
    ax.set_title(title, fontsize=11)

    handles = [line for line in ax.get_lines() if line.get_gid() == _ROUTE_GID]
    if routes:
        handles += [
            Line2D([], [], marker="o", ms=7, mfc="white", mec="black", mew=1.5, ls="none",
                   label="start"),
            Line2D([], [], marker="*", ms=12, mfc="0.5", mec="black", mew=0.8, ls="none",
                   label="goal"),
        ]
    if times.size:
        handles.append(Line2D([], [], color="black", lw=0.8, label="front (labelled with its time)"))
    if handles:
        ax.legend(handles=handles, loc="upper center", bbox_to_anchor=(0.5, -0.12),
                  ncol=min(len(handles), 4), fontsize=8, frameon=False)
    _frame(ax, grid)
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

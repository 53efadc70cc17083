"""Routes (a coloured path, start and goal markers) and obstacles where they are at a time."""

from __future__ import annotations

import numpy as np

from oceanreach.viz import labels as L
from oceanreach.viz.style import ROUTE_COLORS, ROUTE_GID, halo, new_axes

__all__ = ["plot_obstacles", "plot_route", "route_label"]


def route_label(route, geo=None) -> str:
    """``"glider (arrives t = 5.765)"``, or on a map ``"glider (arrives 2026-02-11 16:08 UTC,
    after 6.67 days)"``."""
    if geo is None:
        return f"{route.name} (arrives t = {L.fmt(route.arrival_time)})"
    if not np.isfinite(route.arrival_time):
        return f"{route.name} (does not arrive)"
    when = (L.date_text(route.arrival_time, geo) if L.start_date(geo) is not None
            else f"day {route.arrival_time / L.DAY:.3g}")
    return f"{route.name} (arrives {when}, after {L.duration_words(route.arrival_time - route.t0)})"


def plot_route(route, ax=None, color=None, label=None, markers=True, heading_every=None, *, geo=None):
    """Draw a route: its path, a start marker (circle) and a goal marker (star).

    Parameters
    ----------
    route : oceanreach.Route
        The route to draw.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    color : color, optional
        Colour of the route; by default the next of :data:`ROUTE_COLORS` not yet used by a
        route on these axes, so that each vehicle gets its own colour.
    label : str, optional
        Legend label; by default the route's name and arrival (:func:`route_label`).
    markers : bool, optional
        Draw the start (circle) and goal (star) markers.
    heading_every : int, optional
        Draw an arrow of the vehicle's heading (its velocity through the water) at every
        ``heading_every``-th point of the route.
    geo : object, optional
        The geographic frame (``problem.geo``): the label gives the arrival as a date.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into. The path is a :class:`~matplotlib.lines.Line2D` with gid
        ``"oceanreach-route"``.
    """
    ax = new_axes(ax)
    if color is None:
        n = sum(1 for line in ax.get_lines() if line.get_gid() == ROUTE_GID)
        color = ROUTE_COLORS[n % len(ROUTE_COLORS)]
    if label is None:
        label = route_label(route, geo)
    xy = np.asarray(route.xy, dtype=float)
    (line,) = ax.plot(xy[:, 0], xy[:, 1], color=color, lw=2.0, label=label, zorder=4,
                      solid_capstyle="round", path_effects=halo(3.6))
    line.set_gid(ROUTE_GID)
    if markers:
        ax.plot(*route.start, marker="o", ms=8, mfc="white", mec=color, mew=2.0, ls="none",
                zorder=5, gid="oceanreach-start")
        ax.plot(*route.goal, marker="*", ms=15, mfc=color, mec="black", mew=0.8, ls="none",
                zorder=5, gid="oceanreach-goal")
    if heading_every:
        k = max(1, int(heading_every))
        idx = np.arange(0, len(xy), k)
        h = np.asarray(route.heading, dtype=float)[idx]
        ax.quiver(xy[idx, 0], xy[idx, 1], np.cos(h), np.sin(h), color=color, zorder=4.5,
                  angles="xy", pivot="tail", width=0.003, scale=30, headwidth=4,
                  gid="oceanreach-heading")
    return ax


def plot_obstacles(obstacles, t, ax=None, color="0.25", alpha=0.45, labels=True):
    """Draw obstacles where they are at time ``t``: shaded regions with a dark outline.

    Parameters
    ----------
    obstacles : sequence of oceanreach.obstacles.Obstacle
    t : float
        Time at which the obstacles are drawn.
    ax : matplotlib.axes.Axes, optional
    color : color, optional
        Fill colour (drawn at ``alpha``); outlines are black.
    labels : bool, optional
        Write each obstacle's name at its centre.

    Returns
    -------
    matplotlib.axes.Axes
    """
    ax = new_axes(ax)
    for ob in obstacles:
        xy = ob.outline(float(t))
        ax.fill(xy[:, 0], xy[:, 1], color=color, alpha=alpha, zorder=3.5, gid="oceanreach-obstacle")
        ax.plot(xy[:, 0], xy[:, 1], color="black", lw=0.9, zorder=3.6)
        if labels:
            c = ob.position(float(t))
            ax.text(c[0], c[1], ob.name, ha="center", va="center", fontsize=7, zorder=3.7,
                    path_effects=halo(2.0))
    return ax

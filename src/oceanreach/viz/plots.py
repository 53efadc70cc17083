"""Matplotlib plots of flows, reachability fronts, arrival times and routes.

Every ``plot_*`` function takes ``ax=None`` (a new figure is made when it is None), draws into
the axes and returns them, so the plots compose::

    ax = plot_flow(flow, grid, t=0.0)
    plot_fronts(result, [1, 2, 3], ax=ax)
    plot_route(route, ax=ax)

:mod:`oceanreach.viz.plan` draws the usual composite and writes figures atomically. Only
this subpackage imports matplotlib; the core of :mod:`oceanreach` never imports it.
"""

from __future__ import annotations

import warnings

import matplotlib.patheffects as path_effects
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.contour import ContourSet

with warnings.catch_warnings():
    # cmocean 3.0 builds its maps with ListedColormap(..., N=...), deprecated in matplotlib 3.11
    warnings.filterwarnings("ignore", message="Passing 'N' to ListedColormap",
                            category=DeprecationWarning)
    import cmocean

__all__ = [
    "ROUTE_COLORS",
    "plot_arrival_time",
    "plot_flow",
    "plot_fronts",
    "plot_land",
    "plot_obstacles",
    "plot_route",
]

#: Colours given to successive routes drawn on one axes. They avoid the greens and yellows of
#: ``cmocean.cm.speed`` so that routes stand out over a current-speed map.
ROUTE_COLORS = (
    "#d62728",  # red
    "#1f4eb4",  # blue
    "#9d33c4",  # purple
    "#ff7f0e",  # orange
    "#e7298a",  # magenta
    "#00a5c8",  # cyan
    "#8c564b",  # brown
    "#4d4d4d",  # dark grey
)

LAND_COLOR = "0.82"
_ROUTE_GID = "oceanreach-route"
_FRONT_GID = "oceanreach-fronts"


# ---------------------------------------------------------------------------- helpers
def _axes(ax, grid=None):
    """Return ``ax``, or the axes of a new figure sized to the grid's aspect ratio."""
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    width = 9.0
    if grid is None:
        height = 4.5
    else:
        ratio = (grid.y[1] - grid.y[0]) / (grid.x[1] - grid.x[0])
        height = float(np.clip(0.85 * width * ratio + 0.9, 3.0, 10.0))
    _, ax = plt.subplots(figsize=(width, height))
    return ax


def _frame(ax, grid) -> None:
    """Equal aspect, the grid's extent and x/y labels."""
    ax.set_xlim(*grid.x)
    ax.set_ylim(*grid.y)
    ax.set_aspect("equal")
    if not ax.get_xlabel():
        ax.set_xlabel("x")
    if not ax.get_ylabel():
        ax.set_ylabel("y")


def _colorbar(ax, mappable, label: str):
    """A colour bar beside ``ax`` exactly as tall as the drawn axes (also at equal aspect)."""
    cax = ax.inset_axes([1.02, 0.0, 0.025, 1.0])
    cbar = ax.figure.colorbar(mappable, cax=cax)
    cbar.set_label(label)
    return cbar


def _fmt(t: float) -> str:
    return f"{float(t):.4g}"


def _halo(width: float, color: str = "white", alpha: float = 0.9) -> list:
    return [path_effects.Stroke(linewidth=width, foreground=color, alpha=alpha),
            path_effects.Normal()]


def _lightened(cmap, amount: float):
    """``cmap`` mixed with white: ``amount`` 0 leaves it, 1 makes it white."""
    import matplotlib as mpl

    cmap = mpl.colormaps[cmap] if isinstance(cmap, str) else cmap
    amount = float(np.clip(amount, 0.0, 1.0))
    colors = cmap(np.linspace(0.0, 1.0, 256))
    colors[:, :3] = colors[:, :3] * (1.0 - amount) + amount
    return ListedColormap(colors, name=f"{cmap.name}_light")


def _speed_units(flow) -> str | None:
    for name in ("units", "speed_units"):
        units = getattr(flow, name, None)
        if isinstance(units, str) and units.strip():
            return units.strip()
    return None


def plot_land(grid, ax=None, color=LAND_COLOR):
    """Draw the land cells of a grid in light grey.

    Parameters
    ----------
    grid : oceanreach.Grid
        The planning grid; nothing is drawn when ``grid.land`` is None.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    color : color, optional
        Fill colour of the land cells.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = _axes(ax, grid)
    if grid.land is not None and np.any(grid.land):
        land = np.ma.masked_where(~grid.land, np.ones(grid.land.shape))
        ax.pcolormesh(grid.xf, grid.yf, land, cmap=ListedColormap([color]), vmin=0, vmax=1,
                      shading="flat", zorder=2.5, rasterized=True, label="land")
    _frame(ax, grid)
    return ax


def plot_flow(flow, grid, t, ax=None, streamlines=True, cmap=cmocean.cm.speed, colorbar=True,
              lighten=0.0):
    """Draw the current speed ``|V|`` at time ``t``, with streamlines or arrows and land.

    Parameters
    ----------
    flow : oceanreach.flows.Flow
        The current; sampled at the cell centres of ``grid``.
    grid : oceanreach.Grid
        The planning grid.
    t : float
        Time at which the flow is drawn.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    streamlines : bool, optional
        Draw streamlines of the instantaneous flow (True) or arrows on a coarse lattice (False).
    cmap : matplotlib colormap, optional
        Colour map of the speed; a perceptually uniform cmocean map by default.
    colorbar : bool, optional
        Add a colour bar labelled "current speed" with the flow's ``units`` (or
        ``speed_units``) attribute, or "(flow units)" when it has neither.
    lighten : float, optional
        Fraction (0 to 1) of white mixed into the colour map; a paler map lets lines drawn
        over it read better.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = _axes(ax, grid)
    if lighten:
        cmap = _lightened(cmap, lighten)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    u, v = flow.velocity(X, Y, float(t))
    shape = (grid.ny, grid.nx)
    u = np.array(np.broadcast_to(np.asarray(u, dtype=float), shape))
    v = np.array(np.broadcast_to(np.asarray(v, dtype=float), shape))
    invalid = ~(np.isfinite(u) & np.isfinite(v)) | ~grid.water
    speed = np.ma.masked_where(invalid, np.hypot(u, v))
    if np.any(invalid):
        mesh = ax.pcolormesh(grid.xf, grid.yf, speed, cmap=cmap, shading="flat", zorder=1,
                             rasterized=True)
    else:  # smooth between the cell centres; edge values repeated out to the domain edges
        xe = np.concatenate([[grid.x[0]], grid.xc, [grid.x[1]]])
        ye = np.concatenate([[grid.y[0]], grid.yc, [grid.y[1]]])
        mesh = ax.pcolormesh(xe, ye, np.pad(speed.filled(), 1, mode="edge"), cmap=cmap,
                             shading="gouraud", zorder=1, rasterized=True)
    mesh.set_gid("oceanreach-flow-speed")
    u0 = np.where(invalid, 0.0, u)
    v0 = np.where(invalid, 0.0, v)
    if np.any(~invalid):
        if streamlines:
            ax.streamplot(grid.xc, grid.yc, u0, v0, color="0.3", linewidth=0.4,
                          arrowsize=0.6, density=1.1, zorder=1.5)
        else:
            step_x = max(1, grid.nx // 24)
            step_y = max(1, grid.ny // max(1, round(24 * grid.ny / grid.nx)))
            sl = (slice(step_y // 2, None, step_y), slice(step_x // 2, None, step_x))
            ax.quiver(X[sl], Y[sl], u0[sl], v0[sl], color="0.15", zorder=1.5, width=0.002,
                      angles="xy", pivot="middle")
    plot_land(grid, ax=ax)
    if colorbar:
        units = _speed_units(flow)
        _colorbar(ax, mesh, f"current speed ({units})" if units else "current speed (flow units)")
    _frame(ax, grid)
    return ax


# ---------------------------------------------------------------------------- fronts & arrival
def plot_fronts(result, times, ax=None, color="black", linewidth=0.8, labels=True, halo=True):
    """Draw the reachability fronts ``T(x) = t`` at the given times, labelled inline.

    Parameters
    ----------
    result : oceanreach.ReachResult
        The forward solve.
    times : float or sequence of float
        Times of the fronts, no later than ``result.t_end``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    color : color, optional
        Line colour; black (with a thin white halo) reads over the cmocean speed map.
    linewidth : float, optional
        Line width in points.
    labels : bool, optional
        Label each front with its time along the line.
    halo : bool, optional
        Draw a thin white outline under the lines so they stay visible on dark backgrounds.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into. The fronts are one :class:`~matplotlib.contour.ContourSet` whose
        ``levels`` are the times (gid ``"oceanreach-fronts"``).
    """
    ax = _axes(ax, result.grid)
    times = np.unique(np.atleast_1d(np.asarray(times, dtype=float)))
    if times.size:
        lines = result.fronts(times)
        allsegs = [[np.asarray(seg, dtype=float) for seg in level if len(seg) >= 2]
                   for level in lines]
        cs = ContourSet(ax, times, allsegs, colors=[color], linewidths=linewidth, zorder=3)
        cs.set_gid(_FRONT_GID)
        if halo:
            cs.set_path_effects(_halo(linewidth + 1.6, alpha=0.75))
        if labels and any(allsegs):
            texts = ax.clabel(cs, fmt=lambda t: f"t={_fmt(t)}", fontsize=8, inline=True,
                              inline_spacing=2)
            for text in texts:
                text.set_color(color)
                if halo:
                    text.set_path_effects(_halo(2.0, alpha=0.85))
    _frame(ax, result.grid)
    return ax


def plot_arrival_time(result, ax=None, cmap=cmocean.cm.thermal, levels=20, colorbar=True):
    """Draw the first-arrival-time field as filled contours with a colour bar.

    Parameters
    ----------
    result : oceanreach.ReachResult
        The forward solve; cells never reached (NaN) are left blank, land is grey.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    cmap : matplotlib colormap, optional
        Colour map of the arrival time.
    levels : int or sequence of float, optional
        Number of contour levels, or the levels themselves.
    colorbar : bool, optional
        Add a colour bar labelled "arrival time" (with the flow's ``time_units`` if it has
        that attribute).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    grid = result.grid
    ax = _axes(ax, grid)
    T = np.ma.masked_invalid(np.asarray(result.arrival, dtype=float))
    if T.count() >= 2 and np.ptp(T.compressed()) > 0:
        # values at the cell centres, the edge ones repeated out to the domain edges
        xe = np.concatenate([[grid.x[0]], grid.xc, [grid.x[1]]])
        ye = np.concatenate([[grid.y[0]], grid.yc, [grid.y[1]]])
        Te = np.ma.masked_invalid(np.pad(T.filled(np.nan), 1, mode="edge"))
        cs = ax.contourf(xe, ye, Te, levels=levels, cmap=cmap, zorder=1)
        if colorbar:
            units = getattr(result.flow, "time_units", None)
            _colorbar(ax, cs, f"arrival time ({units})" if units else "arrival time")
    ax.plot(*result.start, marker="o", ms=7, mfc="white", mec="black", ls="none", zorder=5)
    plot_land(grid, ax=ax)
    _frame(ax, grid)
    return ax


# ---------------------------------------------------------------------------- routes
def plot_route(route, ax=None, color=None, label=None, markers=True, heading_every=None):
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
        Legend label; by default the route's name and arrival time.
    markers : bool, optional
        Draw the start (circle) and goal (star) markers.
    heading_every : int, optional
        Draw an arrow of the vehicle's heading (its velocity through the water) at every
        ``heading_every``-th point of the route.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into. The path is a :class:`~matplotlib.lines.Line2D` with gid
        ``"oceanreach-route"``.
    """
    ax = _axes(ax)
    if color is None:
        n = sum(1 for line in ax.get_lines() if line.get_gid() == _ROUTE_GID)
        color = ROUTE_COLORS[n % len(ROUTE_COLORS)]
    if label is None:
        label = f"{route.name} (arrives t = {_fmt(route.arrival_time)})"
    xy = np.asarray(route.xy, dtype=float)
    (line,) = ax.plot(xy[:, 0], xy[:, 1], color=color, lw=2.0, label=label, zorder=4,
                      solid_capstyle="round", path_effects=_halo(3.6))
    line.set_gid(_ROUTE_GID)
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


# ---------------------------------------------------------------------------- composite


# ---------------------------------------------------------------------------- obstacles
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
    ax = _axes(ax)
    for ob in obstacles:
        xy = ob.outline(float(t))
        ax.fill(xy[:, 0], xy[:, 1], color=color, alpha=alpha, zorder=3.5, gid="oceanreach-obstacle")
        ax.plot(xy[:, 0], xy[:, 1], color="black", lw=0.9, zorder=3.6)
        if labels:
            c = ob.position(float(t))
            ax.text(c[0], c[1], ob.name, ha="center", va="center", fontsize=7, zorder=3.7,
                    path_effects=_halo(2.0))
    return ax

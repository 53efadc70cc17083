"""Figures of formation control (in the manner of the paper's Figs. 6–9 and 13–17)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from oceanreach.viz import labels as L
from oceanreach.viz.plots import plot_flow, plot_obstacles
from oceanreach.viz.style import ROUTE_COLORS, frame, halo, new_axes

__all__ = ["plot_formation", "plot_formation_map"]


def plot_formation_map(result, flow, grid, ax=None, *, t_flow=None, geo=None, colorbar=True, zoom=None,
                       obstacles=None):
    """The group's routes over the current speed at release, with the polygon at every
    optimisation time (the chosen points as stars) and the followers' fronts searched (dots).

    Parameters
    ----------
    result : oceanreach.formation.FormationResult
        The planned formation (``routes``, ``leader``, ``optimisations``).
    flow, grid : the current and the planning grid.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    t_flow : float, optional
        Time of the current drawn; the leader's release by default.
    geo : object, optional
        The geographic frame (``problem.geo``): a map.
    colorbar : bool
        Add the colour bar of the current speed.
    zoom : bool, optional
        Show only the group's part of the domain (with a margin). By default on maps, where a
        formation a few km across would be lost in a sea hundreds of km wide, as the paper's
        Figs. 14–15 magnify Fig. 13.
    obstacles : sequence of oceanreach.obstacles.Obstacle, optional
        Drawn where they are at the time of the current drawn.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = new_axes(ax, grid)
    t0 = result.leader.t0 if t_flow is None else t_flow
    plot_flow(flow, grid, t0, ax=ax, lighten=0.25, geo=geo, colorbar=colorbar)
    if obstacles:
        plot_obstacles(obstacles, t0, ax=ax)
    for k, r in enumerate(result.routes):
        c = ROUTE_COLORS[k % len(ROUTE_COLORS)]
        ax.plot(r.xy[:, 0], r.xy[:, 1], color=c, lw=1.6, zorder=4, path_effects=halo(3.0),
                label=r.name)
        ax.plot(*r.xy[0], "o", ms=5, mfc="white", mec=c, zorder=5)
    for o in result.optimisations:
        for k, f in enumerate(o.fronts):  # the followers' short-term fronts searched
            if len(f):
                c = ROUTE_COLORS[(k + 1) % len(ROUTE_COLORS)]
                ax.plot(f[:, 0], f[:, 1], ".", ms=0.8, color=c, alpha=0.7, zorder=3.8)
        P = np.vstack([o.leader, o.points, o.leader])
        ax.plot(P[:, 0], P[:, 1], color="black", lw=0.7, zorder=4.5)
        ax.plot(o.points[:, 0], o.points[:, 1], "*", ms=7, color="black", zorder=5)
    ax.plot(*result.leader.goal, marker="*", ms=14, mfc=ROUTE_COLORS[0], mec="black", zorder=6)
    ax.legend(loc="lower right", fontsize=8)
    frame(ax, grid)
    if zoom is None:
        zoom = geo is not None
    if zoom:
        from oceanreach.viz.geo import set_view
        from oceanreach.viz.style import fit_extent

        xy = np.vstack([r.xy for r in result.routes] + [np.atleast_2d(result.leader.goal)])
        extent = fit_extent(xy, grid, aspect=(grid.y[1] - grid.y[0]) / (grid.x[1] - grid.x[0]))
        if geo is not None:
            set_view(ax, geo, extent)
        else:
            ax.set_xlim(extent[:2])
            ax.set_ylim(extent[2:])
    return ax


def plot_formation(result, flow, grid, t_flow=None, title=None, *, geo=None, axes=None, obstacles=None):
    """Three panels: (a) the group's routes over the current speed at release, with the
    polygon at every optimisation time (:func:`plot_formation_map`); (b) the score γ(t) along
    the mission with the optimisation times marked; (c) the smallest, mean and largest side.

    Parameters
    ----------
    result, flow, grid, t_flow, obstacles : as for :func:`plot_formation_map`.
    title : str, optional
        Title of the figure.
    geo : object, optional
        The geographic frame (``problem.geo``): (a) is a map of the group's part of the sea,
        (b) and (c) count days after release and (c) measures sides in km.
    axes : sequence of three matplotlib.axes.Axes (or None), optional
        Axes for (a), (b) and (c), e.g. from a figure of the user's own; a panel whose axes is
        None is left out. A new figure of all three is made when ``axes`` is None.

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    if axes is None:
        fig = plt.figure(figsize=(12.5, 6.2), constrained_layout=True)
        gs = fig.add_gridspec(2, 2, width_ratios=[1.15, 1.0])
        axes = [fig.add_subplot(gs[:, 0]), fig.add_subplot(gs[0, 1]), fig.add_subplot(gs[1, 1])]
    else:
        axes = list(axes)
        if len(axes) != 3:
            raise ValueError(f"axes: {len(axes)} given, need three (map, γ(t), sides; None leaves one out)")
        fig = next(a.figure for a in axes if a is not None)
    ax, bx, cx = axes
    t_release = float(result.leader.t0)
    if geo is not None:
        def when(t):
            return (np.asarray(t, dtype=float) - t_release) / L.DAY

        since = f" ({L.date_text(t_release, geo)})" if L.start_date(geo) is not None else ""
        t_label, length, side_label = f"days after release{since}", 1e3, "side length (km)"
    else:
        def when(t):
            return np.asarray(t, dtype=float)

        t_label, length, side_label = "time", 1.0, "side length"
    if ax is not None:
        plot_formation_map(result, flow, grid, ax=ax, t_flow=t_flow, geo=geo, obstacles=obstacles)
        dated = geo is not None and L.start_date(geo) is not None
        release = f" ({L.date_text(t_release, geo)})" if dated else ""
        ax.set_title(f"(a) routes over the current speed at release{release};" + ("\n" if geo else " ")
                     + "followers' fronts (dots) and polygons at the optimisation times", fontsize=9)
    if bx is not None:
        bx.plot(when(result.t), result.gamma, color="black", lw=1.2)
        for o in result.optimisations:
            bx.axvline(when(o.t), color="tab:red", lw=0.6, alpha=0.6)
        bx.set_xlabel(t_label)
        bx.set_ylabel("γ")
        bx.set_title(f"(b) coordination score γ(t): mean {result.gamma_mean:.3f}, max "
                     f"{result.gamma_max:.3f} (red: optimisations)", fontsize=9)
    if cx is not None:
        s = np.asarray(result.sides, dtype=float) / length
        t = when(result.t)
        cx.plot(t, s.mean(axis=1), color="black", lw=1.2, label="mean side")
        cx.plot(t, s.min(axis=1), color="0.55", lw=1.0, label="shortest / longest side")
        cx.plot(t, s.max(axis=1), color="0.55", lw=1.0)
        cx.set_xlabel(t_label)
        cx.set_ylabel(side_label)
        cx.legend(fontsize=8)
        cx.set_title("(c) the polygon's sides over time", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig

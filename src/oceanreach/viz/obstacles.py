"""Figures of routes among moving obstacles (in the manner of the paper's Fig. 11), and their
animation."""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from oceanreach.viz import labels as L
from oceanreach.viz.plots import plot_flow, plot_land, plot_obstacles, speed_range
from oceanreach.viz.style import FLOW_GID, ROUTE_COLORS, frame, halo, new_axes, route_color, speed_units

__all__ = ["plot_avoidance", "plot_avoidance_panel", "plot_wrapping", "save_animation"]


def _colors(routes, reference) -> list:
    """The colour of each route: that of the route of the same vehicle in ``reference`` (an
    obstacle-blind route ``NAME`` or ``NAME-blind`` takes the colour of ``NAME``), else by index."""
    names = [r.name for r in reference]
    out = []
    for k, r in enumerate(routes):
        name = str(r.name).removesuffix("-blind")
        out.append(route_color(names.index(name) if name in names else k))
    return out


def _draw_routes_until(ax, routes, t, *, style="-", lw=1.8, markers=True, zorder=4.0, colors=None):
    colors = colors or [ROUTE_COLORS[k % len(ROUTE_COLORS)] for k in range(len(routes))]
    for r, color in zip(routes, colors, strict=True):
        keep = r.t <= t
        if keep.sum() >= 1:
            xy = np.vstack([r.xy[keep], r.position_at(min(t, r.arrival_time))[None]])
            ax.plot(xy[:, 0], xy[:, 1], style, color=color, lw=lw, zorder=zorder,
                    path_effects=halo(lw + 1.6) if style == "-" else None)
            if markers and t < r.arrival_time:
                ax.plot(*xy[-1], "o", ms=4, color=color, mec="black", mew=0.5, zorder=zorder + 0.5)
        if markers:
            ax.plot(*r.goal, marker="*", ms=10, mfc=color, mec="black", mew=0.6, ls="none",
                    zorder=5)
    if routes and markers:
        starts = np.unique(np.round(np.array([r.start for r in routes], dtype=float), 9), axis=0)
        ax.plot(starts[:, 0], starts[:, 1], marker="o", ms=7, mfc="white", mec="black", mew=1.5,
                ls="none", zorder=5)


def _window(grid, routes, obstacles, times):
    # the part of the domain the routes and the obstacles use (a long channel is mostly empty)
    xs = [r.xy[:, 0] for r in routes]
    for ob in obstacles:
        for t in times:
            xs.append(ob.outline(float(t))[:, 0])
    if not xs:
        return grid.x
    lo = max(grid.x[0], float(min(np.min(x) for x in xs)) - 0.3)
    hi = min(grid.x[1], float(max(np.max(x) for x in xs)) + 0.3)
    return (grid.x[0] if lo - grid.x[0] < 0.5 else lo), hi


def plot_avoidance_panel(flow, grid, routes, obstacles, t, ax=None, *, blind=None, background="flow",
                         geo=None, vmin=None, vmax=None, labels=False, streamlines=True, title=None):
    """One panel of Fig. 11 / Fig. 18 of the paper at time ``t``: the obstacles where they are
    then, the routes so far (solid, a dot at each vehicle) and, with ``blind``, the routes that
    ignore the obstacles (dashed, in the colour of the same vehicle).

    Parameters
    ----------
    flow, grid : the current and the planning grid.
    routes : sequence of Route
        The obstacle-aware routes.
    obstacles : sequence of oceanreach.obstacles.Obstacle
    t : float
        Time shown.
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    blind : sequence of Route, optional
        Routes planned ignoring the obstacles.
    background : {"flow", "plain"}
        The current speed with streamlines (:func:`plot_flow`) or only the land.
    geo : object, optional
        The geographic frame (``problem.geo``): a map.
    vmin, vmax : float, optional
        Colour range of the speed (share one between panels).
    labels : bool
        Name the obstacles.
    streamlines : bool
        Streamlines (True) or arrows (False) of the current.
    title : str, optional

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = new_axes(ax, grid)
    if background == "flow":
        plot_flow(flow, grid, t, ax=ax, colorbar=False, lighten=0.15, geo=geo, vmin=vmin, vmax=vmax,
                  streamlines=streamlines)
    elif background == "plain":
        plot_land(grid, ax=ax, geo=geo)
    else:
        raise ValueError(f"background = {background!r}: choose 'flow' or 'plain'")
    plot_obstacles(obstacles, t, ax=ax, labels=labels)
    routes = list(routes)
    if blind:
        _draw_routes_until(ax, list(blind), t, style="--", lw=1.0, markers=False, zorder=3.8,
                           colors=_colors(blind, routes))
    _draw_routes_until(ax, routes, t)
    frame(ax, grid)
    if title:
        ax.set_title(title, fontsize=9)
    return ax


def _layout(n: int, pairs: bool, geo, grid, width_of):
    """The panels' axes: pairs stacked (one row per panel) without ``geo``, else two columns."""
    aspect = (grid.y[1] - grid.y[0]) / width_of
    if geo is None:
        rows, cols = (2 * n if pairs else n), 1
        width = 11.0
        height = rows * (width * aspect + 0.45) + 0.8
    else:
        cols = 2 if (pairs or n > 1) else 1
        rows = n if pairs else -(-n // cols)
        # panels about 5.6 in wide once the shared colour bar has its share of the width
        width = 6.0 * cols + 1.0
        height = rows * (5.6 * aspect + 0.45) + 1.1
    fig, axes = plt.subplots(rows, cols, figsize=(width, height), squeeze=False, constrained_layout=True)
    for ax in axes.ravel()[(2 * n if pairs else n):]:
        ax.remove()
    return fig, list(axes.ravel()[:(2 * n if pairs else n)])


def plot_avoidance(flow, grid, routes, obstacles, times, blind=None, title=None, *, geo=None, axes=None,
                   panels=None, colorbar=True):
    """Fig. 11 of the paper: for each time, (a) the current speed with streamlines, the
    obstacles where they are then and the obstacle-aware routes so far; (b) the same routes
    (solid) with the obstacle-blind ones (dashed) on a plain background. Without ``geo`` the
    view is cropped to the part of the domain that the routes and obstacles use.

    Parameters
    ----------
    flow, grid, routes, obstacles : as for :func:`plot_avoidance_panel`.
    times : sequence of float
        One time (pair of panels) each.
    blind : sequence of Route, optional
        Routes planned ignoring the obstacles.
    title : str, optional
        Title of the figure.
    geo : object, optional
        The geographic frame (``problem.geo``): maps, dated panel titles, and by default one
        panel per time in the manner of the paper's Fig. 18, two columns.
    axes : sequence of matplotlib.axes.Axes, optional
        Axes to draw the panels into (``2 * len(times)`` with ``panels="pairs"``, else
        ``len(times)``), e.g. from a figure of the user's own; a new figure is made when None.
    panels : {"pairs", "single"}, optional
        Two panels per time as in Fig. 11 (the default without ``geo``), or one as in Fig. 18:
        the current, the obstacles and both kinds of route (the default with ``geo``).
    colorbar : bool
        One colour bar of the current speed for all the panels (they share its range).

    Returns
    -------
    matplotlib.figure.Figure
        The figure of the panels.
    """
    times = [float(t) for t in times]
    panels = panels or ("pairs" if geo is None else "single")
    if panels not in ("pairs", "single"):
        raise ValueError(f"panels = {panels!r}: choose 'pairs' or 'single'")
    pairs = panels == "pairs"
    routes, blind = list(routes), (list(blind) if blind else None)
    x0, x1 = _window(grid, routes + (blind or []), obstacles, times) if geo is None else grid.x
    need = 2 * len(times) if pairs else len(times)
    if axes is None:
        fig, axes = _layout(len(times), pairs, geo, grid, x1 - x0)
    else:
        axes = list(np.ravel(np.asarray(axes, dtype=object)))
        if len(axes) != need:
            raise ValueError(f"axes: {len(axes)} given, need {need} ({len(times)} times, panels={panels!r})")
        fig = axes[0].figure
    vmin, vmax = speed_range(flow, grid, times, geo)
    common = dict(geo=geo, vmin=vmin, vmax=vmax)
    for row, t in enumerate(times):
        when = L.when(t, geo)
        if pairs:
            ax = plot_avoidance_panel(flow, grid, routes, obstacles, t, ax=axes[2 * row], **common, title=(
                f"({row + 1}a) {when}: current speed and streamlines, obstacles, avoiding routes so far"))
            ax.set_xlim(x0, x1)
            ax = plot_avoidance_panel(flow, grid, routes, obstacles, t, ax=axes[2 * row + 1], blind=blind,
                                      background="plain", labels=(row == 0), **common, title=(
                f"({row + 1}b) {when}: avoiding (solid) and obstacle-blind (dashed) routes"))
            ax.set_xlim(x0, x1)
        else:
            ax = plot_avoidance_panel(flow, grid, routes, obstacles, t, ax=axes[row], blind=blind,
                                      labels=(row == 0), **common, title=f"({row + 1}) {when}")
            ax.set_xlim(x0, x1)
    mesh = next((c for ax in axes for c in (*ax.images, *ax.collections) if c.get_gid() == FLOW_GID),
                None)
    if colorbar and mesh is not None:
        units = "cm/s" if geo is not None else (speed_units(flow) or "flow units")
        fig.colorbar(mesh, ax=axes, shrink=0.3 if geo is None else 0.5, label=f"current speed ({units})")
    if geo is not None and routes:
        _legend(fig, routes, blind, geo)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


def _legend(fig, routes, blind, geo) -> None:
    from matplotlib.lines import Line2D

    from oceanreach.viz.routes import route_label

    handles = [Line2D([], [], color=route_color(k), lw=1.8, label=route_label(r, geo))
               for k, r in enumerate(routes)]
    if blind:
        handles.append(Line2D([], [], color="0.3", lw=1.0, ls="--", label="ignoring the obstacles"))
    handles += [Line2D([], [], marker="o", ms=7, mfc="white", mec="black", mew=1.5, ls="none", label="start"),
                Line2D([], [], marker="*", ms=10, mfc="0.5", mec="black", mew=0.6, ls="none", label="goal")]
    fig.legend(handles=handles, loc="outside lower center", ncol=min(len(handles), 3), fontsize=8,
               frameon=False)


def plot_wrapping(result, times, free=None, ax=None, title=None):
    """Fig. 1 of the paper: the reachability front among moving obstacles at several times
    (solid: the zero level of the kept level set φ(·, t)), the obstacle-free front (dotted,
    from ``free``) and the obstacles where they are at each time (one shade per time).

    ``result`` must come from a solve with moving obstacles (it keeps φ(x, t)).
    """
    if result.history is None:
        raise ValueError("plot_wrapping needs a solve with moving obstacles (it keeps φ(x, t))")
    grid = result.grid
    if ax is None:
        aspect = (grid.y[1] - grid.y[0]) / (grid.x[1] - grid.x[0])
        _, ax = plt.subplots(figsize=(9.0, 9.0 * aspect + 0.8), constrained_layout=True)
    plot_land(grid, ax=ax)
    shades = plt.get_cmap("viridis")(np.linspace(0.1, 0.85, len(times)))
    full = (slice(None), slice(None))
    for t, c in zip(times, shades, strict=True):
        phi = result.history.block(float(t), *full)
        ax.contour(grid.xc, grid.yc, np.where(np.isfinite(phi), phi, 1.0), [0.0], colors=[c],
                   linewidths=1.6, zorder=4)
        for ob in result.obstacles:
            xy = ob.outline(float(t))
            ax.fill(xy[:, 0], xy[:, 1], color=c, alpha=0.35, zorder=3)
            ax.plot(xy[:, 0], xy[:, 1], color=c, lw=0.8, zorder=3)
        if free is not None:
            for line in free.fronts([t])[0]:
                ax.plot(line[:, 0], line[:, 1], ":", color=c, lw=1.2, zorder=3.8)
        ax.plot([], [], color=c, lw=1.6, label=f"t = {t:.3g}")
    ax.plot(*result.start, marker="o", ms=7, mfc="white", mec="black", mew=1.5, zorder=5)
    ax.legend(loc="upper left", fontsize=8, title="front (solid), without the obstacle (dotted)",
              title_fontsize=8)
    frame(ax, grid)
    if title:
        ax.set_title(title, fontsize=10)
    return ax


@contextlib.contextmanager
def _partial(path: Path):
    # a temporary name beside ``path`` that keeps its suffix (the writers pick the format by it)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.{os.getpid()}.{secrets.token_hex(4)}.partial{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    except BaseException:
        with contextlib.suppress(FileNotFoundError):
            os.unlink(tmp)
        raise


def save_animation(path, flow, grid, routes, obstacles, t0, t1, *, blind=None, frames=60, fps=12,
                   title="routes among moving obstacles", fronts=(), geo=None):
    """An animation of the current, the obstacles and the vehicles from ``t0`` to ``t1``;
    with ``fronts`` (forward solves, ``ReachResult``), their reachability fronts at each frame.
    With ``geo`` (``problem.geo``) the frames are maps, titled with the date. The current's
    colour range is the same in every frame (one colour bar).

    ``path``: a file, or a list of files to write from the same frames (each frame is drawn
    once). GIF always (Pillow); the suffix ``.mp4`` uses ffmpeg when available. Written
    atomically. Returns the path written (the list, for a list).
    """
    from matplotlib import animation
    from matplotlib.cm import ScalarMappable
    from matplotlib.colors import Normalize

    from oceanreach.viz.style import cmocean, lightened

    paths = [Path(q) for q in path] if isinstance(path, list | tuple) else [Path(path)]
    ts = np.linspace(t0, t1, int(frames))
    routes, blind = list(routes), (list(blind) if blind else None)
    x0, x1 = _window(grid, routes + (blind or []), obstacles, ts) if geo is None else grid.x
    aspect = (grid.y[1] - grid.y[0]) / (x1 - x0)
    # the colour bar takes about 1.2 in of the width from the map
    fig, ax = plt.subplots(figsize=(10.0, 8.8 * aspect + 0.9), constrained_layout=True)
    vmin, vmax = speed_range(flow, grid, ts, geo)
    units = "cm/s" if geo is not None else (speed_units(flow) or "flow units")
    fig.colorbar(ScalarMappable(Normalize(vmin, vmax), lightened(cmocean.cm.speed, 0.15)), ax=ax,
                 shrink=0.8, label=f"current speed ({units})")

    def draw(k):
        ax.clear()
        t = ts[k]
        plot_avoidance_panel(flow, grid, routes, obstacles, t, ax=ax, blind=blind, geo=geo, vmin=vmin,
                             vmax=vmax, streamlines=False)
        for r in fronts:
            if r.t0 < t <= r.t_end:
                for line in r.fronts([t])[0]:
                    ax.plot(line[:, 0], line[:, 1], color="black", lw=0.6, alpha=0.8, zorder=3.5)
        ax.set_xlim(x0, x1)
        ax.set_title(f"{title}, {L.when(t, geo)}", fontsize=10)

    writers = [animation.FFMpegWriter(fps=fps) if q.suffix.lower() == ".mp4" else
               animation.PillowWriter(fps=fps) for q in paths]
    dpi = fig.dpi
    with contextlib.ExitStack() as stack:
        for q, writer in zip(paths, writers, strict=True):
            stack.enter_context(writer.saving(fig, stack.enter_context(_partial(q)), dpi))
        for k in range(len(ts)):  # each frame drawn once, grabbed by every writer
            draw(k)
            for writer in writers:
                writer.grab_frame()
    plt.close(fig)
    return paths if isinstance(path, list | tuple) else paths[0]

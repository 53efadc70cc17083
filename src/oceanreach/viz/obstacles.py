"""Figures of routes among moving obstacles (in the manner of the paper's Fig. 11), and their
animation."""

from __future__ import annotations

import contextlib
import os
import secrets
from pathlib import Path

import matplotlib.pyplot as plt
import numpy as np

from oceanreach.viz.plots import ROUTE_COLORS, _frame, _halo, plot_flow, plot_land, plot_obstacles

__all__ = ["plot_avoidance", "plot_wrapping", "save_animation"]


def _draw_routes_until(ax, routes, t, *, style="-", lw=1.8, markers=True, zorder=4.0):
    for k, r in enumerate(routes):
        color = ROUTE_COLORS[k % len(ROUTE_COLORS)]
        keep = r.t <= t
        if keep.sum() >= 1:
            xy = np.vstack([r.xy[keep], r.position_at(min(t, r.arrival_time))[None]])
            ax.plot(xy[:, 0], xy[:, 1], style, color=color, lw=lw, zorder=zorder,
                    path_effects=_halo(lw + 1.6) if style == "-" else None)
            if markers and t < r.arrival_time:
                ax.plot(*xy[-1], "o", ms=4, color=color, mec="black", mew=0.5, zorder=zorder + 0.5)
        if markers:
            ax.plot(*r.goal, marker="*", ms=10, mfc=color, mec="black", mew=0.6, ls="none",
                    zorder=5)
    if routes and markers:
        ax.plot(*routes[0].start, marker="o", ms=7, mfc="white", mec="black", mew=1.5, ls="none",
                zorder=5)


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


def plot_avoidance(flow, grid, routes, obstacles, times, blind=None, title=None):
    """Fig. 11 of the paper: for each time, (a) the current speed with streamlines, the
    obstacles where they are then and the obstacle-aware routes so far; (b) the same routes
    (solid) with the obstacle-blind ones (dashed) on a plain background. The view is cropped
    to the part of the domain that the routes and obstacles use.

    Returns the figure (two rows per time).
    """
    times = list(times)
    x0, x1 = _window(grid, list(routes) + list(blind or []), obstacles, times)
    aspect = (grid.y[1] - grid.y[0]) / (x1 - x0)
    width = 11.0
    height = 2 * len(times) * (width * aspect + 0.45) + 0.8
    fig, axes = plt.subplots(2 * len(times), 1, figsize=(width, height), squeeze=False,
                             constrained_layout=True)
    for row, t in enumerate(times):
        ax = axes[2 * row, 0]
        plot_flow(flow, grid, t, ax=ax, colorbar=False, lighten=0.15)
        plot_obstacles(obstacles, t, ax=ax, labels=False)
        _draw_routes_until(ax, routes, t)
        ax.set_xlim(x0, x1)
        ax.set_title(f"({row + 1}a) t = {t:.3g}: current speed and streamlines, obstacles, "
                     "avoiding routes so far", fontsize=9)
        ax = axes[2 * row + 1, 0]
        plot_land(grid, ax=ax)
        plot_obstacles(obstacles, t, ax=ax, labels=(row == 0))
        if blind is not None:
            _draw_routes_until(ax, blind, t, style="--", lw=1.0, markers=False, zorder=3.8)
        _draw_routes_until(ax, routes, t)
        _frame(ax, grid)
        ax.set_xlim(x0, x1)
        ax.set_title(f"({row + 1}b) t = {t:.3g}: avoiding (solid) and obstacle-blind (dashed) routes",
                     fontsize=9)
    mesh = next((c for c in axes[0, 0].collections if c.get_gid() == "oceanreach-flow-speed"), None)
    if mesh is not None:
        from oceanreach.viz.plots import _speed_units

        units = _speed_units(flow) or "flow units"
        fig.colorbar(mesh, ax=axes[:, 0].tolist(), shrink=0.3, label=f"current speed ({units})")
    if title:
        fig.suptitle(title, fontsize=11)
    return fig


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
    _frame(ax, grid)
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
                   title="routes among moving obstacles", fronts=()):
    """An animation of the current, the obstacles and the vehicles from ``t0`` to ``t1``;
    with ``fronts`` (forward solves, ``ReachResult``), their reachability fronts at each frame.

    GIF always (Pillow); the suffix ``.mp4`` uses ffmpeg when available. Written atomically.
    Returns the path written.
    """
    from matplotlib import animation

    path = Path(path)
    ts = np.linspace(t0, t1, int(frames))
    x0, x1 = _window(grid, list(routes) + list(blind or []), obstacles, ts)
    aspect = (grid.y[1] - grid.y[0]) / (x1 - x0)
    fig, ax = plt.subplots(figsize=(10.0, 10.0 * aspect + 0.8), constrained_layout=True)

    def draw(k):
        ax.clear()
        t = ts[k]
        plot_flow(flow, grid, t, ax=ax, colorbar=False, lighten=0.15, streamlines=False)
        plot_obstacles(obstacles, t, ax=ax, labels=False)
        for r in fronts:
            if r.t0 < t <= r.t_end:
                for line in r.fronts([t])[0]:
                    ax.plot(line[:, 0], line[:, 1], color="black", lw=0.6, alpha=0.8, zorder=3.5)
        if blind is not None:
            _draw_routes_until(ax, blind, t, style="--", lw=1.0, markers=False, zorder=3.8)
        _draw_routes_until(ax, routes, t)
        ax.set_xlim(x0, x1)
        ax.set_title(f"{title}, t = {t:.3g}", fontsize=10)
        return []

    anim = animation.FuncAnimation(fig, draw, frames=len(ts), blit=False)
    if path.suffix.lower() == ".mp4":
        writer = animation.FFMpegWriter(fps=fps)
    else:
        writer = animation.PillowWriter(fps=fps)
    with _partial(path) as tmp:
        anim.save(tmp, writer=writer)
    plt.close(fig)
    return path

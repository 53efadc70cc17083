"""What every figure shares: route colours, gids of the drawn artists, and the small helpers
that make an axes, frame it and give it a colour bar."""

from __future__ import annotations

import warnings

import matplotlib.patheffects as path_effects
import numpy as np
from matplotlib.colors import ListedColormap

with warnings.catch_warnings():
    # cmocean 3.0 builds its maps with ListedColormap(..., N=...), deprecated in matplotlib 3.11
    warnings.filterwarnings("ignore", message="Passing 'N' to ListedColormap",
                            category=DeprecationWarning)
    import cmocean  # noqa: F401  (re-exported for the plot modules)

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
ROUTE_GID = "oceanreach-route"
FRONT_GID = "oceanreach-fronts"
FLOW_GID = "oceanreach-flow-speed"


def route_color(k: int) -> str:
    """The colour of the ``k``-th route (vehicle) of a figure."""
    return ROUTE_COLORS[k % len(ROUTE_COLORS)]


def new_axes(ax, grid=None):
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


def frame(ax, grid) -> None:
    """Equal aspect, the grid's extent and x/y labels (none on a map with a graticule, whose
    ticks say longitude and latitude)."""
    from oceanreach.viz.geo import is_map

    ax.set_xlim(*grid.x)
    ax.set_ylim(*grid.y)
    ax.set_aspect("equal")
    if is_map(ax):
        return
    if not ax.get_xlabel():
        ax.set_xlabel("x")
    if not ax.get_ylabel():
        ax.set_ylabel("y")


def colorbar(ax, mappable, label: str):
    """A colour bar beside ``ax`` exactly as tall as the drawn axes (also at equal aspect)."""
    cax = ax.inset_axes([1.02, 0.0, 0.025, 1.0])
    cbar = ax.figure.colorbar(mappable, cax=cax)
    cbar.set_label(label)
    return cbar


def halo(width: float, color: str = "white", alpha: float = 0.9) -> list:
    """Path effects that outline a line or text in ``color`` so it reads on any background."""
    return [path_effects.Stroke(linewidth=width, foreground=color, alpha=alpha),
            path_effects.Normal()]


def lightened(cmap, amount: float):
    """``cmap`` mixed with white: ``amount`` 0 leaves it, 1 makes it white."""
    import matplotlib as mpl

    cmap = mpl.colormaps[cmap] if isinstance(cmap, str) else cmap
    amount = float(np.clip(amount, 0.0, 1.0))
    colors = cmap(np.linspace(0.0, 1.0, 256))
    colors[:, :3] = colors[:, :3] * (1.0 - amount) + amount
    return ListedColormap(colors, name=f"{cmap.name}_light")


def speed_units(flow) -> str | None:
    """The ``units`` (or ``speed_units``) attribute of a flow, or None."""
    for name in ("units", "speed_units"):
        units = getattr(flow, name, None)
        if isinstance(units, str) and units.strip():
            return units.strip()
    return None


def fit_extent(xy, grid, *, margin=0.12, aspect=None, min_size=None):
    """A view ``(x0, x1, y0, y1)`` around the points ``xy`` (N, 2): their bounding box grown by
    ``margin`` of its size on each side (at least ``min_size`` metres across, by default four
    cells), widened to ``aspect`` (height / width) when given, and kept inside the grid."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    xy = xy[np.all(np.isfinite(xy), axis=1)]
    if not len(xy):
        return (*grid.x, *grid.y)
    min_size = 4 * max(grid.dx, grid.dy) if min_size is None else float(min_size)
    lo, hi = xy.min(axis=0), xy.max(axis=0)
    size = np.maximum(hi - lo, min_size)
    mid = 0.5 * (lo + hi)
    half = 0.5 * size * (1 + 2 * margin)
    if aspect is not None:
        half = np.maximum(half, [half[1] / aspect, half[0] * aspect])
    out = []
    for (a, b), m, h in zip((grid.x, grid.y), mid, half, strict=True):
        h = min(h, 0.5 * (b - a))
        c = float(np.clip(m, a + h, b - h))
        out += [c - h, c + h]
    return tuple(out)

"""Matplotlib plots of flows, reachability fronts, arrival times and routes.

Every ``plot_*`` function takes ``ax=None`` (a new figure is made when it is None), draws into
the axes and returns them, so the plots compose::

    ax = plot_flow(flow, grid, t=0.0)
    plot_fronts(result, [1, 2, 3], ax=ax)
    plot_route(route, ax=ax)

Given ``geo=`` (the ``problem.geo`` of a geographic scenario), the same plots make a map: land
from the coastline polygons, a lon/lat graticule, a scale bar (:mod:`oceanreach.viz.geo`),
speeds in cm/s and times as dates or days (:mod:`oceanreach.viz.labels`).

:mod:`oceanreach.viz.plan` draws the usual composite and writes figures atomically. Only
this subpackage imports matplotlib; the core of :mod:`oceanreach` never imports it.
"""

from __future__ import annotations

import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.contour import ContourSet

from oceanreach.viz import labels as L
from oceanreach.viz import style as S
from oceanreach.viz.geo import coastline_of, decorate_map
from oceanreach.viz.routes import plot_obstacles, plot_route
from oceanreach.viz.style import (
    FLOW_GID,
    FRONT_GID,
    LAND_COLOR,
    ROUTE_COLORS,
    ROUTE_GID,
    cmocean,
    colorbar,
    frame,
    halo,
    lightened,
    new_axes,
    speed_units,
)

__all__ = [
    "ROUTE_COLORS",
    "plot_arrival_time",
    "plot_flow",
    "plot_fronts",
    "plot_land",
    "plot_obstacles",
    "plot_route",
    "speed_range",
]

# the names the other viz modules have imported from here
_ROUTE_GID, _FRONT_GID = ROUTE_GID, FRONT_GID
_axes, _frame, _colorbar, _halo, _fmt, _speed_units = new_axes, frame, colorbar, halo, L.fmt, speed_units


def _velocity(flow, grid, t):
    """``X, Y, u, v, invalid`` at the cell centres; ``invalid`` marks NaN currents and land."""
    X, Y = np.meshgrid(grid.xc, grid.yc)
    u, v = flow.velocity(X, Y, float(t))
    shape = (grid.ny, grid.nx)
    u = np.array(np.broadcast_to(np.asarray(u, dtype=float), shape))
    v = np.array(np.broadcast_to(np.asarray(v, dtype=float), shape))
    invalid = ~(np.isfinite(u) & np.isfinite(v)) | ~grid.water
    return X, Y, u, v, invalid


def _speed_scale(geo) -> tuple[float, str | None]:
    # geographic flows are in m/s; their maps show cm/s as the paper's do
    return (100.0, "cm/s") if geo is not None else (1.0, None)


def speed_range(flow, grid, times, geo=None) -> tuple[float, float]:
    """The colour range of the current speed over ``times``, in the units drawn (cm/s on maps).

    The smallest to the largest speed over the water; from 0 on geographic maps. A current of
    one speed everywhere (a uniform current) gets 0 to twice that speed rather than a
    degenerate range.
    """
    scale, _ = _speed_scale(geo)
    lo, hi = np.inf, -np.inf
    for t in np.atleast_1d(np.asarray(times, dtype=float)):
        _, _, u, v, invalid = _velocity(flow, grid, t)
        s = scale * np.hypot(u, v)[~invalid]
        if s.size:
            lo, hi = min(lo, float(s.min())), max(hi, float(s.max()))
    if not np.isfinite(hi):
        return 0.0, 1.0
    if hi - lo <= 1e-6 * max(abs(hi), abs(lo)):
        return 0.0, (2.0 * hi if hi > 0 else 1.0)
    return (0.0 if geo is not None else lo), hi


def _filled(a: np.ndarray, invalid: np.ndarray) -> np.ndarray:
    """``a`` with its invalid cells set to the nearest valid value (for colour under land)."""
    if not invalid.any() or invalid.all():
        return np.where(invalid, 0.0, a)
    from scipy.ndimage import distance_transform_edt

    idx = distance_transform_edt(invalid, return_distances=False, return_indices=True)
    return a[tuple(idx)]


def plot_land(grid, ax=None, color=LAND_COLOR, *, geo=None):
    """Draw the land: the grid's land cells in light grey, or on a map (``geo`` given) the
    coastline polygons with a graticule and a scale bar (:func:`~oceanreach.viz.geo.decorate_map`).

    Parameters
    ----------
    grid : oceanreach.Grid
        The planning grid; nothing is drawn when ``grid.land`` is None (and no ``geo``).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    color : color, optional
        Fill colour of the land cells.
    geo : object, optional
        The geographic frame (``problem.geo``) that makes the axes a map.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    ax = new_axes(ax, grid)
    if coastline_of(geo) is None and grid.land is not None and np.any(grid.land):
        land = np.ma.masked_where(~grid.land, np.ones(grid.land.shape))
        ax.pcolormesh(grid.xf, grid.yf, land, cmap=ListedColormap([color]), vmin=0, vmax=1,
                      shading="flat", zorder=2.5, rasterized=True)
    frame(ax, grid)
    if geo is not None:
        decorate_map(ax, geo, grid)
    return ax


def plot_flow(flow, grid, t, ax=None, streamlines=True, cmap=cmocean.cm.speed, colorbar=True,
              lighten=0.0, *, geo=None, vmin=None, vmax=None):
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
        ``speed_units``) attribute, or "(flow units)" when it has neither; "(cm/s)" on maps.
    lighten : float, optional
        Fraction (0 to 1) of white mixed into the colour map; a paler map lets lines drawn
        over it read better.
    geo : object, optional
        The geographic frame (``problem.geo``): the axes become a map (:func:`plot_land`), the
        speed (m/s) is drawn in cm/s and runs on under the coastline polygons.
    vmin, vmax : float, optional
        Colour range in the units drawn; by default :func:`speed_range` at ``t``.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into; the speed is an image (or, around land cells, a mesh) with gid
        ``"oceanreach-flow-speed"``.
    """
    ax = new_axes(ax, grid)
    if lighten:
        cmap = lightened(cmap, lighten)
    X, Y, u, v, invalid = _velocity(flow, grid, t)
    scale, units = _speed_scale(geo)
    lo, hi = speed_range(flow, grid, [t], geo) if vmin is None or vmax is None else (vmin, vmax)
    lo, hi = (lo if vmin is None else vmin), (hi if vmax is None else vmax)
    speed = scale * np.hypot(u, v)
    smooth = None
    if coastline_of(geo) is not None:
        # the polygons cover the land: colour runs on beneath them instead of stopping at the
        # cells, whose staircase would show wherever the coast cuts a cell
        smooth = _filled(speed, ~(np.isfinite(u) & np.isfinite(v)))
    elif np.any(invalid):
        mesh = ax.pcolormesh(grid.xf, grid.yf, np.ma.masked_where(invalid, speed), cmap=cmap,
                             vmin=lo, vmax=hi, shading="flat", zorder=1, rasterized=True)
    else:
        smooth = speed
    if smooth is not None:
        # smooth between the cell centres (bilinear), edge values out to the domain's edges: an
        # image, whose pixels are the cells of the uniform grid (a Gouraud-shaded mesh looks the
        # same and takes a second to draw on a grid of 500 × 500)
        mesh = ax.imshow(smooth, extent=(grid.x[0], grid.x[1], grid.y[0], grid.y[1]),
                         origin="lower", interpolation="bilinear", cmap=cmap, vmin=lo, vmax=hi,
                         aspect=ax.get_aspect(), zorder=1, rasterized=True)
    mesh.set_gid(FLOW_GID)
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
            keep = ~invalid[sl]
            ax.quiver(X[sl][keep], Y[sl][keep], u0[sl][keep], v0[sl][keep], color="0.15", zorder=1.5,
                      width=0.002, angles="xy", pivot="middle")
    plot_land(grid, ax=ax, geo=geo)
    if colorbar:
        units = units or speed_units(flow)
        S.colorbar(ax, mesh, f"current speed ({units})" if units else "current speed (flow units)")
    frame(ax, grid)
    return ax


# ---------------------------------------------------------------------------- fronts & arrival
def plot_fronts(result, times, ax=None, color="black", linewidth=0.8, labels=True, halo=True, *, geo=None):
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
        Label each front along the line: with its time (``t=2``), or on a map (``geo`` given)
        with the time since release (``1.5 d``, ``12 h``).
    halo : bool, optional
        Draw a thin white outline under the lines so they stay visible on dark backgrounds.
    geo : object, optional
        The geographic frame (``problem.geo``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into. The fronts are one :class:`~matplotlib.contour.ContourSet` whose
        ``levels`` are the times (gid ``"oceanreach-fronts"``).
    """
    ax = new_axes(ax, result.grid)
    times = np.unique(np.atleast_1d(np.asarray(times, dtype=float)))
    if times.size:
        lines = result.fronts(times)
        allsegs = [[np.asarray(seg, dtype=float) for seg in level if len(seg) >= 2]
                   for level in lines]
        cs = ContourSet(ax, times, allsegs, colors=[color], linewidths=linewidth, zorder=3)
        cs.set_gid(FRONT_GID)
        if halo:
            cs.set_path_effects(S.halo(linewidth + 1.6, alpha=0.75))
        if labels and any(allsegs):
            t0 = float(result.t0)
            texts = ax.clabel(cs, fmt=(lambda t: L.duration_short(t - t0)) if geo is not None
                              else (lambda t: f"t={L.fmt(t)}"), fontsize=8, inline=True, inline_spacing=2)
            for text in texts:
                text.set_color(color)
                if halo:
                    text.set_path_effects(S.halo(2.0, alpha=0.85))
    frame(ax, result.grid)
    return ax


def plot_arrival_time(result, ax=None, cmap=cmocean.cm.thermal, levels=20, colorbar=True, *, geo=None):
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
        Number of contour levels, or the levels themselves (days after release on maps).
    colorbar : bool, optional
        Add a colour bar labelled "arrival time" (with the flow's ``time_units`` if it has
        that attribute; in days after release on maps).
    geo : object, optional
        The geographic frame (``problem.geo``): a map, with the time in days after release.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    grid = result.grid
    ax = new_axes(ax, grid)
    T = np.asarray(result.arrival, dtype=float)
    if geo is not None:
        T = (T - float(result.t0)) / L.DAY
    if coastline_of(geo) is not None and grid.land is not None and np.isfinite(T).any():
        # as for the speed: colour runs on under the coastline polygons (land cells take the
        # nearest arrival time); water never reached stays blank
        T = np.where(grid.land, _filled(T, ~np.isfinite(T)), T)
    T = np.ma.masked_invalid(T)
    if T.count() >= 2 and np.ptp(T.compressed()) > 0:
        # values at the cell centres, the edge ones repeated out to the domain edges
        xe = np.concatenate([[grid.x[0]], grid.xc, [grid.x[1]]])
        ye = np.concatenate([[grid.y[0]], grid.yc, [grid.y[1]]])
        Te = np.ma.masked_invalid(np.pad(T.filled(np.nan), 1, mode="edge"))
        cs = ax.contourf(xe, ye, Te, levels=levels, cmap=cmap, zorder=1)
        if colorbar:
            if geo is not None:
                release = (f", {L.date_text(result.t0, geo)}" if L.start_date(geo) is not None else "")
                label = f"arrival time (days after release{release})"
            else:
                units = getattr(result.flow, "time_units", None)
                label = f"arrival time ({units})" if units else "arrival time"
            S.colorbar(ax, cs, label)
    ax.plot(*result.start, marker="o", ms=7, mfc="white", mec="black", ls="none", zorder=5)
    plot_land(grid, ax=ax, geo=geo)
    frame(ax, grid)
    return ax

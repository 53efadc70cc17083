"""Maps of geographic scenarios: coastline polygons, a lon/lat graticule and a scale bar.

A geographic scenario plans in metres of a local transverse Mercator projection
(:class:`oceanreach.geo.LocalProjection`). Its maps keep those metres as data coordinates, so
routes, fronts and obstacles draw as in any other figure; only the frame changes::

    ax = plot_flow(problem.flow, problem.grid, 0.0, geo=problem.geo)   # calls decorate_map
    plot_route(route, ax=ax, geo=problem.geo)

:func:`decorate_map` draws the land from the GSHHG polygons (grey, thin dark outline) rather than
the grid's mask, labels the axes with a graticule (meridians and parallels every 0.5°, 1°, 2° …
after the extent, ticks such as ``124°E`` and ``9°30'N``) and adds a scale bar in km.

``geo`` is anything with a ``projection`` and, optionally, ``region`` (a
:class:`~oceanreach.geo.GeoRegion`), ``coastline`` (a :class:`~oceanreach.geo.Coastline`) and
``start_date`` (``numpy.datetime64`` of t = 0): the ``problem.geo`` of a scenario.
"""

from __future__ import annotations

import numpy as np
from matplotlib.patches import PathPatch
from matplotlib.path import Path

__all__ = [
    "COASTLINE_GID",
    "GRATICULE_GID",
    "SCALE_BAR_GID",
    "decorate_map",
    "graticule",
    "graticule_step",
    "lat_label",
    "lon_label",
    "plot_coastline",
    "scale_bar",
    "set_view",
]

COASTLINE_GID = "oceanreach-coastline"
GRATICULE_GID = "oceanreach-graticule"
SCALE_BAR_GID = "oceanreach-scale-bar"
LAND_COLOR = "0.8"
COAST_COLOR = "0.25"

#: Graticule spacings in degrees; :func:`graticule_step` takes the finest with at most
#: ``_MAX_LINES`` lines across the view.
_STEPS = (1 / 12, 0.1, 0.25, 0.5, 1.0, 2.0, 5.0, 10.0, 15.0, 30.0)
_MAX_LINES = 7


def _axes(ax, extent=None):
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    ratio = 1.0 if extent is None else (extent[3] - extent[2]) / (extent[1] - extent[0])
    _, ax = plt.subplots(figsize=(9.0, float(np.clip(0.85 * 9.0 * ratio + 0.9, 3.0, 10.0))))
    return ax


def _has(ax, gid: str) -> bool:
    return any(a.get_gid() == gid for a in (*ax.lines, *ax.patches, *ax.artists))


# ---------------------------------------------------------------------------- land
_PATHS: dict = {}  # id(land) -> (land, path): Coastline.projected returns the same object per projection


def _land_path(land) -> Path:
    """One compound path of all the polygons of ``land`` (metres), holes included: exteriors
    counter-clockwise and interiors clockwise, so matplotlib's non-zero fill leaves lakes open."""
    hit = _PATHS.get(id(land))
    if hit is not None and hit[0] is land:
        return hit[1]
    if len(_PATHS) >= 8:
        _PATHS.clear()
    path = _compound_path(land)
    _PATHS[id(land)] = (land, path)
    return path


def _compound_path(land) -> Path:
    import shapely

    verts, codes = [], []
    for poly in shapely.get_parts(shapely.orient_polygons(land)):
        for ring in (poly.exterior, *poly.interiors):
            xy = np.asarray(ring.coords, dtype=float)
            if len(xy) < 4:
                continue
            c = np.full(len(xy), Path.LINETO, dtype=Path.code_type)
            c[0], c[-1] = Path.MOVETO, Path.CLOSEPOLY
            verts.append(xy)
            codes.append(c)
    if not verts:
        return Path(np.zeros((0, 2)))
    return Path(np.concatenate(verts), np.concatenate(codes))


def plot_coastline(coastline, projection=None, ax=None, *, facecolor=LAND_COLOR, edgecolor=COAST_COLOR,
                   linewidth=0.5):
    """Draw land from coastline polygons: grey fill with a thin dark outline.

    Parameters
    ----------
    coastline : oceanreach.geo.Coastline or shapely (Multi)Polygon
        GSHHG land polygons (drawn in ``projection``), or polygons already in metres.
    projection : oceanreach.geo.LocalProjection, optional
        Projection of the map; by default the coastline's region's own (the planning grid's).
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; a new figure is made when None.
    facecolor, edgecolor : color, optional
        Fill and outline colours.
    linewidth : float, optional
        Outline width in points.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into; the land is one :class:`~matplotlib.patches.PathPatch` with gid
        ``"oceanreach-coastline"``.
    """
    land = coastline.projected(projection) if hasattr(coastline, "projected") else coastline
    path = _land_path(land)
    ax = _axes(ax)
    xlim, ylim, auto = ax.get_xlim(), ax.get_ylim(), ax.get_autoscale_on()
    patch = PathPatch(path, facecolor=facecolor, edgecolor=edgecolor, linewidth=linewidth, zorder=2.5,
                      gid=COASTLINE_GID)
    # (add_patch would walk every segment of every coast for the data limits: a second for the
    # GSHHG polygons of an archipelago; the polygons' vertices give the same box)
    ax.add_artist(patch)
    if not auto:  # the land reaches beyond the map; keep the view
        ax.set_xlim(xlim)
        ax.set_ylim(ylim)
    elif len(path.vertices):
        v = path.vertices
        ax.update_datalim(np.array([v.min(axis=0), v.max(axis=0)]))
        ax.autoscale_view()
    return ax


# ---------------------------------------------------------------------------- graticule
def _dms(value: float, step: float) -> str:
    a = abs(float(value))
    minutes = round(a * 60.0) if step < 1.0 else round(a) * 60
    d, m = divmod(minutes, 60)
    return f"{d}°{m:02d}'" if m else f"{d}°"


def lon_label(lon: float, step: float = 1.0) -> str:
    """``124°E``, ``123°30'E``, ``75°W``, ``0°``, ``180°`` (minutes when ``step`` < 1°)."""
    lon = (float(lon) + 180.0) % 360.0 - 180.0
    text = _dms(lon, step)
    if text in ("0°", "180°"):
        return text
    return text + ("E" if lon > 0 else "W")


def lat_label(lat: float, step: float = 1.0) -> str:
    """``9°N``, ``9°30'N``, ``33°S``, ``0°`` (minutes when ``step`` < 1°)."""
    text = _dms(lat, step)
    return text if text == "0°" else text + ("N" if lat > 0 else "S")


def graticule_step(span: float) -> float:
    """The graticule spacing (degrees) for a view ``span`` degrees across: the finest of 5',
    0.1°, 0.25°, 0.5°, 1°, 2°, 5°, 10°, 15°, 30° giving at most seven lines (0.5° for a 3° box,
    1° for 6°, 2° for 13°)."""
    for step in _STEPS:
        if span / step <= _MAX_LINES:
            return step
    return _STEPS[-1]


def _outline(xlim, ylim, n: int = 65):
    s = np.linspace(0.0, 1.0, n)
    xs = xlim[0] + s * (xlim[1] - xlim[0])
    ys = ylim[0] + s * (ylim[1] - ylim[0])
    one = np.ones_like(s)
    return (np.concatenate([xs, xs, xlim[0] * one, xlim[1] * one]),
            np.concatenate([ylim[0] * one, ylim[1] * one, ys, ys]))


def _crossings(values, along, coord):
    """Where the lines ``coord == v`` (v in ``values``) cross an edge sampled at ``along``."""
    order = np.argsort(coord)
    coord, along = coord[order], along[order]
    keep = [(v, float(np.interp(v, coord, along))) for v in values if coord[0] <= v <= coord[-1]]
    return [k[0] for k in keep], [k[1] for k in keep]


def graticule(ax, projection, region=None, *, step=None, color="0.3", linewidth=0.4, labels=True):
    """Meridians and parallels over a projected map, with lon/lat tick labels.

    The lines cover the current view (the axes limits, in metres of ``projection``); the
    meridians are labelled where they cross the bottom edge (``124°E``), the parallels where
    they cross the left edge (``9°N``). Call it after the limits are set.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Axes to draw into; None makes a new figure over ``region``.
    projection : oceanreach.geo.LocalProjection
        Projection of the map.
    region : oceanreach.geo.GeoRegion, optional
        When given, the view is first set to the region's grid (:attr:`GeoRegion.extent`).
    step : float, optional
        Spacing in degrees; by default :func:`graticule_step` of the view's larger span.
    color, linewidth : optional
        Line colour and width (points); lines are dashed and drawn over land.
    labels : bool, optional
        Replace the axes' ticks with the lon/lat labels (and clear the "x"/"y" axis labels).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into; the lines have gid ``"oceanreach-graticule"``.
    """
    ax = _axes(ax, None if region is None else region.extent)
    if region is not None:
        x0, x1, y0, y1 = region.extent
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_aspect("equal")
    xlim, ylim = ax.get_xlim(), ax.get_ylim()
    lon, lat = projection.inverse(*_outline(xlim, ylim))
    west, east, south, north = lon.min(), lon.max(), lat.min(), lat.max()
    step = float(step) if step is not None else graticule_step(max(east - west, north - south))
    eps = 1e-9 * step
    lons = step * np.arange(np.ceil((west - eps) / step), np.floor((east + eps) / step) + 1)
    lats = step * np.arange(np.ceil((south - eps) / step), np.floor((north + eps) / step) + 1)
    # sample beyond the view so that the lines run off its edges
    s_lat = np.linspace(south - step, north + step, 120)
    s_lon = np.linspace(west - step, east + step, 120)
    style = dict(color=color, lw=linewidth, ls=(0, (3, 3)), alpha=0.7, zorder=2.6, gid=GRATICULE_GID,
                 scalex=False, scaley=False)
    for v in lons:
        ax.plot(*projection.forward(np.full_like(s_lat, v), np.clip(s_lat, -90, 90)), **style)
    for v in lats:
        ax.plot(*projection.forward(s_lon, np.full_like(s_lon, v)), **style)
    if labels:
        xs = np.linspace(*xlim, 401)
        blon, _ = projection.inverse(xs, np.full_like(xs, ylim[0]))
        tl, tx = _crossings(lons, xs, blon)
        ys = np.linspace(*ylim, 401)
        _, llat = projection.inverse(np.full_like(ys, xlim[0]), ys)
        ul, uy = _crossings(lats, ys, llat)
        ax.set_xticks(tx, [lon_label(v, step) for v in tl])
        ax.set_yticks(uy, [lat_label(v, step) for v in ul])
        ax.minorticks_off()
        ax.tick_params(labelsize=8, length=3)
        ax.set_xlabel("")
        ax.set_ylabel("")
    ax.set_xlim(xlim)
    ax.set_ylim(ylim)
    return ax


def km_axes(ax):
    """Tick labels in km (the data stay in metres) and axis labels ``x (km)``, ``y (km)``."""
    from matplotlib.ticker import FuncFormatter

    for axis in (ax.xaxis, ax.yaxis):
        axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v / 1e3:g}"))
    ax.set_xlabel("x (km)")
    ax.set_ylabel("y (km)")
    return ax


# ---------------------------------------------------------------------------- scale bar
def _round_length(km: float) -> float:
    """The largest of 1, 2, 5 times a power of ten no greater than ``km``."""
    exp = np.floor(np.log10(km))
    for m in (5.0, 2.0, 1.0):
        if m * 10.0**exp <= km * (1 + 1e-9):
            return float(m * 10.0**exp)
    return float(10.0**exp)


def scale_bar(ax, projection=None, *, length_km=None, loc="lower left", fontsize=8):
    """A scale bar of a round number of km, in a white box in a corner of the map.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        A map in metres (its limits set).
    projection : oceanreach.geo.LocalProjection, optional
        When given, the bar's map length is ``length_km`` times the projection's scale factor
        at the centre of the view, so that it measures ground distance (the correction is below
        0.1 % within 400 km of the central meridian); without, map metres are taken as ground.
    length_km : float, optional
        Length of the bar; by default the largest of 1, 2, 5 × 10ⁿ km not above a fifth of the
        view's width.
    loc : str, optional
        Corner (a matplotlib legend location such as ``"lower left"``).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into. The bar is an artist with gid ``"oceanreach-scale-bar"`` and the
        attributes ``length_km`` (ground) and ``length_m`` (map metres).
    """
    from matplotlib.font_manager import FontProperties
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    x0, x1 = ax.get_xlim()
    y0, y1 = ax.get_ylim()
    km = _round_length(0.2 * abs(x1 - x0) / 1e3) if length_km is None else float(length_km)
    k = 1.0
    if projection is not None:
        lon, lat = projection.inverse(0.5 * (x0 + x1), 0.5 * (y0 + y1))
        k = float(projection.scale_factor(lon, lat))
    size = km * 1e3 * k
    bar = AnchoredSizeBar(ax.transData, size, f"{km:g} km", loc, pad=0.35, borderpad=0.8, sep=3,
                          frameon=True, size_vertical=0.008 * abs(y1 - y0), color="black",
                          label_top=True, fontproperties=FontProperties(size=fontsize))
    bar.patch.set(facecolor="white", alpha=0.9, edgecolor="none")
    bar.set_gid(SCALE_BAR_GID)
    bar.set_zorder(6)
    bar.length_km, bar.length_m = km, size
    ax.add_artist(bar)
    return ax


# ---------------------------------------------------------------------------- the frame
_draw_graticule, _draw_scale_bar = graticule, scale_bar


def decorate_map(ax, geo, grid=None, *, coastline=True, graticule=True, scale_bar=True,
                 scale_bar_loc="lower left"):
    """Make ``ax`` a map of a geographic scenario: the grid's extent at equal aspect, land from
    the coastline polygons, a graticule (or km axes with ``graticule=False``) and a scale bar.

    Drawing twice into the same axes adds nothing (each decoration is looked up by its gid), so
    every plot function given ``geo=`` may call it.

    Parameters
    ----------
    ax : matplotlib.axes.Axes or None
        Axes to draw into; a new figure is made when None.
    geo : object
        The geographic frame, ``problem.geo`` (see the module notes).
    grid : oceanreach.Grid, optional
        Sets the view; by default the region's grid (``geo.region.extent``), else the limits
        already set.
    coastline, graticule, scale_bar : bool, optional
        Which decorations to draw; the coastline only when ``geo.coastline`` is not None.
    scale_bar_loc : str, optional
        Corner of the scale bar.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn into.
    """
    region = getattr(geo, "region", None)
    extent = (grid.x + grid.y) if grid is not None else (region.extent if region is not None else None)
    ax = _axes(ax, extent)
    if extent is not None:
        ax.set_xlim(extent[0], extent[1])
        ax.set_ylim(extent[2], extent[3])
    ax.set_aspect("equal")
    proj = geo.projection
    coast = getattr(geo, "coastline", None)
    if coastline and coast is not None and not _has(ax, COASTLINE_GID):
        plot_coastline(coast, proj, ax=ax)
    if graticule and not _has(ax, GRATICULE_GID):
        _draw_graticule(ax, proj)
    elif not graticule:
        km_axes(ax)
    if scale_bar and not _has(ax, SCALE_BAR_GID):
        _draw_scale_bar(ax, proj, loc=scale_bar_loc)
    return ax


def is_map(ax) -> bool:
    """True when ``ax`` carries a graticule (so "x"/"y" axis labels do not belong)."""
    return _has(ax, GRATICULE_GID)


def coastline_of(geo):
    """``geo.coastline``, or None (no geo, or a geographic scenario without coastline)."""
    return None if geo is None else getattr(geo, "coastline", None)


def set_view(ax, geo, extent):
    """Zoom a map to ``extent = (x0, x1, y0, y1)`` (metres) and redraw its graticule and scale
    bar for the new view (their spacing and length depend on it). Call it last: a later plot
    given the grid resets the limits to the grid's.

    Returns
    -------
    matplotlib.axes.Axes
        ``ax``.
    """
    had_graticule, had_bar = _has(ax, GRATICULE_GID), _has(ax, SCALE_BAR_GID)
    for artist in [*ax.lines, *ax.artists]:
        if artist.get_gid() in (GRATICULE_GID, SCALE_BAR_GID):
            artist.remove()
    ax.set_xlim(extent[0], extent[1])
    ax.set_ylim(extent[2], extent[3])
    if had_graticule:
        _draw_graticule(ax, geo.projection)
    if had_bar:
        _draw_scale_bar(ax, geo.projection)
    return ax

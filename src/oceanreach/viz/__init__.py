"""Plots of flows, reachability fronts, arrival times and routes (matplotlib).

Import it explicitly (``from oceanreach import viz``); the core package never imports it, so
planning works without a plotting backend.

Every ``plot_*`` function takes ``ax=None`` and returns the axes it drew into, so they compose;
:func:`plot_avoidance` and :func:`plot_formation` make multi-panel figures (and return the
figure) from panels that also exist alone (:func:`plot_avoidance_panel`,
:func:`plot_formation_map`) and take ``axes=`` to draw into a figure of the user's own. Given
``geo=`` (the ``problem.geo`` of a geographic scenario) the maps get coastline polygons, a lon/lat
graticule, a scale bar, speeds in cm/s and dates (:mod:`oceanreach.viz.geo`).
"""

from oceanreach.viz.formation import plot_formation, plot_formation_map
from oceanreach.viz.geo import decorate_map, graticule, plot_coastline, scale_bar, set_view
from oceanreach.viz.obstacles import plot_avoidance, plot_avoidance_panel, plot_wrapping, save_animation
from oceanreach.viz.plan import plot_plan, save_figure
from oceanreach.viz.plots import (
    ROUTE_COLORS,
    plot_arrival_time,
    plot_flow,
    plot_fronts,
    plot_land,
    plot_obstacles,
    plot_route,
)

__all__ = [
    "ROUTE_COLORS",
    "decorate_map",
    "graticule",
    "plot_arrival_time",
    "plot_avoidance",
    "plot_avoidance_panel",
    "plot_coastline",
    "plot_flow",
    "plot_formation",
    "plot_formation_map",
    "plot_fronts",
    "plot_land",
    "plot_obstacles",
    "plot_plan",
    "plot_route",
    "plot_wrapping",
    "save_animation",
    "save_figure",
    "scale_bar",
    "set_view",
]

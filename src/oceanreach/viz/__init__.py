"""Plots of flows, reachability fronts, arrival times and routes (matplotlib).

Import it explicitly (``from oceanreach import viz``); the core package never imports it, so
planning works without a plotting backend.
"""

from oceanreach.viz.formation import plot_formation
from oceanreach.viz.obstacles import plot_avoidance, plot_wrapping, save_animation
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
    "plot_arrival_time",
    "plot_avoidance",
    "plot_flow",
    "plot_formation",
    "plot_fronts",
    "plot_land",
    "plot_obstacles",
    "plot_plan",
    "plot_route",
    "plot_wrapping",
    "save_animation",
    "save_figure",
]

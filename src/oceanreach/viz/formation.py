"""Figures of formation control (in the manner of the paper's Figs. 6–9 and 16–17)."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from oceanreach.viz.plots import ROUTE_COLORS, _frame, _halo, plot_flow

__all__ = ["plot_formation"]


def plot_formation(result, flow, grid, t_flow=None, title=None):
    """Three panels: (a) the group's routes over the current speed at release, with the
    polygon at every optimisation time (the chosen points as stars); (b) the score γ(t) along
    the mission with the optimisation times marked; (c) the smallest, mean and largest side.
    Returns the figure."""
    fig = plt.figure(figsize=(12.5, 6.2), constrained_layout=True)
    gs = fig.add_gridspec(2, 2, width_ratios=[1.15, 1.0])
    ax = fig.add_subplot(gs[:, 0])
    t0 = result.leader.t0 if t_flow is None else t_flow
    plot_flow(flow, grid, t0, ax=ax, lighten=0.25)
    for k, r in enumerate(result.routes):
        c = ROUTE_COLORS[k % len(ROUTE_COLORS)]
        ax.plot(r.xy[:, 0], r.xy[:, 1], color=c, lw=1.6, zorder=4, path_effects=_halo(3.0),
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
    _frame(ax, grid)
    ax.set_title("(a) routes over the current speed at release; followers' fronts (dots) and "
                 "polygons at the optimisation times", fontsize=9)
    bx = fig.add_subplot(gs[0, 1])
    bx.plot(result.t, result.gamma, color="black", lw=1.2)
    for o in result.optimisations:
        bx.axvline(o.t, color="tab:red", lw=0.6, alpha=0.6)
    bx.set_xlabel("time")
    bx.set_ylabel("γ")
    bx.set_title(f"(b) coordination score γ(t): mean {result.gamma_mean:.3f}, max "
                 f"{result.gamma_max:.3f} (red: optimisations)", fontsize=9)
    cx = fig.add_subplot(gs[1, 1])
    s = result.sides
    cx.plot(result.t, s.mean(axis=1), color="black", lw=1.2, label="mean side")
    cx.plot(result.t, s.min(axis=1), color="0.55", lw=1.0, label="shortest / longest side")
    cx.plot(result.t, s.max(axis=1), color="0.55", lw=1.0)
    cx.set_xlabel("time")
    cx.set_ylabel("side length")
    cx.legend(fontsize=8)
    cx.set_title("(c) the polygon's sides over time", fontsize=9)
    if title:
        fig.suptitle(title, fontsize=11)
    return fig

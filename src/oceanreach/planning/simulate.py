"""Open-loop re-simulation of a route's heading schedule in the flow (Eq. 1)."""

from __future__ import annotations

import itertools

import numpy as np
from scipy.integrate import solve_ivp

from oceanreach.errors import FlowError
from oceanreach.flows.base import Flow
from oceanreach.planning.route import Route

__all__ = ["miss_distance", "simulate"]


def simulate(route: Route, flow: Flow, *, rtol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """Integrate ``dX/dt = F(t) ĥ(t) + V(X, t)`` from the start with the route's headings
    (and its speed schedule, when it has one).

    Uses an adaptive 8th-order Dormand–Prince integrator (DOP853). Returns ``(t, xy)`` at the
    route's times (a route of one point, start = goal, is that point).
    """
    if route.t.size == 1:
        return route.t.copy(), np.asarray(route.xy, dtype=float).copy()
    scale = max(float(np.ptp(route.xy[:, 0])), float(np.ptp(route.xy[:, 1])), 1e-12)
    # a speed schedule changes the right-hand side by jumps: the integrator restarts at each
    # change of speed
    cuts = [0, route.t.size - 1]
    if route.speeds is not None:
        sp = np.asarray(route.speeds, dtype=float)
        cuts = [0, *(np.flatnonzero(sp[1:-1] != sp[:-2]) + 1), route.t.size - 1]
    ts, xys = [route.t[:1]], [np.asarray(route.start, dtype=float)[None]]
    for a, b in itertools.pairwise(cuts):
        F = float(route.speed if route.speeds is None else route.speeds[a])

        def rhs(t, q, F=F):
            h = route.heading_at(t)
            u, v = flow.velocity_at(q[0], q[1], t)
            return [F * np.cos(h) + u, F * np.sin(h) + v]

        sol = solve_ivp(rhs, (route.t[a], route.t[b]), list(xys[-1][-1]), method="DOP853",
                        t_eval=route.t[a:b + 1], rtol=rtol, atol=rtol * scale, max_step=np.inf)
        ts.append(sol.t[1:])
        xys.append(sol.y.T[1:])
        if sol.t.size < b + 1 - a:  # the integrator gave up
            break
    return np.concatenate(ts), np.concatenate(xys)


def miss_distance(route: Route, flow: Flow) -> float:
    """Distance from the goal at the arrival time of the open-loop re-simulated vehicle.

    ``inf`` when the current carries the open-loop vehicle out of the flow's domain first (in
    strong strain small heading errors grow fast: the planned route itself stays valid).
    """
    try:
        t, xy = simulate(route, flow)
    except FlowError:
        return float("inf")
    if t.size < route.t.size:  # the integrator gave up before the arrival time
        return float("inf")
    return float(np.hypot(*(xy[-1] - np.asarray(route.goal))))

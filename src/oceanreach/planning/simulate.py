"""Open-loop re-simulation of a route's heading schedule in the flow (Eq. 1)."""

from __future__ import annotations

import numpy as np
from scipy.integrate import solve_ivp

from oceanreach.errors import FlowError
from oceanreach.flows.base import Flow
from oceanreach.planning.route import Route

__all__ = ["miss_distance", "simulate"]


def simulate(route: Route, flow: Flow, *, rtol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """Integrate ``dX/dt = F ĥ(t) + V(X, t)`` from the start with the route's headings.

    Uses an adaptive 8th-order Dormand–Prince integrator (DOP853). Returns ``(t, xy)`` at the
    route's times.
    """
    scale = max(float(np.ptp(route.xy[:, 0])), float(np.ptp(route.xy[:, 1])), 1e-12)

    def rhs(t, q):
        h = route.heading_at(t)
        u, v = flow.velocity_at(q[0], q[1], t)
        return [route.speed * np.cos(h) + u, route.speed * np.sin(h) + v]

    sol = solve_ivp(rhs, (route.t[0], route.t[-1]), list(route.start), method="DOP853",
                    t_eval=route.t, rtol=rtol, atol=rtol * scale, max_step=np.inf)
    return sol.t, sol.y.T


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

"""The local baseline of Appendix B: a virtual centre of mass and a predictor–corrector.

The centre C of the pattern gets its time-optimal route and headings ĥ_C(t) (the core
planner). Each vehicle should be at ``X_C(t) + o_k`` (the pattern's offsets, fixed in size and
orientation). Per step of length Δt, each vehicle first moves with C's heading (predictor,
Eq. 1 with F and ĥ_C); the miss of the predicted position from the desired one then turns its
heading (corrector): the heading whose full-speed motion through the water, with the current
at the vehicle, best reaches the desired position in Δt, and Eq. (1) is integrated again
with it (RK2). The scheme is local: where the vehicles meet very different currents it cannot
keep the pattern (the paper's point, and what :func:`oceanreach.formation.plan_formation`
avoids by searching the reachable sets).
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from oceanreach.errors import InvalidInput
from oceanreach.formation.control import FormationResult
from oceanreach.formation.scores import RegularPolygon
from oceanreach.planning.plan import plan
from oceanreach.planning.route import Route

__all__ = ["local_formation"]


def _velocity(flow, grid, p, t):
    x = min(max(p[0], grid.x[0]), grid.x[1])
    y = min(max(p[1], grid.y[0]), grid.y[1])
    u, v = flow.velocity(np.array([x]), np.array([y]), t)
    return np.array([float(np.asarray(u).ravel()[0]), float(np.asarray(v).ravel()[0])])


def local_formation(flow, grid, *, starts, goal, speed, t0: float = 0.0, score=None, steps_per_cell=2,
                    settings=None, obstacles=()) -> FormationResult:
    """Appendix B's predictor–corrector formation control.

    ``starts``: the vehicles' start points (the first is reported as the "leader" for
    comparison with :func:`plan_formation`; all are followers of the virtual centre); the
    centre starts at their centroid and goes to ``goal``; offsets are the starts' offsets from
    the centroid. Δt is the time to cross ``1/steps_per_cell`` of a cell at F + max|V|.
    """
    starts = [grid.check_point(f"starts[{k}]", p) for k, p in enumerate(starts)]
    if len(starts) < 2:
        raise InvalidInput("starts: need at least two vehicles")
    F = float(speed)
    if not (np.isfinite(F) and F > 0):
        raise InvalidInput(f"speed = {speed!r}: the vehicle speed must be a finite number > 0")
    S = np.array(starts, dtype=float)
    c0 = S.mean(axis=0)
    offsets = S - c0
    score = RegularPolygon() if score is None else score
    centre = plan(flow, grid, start=tuple(c0), goal=goal, speed=F, t0=t0, settings=settings,
                  obstacles=obstacles, name="centre", simulate=False)
    vmax = flow.max_speed(t0, centre.arrival_time) or 0.0
    dt = min(grid.dx, grid.dy) / steps_per_cell / (F + vmax)
    n = max(int(np.ceil((centre.arrival_time - t0) / dt)), 1)
    ts = np.linspace(t0, centre.arrival_time, n + 1)
    dt = ts[1] - ts[0]
    X = S.copy()
    xy = np.zeros((n + 1, len(starts), 2))
    hd = np.zeros((n + 1, len(starts)))
    xy[0] = X
    for j in range(n):
        t = ts[j]
        hc = float(centre.heading_at(t))
        target = centre.position_at(ts[j + 1]) + offsets
        for k in range(len(starts)):
            V = _velocity(flow, grid, X[k], t)
            guess = X[k] + dt * (F * np.array([np.cos(hc), np.sin(hc)]) + V)  # predictor
            need = (target[k] - X[k]) / dt - V  # through-water velocity that would hit the target
            if np.hypot(*(target[k] - guess)) > 1e-3 * F * dt and np.hypot(*need) > 0:
                h = float(np.arctan2(need[1], need[0]))  # corrector: full speed towards it
            else:
                h = hc  # the predictor lands on the desired position: keep C's heading
            e = F * np.array([np.cos(h), np.sin(h)])
            mid = X[k] + 0.5 * dt * (e + V)
            X[k] = X[k] + dt * (e + _velocity(flow, grid, mid, t + 0.5 * dt))
            X[k] = [min(max(X[k][0], grid.x[0]), grid.x[1]), min(max(X[k][1], grid.y[0]), grid.y[1])]
            hd[j, k] = h
        xy[j + 1] = X
    hd[-1] = hd[-2]
    routes = [Route(t=ts, xy=xy[:, k].copy(), heading=hd[:, k].copy(), speed=F, start=tuple(S[k]),
                    goal=tuple(map(float, xy[-1, k])), t0=t0, arrival_time=float(ts[-1]),
                    name="leader" if k == 0 else f"follower-{k}") for k in range(len(starts))]
    gamma = np.asarray(score(xy), dtype=float)
    sides = np.linalg.norm(np.roll(xy, -1, axis=1) - xy, axis=-1)
    leader = replace(routes[0], info={"centre": centre})
    return FormationResult(leader=leader, followers=routes[1:], optimisations=[], score=score,
                           t=ts, gamma=gamma, sides=sides, events=[])

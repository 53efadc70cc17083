"""The fractional steps (Eq. A.1–A.3), one compiled call per step.

Step k of Appendix A maps the level set ``P_k`` at ``t_k`` to
``P_{k+1} = N(Δt_k/2) A(Δt_k) N(Δt_k/2) P_k``: half a step of normal motion, a step of
advection with the flow at ``t_k + Δt_k/2``, half a step of normal motion. The second half step
of step k and the first of step k+1 are consecutive normal motions, so they are done as one,
``N(Δt_k/2 + Δt_{k+1}/2)``: the solver evolves ``Q_k = N(Δt_k/2) P_k`` by

    R_k = A(Δt_k) Q_k,      Q_{k+1} = N(Δt_k/2 + Δt_{k+1}/2) R_k,

two substeps a step instead of three, each by the SSP Runge–Kutta stages of the settings. The
level set at the time levels, needed only where the front is recorded, is
``P_{k+1} = N(Δt_k/2) R_k = R_k + θ (Q_{k+1} − R_k)``, θ = Δt_k / (Δt_k + Δt_{k+1}): normal
motion changes a distance function linearly in time. After the substeps the call records the
arrival times of the cells the front crossed, the goals' level-set values, and the smallest
``|φ|`` on the band's edge (the rebuild criterion). One call per step keeps the interpreter out
of the loop.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset import kernels as K
from oceanreach.levelset import obstacles as O

__all__ = ["NORMAL_KIND", "advance", "first_half_step"]

#: scheme name → the integer the compiled step dispatches on
NORMAL_KIND = {"godunov1": 1, "eno2": 2, "weno5": 5}

_jit = nb.njit(cache=True, fastmath=K.FASTMATH, nogil=True)


@_jit
def _free(a, b, c):
    # a buffer that is none of a, b, c (there are four)
    for q in range(4):
        if q != a and q != b and q != c:
            return q
    return -1


@_jit
def _normal_substep(kind, buffers, inp, keep, spans, h, speed, idx, idy, stage_a, stage_b, frozen,
                    frozen_info, wall, wall_codes, frac, uf, vf):
    # ``wall``: the band's cells whose stencil meets the coast (kernels.normal_wall);
    # ``frozen``: cells inside obstacles, where the normal speed is zero (Eq. 10)
    src = inp
    for s in range(stage_a.shape[0]):
        dst = _free(keep, inp, src)
        if kind == 1:
            K.normal_godunov1(buffers[src], buffers[inp], buffers[dst], spans, h, speed, idx, idy,
                              stage_a[s], stage_b[s])
        elif kind == 2:
            K.normal_eno2(buffers[src], buffers[inp], buffers[dst], spans, h, speed, idx, idy,
                          stage_a[s], stage_b[s])
        else:
            K.normal_weno5(buffers[src], buffers[inp], buffers[dst], spans, h, speed, idx, idy,
                           stage_a[s], stage_b[s])
        if wall.shape[0] > 0:
            K.normal_wall(kind, buffers[src], buffers[inp], buffers[dst], wall, wall_codes, frac, h,
                          speed, idx, idy, stage_a[s], stage_b[s], uf, vf)
        if frozen.shape[0] > 0:
            O.freeze_cells(buffers[src], buffers[inp], buffers[dst], frozen, frozen_info, stage_a[s],
                           stage_b[s])
        src = dst
    return src


@_jit
def _advection_substep(buffers, inp, keep, spans, h, uf, vf, idx, idy, stage_a, stage_b, carried,
                       carried_vel, wall, wall_codes, frac):
    # ``carried``: cells inside obstacles, advected with the obstacle's velocity (Eq. 11)
    src = inp
    for s in range(stage_a.shape[0]):
        dst = _free(keep, inp, src)
        K.advect_mc(buffers[src], buffers[inp], buffers[dst], spans, h, uf, vf, idx, idy,
                    stage_a[s], stage_b[s])
        if wall.shape[0] > 0:
            K.advect_wall(buffers[src], buffers[inp], buffers[dst], wall, wall_codes, frac, h, uf,
                          vf, idx, idy, stage_a[s], stage_b[s])
        if carried.shape[0] > 0:
            O.advect_cells(buffers[src], buffers[inp], buffers[dst], carried, carried_vel, h, idx,
                           idy, stage_a[s], stage_b[s])
        src = dst
    return src


@_jit
def first_half_step(buffers, cur, spans, dt, speed, dx, dy, kind, stage_a, stage_b, frozen,
                    frozen_info, wall, wall_codes, frac, uf, vf):
    """``Q_0 = N(Δt_0/2) P_0``: the first half step of normal motion; returns the buffer."""
    return _normal_substep(kind, buffers, cur, cur, spans, 0.5 * dt, speed, 1.0 / dx, 1.0 / dy,
                           stage_a, stage_b, frozen, frozen_info, wall, wall_codes, frac, uf, vf)


@_jit
def advance(buffers, cur, level, spans, edges, uf, vf, stack_u, stack_v, slots, weights, arrival,
            goals, goal_phi, goal_time, geom, t, dt, dt_next, speed, kind, stage_a, stage_b,
            carried, carried_vel, frozen, frozen_info, wall, wall_codes, frac, goal_weights):
    """Advance ``Q = buffers[cur]`` by a step ``dt`` (the next one being ``dt_next``) and the
    level set at the time levels, ``level``, from ``t`` to ``t + dt``.

    Obstacles: ``carried`` (n, 2) and ``carried_vel`` (n, 3) are the band cells inside
    obstacles at ``t + dt/2`` with their obstacle's velocity and least level-set value
    (advection, Eq. 11); ``frozen`` and ``frozen_info`` those at ``t + dt`` (normal motion,
    Eq. 10; their arrival is not recorded while they are covered).

    Returns ``(new cur, min |φ| on the band's edge)``. ``geom = (x0, y0, dx, dy, nx, ny)``;
    ``goal_phi`` and ``goal_time`` (NaN until reached) are updated in place, ``arrival`` too.
    """
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    idx = 1.0 / dx
    idy = 1.0 / dy
    K.interpolate_faces(stack_u, stack_v, slots, weights, uf, vf, spans)
    r = _advection_substep(buffers, cur, cur, spans, dt, uf, vf, idx, idy, stage_a, stage_b,
                           carried, carried_vel, wall, wall_codes, frac)
    q = _normal_substep(kind, buffers, r, r, spans, 0.5 * (dt + dt_next), speed, idx, idy,
                        stage_a, stage_b, frozen, frozen_info, wall, wall_codes, frac, uf, vf)
    theta = dt / (dt + dt_next) if dt + dt_next > 0.0 else 1.0
    if frozen.shape[0] > 0:
        O.hold_arrival(arrival, frozen, -np.inf)
    K.record_arrival(level, buffers[r], buffers[q], theta, arrival, spans, t, dt)
    if frozen.shape[0] > 0:
        O.hold_arrival(arrival, frozen, np.nan)
    for k in range(goals.shape[0]):
        if not np.isnan(goal_time[k]):
            continue
        new = K.bilinear_padded(level, goals[k, 0], goals[k, 1], x0, y0, dx, dy, nx, ny,
                                goal_weights[k])
        old = goal_phi[k]
        if new <= 0.0:
            goal_time[k] = t + dt * (old / (old - new) if old > 0.0 else 0.0)
        goal_phi[k] = new
    emin = K.min_abs_at(buffers[q], edges) if edges.shape[0] > 0 else np.inf
    return q, emin

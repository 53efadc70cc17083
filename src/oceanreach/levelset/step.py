"""One fractional step (Eq. A.1–A.3) as a single compiled call.

Half a step of normal motion, a full step of advection with the flow at ``t + Δt/2``, half a
step of normal motion, each by the SSP Runge–Kutta stages of the settings; then the arrival
times of the cells the front crossed, the goals' level-set values, and the smallest ``|φ|`` on
the band's edge (the rebuild criterion). One call per step keeps the interpreter out of the
loop: the step's dozen kernels would otherwise cost tens of microseconds of calls.
"""

from __future__ import annotations

import numba as nb
import numpy as np

from oceanreach.levelset import kernels as K

__all__ = ["NORMAL_KIND", "advance"]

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
def _normal_substep(kind, buffers, inp, keep, spans, h, speed, idx, idy, stage_a, stage_b):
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
        src = dst
    return src


@_jit
def _advection_substep(buffers, inp, keep, spans, h, uf, vf, idx, idy, stage_a, stage_b):
    src = inp
    for s in range(stage_a.shape[0]):
        dst = _free(keep, inp, src)
        K.advect_mc(buffers[src], buffers[inp], buffers[dst], spans, h, uf, vf, idx, idy,
                    stage_a[s], stage_b[s])
        src = dst
    return src


@_jit
def advance(buffers, cur, spans, edges, uf, vf, stack_u, stack_v, slots, weights, arrival,
            goals, goal_phi, goal_time, geom, t, dt, speed, kind, stage_a, stage_b):
    """Advance ``buffers[cur]`` from ``t`` to ``t + dt``; returns ``(new cur, min |φ| on edges)``.

    ``geom = (x0, y0, dx, dy, nx, ny)``; ``goal_phi`` and ``goal_time`` (NaN until reached) are
    updated in place, ``arrival`` too.
    """
    x0, y0, dx, dy = geom[0], geom[1], geom[2], geom[3]
    nx, ny = int(geom[4]), int(geom[5])
    idx = 1.0 / dx
    idy = 1.0 / dy
    K.interpolate_faces(stack_u, stack_v, slots, weights, uf, vf, spans)
    p = _normal_substep(kind, buffers, cur, cur, spans, 0.5 * dt, speed, idx, idy, stage_a, stage_b)
    p = _advection_substep(buffers, p, cur, spans, dt, uf, vf, idx, idy, stage_a, stage_b)
    p = _normal_substep(kind, buffers, p, cur, spans, 0.5 * dt, speed, idx, idy, stage_a, stage_b)
    K.record_arrival(buffers[cur], buffers[p], arrival, spans, t, dt)
    for k in range(goals.shape[0]):
        if not np.isnan(goal_time[k]):
            continue
        new = K.bilinear_padded(buffers[p], goals[k, 0], goals[k, 1], x0, y0, dx, dy, nx, ny)
        old = goal_phi[k]
        if new <= 0.0:
            goal_time[k] = t + dt * (old / (old - new) if old > 0.0 else 0.0)
        goal_phi[k] = new
    emin = K.min_abs_at(buffers[p], edges) if edges.shape[0] > 0 else np.inf
    return p, emin

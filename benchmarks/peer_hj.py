"""Peer benchmark: the double-gyre forward reachability problem solved with ``hj_reachability``.

This module is independent of ``oceanreach`` (it does not import it); it is meant as an outside
reference for arrival times and for cost per cell per time step.

Problem
-------
Domain ``[0, 2] x [0, 1]``; the kinematic double gyre of Shadden, Lekien & Marsden (2005)::

    psi = A sin(pi f(x, t)) sin(pi y),  f = a x^2 + b x,
    a = eps sin(omega t),  b = 1 - 2 eps sin(omega t),
    u = -dpsi/dy = -pi A sin(pi f) cos(pi y),
    v =  dpsi/dx =  pi A cos(pi f) sin(pi y) (2 a x + b).

Vehicle ``dX/dt = V(X, t) + F u_ctrl`` with ``|u_ctrl| <= 1`` and ``F = speed``.  The forward
reachable set is the zero sub-level set of ``phi`` solving

    phi_t + F |grad phi| + V . grad phi = 0.

Mapping onto hj_reachability
----------------------------
``hj_reachability`` integrates ``phi_t + H(x, t, grad phi) = 0`` with
``H = grad phi . f(x, u*, d*, t)`` (for increasing times).  With ``f = V(x, t) + F u`` and
``u`` in the unit ball, ``control_mode="max"`` gives ``u* = grad phi / |grad phi|`` and hence
``H = V . grad phi + F |grad phi|`` -- exactly the equation above.  (``"min"`` would give
``V . grad phi - F |grad phi|``, i.e. a set that *shrinks* at speed F; checked in still water.)
The disturbance is a zero box with a zero Jacobian.  Settings: ``hj.SolverSettings()`` (WENO5,
TVD-RK3, global Lax-Friedrichs, CFL 0.75 by default), time step chosen by the library each step
from the CFL bound ``dt = CFL / max_x sum_i alpha_i(x) / dx_i``, ``alpha_i = |V_i| + F``.

Initial condition (finite start disc)
-------------------------------------
A point start (``phi = |x - start|``) never becomes negative on the grid, so the solve starts from
a disc of radius ``r0 = start_radius_cells * min(dx, dy)``.  To make the arrival time comparable to
that of a *point* start at ``t0``, the disc is placed at time ``t_init = t0 + r0 / speed`` and
centred at the position reached at ``t_init`` by a fluid particle released from ``start`` at
``t0`` (RK4, a few steps).  For a point start the exact reachable set at ``t0 + tau`` is the disc
of radius ``F tau`` around the advected particle up to ``O(tau^2)`` (distortion by the velocity
gradient), so this initial condition is exact to first order in ``r0``.  No other correction is
applied to the reported arrival time.

Arrival time
------------
After each time step the value is bilinearly interpolated at the goal (``grid.interpolate``); the
loop stops at the first step where it is ``<= 0``, and the arrival time is interpolated linearly in
time between the two steps that bracket the sign change.

Run ``python benchmarks/peer_hj.py`` for the still-water check and the timing table.
"""

from __future__ import annotations

import math
import time

import numpy as np


def _gyre_velocity(xp, x, y, t, A, eps, omega):
    """Double-gyre velocity ``(u, v)`` with array module ``xp`` (numpy or jax.numpy)."""
    s = eps * xp.sin(omega * t)
    f = (s * x + (1.0 - 2.0 * s)) * x
    dfdx = 2.0 * s * x + (1.0 - 2.0 * s)
    pa = math.pi * A
    u = -pa * xp.sin(math.pi * f) * xp.cos(math.pi * y)
    v = pa * xp.cos(math.pi * f) * xp.sin(math.pi * y) * dfdx
    return u, v


def _advect_particle(start, t0, t1, A, eps, omega, n_steps=8):
    """RK4 fluid-particle trajectory from ``start`` at ``t0`` to ``t1`` (numpy, float64)."""
    p = np.asarray(start, dtype=np.float64)
    h = (t1 - t0) / n_steps

    def vel(q, t):
        return np.array(_gyre_velocity(np, q[0], q[1], t, A, eps, omega))

    t = t0
    for _ in range(n_steps):
        k1 = vel(p, t)
        k2 = vel(p + 0.5 * h * k1, t + 0.5 * h)
        k3 = vel(p + 0.5 * h * k2, t + 0.5 * h)
        k4 = vel(p + h * k3, t + h)
        p = p + (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4)
        t += h
    return p


def solve_hj(
    shape: tuple[int, int],
    *,
    A=0.1,
    eps=0.25,
    omega=2 * np.pi / 10,
    speed=0.2,
    start=(0.3, 0.3),
    goal=(1.7, 0.7),
    t0=0.0,
    t_max=20.0,
    start_radius_cells=3.0,
    cfl=0.75,
    float64=True,
) -> dict:
    """Forward reachability to ``goal`` with hj_reachability; returns arrival time and timings.

    ``shape = (nx, ny)`` is the number of grid *nodes* in x and y, end points included
    (``(201, 101)`` gives spacing 0.01 on ``[0, 2] x [0, 1]``).  The start is a disc of radius
    ``r0 = start_radius_cells * min(dx, dy)`` set at ``t_init = t0 + r0 / speed`` around the fluid
    particle advected from ``start`` since ``t0`` (first-order exact for a point start at ``t0``;
    see the module docstring).  The solve runs until the zero level set reaches ``goal`` or the time
    reaches ``t_max`` (then ``arrival_time`` is NaN).

    Returns a dict with ``arrival_time``, ``steps``, ``compile_s`` (lower + compile of the jitted
    while-loop), ``solve_s`` (one run of the compiled loop, ``jax.block_until_ready``),
    ``cells``, ``ns_per_cell_step``, ``start_radius``, ``start_time`` (``t_init``),
    ``start_centre``, ``dtype``.
    """
    import hj_reachability as hj
    import jax
    import jax.numpy as jnp

    with jax.enable_x64(bool(float64)):
        dtype = jnp.float64 if float64 else jnp.float32
        nx, ny = (int(n) for n in shape)
        lo = np.array([0.0, 0.0])
        hi = np.array([2.0, 1.0])
        grid = hj.Grid.from_lattice_parameters_and_boundary_conditions(
            hj.sets.Box(jnp.asarray(lo, dtype), jnp.asarray(hi, dtype)), (nx, ny)
        )
        dx, dy = (float(s) for s in grid.spacings)
        r0 = float(start_radius_cells) * min(dx, dy)
        t_init = float(t0) + r0 / float(speed)
        centre = _advect_particle(start, float(t0), t_init, A, eps, omega)

        A_, eps_, omega_, F = float(A), float(eps), float(omega), float(speed)

        class _Gyre(hj.ControlAndDisturbanceAffineDynamics):
            def __init__(self):
                super().__init__(
                    control_mode="max",
                    disturbance_mode="min",
                    control_space=hj.sets.Ball(jnp.zeros(2, dtype), jnp.asarray(1.0, dtype)),
                    disturbance_space=hj.sets.Box(jnp.zeros(1, dtype), jnp.zeros(1, dtype)),
                )

            def open_loop_dynamics(self, state, t):
                u, v = _gyre_velocity(jnp, state[0], state[1], t, A_, eps_, omega_)
                return jnp.stack([u, v])

            def control_jacobian(self, state, t):
                return F * jnp.eye(2, dtype=dtype)

            def disturbance_jacobian(self, state, t):
                return jnp.zeros((2, 1), dtype)

        dynamics = _Gyre()
        settings = hj.SolverSettings.with_accuracy("very_high", CFL_number=float(cfl))
        goal_arr = jnp.asarray(goal, dtype)
        t_end = jnp.asarray(t_max, dtype)

        values0 = jnp.linalg.norm(grid.states - jnp.asarray(centre, dtype), axis=-1) - r0

        def run(values, t_start):
            g0 = grid.interpolate(values, goal_arr)

            def cond(c):
                t, _, g, _, _, _ = c
                return (g > 0) & (t < t_end)

            def body(c):
                t, v, g, _, _, n = c
                t_new, v_new = settings.time_integrator(settings, dynamics, grid, t, v, t_end)
                return t_new, v_new, grid.interpolate(v_new, goal_arr), t, g, n + 1

            t, v, g, t_prev, g_prev, n = jax.lax.while_loop(
                cond, body, (t_start, values, g0, t_start, g0, jnp.asarray(0, jnp.int32))
            )
            # Goal already inside the start disc (no step taken): arrival at t_start.
            frac = jnp.where(n > 0, g_prev / jnp.where(n > 0, g_prev - g, 1.0), 0.0)
            arrival = jnp.where(g <= 0, t_prev + frac * (t - t_prev), jnp.nan)
            return arrival, n, v

        t_start = jnp.asarray(t_init, dtype)
        tic = time.perf_counter()
        compiled = jax.jit(run).lower(values0, t_start).compile()
        compile_s = time.perf_counter() - tic

        tic = time.perf_counter()
        arrival, n, _ = jax.block_until_ready(compiled(values0, t_start))
        solve_s = time.perf_counter() - tic

        steps = int(n)
        cells = nx * ny
        return {
            "arrival_time": float(arrival),
            "steps": steps,
            "compile_s": compile_s,
            "solve_s": solve_s,
            "cells": cells,
            "ns_per_cell_step": solve_s * 1e9 / (cells * max(steps, 1)),
            "start_radius": r0,
            "start_time": t_init,
            "start_centre": (float(centre[0]), float(centre[1])),
            "dtype": str(np.dtype(dtype)),
        }


def _table(rows):
    head = (
        f"{'shape':>11} {'steps':>6} {'compile_s':>9} {'solve_s':>8} "
        f"{'ns/cell-step':>12} {'arrival_time':>12}"
    )
    lines = [head, "-" * len(head)]
    for shape, r in rows:
        lines.append(
            f"{shape!s:>11} {r['steps']:6d} {r['compile_s']:9.2f} {r['solve_s']:8.2f} "
            f"{r['ns_per_cell_step']:12.1f} {r['arrival_time']:12.4f}"
        )
    return "\n".join(lines)


if __name__ == "__main__":
    import sys

    start, goal, speed = (0.3, 0.3), (1.7, 0.7), 0.2
    exact = math.dist(start, goal) / speed
    for cells in (3.0, 6.0):
        r = solve_hj(
            (201, 101), A=0.0, start=start, goal=goal, speed=speed, start_radius_cells=cells
        )
        rel = (r["arrival_time"] - exact) / exact
        print(
            f"still water (A=0, 201x101, r0={cells:g} cells, {r['dtype']}): "
            f"arrival {r['arrival_time']:.4f}  exact {exact:.4f}  rel err {rel:+.2e}  "
            f"steps {r['steps']}"
        )

    shapes = [(101, 51), (201, 101), (401, 201)]
    if "--quick" in sys.argv:
        shapes = shapes[:2]
    rows = [(s, solve_hj(s)) for s in shapes]
    print(
        "double gyre (A=0.1, eps=0.25, omega=2pi/10, speed=0.2, start (0.3,0.3), goal (1.7,0.7)):"
    )
    print(_table(rows))

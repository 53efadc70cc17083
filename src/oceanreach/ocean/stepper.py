"""One time step of Eq. (23): the semi-implicit incremental projection method.

With ``E(u, v)`` the explicit tendency (TVD advection, Coriolis, wind), ``L`` the implicit
Laplacian and ``G``, ``D`` the projection operators (Section 5.1; Ueckermann et al., 2013):

    (I - dt/Re L) q* = q^n + dt (3/2 E^n - 1/2 E^{n-1} - G p^n) + dt/Re b      (each component)
    D G phi = D q* / dt,   q^{n+1} = q* - dt G phi,   p^{n+1} = p^n + phi.

The Helmholtz matrices and the Poisson matrix are factorised once (``splu``, see
:func:`~oceanreach.ocean.projection.factorise`) by
:meth:`Stepper.build`; :meth:`Stepper.advance` is a pure function of the state.

A time-varying boundary inflow ``g(t) m(s)`` (``Boundaries.modulation``) changes only known face
values, never which faces are known, so the matrices stay; the face values and the diffusion
right-hand side ``b`` (linear in the face values) are ``steady + g(t^{n+1}) * (those of m)``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np
import scipy.sparse as sp

from oceanreach.grid import Grid
from oceanreach.ocean.advection import advection
from oceanreach.ocean.boundaries import SIDES, Boundaries, Boundary
from oceanreach.ocean.diffusion import laplacian
from oceanreach.ocean.parameters import Physics
from oceanreach.ocean.projection import Projection, factorise
from oceanreach.ocean.staggering import OUTFLOW, UNKNOWN, Frame, frames

__all__ = ["Modulation", "State", "Stepper", "coriolis"]


@dataclass(frozen=True, kw_only=True, eq=False)
class State:
    """The model state at time ``t``.

    ``u`` (ny, nx + 1) and ``v`` (ny + 1, nx) on their faces, ``p`` (ny, nx) at the cell centres,
    ``tendency`` the explicit tendency ``(E_u, E_v)`` of the previous step (for AB2), or None.
    """

    u: np.ndarray
    v: np.ndarray
    p: np.ndarray
    t: float = 0.0
    step: int = 0
    tendency: tuple[np.ndarray, np.ndarray] | None = None


def coriolis(f_u: np.ndarray, f_v: np.ndarray, u: np.ndarray, v: np.ndarray):
    """Coriolis tendencies ``(+f v, -f u)`` on the u and v faces (interior faces only).

    The other component is the mean of the four faces around (``v`` to u points, ``u`` to v
    points). ``f_u`` (ny, 1) and ``f_v`` (ny + 1, 1) hold ``f`` at the face latitudes.
    """
    cu, cv = np.zeros_like(u), np.zeros_like(v)
    cu[:, 1:-1] = f_u * 0.25 * (v[:-1, :-1] + v[:-1, 1:] + v[1:, :-1] + v[1:, 1:])
    cv[1:-1, :] = -f_v[1:-1] * 0.25 * (u[:-1, :-1] + u[:-1, 1:] + u[1:, :-1] + u[1:, 1:])
    return cu, cv


def _fill(frame: Frame, interior: np.ndarray) -> np.ndarray:
    """All faces of a component from its unknown faces: known values, outflow extrapolation."""
    q = frame.fixed.copy()
    q[frame.kind == UNKNOWN] = interior
    n = q.shape[1] - 1
    for col, inner in ((0, 1), (n, n - 1)):
        out = frame.kind[:, col] == OUTFLOW
        q[out, col] = q[out, inner]  # zero normal gradient
    return q


@dataclass(frozen=True, kw_only=True, eq=False)
class Modulation:
    """The time-varying boundary inflow ``factor(t) * m(s)`` on the faces (see the module doc).

    ``fixed`` holds ``m`` on the boundary faces of u and of v (v frame), ``boundary_terms`` its
    diffusion right-hand side ``dt/Re b(m)``, in the unknown order of each component.
    """

    factor: Callable[[float], float]
    fixed: tuple[np.ndarray, np.ndarray]
    boundary_terms: tuple[np.ndarray, np.ndarray]

    @classmethod
    def build(cls, grid: Grid, boundaries: Boundaries, nu: float) -> Modulation:
        """The face values and diffusion terms of the modulated profiles, with viscosity ``nu``."""
        def shaped(b: Boundary) -> Boundary:
            if b.kind != "inflow":
                return b
            return Boundary(kind="inflow", profile=b.modulated_profile or np.zeros_like)

        fu, fv = frames(grid, Boundaries(**{side: shaped(getattr(boundaries, side)) for side in SIDES}))
        fixed, terms = [], []
        for frame in (fu, fv):
            # b is affine in the known face values: its part from m is b(m) - b(0)
            b_m = laplacian(frame)[1] - laplacian(replace(frame, fixed=np.zeros_like(frame.fixed)))[1]
            fixed.append(frame.fixed)
            terms.append(nu * b_m)
        return cls(factor=boundaries.modulation, fixed=tuple(fixed), boundary_terms=tuple(terms))

    def at(self, frames_: tuple[Frame, Frame], terms: tuple[np.ndarray, np.ndarray], t: float):
        """The frames and diffusion terms at time ``t``: steady ones plus ``factor(t)`` times these."""
        g = float(self.factor(t))
        return (tuple(replace(f, fixed=f.fixed + g * m) for f, m in zip(frames_, self.fixed, strict=True)),
                tuple(b + g * m for b, m in zip(terms, self.boundary_terms, strict=True)))


@dataclass(frozen=True, kw_only=True, eq=False)
class Stepper:
    """The factorised operators of one (grid, boundaries, physics, dt); see the module doc."""

    grid: Grid
    physics: Physics
    dt: float
    frames: tuple[Frame, Frame]
    helmholtz: tuple  # splu factors of I - dt/Re L, for u and v
    boundary_terms: tuple[np.ndarray, np.ndarray]  # dt/Re b, for u and v
    projection: Projection
    f_faces: tuple[np.ndarray, np.ndarray]
    wind: tuple[np.ndarray, np.ndarray]  # a tau_x on u faces, a tau_y on v faces
    modulation: Modulation | None = None  # a time-varying boundary inflow

    @classmethod
    def build(cls, grid: Grid, boundaries: Boundaries, physics: Physics, dt: float) -> Stepper:
        """Assemble and factorise every matrix once."""
        fu, fv = frames(grid, boundaries)
        nu = dt / physics.re
        helmholtz, terms = [], []
        for frame in (fu, fv):
            L, b = laplacian(frame)
            A = sp.identity(frame.n_unknown, format="csc") - nu * L.tocsc()
            helmholtz.append(factorise(A))
            terms.append(nu * b)
        projection = Projection.build(grid, fu, fv)
        f_faces = (physics.coriolis(grid.yc)[:, None], physics.coriolis(grid.yf)[:, None])
        wind = (np.zeros((grid.ny, grid.nx + 1)), np.zeros((grid.ny + 1, grid.nx)))
        if physics.wind_stress is not None and physics.wind_amplitude != 0.0:
            xu, yu = np.meshgrid(grid.xf, grid.yc)
            xv, yv = np.meshgrid(grid.xc, grid.yf)
            a = physics.wind_amplitude
            wind = (a * np.asarray(physics.wind_stress(xu, yu)[0], dtype=float),
                    a * np.asarray(physics.wind_stress(xv, yv)[1], dtype=float))
        modulation = Modulation.build(grid, boundaries, nu) if boundaries.unsteady else None
        return cls(grid=grid, physics=physics, dt=dt, frames=(fu, fv), helmholtz=tuple(helmholtz),
                   boundary_terms=tuple(terms), projection=projection, f_faces=f_faces, wind=wind,
                   modulation=modulation)

    def boundary_at(self, t: float) -> tuple[tuple[Frame, Frame], tuple[np.ndarray, np.ndarray]]:
        """The frames (known face values) and diffusion terms ``dt/Re b`` at time ``t``."""
        if self.modulation is None:
            return self.frames, self.boundary_terms
        return self.modulation.at(self.frames, self.boundary_terms, t)

    def initial_state(self, u: np.ndarray | None = None, v: np.ndarray | None = None) -> State:
        """A divergence-free state from initial faces (rest by default), boundary values set."""
        fu, fv = self.boundary_at(0.0)[0]
        u0 = np.zeros(fu.kind.shape) if u is None else np.asarray(u, dtype=float)
        v0 = np.zeros(fv.kind.shape[::-1]) if v is None else np.asarray(v, dtype=float)
        u0 = _fill(fu, u0[fu.kind == UNKNOWN])
        v0 = _fill(fv, v0.T[fv.kind == UNKNOWN]).T
        u1, v1, _ = self.projection.project(u0, v0, self.dt)
        return State(u=u1, v=v1, p=np.zeros(self.grid.water.shape))

    def explicit(self, u: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Advection + Coriolis + wind tendency on all faces (velocity / time)."""
        fu, fv = self.frames
        cu, cv = coriolis(*self.f_faces, u, v)
        eu = advection(fu, u, v) + cu + self.wind[0]
        ev = advection(fv, v.T, u.T).T + cv + self.wind[1]
        return eu, ev

    def advance(self, state: State) -> State:
        """The state one step ``dt`` later (a new object; the input is not modified)."""
        dt = self.dt
        tendency = self.explicit(state.u, state.v)
        if state.tendency is None:
            rate = tendency
        else:
            rate = tuple(1.5 * e - 0.5 * e0 for e, e0 in zip(tendency, state.tendency, strict=True))
        grad = self.projection.gradient(state.p)
        frames_, terms = self.boundary_at(state.t + dt)  # implicit diffusion: boundary at t^{n+1}
        predicted = []
        for k, (frame, q, e) in enumerate(zip(frames_, (state.u, state.v.T), (rate[0], rate[1].T),
                                              strict=True)):
            jj, ii = self.projection.faces[k]
            unknown = frame.kind[jj, ii] == UNKNOWN  # the free faces in unknown order
            mask = frame.kind == UNKNOWN
            rhs = q[mask] + dt * (e[mask] - grad[k][unknown]) + terms[k]
            predicted.append(_fill(frame, self.helmholtz[k].solve(rhs)))
        u, v, phi = self.projection.project(predicted[0], predicted[1].T, dt)
        return replace(state, u=u, v=v, p=state.p + phi, t=state.t + dt, step=state.step + 1,
                       tendency=tendency)

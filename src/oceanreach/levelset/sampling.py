"""Sampling a flow on the grid's faces, as seldom as accuracy allows.

The advection substep (Eq. A.2) needs ``V(x, t + Δt/2)`` on every face of the band. Evaluating
an analytic flow there at every step would cost far more than the level-set update itself, so
the flow is sampled on whole rows and columns at *knot* times (broadcast evaluation: separable
flows cost O(nx + ny) transcendental calls) and interpolated in time inside the kernel:

* steady flows: one snapshot;
* flows linear in time between knots (gridded forecasts): linear interpolation, exact;
* smooth unsteady flows with a ``time_scale`` τ: cubic Lagrange interpolation on a uniform
  lattice of spacing ``Δ = τ (tolerance / 0.07)^(1/4)``, whose interpolation error
  ``(9/16) Δ⁴ |∂⁴V/∂t⁴| / 24`` stays below ``tolerance · max|V|`` when ``|∂⁴V/∂t⁴| ≲ 3|V|/τ⁴``;
* any other flow: a fresh sample at every step's mid-time.
"""

from __future__ import annotations

import numpy as np

from oceanreach.errors import FlowError
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.kernels import GHOST

__all__ = ["FlowSampler"]


class FlowSampler:
    """Face velocities of ``flow`` on ``grid`` at any time, from cached knot snapshots.

    The padded arrays follow the kernels' layout: ``u[J, I]`` on the west face of padded cell
    ``(J, I)``, ``v[J, I]`` on its south face, zero on faces touching land or the boundary.
    """

    SLOTS = 4

    def __init__(self, flow: Flow, grid: Grid, *, tolerance: float = 1e-5) -> None:
        self.flow = flow
        self.grid = grid
        g = GHOST
        ny, nx = grid.ny, grid.nx
        water = grid.water
        # a face carries flow only between two water cells inside the domain
        uopen = np.zeros((ny, nx + 1), dtype=bool)
        uopen[:, 1:-1] = water[:, 1:] & water[:, :-1]
        vopen = np.zeros((ny + 1, nx), dtype=bool)
        vopen[1:-1, :] = water[1:, :] & water[:-1, :]
        self._uopen, self._vopen = uopen, vopen
        NY, NX = ny + 2 * g, nx + 2 * g
        # one snapshot a slot: the time interpolation streams each contiguously
        self.stack_u = np.zeros((self.SLOTS, NY, NX + 1))
        self.stack_v = np.zeros((self.SLOTS, NY + 1, NX))
        self._slot_key: list[object] = [None] * self.SLOTS
        self._slot_speed = np.zeros(self.SLOTS)
        self.samples = 0
        if flow.steady:
            self.mode = "steady"
        elif flow.time_knots(0.0, 0.0) is not None:
            self.mode = "knots"
        elif flow.time_scale is not None:
            self.mode = "lattice"
            self.spacing = float(flow.time_scale) * (tolerance / 0.07) ** 0.25
        else:
            self.mode = "every-step"

    # ------------------------------------------------------------------ sampling
    def _sample(self, slot: int, t: float, key: object) -> None:
        grid, g = self.grid, GHOST
        ny, nx = grid.ny, grid.nx
        uu, _ = self.flow.velocity(grid.xf[None, :], grid.yc[:, None], t)
        _, vv = self.flow.velocity(grid.xc[None, :], grid.yf[:, None], t)
        uu = np.where(self._uopen, np.asarray(uu, dtype=float), 0.0)
        vv = np.where(self._vopen, np.asarray(vv, dtype=float), 0.0)
        for name, arr in (("u", uu), ("v", vv)):
            bad = ~np.isfinite(arr)
            if bad.any():
                j, i = np.argwhere(bad)[0]
                xs = grid.xf if name == "u" else grid.xc
                ys = grid.yc if name == "u" else grid.yf
                raise FlowError.not_finite(name, arr[j, i], xs[i], ys[j], t)
        self.stack_u[slot, g : g + ny, g : g + nx + 1] = uu
        self.stack_v[slot, g : g + ny + 1, g : g + nx] = vv
        self._slot_key[slot] = key
        self._slot_speed[slot] = float(np.hypot(np.abs(uu).max(), np.abs(vv).max()))
        self.samples += 1

    def _ensure(self, keys_times: list[tuple[object, float]]) -> list[int]:
        wanted = {k for k, _ in keys_times}
        slots = []
        for key, t in keys_times:
            if key in self._slot_key:
                slots.append(self._slot_key.index(key))
                continue
            free = next(s for s in range(self.SLOTS)
                        if self._slot_key[s] not in wanted or self._slot_key[s] is None)
            self._sample(free, t, key)
            slots.append(free)
        return slots

    def at(self, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Weights over the slots of ``stack_u``/``stack_v`` giving the flow at time ``t``.

        Returns ``(slots, weights)``: the flow is ``Σ_q weights[q] · stack[slots[q]]``.
        """
        if self.mode == "steady":
            slots, w = self._ensure([("steady", t)]), [1.0]
        elif self.mode == "every-step":
            slots, w = self._ensure([(("t", t), t)]), [1.0]
        elif self.mode == "knots":
            knots = np.asarray(self.flow.time_knots(t, t), dtype=float)
            k = int(np.clip(np.searchsorted(knots, t, side="right") - 1, 0, knots.size - 2))
            ta, tb = knots[k], knots[k + 1]
            th = (t - ta) / (tb - ta)
            slots = self._ensure([(("k", ta), ta), (("k", tb), tb)])
            w = [1.0 - th, th]
        else:
            d = self.spacing
            n = int(np.floor(t / d))
            th = t / d - n
            nodes = [n - 1, n, n + 1, n + 2]
            slots = self._ensure([(("l", q), q * d) for q in nodes])
            x = th + 1.0  # position in units of d from node n - 1
            w = [
                -(x - 1) * (x - 2) * (x - 3) / 6.0,
                x * (x - 2) * (x - 3) / 2.0,
                -x * (x - 1) * (x - 3) / 2.0,
                x * (x - 1) * (x - 2) / 6.0,
            ]
        return np.asarray(slots, dtype=np.int64), np.asarray(w, dtype=float)

    def speed_bound(self, t0: float, t1: float) -> float:
        """A bound of |V| for the CFL step over ``[t0, t1]``."""
        bound = self.flow.max_speed(t0, t1)
        if bound is not None:
            return float(bound)
        if self.samples == 0:
            self.at(t0)
        # no declared bound: the largest sampled face speed, with a margin for what the samples
        # have not seen yet
        return 1.25 * float(self._slot_speed.max())

"""The level set at the time levels, kept for backtracking among moving obstacles.

Where a moving obstacle sweeps over cells the front has reached, the reachable set is no
longer monotone in time, and an optimal route may pass a point later than the front first
reached it (it waits behind the obstacle). The first-arrival field T(x) then no longer tells
where the front was at time t, so the solve keeps φ(x, t) itself: the water cells at every
step, as float32, thinned (every other snapshot dropped) whenever the memory budget would be
exceeded.
"""

from __future__ import annotations

import numpy as np

from oceanreach.levelset.kernels import GHOST, LAND_THRESHOLD

__all__ = ["History"]


class History:
    """Snapshots ``φ(·, t_k)`` (ny, nx) float32 (land read as NaN); at most ``budget`` bytes."""

    def __init__(self, shape: tuple[int, int], budget: float = 1.0e9) -> None:
        self.shape = shape
        self.capacity = max(8, int(budget // (4 * shape[0] * shape[1])))
        self.times: list[float] = []
        self.frames: list[np.ndarray] = []
        self.stride = 1
        self._count = 0

    def record(self, t: float, level: np.ndarray) -> None:
        """Keep the padded level set ``level`` at time ``t`` (every ``stride``-th call)."""
        self._count += 1
        if (self._count - 1) % self.stride:
            return
        g = GHOST
        frame = level[g:-g, g:-g].astype(np.float32)  # land (1e30) stays huge; NaN when read
        self.times.append(float(t))
        self.frames.append(frame)
        if len(self.frames) >= self.capacity:
            self.times = self.times[::2]
            self.frames = self.frames[::2]
            self.stride *= 2

    def __len__(self) -> int:
        return len(self.frames)

    def block(self, t: float, js: slice, is_: slice) -> np.ndarray:
        """φ on the cells ``[js, is_]`` at time ``t`` (linear between snapshots, float64)."""
        ts = self.times
        k = int(np.searchsorted(ts, t))
        if k <= 0:
            out = self.frames[0][js, is_].astype(float)
        elif k >= len(ts):
            out = self.frames[-1][js, is_].astype(float)
        else:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            a = self.frames[k - 1][js, is_].astype(float)
            b = self.frames[k][js, is_].astype(float)
            out = (1.0 - w) * a + w * b
        out[out > LAND_THRESHOLD] = np.nan
        return out

"""The level set at the time levels, kept for backtracking among moving obstacles.

Where a moving obstacle sweeps over cells the front has reached, the reachable set is no
longer monotone in time, and an optimal route may pass a point later than the front first
reached it (it waits behind the obstacle). The first-arrival field T(x) then no longer tells
where the front was at time t, so the solve keeps φ(x, t) itself at every step, as float32.

Between two rebuilds of the narrow band only the band's cells change (the kernels run on
nothing else), so a step is kept as the values on the band alone, on top of a full snapshot
taken at the first step after the rebuild: a few per cent of the cells instead of all of
them, and the same values. A step after which cells off the band changed (an obstacle carving
a reached region) is kept whole. When the memory budget would be exceeded, every other step
is dropped (the full snapshots that the kept steps stand on stay).
"""

from __future__ import annotations

import bisect

import numba as nb
import numpy as np

from oceanreach.levelset.kernels import GHOST, LAND_THRESHOLD

__all__ = ["BUDGET", "History"]

#: bytes the kept level sets of a solve take at most (beyond them every other step is dropped)
BUDGET = 1.0e9

_jit = nb.njit(cache=True, nogil=True)


@_jit
def _gather(level, spans, out):
    # the padded level set on the band's spans, in span order, as float32
    n = 0
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        for I in range(spans[k, 1], spans[k, 2]):
            out[n] = level[J, I]
            n += 1


@_jit
def _full(level, out):
    # the unpadded interior of the padded level set, as float32
    g = GHOST
    for j in range(out.shape[0]):
        for i in range(out.shape[1]):
            out[j, i] = level[j + g, i + g]


@_jit
def _overlay(out, j0, i0, spans, offsets, values):
    # the band values onto the block out = φ[j0:j0+n, i0:i0+m] (unpadded indices)
    g = GHOST
    j1 = j0 + out.shape[0]
    i1 = i0 + out.shape[1]
    for k in range(spans.shape[0]):
        j = spans[k, 0] - g
        if j < j0 or j >= j1:
            continue
        a = spans[k, 1] - g
        lo = max(a, i0)
        hi = min(spans[k, 2] - g, i1)
        for i in range(lo, hi):
            out[j - j0, i - i0] = values[offsets[k] + i - a]


class _Band:
    # the band of one stretch between rebuilds: its spans and where each span's values start
    def __init__(self, spans: np.ndarray) -> None:
        self.spans = spans
        lengths = spans[:, 2] - spans[:, 1]
        self.offsets = np.concatenate([[0], np.cumsum(lengths)[:-1]]).astype(np.int64)
        self.cells = int(lengths.sum())


class History:
    """Snapshots ``φ(·, t_k)`` (ny, nx) float32 (land read as NaN); at most ``budget`` bytes.

    ``record(t, level, spans, full)`` keeps the padded level set at ``t``: the values on the
    band ``spans`` (padded rows ``(J, I0, I1)``) when the cells off it are those of the last
    full snapshot, else (``spans`` None, ``full`` True, or a new band) the whole field.
    """

    def __init__(self, shape: tuple[int, int], budget: float = BUDGET) -> None:
        self.shape = shape
        self.budget = float(budget)
        self.times: list[float] = []
        # per kept step: (full snapshot, None, None) or (its full snapshot, band, values)
        self._kept: list[tuple] = []
        self.stride = 1
        self._count = 0
        self._base: np.ndarray | None = None  # the full snapshot the band values stand on
        self._band: _Band | None = None
        self._pending_full = True
        self._bytes = 0

    def record(self, t: float, level: np.ndarray, spans: np.ndarray | None = None,
               full: bool = False) -> None:
        """Keep the padded level set ``level`` at time ``t`` (every ``stride``-th call)."""
        if full or spans is None or self._band is None or spans is not self._band.spans:
            self._pending_full = True
        self._count += 1
        if (self._count - 1) % self.stride:
            return
        if self._pending_full:
            frame = np.empty(self.shape, dtype=np.float32)  # land (1e30) stays huge; NaN when read
            _full(level, frame)
            self._base = frame
            if spans is None:
                self._band = None
            elif self._band is None or spans is not self._band.spans:
                self._band = _Band(spans)
            self._kept.append((frame, None, None))
            self._bytes += frame.nbytes
            self._pending_full = False
        else:
            values = np.empty(self._band.cells, dtype=np.float32)
            _gather(level, self._band.spans, values)
            self._kept.append((self._base, self._band, values))
            self._bytes += values.nbytes
        self.times.append(float(t))
        if self._bytes > self.budget and len(self._kept) >= 8:
            self._thin()

    def _thin(self) -> None:
        # drop every other kept step; full snapshots that kept steps stand on stay
        self.times = self.times[::2]
        self._kept = self._kept[::2]
        self.stride *= 2
        self._pending_full = True  # the next kept step may not stand on a dropped snapshot
        seen: set[int] = set()
        total = 0
        for base, _band, values in self._kept:
            if id(base) not in seen:
                seen.add(id(base))
                total += base.nbytes
            if values is not None:
                total += values.nbytes
        self._bytes = total

    def __len__(self) -> int:
        return len(self._kept)

    def _block(self, k: int, js: slice, is_: slice) -> np.ndarray:
        base, band, values = self._kept[k]
        out = base[js, is_].astype(float)
        if band is not None and out.size:
            j0 = js.indices(self.shape[0])[0]
            i0 = is_.indices(self.shape[1])[0]
            _overlay(out, j0, i0, band.spans, band.offsets, values)
        return out

    def frame(self, k: int) -> np.ndarray:
        """The whole kept step ``k`` (float64; land and ghost cells stay huge)."""
        return self._block(k, slice(None), slice(None))

    def block(self, t: float, js: slice, is_: slice) -> np.ndarray:
        """φ on the cells ``[js, is_]`` (slices of step 1) at time ``t`` (linear between
        snapshots, float64)."""
        for s in (js, is_):
            if s.step not in (None, 1):
                raise ValueError(f"History.block: slice {s!r} must have step 1")
        ts = self.times
        k = bisect.bisect_left(ts, t)
        if k <= 0:
            out = self._block(0, js, is_)
        elif k >= len(ts):
            out = self._block(len(ts) - 1, js, is_)
        else:
            w = (t - ts[k - 1]) / (ts[k] - ts[k - 1])
            a = self._block(k - 1, js, is_)
            b = self._block(k, js, is_)
            out = (1.0 - w) * a + w * b
        out[out > LAND_THRESHOLD] = np.nan
        return out

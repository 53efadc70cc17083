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

A sample covers the faces near the band, not the whole grid: the cells within ``MARGIN`` cells
of the band (flows that cost the same per point whatever the points' layout, such as gridded
forecasts: :attr:`Flow.samples_by_point`), or the band's bounding box widened by ``MARGIN``
(flows evaluated row by column, whose cost on a box is far below that on its points one by
one). Either way the band still fits after most rebuilds: the solver tells the sampler each new
band with :meth:`FlowSampler.cover`, and a slot that does not hold it is sampled again. Only the
first sample of a solve covers the whole grid: it checks the current for missing values in the
water once, wherever the front may go later.
"""

from __future__ import annotations

import hashlib
import weakref
from collections import OrderedDict

import numba as nb
import numpy as np

from oceanreach.errors import FlowError
from oceanreach.flows.base import Flow
from oceanreach.grid import Grid
from oceanreach.levelset.kernels import GHOST

__all__ = ["FlowSampler", "clear_shared"]

#: Face samples shared by the solves of a process: ``flow -> {(grid, knot): (u, v, speed)}``.
#: A formation plans dozens of short solves in one flow on one grid, each needing the same
#: knots; flows are taken to be immutable (their velocity depends on x, y and t only).
_SHARED: weakref.WeakKeyDictionary = weakref.WeakKeyDictionary()
#: Bytes of samples kept, over all flows (least recently used first out).
SHARED_BYTES = 256 * 2**20
#: Cells a sample's box reaches beyond the band's bounding box, and the step its edges snap to
#: (boxes repeat from solve to solve, and between the rebuilds of one).
MARGIN = 16
SNAP = 16


@nb.njit(cache=True, nogil=True)
def _store(values, sampled, strict, dst):  # pragma: no cover - compiled
    # dst = values on the sampled faces, 0 elsewhere and where a face that is not open has no
    # value (the current on land); returns (max |value|, j, i of a non-finite value on an open
    # face, or -1)
    big = 0.0
    for j in range(values.shape[0]):
        for i in range(values.shape[1]):
            a = values[j, i]
            if not sampled[j, i]:
                dst[j, i] = 0.0
                continue
            if not np.isfinite(a):
                if strict[j, i]:
                    return big, j, i
                a = 0.0
            dst[j, i] = a
            big = max(big, abs(a))
    return big, -1, -1


@nb.njit(cache=True, nogil=True)
def _scatter(values, J, I, strict, dst):  # pragma: no cover - compiled
    # dst[J[k], I[k]] = values[k] (0 for a missing value on a face that is not open); returns
    # (max |value|, k of a non-finite value on an open face or -1)
    big = 0.0
    for k in range(values.size):
        a = values[k]
        if not np.isfinite(a):
            if strict[k]:
                return big, k
            a = 0.0
        dst[J[k], I[k]] = a
        big = max(big, abs(a))
    return big, -1


@nb.njit(cache=True, nogil=True)
def _dilate(spans, margin, mask):  # pragma: no cover - compiled
    # mask |= the cells within ``margin`` cells (a square) of the spans' cells, inside mask
    NY, NX = mask.shape
    for k in range(spans.shape[0]):
        J = spans[k, 0]
        a = max(spans[k, 1] - margin, 0)
        b = min(spans[k, 2] + margin, NX)
        for r in range(max(J - margin, 0), min(J + margin + 1, NY)):
            row = mask[r]
            for i in range(a, b):
                row[i] = True


@nb.njit(cache=True, nogil=True)
def _inside(spans, mask):  # pragma: no cover - compiled
    # whether every cell of the spans is in the mask
    for k in range(spans.shape[0]):
        row = mask[spans[k, 0]]
        for i in range(spans[k, 1], spans[k, 2]):
            if not row[i]:
                return False
    return True


def clear_shared() -> None:
    """Forget the face samples shared between solves (benchmarks time each solve cold)."""
    _SHARED.clear()


def _grid_key(grid: Grid) -> tuple:
    # the faces sampled and those that must have a value follow from the land and the coast
    land = b"" if grid.land is None else hashlib.sha1(b"".join(
        np.ascontiguousarray(a).tobytes() for a in (grid.land, grid.coast.open_x,
                                                     grid.coast.open_y))).digest()
    return (tuple(map(float, grid.x)), tuple(map(float, grid.y)), grid.nx, grid.ny, land)


def _shared_get(flow, key):
    try:
        table = _SHARED.get(flow)
    except TypeError:  # not weakly referenceable: no sharing
        return None
    if table is None or key not in table:
        return None
    table.move_to_end(key)
    return table[key]


def _shareable(flow) -> bool:
    # whether snapshots can be kept in the table of this flow
    try:
        weakref.ref(flow)
    except TypeError:
        return False
    return True


def _holds(outer, inner) -> bool:
    # whether the box ``outer`` = (j0, j1, i0, i1) of cells holds the box ``inner``
    return (outer[0] <= inner[0] and outer[1] >= inner[1] and outer[2] <= inner[2]
            and outer[3] >= inner[3])


class _Points:
    """The open faces of the cells within a margin of a band: their padded indices, and the
    flow's samplers at them."""

    def __init__(self, flow, grid: Grid, spans: np.ndarray, faces: tuple) -> None:
        g = GHOST
        ny, nx = grid.ny, grid.nx
        mask = np.zeros((ny + 2 * g, nx + 2 * g), dtype=bool)
        _dilate(spans, MARGIN, mask)
        mask[:g] = mask[-g:] = False
        mask[:, :g] = mask[:, -g:] = False
        self.mask = mask
        cells = mask[g:-g, g:-g]
        # the west and east faces of the cells (u), their south and north faces (v)
        uf = np.zeros((ny, nx + 1), dtype=bool)
        uf[:, :-1] |= cells
        uf[:, 1:] |= cells
        vf = np.zeros((ny + 1, nx), dtype=bool)
        vf[:-1] |= cells
        vf[1:] |= cells
        usample, vsample, uopen, vopen = faces
        ju, iu = np.nonzero(uf & usample)
        jv, iv = np.nonzero(vf & vsample)
        self.grid = grid
        self.u_index = ((ju + g).astype(np.int32), (iu + g).astype(np.int32))
        self.v_index = ((jv + g).astype(np.int32), (iv + g).astype(np.int32))
        self.u_strict = uopen[ju, iu]
        self.v_strict = vopen[jv, iv]
        self.size = ju.size + jv.size
        # the flow's samplers at the faces, while this is the region fresh samples cover
        self.at_u = flow.sampler(grid.xf[iu], grid.yc[ju], ("u",))
        self.at_v = flow.sampler(grid.xc[iv], grid.yf[jv], ("v",))

    @property
    def nbytes(self) -> int:
        """What a sample kept with this region holds besides its values."""
        return self.mask.nbytes + sum(a.nbytes for a in (*self.u_index, *self.v_index,
                                                         self.u_strict, self.v_strict))

    def retire(self) -> None:
        # fresh samples cover another region now: the samplers (the flow's interpolation
        # weights at every face) go; the faces stay for the samples kept with this region
        self.at_u = self.at_v = None

    def holds(self, spans: np.ndarray) -> bool:
        return _inside(spans, self.mask)

    def write(self, name: str, values: np.ndarray, dst: np.ndarray, t: float) -> float:
        J, I = self.u_index if name == "u" else self.v_index
        strict = self.u_strict if name == "u" else self.v_strict
        big, k = _scatter(values, J, I, strict, dst)
        if k >= 0:
            g, grid = GHOST, self.grid
            xs, ys = (grid.xf, grid.yc) if name == "u" else (grid.xc, grid.yf)
            raise FlowError.not_finite(name, values[k], xs[I[k] - g], ys[J[k] - g], t)
        return big


def _covers(region, spans: np.ndarray, need: tuple) -> bool:
    # whether a sample's region (a box, or _Points) holds the band
    if isinstance(region, _Points):
        return region.holds(spans)
    return _holds(region, need)


class _Table(OrderedDict):
    """One flow's samples, ``key -> (box, u, v, speed)``, with the bytes they hold."""

    nbytes = 0

    def __setitem__(self, key, entry) -> None:
        if key in self:
            self.nbytes -= _size(self[key])
        super().__setitem__(key, entry)
        self.nbytes += _size(entry)

    def popitem(self, last: bool = True):
        key, entry = super().popitem(last=last)
        self.nbytes -= _size(entry)
        return key, entry


def _size(entry) -> int:
    # the values, and the faces of a region by point (counted with each sample kept with it)
    region = entry[0]
    return entry[1].nbytes + entry[2].nbytes + (region.nbytes if isinstance(region, _Points) else 0)


def _shared_put(flow, key, entry) -> None:
    table = _SHARED.setdefault(flow, _Table())  # (callers check _shareable first)
    table[key] = entry
    # the tables of flows no longer referenced have gone with them: count what is here
    while sum(t.nbytes for t in _SHARED.values()) > SHARED_BYTES:
        victim = max(_SHARED.values(), key=len)  # the oldest entry of the largest table goes
        victim.popitem(last=False)


class FlowSampler:
    """Face velocities of ``flow`` on ``grid`` at any time, from cached knot snapshots.

    The padded arrays follow the kernels' layout: ``u[J, I]`` on the west face of padded cell
    ``(J, I)``, ``v[J, I]`` on its south face, zero on faces of land cells only.
    A slot holds the faces of the cells in its region (see the module's notes); the faces outside
    it are never read while the band lies inside the region.
    """

    SLOTS = 4

    def __init__(self, flow: Flow, grid: Grid, *, tolerance: float = 1e-5) -> None:
        self.flow = flow
        self.grid = grid
        g = GHOST
        ny, nx = grid.ny, grid.nx
        water = grid.water
        # the faces of water cells are sampled (a closed one too: the wall kernels use the
        # current a vehicle meets at the coast); a missing value is an error only on an open face
        # (between two water cells, not crossed by the coast), and the current on land otherwise
        usample = np.zeros((ny, nx + 1), dtype=bool)
        usample[:, 1:] |= water
        usample[:, :-1] |= water
        vsample = np.zeros((ny + 1, nx), dtype=bool)
        vsample[1:, :] |= water
        vsample[:-1, :] |= water
        coast = grid.coast
        self._faces = (usample, vsample, coast.open_x, coast.open_y)
        # u on the x-faces, v on the y-faces: the same points at every sample
        self._samplers: dict[tuple, tuple] = {}  # box -> the flow's samplers of its faces
        NY, NX = ny + 2 * g, nx + 2 * g
        self._shapes = ((NY, NX + 1), (NY + 1, NX))
        # one snapshot a slot, each its own array (the time interpolation streams each
        # contiguously), written inside the slot's box
        self.stack_u = tuple(np.zeros(self._shapes[0]) for _ in range(self.SLOTS))
        self.stack_v = tuple(np.zeros(self._shapes[1]) for _ in range(self.SLOTS))
        self._slot_key: list[object] = [None] * self.SLOTS
        self._slot_region: list = [(0, 0, 0, 0)] * self.SLOTS  # a box, or _Points
        self._slot_speed = np.zeros(self.SLOTS)
        self._full = (0, ny, 0, nx)
        self.need = self._full  # the cells whose faces the kernels read (set by cover()) ...
        self._spans = None  # ... and the band itself
        self._points: _Points | None = None  # the region of the latest samples by point
        self._by_point = bool(getattr(flow, "samples_by_point", False))
        self._grid_key = _grid_key(grid)
        self.samples = 0  # fresh samples of the flow
        self.resampled = 0  # of which knots sampled again because the band outgrew their region
        self._seen: set = set()
        self.shared = 0  # samples taken from an earlier solve in the same flow and grid
        self.spacing = None  # of the time lattice (mode "lattice")
        self._last: tuple[object, np.ndarray] = (None, np.zeros(0, dtype=np.int64))
        self._interval = None  # (t_a, t_b, slots) of the latest knot interval (mode "knots")
        self._keep = _shareable(flow)  # fresh samples go to the shared table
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
    def cover(self, spans: np.ndarray) -> None:
        """The band is now ``spans`` (padded rows and columns): from here on the slots must hold
        the faces of its cells. A slot whose region does not is sampled again when next used."""
        g = GHOST
        if spans.shape[0] == 0:
            return
        need = (int(spans[:, 0].min()) - g, int(spans[:, 0].max()) - g + 1,
                int(spans[:, 1].min()) - g, int(spans[:, 2].max()) - g)
        self.need = need
        self._spans = spans
        for q in range(self.SLOTS):
            if self._slot_key[q] is not None and not _covers(self._slot_region[q], spans, need):
                self._slot_key[q] = None
                self._last = (None, self._last[1])

    def _region(self):
        # the region a fresh sample covers: the whole grid for the solve's first fresh sample,
        # else the faces within MARGIN cells of the band (flows sampled by point), or the band's
        # box widened by MARGIN cells and snapped outward to multiples of SNAP
        if self.samples == 0:
            return self._full
        ny, nx = self.grid.ny, self.grid.nx
        if self._by_point and self._spans is not None:
            pts = self._points
            if pts is None or not pts.holds(self._spans):
                if pts is not None:
                    pts.retire()
                pts = self._points = _Points(self.flow, self.grid, self._spans, self._faces)
            # half the faces or more: the whole grid, which is never outgrown
            if pts.size >= 0.5 * (self._faces[0].size + self._faces[1].size):
                return self._full
            return pts
        j0, j1, i0, i1 = self.need
        box = (max((j0 - MARGIN) // SNAP * SNAP, 0), min(-((-j1 - MARGIN) // SNAP) * SNAP, ny),
               max((i0 - MARGIN) // SNAP * SNAP, 0), min(-((-i1 - MARGIN) // SNAP) * SNAP, nx))
        # a box of half the grid or more saves too little to be sampled again when outgrown
        if (box[1] - box[0]) * (box[3] - box[2]) >= 0.5 * nx * ny:
            return self._full
        return box

    def _samplers_of(self, box: tuple) -> tuple:
        at = self._samplers.get(box)
        if at is None:
            grid = self.grid
            j0, j1, i0, i1 = box
            at = (self.flow.sampler(grid.xf[None, i0:i1 + 1], grid.yc[j0:j1, None], ("u",)),
                  self.flow.sampler(grid.xc[None, i0:i1], grid.yf[j0:j1 + 1, None], ("v",)))
            self._samplers[box] = at
        return at

    def _sample(self, slot: int, t: float, key: object) -> None:
        shared = None if self.mode == "every-step" else (self._grid_key, key, self.spacing)
        entry = None if shared is None else _shared_get(self.flow, shared)
        if entry is not None and (self._spans is None or _covers(entry[0], self._spans, self.need)):
            region, uu, vv, speed = entry
            self._write(slot, region, uu, vv, t)
            self._slot_key[slot] = key
            self._slot_region[slot] = region
            self._slot_speed[slot] = speed
            self.shared += 1
            return
        region = self._region()
        if isinstance(region, _Points):
            (uu,) = region.at_u(t)
            (vv,) = region.at_v(t)
        else:
            at_u, at_v = self._samplers_of(region)
            (uu,) = at_u(t)
            (vv,) = at_v(t)
        uu = np.asarray(uu, dtype=float)
        vv = np.asarray(vv, dtype=float)
        self._slot_key[slot] = None  # a half-written slot holds nothing
        speed = self._write(slot, region, uu, vv, t)
        self._slot_key[slot] = key
        self._slot_region[slot] = region
        self._slot_speed[slot] = speed
        self.samples += 1
        if key in self._seen:
            self.resampled += 1
        self._seen.add(key)
        if shared is not None and self._keep:
            if not isinstance(region, _Points):  # the open faces' values, zero on the others
                j0, j1, i0, i1 = region
                g = GHOST
                uu = self.stack_u[slot][g + j0:g + j1, g + i0:g + i1 + 1].copy()
                vv = self.stack_v[slot][g + j0:g + j1 + 1, g + i0:g + i1].copy()
            _shared_put(self.flow, shared, (region, uu, vv, speed))

    def _write(self, slot: int, region, uu: np.ndarray, vv: np.ndarray, t: float) -> float:
        # the sampled values into the slot (a box: zero on closed faces); returns the largest
        # speed, or raises FlowError at a missing value on an open face
        if isinstance(region, _Points):
            big_u = region.write("u", uu, self.stack_u[slot], t)
            big_v = region.write("v", vv, self.stack_v[slot], t)
            return float(np.hypot(big_u, big_v))
        grid, g = self.grid, GHOST
        j0, j1, i0, i1 = region
        du = self.stack_u[slot][g + j0:g + j1, g + i0:g + i1 + 1]
        dv = self.stack_v[slot][g + j0:g + j1 + 1, g + i0:g + i1]
        speeds = []
        us, vs, uo, vo = self._faces
        for name, arr, sampled, strict, dst in (
                ("u", uu, us[j0:j1, i0:i1 + 1], uo[j0:j1, i0:i1 + 1], du),
                ("v", vv, vs[j0:j1 + 1, i0:i1], vo[j0:j1 + 1, i0:i1], dv)):
            big, j, i = _store(arr, sampled, strict, dst)
            if j >= 0:
                xs = grid.xf[i0:] if name == "u" else grid.xc[i0:]
                ys = grid.yc[j0:] if name == "u" else grid.yf[j0:]
                raise FlowError.not_finite(name, arr[j, i], xs[i], ys[j], t)
            speeds.append(big)
        return float(np.hypot(*speeds))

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
            # the two knots around t, as long as t stays between them and their slots hold
            # them (a step's time falls between the same two records again and again)
            last = self._interval
            if last is not None and last[0] <= t < last[1] and \
                    self._slot_key[last[2][0]] == ("k", last[0]) and \
                    self._slot_key[last[2][1]] == ("k", last[1]):
                ta, tb, slots = last
            else:
                knots = np.asarray(self.flow.time_knots(t, t), dtype=float)
                k = int(np.clip(np.searchsorted(knots, t, side="right") - 1, 0, knots.size - 2))
                ta, tb = float(knots[k]), float(knots[k + 1])
                slots = self._ensure([(("k", ta), ta), (("k", tb), tb)])
                self._interval = (ta, tb, slots)
            th = (t - ta) / (tb - ta)
            w = [1.0 - th, th]
        else:
            d = self.spacing
            n = int(np.floor(t / d))
            th = t / d - n
            if self._last[0] != n:  # the four nodes around t change once per lattice interval
                nodes = [n - 1, n, n + 1, n + 2]
                self._last = (n, np.asarray(self._ensure([(("l", q), q * d) for q in nodes]),
                                            dtype=np.int64))
            x = th + 1.0  # position in units of d from node n - 1
            w = np.array([
                -(x - 1) * (x - 2) * (x - 3) / 6.0,
                x * (x - 2) * (x - 3) / 2.0,
                -x * (x - 1) * (x - 3) / 2.0,
                x * (x - 1) * (x - 2) / 6.0,
            ])
            return self._last[1], w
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

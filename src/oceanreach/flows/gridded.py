"""A flow given on a rectilinear grid by an :class:`xarray.Dataset` (an ocean forecast).

Velocity is interpolated bilinearly in space and linearly in time between records. Land is NaN
in ocean files, or given as a mask; a land corner does not poison a sea point: the weights of the
sea corners are renormalised, and only a point whose four corners are all land gets NaN.
"""

from __future__ import annotations

from collections import OrderedDict

import numpy as np
import xarray as xr
from numba import njit

from oceanreach.errors import FlowError, InvalidInput, shown
from oceanreach.flows.base import Flow, _components

__all__ = ["GriddedFlow"]

#: Bytes of cleaned records (NaN → 0, sea mask) kept per flow, least recently used first out:
#: the formation's short solves go back and forth over the same records.
_CACHE_BYTES = 256 * 2**20
_NO_SEA = np.zeros((2, 0))
_UV = np.array([0, 1], dtype=np.int64)


def _sorter(name: str, values: np.ndarray):
    """Indexer that sorts a 1-D coordinate into strictly increasing order (a view if possible)."""
    d = np.diff(values)
    if np.all(d > 0):
        return slice(None)
    if np.all(d < 0):
        return slice(None, None, -1)
    order = np.argsort(values, kind="stable")
    dup = np.flatnonzero(np.diff(values[order]) == 0)
    if dup.size:
        raise InvalidInput(
            f"coordinate {name!r} repeats the value {values[order][dup[0]]:g}; "
            "its values must be distinct"
        )
    return order


@njit(cache=True)
def _bilinear_kernel(rec, comps, iy, fy, ix, fx, weight, out):  # pragma: no cover - compiled
    """``out[p] += weight * `` the bilinear value of ``rec[comps[p]]`` (u: 0, v: 1) at cells ``(iy, ix)``
    and fractions ``(fy, fx)`` (arrays (ny, nx), possibly broadcast: zero strides). With a sea
    mask ``rec[2]`` the weights of the sea corners are renormalised, and a point whose four
    corners are land gets NaN."""
    ny, nx = iy.shape
    masked = rec.shape[0] == 3
    if iy.strides[1] == 0 and fy.strides[1] == 0 and 1 <= comps.size <= 2:
        # points on rows (a grid): j is fixed along each row
        for a in range(ny):
            j, wy = iy[a, 0], fy[a, 0]
            _bilinear_row(rec, comps, j, wy, ix[a], fx[a], weight, out[:, a], masked)
        return
    for a in range(ny):
        for b in range(nx):
            j, i, wy, wx = iy[a, b], ix[a, b], fy[a, b], fx[a, b]
            w00, w01 = (1.0 - wy) * (1.0 - wx), (1.0 - wy) * wx
            w10, w11 = wy * (1.0 - wx), wy * wx
            scale = weight
            if masked:
                sea = (w00 * rec[2, j, i] + w01 * rec[2, j, i + 1]
                       + w10 * rec[2, j + 1, i] + w11 * rec[2, j + 1, i + 1])
                scale = weight / sea if sea > 0.0 else np.nan
            for p in range(comps.size):
                q = comps[p]
                out[p, a, b] += scale * (w00 * rec[q, j, i] + w01 * rec[q, j, i + 1]
                                         + w10 * rec[q, j + 1, i] + w11 * rec[q, j + 1, i + 1])


@njit(cache=True)
def _bilinear_row(rec, comps, j, wy, ix, fx, weight, out, masked):  # pragma: no cover - compiled
    # _bilinear_kernel along one row of points that share the source rows j, j + 1: the same
    # arithmetic, on row views (no index arithmetic in j inside the loop)
    one = np.uint64(1)
    m0, m1 = rec[2 if masked else 0, j], rec[2 if masked else 0, j + 1]
    two = comps.size == 2
    a0, a1 = rec[comps[0], j], rec[comps[0], j + 1]
    b0, b1 = rec[comps[-1], j], rec[comps[-1], j + 1]
    for b in range(ix.size):
        i, wx = np.uint64(ix[b]), fx[b]
        w00, w01 = (1.0 - wy) * (1.0 - wx), (1.0 - wy) * wx
        w10, w11 = wy * (1.0 - wx), wy * wx
        scale = weight
        if masked:
            sea = w00 * m0[i] + w01 * m0[i + one] + w10 * m1[i] + w11 * m1[i + one]
            scale = weight / sea if sea > 0.0 else np.nan
        out[0, b] += scale * (w00 * a0[i] + w01 * a0[i + one] + w10 * a1[i] + w11 * a1[i + one])
        if two:
            out[1, b] += scale * (w00 * b0[i] + w01 * b0[i + one] + w10 * b1[i] + w11 * b1[i + one])


@njit(cache=True)
def _corner_weights(iy, fy, ix, fx, nx, flat, w):  # pragma: no cover - compiled
    # the points' south-west corners (flat indices in a record plane of nx columns) and their
    # four bilinear weights, as _bilinear_kernel computes them
    for p in range(flat.size):
        wy, wx = fy[p], fx[p]
        flat[p] = iy[p] * nx + ix[p]
        w[0, p] = (1.0 - wy) * (1.0 - wx)
        w[1, p] = (1.0 - wy) * wx
        w[2, p] = wy * (1.0 - wx)
        w[3, p] = wy * wx


@njit(cache=True)
def _sea_weights(mask, nx, flat, w, sea):  # pragma: no cover - compiled
    # the weight of the sea corners at each point, as _bilinear_kernel computes it, and its
    # inverse (NaN where all four corners are land)
    for p in range(flat.size):
        f = flat[p]
        s = (w[0, p] * mask[f] + w[1, p] * mask[f + 1]
             + w[2, p] * mask[f + nx] + w[3, p] * mask[f + nx + 1])
        sea[0, p] = s
        sea[1, p] = 1.0 / s if s > 0.0 else np.nan


@njit(cache=True)
def _bilinear_cached(plane, comps, nx, flat, w, sea, weight, out):  # pragma: no cover - compiled
    """_bilinear_kernel with the corners and weights found once (``plane``: the record as
    ``(c, ny · nx)``; ``sea``: the sea weights of its mask and their inverses, or empty without
    land): the same arithmetic, for points sampled at many times."""
    masked = sea.shape[1] > 0
    for p in range(flat.size):
        f = flat[p]
        scale = weight
        if masked:  # (sea[1] = 1 / sea[0], the scale of a single record)
            scale = sea[1, p] if weight == 1.0 else (weight / sea[0, p] if sea[0, p] > 0.0 else np.nan)
        for c in range(comps.size):
            r = plane[comps[c]]
            out[c, p] += scale * (w[0, p] * r[f] + w[1, p] * r[f + 1]
                                  + w[2, p] * r[f + nx] + w[3, p] * r[f + nx + 1])


@njit(cache=True)
def _bilinear_point(rec, j, wy, i, wx, weight):  # pragma: no cover - compiled
    # _bilinear_kernel's value at one point: weight × (u, v)
    w00, w01 = (1.0 - wy) * (1.0 - wx), (1.0 - wy) * wx
    w10, w11 = wy * (1.0 - wx), wy * wx
    scale = weight
    if rec.shape[0] == 3:
        sea = (w00 * rec[2, j, i] + w01 * rec[2, j, i + 1]
               + w10 * rec[2, j + 1, i] + w11 * rec[2, j + 1, i + 1])
        scale = weight / sea if sea > 0.0 else np.nan
    u = scale * (w00 * rec[0, j, i] + w01 * rec[0, j, i + 1]
                 + w10 * rec[0, j + 1, i] + w11 * rec[0, j + 1, i + 1])
    v = scale * (w00 * rec[1, j, i] + w01 * rec[1, j, i + 1]
                 + w10 * rec[1, j + 1, i] + w11 * rec[1, j + 1, i + 1])
    return u, v


@njit(cache=True)
def _locate_kernel(c, table, w, q, cell, frac):  # pragma: no cover - compiled
    # the cell i with c[i] <= q <= c[i+1] from the lattice table, and the fraction along it
    last = c.size - 2
    for k in range(q.size):
        b = min(max(int((q[k] - c[0]) / w), 0), table.size - 1)
        i = table[b]
        if i < last and q[k] >= c[i + 1]:
            i += 1
        cell[k] = i
        frac[k] = (q[k] - c[i]) / (c[i + 1] - c[i])


class _Axis:
    """A sorted coordinate and a lookup table of its cells on a lattice of spacing
    ``w = min(diff(c))`` (at most one node per bin), so that locating a point is a table read
    and one comparison instead of a binary search."""

    def __init__(self, c: np.ndarray) -> None:
        self.c = c
        self.w = float(np.diff(c).min())
        bins = int(np.ceil((c[-1] - c[0]) / self.w)) + 1
        self.table = None
        if bins <= 4_000_000:
            lattice = c[0] + self.w * np.arange(bins)
            self.table = np.clip(np.searchsorted(c, lattice, side="right") - 1, 0, c.size - 2)

    def locate(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cell index ``i`` (``c[i] <= q <= c[i+1]``) and fraction along it, for q inside."""
        c = self.c
        if self.table is None:
            i = np.clip(np.searchsorted(c, q, side="right") - 1, 0, c.size - 2)
            return i, (q - c[i]) / (c[i + 1] - c[i])
        flat = np.ascontiguousarray(q, dtype=float).reshape(-1)
        i = np.empty(flat.size, dtype=np.int64)
        f = np.empty(flat.size)
        _locate_kernel(c, self.table, self.w, flat, i, f)
        return i.reshape(np.shape(q)), f.reshape(np.shape(q))

    def locate_one(self, q: float) -> tuple[int, float]:
        """:meth:`locate` for one value."""
        c = self.c
        if self.table is None:
            i = min(max(int(np.searchsorted(c, q, side="right")) - 1, 0), c.size - 2)
        else:
            i = int(self.table[min(max(int((q - c[0]) / self.w), 0), self.table.size - 1)])
            if i < c.size - 2 and q >= c[i + 1]:
                i += 1
        return i, (q - c[i]) / (c[i + 1] - c[i])


class _Corners:
    """The south-west corners (flat indices in a record plane) and bilinear weights of a
    sampler's points, and the sea weights of the flow's first land mask (see
    :func:`_bilinear_cached`)."""

    def __init__(self) -> None:
        self.calls = 0
        self.flat = self.weights = self._sea = None
        self.nx = 0

    def find(self, iy, fy, ix, fx, nx: int) -> None:
        n = iy.size
        self.nx = nx
        self.flat = np.empty(n, dtype=np.int64)
        self.weights = np.empty((4, n))
        _corner_weights(iy.reshape(-1), fy.reshape(-1), ix.reshape(-1), fx.reshape(-1), nx,
                        self.flat, self.weights)

    def sea(self, mask: np.ndarray) -> np.ndarray:
        if self._sea is None:
            self._sea = np.empty((2, self.flat.size))
            _sea_weights(mask.reshape(-1), self.nx, self.flat, self.weights, self._sea)
        return self._sea


def _land_mask(ds, land, y: str, x: str) -> tuple[np.ndarray | None, str | None]:
    """``GriddedFlow(land=...)`` as a bool array in the dataset's ``(y, x)`` order (True on
    land) and the label an error names it by; ``(None, None)`` for None."""
    if land is None:
        return None, None
    label = "<mask>"
    if isinstance(land, str):
        if land not in ds.variables:
            raise InvalidInput(f"GriddedFlow land={land!r}: no such variable; the dataset has "
                               f"{sorted(map(str, ds.data_vars))}")
        land, label = ds[land], repr(land)
    if isinstance(land, xr.DataArray):
        if set(land.dims) != {y, x}:
            raise InvalidInput(f"GriddedFlow land={label}: dimensions {tuple(map(str, land.dims))}; "
                               f"need ({y!r}, {x!r}), True on land")
        land = land.transpose(y, x).values
    if not isinstance(land, np.ndarray | list | tuple):
        raise InvalidInput(f"GriddedFlow land = {shown(land)}: need None, a variable name or "
                           "an array of bool (y, x), True on land")
    mask = np.asarray(land)
    want = (ds.sizes[y], ds.sizes[x])
    if mask.shape != want:
        raise InvalidInput(f"GriddedFlow land: shape {mask.shape}; need (y, x) = {want}, True on land")
    if mask.dtype != bool:
        odd = ~np.isin(mask, (0, 1)) if np.issubdtype(mask.dtype, np.number) else np.ones(mask.shape, bool)
        if odd.any():
            raise InvalidInput(f"GriddedFlow land: values such as {shown(mask[odd].tolist()[0], 20)} "
                               f"(dtype {mask.dtype}); need booleans (True on land)")
        mask = mask != 0
    return mask, label


class GriddedFlow(Flow):
    """Velocity ``(u, v)`` on a rectilinear ``(time, y, x)`` grid, interpolated linearly.

    Parameters
    ----------
    ds : xarray.Dataset
        Holds the velocity components on dimensions ``(time, y, x)`` in any order, or on
        ``(y, x)`` for a steady flow. ``x`` and ``y`` need 1-D coordinates with at least two
        distinct values each; decreasing (or unsorted) coordinates, such as latitude stored
        north to south, are sorted. The data may be lazy (dask or an open netCDF file): only
        the records needed are loaded, a few at a time.
    u, v, x, y, time : str
        Names of the two velocity variables and of the x, y and time dimensions. When the
        variables have no ``time`` dimension, or it holds a single record, the flow is steady.
    land : None, str or array of bool (y, x), optional
        Which nodes are land. None (the default): NaN marks land, as in ocean files; a node
        where u or v is NaN is land for both, record by record. A variable of ``ds`` on
        ``(y, x)``, or an array in the dataset's ``(y, x)`` order, True on land: the nodes
        it marks are land whatever they hold (NaN, typically), and u and v must be finite at
        every other node of every record, a NaN there being a gap in the sea. Either way
        ``±inf`` is refused: it is neither a current nor a land mark.

    Raises
    ------
    FlowError
        At the first value that is not finite in the sea (±inf, or NaN at a sea node of
        ``land``), naming the variable, the value, the node's (x, y) and the record's time:
        when the flow is made for data in memory, when a record is loaded for lazy data.

    Attributes
    ----------
    steady : bool
        True when the dataset has no time dimension or a single record.
    time_origin : numpy.datetime64 or None
        When the time coordinate is datetime64, times ``t`` given to and returned by this flow
        are float seconds since this instant (the earliest record); convert a date with
        ``(date - flow.time_origin) / np.timedelta64(1, "s")``. None for a float time
        coordinate, whose values are used as they are.
    """

    samples_by_point = True  # (interpolation costs the same per point on a grid or off it)

    def __init__(self, ds, *, u="u", v="v", x="x", y="y", time="time", land=None) -> None:
        if not isinstance(ds, xr.Dataset):
            raise InvalidInput(f"GriddedFlow(ds={type(ds).__name__}): ds must be an xarray.Dataset")
        names = sorted(map(str, ds.data_vars))
        for role, name in (("u", u), ("v", v)):
            if name not in ds.data_vars:
                raise InvalidInput(
                    f"GriddedFlow {role}={name!r}: no such variable; the dataset has {names}"
                )
        da_u, da_v = ds[u], ds[v]
        for role, da in (("u", da_u), ("v", da_v)):
            if not np.issubdtype(da.dtype, np.number):
                raise InvalidInput(f"variable {da.name!r} has dtype {da.dtype}; need numbers")
            for dname in (x, y):
                if dname not in da.dims:
                    raise InvalidInput(
                        f"GriddedFlow dimension {dname!r} not in {role}={da.name!r}, whose "
                        f"dimensions are {tuple(map(str, da.dims))}; pass x=..., y=... by name"
                    )
        if set(da_u.dims) != set(da_v.dims):
            raise InvalidInput(
                f"u={u!r} has dimensions {tuple(map(str, da_u.dims))} but v={v!r} has "
                f"{tuple(map(str, da_v.dims))}; they must match"
            )
        dims = (time, y, x) if time in da_u.dims else (y, x)
        extra = [str(d) for d in da_u.dims if d not in dims]
        if extra:
            raise InvalidInput(
                f"u={u!r} has dimensions {tuple(map(str, da_u.dims))}, extra {extra} beyond "
                f"{(time, y, x)}: pass time=... if one is the time dimension, else select one "
                f"index, e.g. ds.isel({extra[0]}=0)"
            )
        self._u = da_u.transpose(*dims)
        self._v = da_v.transpose(*dims)
        self._names = {"u": u, "v": v, "x": x, "y": y, "time": time}

        self._xc, self._xi = self._space_coord(ds, x)
        self._yc, self._yi = self._space_coord(ds, y)
        self._xa, self._ya = _Axis(self._xc), _Axis(self._yc)
        self._bounds = ((float(self._xc[0]), float(self._xc[-1])), (float(self._yc[0]), float(self._yc[-1])))
        self._tc, self._ti, self.time_origin = self._time_coord(ds, time, time in da_u.dims)
        self.steady = self._tc.size <= 1
        self._records: OrderedDict[int, np.ndarray] = OrderedDict()
        self._speeds: dict[int, float] = {}
        self._last_span = None  # (t_i, t_i+1, record i, record i+1) of the latest interval
        # the first record's sea mask (False when it has no land), and per record seen whether
        # its own mask is the same: samplers then keep their points' sea weights
        self._mask: np.ndarray | bool | None = None
        self._same_mask: dict[int, bool] = {}
        self._last_bound = None  # (t0 range, t1 range, bound) of the latest max_speed
        # the land mask as given (the dataset's order) and on the sorted coordinates, or None
        self._land_given, self._land_label = _land_mask(ds, land, y, x)
        self._land = None if self._land_given is None else self._land_given[self._yi][:, self._xi]
        if isinstance(self._u.data, np.ndarray) and isinstance(self._v.data, np.ndarray):
            for k in range(max(self._tc.size, 1)):  # in memory: checked now, not at first use
                self._sea(k, self._components(k))

    def scaled(self, factor: float) -> GriddedFlow:
        """The same flow with both components multiplied by ``factor`` (lazily when the data
        are): a current known to a relative accuracy, for sensitivity studies."""
        n = self._names
        ds = xr.Dataset({n["u"]: self._u * float(factor), n["v"]: self._v * float(factor)})
        return GriddedFlow(ds, **n, land=self._land_given)

    @staticmethod
    def _coord(ds, name, what):
        if name not in ds.coords or ds.coords[name].dims != (name,):
            raise InvalidInput(
                f"{what} dimension {name!r} needs a 1-D coordinate of the same name (a "
                f"rectilinear grid); the dataset's coordinates are {sorted(map(str, ds.coords))}"
            )
        return ds.coords[name].values

    @classmethod
    def _space_coord(cls, ds, name):
        c = cls._coord(ds, name, "space")
        if not np.issubdtype(c.dtype, np.number) or not np.all(np.isfinite(c)):
            raise InvalidInput(f"coordinate {name!r} = {c!r}: need finite numbers")
        if c.size < 2:
            raise InvalidInput(
                f"coordinate {name!r} has {c.size} point(s); interpolation needs at least 2"
            )
        c = c.astype(float)
        idx = _sorter(name, c)
        return np.ascontiguousarray(c[idx]), idx

    @classmethod
    def _time_coord(cls, ds, name, present):
        if not present:
            return np.zeros(0), None, None
        c, origin = cls._coord(ds, name, "time"), None
        if np.issubdtype(c.dtype, np.datetime64) and c.size and not np.any(np.isnat(c)):
            origin = c.min()
            c = (c - origin) / np.timedelta64(1, "s")
        elif np.issubdtype(c.dtype, np.timedelta64) and not np.any(np.isnat(c)):
            c = c / np.timedelta64(1, "s")
        if not np.issubdtype(c.dtype, np.number) or c.size == 0 or not np.all(np.isfinite(c)):
            raise InvalidInput(
                f"time coordinate {name!r} = {c!r}: need one or more finite numbers or "
                "datetime64 values (convert cftime dates with ds.convert_calendar('standard'))"
            )
        c = c.astype(float)
        idx = _sorter(name, c) if c.size > 1 else slice(None)
        return np.ascontiguousarray(c[idx]), np.arange(c.size)[idx], origin

    # -- data ---------------------------------------------------------------------------------

    def _record(self, k: int) -> np.ndarray:
        """Record ``k`` (in time order) as an array ``(c, ny, nx)`` holding u and v and, when the
        record has land, the sea mask (c = 3; u = v = 0 on land) that renormalises weights."""
        if k in self._records:
            self._records.move_to_end(k)
            return self._records[k]
        comps = self._components(k)
        sea = self._sea(k, comps)
        land = not sea.all()
        rec = np.empty((3 if land else 2, *sea.shape))
        rec[0], rec[1] = comps
        if land:
            rec[:2, ~sea] = 0.0
            rec[2] = sea
        if self._mask is None:
            self._mask = rec[2].copy() if land else False
        self._same_mask[k] = (not land) if self._mask is False else (
            land and np.array_equal(rec[2], self._mask))
        self._records[k] = rec
        while len(self._records) > 2 and len(self._records) * rec.nbytes > _CACHE_BYTES:
            self._records.popitem(last=False)
        return rec

    def _components(self, k: int) -> list[np.ndarray]:
        """Record ``k`` (in time order) as u and v, float arrays ``(ny, nx)`` on the sorted
        coordinates (views of data in memory)."""
        comps = []
        for da in (self._u, self._v):
            data = da.data
            if isinstance(data, np.ndarray):  # in memory: index the array itself
                a = data[int(self._ti[k])] if self._ti is not None else data
            else:  # lazy (dask, an open file): load this record only
                if self._ti is not None:
                    da = da.isel({self._names["time"]: int(self._ti[k])})
                a = da.values
            comps.append(np.asarray(a, dtype=float)[self._yi][:, self._xi])
        return comps

    def _sea(self, k: int, comps: list[np.ndarray]) -> np.ndarray:
        """The sea nodes of record ``k``: those off the land mask, or without one those where u
        and v are not NaN. Raises :class:`FlowError` at the first value that is not finite
        there."""
        finite = np.isfinite(comps[0]) & np.isfinite(comps[1])
        if finite.all():
            return finite if self._land is None else ~self._land
        for role, a in zip("uv", comps, strict=True):
            bad = np.isinf(a) if self._land is None else ~np.isfinite(a) & ~self._land
            if bad.any():
                raise self._not_finite(k, role, a, bad)
        return finite if self._land is None else ~self._land

    def _not_finite(self, k: int, role: str, values: np.ndarray, bad: np.ndarray) -> FlowError:
        j, i = np.unravel_index(int(np.argmax(bad)), bad.shape)
        name = self._names[role]
        var = repr(name) if name == role else f"{name!r} ({role})"
        at = f"(x, y) = ({self._xc[i]:g}, {self._yc[j]:g}){self._when(k)}"
        count = f"({int(bad.sum())} such node(s) in this record)"
        if self._land is None:
            return FlowError(f"GriddedFlow variable {var} is {values[j, i]} at {at} {count}; currents "
                             "must be finite (land is NaN, or True in a mask passed as land=...)")
        return FlowError(f"GriddedFlow variable {var} is {values[j, i]} at {at}, a sea node of "
                         f"land={self._land_label} {count}; currents must be finite in the sea: fill "
                         "the gap, or mark the node as land")

    def _when(self, k: int) -> str:
        # the time of record k, as a message says it
        if self._tc.size == 0:
            return " of the steady field"
        t = float(self._tc[k])
        if self.time_origin is None:
            return f", t = {t:g}"
        date = (self.time_origin + np.timedelta64(round(t * 1e3), "ms")).astype("datetime64[s]")
        return f", t = {t:g} ({date})"

    def _bracket(self, t: float) -> list[tuple[int, float]]:
        """Records and weights whose linear combination gives the flow at time ``t``."""
        if self.steady:
            return [(0, 1.0)]
        t = float(t)
        lo, hi = self.time_span()
        # times computed as sums of steps miss the records by round-off: within 1e-9 of the
        # span, a time is the end record itself
        slack = 1e-9 * (hi - lo)
        if lo - slack <= t < lo:
            t = lo
        elif hi < t <= hi + slack:
            t = hi
        if not lo <= t <= hi:
            raise FlowError(
                f"t = {t:g} is outside the flow's time span [{lo:g}, {hi:g}]{self._unit()}; "
                "evaluate the flow inside it"
            )
        tc = self._tc
        i = min(int(np.searchsorted(tc, t, side="right")) - 1, tc.size - 2)
        a = (t - tc[i]) / (tc[i + 1] - tc[i])
        if a == 0.0:
            return [(i, 1.0)]
        if a == 1.0:
            return [(i + 1, 1.0)]
        return [(i, 1.0 - a), (i + 1, a)]

    def _unit(self) -> str:
        return "" if self.time_origin is None else f" (seconds since {self.time_origin})"

    # -- Flow interface -----------------------------------------------------------------------

    @property
    def extent(self) -> tuple[tuple[float, float], tuple[float, float]]:
        """``((x0, x1), (y0, y1))``, the bounds of the grid."""
        return (float(self._xc[0]), float(self._xc[-1])), (float(self._yc[0]), float(self._yc[-1]))

    def velocity(self, x, y, t: float) -> tuple[np.ndarray, np.ndarray]:
        """Velocity at points ``(x, y)`` and time ``t`` (ignored when steady).

        Parameters
        ----------
        x, y : array_like
            Broadcastable coordinates. Interpolation weights are found along x and along y
            separately, so a grid sampled as ``x`` of shape ``(1, nx)`` and ``y`` of shape
            ``(ny, 1)`` costs a search over ``nx + ny`` values only.
        t : float
            Time, inside :meth:`time_span`.

        Returns
        -------
        u, v : numpy.ndarray
            Float arrays of the broadcast shape; NaN where all four corners are land.

        Raises
        ------
        FlowError
            If a point is outside :attr:`extent` or ``t`` outside :meth:`time_span`.
        """
        if np.size(x) == 1 and np.size(y) == 1 and np.ndim(x) <= 1 and np.ndim(y) <= 1:
            u, v = self._at_point(float(np.ravel(x)[0]), float(np.ravel(y)[0]), t)
            if np.ndim(x) == 0 and np.ndim(y) == 0:
                return u, v
            return np.array([u]), np.array([v])
        x, y = np.asarray(x), np.asarray(y)
        if x.ndim == 1 and x.size and y.shape == x.shape and x.dtype == y.dtype == np.float64:
            return self._at_points(x, y, t)
        return self.sampler(x, y)(t)

    def _at_points(self, x: np.ndarray, y: np.ndarray, t: float):
        # velocity() at a 1-D array of points (the rays' and the tracks' many calls): a
        # sampler's first call, without making the sampler
        (x0, x1), (y0, y1) = self._bounds
        if not (x0 <= x.min() and x.max() <= x1 and y0 <= y.min() and y.max() <= y1):
            return self.sampler(x, y)(t)  # (raises the extent error, NaN included)
        ix, fx = self._xa.locate(x)
        iy, fy = self._ya.locate(y)
        n = x.size
        out = np.zeros((2, 1, n))
        for k, w in self._bracket(t):
            _bilinear_kernel(self._record(k), _UV, iy.reshape(1, n), fy.reshape(1, n),
                             ix.reshape(1, n), fx.reshape(1, n), w, out)
        return out[0, 0], out[1, 0]

    def _at_point(self, x: float, y: float, t: float):
        # velocity() at one point (the backtracking's many calls): the same arithmetic, without
        # the arrays
        (x0, x1), (y0, y1) = self._bounds
        if not (x0 <= x <= x1 and y0 <= y <= y1):
            self.sampler(np.array([x]), np.array([y]))  # raises the extent error
        ix, fx = self._xa.locate_one(x)
        iy, fy = self._ya.locate_one(y)
        u = v = 0.0
        for rec, w in self._terms(t):
            du, dv = _bilinear_point(rec, iy, fy, ix, fx, w)
            u += du
            v += dv
        return np.float64(u), np.float64(v)

    def _terms(self, t: float) -> list:
        # _bracket(t) with the records themselves; inside the interval of the latest call, from
        # that interval (a route's and an integrator's times fall between the same two records
        # again and again)
        span = self._last_span
        if span is not None and span[0] < t < span[1]:
            lo, hi, ra, rb = span
            a = (t - lo) / (hi - lo)
            if 0.0 < a < 1.0:  # (else the end record alone, as _bracket gives it)
                return [(ra, 1.0 - a), (rb, a)]
        terms = self._bracket(t)
        if len(terms) == 2:
            (i, _), (j, _) = terms
            self._last_span = (float(self._tc[i]), float(self._tc[j]), self._record(i), self._record(j))
        return [(self._record(k), w) for k, w in terms]

    def velocity_at(self, x: float, y: float, t: float) -> tuple[float, float]:
        u, v = self._at_point(float(x), float(y), t)
        return float(u), float(v)

    def sampler(self, x, y, components: tuple[str, ...] = ("u", "v")):
        """The velocity at fixed points ``(x, y)`` as a function of time: ``at(t)`` returns the
        arrays of ``components`` (``"u"``, ``"v"``) in that order. The points are checked
        against :attr:`extent` and located on the grid once, so that each call only
        interpolates (see :meth:`velocity` for the arguments and errors)."""
        comps = np.array(_components(components), dtype=np.int64)
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        try:
            shape = np.broadcast_shapes(x.shape, y.shape)
        except ValueError:
            raise InvalidInput(
                f"x of shape {x.shape} and y of shape {y.shape} do not broadcast"
            ) from None
        (x0, x1), (y0, y1) = self.extent
        out_x, out_y = ~((x >= x0) & (x <= x1)), ~((y >= y0) & (y <= y1))
        if out_x.any() or out_y.any():
            bad = np.broadcast_to(out_x, shape) | np.broadcast_to(out_y, shape)
            j = np.unravel_index(np.argmax(bad), shape)
            px, py = np.broadcast_to(x, shape)[j], np.broadcast_to(y, shape)[j]
            raise FlowError(
                f"point (x={px:g}, y={py:g}) is outside the flow's extent x in [{x0:g}, {x1:g}], "
                f"y in [{y0:g}, {y1:g}] ({int(bad.sum())} of {bad.size} points outside); "
                "keep the domain inside the data"
            )
        ix, fx = self._xa.locate(x)
        iy, fy = self._ya.locate(y)

        plane = (1, shape[0]) if len(shape) == 1 else ((1, 1) if not shape else
                                                      (int(np.prod(shape[:-1])), shape[-1]))
        args = [np.broadcast_to(a, shape).reshape(plane) for a in (iy, fy, ix, fx)]

        # points off a lattice keep their corners and weights once sampled a second time
        corners = None if args[0].strides[1] == 0 and args[1].strides[1] == 0 else _Corners()

        def at(t: float) -> tuple[np.ndarray, ...]:
            out = np.zeros((comps.size, *plane))
            terms = self._bracket(t)
            if corners is not None:
                corners.calls += 1
                if corners.calls == 2:
                    corners.find(*args, self._xc.size)
            for k, w in terms:
                rec = self._record(k)
                if corners is not None and corners.flat is not None and self._same_mask.get(k, False):
                    sea = corners.sea(self._mask) if rec.shape[0] == 3 else _NO_SEA
                    _bilinear_cached(rec.reshape(rec.shape[0], -1), comps, corners.nx, corners.flat,
                                     corners.weights, sea, w, out.reshape(comps.size, -1))
                else:
                    _bilinear_kernel(rec, comps, *args, w, out)
            return tuple(out.reshape((comps.size, *shape)))

        return at

    def time_span(self) -> tuple[float, float]:
        """First and last record times as floats (``(-inf, inf)`` when steady)."""
        if self.steady:
            return (-np.inf, np.inf)
        return float(self._tc[0]), float(self._tc[-1])

    def time_knots(self, t0: float, t1: float) -> np.ndarray | None:
        """Record times in ``[t0, t1]``, plus the last one before ``t0`` and the first one after
        ``t1`` when they exist. The flow is linear in time between consecutive knots. None when
        steady."""
        if t1 < t0:
            raise InvalidInput(f"time_knots(t0={t0:g}, t1={t1:g}): need t0 <= t1")
        if self.steady:
            return None
        start = max(int(np.searchsorted(self._tc, t0, side="left")) - 1, 0)
        stop = int(np.searchsorted(self._tc, t1, side="right")) + 1
        return self._tc[start:stop].copy()

    def max_speed(self, t0: float, t1: float) -> float:
        """Largest ``sqrt(u² + v²)`` at the grid nodes of the records that the flow on
        ``[t0, t1]`` interpolates between (land ignored; 0.0 if all land)."""
        if t1 < t0:
            raise InvalidInput(f"max_speed(t0={t0:g}, t1={t1:g}): need t0 <= t1")
        # Bilinear-in-space and linear-in-time interpolation, with the sea weights renormalised,
        # gives a convex combination of node velocities; |.| is convex, so the node maximum
        # bounds the speed everywhere in between.
        if self.steady:
            ks = range(1)
        else:
            # the records of the latest call, while t0 and t1 fall between the same records
            last = self._last_bound
            if last is not None and last[0] <= t0 < last[1] and last[2] < t1 <= last[3]:
                return last[4]
            tc, n = self._tc, self._tc.size
            lo = max(int(np.searchsorted(tc, t0, side="right")) - 1, 0)
            hi = min(int(np.searchsorted(tc, t1, side="left")), n - 1)
            ks = range(lo, max(hi, lo) + 1)
            # where t0 gives this lo, and t1 this hi
            window = (tc[lo] if lo > 0 else -np.inf, tc[lo + 1] if lo + 1 < n else np.inf,
                      tc[hi - 1] if hi > 0 else -np.inf, tc[hi] if hi < n - 1 else np.inf)
        for k in ks:
            if k not in self._speeds:
                rec = self._record(k)
                self._speeds[k] = float(np.hypot(rec[0], rec[1]).max())
        bound = max(self._speeds[k] for k in ks)
        if not self.steady:
            self._last_bound = (*(float(w) for w in window), bound)
        return bound

    def __repr__(self) -> str:
        n = self._names
        return (
            f"GriddedFlow(u={n['u']!r}, v={n['v']!r}, nx={self._xc.size}, ny={self._yc.size}, "
            f"records={max(self._tc.size, 1)}, steady={self.steady})"
        )

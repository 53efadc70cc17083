"""The uniform 2-D planning grid.

Cells are finite volumes: ``nx`` cells along x and ``ny`` along y, with centres at
``x0 + (i + 1/2) dx``. Arrays on the grid are indexed ``[j, i]`` (y first), as in xarray's
``(y, x)`` dimension order.
"""

from __future__ import annotations

import numbers
from dataclasses import dataclass, field

import numba as nb
import numpy as np

from oceanreach.coast import Coast
from oceanreach.errors import InvalidInput, shown

__all__ = ["MAX_CELLS", "Grid"]

_NO_LAND = np.zeros((1, 1), dtype=np.bool_)

#: Default bound on a grid's cells: at about :data:`SOLVE_BYTES_PER_CELL` a solve on 25 million
#: cells takes some 4 GiB, what a laptop can hold.
MAX_CELLS = 25_000_000
#: Peak memory of :func:`oceanreach.plan` per cell: the level-set buffers, the arrival-time
#: field, the coast's face arrays and the flow's samples (measured 171–173 bytes on 1000² and
#: 2000² grids). Kept level sets (among moving obstacles) add at most 1 GiB.
SOLVE_BYTES_PER_CELL = 172


def _count(value) -> int | None:
    # a cell count: an integer (Python or NumPy), never a bool, a float or a string
    if isinstance(value, bool | np.bool_) or not isinstance(value, numbers.Integral):
        return None
    return int(value)


def _extent(name: str, value) -> tuple[float, float]:
    """``value`` as the finite bounds ``(lower, upper)`` of an axis, upper > lower."""
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        lo = hi = float("nan")
    if not (np.isfinite(lo) and np.isfinite(hi) and hi > lo):
        raise InvalidInput(f"Grid.{name} = {shown(value)}: need finite (lower, upper) with "
                           "upper > lower")
    return lo, hi


def _shape(shape) -> tuple[int, int]:
    """``shape`` as two cell counts ``(nx, ny)``, each at least 4."""
    given = shown(shape)
    try:
        size = len(shape)
    except TypeError:
        raise InvalidInput(f"Grid.shape = {given}: need two integers (nx, ny) >= 4") from None
    if size != 2:
        raise InvalidInput(f"Grid.shape = {given}: need two integers (nx, ny) >= 4; got {size} values")
    counts = tuple(shape)
    for n in counts:
        if _count(n) is None:
            raise InvalidInput(f"Grid.shape = {given}: need two integers (nx, ny) >= 4; got "
                               f"{shown(n, 20)} ({type(n).__name__})")
    nx, ny = (int(n) for n in counts)
    if nx < 4 or ny < 4:
        raise InvalidInput(f"Grid.shape = {given}: need at least 4 cells along each axis")
    return nx, ny


def _check_size(shape: tuple[int, int], max_cells) -> int:
    """Raise :class:`InvalidInput` when ``shape`` has more than ``max_cells`` cells, with the
    memory it would take; return ``max_cells``."""
    limit = _count(max_cells)
    if limit is None or limit < 16:
        raise InvalidInput(f"Grid.max_cells = {shown(max_cells)}: need an integer >= 16 "
                           f"(default {MAX_CELLS:_})")
    cells = shape[0] * shape[1]
    if cells > limit:
        gib = 2.0**30
        raise InvalidInput(
            f"Grid.shape = {shape}: {cells:,} cells, more than max_cells = {limit:,}; one float64 "
            f"field takes {8 * cells / gib:.3g} GiB and a solve about "
            f"{SOLVE_BYTES_PER_CELL * cells / gib:.3g} GiB ({SOLVE_BYTES_PER_CELL} bytes a cell, plus "
            f"up to 1 GiB of kept level sets among moving obstacles): use fewer cells, or pass "
            f"max_cells={cells} if the machine has the memory")
    return limit


@nb.njit(cache=True)
def _dry(x, y, x0, y0, dx, dy, nx, ny, land, has_mask, out):  # pragma: no cover - compiled
    # Grid.dry for flat arrays of points (NaN coordinates are outside)
    for k in range(x.size):
        fi = np.floor((x[k] - x0) / dx)
        fj = np.floor((y[k] - y0) / dy)
        if not (0.0 <= fi < nx and 0.0 <= fj < ny):
            out[k] = True
        else:
            out[k] = has_mask and land[int(fj), int(fi)]


def _geometry_coast(grid: Grid, geometry) -> Coast:
    # the polygons' coast, built once (the mask comes from it in __post_init__)
    coast = grid.__dict__.get("_coast")
    if coast is None:
        geom = np.array([grid.x[0], grid.y[0], (grid.x[1] - grid.x[0]) / grid.shape[0],
                         (grid.y[1] - grid.y[0]) / grid.shape[1], grid.shape[0], grid.shape[1]])
        coast = Coast.from_polygons(geom, geometry)
        object.__setattr__(grid, "_coast", coast)
    return coast


@dataclass(frozen=True, kw_only=True, eq=False)
class Grid:
    """A uniform rectangular grid of ``shape = (nx, ny)`` cells over ``x`` × ``y``.

    Parameters
    ----------
    x, y : (float, float)
        Extent of the domain along each axis (lower, upper), in the flow's length unit.
    shape : (int, int)
        Number of cells ``(nx, ny)`` along x and along y.
    land : array of bool (ny, nx), or shapely (multi)polygons, optional
        Land, where the front never goes: a cell mask (True on land; the coast is then the
        outline of its land cells), or polygons in the grid's coordinates (the coast itself, at
        any scale: land thinner than a cell still blocks the front). :attr:`land` is then the
        mask of the cell centres inside the polygons, and :attr:`coast` the coast's geometry.
    max_cells : int
        Largest ``nx * ny`` accepted, default 25 000 000 (:data:`MAX_CELLS`). A solve keeps the
        arrival-time field and about twenty other fields of the grid's size (some 172 bytes a
        cell, 4 GiB at the default), and up to 1 GiB of level sets among moving obstacles; a
        larger grid is refused before anything is built on it, with its estimate. Raise it to
        plan on a larger grid on a machine with the memory.
    """

    x: tuple[float, float]
    y: tuple[float, float]
    shape: tuple[int, int]
    land: np.ndarray | None = field(default=None)
    max_cells: int = MAX_CELLS

    def __post_init__(self) -> None:
        for name in ("x", "y"):
            object.__setattr__(self, name, _extent(name, getattr(self, name)))
        nx, ny = _shape(self.shape)
        # before any work on the cells (rasterising polygons, the coast's face arrays)
        object.__setattr__(self, "max_cells", _check_size((nx, ny), self.max_cells))
        object.__setattr__(self, "shape", (nx, ny))
        geometry = None
        if self.land is not None and hasattr(self.land, "geom_type"):
            geometry = self.land
            object.__setattr__(self, "land", _geometry_coast(self, geometry).land)
        object.__setattr__(self, "_geometry", geometry)
        if self.land is not None:
            land = np.asarray(self.land, dtype=bool)
            if land.shape != (ny, nx):
                raise InvalidInput(
                    f"Grid.land has shape {land.shape}; it must be (ny, nx) = {(ny, nx)}"
                )
            land = land.copy()
            land.setflags(write=False)
            object.__setattr__(self, "land", land)
        object.__setattr__(self, "_has_land", self.land is not None and (
            bool(self.land.any()) or (geometry is not None and self.coast.edges.shape[0] > 0)))

    # ------------------------------------------------------------------ geometry
    @property
    def nx(self) -> int:
        return self.shape[0]

    @property
    def ny(self) -> int:
        return self.shape[1]

    @property
    def dx(self) -> float:
        return (self.x[1] - self.x[0]) / self.nx

    @property
    def dy(self) -> float:
        return (self.y[1] - self.y[0]) / self.ny

    @property
    def xc(self) -> np.ndarray:
        """Cell-centre x coordinates, shape (nx,)."""
        return self.x[0] + (np.arange(self.nx) + 0.5) * self.dx

    @property
    def yc(self) -> np.ndarray:
        """Cell-centre y coordinates, shape (ny,)."""
        return self.y[0] + (np.arange(self.ny) + 0.5) * self.dy

    @property
    def xf(self) -> np.ndarray:
        """x coordinates of the cell faces normal to x, shape (nx + 1,)."""
        return self.x[0] + np.arange(self.nx + 1) * self.dx

    @property
    def yf(self) -> np.ndarray:
        """y coordinates of the cell faces normal to y, shape (ny + 1,)."""
        return self.y[0] + np.arange(self.ny + 1) * self.dy

    @property
    def has_land(self) -> bool:
        """True when the grid has a coast: some cell is land, or polygons cross its faces."""
        return self._has_land

    @property
    def water(self) -> np.ndarray:
        """Boolean mask of water cells, shape (ny, nx)."""
        if self.land is None:
            return np.ones((self.ny, self.nx), dtype=bool)
        return ~self.land

    @property
    def geometry(self):
        """The land polygons this grid was given (shapely), or None for a mask."""
        return self._geometry

    @property
    def coast(self) -> Coast:
        """The coast the front sees (:class:`~oceanreach.coast.Coast`): its edges, and which faces
        between neighbouring cell centres it closes. Built once per grid."""
        coast = self.__dict__.get("_coast")
        if coast is None:
            if self._geometry is not None:
                coast = _geometry_coast(self, self._geometry)
            else:
                land = self.land if self.land is not None else np.zeros((self.ny, self.nx), bool)
                coast = Coast.from_mask(self._geom, land)
            object.__setattr__(self, "_coast", coast)
        return coast

    @property
    def corners(self) -> tuple[np.ndarray, np.ndarray]:
        """The coast's convex corners and the unit vectors from each into the water
        (:func:`oceanreach.corners.convex_corners`), where routes pulled taut may bend. Built
        once per grid."""
        corners = self.__dict__.get("_corners")
        if corners is None:
            from oceanreach.corners import convex_corners

            corners = convex_corners(self)
            object.__setattr__(self, "_corners", corners)
        return corners

    @property
    def _geom(self) -> np.ndarray:
        return np.array([self.x[0], self.y[0], self.dx, self.dy, self.nx, self.ny], dtype=float)

    def with_land(self, land) -> Grid:
        """A copy of this grid with land: a mask array, shapely polygons (grid coordinates), or a
        predicate ``land(x, y) -> bool array`` evaluated at the cell centres."""
        if callable(land) and not hasattr(land, "geom_type"):
            X, Y = np.meshgrid(self.xc, self.yc)
            land = np.asarray(land(X, Y), dtype=bool)
        return Grid(x=self.x, y=self.y, shape=self.shape, land=land, max_cells=self.max_cells)

    # ------------------------------------------------------------------ points
    def contains(self, x: float, y: float) -> bool:
        """True when (x, y) lies inside the domain (boundary included)."""
        return self.x[0] <= x <= self.x[1] and self.y[0] <= y <= self.y[1]

    def cell_of(self, x: float, y: float) -> tuple[int, int]:
        """Index ``(j, i)`` of the cell holding the point (clipped to the grid)."""
        i = int(np.clip(np.floor((x - self.x[0]) / self.dx), 0, self.nx - 1))
        j = int(np.clip(np.floor((y - self.y[0]) / self.dy), 0, self.ny - 1))
        return j, i

    def dry(self, x, y) -> np.ndarray:
        """For arrays of points: True where a point is on land or outside the domain."""
        x, y = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
        if x.shape != y.shape:
            x, y = np.broadcast_arrays(x, y)
        out = np.empty(x.shape, dtype=bool)
        if self.has_land:
            # (the domain's upper edges are outside, as in the cells' half-open ranges)
            with np.errstate(invalid="ignore"):
                out[...] = self.coast.on_land(x, y) | ~(x < self.x[1]) | ~(y < self.y[1])
            return out
        _dry(np.ascontiguousarray(x).reshape(-1), np.ascontiguousarray(y).reshape(-1),
             float(self.x[0]), float(self.y[0]), float(self.dx), float(self.dy), self.nx, self.ny,
             _NO_LAND, False, out.reshape(-1))
        return out

    def is_water(self, x: float, y: float) -> bool:
        """True when the point is in the domain and in the water (by the coast itself: on the
        coast counts as water)."""
        if not self.contains(x, y):
            return False
        if not self.has_land:
            return True
        return not bool(self.coast.on_land(x, y))

    def check_point(self, name: str, point: tuple[float, float]) -> tuple[float, float]:
        """Validate a start or goal point; raise :class:`InvalidInput` naming ``name``."""
        try:
            px, py = (float(v) for v in point)
        except (TypeError, ValueError):
            raise InvalidInput(f"{name} = {point!r}: need a pair of numbers (x, y)") from None
        if not (np.isfinite(px) and np.isfinite(py)):
            raise InvalidInput(f"{name} = {point!r}: coordinates must be finite")
        if not self.contains(px, py):
            raise InvalidInput(
                f"{name} = ({px:g}, {py:g}) lies outside the grid: x must be in "
                f"[{self.x[0]:g}, {self.x[1]:g}] and y in [{self.y[0]:g}, {self.y[1]:g}]"
            )
        if not self.is_water(px, py):
            raise InvalidInput(f"{name} = ({px:g}, {py:g}) lies on land; choose a point in the water")
        return px, py

    def __repr__(self) -> str:
        land = "" if self.land is None else f", land={int(self.land.sum())} cells"
        return f"Grid(x={self.x}, y={self.y}, shape={self.shape}{land})"

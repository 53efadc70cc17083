"""Lon/lat ↔ metres: a local conformal projection and a region gridded in it.

The planner works in SI metres on a uniform :class:`~oceanreach.grid.Grid`. This module is the
one place that turns geographic positions (degrees on WGS84) and east/north vector components
into planner coordinates and back.

Why transverse Mercator (rather than azimuthal equidistant)
-----------------------------------------------------------
The vehicle model (Eq. 1) moves at speed ``F`` relative to the water *in every direction*. A
conformal projection keeps that true on the map: its local scale ``k`` is the same in all
directions, so the map speed is ``k F`` whatever the heading, and a heading or a current differs
from its true direction only by the meridian convergence, a pure rotation. The azimuthal
equidistant projection is exact for distances from its centre but anisotropic elsewhere (over
the Philippine box its corners skew angles by 0.24° and stretch 0.2 % more one way than the
other), which the level-set equation cannot represent. PROJ's ellipsoidal ``tmerc`` (the
Poder/Engsager algorithm, requested explicitly) keeps full accuracy within 3900 km of the
central meridian; its only error for planning is ``k - 1 ≈ x² / (2 R²)``: 0.6 % at the eastern
and western edges of the 13° Philippine box, nothing along the central meridian. A region reports
the largest value as :attr:`GeoRegion.scale_error`; regions that would exceed
:data:`MAX_SCALE_ERROR` are refused.

Sign conventions: a heading is radians counter-clockwise from +x (as in
:class:`~oceanreach.planning.Route`); a bearing is degrees clockwise from true north in
[0, 360); the meridian convergence ``γ`` is the angle, counter-clockwise and in degrees, from
the grid's +y axis to true north.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
import pyproj

from oceanreach.errors import InvalidInput
from oceanreach.grid import Grid

__all__ = ["MAX_SCALE_ERROR", "GeoRegion", "LocalProjection"]

#: Largest point-scale error ``|k - 1|`` a :class:`GeoRegion` may have anywhere in its grid
#: (a 5 % error in every distance and arrival time; about 36° of longitude at the equator).
MAX_SCALE_ERROR = 0.05

# Points sampled along each edge of a region or grid to find its extent (the images of
# parallels are curves whose extremes may lie between the corners).
_EDGE_SAMPLES = 65


@functools.lru_cache(maxsize=64)
def _machinery(lon0: float, lat0: float) -> tuple[pyproj.Transformer, pyproj.Proj]:
    """The transformer (EPSG:4326 lon/lat → metres) and Proj (for scale factors), built once per
    centre. pyproj ≥ 3.1 makes both safe to share between threads."""
    crs = pyproj.CRS.from_proj4(
        f"+proj=tmerc +algo=poder_engsager +lon_0={lon0!r} +lat_0={lat0!r} +k_0=1 +x_0=0 +y_0=0 "
        "+datum=WGS84 +units=m +no_defs"
    )
    transformer = pyproj.Transformer.from_crs("EPSG:4326", crs, always_xy=True)
    return transformer, pyproj.Proj(crs)


def _floats(*arrays) -> list[np.ndarray]:
    return [np.asarray(a, dtype=float) for a in arrays]


def _check_lonlat(lon: np.ndarray, lat: np.ndarray) -> None:
    # NaN passes through (masked points); a latitude beyond a pole would come back as inf.
    # Longitudes are reduced about the central meridian by PROJ, so 0-360 values work too.
    bad = np.abs(lat) > 90
    if np.any(bad):
        raise InvalidInput(f"latitude = {lat[bad].flat[0]:g}: must be in [-90, 90] degrees")


@dataclass(frozen=True)
class LocalProjection:
    """Transverse Mercator on WGS84 centred at ``(lon0, lat0)``: x east, y north, in metres.

    ``(lon0, lat0)`` maps to ``(0, 0)`` with scale factor 1 (see the module notes for the
    choice of projection and its error).

    Parameters
    ----------
    lon0 : float
        Central meridian, degrees east in [-180, 180].
    lat0 : float
        Latitude of the origin, degrees north in [-90, 90].
    """

    lon0: float
    lat0: float

    def __post_init__(self) -> None:
        for name, lo, hi in (("lon0", -180.0, 180.0), ("lat0", -90.0, 90.0)):
            value = getattr(self, name)
            try:
                v = float(value)
            except (TypeError, ValueError):
                raise InvalidInput(f"LocalProjection.{name} = {value!r}: need a number of degrees") from None
            if not (lo <= v <= hi):
                raise InvalidInput(f"LocalProjection.{name} = {value!r}: must be in [{lo:g}, {hi:g}] degrees")
            object.__setattr__(self, name, v)

    @property
    def crs(self) -> pyproj.CRS:
        """The projected CRS (for writing grids with a CF ``grid_mapping``: ``crs.to_cf()``)."""
        return _machinery(self.lon0, self.lat0)[0].target_crs

    # ------------------------------------------------------------------ positions
    def forward(self, lon, lat) -> tuple[np.ndarray, np.ndarray]:
        """Project positions.

        Parameters
        ----------
        lon, lat : array_like
            Degrees east and north (broadcastable shapes; NaN passes through).

        Returns
        -------
        x, y : ndarray
            Metres east and north of the centre, in the broadcast shape (NumPy scalars for
            scalar input).
        """
        lon, lat = np.broadcast_arrays(*_floats(lon, lat))
        _check_lonlat(lon, lat)
        x, y = _machinery(self.lon0, self.lat0)[0].transform(lon, lat)
        return np.asarray(x)[()], np.asarray(y)[()]

    def inverse(self, x, y) -> tuple[np.ndarray, np.ndarray]:
        """Positions ``(x, y)`` in metres back to ``(lon, lat)`` in degrees (inverse of
        :meth:`forward`, same shapes)."""
        x, y = np.broadcast_arrays(*_floats(x, y))
        lon, lat = _machinery(self.lon0, self.lat0)[0].transform(x, y, direction="INVERSE")
        return np.asarray(lon)[()], np.asarray(lat)[()]

    # ------------------------------------------------------------------ local geometry
    def meridian_convergence(self, lon, lat) -> np.ndarray:
        """Angle ``γ`` from the grid's +y axis to true north, degrees counter-clockwise.

        Zero on the central meridian; in the northern hemisphere positive east of it (north
        leans towards -x there). Computed by PROJ (``Proj.get_factors``).
        """
        lon, lat = np.broadcast_arrays(*_floats(lon, lat))
        _check_lonlat(lon, lat)
        factors = _machinery(self.lon0, self.lat0)[1].get_factors(lon, lat)
        return np.asarray(factors.meridian_convergence, dtype=float)[()]

    def scale_factor(self, lon, lat) -> np.ndarray:
        """Point scale ``k`` (map metres per true metre, the same in every direction), ≥ 1."""
        lon, lat = np.broadcast_arrays(*_floats(lon, lat))
        _check_lonlat(lon, lat)
        factors = _machinery(self.lon0, self.lat0)[1].get_factors(lon, lat)
        return np.asarray(factors.meridional_scale, dtype=float)[()]

    # ------------------------------------------------------------------ vectors
    def vectors_to_grid(self, lon, lat, u_east, v_north) -> tuple[np.ndarray, np.ndarray]:
        """Rotate east/north components (e.g. a current, m/s) into the grid's x/y axes.

        A pure rotation by the meridian convergence ``γ``:
        ``u_x = u cos γ - v sin γ``, ``u_y = u sin γ + v cos γ``; the speed is preserved (the
        projection's scale error ``k - 1`` is not applied, see the module notes).

        Parameters
        ----------
        lon, lat : array_like
            Where the vectors are, degrees (broadcastable against the components, e.g. (ny, nx)
            positions for (nt, ny, nx) components).
        u_east, v_north : array_like
            Eastward and northward components, any unit.

        Returns
        -------
        u_x, u_y : ndarray
            Components along +x and +y, same unit, in the broadcast shape.
        """
        gamma = np.radians(self.meridian_convergence(lon, lat))
        u, v = _floats(u_east, v_north)
        c, s = np.cos(gamma), np.sin(gamma)
        return u * c - v * s, u * s + v * c

    def vectors_to_geo(self, x, y, u_x, u_y) -> tuple[np.ndarray, np.ndarray]:
        """Inverse of :meth:`vectors_to_grid`: grid components at ``(x, y)`` (metres; planner
        positions) back to east/north components, same unit."""
        lon, lat = self.inverse(x, y)
        gamma = np.radians(self.meridian_convergence(lon, lat))
        ux, uy = _floats(u_x, u_y)
        c, s = np.cos(gamma), np.sin(gamma)
        return ux * c + uy * s, -ux * s + uy * c

    def bearing(self, heading_rad, x, y) -> np.ndarray:
        """True bearing of a heading at ``(x, y)``.

        Parameters
        ----------
        heading_rad : array_like
            Heading in radians counter-clockwise from +x (as in ``Route.heading``).
        x, y : array_like
            Position in metres (broadcastable against ``heading_rad``).

        Returns
        -------
        ndarray
            Degrees clockwise from true north, in [0, 360): ``90° + γ - heading``.
        """
        lon, lat = self.inverse(x, y)
        gamma = self.meridian_convergence(lon, lat)
        b = np.mod(90.0 + gamma - np.degrees(np.asarray(heading_rad, dtype=float)), 360.0)
        # np.mod of a tiny negative number rounds to 360.0 itself
        return np.where(b >= 360.0, 0.0, b)[()]


@dataclass(frozen=True, kw_only=True)
class GeoRegion:
    """A lon/lat box, gridded in metres in a :class:`LocalProjection` centred on it.

    Parameters
    ----------
    lon : (float, float)
        ``(west, east)`` in degrees, within [-180, 180] and ``west < east``. A region may not
        cross the antimeridian (180°); split it, or keep it on one side.
    lat : (float, float)
        ``(south, north)`` in degrees, within [-90, 90] and ``south < north``.
    resolution : float
        Cell size in metres (the same along x and y), > 0.

    Notes
    -----
    The grid covers the projected bounding box of the region, enlarged to whole cells about its
    centre, so it reaches a little beyond the lon/lat box (the images of the meridians and
    parallels are curves). :attr:`domain_bounds` gives its lon/lat extent.
    """

    lon: tuple[float, float]
    lat: tuple[float, float]
    resolution: float = 3000.0

    def __post_init__(self) -> None:
        for name, limit, (first, second), example in (("lon", 180.0, ("west", "east"), "(117, 130)"),
                                                      ("lat", 90.0, ("south", "north"), "(5, 18)")):
            value = getattr(self, name)
            try:
                lo, hi = (float(v) for v in value)
            except (TypeError, ValueError):
                raise InvalidInput(f"GeoRegion.{name} = {value!r}: need two numbers ({first}, {second}) "
                                   f"in degrees, e.g. {example}") from None
            if not (-limit <= lo <= limit and -limit <= hi <= limit):
                raise InvalidInput(
                    f"GeoRegion.{name} = {value!r}: both values must be in [{-limit:g}, {limit:g}] degrees"
                )
            if not lo < hi:
                hint = (" (a region may not cross the antimeridian, 180°: split it in two)"
                        if name == "lon" else "")
                raise InvalidInput(
                    f"GeoRegion.{name} = {value!r}: need ({first}, {second}) with {first} < {second}{hint}"
                )
            object.__setattr__(self, name, (lo, hi))
        try:
            res = float(self.resolution)
        except (TypeError, ValueError):
            raise InvalidInput(
                f"GeoRegion.resolution = {self.resolution!r}: need a number of metres"
            ) from None
        if not (np.isfinite(res) and res > 0):
            raise InvalidInput(f"GeoRegion.resolution = {self.resolution!r}: need a cell size > 0 metres")
        object.__setattr__(self, "resolution", res)
        x0, x1, y0, y1 = self.extent
        nx, ny = round((x1 - x0) / res), round((y1 - y0) / res)
        if nx < 4 or ny < 4:
            raise InvalidInput(
                f"GeoRegion.resolution = {res:g} m gives only {nx} × {ny} cells over a region "
                f"{(x1 - x0) / 1e3:.0f} km × {(y1 - y0) / 1e3:.0f} km; need at least 4 along each axis"
            )
        if self.scale_error > MAX_SCALE_ERROR:
            raise InvalidInput(
                f"GeoRegion(lon={self.lon}, lat={self.lat}) is too large for one local projection: "
                f"distances would be stretched by up to {100 * self.scale_error:.1f} % (the limit is "
                f"{100 * MAX_SCALE_ERROR:g} %); use a narrower span of longitude"
            )

    @property
    def projection(self) -> LocalProjection:
        """The projection centred on the region (mid-longitude, mid-latitude)."""
        return LocalProjection(0.5 * (self.lon[0] + self.lon[1]), 0.5 * (self.lat[0] + self.lat[1]))

    @functools.cached_property
    def extent(self) -> tuple[float, float, float, float]:
        """The grid's ``(x0, x1, y0, y1)`` in metres: the projected bounding box of the region,
        enlarged about its centre to whole cells of :attr:`resolution`."""
        lon, lat = _rectangle_outline(self.lon, self.lat)
        x, y = self.projection.forward(lon, lat)
        res = self.resolution
        out = []
        for lo, hi in ((x.min(), x.max()), (y.min(), y.max())):
            n = max(int(np.ceil((hi - lo) / res - 1e-9)), 1)
            mid = 0.5 * (lo + hi)
            out += [mid - 0.5 * n * res, mid + 0.5 * n * res]
        return tuple(float(v) for v in out)

    @functools.cached_property
    def domain_bounds(self) -> tuple[float, float, float, float]:
        """``(west, south, east, north)`` in degrees of the whole grid rectangle (a little larger
        than the region, see the class notes)."""
        x0, x1, y0, y1 = self.extent
        lon, lat = self.projection.inverse(*_rectangle_outline((x0, x1), (y0, y1)))
        return float(lon.min()), float(lat.min()), float(lon.max()), float(lat.max())

    @functools.cached_property
    def scale_error(self) -> float:
        """Largest ``k - 1`` over the grid (at its corners: ``k`` grows away from the central
        meridian), dimensionless."""
        x0, x1, y0, y1 = self.extent
        lon, lat = self.projection.inverse(*_rectangle_outline((x0, x1), (y0, y1)))
        lat = np.clip(lat, -89.999, 89.999)
        return float(np.max(self.projection.scale_factor(lon, lat)) - 1.0)

    def grid(self, land=None, *, max_cells: int | None = None) -> Grid:
        """The planning grid over the region.

        Parameters
        ----------
        land : None, array of bool (ny, nx), or Coastline
            Land mask at the cell centres, or a :class:`~oceanreach.geo.Coastline`, whose
            polygons (in this region's projection) become the grid's coast: the front sees the
            coast itself, islets and sandbars thinner than a cell included.
        max_cells : int, optional
            The most cells the grid may have (:class:`~oceanreach.grid.Grid`'s default when None).

        Returns
        -------
        Grid
            Cells of :attr:`resolution` metres (``dx == dy``) over :attr:`extent`.
        """
        x0, x1, y0, y1 = self.extent
        shape = (round((x1 - x0) / self.resolution), round((y1 - y0) / self.resolution))
        grid = Grid(x=(x0, x1), y=(y0, y1), shape=shape,
                    **({} if max_cells is None else {"max_cells": max_cells}))
        if land is None:
            return grid
        if hasattr(land, "projected"):
            land._check_covers(grid, self.projection)
            land = land.projected(self.projection)
        return grid.with_land(land)

    def cell_lonlat(self, grid: Grid) -> tuple[np.ndarray, np.ndarray]:
        """Lon/lat in degrees of every cell centre of ``grid`` (in this region's projection),
        each of shape (ny, nx)."""
        X, Y = np.meshgrid(grid.xc, grid.yc)
        return self.projection.inverse(X, Y)


def _rectangle_outline(a: tuple[float, float], b: tuple[float, float]) -> tuple[np.ndarray, np.ndarray]:
    """Points along the four edges of the rectangle ``a × b`` (either coordinates)."""
    s = np.linspace(0.0, 1.0, _EDGE_SAMPLES)
    ea = a[0] + s * (a[1] - a[0])
    eb = b[0] + s * (b[1] - b[0])
    one = np.ones_like(s)
    pa = np.concatenate([ea, ea, a[0] * one, a[1] * one])
    pb = np.concatenate([b[0] * one, b[1] * one, eb, eb])
    return pa, pb

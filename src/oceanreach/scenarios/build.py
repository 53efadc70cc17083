"""From a validated :class:`~oceanreach.scenarios.schema.Spec` to the objects the planner takes.

Every check that needs more than the file itself (a start outside the domain or on land, a
domain outside the flow's extent, an ocean-model parameter the configuration does not have)
is made here, and its message names the key path.
"""

from __future__ import annotations

import inspect
import math
from dataclasses import dataclass, field
from datetime import UTC as _UTC
from pathlib import Path

import numpy as np

from oceanreach.errors import InvalidInput, brief
from oceanreach.errors import shown as _echo
from oceanreach.flows.analytic import KinematicDoubleGyre, Uniform
from oceanreach.grid import Grid
from oceanreach.obstacles import Circle, Ellipse, Obstacle, Polygon
from oceanreach.obstacles.motions import ConstantVelocity, Fixed, Patrol, Timetable
from oceanreach.scenarios import schema as S
from oceanreach.scenarios.limits import check_memory, check_steps, memory_limit
from oceanreach.scenarios.schema import ScenarioError

__all__ = ["Problem", "build", "obstacles"]


@dataclass(frozen=True, kw_only=True, eq=False)
class Problem:
    """What a scenario plans: the grid, the flow, the obstacles and the vehicles.

    ``groups`` are the vehicles that share a forward solve (same start, speed and release),
    as lists of indices into ``spec.vehicles``.
    """

    spec: S.Spec
    grid: Grid
    flow: object
    obstacles: list
    groups: list
    dataset: object = None  # the ocean-model run or the file, when the flow is gridded
    geo: object = None  # Geo, in geographic scenarios
    info: dict = field(default_factory=dict)


@dataclass(frozen=True, kw_only=True, eq=False)
class Geo:
    """The geographic frame of a scenario: region, projection, coastline, date of t = 0."""

    region: object
    projection: object
    coastline: object  # Coastline, or None
    start_date: np.datetime64

    def date(self, t):
        """Dates (datetime64[ms]) of times ``t`` in seconds."""
        return self.start_date + np.round(np.asarray(t, dtype=float) * 1e3).astype("timedelta64[ms]")


def build(spec: S.Spec, *, base: Path | None = None, progress=None) -> Problem:
    """The grid, flow and obstacles of ``spec``; ``base`` is the folder relative file paths
    in the scenario start from; ``progress`` a reporter (``say(message)``, ``count(label)``,
    see :class:`oceanreach.scenarios.run.Quiet`). Geographic scenarios are projected to metres
    here, once."""
    geo, given = None, spec
    if spec.domain is not None:
        check_memory(spec, math.prod(spec.domain.shape), "domain")
    if spec.domain is not None and spec.domain.geographic:
        geo, grid = _geo(spec, progress)
        spec = _projected(spec, geo)
        flow, ds = _geo_flow(spec, geo, grid, base or Path.cwd(), progress)
    else:
        flow, ds = _flow(spec, base or Path.cwd(), progress)
        grid = _grid(spec, flow, ds)
    obs = obstacles(spec)
    for where, p, shown in _points(spec, given):
        _check_point(grid, p, where, shown)
    _check_releases(spec, flow, geo)
    groups: dict = {}
    for k, v in enumerate(spec.vehicles):
        groups.setdefault((v.start, v.speed, v.release), []).append(k)
    problem = Problem(spec=spec, grid=grid, flow=flow, obstacles=obs, groups=list(groups.values()),
                      dataset=ds, geo=geo)
    check_steps(problem)
    return problem


def _check_releases(spec: S.Spec, flow, geo) -> None:
    """Every release inside the times the flow is defined at (before its end)."""
    first, last = flow.time_span()
    legs = [(f"vehicles[{k}].release", v) for k, v in enumerate(spec.vehicles)]
    legs += [(f"formations[{k}].leader.release", f.leader) for k, f in enumerate(spec.formations)]
    for where, v in legs:
        if first <= v.release < last:
            continue
        when = "before the start" if v.release < first else "at or after the end"
        if geo is not None:
            def day(t):
                return f"{geo.date(t)}Z" if np.isfinite(t) else "any time"

            span = f"{day(first)} to {day(last)}"
            shown = f"{v.release / 86400.0:g} days ({day(v.release)})"
        else:
            span, shown = f"t = {first:g} to {last:g}", f"{v.release:g}"
        raise ScenarioError(f"{where} = {shown}: {when} of the currents ({span}); release within "
                            "them, or give currents that cover the mission")


# ---- geographic scenarios -----------------------------------------------------------------

def _geo(spec: S.Spec, progress):
    from oceanreach.geo import Coastline, GeoRegion

    d = spec.domain
    try:
        region = GeoRegion(lon=d.lon, lat=d.lat, resolution=d.resolution)
    except InvalidInput as exc:
        raise ScenarioError(f"domain: {str(exc).replace('GeoRegion.', '')}") from None
    coast = None
    if d.land in ("coastline", "flow"):
        if progress is not None:
            progress.say(f"coastline (GSHHG, resolution {d.coastline}) for {d.lon[0]:g}–{d.lon[1]:g}°E, "
                     f"{d.lat[0]:g}–{d.lat[1]:g}°N")
        try:
            coast = Coastline.load(region, d.coastline)
        except InvalidInput as exc:
            raise ScenarioError(f"domain.coastline = {d.coastline!r}: {exc}") from None
    # the planning grid's land: the coastline's polygons themselves (the grid knows which faces
    # between cell centres they close)
    grid = region.grid(land=coast, max_cells=spec.planning.max_cells)
    start = np.datetime64(spec.start_date.replace(tzinfo=None) if spec.start_date.tzinfo is None
                          else spec.start_date.astimezone(_UTC).replace(tzinfo=None), "ms")
    return Geo(region=region, projection=region.projection, coastline=coast, start_date=start), grid


#: degrees beyond the planning grid's box that :func:`download_box` asks for: more than one grid
#: step of a quarter-degree file
DOWNLOAD_MARGIN = 0.3


def download_box(spec: S.Spec) -> dict | None:
    """What a current file must cover for the geographic scenario ``spec`` (None for a metric
    one): ``{"lon": (west, east), "lat": (south, north), "depth": (top, bottom), "time": (start,
    end or None)}`` — the planning grid's whole box (in its projection it reaches a little past
    the region's lon/lat) and :data:`DOWNLOAD_MARGIN` more, so that a file of the grid points
    inside it (as subsetting tools cut) still has one point beyond the grid on every side
    (quarter-degree files included), rounded out to 0.01°; from ``start_date`` to
    ``start_date + t_max`` (None without ``planning.t_max``), plus a day (one record beyond
    each end, for daily files)."""
    from oceanreach.geo import GeoRegion

    d = spec.domain
    if d is None or not d.geographic:
        return None
    try:
        region = GeoRegion(lon=d.lon, lat=d.lat, resolution=d.resolution)
    except InvalidInput as exc:
        raise ScenarioError(f"domain: {str(exc).replace('GeoRegion.', '')}") from None
    west, south, east, north = region.domain_bounds
    m = DOWNLOAD_MARGIN
    start = spec.start_date
    start = np.datetime64(start.astimezone(_UTC).replace(tzinfo=None) if start.tzinfo else start, "s")
    day = np.timedelta64(86400, "s")
    t_max = spec.planning.t_max
    depth = getattr(spec.flow, "depth", (0.0, 400.0))
    return {"lon": (float(np.floor((west - m) * 100) / 100), float(np.ceil((east + m) * 100) / 100)),
            "lat": (float(np.floor((south - m) * 100) / 100), float(np.ceil((north + m) * 100) / 100)),
            "depth": tuple(float(v) for v in depth),
            "time": (start - day,
                     None if t_max is None else start + np.timedelta64(int(np.ceil(t_max)), "s") + day)}


def _xy(geo: Geo, p) -> tuple[float, float]:
    x, y = geo.projection.forward(p[0], p[1])
    return float(x), float(y)


def _projected(spec: S.Spec, geo: Geo) -> S.Spec:
    """``spec`` with every lon/lat position in metres and every east/north velocity in grid axes."""
    def veh(v):
        return v.model_copy(update={"start": _xy(geo, v.start), "goal": _xy(geo, v.goal)})

    def motion(m):
        if isinstance(m, S.FixedMotion):
            return m.model_copy(update={"position": _xy(geo, m.position)})
        if isinstance(m, S.ConstantVelocityMotion):
            u, v = geo.projection.vectors_to_grid(m.position[0], m.position[1], *m.velocity)
            return m.model_copy(update={"position": _xy(geo, m.position), "velocity": (float(u), float(v))})
        if isinstance(m, S.PatrolMotion):
            return m.model_copy(update={"points": [_xy(geo, p) for p in m.points]})
        return m.model_copy(update={"positions": [_xy(geo, p) for p in m.positions]})

    return spec.model_copy(update={
        "vehicles": [veh(v) for v in spec.vehicles],
        "obstacles": [o.model_copy(update={"motion": motion(o.motion)}) for o in spec.obstacles],
        "formations": [f.model_copy(update={
            "leader": veh(f.leader),
            "followers": [m.model_copy(update={"start": _xy(geo, m.start)}) for m in f.followers]})
            for f in spec.formations],
    })


def _geo_flow(spec: S.Spec, geo: Geo, grid: Grid, base: Path, progress):
    f = spec.flow
    if isinstance(f, S.UniformFlow):
        return Uniform(u=f.u, v=f.v), None
    if isinstance(f, S.CurrentsFlow):
        return _currents(spec, f, geo, grid, base, progress)
    if isinstance(f, S.OceanModelFlow):
        return _geo_ocean(spec, f, geo, grid, progress)
    raise AssertionError(f.kind)


def _currents(spec, f: S.CurrentsFlow, geo: Geo, grid: Grid, base: Path, progress):
    import xarray as xr

    from oceanreach.flows.gridded import GriddedFlow
    from oceanreach.geo.currents import open_currents, regrid

    path = _sources(base, f.path)
    bottom = None if f.bottom is None else _bottom(base, f.bottom)
    west, south, east, north = geo.region.domain_bounds
    t_last = spec.planning.t_max
    window = (geo.start_date, geo.date(t_last)) if t_last is not None else None
    if progress is not None:
        name = path if isinstance(path, str) else path[0].name if isinstance(path, list) else path.name
        more = f" and {len(path) - 1} more" if isinstance(path, list) and len(path) > 1 else ""
        progress.say(f"currents from {name}{more}, mean over {f.depth[0]:g}–{f.depth[1]:g} m")
    try:
        ds = open_currents(path, u=f.u, v=f.v, region=(west, east, south, north),
                           time=window, depth=f.depth, bottom=bottom)
        lon, lat = geo.region.cell_lonlat(grid)
        on = regrid(ds, lon, lat, land=grid.land).compute()
    except InvalidInput as exc:
        raise ScenarioError(f"flow.path = {_echo(f.path)}: {exc}") from None
    if "time" not in on.dims:  # a steady field: one record, valid at every time
        on = on.expand_dims(time=[geo.start_date])
    t = (on["time"].values - geo.start_date).astype("timedelta64[ms]").astype(float) / 1e3
    ux, uy = geo.projection.vectors_to_grid(lon[None], lat[None], on["u"].values, on["v"].values)
    out = xr.Dataset(
        {"u": (("time", "y", "x"), np.asarray(ux), {"units": "m/s", "long_name": "current along x"}),
         "v": (("time", "y", "x"), np.asarray(uy), {"units": "m/s", "long_name": "current along y"})},
        coords={"time": ("time", t, {"units": f"seconds since {geo.start_date}"}),
                "x": ("x", grid.xc, {"units": "m"}), "y": ("y", grid.yc, {"units": "m"})},
        attrs={**{k: v for k, v in ds.attrs.items() if isinstance(v, str | int | float)}},
    )
    try:
        return GriddedFlow(_padded(out, out["u"].values, out["v"].values)), out
    except InvalidInput as exc:
        raise ScenarioError(f"flow.path = {_echo(f.path)}: {exc}") from None


def _geo_ocean(spec, f: S.OceanModelFlow, geo: Geo, grid: Grid, progress):
    """The synthetic Philippine ocean (:mod:`oceanreach.ocean.philippines`) run on the
    scenario's own box, so its projection is the planning grid's; land (NaN) is filled with the
    nearest sea value, so the finer planning grid's coast decides what is land."""

    from scipy import ndimage

    from oceanreach.flows.gridded import GriddedFlow
    from oceanreach.ocean.philippines import philippines, philippines_currents

    params = dict(f.parameters)
    for key in params:
        if key in ("lon", "lat"):
            raise ScenarioError(f"flow.parameters.{key}: the model runs on the domain's box; "
                                f"set domain.{key}")
    _check_parameters(philippines, "philippines", params, exclude=("lon", "lat"))
    params.update(lon=tuple(spec.domain.lon), lat=tuple(spec.domain.lat))
    if f.t_end is not None:
        params["duration"] = f.t_end
    if f.save_every is not None:
        params["save_every"] = f.save_every
    tick = None
    if progress is not None:
        tick = progress.count("synthetic Philippine ocean model (cached after the first run; about a minute)")
    try:
        ds = philippines_currents(progress=tick, **params)
    except InvalidInput as exc:
        raise ScenarioError(f"flow.parameters: {exc}") from None
    u = np.asarray(ds["u"], dtype=float)
    v = np.asarray(ds["v"], dtype=float)
    land = ~np.isfinite(u[0])
    if land.any():
        _, (jj, ii) = ndimage.distance_transform_edt(land, return_indices=True)
        u, v = u[:, jj, ii], v[:, jj, ii]
    return GriddedFlow(_padded(ds, u, v)), ds


def _padded(ds, u: np.ndarray, v: np.ndarray):
    """``u``, ``v`` (time, y, x) at the cell centres of ``ds`` with one more line of cells on
    every side (edge values): a planning grid's cells reach the box's edge, half a cell beyond
    the outermost centres of the data."""
    import xarray as xr

    x, y = np.asarray(ds["x"], dtype=float), np.asarray(ds["y"], dtype=float)
    pad = ((0, 0), (1, 1), (1, 1))
    return xr.Dataset(
        {name: (("time", "y", "x"), np.pad(a, pad, mode="edge"), ds[name].attrs)
         for name, a in (("u", u), ("v", v))},
        coords={"time": ds["time"], "x": ("x", np.r_[2 * x[0] - x[1], x, 2 * x[-1] - x[-2]], ds["x"].attrs),
                "y": ("y", np.r_[2 * y[0] - y[1], y, 2 * y[-1] - y[-2]], ds["y"].attrs)},
        attrs=ds.attrs)


# ---- flow ---------------------------------------------------------------------------------

def ocean_config(name: str):
    from oceanreach import ocean

    return {"double_gyre": ocean.double_gyre, "strait": ocean.strait, "cavity": ocean.cavity}[name]


def _flow(spec: S.Spec, base: Path, progress):
    f = spec.flow
    if isinstance(f, S.UniformFlow):
        return Uniform(u=f.u, v=f.v), None
    if isinstance(f, S.KinematicDoubleGyreFlow):
        return KinematicDoubleGyre(A=f.A, eps=f.eps, omega=f.omega), None
    if isinstance(f, S.OceanModelFlow):
        from oceanreach.ocean import cached_run, to_flow
        from oceanreach.ocean.cache import RunTooLarge

        factory = ocean_config(f.config)
        _check_parameters(factory, f.config, f.parameters)
        tick = None
        if progress is not None:
            tick = progress.count(f"ocean model {f.config} {dict(f.parameters)} to t = {f.t_end:g} "
                                  "(cached after the first run)")
        try:
            ds = cached_run(factory, dict(f.parameters), t_end=f.t_end, save_every=f.save_every,
                            progress=tick, max_steps=f.max_steps, max_bytes=memory_limit(spec))
        except RunTooLarge as exc:
            raise ScenarioError(f"flow.{exc}") from None
        except InvalidInput as exc:
            raise ScenarioError(f"flow.parameters: {exc}") from None
        return to_flow(ds), ds
    if isinstance(f, S.FileFlow):
        import xarray as xr

        from oceanreach.flows.gridded import GriddedFlow

        path = _existing(base, f.path, "flow.path")
        try:
            ds = xr.open_zarr(path) if path.is_dir() else xr.open_dataset(path)
            ds = ds.load()
        except (OSError, ValueError, TypeError, KeyError, ImportError) as exc:
            what = "a folder, and not a Zarr store" if path.is_dir() else "not a NetCDF file"
            raise ScenarioError(f"flow.path = {_echo(f.path)}: {what} ({brief(exc)})") from None
        try:
            flow = GriddedFlow(ds, u=f.u, v=f.v, x=f.x, y=f.y, time=f.time, land=_file_land(ds, f))
        except InvalidInput as exc:
            raise ScenarioError(f"flow: {exc}") from None
        return flow, ds
    raise AssertionError(f.kind)


def _bottom(base: Path, value: str):
    """The sea-floor depth in the file ``flow.bottom`` names (``deptho``, or its one variable)."""
    import xarray as xr

    path = _existing(base, value, "flow.bottom")
    try:
        with xr.open_dataset(path) as bds:
            names = ["deptho"] if "deptho" in bds else list(bds.data_vars)
            if len(names) != 1:
                raise ScenarioError(f"flow.bottom = {_echo(value)}: need a variable deptho (the "
                                    f"sea-floor depth, m), or a file of one variable; it holds "
                                    f"{', '.join(names) or 'none'}")
            return bds[names[0]].load()
    except (OSError, ValueError, TypeError, ImportError) as exc:
        if isinstance(exc, ScenarioError):
            raise
        raise ScenarioError(f"flow.bottom = {_echo(value)}: not a NetCDF file ({brief(exc)})") from None


def _file_land(ds, f: S.FileFlow):
    """The land of a current file: where its first record has no current (u or v NaN); a NaN
    later, off that land, is then a gap in the data (an error), not land."""
    first = {}
    for name in (f.u, f.v):
        if name not in ds or not {f.x, f.y} <= set(ds[name].dims):
            return None  # GriddedFlow names what is missing
        da = ds[name]
        first[name] = da.isel({d: 0 for d in da.dims if d not in (f.x, f.y)}).transpose(f.y, f.x)
    return ~(np.isfinite(first[f.u].values) & np.isfinite(first[f.v].values))


def _sources(base: Path, value):
    """The current files ``flow.path`` names: an OPeNDAP URL as it is, a path (file or Zarr
    store), or the files of a glob or a list (relative paths from ``base``, a glob's sorted)."""
    if isinstance(value, str) and value.startswith(("http://", "https://")):
        return value
    if isinstance(value, list):
        return [_existing(base, v, f"flow.path[{k}]") for k, v in enumerate(value)]
    if any(c in value for c in "*?["):
        pattern = Path(value).expanduser()
        root = pattern.anchor if pattern.is_absolute() else base
        found = sorted(Path(root).glob(str(pattern.relative_to(pattern.anchor) if pattern.is_absolute()
                                               else pattern)))
        if not found:
            raise ScenarioError(f"flow.path = {value!r}: no file matches (in {root})")
        return found
    return _existing(base, value, "flow.path")


def _existing(base: Path, value: str, key: str) -> Path:
    """The file ``value`` names (relative paths start from ``base``); an error naming ``key``
    when it does not exist."""
    path = Path(value).expanduser()
    path = path if path.is_absolute() else base / path
    if not path.exists():
        raise ScenarioError(f"{key} = {value!r}: no such file ({path})")
    return path


def _parameter_names(factory) -> list[str]:
    """The keyword parameters an ocean-model configuration takes: its signature's, or, for a
    configuration taking ``**overrides``, the fields of its setup dataclass."""
    from dataclasses import fields

    from oceanreach.ocean.philippines import PhilippinesSetup
    from oceanreach.ocean.strait import StraitSetup

    setups = {"strait": StraitSetup, "philippines": PhilippinesSetup}
    sig = inspect.signature(factory)
    if any(v.kind is inspect.Parameter.VAR_KEYWORD for v in sig.parameters.values()):
        return [x.name for x in fields(setups[factory.__name__])]
    return [p for p in sig.parameters if p != "numerics"]


def _check_parameters(factory, config: str, params: dict, *, exclude=()) -> None:
    """Unknown keys (and, for the configurations of plain numbers, non-numbers) are errors;
    a setup dataclass checks its own values."""
    sig = inspect.signature(factory)
    names = [n for n in _parameter_names(factory) if n not in exclude]
    numbers = not any(v.kind is inspect.Parameter.VAR_KEYWORD for v in sig.parameters.values())
    for key, value in params.items():
        if key not in names:
            raise ScenarioError(f"flow.parameters.{key}: not a parameter of the ocean-model config "
                                f"{config!r}; valid: {', '.join(names)}")
        if numbers and (isinstance(value, bool) or not isinstance(value, int | float)):
            raise ScenarioError(f"flow.parameters.{key} = {value!r}: need a number")
    required = [p for p, v in sig.parameters.items()
                if v.default is inspect.Parameter.empty and v.kind is not inspect.Parameter.VAR_KEYWORD]
    missing = [p for p in required if p not in params]
    if missing:
        raise ScenarioError(f"flow.parameters.{missing[0]}: required by the ocean-model config {config!r}")


# ---- grid ---------------------------------------------------------------------------------

def _edges(c: np.ndarray) -> tuple[float, float]:
    h = float(c[1] - c[0])
    return float(c[0] - h / 2), float(c[-1] + h / 2)


def _grid(spec: S.Spec, flow, ds) -> Grid:
    d = spec.domain
    if d is None:  # the model's (or the file's) own cells; land where its velocities are NaN
        f = spec.flow
        xname, yname = (f.x, f.y) if isinstance(f, S.FileFlow) else ("x", "y")
        uname = f.u if isinstance(f, S.FileFlow) else "u"
        xc, yc = np.asarray(ds[xname], dtype=float), np.asarray(ds[yname], dtype=float)
        u0 = np.asarray(ds[uname].isel({k: 0 for k in ds[uname].dims if k not in (xname, yname)}))
        land = ~np.isfinite(u0)
        if xc.size * yc.size > spec.planning.max_cells:
            raise ScenarioError(f"flow: the currents' own grid has {xc.size} x {yc.size} cells, more "
                                f"than planning.max_cells = {spec.planning.max_cells:.3g}; give a "
                                "domain with coarser cells, or raise planning.max_cells")
        return Grid(x=_edges(xc), y=_edges(yc), shape=(xc.size, yc.size), max_cells=spec.planning.max_cells,
                    land=land if land.any() else None)
    if d.cells is not None:
        nx, ny = d.cells
    else:
        nx = max(4, round((d.x[1] - d.x[0]) / d.resolution))
        ny = max(4, round((d.y[1] - d.y[0]) / d.resolution))
    extent = getattr(flow, "extent", None)
    if extent is not None:
        for axis, (lo, hi), (flo, fhi) in (("x", d.x, extent[0]), ("y", d.y, extent[1])):
            tol = 1e-9 * max(1.0, abs(fhi - flo))
            if lo < flo - tol or hi > fhi + tol:
                raise ScenarioError(f"domain.{axis} = [{lo:g}, {hi:g}]: outside the flow's extent "
                                    f"[{flo:g}, {fhi:g}]")
    grid = Grid(x=d.x, y=d.y, shape=(nx, ny), max_cells=spec.planning.max_cells)
    if d.land == "flow" and ds is not None:
        t = flow.time_span()[0]
        t = t if np.isfinite(t) else 0.0
        X, Y = np.meshgrid(grid.xc, grid.yc)
        u, _ = flow.velocity(X, Y, t)
        land = ~np.isfinite(u)
        if land.any():
            grid = Grid(x=d.x, y=d.y, shape=(nx, ny), land=land, max_cells=spec.planning.max_cells)
    return grid


def _points(spec: S.Spec, given: S.Spec):
    """``(key path, planning position, position as the user wrote it)`` of every start and goal."""
    geo = spec is not given
    for k, (v, g) in enumerate(zip(spec.vehicles, given.vehicles, strict=True)):
        for key in ("start", "goal"):
            yield f"vehicles[{k}].{key}", getattr(v, key), _shown(getattr(g, key), geo)
    for k, (f, g) in enumerate(zip(spec.formations, given.formations, strict=True)):
        yield f"formations[{k}].leader.start", f.leader.start, _shown(g.leader.start, geo)
        yield f"formations[{k}].leader.goal", f.leader.goal, _shown(g.leader.goal, geo)
        for j, (m, mg) in enumerate(zip(f.followers, g.followers, strict=True)):
            yield f"formations[{k}].followers[{j}].start", m.start, _shown(mg.start, geo)


def _shown(p, geo: bool) -> str:
    if geo:
        from oceanreach.geo import format_position

        return format_position(*p)
    return f"[{p[0]:g}, {p[1]:g}]"


def _check_point(grid: Grid, p, where: str, shown: str) -> None:
    (x0, x1), (y0, y1) = (grid.x, grid.y)
    if not (x0 <= p[0] <= x1 and y0 <= p[1] <= y1):
        raise ScenarioError(f"{where} = {shown}: outside the domain x ∈ [{x0:g}, {x1:g}], "
                            f"y ∈ [{y0:g}, {y1:g}]")
    if grid.land is not None:
        i = min(int((p[0] - x0) / grid.dx), grid.nx - 1)
        j = min(int((p[1] - y0) / grid.dy), grid.ny - 1)
        if grid.land[j, i]:
            raise ScenarioError(f"{where} = {shown}: on land; choose a point in the water")


# ---- obstacles ----------------------------------------------------------------------------

def obstacles(spec: S.Spec) -> list[Obstacle]:
    """The scenario's obstacles (shape × motion)."""
    return [_obstacle(o) for o in spec.obstacles]


def _obstacle(o: S.ObstacleSpec) -> Obstacle:
    s, m = o.shape, o.motion
    if isinstance(s, S.CircleShape):
        shape = Circle(s.radius)
    elif isinstance(s, S.EllipseShape):
        shape = Ellipse(a=s.semi_axes[0], b=s.semi_axes[1], angle=math.radians(s.angle_deg))
    else:
        shape = Polygon(s.vertices)
    if isinstance(m, S.FixedMotion):
        motion = Fixed(m.position)
    elif isinstance(m, S.ConstantVelocityMotion):
        motion = ConstantVelocity(m.position, m.velocity, m.t0)
    elif isinstance(m, S.PatrolMotion):
        motion = Patrol(m.points, m.speed, start=m.start, t0=m.t0)
    else:
        motion = Timetable(m.times, m.positions)
    return Obstacle(shape, motion, o.name)

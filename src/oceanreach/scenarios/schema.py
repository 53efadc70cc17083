"""The scenario file: its schema (pydantic), and one clear message per mistake.

A scenario file is YAML::

    name: my-mission
    units: nondimensional            # or SI: then "25 cm/s", "20 km", "2 days" are allowed
    domain: {x: [0, 2], y: [0, 1], cells: [201, 101]}
    flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}
    vehicles:
      - {name: glider, start: [0.3, 0.3], goal: [1.7, 0.7], speed: 0.2, release: 0}

Sections: ``domain``, ``flow`` (one of :data:`FLOW_KINDS`), ``vehicles``, ``obstacles``
(``shape`` × ``motion``), ``formations``, ``planning``, ``outputs``; see the README for every
key. :func:`validate` returns a :class:`Spec` whose quantities are plain floats in the
scenario's units (SI when ``units: SI``), or raises :class:`ScenarioError` whose message names
the key path (``vehicles[2].speed``), the value and what would be valid.
"""

from __future__ import annotations

import math
import re
from datetime import datetime
from typing import Annotated, Any, Literal

from pydantic import (
    BaseModel,
    BeforeValidator,
    ConfigDict,
    Field,
    StrictBool,
    ValidationError,
    ValidationInfo,
    model_validator,
)

from oceanreach.errors import InvalidInput, shown
from oceanreach.scenarios.units import LIMITS, NONDIMENSIONAL_LIMIT, plain, quantity

__all__ = ["BYTES_PER_CELL", "FLOW_KINDS", "ScenarioError", "Spec", "validate"]

#: the memory a run takes per cell of its grid, measured: peak resident memory of a run of
#: double-gyre-kinematic (its NetCDF output included) grows from 311 MB at 201 x 101 cells to
#: 455 MB at 801 x 401; the solve alone takes ``oceanreach.grid.SOLVE_BYTES_PER_CELL``
BYTES_PER_CELL = 500


class ScenarioError(InvalidInput):
    """A scenario file (or a ``--set`` override) is invalid; the message names the key path."""


def _system(info: ValidationInfo) -> str:
    return (info.context or {}).get("system", "nondimensional")


TIME_LIMITS = {"SI": LIMITS[("SI", "time")][0], "nondimensional": NONDIMENSIONAL_LIMIT}


def _q(dimension: str):
    def check(value, info: ValidationInfo) -> float:
        return quantity(value, dimension, _system(info))

    return BeforeValidator(check)


def _point(value, info: ValidationInfo) -> tuple[float, float]:
    if (info.context or {}).get("geographic"):
        from oceanreach.geo import parse_position

        return parse_position(value, field=info.field_name or "position")  # (lon, lat) degrees
    if isinstance(value, str) or not isinstance(value, list | tuple) or len(value) != 2:
        raise ValueError("need a point [x, y] (two numbers)")
    return tuple(quantity(v, "length", _system(info)) for v in value)


Length = Annotated[float, _q("length")]
Plain = Annotated[float, BeforeValidator(lambda v: plain(v))]  # a parameter of order one
Speed = Annotated[float, _q("speed")]
Time = Annotated[float, _q("time")]
def _offset(value, info: ValidationInfo) -> tuple[float, float]:
    if isinstance(value, str) or not isinstance(value, list | tuple) or len(value) != 2:
        raise ValueError("need an offset [dx, dy] (two lengths)")
    return tuple(quantity(v, "length", _system(info)) for v in value)


Point = Annotated[tuple[float, float], BeforeValidator(_point)]  # (lon, lat) in geographic scenarios
Offset = Annotated[tuple[float, float], BeforeValidator(_offset)]  # lengths (east, north)
def _name(value):
    # a name is a file name too (runs/NAME, NAME.png): never ".", ".." or hidden
    if not isinstance(value, str) or not re.fullmatch(r"[A-Za-z0-9][A-Za-z0-9_.+-]{0,63}", value):
        raise ValueError("need a name of 1 to 64 letters, digits and _ . + -, starting with a letter "
                         "or digit (no spaces or /)")
    return value


Name = Annotated[str, BeforeValidator(_name)]
Flag = StrictBool


class Section(BaseModel):
    """Frozen; unknown keys are an error that lists the valid ones."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    @model_validator(mode="before")
    @classmethod
    def _known_keys(cls, data):
        if isinstance(data, dict):
            unknown = [k for k in data if k not in cls.model_fields]
            if unknown:
                raise ValueError(f"unknown key {unknown[0]!r}; valid keys: {', '.join(cls.model_fields)}")
        return data


# ---- domain -------------------------------------------------------------------------------

class Domain(Section):
    """The planning grid: a rectangle (``x``, ``y``) and its cells (or the cell size), or a
    geographic box (``lon``, ``lat`` in degrees) gridded at ``resolution`` in a local
    projection, with land from the GSHHG coastline."""

    x: tuple[Length, Length] | None = None
    y: tuple[Length, Length] | None = None
    lon: tuple[float, float] | None = None  # (west, east), degrees
    lat: tuple[float, float] | None = None  # (south, north), degrees
    cells: tuple[Annotated[int, Field(ge=4, le=1_000_000)],
                 Annotated[int, Field(ge=4, le=1_000_000)]] | None = None
    resolution: Annotated[Length, Field(gt=0)] | None = None
    land: Literal["flow", "none", "coastline"] = "flow"
    coastline: Literal["h", "f", "i", "l", "c"] = "f"  # GSHHG resolution (geographic domains)

    @property
    def geographic(self) -> bool:
        return self.lon is not None

    @property
    def shape(self) -> tuple[int, int]:
        """``(nx, ny)``, the planning grid's cells (geographic domains: about, in the local
        projection)."""
        if self.cells is not None:
            return self.cells
        if self.geographic:
            south, north = (math.radians(v) for v in self.lat)
            width = math.radians(self.lon[1] - self.lon[0]) % (2 * math.pi) or 2 * math.pi
            metres = 6_371_000.0
            nx = width * metres * max(math.cos(south), math.cos(north)) / self.resolution
            ny = (north - south) * metres / self.resolution
        else:
            nx, ny = ((hi - lo) / self.resolution for lo, hi in (self.x, self.y))
        return max(4, round(nx)), max(4, round(ny))

    @model_validator(mode="after")
    def _check(self):
        geo = self.lon is not None or self.lat is not None
        if geo:
            if self.lon is None or self.lat is None or self.x is not None or self.y is not None:
                raise ValueError("a geographic domain has lon: [west, east] and lat: [south, north] "
                                 "(and no x, y)")
            if self.cells is not None or self.resolution is None:
                raise ValueError("a geographic domain needs resolution: <cell size> (e.g. 3 km), not cells")
            return self
        if self.x is None or self.y is None:
            raise ValueError("give x: [x0, x1] and y: [y0, y1], or lon: [west, east] and lat: [south, north]")
        if self.land == "coastline":
            raise ValueError("land: coastline needs a geographic domain (lon, lat)")
        for axis in ("x", "y"):
            lo, hi = getattr(self, axis)
            if not lo < hi:
                raise ValueError(f"{axis} = [{lo:g}, {hi:g}]: need low < high")
        if (self.cells is None) == (self.resolution is None):
            raise ValueError("give exactly one of cells: [nx, ny] and resolution: <cell size>")
        return self


# ---- flows --------------------------------------------------------------------------------

class UniformFlow(Section):
    kind: Literal["uniform"]
    u: Speed = 0.0
    v: Speed = 0.0


class KinematicDoubleGyreFlow(Section):
    """Shadden et al. (2005) on [0, 2] × [0, 1]."""

    kind: Literal["kinematic-double-gyre"]
    A: Plain = 0.1
    eps: Plain = 0.25
    omega: Plain = 2 * math.pi / 10


OCEAN_CONFIGS = ("double_gyre", "strait", "cavity", "philippines")


class OceanModelFlow(Section):
    """A run of the embedded ocean model (cached on disk by its parameters)."""

    kind: Literal["ocean-model"]
    config: Literal[OCEAN_CONFIGS]
    parameters: dict[str, Any] = {}
    t_end: Annotated[Time, Field(gt=0)] | None = None  # end of the saved run (philippines: its duration)
    save_every: Annotated[Time, Field(gt=0)] | None = None
    max_steps: Annotated[int, Field(ge=1)] = 1_000_000  # of the model run (checked before it starts)

    @model_validator(mode="after")
    def _check(self):
        if self.config != "philippines" and (self.t_end is None or self.save_every is None):
            raise ValueError(f"config {self.config!r} needs t_end and save_every")
        return self


class FileFlow(Section):
    """A NetCDF/Zarr file of gridded velocities on (time, y, x) in the domain's units."""

    kind: Literal["file"]
    path: Annotated[str, Field(min_length=1)]
    u: str = "u"
    v: str = "v"
    x: str = "x"
    y: str = "y"
    time: str = "time"


class CurrentsFlow(Section):
    """A current forecast or re-analysis in lon/lat (Copernicus Marine, HYCOM, any CF file),
    averaged over ``depth`` (geographic domains only)."""

    kind: Literal["currents"]
    # a file, a Zarr store, a glob ("hycom/*.nc"), a list of files, or an OPeNDAP URL
    path: Annotated[str, Field(min_length=1)] | Annotated[list[Annotated[str, Field(min_length=1)]],
                                                          Field(min_length=1)]
    u: str | None = None  # variable names; found by layout or CF standard name when absent
    v: str | None = None
    depth: tuple[Annotated[Length, Field(ge=0)], Annotated[Length, Field(gt=0)]] = (0.0, 400.0)
    bottom: str | None = None  # a file with the sea-floor depth (e.g. CMEMS deptho), optional


FlowSpec = Annotated[UniformFlow | KinematicDoubleGyreFlow | OceanModelFlow | FileFlow | CurrentsFlow,
                     Field(discriminator="kind")]
FLOW_KINDS = ("uniform", "kinematic-double-gyre", "ocean-model", "file", "currents")


# ---- vehicles -----------------------------------------------------------------------------

class Vehicle(Section):
    name: Name
    start: Point
    goal: Point
    speed: Annotated[Speed, Field(gt=0)]
    release: Time = 0.0

    @model_validator(mode="after")
    def _check(self, info: ValidationInfo):
        if self.goal == self.start:
            raise ValueError("goal = start: a route needs a goal away from its start")
        crossing = _distance(self.start, self.goal, info) / self.speed
        limit = TIME_LIMITS[_system(info)]
        if crossing > limit:
            raise ValueError(f"speed = {self.speed:g}: the straight crossing from start to goal "
                             f"alone takes {crossing:.3g}{' s' if _system(info) == 'SI' else ''}, "
                             f"beyond {limit:g}; a faster vehicle")
        return self


def _distance(a, b, info: ValidationInfo) -> float:
    """From ``a`` to ``b``: in the scenario's units, or metres (about) between lon/lat points."""
    if not (info.context or {}).get("geographic"):
        return math.dist(a, b)
    lat = math.radians(0.5 * (a[1] + b[1]))
    return 111_195.0 * math.hypot((b[0] - a[0]) * math.cos(lat), b[1] - a[1])


class Follower(Section):
    name: Name
    start: Point
    speed: Annotated[Speed, Field(gt=0)] | None = None  # default: the leader's


# ---- obstacles ----------------------------------------------------------------------------

class CircleShape(Section):
    kind: Literal["circle"]
    radius: Annotated[Length, Field(gt=0)]


class EllipseShape(Section):
    kind: Literal["ellipse"]
    semi_axes: tuple[Annotated[Length, Field(gt=0)], Annotated[Length, Field(gt=0)]]
    angle_deg: Plain = 0.0  # of the first semi-axis, counter-clockwise from +x


class PolygonShape(Section):
    kind: Literal["polygon"]
    vertices: Annotated[list[Offset], Field(min_length=3)]  # relative to the motion's position


ShapeSpec = Annotated[CircleShape | EllipseShape | PolygonShape, Field(discriminator="kind")]


class FixedMotion(Section):
    kind: Literal["fixed"]
    position: Point


class ConstantVelocityMotion(Section):
    kind: Literal["constant-velocity"]
    position: Point  # at time t0
    velocity: tuple[Speed, Speed]
    t0: Time = 0.0


class PatrolMotion(Section):
    """Back and forth along ``points`` at ``speed``, at ``points[start]`` at time ``t0``."""

    kind: Literal["patrol"]
    points: Annotated[list[Point], Field(min_length=2)]
    speed: Annotated[Speed, Field(gt=0)]
    start: Annotated[int, Field(ge=0)] = 0
    t0: Time = 0.0

    @model_validator(mode="after")
    def _check(self):
        if self.start >= len(self.points):
            raise ValueError(f"start = {self.start}: need an index of points, 0 to {len(self.points) - 1}")
        return self


class TimetableMotion(Section):
    """Positions at times, interpolated linearly (held before the first and after the last)."""

    kind: Literal["timetable"]
    times: Annotated[list[Time], Field(min_length=2)]
    positions: Annotated[list[Point], Field(min_length=2)]

    @model_validator(mode="after")
    def _check(self):
        if len(self.times) != len(self.positions):
            raise ValueError(f"{len(self.times)} times and {len(self.positions)} positions: need as many")
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("times must increase strictly")
        return self


MotionSpec = Annotated[FixedMotion | ConstantVelocityMotion | PatrolMotion | TimetableMotion,
                       Field(discriminator="kind")]


class ObstacleSpec(Section):
    name: Name
    shape: ShapeSpec
    motion: MotionSpec


# ---- formations ---------------------------------------------------------------------------

class RegularPolygonScore(Section):
    kind: Literal["regular-polygon"]
    lambda_side: Annotated[Plain, Field(ge=0)] = 1.0
    lambda_angle: Annotated[Plain, Field(ge=0)] = 0.0

    @model_validator(mode="after")
    def _check(self):
        if self.lambda_side + self.lambda_angle <= 0:
            raise ValueError("lambda_side + lambda_angle must be > 0")
        return self


class FixedOffsetsScore(Section):
    kind: Literal["fixed-offsets"]
    offsets: Annotated[list[Offset], Field(min_length=1)]  # of each follower from the leader


ScoreSpec = Annotated[RegularPolygonScore | FixedOffsetsScore, Field(discriminator="kind")]


class Formation(Section):
    """Algorithm 1: a leader's optimal route and followers keeping a pattern."""

    name: Name
    leader: Vehicle
    followers: Annotated[list[Follower], Field(min_length=1)]
    score: ScoreSpec = RegularPolygonScore(kind="regular-polygon")
    N: Annotated[int, Field(ge=1, le=1000)] | None = 3
    times: list[Time] | None = None
    d_min: Annotated[Length, Field(ge=0)] = 0.0
    d_max: Annotated[Length, Field(gt=0)] | None = None
    fallback: Literal["relax", "error"] = "relax"
    reference: Literal["leader", "centre"] = "leader"
    along: Annotated[int, Field(ge=0, le=100)] = 0  # sub-times per interval where bounds and γ are checked
    regroup: Flag = False  # the leader's front is searched too when the followers cannot keep up
    max_delay: Annotated[Plain, Field(ge=0)] = 0.25  # regroups' delay, a fraction of the leader's time
    # fractions of the speed the vehicles may also take in an interval (Remark 3); [] keeps every
    # segment time-optimal
    slow: list[Annotated[float, Field(gt=0, lt=1)]] = []
    baseline: Flag = False  # also run the local predictor-corrector scheme (Appendix B)

    @model_validator(mode="after")
    def _check(self):
        if self.times is not None and self.N is not None:
            raise ValueError("give N or times, not both (set N: null to use times)")
        if self.times is None and self.N is None:
            raise ValueError("give N (a number of intervals) or times")
        if self.d_max is not None and self.d_max <= self.d_min:
            raise ValueError(f"d_max = {self.d_max:g} must exceed d_min = {self.d_min:g}")
        if isinstance(self.score, FixedOffsetsScore) and len(self.score.offsets) != len(self.followers):
            raise ValueError(f"score.offsets has {len(self.score.offsets)} points for "
                             f"{len(self.followers)} followers: need one per follower")
        return self


# ---- planning and outputs -----------------------------------------------------------------

class Planning(Section):
    preset: Literal["fast", "default", "accurate"] = "default"
    t_max: Annotated[Time, Field(gt=0)] | None = None  # latest arrival time (absolute)
    max_step: Annotated[Time, Field(gt=0)] | None = None  # longest time step (default: the CFL step)
    simulate: Flag = True  # re-simulate every heading schedule open-loop (miss distance)
    compare_blind: Flag = False  # also plan ignoring the obstacles ("-blind" routes)
    unreachable: Literal["raise", "skip"] = "raise"
    # limits on the work, checked before it starts (raise them for a bigger machine or a longer
    # wait): cells of the grid, time steps of a solve, memory (GB; default 80 % of the machine's)
    max_cells: Annotated[int, Field(ge=16)] = 10_000_000
    max_steps: Annotated[int, Field(ge=1)] = 1_000_000
    max_memory: Annotated[Plain, Field(gt=0)] | None = None


class Outputs(Section):
    figure: Flag = True
    animation: Flag = False
    frames: Annotated[int, Field(ge=2, le=2000)] = 48
    fps: Annotated[int, Field(ge=1, le=60)] = 8
    netcdf: Flag = True  # arrival-time fields and fronts (CF-NetCDF)
    fronts: Annotated[int, Field(ge=0, le=200)] = 6  # fronts saved per solve
    dpi: Annotated[int, Field(ge=30, le=600)] = 110


class Spec(Section):
    """A whole scenario, validated (quantities in the scenario's units)."""

    oceanreach: str | None = None  # the version that wrote the file (as-run copies)
    name: Name
    description: Annotated[str, Field(max_length=4000)] = ""
    units: Literal["nondimensional", "SI"] = "nondimensional"
    start_date: datetime | None = None  # UTC date of t = 0 (geographic scenarios)
    domain: Domain | None = None
    flow: FlowSpec
    vehicles: list[Vehicle] = []
    obstacles: list[ObstacleSpec] = []
    formations: list[Formation] = []
    planning: Planning = Planning()
    outputs: Outputs = Outputs()

    @model_validator(mode="after")
    def _check(self):
        if not self.vehicles and not self.formations:
            raise ValueError("nothing to plan: give vehicles or formations")
        names = [v.name for v in self.vehicles] + [f.name for f in self.formations]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"vehicle and formation names must be unique; repeated: {', '.join(dup)}")
        onames = [o.name for o in self.obstacles]
        dup = sorted({n for n in onames if onames.count(n) > 1})
        if dup:
            raise ValueError(f"obstacle names must be unique; repeated: {', '.join(dup)}")
        t_max = self.planning.t_max
        late = [v.name for v in self.vehicles + [f.leader for f in self.formations]
                if t_max is not None and v.release >= t_max]
        if late:
            raise ValueError(f"planning.t_max = {t_max:g}: not later than the release of "
                             f"{', '.join(late[:3])}; the latest arrival comes after the release")
        if self.planning.compare_blind and not self.obstacles:
            raise ValueError("planning.compare_blind = true needs obstacles")
        if self.domain is None and not isinstance(self.flow, OceanModelFlow | FileFlow):
            raise ValueError(f"flow kind {self.flow.kind!r} has no grid of its own: give a domain")
        if self.domain is not None:
            nx, ny = self.domain.shape
            if nx * ny > self.planning.max_cells:
                raise ValueError(
                    f"domain: {nx} x {ny} = {nx * ny:.3g} cells, more than planning.max_cells = "
                    f"{self.planning.max_cells:.3g} (a solve keeps about {BYTES_PER_CELL} bytes a "
                    f"cell: {nx * ny * BYTES_PER_CELL / 1e9:.3g} GB); use coarser cells, or raise "
                    "planning.max_cells")
        geo = self.domain is not None and self.domain.geographic
        if geo and self.units != "SI":
            raise ValueError("a geographic domain (lon, lat) needs units: SI")
        if geo and self.start_date is None:
            raise ValueError("a geographic scenario needs start_date: the UTC date of t = 0, "
                             "e.g. 2009-02-05T00:00:00Z")
        if isinstance(self.flow, CurrentsFlow) and not geo:
            raise ValueError("flow kind 'currents' (lon/lat files) needs a geographic domain (lon, lat)")
        if isinstance(self.flow, OceanModelFlow) and (self.flow.config == "philippines") != geo:
            raise ValueError("the ocean-model config 'philippines' needs a geographic domain (lon, lat), "
                             "and the other configs a nondimensional one")
        if geo and isinstance(self.flow, KinematicDoubleGyreFlow | FileFlow):
            raise ValueError(f"flow kind {self.flow.kind!r} is not geographic; use currents, uniform "
                             "or ocean-model")
        return self


# ---- validation with one message ------------------------------------------------------------

def validate(doc: Any, *, source: str = "scenario") -> Spec:
    """Validate a parsed YAML document.

    Raises
    ------
    ScenarioError
        ``"<source>: <key path> = <value>: <what is valid>"`` for the first mistake (with the
        number of further ones).
    """
    if not isinstance(doc, dict):
        raise ScenarioError(f"{source}: need a mapping of sections (name, flow, vehicles, ...), "
                            f"got {type(doc).__name__}")
    system = doc.get("units", "nondimensional")
    if system not in ("nondimensional", "SI"):
        raise ScenarioError(f"{source}: units = {shown(system)}: need nondimensional or SI")
    domain = doc.get("domain")
    geographic = isinstance(domain, dict) and ("lon" in domain or "lat" in domain)
    try:
        return Spec.model_validate(doc, context={"system": system, "geographic": geographic})
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        more = f" (and {len(errors) - 1} more)" if len(errors) > 1 else ""
        raise ScenarioError(f"{source}: {describe(errors[0], doc)}{more}") from None


def key_path(loc, doc) -> str:
    """``('vehicles', 2, 'speed')`` as ``vehicles[2].speed``, without union tags."""
    out, node = "", doc
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
            node = node[part] if isinstance(node, list) and part < len(node) else None
        elif isinstance(node, dict) and part in node:
            out += f".{part}" if out else str(part)
            node = node[part]
        elif part in _TAGS:
            continue  # the tag of a discriminated union: not a key of the file
        else:
            out += f".{part}" if out else str(part)
            node = None
    return out or "(top level)"


_UNION_TAGS = {"flow": list(FLOW_KINDS), "shape": ["circle", "ellipse", "polygon"],
               "motion": ["fixed", "constant-velocity", "patrol", "timetable"],
               "score": ["regular-polygon", "fixed-offsets"]}
_TAGS = {tag for tags in _UNION_TAGS.values() for tag in tags}


def describe(error: dict, doc) -> str:
    """One pydantic error as ``key path = value: what is valid``."""
    path = key_path(error["loc"], doc)
    if path == "(top level)" and error["type"] == "value_error":
        return error["msg"].removeprefix("Value error, ")
    kind, msg = error["type"], error["msg"]
    if msg.startswith("Value error, "):
        msg = msg[len("Value error, "):]
    if kind == "missing":
        return f"{path}: required key missing"
    if kind == "union_tag_not_found":
        tags = _UNION_TAGS.get(path.split(".")[-1].split("[")[0], [])
        return f"{path}: missing 'kind'; one of {', '.join(tags)}"
    if kind == "union_tag_invalid":
        tags = ", ".join(_expected_tags(error))
        return f"{path}.kind = {shown(error['input'].get('kind'))}: must be one of {tags}"
    if kind == "extra_forbidden":
        return f"{path}: unknown key"
    value = error.get("input")
    if isinstance(value, dict | list) and kind not in ("too_short", "too_long"):
        return f"{path}: {_lower(msg)}"
    return f"{path} = {shown(value)}: {_lower(msg)}"


def _expected_tags(error: dict) -> list[str]:
    ctx = error.get("ctx") or {}
    tags = ctx.get("expected_tags", "")
    return [t.strip().strip("'") for t in str(tags).split(",") if t.strip()]


def _lower(msg: str) -> str:
    msg = msg.replace("Input should be", "must be").replace("Field required", "required")
    return msg[:1].lower() + msg[1:]


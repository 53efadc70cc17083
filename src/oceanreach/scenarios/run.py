"""Running a scenario: plan every vehicle and formation, and write the outputs, all or nothing.

The outputs go to a hidden folder beside ``out`` first and replace ``out`` in one step at the
end: a run that fails or is killed leaves no half-written result, and an earlier result in
``out`` is replaced only when asked (``force=True``).

Files in ``out``:

``summary.json``
    Units, every route's summary (durations, lengths, miss distances, clearances), the
    obstacle comparison, formations (γ, sides, optimisations), solver statistics.
``routes.csv``
    ``vehicle,t,x,y,heading`` (``lon,lat,bearing`` in geographic runs), ``speed`` (through
    the water, from each point on); obstacle-blind routes carry the suffix ``-blind``, members of
    a formation are named ``FORMATION/NAME`` (leader first, in the polygon's cyclic order).
``reach.nc``
    CF-1.8 NetCDF: the arrival-time field of every forward solve and reachability fronts as
    line geometries (:func:`oceanreach.io.outputs.reach_dataset`).
``formations.nc``
    With formations: γ(t) and the polygon's sides over time.
``scenario.yaml``
    The scenario as run (overrides applied), with the package version.
``plan.png`` / ``routes.png`` / ``formation[-NAME].png``, ``routes.gif``
    Figures and the animation (``outputs`` section).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np

from oceanreach.errors import PlacedError, UnreachableGoal
from oceanreach.io.outputs import (
    formations_dataset,
    reach_dataset,
    write_netcdf,
    write_routes_csv,
    write_summary,
)
from oceanreach.levelset.settings import Settings
from oceanreach.planning.fly import flight_check
from oceanreach.planning.plan import plan_many
from oceanreach.scenarios import schema as S
from oceanreach.scenarios.build import Problem, build
from oceanreach.scenarios.folders import OutputExists, prepare_out, staging

__all__ = ["OutputExists", "Quiet", "prepare_out", "run"]


class Quiet:
    """The reporter that says nothing: ``say(message)``, ``front(label, t0, t_estimate) ->
    progress(t, steps)`` (``t_estimate``: when the last goal may be reached),
    ``count(label) -> progress(k, n)``."""

    def say(self, message: str) -> None:
        pass

    def front(self, label: str, t0=None, t_estimate=None):
        return None

    def count(self, label: str):
        return None

    def done(self) -> None:
        pass


def units(spec: S.Spec) -> dict:
    if spec.units == "SI":
        return {"length": "m", "time": "s", "speed": "m/s", "heading": "radians counter-clockwise from +x"}
    return {"length": "nondimensional", "time": "nondimensional", "speed": "nondimensional",
            "heading": "radians counter-clockwise from +x"}


def run(spec: S.Spec, out, *, doc: dict | None = None, base: Path | None = None, force: bool = False,
        report=None) -> dict:
    """Plan ``spec`` and write its outputs to the folder ``out``; returns the summary.

    Parameters
    ----------
    spec : Spec
        The validated scenario.
    out : path
        Output folder; must not hold an earlier result unless ``force``.
    doc : dict, optional
        The scenario document as run (written to ``scenario.yaml``); default ``spec`` itself.
    base : path, optional
        Folder relative paths in the scenario start from.
    report : object, optional
        Progress reporter (:class:`Quiet` by default).
    """
    out = Path(out)
    report = report or Quiet()
    prepare_out(out, force)
    problem = build(spec, base=base, progress=report)
    try:
        plans = _plan(problem, report)
    except PlacedError as exc:  # (a failed backtracking, a folded start front, ...)
        if problem.geo is None:
            raise
        raise _in_lonlat(exc, problem.geo) from None
    with staging(out) as stage:
        summary = _write(problem, plans, stage, doc, report, base)
    report.done()
    return summary


# ---- planning -----------------------------------------------------------------------------

def _unreached(problem: Problem, vs: list, who: str, exc: UnreachableGoal) -> str:
    """The solve's UnreachableGoal said again for the scenario: in a geographic run, vehicles by
    name, goals in lon/lat, passages in metres and t_max in days."""
    geo = problem.geo
    if geo is None or not exc.goals:
        limited = "" if exc.enclosed or exc.stopped else (
            " (planning.t_max, or the end of the currents, limits the mission)")
        return f"vehicles {who}: {exc}{limited}"
    from oceanreach.geo import format_position

    def goal(k):
        lon, lat = geo.projection.inverse(*vs[k].goal)
        return f"{vs[k].name}'s goal {format_position(float(lon), float(lat))}"

    if exc.enclosed:
        msg = (", ".join(goal(k) for k in exc.enclosed) + ": in water the grid does not join to "
               "the start's, so no t_max reaches it")
        p = exc.passage
        if p is not None:
            lon, lat = geo.projection.inverse(p.x, p.y)
            msg += (f"; the coastline joins them through a passage at "
                    f"{format_position(float(lon), float(lat))} {p.describe(' m', 0)}, narrower "
                    f"than the grid resolves: use domain.resolution <= {p.resolve_with:.0f} m")
        return msg
    if exc.stopped:
        return (", ".join(goal(k) for k in exc.goals) + ": enclosed: the front filled all the "
                "water it can reach (closed off by land, obstacles or the current) and stopped, so "
                "no t_max reaches it")
    t_max = problem.spec.planning.t_max
    when = "" if t_max is None else f" by planning.t_max = {t_max / 86400.0:g} days"
    return (", ".join(goal(k) for k in exc.goals) + f": not reached{when}; a later t_max, a "
            "faster vehicle or currents that last longer may reach it")

def _in_lonlat(exc: PlacedError, geo) -> PlacedError:
    """An error at places of the grid (a failure of the backtracking, a start front that folds,
    a formation without a feasible pattern) in a geographic run's units: places in lon/lat,
    times as dates."""
    from oceanreach.geo import format_position

    def position(x, y):
        lon, lat = geo.projection.inverse(x, y)
        return format_position(float(lon), float(lat))

    def time(t):
        return f"{np.datetime_as_string(geo.date(t), unit='m')}Z"

    return exc.restated(position, time)


def _arrival_estimate(vs: list, t_max) -> float:
    """When the last of the vehicles ``vs`` (one solve) may arrive, for the progress bar: the
    longest start–goal distance at the vehicle's speed (or ``t_max``, if sooner)."""
    v0 = vs[0]
    far = max(float(np.hypot(v.goal[0] - v0.start[0], v.goal[1] - v0.start[1])) for v in vs)
    t = v0.release + far / v0.speed
    return t if t_max is None else min(t, t_max)


def _plan(problem: Problem, report) -> dict:
    spec, grid, flow, obs = problem.spec, problem.grid, problem.flow, problem.obstacles
    p = spec.planning
    settings = Settings.preset(p.preset)
    if p.max_step is not None:
        settings = settings.replace(max_step=p.max_step)
    aware, blind, unreached, solves = [], [], [], []
    for k, idx in enumerate(problem.groups):
        vs = [spec.vehicles[i] for i in idx]
        v0 = vs[0]
        common = dict(start=v0.start, goals=[v.goal for v in vs], speed=v0.speed, t0=v0.release,
                      t_max=p.t_max, settings=settings, simulate=p.simulate,
                      names=[v.name for v in vs], unreachable=p.unreachable)
        label = f"solve-{k + 1}"
        who = ", ".join(v.name for v in vs[:4]) + (f" and {len(vs) - 4} more" if len(vs) > 4 else "")
        eta = (v0.release, _arrival_estimate(vs, p.t_max))
        try:
            routes = plan_many(flow, grid, obstacles=obs, progress=report.front(
                f"front for {who}" + (" among obstacles" if obs else ""), *eta), **common)
        except UnreachableGoal as exc:
            raise UnreachableGoal(_unreached(problem, vs, who, exc), result=exc.result, goals=exc.goals,
                                  enclosed=exc.enclosed, passage=exc.passage,
                                  stopped=exc.stopped) from None
        unreached += [v.name for v, r in zip(vs, routes, strict=True) if r is None]
        if p.compare_blind:
            # backtracked as the routes among the obstacles are (on the kept level sets when
            # obstacles move), so that a route no obstacle comes near is the same route
            moving = any(not getattr(o, "steady", False) for o in obs)
            blind_common = {**common, "settings": settings.replace(keep_levels=True) if moving
                            else settings}
            free = plan_many(flow, grid, progress=report.front("front ignoring the obstacles", *eta),
                             **blind_common)
            unreached += [v.name for v, r in zip(vs, free, strict=True) if r is None]
            keep = [a is not None and b is not None for a, b in zip(routes, free, strict=True)]
            h = min(grid.dx, grid.dy)
            blind += [replace(r, clearances=tuple(o.clearance_along(r.t, r.xy, spacing=0.1 * h) for o in obs))
                      for r, ok in zip(free, keep, strict=True) if ok]
            _solve(solves, free, f"{label}-blind", [v.name for v in vs], False)
            routes = [r for r, ok in zip(routes, keep, strict=True) if ok]
        routes = [r for r in routes if r is not None]
        _solve(solves, routes, label, [v.name for v in vs], bool(obs))
        aware += routes
    groups = []
    for k, f in enumerate(spec.formations):
        groups.append(_formation(problem, f, settings, report))
        _solve(solves, [groups[-1]["result"].leader], f"formation-{k + 1}", [f"{f.name}/{f.leader.name}"],
               bool(obs))
    # each route flown at its speed: the speed through the water its times imply, and its
    # arrival against the front's
    cell = min(grid.dx, grid.dy)

    def checked(r):
        return replace(r, info={**r.info, "flight": flight_check(r, flow, cell)})

    aware = [checked(r) for r in aware]
    blind = [checked(r) for r in blind]
    for g in groups:
        g["routes"] = [checked(r) for r in g["routes"]]
    return {"aware": aware, "blind": blind, "unreached": sorted(set(unreached)), "solves": solves,
            "formations": groups}


def _solve(solves: list, routes, label: str, names, obstacles: bool) -> None:
    routes = [r for r in routes if r is not None]
    if routes:
        solves.append({"label": label, "result": routes[0].info["reach"], "vehicles": list(names),
                       "obstacles": obstacles})


def _formation(problem: Problem, f: S.Formation, settings, report) -> dict:
    from oceanreach.formation import FixedOffsets, RegularPolygon, local_formation, plan_formation

    score = (RegularPolygon(f.score.lambda_side, f.score.lambda_angle)
             if isinstance(f.score, S.RegularPolygonScore) else FixedOffsets(f.score.offsets))
    speeds = [f.leader.speed] + [m.speed or f.leader.speed for m in f.followers]
    speed = speeds[0] if len(set(speeds)) == 1 else speeds
    starts = [m.start for m in f.followers]
    group = plan_formation(
        problem.flow, problem.grid, leader_start=f.leader.start, leader_goal=f.leader.goal,
        followers=starts, speed=speed, t0=f.leader.release, N=f.N, times=f.times, score=score,
        d_min=f.d_min, d_max=np.inf if f.d_max is None else f.d_max, fallback=f.fallback,
        settings=settings, obstacles=problem.obstacles, reference=f.reference,
        along=f.along, regroup=f.regroup, max_delay=f.max_delay, slow=f.slow,
        progress=report.count(f"formation {f.name}: {1 + len(f.followers)} vehicles, pattern optimisations"))
    names = [f.leader.name] + [m.name for m in f.followers]
    routes = [replace(r, name=f"{f.name}/{n}") for r, n in zip(group.routes, names, strict=True)]
    baseline = None
    if f.baseline:
        local = local_formation(problem.flow, problem.grid, starts=[f.leader.start, *starts],
                                goal=f.leader.goal, speed=speed, t0=f.leader.release, score=score,
                                settings=settings)
        baseline = {"scheme": "local predictor-corrector about the centre of mass (Appendix B)",
                    "gamma_mean": local.gamma_mean, "gamma_max": local.gamma_max,
                    "side_min": float(local.sides.min()), "side_max": float(local.sides.max()),
                    "centre_duration": float(local.leader.arrival_time - f.leader.release)}
    return {"spec": f, "result": group, "routes": routes, "baseline": baseline}


# ---- outputs ------------------------------------------------------------------------------

def _write(problem: Problem, plans: dict, stage: Path, doc, report, base=None) -> dict:
    import oceanreach
    from oceanreach.scenarios.catalogue import dump

    spec = problem.spec
    u = units(spec)
    formation_routes = [r for g in plans["formations"] for r in g["routes"]]
    all_routes = plans["aware"] + formation_routes
    blind = [replace(r, name=r.name + "-blind") for r in plans["blind"]]
    geo = problem.geo
    write_routes_csv(stage / "routes.csv", all_routes + blind,
                     projection=geo.projection if geo else None)
    extra = {}
    if geo is not None:
        extra["geographic"] = _geo_outputs(stage, problem, all_routes, blind)
        for p in extra["geographic"].get("passages", []):
            report.say(f"passage at {p['at']} is narrower than the grid resolves "
                       f"({'less than' if p['width_at_most'] else 'about'} {p['width_m']:.0f} m "
                       f"of water): the routes do not use it; use domain.resolution <= "
                       f"{p['resolve_with_m']:.0f} m to let them")
    if plans["blind"]:
        extra["comparison"] = _comparison(plans)
        extra["blind_vehicles"] = [r.summary() for r in plans["blind"]]
    if spec.obstacles:
        extra["obstacles"] = [_obstacle_summary(o, s, spec) for o, s in zip(problem.obstacles, spec.obstacles,
                                                                            strict=True)]
    if plans["formations"]:
        extra["formations"] = [{"name": g["spec"].name, "vehicles": [r.name for r in g["routes"]],
                                **g["result"].summary(), "baseline": g["baseline"]}
                               for g in plans["formations"]]
        for f, g in zip(extra["formations"], plans["formations"], strict=True):
            f["short_of_their_points"] = _short(g, problem.geo)
    flow_info = {"kind": spec.flow.kind}
    ds = problem.dataset
    if ds is not None and "cache_key" in ds.attrs:
        flow_info["cache_key"] = ds.attrs["cache_key"]
    summary = write_summary(
        stage / "summary.json", scenario=spec.name, units=u, routes=all_routes,
        oceanreach=oceanreach.__version__, unreached=plans["unreached"], **extra, flow=flow_info,
        solver={s["label"]: s["result"].stats for s in plans["solves"]},
        grid={"x": list(problem.grid.x), "y": list(problem.grid.y), "shape": list(problem.grid.shape),
              "land_cells": int(problem.grid.land.sum()) if problem.grid.land is not None else 0},
    )
    _write_netcdf(stage, plans, spec, u, geo)
    as_run = {"oceanreach": oceanreach.__version__,
              **{k: v for k, v in _absolute(doc if doc is not None else spec.model_dump(mode="json"),
                                            base).items() if k != "oceanreach"}}
    from oceanreach.files import atomic_write

    with atomic_write(stage / "scenario.yaml") as fh:
        fh.write(dump(as_run))
    if spec.outputs.figure or spec.outputs.animation:
        report.say("figures")
        from oceanreach.scenarios.figures import draw

        draw(stage, problem, plans=plans)
    return summary


def _write_netcdf(stage: Path, plans: dict, spec: S.Spec, u: dict, geo) -> None:
    """``reach.nc`` (if asked for) and ``formations.nc`` (if there are formations), CF-1.8,
    georeferenced in geographic runs."""
    if spec.outputs.netcdf and plans["solves"]:
        write_netcdf(reach_dataset(plans["solves"], n_fronts=spec.outputs.fronts, units=u,
                                   projection=geo.projection if geo else None,
                                   start_date=geo.start_date if geo else None),
                     stage / "reach.nc")
    if plans["formations"]:
        write_netcdf(formations_dataset(plans["formations"], units=u,
                                        start_date=geo.start_date if geo else None),
                     stage / "formations.nc")


def _short(group: dict, geo) -> list:
    """The formation's segments that end short of their points, named as the scenario names the
    vehicles, their places also in lon/lat in a geographic run."""
    names = {r.name: named.name for r, named in zip(group["result"].routes, group["routes"], strict=True)}
    out = []
    for c in group["result"].short:
        c = {**c, "vehicle": names[c["vehicle"]]}
        if geo is not None:
            lon, lat = geo.projection.inverse(*c["at"])
            c["lonlat"] = [float(lon), float(lat)]
        out.append(c)
    return out


def _absolute(doc: dict, base) -> dict:
    """``doc`` with the files its flow names as absolute paths (relative ones start from
    ``base``, the scenario file's folder): the run's ``scenario.yaml`` then runs, and redraws,
    from anywhere."""
    flow = doc.get("flow")
    if not isinstance(flow, dict):
        return doc
    root = Path(base) if base is not None else Path.cwd()

    def absolute(v):
        if isinstance(v, list):
            return [absolute(x) for x in v]
        if not isinstance(v, str) or v.startswith(("http://", "https://")):
            return v
        if Path(v).expanduser().is_absolute():
            return v
        return str((root / v).resolve())

    return {**doc, "flow": {k: absolute(v) if k in ("path", "bottom") else v for k, v in flow.items()}}


def _geo_outputs(stage: Path, problem: Problem, routes: list, blind: list) -> dict:
    """GeoJSON and GPX of the routes, and each route in lon/lat, dates and days; checked
    against the coastline polygons (metres of the route on land)."""
    from oceanreach.geo import format_position, write_geojson, write_gpx, write_kml

    geo = problem.geo
    everything = routes + blind
    if everything:
        t_ref = min(float(r.t0) for r in everything)
        release = geo.date(t_ref)
        write_geojson(stage / "routes.geojson", everything, geo.projection, release)
        write_geojson(stage / "points.geojson", everything, geo.projection, release, layer="points")
        write_gpx(stage / "routes.gpx", everything, geo.projection, release)
        write_kml(stage / "routes.kml", everything, geo.projection, release)
    out = {"projection": geo.projection.crs.srs, "start_date": str(geo.start_date) + "Z",
           "region": {"lon": list(geo.region.lon), "lat": list(geo.region.lat),
                      "resolution_m": geo.region.resolution}, "routes": []}
    truth = None
    if geo.coastline is not None:
        from oceanreach.geo.coastline import LICENCE, Coastline

        # every route is checked against the full-resolution shorelines, whatever it was planned on
        truth = geo.coastline if geo.coastline.resolution == "f" else Coastline.load(geo.region, "f")
        out["coastline"] = {"resolution": problem.spec.domain.coastline, "checked_against": "f",
                            "credit": LICENCE}
        out["passages"] = _passages(problem, routes)
    for r in everything:
        (slon, slat), (glon, glat) = (geo.projection.inverse(*r.start), geo.projection.inverse(*r.goal))
        entry = {"name": r.name, "start": format_position(float(slon), float(slat)),
                 "goal": format_position(float(glon), float(glat)),
                 "start_lonlat": [float(slon), float(slat)], "goal_lonlat": [float(glon), float(glat)],
                 "departure": str(geo.date(r.t0)) + "Z", "arrival": str(geo.date(r.arrival_time)) + "Z",
                 "duration_days": r.duration / 86400.0, "length_km": r.length / 1e3}
        if truth is not None:
            entry["on_land_m"] = truth.land_length(r, geo.projection)
        out["routes"].append(entry)
    return out


def _passages(problem: Problem, routes: list) -> list:
    """The passages the coastline leaves open but the grid closes, from the water the routes
    start in: where they are, how wide, and the cell size that would resolve them."""
    from oceanreach.geo import format_position
    from oceanreach.passages import closed_passages, components_at, water_components

    grid, geo = problem.grid, problem.geo
    labels = water_components(grid)
    homes = sorted(set().union(*(components_at(grid, labels, r.start) for r in routes)))
    out = []
    for p in closed_passages(grid, among=homes):
        lon, lat = geo.projection.inverse(p.x, p.y)
        out.append({"at": format_position(float(lon), float(lat)), "lonlat": [float(lon), float(lat)],
                    "width_m": p.width, "width_at_most": p.at_most, "resolve_with_m": p.resolve_with})
    return out


def _comparison(plans: dict) -> list:
    out = []
    for b in plans["blind"]:
        a = next((r for r in plans["aware"] if r.name == b.name), None)
        out.append({
            "vehicle": b.name, "goal": list(b.goal), "duration_blind": b.duration,
            "duration": a.duration if a else None, "delay": (a.duration - b.duration) if a else None,
            "blind_enters": [c.obstacle for c in b.clearances if c.distance < 0.0],
            "min_clearance": min(c.distance for c in a.clearances) if a and a.clearances else None,
        })
    return out


def _obstacle_summary(o, s: S.ObstacleSpec, spec: S.Spec) -> dict:
    t = min([v.release for v in spec.vehicles] + [f.leader.release for f in spec.formations])
    return {"name": o.name, "shape": s.shape.model_dump(), "motion": s.motion.kind,
            "position_at_release": [float(v) for v in o.position(t)],
            "velocity": [float(v) for v in o.velocity(t)]}

"""Output files, written atomically: a crash leaves no half-written file."""

from __future__ import annotations

import csv
import io
import json
from collections.abc import Sequence

import numpy as np

from oceanreach.files import atomic_write
from oceanreach.planning.route import Route

__all__ = ["atomic_write", "formations_dataset", "reach_dataset", "read_fronts", "write_netcdf",
           "write_routes_csv", "write_summary"]


def _jsonable(value):
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, float) and not np.isfinite(value):
        return None
    return value


def write_summary(path, *, scenario: str, units: dict, routes: Sequence[Route], **extra) -> dict:
    """``summary.json``: scenario, units, and per vehicle name, start, goal, speed, t0,
    arrival_time, duration, length (plus miss distance)."""
    doc = {"scenario": scenario, "units": units,
           "vehicles": [r.summary() for r in routes], **extra}
    doc = _jsonable(doc)
    with atomic_write(path) as fh:
        json.dump(doc, fh, indent=2)
        fh.write("\n")
    return doc


def write_routes_csv(path, routes: Sequence[Route], *, projection=None) -> None:
    """``routes.csv`` with header ``vehicle,t,x,y,heading`` (heading in radians from +x); with
    a ``projection`` (geographic runs: x, y in metres, t in seconds from the scenario's start
    date) also ``lon,lat`` (degrees) and ``bearing`` (degrees clockwise from true north); then
    ``speed``, the speed through the water from that point on (below the vehicle's speed
    where a formation's vehicle slows down to keep the pattern)."""
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(["vehicle", "t", "x", "y", "heading"] + (["lon", "lat", "bearing"] if projection else [])
               + ["speed"])
    for r in routes:
        if projection is not None:
            lon, lat = projection.inverse(r.xy[:, 0], r.xy[:, 1])
            bearing = projection.bearing(r.heading, r.xy[:, 0], r.xy[:, 1])
        speed = r.speed_at(r.t)
        for k, (t, (x, y), h) in enumerate(zip(r.t, r.xy, r.heading, strict=True)):
            row = [r.name, f"{t:.10g}", f"{x:.10g}", f"{y:.10g}", f"{h:.10g}"]
            if projection is not None:
                row += [f"{lon[k]:.7f}", f"{lat[k]:.7f}", f"{bearing[k]:.3f}"]
            row.append(f"{speed[k]:.10g}")
            w.writerow(row)
    with atomic_write(path) as fh:
        fh.write(buf.getvalue())


def reach_dataset(solves: Sequence[dict], *, n_fronts: int = 6, units: dict | None = None,
                  projection=None, start_date=None):
    """The arrival-time fields of forward solves, and fronts, as a CF-1.8 ``xarray.Dataset``.

    Parameters
    ----------
    solves : sequence of dict
        ``{"label": str, "result": ReachResult, "vehicles": [names], "obstacles": bool}``; all
        on the same grid.
    n_fronts : int
        Fronts ``T(x) = t`` saved per solve, evenly spaced from release to the last arrival,
        as CF-1.8 line geometries (``geometry_type = "line"``: node counts, part node counts
        and node coordinates, Section 7.5 of the CF conventions).
    units : dict
        ``{"length": ..., "time": ..., "speed": ...}`` as the summary names them.
    projection, start_date : optional
        Geographic runs: the :class:`~oceanreach.geo.LocalProjection` of x, y (written as the
        grid mapping ``crs`` with 2-D ``lon``/``lat``), and the UTC date of t = 0 (times are
        written as seconds since it).

    Returns
    -------
    xarray.Dataset
        ``arrival_time(solve, y, x)`` (NaN where never reached), per-solve ``solve_name``,
        ``t0``, ``speed``, ``start_x``, ``start_y``, ``vehicles``, and the fronts
        ``front_time(front)``, ``front_solve(front)`` with their geometry container
        ``front_geometry``.
    """
    import xarray as xr

    from oceanreach.io.cf import georeference, udunits

    u = udunits(units or {}, start_date)
    lu, tu = u.get("length", "1"), u.get("time", "1")
    grid = solves[0]["result"].grid
    arrival = np.stack([np.asarray(s["result"].arrival, dtype=float) for s in solves])
    times, owners, node_count, part_count, xs, ys = _front_lines(solves, n_fronts)
    ds = xr.Dataset(
        {
            "arrival_time": (("solve", "y", "x"), arrival, {
                "long_name": "first arrival time of the reachability front", "units": tu,
                "comment": "NaN where the front never arrived (land, or not reached)"}),
            "t0": ("solve", [float(s["result"].t0) for s in solves],
                   {"long_name": "release time", "units": tu}),
            "t_end": ("solve", [float(s["result"].t_end) for s in solves],
                      {"long_name": "time the forward solve stopped", "units": tu}),
            "solve_name": ("solve", [s["label"] for s in solves], {"long_name": "forward solve"}),
            "speed": ("solve", [float(s["result"].speed) for s in solves],
                      {"long_name": "vehicle speed through the water", "units": u.get("speed", "1")}),
            "start_x": ("solve", [float(s["result"].start[0]) for s in solves],
                        {"long_name": "start x", "units": lu}),
            "start_y": ("solve", [float(s["result"].start[1]) for s in solves],
                        {"long_name": "start y", "units": lu}),
            "vehicles": ("solve", [",".join(s["vehicles"]) for s in solves],
                         {"long_name": "vehicles planned with this solve"}),
            "avoids_obstacles": ("solve", np.array([int(bool(s["obstacles"])) for s in solves], np.int8),
                                 {"long_name": "1 if the front avoided the obstacles",
                                  "flag_values": np.array([0, 1], np.int8),
                                  "flag_meanings": "obstacle_blind obstacle_avoiding"}),
            "front_time": ("front", np.asarray(times, float), {
                "long_name": "time of the reachability front", "units": tu,
                "geometry": "front_geometry"}),
            "front_solve": ("front", np.asarray(owners, np.int32),
                            {"long_name": "index of the solve along dimension solve"}),
            "front_geometry": ((), np.int32(0), {
                "geometry_type": "line", "node_count": "front_node_count",
                "part_node_count": "front_part_node_count",
                "node_coordinates": "front_x front_y"}),
            "front_node_count": ("front", np.asarray(node_count, np.int32),
                                 {"long_name": "nodes of each front"}),
            "front_part_node_count": ("front_part", np.asarray(part_count, np.int32),
                                      {"long_name": "nodes of each line of a front"}),
            "front_x": ("front_node", _cat(xs), {"units": lu, "axis": "X", "long_name": "front node x"}),
            "front_y": ("front_node", _cat(ys), {"units": lu, "axis": "Y", "long_name": "front node y"}),
        },
        coords={
            # (an axis X/Y without a projection's standard name reads as lon/lat to the checkers;
            # georeference adds both to a projected grid)
            "x": ("x", grid.xc, {"units": lu, "long_name": "cell centre x"}),
            "y": ("y", grid.yc, {"units": lu, "long_name": "cell centre y"}),
        },
        attrs=_attrs("oceanreach arrival-time fields and reachability fronts"),
    )
    gridded = ["arrival_time"]
    if grid.land is not None:
        ds["land"] = (("y", "x"), grid.land.astype(np.int8),
                      {"long_name": "land mask", "flag_values": np.array([0, 1], np.int8),
                       "flag_meanings": "water land"})
        gridded.append("land")
    if projection is not None:
        ds = georeference(ds, projection, grid_vars=gridded)
    return ds


def _front_lines(solves, n_fronts: int):
    """The fronts of each solve, evenly spaced from release to its last arrival, as the arrays
    of CF line geometries: per front its time, solve and node count; per line its node count;
    the nodes' x and y."""
    times, owners, node_count, part_count, xs, ys = [], [], [], [], [], []
    for k, s in enumerate(solves):
        r = s["result"]
        ends = [float(t) for t in r.goal_times if t is not None and np.isfinite(t)]
        t_last = min(max(ends) if ends else float(np.nanmax(r.arrival)), float(r.t_end))
        for t in np.linspace(r.t0, t_last, n_fronts + 1)[1:] if n_fronts else []:
            lines = [ln for ln in r.fronts([t])[0] if len(ln) >= 2]
            times.append(float(t))
            owners.append(k)
            node_count.append(sum(len(ln) for ln in lines))
            for ln in lines:
                part_count.append(len(ln))
                xs.append(ln[:, 0])
                ys.append(ln[:, 1])
    return times, owners, node_count, part_count, xs, ys


def formations_dataset(groups: Sequence[dict], *, units: dict | None = None, start_date=None):
    """The coordination score γ(t) and the polygon's sides of each formation as a CF-1.8
    ``xarray.Dataset``: for formation k (from 1), ``fk_gamma(fk_time)``, ``fk_sides(fk_side,
    fk_time)`` (the other dimension left of time, as CF 2.4 recommends); ``groups``:
    ``{"spec": FormationSpec, "result": FormationResult}``."""
    import xarray as xr

    from oceanreach.io.cf import udunits

    u = udunits(units or {}, start_date)
    ds = xr.Dataset(attrs=_attrs("oceanreach formation scores over time"))
    for k, g in enumerate(groups):
        r, p, name = g["result"], f"f{k + 1}_", g["spec"].name
        time = {"units": u.get("time", "1"), "long_name": "time"}
        if "since" in time["units"]:  # dates: the calendar they are counted in (CF 4.4.1)
            time["calendar"] = "standard"
        ds = ds.assign_coords({p + "time": (p + "time", np.asarray(r.t, float), time)})
        ds[p + "gamma"] = (p + "time", np.asarray(r.gamma, float),
                           {"long_name": f"coordination score of {name}", "units": "1", "formation": name})
        ds[p + "sides"] = ((p + "side", p + "time"), np.asarray(r.sides, float).T,
                           {"long_name": f"sides of the polygon of {name}", "units": u.get("length", "1")})
    return ds


def _attrs(title: str) -> dict:
    from oceanreach import __version__

    return {"Conventions": "CF-1.8", "title": title,
            "source": "oceanreach level-set reachability (Lolla, Haley & Lermusiaux 2015)",
            "history": f"written by oceanreach {__version__}"}


def _cat(arrays) -> np.ndarray:
    return np.concatenate(arrays) if arrays else np.zeros(0)


def read_fronts(ds) -> list[dict]:
    """The fronts of :func:`reach_dataset` back as ``{"solve", "t", "lines": [(n, 2) arrays]}``."""
    out, node, part = [], 0, 0
    parts = np.asarray(ds["front_part_node_count"])
    x, y = np.asarray(ds["front_x"]), np.asarray(ds["front_y"])
    for t, k, n in zip(np.asarray(ds["front_time"]), np.asarray(ds["front_solve"]),
                       np.asarray(ds["front_node_count"]), strict=True):
        lines, used = [], 0
        while used < n:
            m = int(parts[part])
            lines.append(np.column_stack([x[node:node + m], y[node:node + m]]))
            node, used, part = node + m, used + m, part + 1
        out.append({"solve": int(k), "t": float(t), "lines": lines})
    return out


def write_netcdf(ds, path) -> None:
    """``ds`` to ``path`` (NetCDF-4, the CF encodings of :func:`oceanreach.io.cf.encoding`),
    atomically."""
    from oceanreach.files import atomic_path
    from oceanreach.io.cf import encoding

    with atomic_path(path) as tmp:
        ds.to_netcdf(tmp, format="NETCDF4", encoding=encoding(ds))

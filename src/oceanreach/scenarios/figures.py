"""The figures and the animation of a scenario run, drawn after the run or redrawn from its
saved outputs (``oceanreach plot DIR``)."""

from __future__ import annotations

import csv
import json
import shutil
from pathlib import Path
from types import SimpleNamespace

import numpy as np

from oceanreach.errors import InvalidInput

__all__ = ["draw", "redraw"]


def _ffmpeg() -> bool:
    if shutil.which("ffmpeg"):
        return True
    try:  # the imageio-ffmpeg wheel carries a binary
        import imageio_ffmpeg
        import matplotlib as mpl

        mpl.rcParams["animation.ffmpeg_path"] = imageio_ffmpeg.get_ffmpeg_exe()
        return True
    except ImportError:
        return False


def _panel_times(t0: float, t1: float, geo) -> np.ndarray:
    """Four times from release to the last arrival; on maps rounded to the hour (dated titles)."""
    times = np.linspace(t0, t1, 5)[1:]
    if geo is not None and t1 - t0 > 4 * 86400.0:
        times = np.clip(np.round(times / 3600.0) * 3600.0, t0, t1)
    return times


def _formation_title(spec, f, r, geo) -> str:
    from oceanreach.viz.labels import date_text, duration_words

    what = f"N = {f.N}" if f.N is not None else f"{len(f.times)} optimisations"
    if geo is None:
        tu = "" if spec.units == "nondimensional" else " s"
        return (f"{spec.name}, formation {f.name}: {what}, released at t = {f.leader.release:g}{tu}; "
                f"leader arrives after {r.leader.duration:.4g}{tu}")
    return (f"{spec.name}, formation {f.name}: {what}, released {date_text(f.leader.release, geo)}; "
            f"leader arrives after {duration_words(r.leader.duration)} "
            f"({date_text(r.leader.arrival_time, geo)})")


def draw(folder: Path, problem, *, plans: dict) -> list[Path]:
    """Draw the figures of ``plans`` into ``folder``; returns the paths written. Geographic
    scenarios (``problem.geo``) get maps: coastline, graticule, scale bar, dates, cm/s."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    from oceanreach.viz import plot_avoidance, plot_formation, plot_plan, save_animation, save_figure

    spec, grid, flow, obs, geo = problem.spec, problem.grid, problem.flow, problem.obstacles, problem.geo
    out, written = Path(folder), []
    aware, blind = plans["aware"], plans["blind"]
    if spec.outputs.figure and aware:
        if obs:
            t0 = min(r.t0 for r in aware)
            t1 = max(r.arrival_time for r in aware)
            fig = plot_avoidance(flow, grid, aware, obs, _panel_times(t0, t1, geo),
                                 blind=blind or None, geo=geo,
                                 title=f"{spec.name}: time-optimal routes among {len(obs)} obstacles"
                                       + (" (dashed: ignoring them)" if blind else ""))
            path = out / "routes.png"
        else:
            first = next(s for s in plans["solves"] if not s["label"].startswith("formation"))
            ax = plot_plan(first["result"], aware, geo=geo)
            fig = ax.figure
            path = out / "plan.png"
        save_figure(fig, path, dpi=spec.outputs.dpi)
        plt.close(fig)
        written.append(path)
    if spec.outputs.figure:
        for g in plans["formations"]:
            f, r = g["spec"], g["result"]
            name = "formation.png" if len(plans["formations"]) == 1 else f"formation-{f.name}.png"
            fig = plot_formation(r, flow, grid, title=_formation_title(spec, f, r, geo), geo=geo,
                                 obstacles=obs)
            save_figure(fig, out / name, dpi=spec.outputs.dpi)
            plt.close(fig)
            written.append(out / name)
    if spec.outputs.animation:
        routes = aware + [r for g in plans["formations"] for r in g["routes"]]
        if routes:
            t0 = min(r.t0 for r in routes)
            t1 = max(r.arrival_time for r in routes)
            fronts = [s["result"] for s in plans["solves"] if not s["label"].endswith("-blind")]
            paths = [out / f"routes{suffix}" for suffix in ((".gif", ".mp4") if _ffmpeg() else (".gif",))]
            written += save_animation(paths, flow, grid, routes, obs, t0, t1, blind=blind or None,
                                      frames=spec.outputs.frames, fps=spec.outputs.fps,
                                      title=f"{spec.name}: fronts and vehicles", fronts=fronts, geo=geo)
    return written


# ---- redrawing from saved outputs -----------------------------------------------------------

def _read(folder: Path):
    from oceanreach.scenarios.catalogue import load_file

    for name in ("scenario.yaml", "summary.json", "routes.csv"):
        if not (folder / name).exists():
            raise InvalidInput(f"plot {folder}: no {name}; give the folder of an `oceanreach run`")
    spec, _ = load_file(folder / "scenario.yaml")
    summary = json.loads((folder / "summary.json").read_text())
    rows: dict = {}
    with (folder / "routes.csv").open() as fh:
        for row in csv.DictReader(fh):
            rows.setdefault(row["vehicle"], []).append(row)
    return spec, summary, rows


def _routes(summary: dict, rows: dict) -> dict:
    from oceanreach.planning.route import Route

    info = {v["name"]: v for v in summary["vehicles"] + summary.get("blind_vehicles", [])}
    out = {}
    for name, rs in rows.items():
        v = info.get(name.removesuffix("-blind"))
        if v is None:
            continue
        a = np.array([[float(r["t"]), float(r["x"]), float(r["y"]), float(r["heading"]),
                       float(r.get("speed") or v["speed"])] for r in rs])
        speeds = a[:, 4] if np.any(a[:, 4] != v["speed"]) else None
        out[name] = Route(t=a[:, 0], xy=a[:, 1:3], heading=a[:, 3], speed=v["speed"], speeds=speeds,
                          start=tuple(v["start"]), goal=tuple(v["goal"]), t0=v["t0"],
                          arrival_time=a[-1, 0], name=name)
    return out


def redraw(folder) -> list[Path]:
    """Redraw the figures of a finished run from its files (the flow is rebuilt from
    ``scenario.yaml``: analytic flows at once, ocean-model runs from the cache)."""
    import xarray as xr

    from oceanreach.levelset.result import ReachResult
    from oceanreach.scenarios.build import build

    folder = Path(folder)
    spec, summary, rows = _read(folder)
    problem = build(spec, base=folder)
    routes = _routes(summary, rows)
    solves = []
    if (folder / "reach.nc").exists():
        with xr.open_dataset(folder / "reach.nc", decode_times=False) as ds:
            ds = ds.load()
        for k, label in enumerate(ds["solve_name"].values):
            names = str(ds["vehicles"].values[k]).split(",")
            mine = [routes[n] for n in names if n in routes]
            res = ReachResult(
                grid=problem.grid, flow=problem.flow,
                start=(float(ds["start_x"][k]), float(ds["start_y"][k])), speed=float(ds["speed"][k]),
                t0=float(ds["t0"][k]), t_end=float(ds["t_end"][k]),
                arrival=np.asarray(ds["arrival_time"][k]), goals=[r.goal for r in mine],
                goal_times=[r.arrival_time for r in mine], disc=None, settings=None)
            solves.append({"label": str(label), "result": res, "vehicles": names})
    aware = [r for n, r in routes.items() if not n.endswith("-blind") and "/" not in n]
    blind = [r for n, r in routes.items() if n.endswith("-blind")]
    formations = []
    if summary.get("formations"):
        with xr.open_dataset(folder / "formations.nc", decode_times=False) as fds:
            fds = fds.load()
        for k, (f, fs) in enumerate(zip(spec.formations, summary["formations"], strict=True)):
            p = f"f{k + 1}_"
            members = [routes[n] for n in fs["vehicles"]]
            opts = [SimpleNamespace(t=o["t"], leader=np.array(o["leader"]), points=np.array(o["followers"]),
                                    fronts=[]) for o in fs["optimisations"]]
            res = SimpleNamespace(leader=members[0], routes=members, optimisations=opts,
                                  t=np.asarray(fds[p + "time"]), gamma=np.asarray(fds[p + "gamma"]),
                                  sides=np.asarray(fds[p + "sides"].transpose(p + "time", p + "side")),
                                  gamma_mean=fs["gamma_mean"], gamma_max=fs["gamma_max"])
            formations.append({"spec": f, "result": res, "routes": members})
    plans = {"aware": aware, "blind": blind, "solves": solves, "formations": formations}
    return draw(folder, problem, plans=plans)

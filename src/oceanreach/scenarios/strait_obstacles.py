"""``strait-obstacles``: nine vehicles among three moving forbidden regions (Section 5.2).

The flow is the ocean model's ``strait`` configuration (660 × 60 cells, Re = 250, cached on
disk after the first run). Nine vehicles are released together from (1, 1/3) at t_s = 6 with
F = 0.2; three discs of radius 0.15, centred at (6.5, 0.75), (5, 0.5) and (3.5, 0.25) at t_s,
move west at 0.85, 0.88 and 0.75. One forward solve ignores the obstacles and one avoids them
(each shared by the nine goals).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from oceanreach.io.outputs import write_routes_csv, write_summary
from oceanreach.levelset.settings import Settings
from oceanreach.obstacles import circle
from oceanreach.ocean import cached_run, strait, to_flow
from oceanreach.ocean.strait import StraitSetup, strait_grid
from oceanreach.planning.plan import plan_many
from oceanreach.scenarios.registry import Scenario, register

GOALS = ((1.0, 0.1), (1.0, 0.9), (2.0, 0.2), (2.0, 0.8), (3.0, 0.3), (3.0, 0.7), (4.0, 0.3),
         (4.0, 0.7), (5.0, 0.5))

PARAMETERS = {
    "n": 60,                      # cells across the channel (660 x 60 for n = 60)
    "re": 250.0,                  # U h / nu
    "start": (1.0, 1.0 / 3.0),
    "release": 6.0,               # t_s
    "speed": 0.2,                 # F
    "t_max": 20.0,                # latest arrival (also the end of the ocean run)
    "radius": 0.15,
    "top": (6.5, 0.75),
    "middle": (5.0, 0.5),
    "bottom": (3.5, 0.25),
    "speeds": (0.85, 0.88, 0.75),  # westward, top / middle / bottom
    "save_every": 0.05,           # ocean snapshots for the planner
    "preset": "default",
    "simulate": True,             # re-simulate each heading schedule open-loop (miss distance)
    "figure": True,
    "animation": True,
    "frames": 48,                 # of the animation
}


def obstacles(p: dict) -> list:
    """The three westward discs at their places at the release time."""
    return [circle(p[name], p["radius"], (-s, 0.0), t0=p["release"], name=name)
            for name, s in zip(("top", "middle", "bottom"), p["speeds"], strict=True)]


def run(out, p: dict, *, quiet: bool = True) -> dict:
    out = Path(out)
    setup = StraitSetup(n=p["n"], re=p["re"])
    if not quiet:
        print(f"strait-obstacles: ocean model {setup.shape[0]} x {setup.shape[1]} to t = "
              f"{p['t_max']:g} (cached after the first run) ...", flush=True)
    ds = cached_run(strait, {"n": p["n"], "re": p["re"]}, t_end=p["t_max"],
                    save_every=p["save_every"])
    flow = to_flow(ds)
    grid = strait_grid(setup)
    obs = obstacles(p)
    settings = Settings.preset(p["preset"])
    names = [f"vehicle-{k + 1}" for k in range(len(GOALS))]
    common = dict(start=p["start"], goals=GOALS, speed=p["speed"], t0=p["release"],
                  t_max=p["t_max"], settings=settings, simulate=p["simulate"])
    blind, aware, unreached = _plan(flow, grid, names, obs, common)
    blind = [_with_clearance(r, obs, grid) for r in blind]
    out.mkdir(parents=True, exist_ok=True)
    write_routes_csv(out / "routes.csv", aware + [_renamed(r, r.name + "-blind") for r in blind])
    rb = blind[0].info["reach"] if blind else None
    ra = aware[0].info["reach"] if aware else None
    comparison = []
    for b in blind:
        a = next((r for r in aware if r.name == b.name), None)
        entered = [c.obstacle for c in b.clearances if c.distance < 0.0]
        comparison.append({
            "vehicle": b.name, "goal": list(b.goal), "duration_blind": b.duration,
            "duration": a.duration if a else None,
            "delay": (a.duration - b.duration) if a else None,
            "blind_enters": entered,
            "min_clearance": min(c.distance for c in a.clearances) if a else None,
        })
    summary = write_summary(
        out / "summary.json", scenario="strait-obstacles",
        units={"length": "nondimensional (channel width H = 1)", "time": "nondimensional (H / U)",
               "speed": "nondimensional (U = mean inflow)", "heading": "radians counter-clockwise from +x"},
        routes=aware, parameters=p, comparison=comparison, unreached=unreached,
        blind_vehicles=[r.summary() for r in blind],
        obstacles=[{"name": o.name, "radius": p["radius"],
                    "centre_at_release": list(o.position(p["release"])),
                    "velocity": list(o.velocity(p["release"]))} for o in obs],
        solver={"blind": rb.stats if rb else None, "avoiding": ra.stats if ra else None},
        flow={"cache_key": ds.attrs.get("cache_key"), "max_speed_window": float(
            np.nanmax(np.hypot(ds.u.sel(time=slice(p["release"], p["t_max"])),
                               ds.v.sel(time=slice(p["release"], p["t_max"])))))},
    )
    if p["figure"] or p["animation"]:
        from oceanreach.viz import plot_avoidance, save_animation, save_figure

        t_end = max((r.arrival_time for r in aware), default=p["release"] + 1.0)
        if p["figure"]:
            times = np.linspace(p["release"], t_end, 5)[1:]
            fig = plot_avoidance(flow, grid, aware, obs, times, blind=blind,
                                 title="strait-obstacles: time-optimal routes avoiding three "
                                       "westward obstacles (F = 0.2, released at t = 6)")
            save_figure(fig, out / "routes.png", dpi=110)
        if p["animation"]:
            save_animation(out / "routes.gif", flow, grid, aware, obs, p["release"], t_end,
                           blind=blind, frames=p["frames"], fps=8)
    if not quiet:
        for c in comparison:
            d = "unreached" if c["duration"] is None else f"{c['duration']:.3f}"
            print(f"  {c['vehicle']}: goal {tuple(c['goal'])}  blind {c['duration_blind']:.3f}"
                  f" (enters {', '.join(c['blind_enters']) or 'none'})  avoiding {d}")
        if unreached:
            print(f"  not reached by t_max = {p['t_max']:g}: {', '.join(unreached)}")
        print(f"wrote {out}/")
    return summary


def _plan(flow, grid, names, obs, common):
    """Both solves; goals the front does not reach by t_max are reported, not fatal."""
    blind = plan_many(flow, grid, names=names, unreachable="skip", **common)
    aware = plan_many(flow, grid, names=names, obstacles=obs, unreachable="skip", **common)
    unreached = sorted({n for n, b, a in zip(names, blind, aware, strict=True) if b is None or a is None})
    keep = [n not in unreached for n in names]
    return ([r for r, k in zip(blind, keep, strict=True) if k],
            [r for r, k in zip(aware, keep, strict=True) if k], unreached)


def _with_clearance(route, obs, grid):
    from dataclasses import replace

    h = min(grid.dx, grid.dy)
    return replace(route, clearances=tuple(o.clearance_along(route.t, route.xy, spacing=0.1 * h)
                                           for o in obs))


def _renamed(route, name):
    from dataclasses import replace

    return replace(route, name=name)


register(Scenario(
    name="strait-obstacles",
    description="Section 5.2: nine vehicles (F = 0.2) released at t = 6 from (1, 1/3) in the jet "
                "leaving a strait (ocean model, Re = 250), with and without three westward "
                "moving forbidden discs.",
    parameters=PARAMETERS,
    runner=run,
))

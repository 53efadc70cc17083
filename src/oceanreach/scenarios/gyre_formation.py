"""``gyre-triangle`` and ``gyre-square``: formation control in the wind-driven double gyre
(Section 5.1).

The flow is the ocean model's ``double_gyre`` configuration (64 × 64, Re = 150, β = 1e3,
a = 1e3), spun up from rest; the vehicles are released at ``release`` (default 0.05: the paper
does not say when; see ``validation/double_gyre_release.py`` — no release we tried gives the
paper's T_L* = 0.044, all give less than the still-water 0.0424). The leader goes from
(0.2, 0.2) to (0.8, 0.8) at F = 20, like the followers, which start on an equilateral triangle
(or a square) of side 0.05 with it; every pair within d_max = 0.15.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from oceanreach.formation import RegularPolygon, local_formation, plan_formation
from oceanreach.grid import Grid
from oceanreach.io.outputs import write_routes_csv, write_summary
from oceanreach.levelset.settings import Settings
from oceanreach.ocean import cached_run, double_gyre, to_flow
from oceanreach.scenarios.registry import Scenario, register

SIDE = 0.05
LEADER = (0.2, 0.2)
TRIANGLE = ((0.2 + SIDE, 0.2), (0.2 + SIDE / 2, 0.2 + SIDE * np.sqrt(3) / 2))
SQUARE = ((0.2 + SIDE, 0.2), (0.2 + SIDE, 0.2 + SIDE), (0.2, 0.2 + SIDE))


def _parameters(lambda_angle: float) -> dict:
    return {
        "N": 3,
        "speed": 20.0,
        "release": 0.05,          # spin-up time of the model from rest
        "goal": (0.8, 0.8),
        "d_min": 0.0,
        "d_max": 0.15,
        "lambda_side": 1.0,
        "lambda_angle": lambda_angle,
        "model_n": 64,
        "plan_n": 128,            # planning grid cells per side
        "preset": "default",
        "baseline": True,         # also run the local predictor-corrector scheme (Appendix B)
        "figure": True,
    }


def _runner(name: str, followers):
    def run(out, p: dict, *, quiet: bool = True) -> dict:
        out = Path(out)
        if not quiet:
            print(f"{name}: ocean model {p['model_n']}² from rest to t = {p['release'] + 0.1:g} "
                  "(cached) ...", flush=True)
        ds = cached_run(double_gyre, {"n": p["model_n"]}, t_end=p["release"] + 0.1, save_every=1e-3)
        flow = to_flow(ds)
        grid = Grid(x=(0.0, 1.0), y=(0.0, 1.0), shape=(p["plan_n"], p["plan_n"]))
        score = RegularPolygon(p["lambda_side"], p["lambda_angle"])
        group = plan_formation(flow, grid, leader_start=LEADER, leader_goal=p["goal"],
                               followers=followers, speed=p["speed"], t0=p["release"], N=p["N"],
                               score=score, d_min=p["d_min"], d_max=p["d_max"],
                               settings=Settings.preset(p["preset"]))
        write_routes_csv(out / "routes.csv", group.routes)
        baseline = None
        if p["baseline"]:
            local = local_formation(flow, grid, starts=[LEADER, *followers], goal=p["goal"],
                                    speed=p["speed"], t0=p["release"], score=score,
                                    settings=Settings.preset(p["preset"]))
            baseline = {"scheme": "local predictor-corrector about the centre of mass (Appendix B)",
                        "gamma_mean": local.gamma_mean, "gamma_max": local.gamma_max,
                        "side_min": float(local.sides.min()), "side_max": float(local.sides.max()),
                        "centre_duration": float(local.leader.arrival_time - p["release"])}
        sel = ds.sel(time=slice(p["release"] - 1e-9, group.leader.arrival_time + 1e-3))
        first = ds.sel(time=p["release"], method="nearest")
        summary = write_summary(
            out / "summary.json", scenario=name,
            units={"length": "nondimensional (basin side)", "time": "nondimensional",
                   "speed": "nondimensional", "heading": "radians counter-clockwise from +x"},
            routes=group.routes, parameters=p, formation=group.summary(), baseline=baseline,
            flow={"max_speed_at_release": float(np.nanmax(np.hypot(first.u, first.v))),
                  "max_speed_mission": float(np.nanmax(np.hypot(sel.u, sel.v))),
                  "cache_key": ds.attrs.get("cache_key")},
        )
        if p["figure"]:
            from oceanreach.viz import plot_formation, save_figure

            fig = plot_formation(group, flow, grid, title=(
                f"{name}: N = {p['N']}, F = {p['speed']:g}, released at t = {p['release']:g}; "
                f"leader arrives after {group.leader.duration:.4f}"))
            save_figure(fig, out / "formation.png", dpi=110)
        if not quiet:
            print(f"{name}: leader T* = {group.leader.duration:.4f}; γ mean {group.gamma_mean:.3f}, "
                  f"max {group.gamma_max:.3f}; sides {group.sides.min():.3f}–{group.sides.max():.3f}; "
                  f"{len(group.events)} infeasible optimisations; {group.wall_s:.1f} s"
                  + (f"; local baseline γ mean {baseline['gamma_mean']:.3f}" if baseline else "")
                  + f"; wrote {out}/")
        return summary

    return run


register(Scenario(
    name="gyre-triangle",
    description="Section 5.1: a leader and two followers keeping an equilateral triangle in the "
                "wind-driven double gyre (ocean model), F = 20, (0.2, 0.2) → (0.8, 0.8), N = 3 "
                "(--set N=11 or 15).",
    parameters=_parameters(0.0),
    runner=_runner("gyre-triangle", TRIANGLE),
))

register(Scenario(
    name="gyre-square",
    description="Section 5.1: four vehicles keeping a square (λ_angle = 0.5) in the wind-driven "
                "double gyre (ocean model), F = 20, N = 3 (--set N=...).",
    parameters=_parameters(0.5),
    runner=_runner("gyre-square", SQUARE),
))

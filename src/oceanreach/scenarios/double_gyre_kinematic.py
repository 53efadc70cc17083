"""``double-gyre-kinematic``: the benchmark problem, across the kinematic double gyre."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from oceanreach.flows.analytic import KinematicDoubleGyre
from oceanreach.grid import Grid
from oceanreach.io.outputs import write_routes_csv, write_summary
from oceanreach.levelset.settings import Settings
from oceanreach.planning.plan import plan_many
from oceanreach.scenarios.registry import Scenario, register

PARAMETERS = {
    "A": 0.1,
    "eps": 0.25,
    "omega": float(2 * np.pi / 10),
    "speed": 0.2,
    "start": (0.3, 0.3),
    "goal": (1.7, 0.7),
    "t0": 0.0,
    "nx": 201,
    "ny": 101,
    "preset": "default",
    "figure": True,
}


def run(out, p: dict, *, quiet: bool = True) -> dict:
    out = Path(out)
    flow = KinematicDoubleGyre(A=p["A"], eps=p["eps"], omega=p["omega"])
    grid = Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(p["nx"], p["ny"]))
    routes = plan_many(flow, grid, start=p["start"], goals=[p["goal"]], speed=p["speed"],
                       t0=p["t0"], settings=Settings.preset(p["preset"]), names=["vehicle"])
    result = routes[0].info["reach"]
    write_routes_csv(out / "routes.csv", routes)
    summary = write_summary(
        out / "summary.json", scenario="double-gyre-kinematic",
        units={"length": "nondimensional", "time": "nondimensional",
               "speed": "nondimensional", "heading": "radians counter-clockwise from +x"},
        routes=routes, parameters=p, solver={k: v for k, v in result.stats.items()},
    )
    if p["figure"]:
        from oceanreach.viz import plot_plan, save_figure

        ax = plot_plan(result, routes)
        save_figure(ax.figure, out / "plan.png")
    if not quiet:
        r = routes[0]
        print(f"double-gyre-kinematic: arrival time {r.arrival_time:.6g} (duration {r.duration:.6g}), "
              f"length {r.length:.6g}, miss distance {r.miss_distance:.2e}; wrote {out}/")
    return summary


register(Scenario(
    name="double-gyre-kinematic",
    description="Time-optimal route across the kinematic double gyre of Shadden et al. (2005): "
                "F = 0.2 from (0.3, 0.3) to (1.7, 0.7), released at t0 = 0 (the benchmark).",
    parameters=PARAMETERS,
    runner=run,
))

"""Benchmark: the forward solve of ``strait-obstacles`` with and without its three obstacles.

The flow is the ocean model's ``strait`` run (660 × 60, to t = 20, cached on disk: the first
call runs the model, about 2.5 minutes). Both solves start from (1, 1/3) at t = 6 with F = 0.2
and stop when the nine goals are reached. Prints steps, rebuilds, active cell-steps, wall time
(best of N, the two cases alternated as the machine's speed drifts; compile time apart) and ns
per active cell-step, and the extra cost of the obstacles (budget: at most 10 %). With moving
obstacles the solve also keeps φ at every step for the backtracking (included).

    python benchmarks/bench_obstacles.py [--repeat N]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import oceanreach as orc
from oceanreach.levelset.sampling import clear_shared
from oceanreach.ocean import cached_run, strait, to_flow
from oceanreach.ocean.strait import StraitSetup, strait_grid
from oceanreach.scenarios import load
from oceanreach.scenarios.build import obstacles as spec_obstacles

SPEC = load("strait-obstacles")[0]
GOALS = [v.goal for v in SPEC.vehicles]
PARAMETERS = {"start": SPEC.vehicles[0].start, "speed": SPEC.vehicles[0].speed,
              "release": SPEC.vehicles[0].release, "t_max": SPEC.planning.t_max,
              "save_every": SPEC.flow.save_every, **SPEC.flow.parameters}


def obstacles(_params):
    return spec_obstacles(SPEC)


def solve(flow, grid, obs, repeat):
    best = None
    for _ in range(repeat):
        clear_shared()  # each solve samples the flow afresh (no sharing between repeats)
        t = time.perf_counter()
        res = orc.reach(flow, grid, start=PARAMETERS["start"], goals=list(GOALS), speed=PARAMETERS["speed"],
                        t0=PARAMETERS["release"], t_max=PARAMETERS["t_max"], obstacles=obs)
        wall = time.perf_counter() - t
        if best is None or wall < best[0]:
            best = (wall, res)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    ds = cached_run(strait, {"n": PARAMETERS["n"], "re": PARAMETERS["re"]}, t_end=PARAMETERS["t_max"],
                    save_every=PARAMETERS["save_every"])
    flow = to_flow(ds)
    grid = strait_grid(StraitSetup(n=PARAMETERS["n"], re=PARAMETERS["re"]))
    obs = obstacles(PARAMETERS)
    solve(flow, grid, obs, 1)  # compile
    rows = []
    # alternate the two cases (the machine's speed drifts), best of each
    best = {}
    for _ in range(args.repeat):
        for label, o in (("no obstacles", []), ("3 obstacles", obs)):
            wall, res = solve(flow, grid, o, 1)
            if label not in best or wall < best[label][0]:
                best[label] = (wall, res)
    for label in ("no obstacles", "3 obstacles"):
        wall, res = best[label]
        st = res.stats
        rows.append((label, st["steps"], st["rebuilds"], st["active_cell_steps"], wall,
                     1e9 * wall / st["active_cell_steps"], max(res.goal_times)))
    print(f"strait {grid.nx} x {grid.ny}, F = 0.2 from (1, 1/3) at t = 6, nine goals; best of {args.repeat}")
    print(f"{'case':<14}{'steps':>7}{'rebuilds':>10}{'cell-steps':>12}{'wall s':>9}{'ns/cell-step':>14}"
          f"{'last arrival':>14}")
    for r in rows:
        print(f"{r[0]:<14}{r[1]:>7}{r[2]:>10}{r[3]:>12}{r[4]:>9.3f}{r[5]:>14.1f}{r[6]:>14.4f}")
    extra = rows[1][4] / rows[0][4] - 1.0
    print(f"extra wall time with obstacles: {100 * extra:+.1f} % (budget +10 %); per step: "
          f"{100 * (rows[1][4] / rows[1][1]) / (rows[0][4] / rows[0][1]) - 100:+.1f} %")
    # the same solves are not the same length: the obstacles delay the last arrival
    print("(the obstacle solve runs to a later last arrival; the per-step figure compares like with like)")
    np.seterr(all="ignore")


if __name__ == "__main__":
    main()

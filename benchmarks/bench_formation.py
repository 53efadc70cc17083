"""Benchmark: formation control in the double gyre (Section 5.1), triangle and square, N = 3, 11, 15.

The flow is the ocean model's ``double_gyre`` (64², cached), released at t = 0.05; planning on
128 × 128 cells. Prints, per case: the largest and total time of the pattern optimisations,
the time of the followers' short-term fronts, the whole of Algorithm 1 (leader included), the
combinations searched, and γ̄. Budgets: each optimisation for three followers ≤ 1 s; the
square at N = 15 end to end ≤ 20 s. (The kernels are compiled by a first, untimed run.)

    python benchmarks/bench_formation.py
"""

from __future__ import annotations

import time

import oceanreach as orc
from oceanreach.formation import RegularPolygon, plan_formation
from oceanreach.levelset.sampling import clear_shared
from oceanreach.ocean import cached_run, double_gyre, to_flow
from oceanreach.scenarios import load

_TRI, _SQ = load("gyre-triangle")[0].formations[0], load("gyre-square")[0].formations[0]
LEADER = _TRI.leader.start
TRIANGLE = [m.start for m in _TRI.followers]
SQUARE = [m.start for m in _SQ.followers]


def main() -> None:
    ds = cached_run(double_gyre, {"n": 64}, t_end=0.15, save_every=1e-3)
    flow = to_flow(ds)
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(128, 128))
    cases = [("triangle", TRIANGLE, RegularPolygon(1.0, 0.0)), ("square", SQUARE, RegularPolygon(1.0, 0.5))]
    plan_formation(flow, grid, leader_start=LEADER, leader_goal=(0.8, 0.8), followers=SQUARE, speed=20.0,
                   t0=0.05, N=3, score=cases[1][2], d_max=0.15)  # compile
    print(f"{'case':<10}{'N':>4}{'max opt s':>11}{'sum opt s':>11}{'fronts s':>10}{'total s':>9}"
          f"{'max combos':>12}{'gamma mean':>12}{'gamma max':>11}")
    for name, followers, score in cases:
        for N in (3, 11, 15):
            clear_shared()  # each solve samples the flow afresh (no sharing between repeats)
            t = time.perf_counter()
            g = plan_formation(flow, grid, leader_start=LEADER, leader_goal=(0.8, 0.8), followers=followers,
                               speed=20.0, t0=0.05, N=N, score=score, d_max=0.15)
            wall = time.perf_counter() - t
            opt = [o.wall_s for o in g.optimisations]
            fr = sum(o.fronts_wall_s for o in g.optimisations)
            combos = max(o.combinations for o in g.optimisations)
            print(f"{name:<10}{N:>4}{max(opt):>11.3f}{sum(opt):>11.3f}{fr:>10.2f}{wall:>9.2f}{combos:>12}"
                  f"{g.gamma_mean:>12.4f}{g.gamma_max:>11.4f}")


if __name__ == "__main__":
    main()

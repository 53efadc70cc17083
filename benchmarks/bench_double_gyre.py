"""Benchmark: the kinematic double gyre (A=0.1, ε=0.25, ω=2π/10), F = 0.2, (0.3, 0.3) → (1.7, 0.7).

Prints, per grid and preset: steps, wall time of the forward solve to the goal (compile time
apart: every kernel is compiled on a small grid first), ns per active (narrow-band) cell-step
and per grid cell-step, the arrival time and its difference from the reference (the "accurate"
preset on 801×401); then hj_reachability (WENO5, TVD-RK3; start disc of 3 cells) on the same
grids in the same process, and the speed ratio, on the same grid and at equal accuracy (our
wall time interpolated to the peer's error between the two of our grids that bracket it).

    python benchmarks/bench_double_gyre.py [--no-peer] [--repeat N] [--peer-repeat N]

Wall times are the best of N solves (default 3 each).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np

import oceanreach as orc
from oceanreach.levelset.sampling import clear_shared

PROBLEM = dict(start=(0.3, 0.3), speed=0.2, t0=0.0)
GOAL = (1.7, 0.7)
SHAPES = [(101, 51), (201, 101), (401, 201)]


def ours(shape, preset, repeat=3):
    flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)
    grid = orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=shape)
    best = None
    for _ in range(repeat):
        clear_shared()  # each solve samples the flow afresh (no sharing between repeats)
        t = time.perf_counter()
        res = orc.reach(flow, grid, goals=[GOAL], settings=orc.Settings.preset(preset), **PROBLEM)
        wall = time.perf_counter() - t
        if best is None or wall < best[0]:
            best = (wall, res)
    wall, res = best
    st = res.stats
    return {
        "steps": st["steps"], "wall": wall, "arrival": res.goal_times[0],
        "ns_active": wall / st["active_cell_steps"] * 1e9,
        "ns_grid": wall / (st["steps"] * shape[0] * shape[1]) * 1e9,
        "rebuilds": st["rebuilds"], "band": st["active_cell_steps"] / st["steps"],
    }


def main() -> None:
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 3
    ours((41, 21), "fast", 1)
    ours((41, 21), "default", 1)
    ours((41, 21), "accurate", 1)  # compile
    ref = ours((801, 401), "accurate", 1)["arrival"]
    print(f"reference arrival time (accurate preset, 801x401): {ref:.6f}\n")
    print(f"{'solver':<22}{'grid':>9}{'steps':>7}{'wall s':>9}{'ns/band':>9}{'ns/grid':>9}"
          f"{'band':>8}{'arrival':>11}{'rel.err':>10}")
    rows = {}
    for preset in ("fast", "default", "accurate"):
        for shape in SHAPES:
            r = ours(shape, preset, repeat)
            rows[(preset, shape)] = r
            print(f"{'oceanreach ' + preset:<22}{shape[0]}x{shape[1]:<5}{r['steps']:>7}"
                  f"{r['wall']:>9.3f}{r['ns_active']:>9.1f}{r['ns_grid']:>9.2f}{r['band']:>8.0f}"
                  f"{r['arrival']:>11.5f}{(r['arrival'] - ref) / ref:>10.1e}")
    if "--no-peer" in sys.argv:
        return
    sys.path.insert(0, str(Path(__file__).parent))
    from peer_hj import solve_hj

    peer_repeat = int(sys.argv[sys.argv.index("--peer-repeat") + 1]) if "--peer-repeat" in sys.argv else 3
    peers = []
    for shape in SHAPES:
        # the best of several solves, as for ours (wall times on shared machines vary by ±40 %)
        p = min((solve_hj(shape) for _ in range(peer_repeat)), key=lambda r: r["solve_s"])
        ratio = p["solve_s"] / rows[("default", shape)]["wall"]
        print(f"{'hj_reachability WENO5':<22}{shape[0]}x{shape[1]:<5}{p['steps']:>7}"
              f"{p['solve_s']:>9.3f}{'':>9}{p['ns_per_cell_step']:>9.1f}{'':>8}"
              f"{p['arrival_time']:>11.5f}{(p['arrival_time'] - ref) / ref:>10.1e}"
              f"   (compile {p['compile_s']:.1f} s; {ratio:.0f}x the default preset's wall time)")
        peers.append((abs(p["arrival_time"] - ref) / ref, p["solve_s"], shape))
    # at equal accuracy: the default preset's wall time at the peer's error, interpolated in
    # log(time) against log(error) between the two of our grids that bracket it
    ours_err = [(abs(rows[("default", sh)]["arrival"] - ref) / ref, rows[("default", sh)]["wall"])
                for sh in SHAPES]
    print()
    for err, wall, shape in peers:
        lo = [(e, w) for e, w in ours_err if e >= err]
        hi = [(e, w) for e, w in ours_err if e < err]
        if not lo or not hi:
            print(f"hj_reachability {shape[0]}x{shape[1]} (error {err:.1e}): outside our grids' errors")
            continue
        (e0, w0), (e1, w1) = min(lo), max(hi)
        f = (np.log(err) - np.log(e0)) / (np.log(e1) - np.log(e0))
        w = np.exp(np.log(w0) + f * (np.log(w1) - np.log(w0)))
        print(f"hj_reachability {shape[0]}x{shape[1]} (error {err:.1e}, {wall:.3f} s): the default "
              f"preset reaches that error in about {w:.3f} s, {wall / w:.0f}x faster at equal accuracy")


if __name__ == "__main__":
    main()

"""A triangle through a channel narrower than itself, in a uniform current.

    PYTHONPATH=src python validation/formation_channel.py [--width 0.06] [--N 12]
                                                          [--slow 0.95 0.9]

Three vehicles (F = 20) keep an equilateral triangle of side 0.1 (the leader ahead, the two
followers abreast behind it) from x = 0.2 to 0.85 along y = 0.5 on a 128 x 128 unit square, in
a uniform current (2, 0), through a channel between x = 0.4 and 0.6 of width ``--width``
(land elsewhere in that band). A triangle of side s fits in the channel only if its height
s √3 / 2 is under the width: side ≤ 0.069 for the default width 0.06. Prints each
optimisation (the leader's point, the score, the sides, relaxed or regrouped) and γ and the
sides along the mission: whether the polygon shrinks as a triangle in the channel and grows
back after it (the paper's Section 5.3 observation in the Philippine straits).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import oceanreach as orc
from oceanreach.formation import plan_formation


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--width", type=float, default=0.06)
    ap.add_argument("--N", type=int, default=12)
    ap.add_argument("--slow", type=float, nargs="*", default=[0.95, 0.9])
    args = ap.parse_args()
    n = 128
    xc = (np.arange(n) + 0.5) / n
    X, Y = np.meshgrid(xc, xc)
    land = (X > 0.4) & (X < 0.6) & (np.abs(Y - 0.5) > args.width / 2)
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(n, n), land=land)
    flow = orc.flows.Uniform(u=2.0, v=0.0)
    side = 0.1
    followers = [(0.2 - side * np.sqrt(3) / 2, 0.5 - side / 2), (0.2 - side * np.sqrt(3) / 2, 0.5 + side / 2)]
    wall = time.perf_counter()
    g = plan_formation(flow, grid, leader_start=(0.2, 0.5), leader_goal=(0.85, 0.5), followers=followers,
                       speed=20.0, N=args.N, d_max=0.15, along=8, regroup=True, slow=tuple(args.slow))
    planned = g.leader.info.get("planned", g.leader)
    print(f"channel width {args.width:g}, N = {args.N}, slow {args.slow}: "
          f"{time.perf_counter() - wall:.1f} s; leader arrives {g.leader.arrival_time:.5f} "
          f"(time-optimal {planned.arrival_time:.5f}); γ mean {g.gamma_mean:.3f}, max {g.gamma_max:.3f}")
    print("| t | leader | score | sides | relaxed | regrouped |")
    print("|---|---|---|---|---|---|")
    for o in g.optimisations:
        P = np.vstack([o.leader, o.points])
        d = [float(np.hypot(*(P[a] - P[(a + 1) % 3]))) for a in range(3)]
        print(f"| {o.t:.4f} | ({o.leader[0]:.3f}, {o.leader[1]:.3f}) | {o.score:.3f} | "
              f"{', '.join(f'{v:.3f}' for v in d)} | {o.relaxed} | {o.regrouped} |")
    print("along the mission: t, γ, sides")
    for k in np.linspace(0, len(g.t) - 1, 25).astype(int):
        print(f"  {g.t[k]:.4f} {g.gamma[k]:.3f} {np.round(g.sides[k], 3).tolist()}")


if __name__ == "__main__":
    main()

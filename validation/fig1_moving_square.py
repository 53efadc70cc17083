"""Fig. 1 of the paper: in still water, a square obstacle moving west; the front wraps around it.

    PYTHONPATH=src python validation/fig1_moving_square.py [--out docs/fig1-moving-square.png]

Still water, F = 0.5 from (0.4, 0.5) on [0, 2] × [0, 1] (401 × 201 cells); a square of side
0.2 centred at (1.3, 0.5) at t = 0 moving west at 0.5. Draws the front with the obstacle
(solid) and without it (dotted) at six times, and prints, at each, the largest level-set
value inside the square (it must stay positive: the front never enters) and the largest
difference of the arrival times from the obstacle-free solve where the square never comes.
"""

from __future__ import annotations

import argparse

import numpy as np

import oceanreach as orc
from oceanreach.obstacles import ConstantVelocity, Obstacle, Polygon


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--out", default="docs/fig1-moving-square.png")
    parser.add_argument("--n", type=int, default=401)
    args = parser.parse_args()
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(args.n, (args.n + 1) // 2))
    still = orc.flows.Uniform(u=0.0, v=0.0)
    square = Obstacle(Polygon([(-0.1, -0.1), (0.1, -0.1), (0.1, 0.1), (-0.1, 0.1)]),
                      ConstantVelocity((1.3, 0.5), (-0.5, 0.0)), "square")
    res = orc.reach(still, grid, start=(0.4, 0.5), speed=0.5, t_max=2.4, obstacles=[square])
    free = orc.reach(still, grid, start=(0.4, 0.5), speed=0.5, t_max=2.4)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    times = [0.4, 0.8, 1.2, 1.6, 2.0, 2.4]
    for t in times:
        phi = res.history.block(t, slice(None), slice(None))
        inside = square.signed_distance(X, Y, t) < 0.0
        print(f"t = {t:.1f}: min φ inside the square {np.nanmin(phi[inside]):+.4f} "
              f"(positive: never entered)")
    far = X < 0.75
    ok = far & np.isfinite(free.arrival)
    print(f"max |T - T_free| where the square only comes after the front: "
          f"{np.max(np.abs(res.arrival[ok] - free.arrival[ok])):.2e} "
          f"({np.max(np.abs(res.arrival[ok] - free.arrival[ok])) * 0.5 / grid.dx:.3f} cells)")
    from oceanreach.viz import plot_wrapping, save_figure

    ax = plot_wrapping(res, times, free=free,
                       title="still water, F = 0.5; a square moving west at 0.5: the front wraps "
                             "around it")
    save_figure(ax.figure, args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

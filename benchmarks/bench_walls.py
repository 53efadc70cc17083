"""Accuracy at walls: arrival times among polygonal land against the exact minimum.

Exact solution (tests/support/exact_walls.py): in a uniform current U the fastest path among
polygons is a shortest path through their vertices in the norm |d| / s(d̂),
s(d̂) = d̂·U + √(F² − |U|² + (d̂·U)²), found by Dijkstra's algorithm on the visibility graph.

Cases, on [0, 2] × [0, 1] from (0.2, 0.52) to (1.8, 0.3):

* ``rectangles``: two islands whose edges lie on cell faces at every grid (the mask is exact),
  in still water (F = 1) and in the currents (0.12, −0.05) and (−0.12, 0.05) at F = 0.3 (the
  route runs along an island's wall with the current leaving it, then pushing onto it);
* ``polygons``: a triangle and a rotated square (edges at any angle to the cells: the coast
  given as polygons, seen at sub-cell precision), still water and the first current;
* ``disc``: a circle of radius 0.2 as a 1024-gon, still water (a smooth coast).

For each grid (200 × 100, 400 × 200, 800 × 400) the table gives, in cells of travel
(error × F / h), the front's arrival at the goal and the route's own (flown at F; never below
the exact minimum), the open-water error of the same start and goal without land (the bound
an arrival may be below the exact minimum by), the largest speed through the water the route's
times imply over a stretch of a cell, the open-loop miss (cells) and whether the polyline
enters land; the order is the slope of log |front error| against log h. The peer, scikit-fmm
(second-order fast marching) on the same mask in still water, is run on the same grids.

    python benchmarks/bench_walls.py [--grids 200 400 800]
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
import shapely

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import oceanreach as orc
from oceanreach.planning.fly import implied_speed_ratio
from support.exact_walls import leg_time, shortest_time

START, GOAL = (0.2, 0.52), (1.8, 0.3)
RECTANGLES = shapely.union_all([shapely.box(0.6, 0.3, 0.9, 0.7), shapely.box(1.2, 0.35, 1.4, 0.8)])
POLYGONS = shapely.union_all([
    shapely.Polygon([(0.62, 0.26), (0.95, 0.43), (0.7, 0.74)]),
    shapely.affinity.rotate(shapely.box(1.18, 0.34, 1.42, 0.58), 27.0, origin="centroid"),
])
DISC = shapely.Point(1.0, 0.45).buffer(0.2, quad_segs=256)
CASES = [
    ("rectangles", RECTANGLES, 1.0, (0.0, 0.0)),
    ("rectangles", RECTANGLES, 0.3, (0.12, -0.05)),
    ("rectangles", RECTANGLES, 0.3, (-0.12, 0.05)),
    ("polygons", POLYGONS, 1.0, (0.0, 0.0)),
    ("polygons", POLYGONS, 0.3, (0.12, -0.05)),
    ("disc", DISC, 1.0, (0.0, 0.0)),
]


def _grid(n: int, land) -> orc.Grid:
    return orc.Grid(x=(0, 2), y=(0, 1), shape=(n, n // 2)).with_land(land)


def ours(n: int, land, F: float, U) -> dict:
    grid = _grid(n, land)
    flow = orc.flows.Uniform(u=U[0], v=U[1])
    t = time.perf_counter()
    r = orc.plan(flow, grid, start=START, goal=GOAL, speed=F)
    wall = time.perf_counter() - t
    line = shapely.LineString(r.xy)
    return {"front": r.info["front_arrival"], "route": r.arrival_time, "wall": wall,
            "ratio": implied_speed_ratio(r.t, r.xy, flow, F, grid.dx),
            "miss": r.miss_distance / grid.dx,
            "on_land": bool(shapely.relate_pattern(line, land, "T********"))}


def open_water(n: int, F: float, U) -> float:
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(n, n // 2))
    res = orc.reach(orc.flows.Uniform(u=U[0], v=U[1]), grid, start=START, goals=[GOAL], speed=F)
    return (res.goal_times[0] - leg_time(START, GOAL, F, U)) * F / grid.dx


def fmm(n: int, land) -> float:
    """scikit-fmm's second-order travel time (speed 1) on the same cell mask, at the goal."""
    import skfmm
    from scipy.interpolate import RegularGridInterpolator

    grid = _grid(n, land)
    X, Y = np.meshgrid(grid.xc, grid.yc)
    phi = np.ma.MaskedArray(np.hypot(X - START[0], Y - START[1]) - 1.5 * grid.dx, mask=grid.land)
    T = skfmm.travel_time(phi, speed=np.ones_like(X), dx=[grid.dy, grid.dx], order=2)
    T = np.ma.filled(T, np.nan) + 1.5 * grid.dx  # the zero level is the disc of 1.5 cells
    return float(RegularGridInterpolator((grid.yc, grid.xc), T)([GOAL[1], GOAL[0]])[0])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--grids", type=int, nargs="+", default=[200, 400, 800])
    args = parser.parse_args()
    ours(100, RECTANGLES, 1.0, (0.0, 0.0))  # compile
    print(f"{'case':11s} {'F':>4s} {'U':>14s} {'grid':>8s}  {'front':>7s} {'route':>7s} "
          f"{'open':>7s} {'fmm':>7s}  {'ratio':>6s} {'miss':>5s} {'land':>5s} {'s':>5s}")
    for name, land, F, U in CASES:
        exact, path = shortest_time(START, GOAL, land, F, U)
        hs, fronts = [], []
        for n in args.grids:
            h = 2.0 / n
            r = ours(n, land, F, U)
            front = (r["front"] - exact) * F / h
            route = (r["route"] - exact) * F / h
            peer = (fmm(n, land) - exact) * F / h if U == (0.0, 0.0) else float("nan")
            print(f"{name:11s} {F:4.1f} {U!s:>14s} {n:4d}x{n // 2:<4d} {front:+7.3f} {route:+7.3f} "
                  f"{open_water(n, F, U):+7.3f} {peer:+7.3f}  {r['ratio']:6.3f} {r['miss']:5.2f} "
                  f"{'yes' if r['on_land'] else 'no':>5s} {r['wall']:5.2f}")
            hs.append(h)
            fronts.append(abs(front) * h / F)
        order = np.polyfit(np.log(hs), np.log(fronts), 1)[0] if len(hs) > 1 else float("nan")
        print(f"{'':11s} exact {exact:.6f} via {len(path) - 2} vertices; order of the front "
              f"error {order:.2f}")


if __name__ == "__main__":
    main()

"""Random routes among the Philippine islands: every route off the full-resolution coast, flown at
the vehicle's speed, never faster than the bound, and every failure one named error.

Starts are drawn uniformly in the water of the registered ``philippines-glider`` domain
(117–130°E, 5–18°N, GSHHG full-resolution coastline, the scenario's grid), and for each start
goals uniformly in the water within ``--radius`` of it; one forward solve per start serves its
goals. In still water and in the embedded ocean model's currents (released at t = 0, the end of
the model's spin-up), at ``--speed``. The checks are those of tests/support/random_routes.py:
points on land (the polyline densified to 100 m, against the polygons it was planned on),
stretches of a cell or more implying more than 1.05 × F through the water, arrivals before
distance / (F + max |V|); and the route's arrival against the front's.

    python validation/random_routes.py                       # 100 starts × 10 goals, 3 km
    python validation/random_routes.py --starts 5 --resolution 15km --flows still

The first run with ``--flows model`` builds the ocean model (cached in $OCEANREACH_CACHE).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import oceanreach as orc
from oceanreach.scenarios.build import build
from oceanreach.scenarios.catalogue import load
from support.random_routes import Tally, goals_near, run_pairs, water_points

DAY = 86400.0


def problem(resolution: str):
    spec, _, base = load("philippines-glider", [f"domain.resolution={resolution}",
                                                "outputs.animation=false"])
    return build(spec, base=base), spec


def lonlat(failure: dict, projection) -> dict:
    """A failed check with its positions in lon/lat."""
    from oceanreach.geo import format_position

    out = dict(failure)
    for key in ("start", "goal", "at"):
        if out.get(key) is not None:
            lon, lat = projection.inverse(*out[key])
            out[key] = format_position(float(lon), float(lat))
    return out


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--starts", type=int, default=100)
    ap.add_argument("--goals", type=int, default=10, help="goals per start")
    ap.add_argument("--radius", type=float, default=400.0, help="km")
    ap.add_argument("--speed", type=float, default=0.5, help="m/s")
    ap.add_argument("--resolution", default="3km")
    ap.add_argument("--flows", nargs="+", default=["still", "model"], choices=["still", "model"])
    ap.add_argument("--t-max", type=float, default=44.0, help="days")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--json", type=Path, help="write the tallies here")
    args = ap.parse_args(argv)

    t = time.perf_counter()
    prob, spec = problem(args.resolution)
    grid = prob.grid
    print(f"grid {grid.nx} × {grid.ny} cells of {grid.dx / 1e3:.2f} km, "
          f"{grid.coast.edges.shape[0]} coast edges, built in {time.perf_counter() - t:.1f} s")
    rng = np.random.default_rng(args.seed)
    starts = water_points(grid, args.starts, rng, margin=2 * grid.dx)
    goals = [goals_near(grid, s, args.goals, args.radius * 1e3, rng) for s in starts]
    settings = orc.Settings.preset(spec.planning.preset)
    if spec.planning.max_step is not None:
        settings = settings.replace(max_step=spec.planning.max_step)
    out = {}
    for name in args.flows:
        flow = orc.flows.Uniform() if name == "still" else prob.flow
        vmax = flow.max_speed(0.0, args.t_max * DAY) or 0.0
        total = Tally()
        for k in range(len(starts)):
            tally = run_pairs(flow, grid, starts[k:k + 1], goals[k:k + 1], args.speed,
                              t_max=args.t_max * DAY, settings=settings, spacing=100.0, vmax=vmax)
            total.add(tally)
            print(f"  {name} start {k + 1}/{len(starts)}: {tally.routes} routes, "
                  f"errors {tally.errors}, {tally.wall:.1f} s", flush=True)
        front = np.array(total.front)
        row = {"pairs": total.pairs, "routes": total.routes, "errors": total.errors,
               "on_land": total.on_land, "too_fast": total.too_fast,
               "below_bound": total.below_bound, "worst_speed_ratio": total.worst_ratio,
               "route_vs_front_median": float(np.median(front)) if len(front) else None,
               "route_vs_front_min": float(front.min()) if len(front) else None,
               "route_vs_front_max": float(front.max()) if len(front) else None,
               "max_current": vmax, "wall_s": total.wall,
               "messages": sorted({m for _, m in total.messages})[:20],
               "failures": [lonlat(f, prob.geo.projection) for f in total.failures]}
        out[name] = row
        print(f"{name}: {json.dumps({k: v for k, v in row.items() if k not in ('messages', 'failures')})}")
        for m in row["messages"]:
            print(f"    {m}")
        for f in row["failures"][:40]:
            print(f"    {f}")
    if args.json:
        args.json.write_text(json.dumps(out, indent=1))
    bad = sum(r["on_land"] + r["too_fast"] + r["below_bound"] for r in out.values())
    return 1 if bad else 0


if __name__ == "__main__":
    raise SystemExit(main())

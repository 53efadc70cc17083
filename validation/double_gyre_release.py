"""Which release of the wind-driven double gyre gives the paper's leader time T* = 0.044?

    python validation/double_gyre_release.py [--n 64] [--plan 128] [--spinups 0,0.01,...]
                                             [--window 0.15] [--save-every 1e-3] [--dt 1e-4]

Paper Section 5.1 (Eq. 23): unit square, 64×64 cells, dt = 1e-4, Re = 150, β = 1e3, f0 = 0,
a = 1e3, τx = −cos(2πy)/2π; free-slip south/north, no-slip west/east. The leader (F = 20) goes
from (0.2, 0.2) to (0.8, 0.8) in T* = 0.044, barely more than in still water
(|Δ| / F = 0.8485 / 20 = 0.0424). The paper does not say when the vehicle is released.

For each spin-up time t_s the model is run from rest to t_s, then over a window of the mission
(snapshots every ``save_every``), cached (:func:`oceanreach.ocean.cache.cached_run`), turned
into a flow (:func:`oceanreach.ocean.output.to_flow`) and the leader planned with ``t0 = t_s``.
The table gives max |V| at release and over the mission [t_s, t_s + T*], T*, its excess over
the exact still-water time, and the planner's own still-water time on the same grid.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import oceanreach as orc
from oceanreach.ocean import Numerics, double_gyre
from oceanreach.ocean.cache import cached_run
from oceanreach.ocean.output import to_flow

START, GOAL, SPEED = (0.2, 0.2), (0.8, 0.8), 20.0
T_STILL = float(np.hypot(GOAL[0] - START[0], GOAL[1] - START[1]) / SPEED)  # 0.042426
T_PAPER = 0.044


def double_gyre_released(n: int, spinup: float, dt: float, wind_amplitude: float = 1e3):
    """The paper's double gyre (``configs.double_gyre``) spun up from rest to ``spinup``; the
    cached run continues from there, so its first snapshot is the state at release."""
    model = double_gyre(n, numerics=Numerics(dt=dt), wind_amplitude=wind_amplitude)
    model.run(spinup, save_every=None)
    return model


def speed_max(ds, t0: float, t1: float) -> float:
    sel = ds.sel(time=slice(t0 - 1e-12, t1 + 1e-12))
    return float(np.sqrt(sel.u**2 + sel.v**2).max())


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--n", type=int, default=64, help="model cells per side (paper: 64)")
    ap.add_argument("--plan", type=int, default=128, help="planning cells per side")
    ap.add_argument("--dt", type=float, default=1e-4, help="model time step (paper: 1e-4)")
    ap.add_argument("--spinups", default="0,0.005,0.01,0.02,0.05,0.1,0.2,0.5,1.0")
    ap.add_argument("--window", type=float, default=0.15, help="length of the stored mission window")
    ap.add_argument("--save-every", type=float, default=1e-3, help="snapshot interval")
    ap.add_argument("--settings", default="default", help="planner preset")
    ap.add_argument("--wind-amplitude", type=float, default=1e3,
                    help="a of Eq. 23 (paper: 1e3; -1e3 reverses the wind and both gyres)")
    args = ap.parse_args()

    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(args.plan, args.plan))
    still = orc.plan(orc.flows.Uniform(u=0.0, v=0.0), grid, start=START, goal=GOAL, speed=SPEED,
                     settings=args.settings).duration
    print(f"double gyre {args.n}x{args.n}, dt = {args.dt:g}, a = {args.wind_amplitude:g}; "
          f"planning grid {args.plan}x{args.plan}, "
          f"preset {args.settings}; snapshots every {args.save_every:g}")
    print(f"still water: exact {T_STILL:.5f}, planner {still:.5f}; paper T* = {T_PAPER}\n")
    head = (f"{'t_s':>7}{'|V| release':>13}{'|V| mission':>13}{'T*':>10}{'T*-0.0424':>11}"
            f"{'T*-still(plan)':>16}{'miss':>9}{'model s':>9}{'plan s':>8}")
    print(head)
    print("-" * len(head))
    for t_s in (float(s) for s in args.spinups.split(",")):
        wall = time.perf_counter()
        key = {"n": args.n, "spinup": t_s, "dt": args.dt}
        if args.wind_amplitude != 1e3:  # the paper's runs keep their cache keys
            key["wind_amplitude"] = args.wind_amplitude
        ds = cached_run(double_gyre_released, key,
                        t_end=t_s + args.window, save_every=args.save_every)
        model_s = time.perf_counter() - wall
        release = speed_max(ds, t_s, t_s)
        if not np.isfinite(release) or not np.isfinite(ds.u.values).all():
            print(f"{t_s:>7g}  model blew up (non-finite velocity) before t = {t_s + args.window:g}")
            continue
        wall = time.perf_counter()
        # release at the first record: t_s summed from steps of dt differs from t_s by round-off
        problem = dict(start=START, goal=GOAL, speed=SPEED, t0=float(ds.time[0]),
                       t_max=float(ds.time[-1]) - 2 * args.save_every, settings=args.settings)
        flow = to_flow(ds)
        try:
            route = orc.plan(flow, grid, **problem)
        except orc.FlowError:
            # the open-loop re-simulation can be swept out of the basin by a strong current
            route = orc.plan(flow, grid, simulate=False, **problem)
        except orc.PlanningError as exc:
            print(f"{t_s:>7g}{release:>13.2f}  no route within the window: {exc}")
            continue
        plan_s = time.perf_counter() - wall
        T = route.duration
        mission = speed_max(ds, t_s, t_s + T)
        print(f"{t_s:>7g}{release:>13.2f}{mission:>13.2f}{T:>10.5f}{T - T_STILL:>+11.5f}"
              f"{T - still:>+16.5f}{route.miss_distance:>9.4f}{model_s:>9.1f}{plan_s:>8.1f}")


if __name__ == "__main__":
    main()

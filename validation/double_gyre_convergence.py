"""Convergence of the benchmark's arrival time, per preset, towards a fine-grid reference.

    python validation/double_gyre_convergence.py [--finest 1601]

Kinematic double gyre (A = 0.1, ε = 0.25, ω = 2π/10), F = 0.2, (0.3, 0.3) → (1.7, 0.7), t0 = 0.
The reference is the accurate preset on the finest grid (1601×801 by default, a few minutes);
the table gives each preset's arrival time on 101×51 … 801×401, its difference from the
reference and the observed order between successive grids.
"""

from __future__ import annotations

import sys
import time

import numpy as np

import oceanreach as orc

FLOW = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)
PROBLEM = dict(start=(0.3, 0.3), goals=[(1.7, 0.7)], speed=0.2, t0=0.0)


def arrival(nx: int, preset: str) -> tuple[float, float]:
    grid = orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(nx, (nx + 1) // 2))
    t = time.perf_counter()
    res = orc.reach(FLOW, grid, settings=orc.Settings.preset(preset), **PROBLEM)
    return res.goal_times[0], time.perf_counter() - t


def main() -> None:
    finest = int(sys.argv[sys.argv.index("--finest") + 1]) if "--finest" in sys.argv else 1601
    ref, wall = arrival(finest, "accurate")
    print(f"reference: accurate preset, {finest}x{(finest + 1) // 2}: T = {ref:.7f} ({wall:.0f} s)\n")
    print(f"{'preset':<10}{'grid':>10}{'arrival':>12}{'T - ref':>12}{'order':>8}{'wall s':>9}")
    for preset in ("fast", "default", "accurate"):
        prev = None
        for nx in (101, 201, 401, 801):
            T, wall = arrival(nx, preset)
            err = T - ref
            order = "" if prev is None else f"{np.log2(abs(prev) / abs(err)):.2f}"
            print(f"{preset:<10}{nx:>5}x{(nx + 1) // 2:<4}{T:>12.6f}{err:>12.2e}{order:>8}{wall:>9.2f}")
            prev = err


if __name__ == "__main__":
    main()

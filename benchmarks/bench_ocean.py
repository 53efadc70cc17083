"""Benchmark: the embedded ocean model's two configurations on one core.

For each of ``double_gyre`` (64 × 64, to t = 0.05) and ``strait`` (660 × 60, over its planning
window t ∈ [0, 20]: the vehicles are released at t = 6 and the last arrives before 15) prints
the steps, the wall time of the run from rest (the factorisations included), cell-steps per
second, the time in the three sparse solves per step (two Helmholtz, one Poisson) and their
share, and the factorisation time. Budgets: double gyre ≤ 3 s, strait ≤ 3 minutes.

    python benchmarks/bench_ocean.py [--strait-t-end T] [--repeat N]

One core: the thread pools of BLAS, OpenMP and Numba are limited to one thread before NumPy is
imported. The double gyre is the best of N runs (default 3); the strait runs once.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "NUMBA_NUM_THREADS"):
    os.environ[_var] = "1"

import argparse  # noqa: E402
import time  # noqa: E402

from oceanreach.ocean import double_gyre, strait  # noqa: E402


class _Timed:
    """A factorisation whose ``solve`` adds its wall time to ``clock[0]``."""

    def __init__(self, solve, clock):
        self._solve, self._clock = solve, clock

    def solve(self, rhs):
        t = time.perf_counter()
        x = self._solve(rhs)
        self._clock[0] += time.perf_counter() - t
        return x


def measure(factory, t_end: float) -> dict:
    t = time.perf_counter()
    model = factory()
    build = time.perf_counter() - t
    clock = [0.0]
    stepper = model.stepper
    # wrap the three factorisations (frozen dataclasses: set the attributes directly)
    object.__setattr__(stepper, "helmholtz", tuple(_Timed(lu.solve, clock) for lu in stepper.helmholtz))
    object.__setattr__(stepper.projection, "solve", _Timed(stepper.projection.solve, clock).solve)
    t = time.perf_counter()
    ds = model.run(t_end)
    run = time.perf_counter() - t
    cells = model.grid.nx * model.grid.ny
    steps = model.state.step
    return {"grid": f"{model.grid.nx}x{model.grid.ny}", "steps": steps, "dt": model.dt,
            "build": build, "run": run, "wall": build + run, "solves": clock[0],
            "rate": cells * steps / run, "t": float(ds.time[-1])}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--strait-t-end", type=float, default=20.0)
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    rows = [("double_gyre", min((measure(double_gyre, 0.05) for _ in range(args.repeat)),
                                key=lambda r: r["wall"]), 3.0),
            ("strait", measure(strait, args.strait_t_end), 180.0)]
    print(f"{'configuration':<14}{'grid':>9}{'to t':>7}{'steps':>7}{'wall s':>9}{'budget s':>10}"
          f"{'Mcell-steps/s':>15}{'solves s':>10}{'share':>7}{'factorise s':>13}")
    for name, r, budget in rows:
        print(f"{name:<14}{r['grid']:>9}{r['t']:>7.3g}{r['steps']:>7}{r['wall']:>9.2f}{budget:>10.0f}"
              f"{r['rate'] / 1e6:>15.2f}{r['solves']:>10.2f}{r['solves'] / r['run']:>7.0%}"
              f"{r['build']:>13.2f}")


if __name__ == "__main__":
    main()

"""How the strait's jet breaks to one side: the initial eddy in the conduit, its sign and size.

    PYTHONPATH=src python validation/strait_symmetry.py [--n 60] [--re 250]
                                                        [--amplitudes 0.05 -0.05 0 0.01 0.2]

Runs ``oceanreach.ocean.strait`` once per perturbation amplitude (``StraitSetup.perturbation``,
velocity units; 0.05 is the default) to t = 15 and prints, at t = 6, 10 and 15:

- the asymmetry of the jet: the largest |u(x, y) − u(x, 1 − y)| over the largest |u|, for
  x between 1.5 and 6 (cell-centre u), 0 for a flow symmetric about the centreline;
- the peak u in the conduit (x ≤ 1);
- the recirculation zones along the south and north walls past the step (reversed flow next
  to the wall; from the step, in units of H), the first of each wall its reattachment length;
- for each amplitude ``-a`` run beside ``a``: how far the one flow is from the mirror image of
  the other, the largest |u_a(x, y) − u_−a(x, 1 − y)| over the largest |u_a| on the whole
  channel (a jet that breaks to the other side is the mirror image).
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from oceanreach.ocean import reattachment_lengths, strait

TIMES = (6.0, 10.0, 15.0)


def centre_u(model) -> np.ndarray:
    """u at the cell centres, (ny, nx)."""
    u = model.state.u
    return 0.5 * (u[:, :-1] + u[:, 1:])


def asymmetry(model, x0: float = 1.5, x1: float = 6.0) -> float:
    """The largest |u(x, y) − u(x, 1 − y)| over the largest |u| for ``x0 <= x <= x1``."""
    sel = (model.grid.xc >= x0) & (model.grid.xc <= x1)
    u = centre_u(model)[:, sel]
    return float(np.max(np.abs(u - u[::-1])) / np.max(np.abs(u)))


def mirror_gap(a: np.ndarray, b: np.ndarray) -> float:
    """How far the flow ``a`` (cell-centre u) is from the mirror image of ``b``."""
    return float(np.max(np.abs(a - b[::-1])) / np.max(np.abs(a)))


def _zones(zones) -> str:
    return " ".join(f"[{a:.2f},{b:.2f}]" for a, b in zones[:3]) or "-"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--n", type=int, default=60)
    parser.add_argument("--re", type=float, default=250.0)
    parser.add_argument("--amplitudes", type=float, nargs="+", default=[0.05, -0.05, 0.0, 0.01, 0.2])
    args = parser.parse_args()
    print(f"strait n = {args.n}, re = {args.re:g}: asymmetry of u for 1.5 <= x <= 6, peak conduit u, "
          "recirculation zones from the step (H)")
    print("| perturbation | t | asymmetry | conduit u max | south wall | north wall |")
    print("|---|---|---|---|---|---|")
    fields = {}
    for a in args.amplitudes:
        wall = time.perf_counter()
        model = strait(n=args.n, re=args.re, perturbation=a)
        ncond = round(model.setup.conduit_length * args.n)
        for t in TIMES:
            model.run(t)
            zones = reattachment_lengths(model)
            peak = float(np.max(model.state.u[:, :ncond + 1]))
            print(f"| {a:g} | {t:g} | {asymmetry(model):.4f} | {peak:.3f} | {_zones(zones['south'])} "
                  f"| {_zones(zones['north'])} |", flush=True)
            fields[(a, t)] = centre_u(model)
        print(f"(perturbation {a:g}: {time.perf_counter() - wall:.0f} s)", flush=True)
    pairs = [a for a in args.amplitudes if a > 0 and -a in args.amplitudes]
    for a in pairs:
        for t in TIMES:
            print(f"mirror: perturbation {a:g} against {-a:g} at t = {t:g}: "
                  f"{mirror_gap(fields[(a, t)], fields[(-a, t)]):.2e} of the largest |u|")


if __name__ == "__main__":
    main()

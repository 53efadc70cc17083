"""γ(t) of the double-gyre triangle and square for N = 3, 11, 15 (the paper's Figs. 7 and 9).

    PYTHONPATH=src python validation/gyre_formation_N.py [--out docs/gyre-gamma-vs-N.png]

Runs Algorithm 1 (and the local baseline of Appendix B) in the ocean model's double gyre
released at t = 0.05, 128 × 128 planning cells, and prints γ̄ and max γ per case.
"""

from __future__ import annotations

import argparse

import matplotlib.pyplot as plt

import oceanreach as orc
from oceanreach.formation import RegularPolygon, local_formation, plan_formation
from oceanreach.ocean import cached_run, double_gyre, to_flow
from oceanreach.scenarios import load

_TRI, _SQ = load("gyre-triangle")[0].formations[0], load("gyre-square")[0].formations[0]
LEADER = _TRI.leader.start
TRIANGLE = [m.start for m in _TRI.followers]
SQUARE = [m.start for m in _SQ.followers]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/gyre-gamma-vs-N.png")
    args = ap.parse_args()
    ds = cached_run(double_gyre, {"n": 64}, t_end=0.15, save_every=1e-3)
    flow = to_flow(ds)
    grid = orc.Grid(x=(0, 1), y=(0, 1), shape=(128, 128))
    fig, axes = plt.subplots(1, 2, figsize=(12, 4.2), constrained_layout=True)
    cases = (("triangle", TRIANGLE, RegularPolygon(1.0, 0.0)), ("square", SQUARE, RegularPolygon(1.0, 0.5)))
    for ax, (name, followers, score) in zip(axes, cases, strict=True):
        for N, c in ((3, "tab:blue"), (11, "tab:orange"), (15, "tab:green")):
            g = plan_formation(flow, grid, leader_start=LEADER, leader_goal=(0.8, 0.8), followers=followers,
                               speed=20.0, t0=0.05, N=N, score=score, d_max=0.15)
            print(f"{name} N = {N}: γ mean {g.gamma_mean:.4f}, max {g.gamma_max:.4f}")
            ax.plot(g.t, g.gamma, color=c, lw=1.3, label=f"N = {N} (γ̄ = {g.gamma_mean:.3f})")
        loc = local_formation(flow, grid, starts=[LEADER, *followers], goal=(0.8, 0.8), speed=20.0,
                              t0=0.05, score=score)
        print(f"{name} local baseline: γ mean {loc.gamma_mean:.4f}, max {loc.gamma_max:.4f}")
        ax.plot(loc.t, loc.gamma, color="0.4", lw=1.0, ls="--",
                label=f"local predictor–corrector (γ̄ = {loc.gamma_mean:.3f})")
        ax.set_xlabel("time")
        ax.set_ylabel("γ")
        ax.set_title(f"{name}: coordination score along the mission", fontsize=10)
        ax.legend(fontsize=8)
    from oceanreach.viz import save_figure

    save_figure(fig, args.out, dpi=110)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()

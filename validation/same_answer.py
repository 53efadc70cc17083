"""Same inputs, same answer: a scenario run end to end under the conditions that used to change
its last bits, and under a perturbation of its currents far below their accuracy.

Runs ``oceanreach run NAME`` (figures and animation off) as separate processes:

* twice with the compiled kernels loaded from Numba's cache, on two threads;
* on one thread (``NUMBA_NUM_THREADS=1``);
* with another hash seed (``PYTHONHASHSEED``);
* with a fresh compile (``NUMBA_CACHE_DIR`` an empty folder: every kernel compiled in that run);

and compares ``routes.csv`` byte for byte and ``summary.json`` without its wall times. Then the
currents are multiplied by 1 ± ``--perturb`` (relative) and every arrival time compared.

    python validation/same_answer.py philippines-formation     # about 10 minutes
    python validation/same_answer.py philippines-glider --perturb 1e-9
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

OFF = ["--set", "outputs.figure=false", "--set", "outputs.animation=false"]


def digest_summary(path: Path) -> str:
    """SHA-256 of summary.json with every wall time left out."""
    def strip(o):
        if isinstance(o, dict):
            return {k: strip(v) for k, v in o.items() if not k.endswith("wall_s")}
        if isinstance(o, list):
            return [strip(v) for v in o]
        return o

    doc = strip(json.loads(path.read_text()))
    return hashlib.sha256(json.dumps(doc, sort_keys=True).encode()).hexdigest()[:16]


def run(name: str, out: Path, env: dict, extra=()) -> tuple[str, str, dict]:
    cmd = [sys.executable, "-m", "oceanreach.cli.main", "run", name, "--out", str(out), "--quiet",
           *OFF, *extra]
    subprocess.run(cmd, check=True, env={**os.environ, **env})
    routes = hashlib.sha256((out / "routes.csv").read_bytes()).hexdigest()[:16]
    summary = json.loads((out / "summary.json").read_text())
    return routes, digest_summary(out / "summary.json"), summary


def arrivals(summary: dict) -> dict:
    """Every route's (arrival time, duration), by name (formation members and blind routes too)."""
    out = {v["name"]: (v["arrival_time"], v["duration"]) for v in summary["vehicles"]}
    out.update({v["name"] + " (blind)": (v["arrival_time"], v["duration"])
                for v in summary.get("blind_vehicles", [])})
    return out


def perturbed_child(name: str, out: str, eps: float) -> None:
    """Run the scenario with its gridded currents multiplied by 1 + eps."""
    import oceanreach.scenarios.run  # noqa: F401  (the module, which the package's run() shadows)
    from oceanreach.cli.main import main

    runner = sys.modules["oceanreach.scenarios.run"]

    build = runner.build

    def scaled_build(*args, **kw):
        problem = build(*args, **kw)
        from dataclasses import replace

        return replace(problem, flow=problem.flow.scaled(1.0 + eps))

    runner.build = scaled_build
    sys.exit(main(["run", name, "--out", out, "--quiet", *OFF]))


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("name", nargs="?", default="philippines-formation")
    ap.add_argument("--perturb", type=float, default=1e-9)
    ap.add_argument("--child", nargs=2, help=argparse.SUPPRESS)
    ap.add_argument("--perturb-only", action="store_true",
                    help="one run, then the perturbed ones (no repeated runs)")
    args = ap.parse_args(argv)
    if args.child:
        perturbed_child(args.name, args.child[0], float(args.child[1]) - 1.0)
    with tempfile.TemporaryDirectory() as tmp:
        tmp = Path(tmp)
        cases = {
            "cached, 2 threads": {"NUMBA_NUM_THREADS": "2"},
            "cached, 2 threads, again": {"NUMBA_NUM_THREADS": "2"},
            "cached, 1 thread": {"NUMBA_NUM_THREADS": "1"},
            "PYTHONHASHSEED=12345": {"NUMBA_NUM_THREADS": "2", "PYTHONHASHSEED": "12345"},
            "fresh compile": {"NUMBA_NUM_THREADS": "2", "NUMBA_CACHE_DIR": str(tmp / "numba")},
        }
        if args.perturb_only:
            cases = dict(list(cases.items())[:1])
        rows = []
        for k, (label, env) in enumerate(cases.items()):
            routes, summary, doc = run(args.name, tmp / f"run{k}", env)
            rows.append((label, routes, summary, doc))
            print(f"| {label} | {routes} | {summary} |", flush=True)
        same = len({r[1] for r in rows}) == 1 and len({r[2] for r in rows}) == 1
        print(f"routes.csv and summary.json identical in all {len(rows)} runs: {same}")

        base = arrivals(rows[0][3])
        worst = 0.0
        for eps in (args.perturb, -args.perturb):
            out = tmp / f"eps{eps:+g}"
            subprocess.run([sys.executable, __file__, args.name, "--child", str(out),
                            repr(1.0 + eps)], check=True)
            got = arrivals(json.loads((out / "summary.json").read_text()))
            for key, (t, duration) in base.items():
                rel = abs(got[key][0] - t) / duration
                worst = max(worst, rel)
                print(f"| {eps:+.0e} | {key} | {t:.10g} | {got[key][0]:.10g} | {rel:.2e} |")
        print(f"largest relative change of an arrival time (of the duration): {worst:.2e}")
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

"""The ``oceanreach`` command line.

Exit codes: 0 done, 2 bad input (a bad scenario file, option or value; an unreachable goal),
1 failure (a bug of ours, or an interrupted run).
"""

from __future__ import annotations

import argparse
import contextlib
import logging
import sys
import tempfile
from pathlib import Path

from oceanreach import __version__

EPILOG = """examples:
  oceanreach list
  oceanreach show strait-obstacles > my.yaml        # a registered scenario as a file
  oceanreach run double-gyre-kinematic --out runs/demo
  oceanreach run my.yaml --out runs/mine --set vehicles[0].speed=0.3 --set domain.cells=[401,201]
  oceanreach run gyre-triangle --set N=15 --force   # a unique key may be named by its end
  oceanreach plan --flow kinematic-double-gyre --start 0.3,0.3 --goal 1.7,0.7 --speed 0.2
  oceanreach plan --flow currents.nc --domain 0,2,0,1 --cells 200,100 --start 0.3,0.3 \\
      --goal 1.7,0.7 --speed 0.2 --out runs/one
  oceanreach plot runs/demo                          # redraw the figures of a run
  oceanreach check my.yaml                           # validate a scenario, build grid and flow, plan nothing
  oceanreach warmup                                  # compile the numerical kernels now (once per install)

exit codes: 0 done, 2 bad input, 1 failure
"""


def _parser() -> argparse.ArgumentParser:
    fmt = argparse.RawDescriptionHelpFormatter
    parser = argparse.ArgumentParser(
        prog="oceanreach", description="Time-optimal, obstacle-safe, coordinated routes for ocean "
        "vehicles in currents, by level-set reachability.", epilog=EPILOG, formatter_class=fmt)
    parser.add_argument("-V", "--version", action="version", version=f"oceanreach {__version__}")
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--log-level", default=None, type=str.upper,
                        choices=["DEBUG", "INFO", "WARNING", "ERROR"],
                        help="what to report on stderr (default INFO; WARNING with --quiet)")
    common.add_argument("--threads", type=int, default=None, metavar="N",
                        help="threads for the numerical kernels (default: NUMBA_NUM_THREADS, or all cores)")
    limits = argparse.ArgumentParser(add_help=False)
    limits.add_argument("--max-memory", type=float, default=None, metavar="GB",
                        help="memory a run may take (default: planning.max_memory, else 80%% of "
                             "this machine's); larger runs are refused before they start")
    sub = parser.add_subparsers(dest="command")
    sub.add_parser("list", help="list the registered scenarios")
    sub.add_parser("warmup", parents=[common],
                   help="compile the numerical kernels (cached: the first run then does not pay for it)")
    show = sub.add_parser("show", help="print a registered scenario as a scenario file (YAML)")
    show.add_argument("name")
    chk = sub.add_parser("check", parents=[common, limits],
                         help="validate a scenario (name or file) without running it")
    chk.add_argument("scenario")
    chk.add_argument("--set", action="append", default=[], metavar="KEY=VALUE")

    run = sub.add_parser("run", parents=[common, limits], help="run a registered scenario or a scenario file",
                         epilog=EPILOG, formatter_class=fmt)
    run.add_argument("scenario", help="a registered name (see `oceanreach list`) or a .yaml file")
    run.add_argument("--out", default=None, help="output folder (default runs/NAME)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a key of the scenario, e.g. vehicles[0].speed=0.3 (repeatable)")
    run.add_argument("--force", action="store_true", help="replace an earlier result in --out")
    run.add_argument("--quiet", action="store_true", help="print nothing on success")

    plan = sub.add_parser("plan", parents=[common, limits], epilog=EPILOG, formatter_class=fmt,
                          help="one route from the shell (flow, start, goal, speed)")
    plan.add_argument("--flow", required=True,
                      help="kinematic-double-gyre, uniform, ocean-model:CONFIG, or a NetCDF file path")
    plan.add_argument("--flow-set", action="append", default=[], metavar="KEY=VALUE",
                      help="a flow parameter, e.g. A=0.1, u=0.05, n=24 (repeatable)")
    plan.add_argument("--start", required=True, help="x,y")
    plan.add_argument("--goal", required=True, help="x,y")
    plan.add_argument("--speed", required=True, help="speed through the water")
    plan.add_argument("--release", default="0", help="release time (default 0)")
    plan.add_argument("--domain", default=None, help="x0,x1,y0,y1 (default: the flow's own)")
    plan.add_argument("--cells", default=None, help="nx,ny (default 200 along the longer side)")
    plan.add_argument("--preset", default="default", help="fast, default or accurate")
    plan.add_argument("--out", default=None, help="also write the outputs to this folder")
    plan.add_argument("--force", action="store_true")
    plan.add_argument("--quiet", action="store_true")

    plot = sub.add_parser("plot", parents=[common],
                          help="redraw the figures of a finished run from its files")
    plot.add_argument("folder")
    return parser


def main(argv: list[str] | None = None) -> int:
    parser = _parser()
    try:
        args = parser.parse_args(argv)
    except SystemExit as exc:  # argparse has printed its usage message
        return 0 if exc.code == 0 else 2
    from oceanreach.errors import BacktrackFailure, ObstacleViolation, PlanningError

    try:
        with _logging(args), _threads(getattr(args, "threads", None)):
            return _dispatch(parser, args)
    except (ObstacleViolation, BacktrackFailure) as exc:  # a failure of the solve, not of the input
        print(f"oceanreach: failed: {exc}", file=sys.stderr)
        return 1
    except PlanningError as exc:  # bad input: every error a user can cause is one
        print(f"oceanreach: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("oceanreach: interrupted; nothing was written", file=sys.stderr)
        return 1
    except Exception as exc:  # a failure of ours: one line, not a traceback
        print(f"oceanreach: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


@contextlib.contextmanager
def _logging(args):
    """Stages and messages on stderr through the ``oceanreach`` logger, for this command only."""
    level = args.log_level if getattr(args, "log_level", None) else (
        "WARNING" if getattr(args, "quiet", False) else "INFO")
    log = logging.getLogger("oceanreach")
    handler = logging.StreamHandler(sys.stderr)
    handler.setFormatter(logging.Formatter("oceanreach: %(message)s"))
    before = log.level, log.propagate
    log.addHandler(handler)
    log.setLevel(level)
    log.propagate = False
    try:
        yield
    finally:
        log.removeHandler(handler)
        log.setLevel(before[0])
        log.propagate = before[1]


@contextlib.contextmanager
def _threads(n):
    """The kernels' thread count for this command (``--threads``), given back afterwards."""
    if n is None:
        yield
        return
    import numba

    most = numba.config.NUMBA_NUM_THREADS
    if not 1 <= n <= most:
        from oceanreach.errors import InvalidInput

        raise InvalidInput(f"--threads {n}: choose 1 to {most} (the threads Numba started with; "
                           "NUMBA_NUM_THREADS sets that)")
    before = numba.get_num_threads()
    numba.set_num_threads(n)
    try:
        yield
    finally:
        numba.set_num_threads(before)


def _compiled() -> bool:
    """Whether Numba's cache holds the compiled level-set kernels (else the first solve compiles)."""
    import importlib.util
    import os

    package = Path(importlib.util.find_spec("oceanreach").submodule_search_locations[0])
    places = [package / "levelset" / "__pycache__"]
    if os.environ.get("NUMBA_CACHE_DIR"):
        places.append(Path(os.environ["NUMBA_CACHE_DIR"]))
    return any(next(p.rglob("kernels.*.nbi"), None) is not None for p in places if p.is_dir())


def _say_if_compiling() -> None:
    if not _compiled():
        logging.getLogger("oceanreach").info(
            "compiling the numerical kernels for this machine (about a minute, once: they are "
            "cached; `oceanreach warmup` does it ahead)")


def _warmup() -> int:
    import time

    from oceanreach import scenarios

    _say_if_compiling()
    t = time.perf_counter()
    small = ["domain.cells=[41, 21]", "outputs.figure=false", "outputs.animation=false",
             "outputs.netcdf=false"]
    spec, doc, _ = scenarios.load("double-gyre-kinematic", small)
    with tempfile.TemporaryDirectory() as tmp:
        scenarios.run(spec, Path(tmp) / "warmup", doc=doc)
    print(f"kernels ready ({time.perf_counter() - t:.1f} s)")
    return 0


def _dispatch(parser, args) -> int:
    from oceanreach import scenarios

    if args.command is None:
        parser.print_help()
        return 2
    if args.command == "warmup":
        return _warmup()
    if args.command == "list":
        from oceanreach.scenarios.catalogue import description

        for name in scenarios.names():
            print(f"{name:24s} {description(name)}")
        return 0
    if args.command == "show":
        sys.stdout.write(scenarios.text(args.name))
        return 0
    if args.command == "check":
        spec, _, base = scenarios.load(args.scenario, args.set + _memory(args))
        _print_download_box(spec)
        problem = scenarios.build(spec, base=base)
        print(f"{args.scenario}: valid; {len(spec.vehicles)} vehicles, {len(spec.formations)} formations, "
              f"{len(spec.obstacles)} obstacles on {problem.grid.nx} x {problem.grid.ny} cells")
        return 0
    if args.command == "run":
        spec, doc, base = scenarios.load(args.scenario, args.set + _memory(args))
        out = Path(args.out or f"runs/{spec.name}")
        return _run(spec, doc, base, out, args.force, args.quiet)
    if args.command == "plan":
        return _plan(args)
    if args.command == "plot":
        from oceanreach.scenarios.figures import redraw

        paths = redraw(args.folder)
        print("wrote " + ", ".join(str(p) for p in paths) if paths else "no figures to draw")
        return 0
    raise AssertionError(args.command)


def _memory(args) -> list[str]:
    """``--max-memory GB`` as the override it stands for."""
    return [] if args.max_memory is None else [f"planning.max_memory={args.max_memory!r}"]


def _run(spec, doc, base, out: Path, force: bool, quiet: bool, *, echo: bool = True) -> int:
    from oceanreach import scenarios
    from oceanreach.cli.progress import Progress

    _say_if_compiling()
    summary = scenarios.run(spec, out, doc=doc, base=base, force=force,
                            report=Progress(bars=None if not quiet else False))
    if not quiet and echo:
        _print_summary(summary)
        print(f"wrote {out}/")
    return 0


def _print_download_box(spec) -> None:
    """For a geographic scenario, the box a current file must cover (the planning grid's)."""
    from oceanreach.scenarios.build import download_box

    box = download_box(spec)
    if box is None or getattr(spec.flow, "kind", None) != "currents":
        return
    (w, e), (s, n), (top, bottom), (t0, t1) = box["lon"], box["lat"], box["depth"], box["time"]
    until = f"to {t1}Z" if t1 is not None else "for as long as the mission (set planning.t_max to know)"
    print(f"{spec.name}: currents must cover lon {w:.2f}–{e:.2f}, lat {s:.2f}–{n:.2f}, depth "
          f"{top:g}–{bottom:g} m, from {t0}Z {until}; with the copernicusmarine toolbox: "
          f"--minimum-longitude {w:.2f} --maximum-longitude {e:.2f} --minimum-latitude {s:.2f} "
          f"--maximum-latitude {n:.2f} --minimum-depth {top:g} --maximum-depth {bottom:g} "
          f"--start-datetime {t0}" + (f" --end-datetime {t1}" if t1 is not None else ""))


def _print_summary(summary: dict) -> None:
    geo = {r["name"]: r for r in summary.get("geographic", {}).get("routes", [])}
    # geographic runs: dates, days and km (the summary's times are seconds, lengths metres)
    days, km = (86400.0, 1e3) if geo else (1.0, 1.0)
    for v in summary["vehicles"]:
        miss = v.get("miss_distance")
        miss = "" if miss is None else (f", miss distance {miss / km:.2e}" + (" km" if geo else ""))
        if v["name"] in geo:
            g = geo[v["name"]]
            print(f"  {v['name']}: {g['start']} → {g['goal']}, arrives {g['arrival']} "
                  f"({g['duration_days']:.4f} days), {g['length_km']:.1f} km{miss}")
        else:
            print(f"  {v['name']}: arrives at t = {v['arrival_time']:.6g} (duration {v['duration']:.6g}), "
                  f"length {v['length']:.6g}{miss}")
    unit = " days" if geo else ""
    for c in summary.get("comparison", []):
        print(f"  {c['vehicle']}: ignoring the obstacles {c['duration_blind'] / days:.4g}{unit} (enters "
              f"{', '.join(c['blind_enters']) or 'none'}), avoiding them "
              + ("unreached" if c["duration"] is None else f"{c['duration'] / days:.4g}{unit}"))
    for f in summary.get("formations", []):
        print(f"  formation {f['name']}: γ mean {f['gamma_mean']:.3f}, max {f['gamma_max']:.3f}; sides "
              f"{f['side_min'] / km:.3g}–{f['side_max'] / km:.3g}{' km' if geo else ''}; "
              f"{len(f['infeasible'])} infeasible optimisations")
        short = f.get("short_of_their_points", [])
        if short:
            worst = max(short, key=lambda c: c["short_of_point"])
            print(f"  formation {f['name']}: {len(short)} segments end short of the points the "
                  f"fronts chose (by up to {worst['short_of_point'] / km:.3g}{' km' if geo else ''}, "
                  f"{worst['vehicle']} at {_place(worst)}): the fronts there are faster than the "
                  "vehicles fly; refine the grid")
    if summary.get("unreached"):
        print(f"  not reached: {', '.join(summary['unreached'])}")


def _place(entry: dict) -> str:
    """Where a summary entry is: lon/lat in a geographic run, else its grid coordinates."""
    from oceanreach.geo import format_position

    if "lonlat" in entry:
        return format_position(*entry["lonlat"])
    return f"({entry['at'][0]:g}, {entry['at'][1]:g})"


def _value(text: str, option: str):
    """An option's value read as YAML (``0.3``, ``25 cm/s``, ``[1, 2]``), else as it is."""
    from oceanreach.scenarios.reading import NotYaml, read_yaml

    try:
        return read_yaml(text, option)
    except NotYaml:
        return text


def _pair(text: str, option: str, n: int = 2) -> list:
    parts = [p.strip() for p in str(text).split(",")]
    if len(parts) != n or not all(parts):
        from oceanreach.errors import InvalidInput

        raise InvalidInput(f"{option} {text!r}: need {n} comma-separated values")
    return [_value(p, option) for p in parts]


def _plan(args) -> int:
    from oceanreach import scenarios
    from oceanreach.scenarios.schema import validate

    flow: dict
    if args.flow in ("kinematic-double-gyre", "uniform"):
        flow = {"kind": args.flow}
    elif args.flow.startswith("ocean-model:"):
        flow = {"kind": "ocean-model", "config": args.flow.split(":", 1)[1], "parameters": {}}
    elif args.flow.endswith((".nc", ".zarr", ".nc4")) or Path(args.flow).exists():
        flow = {"kind": "file", "path": str(Path(args.flow).resolve())}
    else:
        from oceanreach.errors import InvalidInput

        raise InvalidInput(f"--flow {args.flow!r}: need kinematic-double-gyre, uniform, "
                           "ocean-model:CONFIG (double_gyre, strait, cavity) or a NetCDF file path")
    for item in args.flow_set:
        key, sep, raw = item.partition("=")
        if not sep:
            from oceanreach.errors import InvalidInput

            raise InvalidInput(f"--flow-set {item!r}: write key=value")
        target = flow["parameters"] if flow["kind"] == "ocean-model" and key not in ("t_end", "save_every") \
            else flow
        target[key.strip()] = _value(raw, f"--flow-set {key.strip()}")
    doc: dict = {"name": "plan", "description": "a one-off route from `oceanreach plan`", "flow": flow}
    if args.domain is not None:
        x0, x1, y0, y1 = _pair(args.domain, "--domain", 4)
        doc["domain"] = {"x": [x0, x1], "y": [y0, y1]}
        if args.cells is not None:
            doc["domain"]["cells"] = _pair(args.cells, "--cells")
        else:
            try:
                side = max(float(x1) - float(x0), float(y1) - float(y0))
            except (TypeError, ValueError):
                from oceanreach.errors import InvalidInput

                raise InvalidInput(f"--domain {args.domain!r}: need four numbers x0,x1,y0,y1") from None
            doc["domain"]["resolution"] = side / 200
    elif flow["kind"] in ("kinematic-double-gyre",):
        doc["domain"] = {"x": [0.0, 2.0], "y": [0.0, 1.0],
                         "cells": _pair(args.cells, "--cells") if args.cells else [201, 101]}
    doc["vehicles"] = [{"name": "vehicle", "start": _pair(args.start, "--start"),
                        "goal": _pair(args.goal, "--goal"), "speed": _value(args.speed, "--speed"),
                        "release": _value(args.release, "--release")}]
    doc["planning"] = {"preset": args.preset}
    if args.max_memory is not None:
        doc["planning"]["max_memory"] = args.max_memory
    if args.out is None:
        doc["outputs"] = {"figure": False, "netcdf": False}
    spec = validate(doc, source="plan")
    if args.out is not None:
        return _run(spec, doc, None, Path(args.out), args.force, args.quiet)
    with tempfile.TemporaryDirectory() as tmp:
        summary = scenarios.run(spec, Path(tmp) / "plan", doc=doc)
    if not args.quiet:
        _print_summary(summary)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

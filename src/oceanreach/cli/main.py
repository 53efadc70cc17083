"""The ``oceanreach`` command line.

Exit codes: 0 done, 2 bad input, 1 failure.
"""

from __future__ import annotations

import argparse
import ast
import sys

EPILOG = """examples:
  oceanreach list
  oceanreach run double-gyre-kinematic --out runs/demo
  oceanreach run double-gyre-kinematic --out runs/fine --set nx=401 --set ny=201
  oceanreach run double-gyre-kinematic --set "goal=(1.5, 0.2)" --set preset=accurate
"""


def _parse_set(items: list[str]) -> dict:
    out = {}
    for item in items:
        key, sep, raw = item.partition("=")
        if not sep or not key:
            raise ValueError(f"--set {item!r}: write key=value, e.g. --set speed=0.3")
        try:
            value = ast.literal_eval(raw)
        except (ValueError, SyntaxError):
            value = {"true": True, "false": False}.get(raw.lower(), raw)
        out[key.strip()] = value
    return out


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="oceanreach", description="Time-optimal routes for ocean vehicles in currents.",
        epilog=EPILOG, formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = parser.add_subparsers(dest="command", required=True)
    sub.add_parser("list", help="list the registered scenarios")
    run = sub.add_parser("run", help="run a registered scenario", epilog=EPILOG,
                         formatter_class=argparse.RawDescriptionHelpFormatter)
    run.add_argument("name", help="scenario name (see `oceanreach list`)")
    run.add_argument("--out", default=None, help="output folder (default runs/NAME)")
    run.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                     help="override a scenario parameter (repeatable)")
    run.add_argument("--quiet", action="store_true", help="print nothing on success")
    args = parser.parse_args(argv)

    from oceanreach.errors import PlanningError
    from oceanreach.scenarios import SCENARIOS, get

    try:
        if args.command == "list":
            for name, sc in sorted(SCENARIOS.items()):
                print(f"{name:28s} {sc.description}")
            return 0
        scenario = get(args.name)
        overrides = _parse_set(args.set)
        out = args.out or f"runs/{scenario.name}"
        scenario.run(out, overrides, quiet=args.quiet)
        return 0
    except (PlanningError, ValueError) as exc:
        print(f"oceanreach: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("oceanreach: interrupted", file=sys.stderr)
        return 1
    except Exception as exc:  # a failure of ours: one line, not a traceback
        print(f"oceanreach: failed: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    raise SystemExit(main())

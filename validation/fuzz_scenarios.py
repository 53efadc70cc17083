"""Fuzzing the scenario files: thousands of seeded mutations of the registered
``double-gyre-kinematic`` and (reduced) ``strait-obstacles`` files, each checked by
``oceanreach check``, and a table of what came back.

Every case must end with exit code 0 (valid) or 2 (one line on stderr, ``oceanreach: error:
...``, at most 300 characters), never 1, a traceback or a hang, and with 2 whenever the
mutation makes the file invalid whatever its key (``must_refuse``; the categories are those of
tests/support/fuzz.py). Case ``k`` alternates the bases and draws its mutations with
``random.Random(f"{seed}-{k}")``, so ``--seed`` fixes every case whatever the number of workers.

Each case runs in a worker process (``oceanreach check`` in-process there, its own time
limit); a worker past ``--time-limit`` + ``--grace`` seconds (compiled code that does not
return to Python) is killed, the case counted as a hang, and a new worker started. The
ocean-model runs go to a fresh cache folder (``--cache`` to keep one).

    python validation/fuzz_scenarios.py --cases 2400 --seed 0 --workers 2 --json fuzz.json
    python validation/fuzz_scenarios.py --cases 300 --examples 8
"""

from __future__ import annotations

import argparse
import collections
import json
import multiprocessing as mp
import os
import random
import sys
import tempfile
import time
from multiprocessing.connection import wait
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))
os.environ.setdefault("NUMBA_NUM_THREADS", "1")  # one thread per worker: the workers share the cores

from support import fuzz


def cases(n: int, seed: int):
    """``(k, text, label, must_refuse, where)`` of the first ``n`` cases of ``seed``."""
    bases = {name: fuzz.base(name) for name in fuzz.BASES}
    for k in range(n):
        name = fuzz.BASES[k % len(fuzz.BASES)]
        case, label, refuse = fuzz.mutate(bases[name], random.Random(f"{seed}-{k}"))
        yield k, fuzz.as_text(case), label, refuse, f"{name} {seed}-{k}"


def worker(conn, cache: str, time_limit: float, memory: float | None) -> None:
    os.environ["OCEANREACH_CACHE"] = cache
    with tempfile.TemporaryDirectory() as tmp:
        while True:
            job = conn.recv()
            if job is None:
                return
            k, text, label, refuse, where = job
            o = fuzz.run_case(text, Path(tmp), time_limit, memory=memory, label=label,
                              must_refuse=refuse, where=where)
            conn.send((k, o))


class Pool:
    """Workers, each with one case at a time and a deadline; one past it is killed."""

    def __init__(self, n: int, cache: str, time_limit: float, grace: float, memory: float | None):
        self.ctx = mp.get_context("spawn")
        self.args = (cache, time_limit, memory)
        self.hard = time_limit + grace
        self.slots = [self._start() for _ in range(n)]

    def _start(self) -> dict:
        parent, child = self.ctx.Pipe()
        p = self.ctx.Process(target=worker, args=(child, *self.args), daemon=True)
        p.start()
        child.close()
        return {"process": p, "conn": parent, "job": None, "since": None}

    def run(self, jobs, report=None):
        """Outcomes in the order of ``jobs``."""
        jobs, results = iter(jobs), {}
        pending = True
        while True:
            for slot in self.slots:
                if slot["job"] is None and pending:
                    job = next(jobs, None)
                    if job is None:
                        pending = False
                        continue
                    slot["job"], slot["since"] = job, time.monotonic()
                    slot["conn"].send(job)
            busy = [s for s in self.slots if s["job"] is not None]
            if not busy:
                break
            now = time.monotonic()
            timeout = max(0.0, min(s["since"] + self.hard - now for s in busy))
            ready = wait([s["conn"] for s in busy], timeout=timeout)
            for k, slot in enumerate(self.slots):
                if slot["job"] is None:
                    continue
                if slot["conn"] in ready:
                    try:
                        index, o = slot["conn"].recv()
                    except (EOFError, OSError):  # the worker died (a crash, or killed for memory)
                        o = self._lost(slot, 1, f"worker died (exit code {slot['process'].exitcode})")
                        index = slot["job"][0]
                        self.slots[k] = self._replace(slot)
                    else:
                        slot["job"] = None
                    results[index] = o
                    if report:
                        report(len(results), o)
                elif time.monotonic() - slot["since"] > self.hard:
                    index = slot["job"][0]
                    results[index] = self._lost(slot, "hang", f"killed after {self.hard:g} s")
                    self.slots[k] = self._replace(slot)
                    if report:
                        report(len(results), results[index])
        return [results[k] for k in sorted(results)]

    def _lost(self, slot, exit, why):
        _, _, label, refuse, where = slot["job"]
        return fuzz.outcome(exit, time.monotonic() - slot["since"], "", f"({why})", label=label,
                            must_refuse=refuse, where=where)

    def _replace(self, slot) -> dict:
        slot["process"].kill()
        slot["process"].join()
        slot["conn"].close()
        return self._start()

    def close(self):
        for slot in self.slots:
            try:
                slot["conn"].send(None)
            except (BrokenPipeError, OSError):
                pass
            slot["process"].join(timeout=10)
            if slot["process"].is_alive():
                slot["process"].kill()


def table(t: dict, examples: int, wall: float, args) -> str:
    n = t["cases"]
    rows = [("exit 2 (refused)", t["exit"].get(2, 0)), ("exit 0 (valid)", t["exit"].get(0, 0)),
            ("exit 1 (failure)", t["exit"].get(1, 0)), ("hangs", t["exit"].get("hang", 0)),
            ("exit 0 where must_refuse", len(t["accepted"])), ("tracebacks", len(t["traceback"])),
            ("long or malformed messages", len(t["message"]))]
    lines = [f"{n} cases (seed {args.seed}, {args.workers} workers, time limit {args.time_limit:g} s), "
             f"{wall:.1f} s", ""]
    lines += [f"  {what:28s} {count:6d}  {100 * count / max(n, 1):5.1f} %" for what, count in rows]
    for kind in fuzz.KINDS:
        found = t[kind]
        if not found:
            continue
        by = collections.Counter(c for e in found for c in dict.fromkeys(fuzz.categories(e["label"])))
        lines += ["", f"{fuzz.KIND_TEXT[kind]}: {len(found)}; by category: "
                  + ", ".join(f"{c} {m}" for c, m in by.most_common())]
        for e in found[:examples]:
            problem = f" [{e['problem']}]" if e["problem"] else ""
            lines.append(f"  {e['where']:28s} {e['label'][:90]}")
            lines.append(f"      exit {e['exit']}, {e['seconds']:.2f} s{problem}: {e['message'][:200]}")
    return "\n".join(lines)


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cases", type=int, default=2400)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--time-limit", type=float, default=20.0, help="seconds per case, in the worker")
    ap.add_argument("--grace", type=float, default=10.0,
                    help="seconds past the time limit before a worker is killed")
    ap.add_argument("--memory", type=float, default=4.0,
                    help="GB of address space a case may add to its worker (0: no limit)")
    ap.add_argument("--cache", type=Path, help="ocean-model cache folder (default: a fresh one)")
    ap.add_argument("--examples", type=int, default=5, help="examples shown per kind of failure")
    ap.add_argument("--json", type=Path, help="write the tally and every outcome here")
    args = ap.parse_args(argv)

    t0 = time.perf_counter()
    with tempfile.TemporaryDirectory() as fresh:
        cache = str(args.cache or fresh)
        jobs = list(cases(args.cases, args.seed))
        pool = Pool(args.workers, cache, args.time_limit, args.grace, args.memory * 1e9 or None)

        def report(done, o):
            bad = fuzz.failures(o)
            if bad:
                print(f"  [{done}/{args.cases}] {', '.join(bad)}: {o.where}: {o.label[:80]} -> exit "
                      f"{o.exit}, {o.seconds:.1f} s: {o.message[:120]}", file=sys.stderr, flush=True)
            elif done % 100 == 0:
                print(f"  [{done}/{args.cases}]", file=sys.stderr, flush=True)

        try:
            outcomes = pool.run(jobs, report)
        finally:
            pool.close()
    wall = time.perf_counter() - t0
    t = fuzz.tally(outcomes)
    print(table(t, args.examples, wall, args))
    if args.json:
        t["exit"] = {str(k): v for k, v in t["exit"].items()}
        t["outcomes"] = [{"where": o.where, "label": o.label, "must_refuse": o.must_refuse, "exit": o.exit,
                          "seconds": round(o.seconds, 4), "stderr": o.stderr[:500]} for o in outcomes]
        args.json.write_text(json.dumps(t, indent=1))
    return 1 if any(t[k] for k in fuzz.KINDS) else 0


if __name__ == "__main__":
    raise SystemExit(main())

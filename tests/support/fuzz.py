"""Seeded mutations of scenario files, one ``oceanreach check`` per mutated file, and a tally of
what came back.

Used by ``tests/scenarios/test_fuzz_scenarios.py`` (a few hundred cases, in-process) and by
``validation/fuzz_scenarios.py`` (thousands, each in a worker process that can be killed).

A case is a base scenario file (:func:`base`: a registered file as ``oceanreach show`` prints
it, the strait reduced so that its ocean-model run costs about a second) changed by
:func:`mutate`: one mutation, or two or three at places that do not overlap. The categories
(the first word of each part of the label, ``"nan vehicles[0].speed"``):

* value replacements, at a random leaf or, for about one in five, a random sub-tree (the label
  then ends in ``(sub-tree)``): ``zero`` (0), ``negative`` (-1, -0.5 or minus the value),
  ``nan``, ``inf``, ``-inf``, ``1e308``, ``-1e308``, ``9.2e18``, ``1e-300``, ``huge-int``
  (10**12), ``word`` ('fast'), ``empty-string`` (''), ``long-string`` ('x' * 5000), ``list``
  ([], [1, 2, 3], ['a'] or [[0.5, 0.5]]), ``dict`` (three nested mappings), ``null``,
  ``bool``;
* ``delete-key``: a key of any mapping removed;
* ``unknown-key``: a key no section has (``unknown_NNN``) added to any mapping;
* ``huge-grid``: ``domain.cells`` of [10**6, 10**6] or [100000, 100000] (the strait: a domain
  of those cells over its model's box, or ``flow.parameters.n`` = 100002);
* ``alias-bomb``: nine nested anchors each of nine aliases (9**9 leaves once expanded) as the
  value of a key; the case is then YAML text, not a document;
* ``deep-nesting``: a value nested 5000 deep (``[[[[...]]]]``), also as text.

``must_refuse`` is True when the schema should refuse the file whatever the key is:

* ``nan``, ``inf``, ``-inf``, ``1e308``, ``-1e308``, ``9.2e18`` replacing a number, or a
  mapping or list (no section of the schema takes such a number in their place);
* ``long-string`` anywhere;
* ``list`` or ``dict`` replacing a number;
* ``unknown-key`` anywhere (``flow.parameters`` included: an ocean-model configuration has
  named parameters);
* ``delete-key`` of a required key: ``name``, ``flow``, ``flow.kind``; ``vehicles[i]``'s
  ``name``, ``start``, ``goal``, ``speed``; ``flow.config`` of an ocean model, and its
  ``t_end`` and ``save_every`` (all configurations but philippines); ``domain`` when the flow
  has no grid of its own; ``domain.x``, ``domain.y``, and ``domain.cells`` without a
  ``resolution``; ``vehicles`` without formations; ``obstacles`` with
  ``planning.compare_blind: true``; ``obstacles[i]``'s ``name``, ``shape``, ``motion``, their
  ``kind``, a circle's ``radius``, a fixed or constant-velocity motion's ``position`` and the
  latter's ``velocity``;
* ``huge-grid``, and any value of 100000 or more as a cell count (``domain.cells[i]``,
  ``flow.parameters.n``);
* ``alias-bomb`` and ``deep-nesting``.

Everything else may be valid (0 for a release time, a negative offset, deleting an optional key,
null for an optional section): ``must_refuse`` is False and either exit code 0 or 2 is right.
"""

from __future__ import annotations

import contextlib
import copy
import io
import itertools
import math
import os
import signal
import time
import warnings
from dataclasses import dataclass

import yaml

from oceanreach.cli.main import main

BASES = ("double-gyre-kinematic", "strait-obstacles")

VALUES = ("zero", "negative", "nan", "inf", "-inf", "1e308", "-1e308", "9.2e18", "1e-300", "huge-int",
          "word", "empty-string", "long-string", "list", "dict", "null", "bool")
STRUCTURAL = ("delete-key", "unknown-key", "huge-grid", "alias-bomb", "deep-nesting")
CATEGORIES = VALUES + STRUCTURAL
TEXT_CATEGORIES = ("alias-bomb", "deep-nesting")

#: values no number of a scenario may take
_ABSURD = ("nan", "inf", "-inf", "1e308", "-1e308", "9.2e18")
#: cell counts from which a grid is huge (10**10 cells with the other side as large)
HUGE_CELLS = 100_000
_TOKEN = "FUZZ_PLACEHOLDER_VALUE"


# ---- the bases ------------------------------------------------------------------------------

def shown(name: str) -> str:
    """The registered scenario ``name`` as ``oceanreach show`` prints it."""
    out = io.StringIO()
    with contextlib.redirect_stdout(out):
        code = main(["show", name])
    if code != 0:
        raise RuntimeError(f"oceanreach show {name} exited {code}")
    return out.getvalue()


def base(name: str) -> dict:
    """The document fuzzed for ``name``: the registered file; for ``strait-obstacles`` the same
    keys with an ocean model of n = 12 cells per unit (132 × 12) run to t = 1 (snapshots every
    0.25), three vehicles released and three obstacles starting at t = 0.5, ``t_max`` 1."""
    doc = yaml.safe_load(shown(name))
    if name == "strait-obstacles":
        flow = doc["flow"]
        flow["parameters"]["n"] = 12
        flow["t_end"], flow["save_every"] = 1.0, 0.25
        doc["vehicles"] = doc["vehicles"][:3]
        for v in doc["vehicles"]:
            v["release"] = 0.5
        for o in doc["obstacles"]:
            o["motion"]["t0"] = 0.5
        doc["planning"]["t_max"] = 1.0
    return doc


def as_text(case) -> str:
    """A case as the text of a scenario file (a text mutation is already one)."""
    if isinstance(case, str):
        return case
    return yaml.safe_dump(case, sort_keys=False, allow_unicode=True, width=100)


# ---- mutations ------------------------------------------------------------------------------

def path_text(path) -> str:
    out = ""
    for p in path:
        out += f"[{p}]" if isinstance(p, int) else (f".{p}" if out else str(p))
    return out or "(top level)"


def _nodes(node, path=()):
    """``(path, value)`` of every node below the root."""
    items = node.items() if isinstance(node, dict) else enumerate(node) if isinstance(node, list) else ()
    for k, v in items:
        yield (*path, k), v
        yield from _nodes(v, (*path, k))


def _get(doc, path):
    for p in path:
        doc = doc[p]
    return doc


def _is_number(value) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _overlaps(path, taken) -> bool:
    """Whether ``path`` is one of ``taken``, inside one, or holds one."""
    return any(path[:len(t)] == t or t[:len(path)] == path for t in taken)


def _value(kind: str, old, rng):
    return {
        "zero": lambda: 0,
        "negative": lambda: rng.choice([-1, -0.5, -old if _is_number(old) and old else -1]),
        "nan": lambda: math.nan, "inf": lambda: math.inf, "-inf": lambda: -math.inf,
        "1e308": lambda: 1e308, "-1e308": lambda: -1e308, "9.2e18": lambda: 9.2e18,
        "1e-300": lambda: 1e-300, "huge-int": lambda: 10**12,
        "word": lambda: "fast", "empty-string": lambda: "", "long-string": lambda: "x" * 5000,
        "list": lambda: copy.deepcopy(rng.choice([[], [1, 2, 3], ["a"], [[0.5, 0.5]]])),
        "dict": lambda: {"a": {"b": {"c": 1}}}, "null": lambda: None,
        "bool": lambda: rng.choice([True, False]),
    }[kind]()


def _cell_count(path) -> bool:
    return (len(path) == 3 and path[:2] == ("domain", "cells")) or path == ("flow", "parameters", "n")


def _replace_refuses(kind: str, path, old, new) -> bool:
    if kind == "long-string":
        return True
    if kind in _ABSURD and (_is_number(old) or isinstance(old, dict | list)):
        return True
    if kind in ("list", "dict") and _is_number(old):
        return True
    return _cell_count(path) and _is_number(new) and not math.isnan(new) and abs(new) >= HUGE_CELLS


def required(doc: dict, path) -> bool:
    """Whether deleting the key at ``path`` leaves a file the schema must refuse."""
    flow = doc.get("flow") if isinstance(doc.get("flow"), dict) else {}
    kind = flow.get("kind")
    n = len(path)
    if n == 1:
        key = path[0]
        if key in ("name", "flow"):
            return True
        if key == "domain":
            return kind not in ("ocean-model", "file")
        if key == "vehicles":
            return not doc.get("formations")
        if key == "obstacles":
            planning = doc.get("planning")
            return isinstance(planning, dict) and planning.get("compare_blind") is True
        return False
    head, key = path[0], path[-1]
    if head == "flow" and n == 2:
        return key == "kind" or (kind == "ocean-model" and (
            key == "config" or (key in ("t_end", "save_every") and flow.get("config") != "philippines")))
    if head == "domain" and n == 2:
        domain = doc["domain"]
        if "lon" in domain or "lat" in domain:
            return False
        return key in ("x", "y") or (key == "cells" and "resolution" not in domain)
    if head == "vehicles" and n == 3:
        return key in ("name", "start", "goal", "speed")
    if head == "obstacles" and n == 3:
        return key in ("name", "shape", "motion")
    if head == "obstacles" and n == 4:
        parent = _get(doc, path[:-1])
        pkind = parent.get("kind")
        return key == "kind" or (path[2] == "shape" and pkind == "circle" and key == "radius") or (
            path[2] == "motion" and ((key == "position" and pkind in ("fixed", "constant-velocity"))
                                     or (key == "velocity" and pkind == "constant-velocity")))
    return False


def _replace(doc, rng, taken, kind):
    subtree = rng.random() < 0.2
    places = [(p, v) for p, v in _nodes(doc)
              if isinstance(v, dict | list) == subtree and not _overlaps(p, taken)]
    if not places:
        return None
    path, old = rng.choice(places)
    new = _value(kind, old, rng)
    _get(doc, path[:-1])[path[-1]] = new
    return (f"{kind} {path_text(path)}" + (" (sub-tree)" if subtree else ""),
            _replace_refuses(kind, path, old, new), path)


def _delete(doc, rng, taken):
    places = [p for p, _ in _nodes(doc) if not isinstance(p[-1], int) and not _overlaps(p, taken)]
    places = [p for p in places if isinstance(_get(doc, p[:-1]), dict)]
    if not places:
        return None
    path = rng.choice(places)
    refuses = required(doc, path)
    del _get(doc, path[:-1])[path[-1]]
    return f"delete-key {path_text(path)}", refuses, path


def _unknown(doc, rng, taken):
    places = [()] + [p for p, v in _nodes(doc) if isinstance(v, dict)]
    places = [p for p in places if not any(p[:len(t)] == t for t in taken)]
    path = rng.choice(places)
    key = f"unknown_{rng.randrange(1000):03d}"
    _get(doc, path)[key] = rng.choice([1, "on", [1, 2], {"a": 1}])
    return f"unknown-key {path_text((*path, key))}", True, (*path, key)


def _huge_grid(doc, rng, taken):
    side = rng.choice([10**6, HUGE_CELLS])
    if isinstance(doc.get("domain"), dict) and "cells" in doc["domain"]:
        path = ("domain", "cells")
        if _overlaps(path, taken):
            return None
        doc["domain"]["cells"] = [side, side]
        return f"huge-grid domain.cells = [{side}, {side}]", True, path
    if _overlaps(("domain",), taken) or _overlaps(("flow", "parameters", "n"), taken):
        return None
    if "domain" not in doc and rng.random() < 0.5:
        doc["domain"] = {"x": [0.0, 11.0], "y": [0.0, 1.0], "cells": [side, side]}
        return f"huge-grid domain = {{x: [0, 11], y: [0, 1], cells: [{side}, {side}]}}", True, ("domain",)
    params = doc.get("flow", {}).get("parameters") if isinstance(doc.get("flow"), dict) else None
    if not isinstance(params, dict):
        return None
    params["n"] = 100_002  # a multiple of 3: the strait's conduit is a whole number of cells
    return "huge-grid flow.parameters.n = 100002", True, ("flow", "parameters", "n")


def alias_bomb() -> str:
    """Nine anchors, each a list of nine aliases of the one before (9**9 leaves), flow style."""
    names = "abcdefghi"
    parts = ["&a [" + ", ".join(['"lol"'] * 9) + "]"]
    parts += [f"&{b} [" + ", ".join([f"*{a}"] * 9) + "]" for a, b in itertools.pairwise(names)]
    return "[" + ", ".join(parts) + "]"


def deep_nesting(depth: int = 5000) -> str:
    return "[" * depth + "0" + "]" * depth


def _text(doc, rng, taken, kind):
    places = [p for p, _ in _nodes(doc) if not _overlaps(p, taken)]
    if not places:
        return None
    path = rng.choice(places)
    _get(doc, path[:-1])[path[-1]] = _TOKEN
    text = as_text(doc)
    assert text.count(_TOKEN) == 1
    return (text.replace(_TOKEN, alias_bomb() if kind == "alias-bomb" else deep_nesting()),
            f"{kind} {path_text(path)}", True)


def _one(doc, rng, taken, kind):
    if kind in VALUES:
        return _replace(doc, rng, taken, kind)
    if kind == "delete-key":
        return _delete(doc, rng, taken)
    if kind == "unknown-key":
        return _unknown(doc, rng, taken)
    return _huge_grid(doc, rng, taken)


def mutate(doc: dict, rng):
    """``(case, label, must_refuse)``: ``doc`` (left unchanged) with one to three mutations drawn
    with ``rng`` (a :class:`random.Random`). ``case`` is a document, or YAML text for the text
    categories (which come last); ``label`` names each mutation and where, joined by ``" + "``.
    The categories and when ``must_refuse`` is True: see the module's docstring."""
    doc = copy.deepcopy(doc)
    count = rng.choices([1, 2, 3], weights=[6, 3, 1])[0]
    labels, refuse, taken = [], False, []
    while len(labels) < count:
        kind = rng.choice(CATEGORIES)
        if kind in TEXT_CATEGORIES:
            done = _text(doc, rng, taken, kind)
            if done is None:
                continue
            text, label, refuses = done
            return text, " + ".join([*labels, label]), refuse or refuses
        done = _one(doc, rng, taken, kind)
        if done is None:
            continue
        label, refuses, path = done
        labels.append(label)
        refuse = refuse or refuses
        taken.append(path)
    return doc, " + ".join(labels), refuse


def categories(label: str) -> list[str]:
    """The categories of a label (see :func:`mutate`)."""
    return [part.split(" ", 1)[0] for part in label.split(" + ")]


# ---- running one case -----------------------------------------------------------------------

class _Timeout(BaseException):
    """The case ran past its time limit (a BaseException: the CLI catches every Exception)."""


@dataclass(frozen=True, kw_only=True)
class Outcome:
    """What ``oceanreach check`` did with one case."""

    exit: int | str  # 0, 1, 2, or "hang"
    seconds: float
    stderr: str
    traceback: bool  # "Traceback" in stdout or stderr
    lines: int  # non-empty lines on stderr
    longest: int  # characters of the longest stderr line
    label: str = ""
    must_refuse: bool = False
    where: str = ""  # the base and seed, to rebuild the case

    @property
    def message(self) -> str:
        return self.stderr.strip().splitlines()[0] if self.stderr.strip() else ""


def outcome(exit, seconds, stdout, stderr, **case) -> Outcome:
    lines = [line for line in stderr.splitlines() if line.strip()]
    return Outcome(exit=exit, seconds=seconds, stderr=stderr,
                   traceback="Traceback" in stdout or "Traceback" in stderr, lines=len(lines),
                   longest=max((len(line) for line in lines), default=0), **case)


@contextlib.contextmanager
def _address_space(extra: float | None):
    """At most ``extra`` more bytes of address space (Linux), so that a case that would build
    something enormous fails with MemoryError instead of taking the machine; given back after."""
    try:
        import resource

        with open("/proc/self/statm") as f:
            used = int(f.read().split()[0]) * os.sysconf("SC_PAGE_SIZE")
    except (ImportError, OSError, ValueError):
        extra = None
    if extra is None:
        yield
        return
    before = resource.getrlimit(resource.RLIMIT_AS)
    limit = used + int(extra)
    if before[1] != resource.RLIM_INFINITY:
        limit = min(limit, before[1])
    resource.setrlimit(resource.RLIMIT_AS, (limit, before[1]))
    try:
        yield
    finally:
        resource.setrlimit(resource.RLIMIT_AS, before)


@contextlib.contextmanager
def _time_limit(seconds: float):
    """Raise :class:`_Timeout` after ``seconds`` (main thread only; compiled code runs on until it
    returns to Python, so callers also compare the elapsed time). The earlier handler and timer
    are put back."""
    armed = [True]

    def ring(signum, frame):
        if armed[0]:
            raise _Timeout

    try:
        before = signal.signal(signal.SIGALRM, ring)
    except ValueError:  # not the main thread: the elapsed time alone decides
        yield
        return
    t = time.monotonic()
    outer = signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        armed[0] = False
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, before)
        if outer[0] > 0:
            signal.setitimer(signal.ITIMER_REAL, max(outer[0] - (time.monotonic() - t), 1e-3), outer[1])


#: what the interpreter shows a command-line user (its default filters)
_HIDDEN = (DeprecationWarning, PendingDeprecationWarning, ImportWarning, ResourceWarning)


def run_case(text: str, tmp_path, time_limit: float = 20.0, *, memory: float | None = 4e9,
             label: str = "", must_refuse: bool = False, where: str = "") -> Outcome:
    """``main(["check", FILE])`` in this process on ``text`` written to ``tmp_path/case.yaml``.

    stdout and stderr are captured, warnings shown on stderr as the interpreter would show them
    to a command-line user. ``exit`` is ``"hang"`` when the case ran past ``time_limit``
    seconds (interrupted, or measured after the fact); ``memory`` bytes of address space more
    than the process holds are allowed (None: no limit).
    """
    path = tmp_path / "case.yaml"
    path.write_text(text, encoding="utf-8")
    out, err = io.StringIO(), io.StringIO()
    t = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("default")
        for category in _HIDDEN:
            warnings.simplefilter("ignore", category)
        try:
            with (_address_space(memory), _time_limit(time_limit), contextlib.redirect_stdout(out),
                  contextlib.redirect_stderr(err)):
                code = main(["check", str(path)])
        except _Timeout:
            code = "hang"
        except SystemExit as exc:  # not the CLI's way to end, but an exit code all the same
            code = exc.code if isinstance(exc.code, int) else 1
    seconds = time.perf_counter() - t
    if seconds > time_limit:
        code = "hang"
    stderr = err.getvalue() + "".join(
        warnings.formatwarning(w.message, w.category, w.filename, w.lineno, w.line) for w in caught)
    return outcome(code, seconds, out.getvalue(), stderr, label=label, must_refuse=must_refuse, where=where)


# ---- the tally ------------------------------------------------------------------------------

PREFIX = "oceanreach: error: "
LONGEST = 300

KINDS = ("exit_1", "hang", "traceback", "accepted", "message")
KIND_TEXT = {"exit_1": "exit 1 (failure)", "hang": "hangs", "traceback": "tracebacks",
             "accepted": "exit 0 where must_refuse", "message": "long or malformed messages"}


def message_problem(o: Outcome) -> str | None:
    """What is wrong with an exit-2 message, or None: one line, at most :data:`LONGEST`
    characters, starting with :data:`PREFIX`."""
    if o.exit != 2:
        return None
    if o.lines != 1:
        return f"{o.lines} lines"
    if o.longest > LONGEST:
        return f"{o.longest} characters"
    if not o.stderr.startswith(PREFIX):
        return f"does not start with {PREFIX!r}"
    return None


def failures(o: Outcome) -> list[str]:
    """The kinds (:data:`KINDS`) of failure of one outcome: [] when it is as it should be."""
    kinds = []
    if o.exit == 1:
        kinds.append("exit_1")
    if o.exit == "hang":
        kinds.append("hang")
    if o.traceback:
        kinds.append("traceback")
    if o.exit == 0 and o.must_refuse:
        kinds.append("accepted")
    if message_problem(o) is not None:
        kinds.append("message")
    return kinds


def _entry(o: Outcome) -> dict:
    return {"label": o.label, "where": o.where, "exit": o.exit, "seconds": round(o.seconds, 3),
            "message": o.message[:400], "problem": message_problem(o)}


def tally(outcomes) -> dict:
    """``{"cases", "exit": {2, 0, 1, "hang": counts}, "exit_1", "hang", "traceback", "accepted",
    "message": [entries]}``, an entry per failing outcome (label, where, exit, seconds, the
    first line of stderr, what is wrong with the message)."""
    out = {"cases": 0, "exit": {2: 0, 0: 0, 1: 0, "hang": 0}, **{k: [] for k in KINDS}}
    for o in outcomes:
        out["cases"] += 1
        out["exit"][o.exit] = out["exit"].get(o.exit, 0) + 1
        for kind in failures(o):
            out[kind].append(_entry(o))
    return out

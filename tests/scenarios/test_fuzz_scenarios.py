"""Fuzzed scenario files: whatever a file holds, ``oceanreach check`` says valid (exit 0) or
refuses it in one line (exit 2, ``oceanreach: error: ...``, at most 300 characters), never
exit 1, a traceback or a hang; and it refuses every file the schema must refuse whatever the
key (``must_refuse``, tests/support/fuzz.py). Thousands of cases: ``validation/fuzz_scenarios.py``.

200 seeded cases on each base (``double-gyre-kinematic``, and ``strait-obstacles`` on an ocean
model of 132 × 12 cells run to t = 1, cached in a folder of this module's), in this process.
"""

import copy
import random
import signal

import pytest
from hypothesis import Phase, given, settings
from hypothesis import strategies as st

from support import fuzz

#: cases per base
EXAMPLES = 200
#: seconds per case: a check of these bases takes milliseconds once the ocean model is cached
TIME_LIMIT = 20.0


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """The ocean-model runs of this module (the fuzzed parameters among them) in a folder of its own."""
    with pytest.MonkeyPatch.context() as mp:
        mp.setenv("OCEANREACH_CACHE", str(tmp_path_factory.mktemp("ocean-cache")))
        yield


@pytest.fixture(scope="module")
def bases():
    return {name: fuzz.base(name) for name in fuzz.BASES}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    return tmp_path_factory.mktemp("fuzz")


@pytest.mark.parametrize("name", fuzz.BASES)
def test_the_bases_are_valid(cache, bases, folder, name):
    for _ in range(2):  # the first builds the ocean model, the second reads it back
        o = fuzz.run_case(fuzz.as_text(bases[name]), folder, TIME_LIMIT)
        assert o.exit == 0 and not o.traceback and o.lines == 0, o.stderr


@pytest.mark.parametrize("name", fuzz.BASES)
# shrinking a seed gives another case, not a simpler one: the failing seed is reported as found
@settings(max_examples=EXAMPLES, deadline=None, derandomize=True, database=None, phases=[Phase.generate])
@given(seed=st.integers(0, 2**32 - 1))
def test_a_mutated_file_is_valid_or_refused_in_one_line(cache, bases, folder, name, seed):
    case, label, refuse = fuzz.mutate(bases[name], random.Random(seed))
    o = fuzz.run_case(fuzz.as_text(case), folder, TIME_LIMIT, label=label, must_refuse=refuse)
    context = (f"{name}, fuzz.mutate(base, random.Random({seed})): {label}; must_refuse {refuse}; "
               f"exit {o.exit} after {o.seconds:.2f} s; stderr: {o.stderr[:400]!r}")
    assert not o.traceback, context
    assert o.exit != "hang", context
    assert o.exit in (0, 2), context
    if o.exit == 2:
        assert fuzz.message_problem(o) is None, context
    if refuse:
        assert o.exit == 2, context


@pytest.mark.parametrize("name", fuzz.BASES)
def test_the_mutator_makes_every_category_and_leaves_its_input(bases, name):
    doc = bases[name]
    before = copy.deepcopy(doc)
    seen, refuse, subtree, texts = set(), set(), 0, 0
    for seed in range(300):
        case, label, must = fuzz.mutate(doc, random.Random(seed))
        seen.update(fuzz.categories(label))
        refuse.add(must)
        subtree += "(sub-tree)" in label
        texts += isinstance(case, str)
        assert set(fuzz.categories(label)) <= set(fuzz.CATEGORIES), label
        if any(c in fuzz.TEXT_CATEGORIES for c in fuzz.categories(label)):
            assert isinstance(case, str) and must, label
        if seed < 20:
            again = fuzz.mutate(doc, random.Random(seed))
            assert fuzz.as_text(again[0]) == fuzz.as_text(case) and again[1:] == (label, must)
    assert seen == set(fuzz.CATEGORIES)
    assert refuse == {True, False} and subtree > 0 and texts > 0
    assert doc == before


def test_the_required_keys_are_those_of_the_schema(bases):
    gyre, strait = bases["double-gyre-kinematic"], bases["strait-obstacles"]
    for path in [("name",), ("flow",), ("flow", "kind"), ("domain",), ("domain", "cells"),
                 ("vehicles", 0, "speed"), ("vehicles", 0, "goal")]:
        assert fuzz.required(gyre, path), path
    for path in [("units",), ("description",), ("planning",), ("vehicles", 0, "release"), ("flow", "A")]:
        assert not fuzz.required(gyre, path), path
    for path in [("flow", "config"), ("flow", "t_end"), ("obstacles",), ("obstacles", 1, "shape", "radius"),
                 ("obstacles", 0, "motion", "velocity")]:
        assert fuzz.required(strait, path), path
    for path in [("domain",), ("flow", "parameters"), ("obstacles", 0, "motion", "t0")]:
        assert not fuzz.required(strait, path), path


def test_outcomes_are_classified(cache, bases, folder):
    ok = "oceanreach: error: x.yaml: vehicles[0].speed = 0: must be greater than 0\n"
    outcomes = [
        fuzz.outcome(2, 0.1, "", ok),
        fuzz.outcome(0, 0.1, "x.yaml: valid", "", must_refuse=False),
        fuzz.outcome(0, 0.1, "x.yaml: valid", "", must_refuse=True),
        fuzz.outcome(1, 0.1, "", "oceanreach: failed: MemoryError: \n"),
        fuzz.outcome("hang", 20.5, "", ""),
        fuzz.outcome(2, 0.1, "", "Traceback (most recent call last):\n  ...\n" + ok),
        fuzz.outcome(2, 0.1, "", ok.replace("0: must", "0" * 300 + ": must")),
        fuzz.outcome(2, 0.1, "", "oceanreach: bad input\n"),
    ]
    t = fuzz.tally(outcomes)
    assert t["cases"] == 8 and t["exit"] == {2: 4, 0: 2, 1: 1, "hang": 1}
    assert [len(t[k]) for k in fuzz.KINDS] == [1, 1, 1, 1, 3]
    assert fuzz.message_problem(outcomes[5]) == "3 lines"
    assert fuzz.message_problem(outcomes[6]).endswith("characters")

    doc = copy.deepcopy(bases["double-gyre-kinematic"])
    doc["vehicles"][0]["speed"] = "fast"
    o = fuzz.run_case(fuzz.as_text(doc), folder, TIME_LIMIT, must_refuse=True)
    assert o.exit == 2 and o.lines == 1 and fuzz.failures(o) == [], o.stderr
    assert "vehicles[0].speed = 'fast'" in o.message


def test_the_time_limit_interrupts_and_is_given_back(cache, bases, folder):
    before = signal.getsignal(signal.SIGALRM)
    o = fuzz.run_case(fuzz.as_text(bases["strait-obstacles"]), folder, time_limit=1e-3)
    assert o.exit == "hang"
    assert signal.getsignal(signal.SIGALRM) is before
    assert signal.getitimer(signal.ITIMER_REAL) == (0.0, 0.0)

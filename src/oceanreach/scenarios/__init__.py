"""Scenarios: YAML files that describe a whole mission, validated, planned and written out.

>>> from oceanreach.scenarios import load, run
>>> spec, doc, base = load("double-gyre-kinematic", ["vehicles[0].speed=0.3"])
>>> summary = run(spec, "runs/demo", doc=doc)

Registered scenarios are the files in ``oceanreach/scenarios/files`` (:func:`names`,
:func:`text`); the schema is :mod:`oceanreach.scenarios.schema`.
"""

from oceanreach.scenarios.build import Problem, build
from oceanreach.scenarios.catalogue import apply_overrides, load, load_file, names, text
from oceanreach.scenarios.folders import OutputExists
from oceanreach.scenarios.run import run
from oceanreach.scenarios.schema import ScenarioError, Spec, validate

__all__ = ["OutputExists", "Problem", "ScenarioError", "Spec", "apply_overrides", "build", "load",
           "load_file", "names", "run", "text", "validate"]

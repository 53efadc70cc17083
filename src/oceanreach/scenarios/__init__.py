"""Registered, named scenarios: ``get(name).run(out, **overrides)``."""

from oceanreach.scenarios.registry import SCENARIOS, Scenario, get, register

# importing the modules registers their scenarios
from oceanreach.scenarios import double_gyre_kinematic, gyre_formation, strait_obstacles  # noqa: F401  isort: skip

__all__ = ["SCENARIOS", "Scenario", "get", "register"]

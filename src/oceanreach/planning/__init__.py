"""Routes: backtracking, plan() and plan_many(), open-loop re-simulation."""

from oceanreach.planning.backtrack import backtrack
from oceanreach.planning.plan import plan, plan_many
from oceanreach.planning.route import Route
from oceanreach.planning.simulate import miss_distance, simulate

__all__ = ["Route", "backtrack", "miss_distance", "plan", "plan_many", "simulate"]

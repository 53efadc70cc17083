"""oceanreach: time-optimal, obstacle-safe routes for ocean vehicles by level-set reachability.

>>> import oceanreach as orc
>>> grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(201, 101))
>>> flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=0.6283)
>>> route = orc.plan(flow, grid, start=(0.3, 0.3), goal=(1.7, 0.7), speed=0.2)
"""

from oceanreach import flows, obstacles
from oceanreach.errors import (
    FlowError,
    InvalidInput,
    ObstacleViolation,
    PlanningError,
    UnreachableGoal,
)
from oceanreach.grid import Grid
from oceanreach.levelset import ReachResult, Settings, reach
from oceanreach.planning import Route, plan, plan_many, simulate

__version__ = "0.1.0"

__all__ = [
    "FlowError", "Grid", "InvalidInput", "ObstacleViolation", "PlanningError", "ReachResult", "Route",
    "Settings", "UnreachableGoal", "__version__", "flows", "obstacles", "plan", "plan_many", "reach",
    "simulate",
]

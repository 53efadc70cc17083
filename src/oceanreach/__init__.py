"""oceanreach: time-optimal, obstacle-safe routes for ocean vehicles by level-set reachability.

>>> import oceanreach as orc
>>> grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(201, 101))
>>> flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=0.6283)
>>> route = orc.plan(flow, grid, start=(0.3, 0.3), goal=(1.7, 0.7), speed=0.2)

The names below are imported on first use (PEP 562), so that ``import oceanreach`` and the
command line's ``--help`` do not load Numba, SciPy and the compiled kernels.
"""

import importlib

from oceanreach.errors import (
    FlowError,
    InvalidInput,
    ObstacleViolation,
    PlanningError,
    UnreachableGoal,
)

__version__ = "0.1.0"

#: public name → the module that defines it
_LAZY = {
    "Grid": "oceanreach.grid",
    "ReachResult": "oceanreach.levelset", "Settings": "oceanreach.levelset", "reach": "oceanreach.levelset",
    "Route": "oceanreach.planning", "plan": "oceanreach.planning", "plan_many": "oceanreach.planning",
    "simulate": "oceanreach.planning",
}
_SUBPACKAGES = {"flows", "obstacles"}

__all__ = [
    "FlowError", "Grid", "InvalidInput", "ObstacleViolation", "PlanningError", "ReachResult", "Route",
    "Settings", "UnreachableGoal", "__version__", "flows", "obstacles", "plan", "plan_many", "reach",
    "simulate",
]


def __getattr__(name: str):
    if name in _LAZY:
        value = getattr(importlib.import_module(_LAZY[name]), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f"oceanreach.{name}")
    else:
        try:  # any other subpackage, e.g. oceanreach.planning.fly
            value = importlib.import_module(f"oceanreach.{name}")
        except ModuleNotFoundError as exc:
            if exc.name != f"oceanreach.{name}":
                raise
            raise AttributeError(f"module 'oceanreach' has no attribute {name!r}") from None
    globals()[name] = value
    return value


def __dir__():
    return sorted(set(globals()) | set(__all__))

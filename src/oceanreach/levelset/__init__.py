"""The forward reachability front: schemes, fractional steps, narrow band."""

from oceanreach.levelset.result import ReachResult
from oceanreach.levelset.schemes import ENO2, EULER, GODUNOV1, MC, RK2, RK3, WENO5
from oceanreach.levelset.settings import PRESETS, Settings
from oceanreach.levelset.solver import reach
from oceanreach.levelset.start import StartFront

__all__ = [
    "ENO2", "EULER", "GODUNOV1", "MC", "PRESETS", "RK2", "RK3", "WENO5",
    "ReachResult", "Settings", "StartFront", "reach",
]

"""Formation control (Section 4): score functions, the pattern optimisation and Algorithm 1.

>>> from oceanreach.formation import RegularPolygon, plan_formation
>>> group = plan_formation(flow, grid, leader_start=(0.2, 0.2), leader_goal=(0.8, 0.8),
...                        followers=[(0.25, 0.2), (0.225, 0.243)], speed=20.0, N=11,
...                        score=RegularPolygon(1.0, 0.0), d_max=0.15)
>>> group.gamma_mean, group.routes
"""

from oceanreach.formation.control import FormationInfeasible, FormationResult, Optimisation, plan_formation
from oceanreach.formation.local import local_formation
from oceanreach.formation.scores import FixedOffsets, RegularPolygon, gamma_angle, gamma_side
from oceanreach.formation.search import SearchResult, search

__all__ = [
    "FixedOffsets", "FormationInfeasible", "FormationResult", "Optimisation", "RegularPolygon",
    "SearchResult", "gamma_angle", "gamma_side", "local_formation", "plan_formation", "search",
]

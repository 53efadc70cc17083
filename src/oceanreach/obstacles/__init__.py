"""Forbidden regions and moving obstacles (Section 3, Eq. 9–11).

>>> from oceanreach.obstacles import Circle, ConstantVelocity, Obstacle
>>> ship = Obstacle(Circle(0.15), ConstantVelocity((5.0, 0.5), (-0.88, 0.0), t0=6.0), "ship")
>>> routes = orc.plan_many(flow, grid, start=(1, 1/3), goals=goals, speed=0.2, t0=6.0,
...                        obstacles=[ship])
"""

from oceanreach.obstacles.motions import ConstantVelocity, Fixed, Motion, Path, Patrol, Timetable
from oceanreach.obstacles.obstacle import Clearance, Obstacle, circle
from oceanreach.obstacles.shapes import Circle, Ellipse, Polygon, Shape

__all__ = [
    "Circle", "Clearance", "ConstantVelocity", "Ellipse", "Fixed", "Motion", "Obstacle", "Path",
    "Patrol", "Polygon", "Shape", "Timetable", "circle",
]

"""Flows: the one interface :class:`Flow` and its implementations."""

from oceanreach.flows.analytic import FunctionFlow, KinematicDoubleGyre, RigidRotation, Uniform
from oceanreach.flows.base import Flow

__all__ = ["Flow", "FunctionFlow", "GriddedFlow", "KinematicDoubleGyre", "RigidRotation", "Uniform"]


def __getattr__(name):
    # GriddedFlow pulls in xarray; import it only when asked for.
    if name == "GriddedFlow":
        from oceanreach.flows.gridded import GriddedFlow

        return GriddedFlow
    raise AttributeError(name)

"""The embedded finite-volume ocean model: 2-D incompressible Navier–Stokes, Eq. (23).

A uniform C-grid (u on x-faces, v on y-faces, p at cell centres) with an optional land mask;
TVD (MC) advection, central diffusion, beta-plane Coriolis and wind forcing; a semi-implicit
incremental projection with matrices factorised once.

>>> import oceanreach.ocean as ocean
>>> ds = ocean.cavity(re=100.0, n=32).run(20.0, save_every=5.0)
"""

from oceanreach.ocean.boundaries import Boundaries, Boundary
from oceanreach.ocean.cache import cached_run
from oceanreach.ocean.configs import cavity, channel, double_gyre, strait
from oceanreach.ocean.model import OceanModel
from oceanreach.ocean.output import read_netcdf, to_flow, write_netcdf
from oceanreach.ocean.parameters import Numerics, Physics
from oceanreach.ocean.philippines import PhilippinesSetup, philippines, philippines_currents
from oceanreach.ocean.projection import divergence
from oceanreach.ocean.stepper import State, Stepper
from oceanreach.ocean.strait import StraitModel, StraitSetup, reattachment_lengths
from oceanreach.ocean.timestep import stable_dt

__all__ = [
    "Boundaries", "Boundary", "Numerics", "OceanModel", "PhilippinesSetup", "Physics", "State", "Stepper",
    "StraitModel", "StraitSetup", "cached_run", "cavity", "channel", "divergence", "double_gyre",
    "philippines", "philippines_currents", "read_netcdf",
    "reattachment_lengths", "stable_dt", "strait", "to_flow", "write_netcdf",
]

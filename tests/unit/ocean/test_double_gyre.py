"""Smoke test of the wind-driven double gyre (Section 5.1): Coriolis and wind in a full run.

Not a validation (no published numbers are reproduced): the run stays finite and
divergence-free, and the circulation has the shape the paper describes, an eastward jet at
mid-basin between westward return flows of the two gyres.
"""

import numpy as np

from oceanreach.ocean import double_gyre


def test_double_gyre_spins_up_an_eastward_jet():
    model = double_gyre(32)
    assert model.dt == 1e-4 and model.physics.beta == 1e3
    ds = model.run(0.5, save_every=0.25)
    assert np.isfinite(ds.u).all() and np.isfinite(ds.v).all()
    # round-off bound 1e-10 U / h with U ~ 60 here; measured 4e-13
    assert float(ds.div_max.max()) < 1e-10 * 60 * 32
    u = ds.u.isel(time=-1)
    jet = float(u.sel(y=0.5, method="nearest").mean())
    south = float(u.sel(y=0.25, method="nearest").mean())
    north = float(u.sel(y=0.75, method="nearest").mean())
    assert jet > 10.0 and south < 0.0 and north < 0.0, (jet, south, north)

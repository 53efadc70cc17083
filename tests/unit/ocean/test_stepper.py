"""The step is pure and reuses the factorisations made once at construction."""

import numpy as np
import scipy.sparse.linalg as spla

from oceanreach.ocean import cavity


def test_matrices_are_factorised_once(monkeypatch):
    calls = {"splu": 0}

    def counting(name, fn):
        def wrapper(*args, **kwargs):
            calls[name] += 1
            return fn(*args, **kwargs)
        return wrapper

    monkeypatch.setattr(spla, "splu", counting("splu", spla.splu))
    model = cavity(100.0, 12)
    model.run(20 * model.dt)
    assert model.state.step == 20
    assert calls == {"splu": 3}  # Helmholtz for u and v, Poisson for p


def test_advance_is_pure():
    model = cavity(100.0, 8)
    s0 = model.stepper.advance(model.state)
    u0, v0, p0 = s0.u.copy(), s0.v.copy(), s0.p.copy()
    s1 = model.stepper.advance(s0)
    s1_again = model.stepper.advance(s0)
    np.testing.assert_array_equal(s0.u, u0)
    np.testing.assert_array_equal(s0.v, v0)
    np.testing.assert_array_equal(s0.p, p0)
    np.testing.assert_array_equal(s1.u, s1_again.u)
    assert s1.step == 2 and s1.t == 2 * model.dt

"""The analytic flows' samplers at fixed points agree with their velocity."""

import numpy as np

import oceanreach as orc


def test_double_gyre_sampler_is_its_velocity():
    flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)
    rng = np.random.default_rng(0)
    x, y = rng.uniform(0, 2, (1, 40)), rng.uniform(0, 1, (30, 1))  # a grid: a row and a column
    at, at_v = flow.sampler(x, y), flow.sampler(x, y, ("v",))
    for t in (0.0, 1.3, 7.7):
        u, v = flow.velocity(x, y, t)
        su, sv = at(t)
        assert su.shape == sv.shape == (30, 40)
        # the same formula with its factors grouped otherwise: round-off only (|V| ≤ 0.5)
        np.testing.assert_allclose(su, u, rtol=0, atol=1e-15)
        np.testing.assert_allclose(sv, v, rtol=0, atol=1e-15)
        np.testing.assert_array_equal(at_v(t)[0], sv)


def test_default_sampler_follows_velocity():
    flow = orc.flows.FunctionFlow(lambda x, y, t: (x * t + 0 * y, y - t + 0 * x))
    x, y = np.linspace(0, 1, 5)[None, :], np.linspace(0, 2, 3)[:, None]
    (v,) = flow.sampler(x, y, ("v",))(2.0)
    np.testing.assert_array_equal(v, np.broadcast_to(y - 2.0, (3, 5)))


def test_unknown_component_is_named():
    import pytest

    from oceanreach.errors import InvalidInput

    flow = orc.flows.Uniform(u=0.1, v=0.0)
    with pytest.raises(InvalidInput, match=r"components = \('w',\): need a tuple of 'u' and 'v'"):
        flow.sampler(0.0, 0.0, ("w",))

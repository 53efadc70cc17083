"""Solves in the same flow on the same grid share the flow's face samples, and only then."""

import numpy as np
import pytest
import xarray as xr

import oceanreach as orc


def _flow():
    t = np.linspace(0.0, 12.0, 25)
    x = np.linspace(0.0, 2.0, 21)
    y = np.linspace(0.0, 1.0, 11)
    tt, yy, xx = np.meshgrid(t, y, x, indexing="ij")
    ds = xr.Dataset({"u": (("time", "y", "x"), 0.05 * np.cos(yy + 0.3 * tt)),
                     "v": (("time", "y", "x"), 0.03 * np.sin(xx - 0.2 * tt))},
                    coords={"time": t, "y": y, "x": x})
    return orc.flows.GriddedFlow(ds)


def test_second_solve_reuses_the_samples_and_gives_the_same_answer():
    flow = _flow()
    grid = orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(60, 30))
    kw = dict(start=(0.3, 0.4), speed=0.2, goals=[(1.5, 0.6)])
    first = orc.reach(flow, grid, **kw)
    second = orc.reach(flow, grid, **kw)
    assert first.stats["flow_samples"] > 0 and first.stats["flow_samples_shared"] == 0
    assert second.stats["flow_samples"] == 0
    assert second.stats["flow_samples_shared"] == first.stats["flow_samples"]
    np.testing.assert_array_equal(first.arrival, second.arrival)
    # another land mask is another set of faces: sampled afresh
    land = np.zeros((30, 60), dtype=bool)
    land[20:25, 40:45] = True
    third = orc.reach(flow, orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(60, 30), land=land), **kw)
    assert third.stats["flow_samples_shared"] == 0 and third.stats["flow_samples"] > 0
    # and another flow object with the same data too
    fourth = orc.reach(_flow(), grid, **kw)
    assert fourth.stats["flow_samples_shared"] == 0
    np.testing.assert_array_equal(fourth.arrival, first.arrival)


def test_the_shared_store_keeps_to_its_size(monkeypatch):
    import gc

    from oceanreach.levelset import sampling

    grid = orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(60, 30))
    # a whole-grid sample (the solve's first) holds the faces of the 60 × 30 cells
    one = 8 * (30 * 61 + 31 * 60)
    monkeypatch.setattr(sampling, "SHARED_BYTES", 5 * one)
    sampling.clear_shared()
    flow = _flow()
    res = orc.reach(flow, grid, start=(0.3, 0.4), speed=0.2, goals=[(1.5, 0.6)])
    table = sampling._SHARED[flow]
    sizes = [u.nbytes + v.nbytes for _, u, v, _ in table.values()]
    assert table.nbytes == sum(sizes) <= 5 * one
    assert len(table) < res.stats["flow_samples"]  # some went out ...
    assert table.nbytes + max(sizes) > 5 * one  # ... only as many as had to
    del flow, table, res  # (the result refers to its flow)
    gc.collect()  # a flow gone takes its samples with it, and the next solve may fill the store
    assert not sampling._SHARED
    again = _flow()
    orc.reach(again, grid, start=(0.3, 0.4), speed=0.2, goals=[(1.5, 0.6)])
    assert 5 * one - max(sizes) < sampling._SHARED[again].nbytes <= 5 * one


def _gyre():
    return orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=2 * np.pi / 10)


@pytest.mark.parametrize("flow_of", [_flow, _gyre], ids=["gridded: faces near the band", "analytic: a box"])
def test_samples_near_the_band_are_taken_again_when_it_outgrows_them(flow_of):
    """After the first (whole-grid) sample a sample covers the faces within a margin of the band
    (a gridded flow) or the band's box and a margin (a flow evaluated row by column); a band
    rebuilt outside a slot's region has that slot sampled again. The answer is the one of
    samples of the whole grid, bit for bit."""
    from oceanreach.levelset import sampling

    grid = orc.Grid(x=(0.0, 2.0), y=(0.0, 1.0), shape=(120, 60))
    kw = dict(start=(0.3, 0.4), speed=0.2, goals=[(1.5, 0.6)])
    sampling.clear_shared()
    near = orc.reach(flow_of(), grid, **kw)
    sampling.clear_shared()
    with pytest.MonkeyPatch.context() as mp:  # regions tight around the band: often outgrown
        mp.setattr(sampling, "MARGIN", 1)
        mp.setattr(sampling, "SNAP", 1)
        tight = orc.reach(flow_of(), grid, **kw)
    sampling.clear_shared()
    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(sampling.FlowSampler, "_region", lambda self: self._full)
        whole = orc.reach(flow_of(), grid, **kw)
    assert whole.stats["flow_resamples"] == 0
    assert tight.stats["flow_resamples"] > 0
    for res in (near, tight):
        np.testing.assert_array_equal(res.arrival, whole.arrival)
        assert res.goal_times == whole.goal_times

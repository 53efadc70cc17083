"""What a notebook shows of the results: short reprs, and the tables and datasets behind them."""

import numpy as np

import oceanreach as orc
from oceanreach.formation.control import FormationResult


def _gyre():
    grid = orc.Grid(x=(0, 2), y=(0, 1), shape=(101, 51))
    flow = orc.flows.KinematicDoubleGyre(A=0.1, eps=0.25, omega=0.6283)
    return flow, grid


def test_reach_result_repr_is_one_short_line_and_to_xarray_holds_the_field():
    flow, grid = _gyre()
    res = orc.reach(flow, grid, start=(0.3, 0.3), goals=[(1.7, 0.7)], speed=0.2)
    text = repr(res)
    assert "\n" not in text and len(text) < 250 and text.startswith("ReachResult(101×51 cells")
    assert f"goal times [{res.goal_times[0]:.6g}]" in text
    ds = res.to_xarray()
    np.testing.assert_array_equal(ds["arrival_time"].isel(solve=0).values, res.arrival)
    assert ds.attrs["Conventions"] == "CF-1.8"


def test_route_to_dataframe():
    flow, grid = _gyre()
    route = orc.plan(flow, grid, start=(0.3, 0.3), goal=(1.7, 0.7), speed=0.2)
    df = route.to_dataframe()
    assert list(df.columns) == ["t", "x", "y", "heading", "speed"] and len(df) == route.t.size
    np.testing.assert_array_equal(df[["x", "y"]].to_numpy(), route.xy)
    assert len(repr(route)) < 200


def test_formation_result_repr_and_dataframe():
    flow, grid = _gyre()
    leader = orc.plan(flow, grid, start=(0.3, 0.3), goal=(1.7, 0.7), speed=0.2)
    t = np.linspace(0.0, 1.0, 5)
    sides = np.column_stack([np.full(5, 0.1), np.linspace(0.1, 0.2, 5), np.full(5, 0.15)])
    res = FormationResult(leader=leader, followers=[leader, leader], optimisations=[], score=None, t=t,
                          gamma=np.linspace(0.0, 0.4, 5), sides=sides)
    assert repr(res) == ("FormationResult(3 vehicles, 0 optimisations, γ mean 0.2 max 0.4, sides 0.1–0.2, "
                         "0 events)")
    df = res.to_dataframe()
    assert list(df.columns) == ["gamma", "side_1", "side_2", "side_3"] and df.index.name == "t"
    np.testing.assert_array_equal(df["side_2"].to_numpy(), sides[:, 1])
    html = res._repr_html_()
    assert html.startswith("<table>") and "mean 0.2, max 0.4" in html and "0.1 to 0.2" in html


def test_notebooks_show_html_tables_of_the_results():
    flow, grid = _gyre()
    res = orc.reach(flow, grid, start=(0.3, 0.3), goals=[(1.7, 0.7)], speed=0.2)
    html = res._repr_html_()
    assert html.startswith("<table>") and "101 × 51 cells" in html
    assert f"arrives at {res.goal_times[0]:.6g}" in html
    route = orc.plan(flow, grid, start=(0.3, 0.3), goal=(1.7, 0.7), speed=0.2, name="<glider>")
    html = route._repr_html_()
    assert "Route &#x27;&lt;glider&gt;&#x27;" in html and f"{route.arrival_time:.6g}" in html
    assert "miss distance" in html

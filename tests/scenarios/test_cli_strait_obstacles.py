"""``strait-obstacles`` end to end on a coarse strait (264 × 24, vehicles released at t = 2):
both solves, routes with and without the obstacles, clearances, figure and animation."""

import csv
import json

import pytest

from oceanreach.cli.main import main


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("strait") / "out"
    cache = tmp_path_factory.mktemp("cache")
    mp = pytest.MonkeyPatch()
    mp.setenv("OCEANREACH_CACHE", str(cache))
    try:
        code = main(["run", "strait-obstacles", "--out", str(out), "--quiet", "--set", "n=24",
                     "--set", "vehicles[*].release=2.0", "--set", "t_max=5.0", "--set", "t_end=5.0",
                     "--set", "simulate=false", "--set", "frames=4"])
    finally:
        mp.undo()
    return code, out


def test_outputs(run):
    code, out = run
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "strait-obstacles"
    assert [o["name"] for o in summary["obstacles"]] == ["top", "middle", "bottom"]
    assert summary["obstacles"][1]["velocity"] == [-0.88, 0.0]
    reached = {c["vehicle"] for c in summary["comparison"]}
    assert "vehicle-1" in reached and len(reached) + len(summary["unreached"]) == 9
    with (out / "routes.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    names = {r["vehicle"] for r in rows}
    assert names == reached | {n + "-blind" for n in reached}
    assert (out / "routes.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (out / "routes.gif").read_bytes()[:6] in (b"GIF89a", b"GIF87a")
    assert not list(out.glob(".*")) and not list(out.parent.glob(".*"))  # nothing temporary left


def test_avoiding_routes_keep_clear_and_are_not_faster(run):
    _, out = run
    summary = json.loads((out / "summary.json").read_text())
    h = 1.0 / 24
    for v in summary["vehicles"]:
        assert min(c["clearance"] for c in v["clearances"]) > -0.1 * h
    for c in summary["comparison"]:
        # never shorter than the blind route, beyond the solver's resolution (a tenth of a
        # cell crossed at the fastest current, about 1.5)
        assert c["delay"] > -0.1 * h / 1.5
    # vehicle 1 reaches its goal long before any obstacle comes near: the same route
    first = next(c for c in summary["comparison"] if c["vehicle"] == "vehicle-1")
    assert abs(first["delay"]) < 1e-6 and first["blind_enters"] == []

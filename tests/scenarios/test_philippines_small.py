"""The registered Philippine scenarios on a coarse setting: the synthetic ocean on the GSHHG
coastline, the planner on a lon/lat domain, patrols, formations and lon/lat outputs."""

import json

import pytest
import xarray as xr

from oceanreach.cli.main import main
from support.cf import cf_verdict

COARSE = ["--set", "domain.resolution=15 km",
          "--set", "flow.parameters={resolution: 25000.0, spinup: 172800.0}",
          "--set", "flow.t_end=5 days", "--set", "flow.save_every=3 h", "--set", "t_max=4.9 days",
          "--set", "max_step=30 min", "--set", "outputs.animation=false"]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("OCEANREACH_CACHE", str(tmp_path_factory.mktemp("cache")))
    yield
    mp.undo()


def test_glider_avoids_the_patrols_and_stays_off_land(cache, tmp_path):
    out = tmp_path / "glider"
    code = main(["run", "philippines-glider", "--out", str(out), "--quiet", *COARSE,
                 "--set", "vehicles[*].speed=54 cm/s",
                 "--set", "vehicles[0].goal=9°20'N 127°10'E", "--set", "vehicles[1].goal=10°30'N 127°20'E"])
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert {v["name"] for v in s["vehicles"]} == {"glider", "glider-b"}
    for v in s["vehicles"]:  # clear of both patrols at every time (a tenth of a cell of slack)
        assert min(c["clearance"] for c in v["clearances"]) > -0.1 * 15e3
    for r in s["geographic"]["routes"]:  # off the full-resolution shorelines, planned on them
        assert r["on_land_m"] == 0.0
    assert s["geographic"]["coastline"]["checked_against"] == "f"
    for v in s["vehicles"]:  # flown at their speed
        assert v["flight"]["max_speed_ratio"] <= 1.05
    for c in s["comparison"]:
        assert c["delay"] > -0.05 * 86400  # avoiding is never faster, beyond the solver's error
    assert all((out / name).exists() for name in ("routes.geojson", "points.geojson", "routes.gpx",
                                                  "routes.kml"))
    assert (out / "routes.png").read_bytes()[:4] == b"\x89PNG"


def test_two_groups_keep_their_triangles(cache, tmp_path):
    out = tmp_path / "formation"
    code = main(["run", "philippines-formation", "--out", str(out), "--quiet", *COARSE,
                 "--set", "formations[*].N=3", "--set", "formations[*].leader.speed=54 cm/s",
                 "--set", "formations[0].leader.goal=9°40'N 127°20'E",
                 "--set", "formations[1].leader.goal=15°40'N 124°40'E",
                 "--set", "formations[*].d_max=40 km"])
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    assert [f["name"] for f in s["formations"]] == ["south", "north"]
    assert [v["name"] for v in s["vehicles"]][:3] == ["south/leader", "south/follower-1", "south/follower-2"]
    for f in s["formations"]:
        assert f["infeasible"] == [] and 0.0 <= f["gamma_mean"] <= f["gamma_max"] <= 1.0
        for o in f["optimisations"]:
            pts = [o["leader"], *o["followers"]]
            d = [((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5
                 for i, a in enumerate(pts) for b in pts[i + 1:]]
            assert max(d) <= 40e3
    assert all(r["on_land_m"] == 0.0 for r in s["geographic"]["routes"])
    assert all("times_go_back_at" not in v["flight"] for v in s["vehicles"])  # every route flown forward
    assert (out / "formation-south.png").exists() and (out / "formation-north.png").exists()
    with xr.open_dataset(out / "formations.nc", decode_times=False) as ds:
        assert ds["f1_time"].attrs["calendar"] == "standard" and ds["f1_sides"].dims == ("f1_side", "f1_time")
    assert cf_verdict(out / "formations.nc") == {"errors": [], "warnings": []}

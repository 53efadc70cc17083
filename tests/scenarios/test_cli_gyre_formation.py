"""``gyre-triangle`` / ``gyre-square`` end to end on a coarse planning grid."""

import csv
import json

import pytest

from oceanreach.cli.main import main
from support.cf import cf_verdict


@pytest.fixture(scope="module", params=["gyre-triangle", "gyre-square"])
def run(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param) / "out"
    mp = pytest.MonkeyPatch()
    mp.setenv("OCEANREACH_CACHE", str(tmp_path_factory.mktemp("cache")))
    try:
        code = main(["run", request.param, "--out", str(out), "--quiet", "--set", "domain.cells=[64, 64]",
                     "--set", "N=3"])
    finally:
        mp.undo()
    return request.param, code, out


def test_outputs(run):
    name, code, out = run
    assert code == 0
    s = json.loads((out / "summary.json").read_text())
    (f,) = s["formations"]
    m = 3 if name == "gyre-triangle" else 4
    group = name.split("-")[1]
    assert [v["name"] for v in s["vehicles"]] == [f"{group}/leader"] + [f"{group}/follower-{k}"
                                                                        for k in range(1, m)]
    assert f["vehicles"] == [v["name"] for v in s["vehicles"]]
    assert f["baseline"]["gamma_mean"] >= 0.0
    assert len(f["optimisations"]) == 3 and f["infeasible"] == []
    assert 0.0 <= f["gamma_mean"] <= f["gamma_max"] <= 1.0
    for o in f["optimisations"]:  # every pair within d_max at the optimisation times
        pts = [o["leader"], *o["followers"]]
        d = [((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5 for i, a in enumerate(pts) for b in pts[i + 1:]]
        assert max(d) <= 0.15
    with (out / "routes.csv").open() as fh:
        rows = list(csv.DictReader(fh))
    assert rows[0]["vehicle"] == f"{group}/leader"
    assert (out / "formation.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert cf_verdict(out / "formations.nc") == {"errors": [], "warnings": []}

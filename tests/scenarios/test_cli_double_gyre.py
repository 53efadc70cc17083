"""The command line on the benchmark scenario, on a small grid: outputs, exit codes, no
overwriting, redrawing."""

import csv
import json

import numpy as np
import pytest
import xarray as xr

from oceanreach.cli.main import main
from oceanreach.io.outputs import read_fronts
from support.cf import cf_verdict

SMALL = ["--set", "domain.cells=[81, 41]"]


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run") / "demo"
    code = main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", *SMALL])
    return code, out


def test_run_writes_summary_routes_and_figure(run):
    code, out = run
    assert code == 0
    summary = json.loads((out / "summary.json").read_text())
    assert summary["scenario"] == "double-gyre-kinematic"
    assert set(summary["units"]) >= {"length", "time", "speed", "heading"}
    (vehicle,) = summary["vehicles"]
    for key in ("name", "start", "goal", "speed", "t0", "arrival_time", "duration", "length"):
        assert key in vehicle
    assert vehicle["start"] == [0.3, 0.3] and vehicle["goal"] == [1.7, 0.7]
    assert vehicle["duration"] == pytest.approx(vehicle["arrival_time"] - vehicle["t0"], abs=1e-15)
    with (out / "routes.csv").open() as fh:
        rows = list(csv.reader(fh))
    assert rows[0] == ["vehicle", "t", "x", "y", "heading", "speed"]
    assert float(rows[1][1]) == 0.0 and float(rows[-1][1]) == pytest.approx(vehicle["arrival_time"])
    assert (out / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.parent.glob(".*"))  # no temporary file or folder left behind


def test_netcdf_arrival_time_and_fronts(run):
    _, out = run
    with xr.open_dataset(out / "reach.nc") as ds:
        ds = ds.load()
    assert ds.attrs["Conventions"] == "CF-1.8"
    T = ds["arrival_time"].isel(solve=0)
    assert T.dims == ("y", "x") and T.shape == (41, 81) and ds["arrival_time"].attrs["units"]
    assert ds["front_geometry"].attrs["geometry_type"] == "line"
    summary = json.loads((out / "summary.json").read_text())
    arrival = summary["vehicles"][0]["front_arrival_time"]
    fronts = read_fronts(ds)
    assert len(fronts) == 6 and fronts[-1]["t"] == pytest.approx(arrival)
    x, y = ds["x"].values, ds["y"].values
    # cells the front had not reached when the solve stopped count as t_end + 1 (ReachResult.fronts)
    a = np.where(np.isnan(T.values), float(ds["t_end"][0]) + 1.0, T.values)
    for f in fronts:
        # contour nodes lie on the lines between cell centres, where the bilinear interpolant
        # of T is the linear one contourpy used: T there is the front's time to round-off
        pts = np.vstack(f["lines"])
        got = _bilinear(x, y, a, pts)
        assert np.max(np.abs(got - f["t"])) < 1e-9 * max(1.0, f["t"])


def test_reach_nc_passes_the_cf_checker(run):
    _, out = run
    assert cf_verdict(out / "reach.nc") == {"errors": [], "warnings": []}
    summary = json.loads((out / "summary.json").read_text())
    with xr.open_dataset(out / "reach.nc") as ds:
        assert ds["arrival_time"].attrs["units"] == "1" and ds["x"].attrs["units"] == "1"
        assert ds["solve_name"].values.tolist() == list(summary["solver"])


def _bilinear(x, y, a, pts):
    i = np.clip(np.searchsorted(x, pts[:, 0]) - 1, 0, x.size - 2)
    j = np.clip(np.searchsorted(y, pts[:, 1]) - 1, 0, y.size - 2)
    fx = (pts[:, 0] - x[i]) / (x[i + 1] - x[i])
    fy = (pts[:, 1] - y[j]) / (y[j + 1] - y[j])
    out = np.empty(len(pts))
    for k in range(len(pts)):  # on a grid line one weight is 0: skip its (possibly NaN) corners
        w = [((1 - fx[k]) * (1 - fy[k]), j[k], i[k]), (fx[k] * (1 - fy[k]), j[k], i[k] + 1),
             ((1 - fx[k]) * fy[k], j[k] + 1, i[k]), (fx[k] * fy[k], j[k] + 1, i[k] + 1)]
        out[k] = sum(wk * a[jj, ii] for wk, jj, ii in w if wk > 1e-12)
    return out


def test_scenario_as_run_runs_back(run, tmp_path):
    _, out = run
    again = tmp_path / "again"
    assert main(["run", str(out / "scenario.yaml"), "--out", str(again), "--quiet"]) == 0
    a = json.loads((out / "summary.json").read_text())
    b = json.loads((again / "summary.json").read_text())
    assert a["vehicles"] == b["vehicles"]  # the same route, to the last digit
    assert (again / "scenario.yaml").read_text() == (out / "scenario.yaml").read_text()


def test_never_overwrites_unless_forced(run, capsys):
    _, out = run
    before = (out / "summary.json").read_text()
    assert main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", *SMALL]) == 2
    err = capsys.readouterr().err
    assert "holds an earlier result; use --force" in err and err.count("\n") == 1
    assert (out / "summary.json").read_text() == before
    assert main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", "--force", *SMALL,
                 "--set", "vehicles[0].speed=0.25"]) == 0
    assert json.loads((out / "summary.json").read_text())["vehicles"][0]["speed"] == 0.25
    assert not list(out.parent.glob(".*"))


def test_a_failed_run_leaves_nothing(tmp_path, monkeypatch, capsys):
    import oceanreach.scenarios.figures as figures

    def broken(*args, **kwargs):
        raise RuntimeError("disk full")

    monkeypatch.setattr(figures, "draw", broken)
    out = tmp_path / "failed"
    assert main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", *SMALL]) == 1
    assert "failed: RuntimeError: disk full" in capsys.readouterr().err
    assert list(tmp_path.iterdir()) == []  # neither the folder nor a hidden partial one


def test_plot_redraws_from_the_files(run, tmp_path):
    _, out = run
    copy = tmp_path / "copy"
    copy.mkdir()
    for name in ("scenario.yaml", "summary.json", "routes.csv", "reach.nc"):
        (copy / name).write_bytes((out / name).read_bytes())
    assert main(["plot", str(copy)]) == 0
    assert (copy / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(("args", "message"), [
    (["--set", "vehicles[0].speed=0"], "vehicles[0].speed = 0: must be greater than 0"),
    (["--set", "spede=1"], "--set spede: no such key in the scenario"),
    (["--set", "vehicles[0].goal=[3.0, 0.5]"], "vehicles[0].goal = [3, 0.5]: outside the domain"),
    (["--set", "domain.cells=many"], "domain.cells = 'many'"),
    (["--set", "speed=fast"], "vehicles[0].speed = 'fast': need a number"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, args, message):
    code = main(["run", "double-gyre-kinematic", "--out", str(tmp_path / "x"), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert "Traceback" not in err and err.count("\n") == 1


def test_unknown_scenario_list_show_help(capsys):
    assert main(["run", "nope"]) == 2
    assert "scenario 'nope' is not registered; registered: double-gyre-kinematic" in capsys.readouterr().err
    assert main(["list"]) == 0
    assert "double-gyre-kinematic" in capsys.readouterr().out
    assert main(["show", "double-gyre-kinematic"]) == 0
    assert capsys.readouterr().out.startswith("# The benchmark")
    assert main(["--help"]) == 0
    assert "examples:" in capsys.readouterr().out


def test_plan_from_the_shell(capsys):
    code = main(["plan", "--flow", "uniform", "--flow-set", "u=0.1", "--domain", "0,1,0,1",
                 "--cells", "40,40", "--start", "0.2,0.5", "--goal", "0.8,0.5", "--speed", "0.2"])
    out = capsys.readouterr().out
    assert code == 0
    # downstream in a uniform current: T = 0.6 / (0.2 + 0.1) = 2
    arrival = float(out.split("arrives at t = ")[1].split()[0])
    assert arrival == pytest.approx(2.0, rel=0.02)
    assert main(["plan", "--flow", "uniform", "--domain", "0,1,0,1", "--start", "2,0.5",
                 "--goal", "0.8,0.5", "--speed", "0.2"]) == 2
    assert "vehicles[0].start = [2, 0.5]: outside the domain" in capsys.readouterr().err


def test_animation_gif_always_and_mp4_with_ffmpeg(tmp_path):
    pytest.importorskip("imageio_ffmpeg")  # in the test extra: an ffmpeg binary in a wheel
    out = tmp_path / "anim"
    assert main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", *SMALL,
                 "--set", "outputs.animation=true", "--set", "frames=4", "--set", "figure=false"]) == 0
    assert (out / "routes.gif").read_bytes()[:6] == b"GIF89a"
    assert (out / "routes.mp4").read_bytes()[4:8] == b"ftyp"  # an ISO media file
    assert not (out / "plan.png").exists()
    from PIL import Image

    with Image.open(out / "routes.gif") as gif:  # both files from the same frames, drawn once
        assert gif.n_frames == 4
    assert not list(out.glob(".*partial*"))


def test_the_command_plans_what_orc_plan_plans(tmp_path):
    """One door: the scenario's grid, flow and vehicle given to ``orc.plan`` give the route the
    command wrote (to the 10 digits of routes.csv)."""
    import oceanreach as orc
    from oceanreach.scenarios.build import build
    from oceanreach.scenarios.catalogue import load

    out = tmp_path / "door"
    assert main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet", *SMALL]) == 0
    spec, _, base = load("double-gyre-kinematic", [s for s in SMALL if s != "--set"])
    problem = build(spec, base=base)
    (v,) = spec.vehicles
    route = orc.plan(problem.flow, problem.grid, start=v.start, goal=v.goal, speed=v.speed,
                     t0=v.release, t_max=spec.planning.t_max,
                     settings=orc.Settings.preset(spec.planning.preset))
    with (out / "routes.csv").open() as fh:
        rows = list(csv.reader(fh))[1:]
    written = np.array([[float(x) for x in row[1:5]] for row in rows])
    assert written.shape == (len(route.t), 4)
    np.testing.assert_allclose(written[:, 0], route.t, rtol=1e-9, atol=0)
    np.testing.assert_allclose(written[:, 1:3], route.xy, rtol=1e-9, atol=0)
    np.testing.assert_allclose(written[:, 3], route.heading, rtol=1e-9, atol=1e-12)

"""The command line on the benchmark scenario, on a small grid: outputs and exit codes."""

import csv
import json

import pytest

from oceanreach.cli.main import main


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    out = tmp_path_factory.mktemp("run")
    code = main(["run", "double-gyre-kinematic", "--out", str(out), "--quiet",
                 "--set", "nx=81", "--set", "ny=41"])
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
    assert rows[0] == ["vehicle", "t", "x", "y", "heading"]
    assert float(rows[1][1]) == 0.0 and float(rows[-1][1]) == pytest.approx(vehicle["arrival_time"])
    assert (out / "plan.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert not list(out.glob(".*.tmp"))  # no temporary file left behind


@pytest.mark.parametrize(("args", "message"), [
    (["--set", "speed=0"], "speed = 0.0: the vehicle speed must be a finite number > 0"),
    (["--set", "spede=1"], "--set spede: unknown parameter of scenario 'double-gyre-kinematic'"),
    (["--set", "goal=(3.0, 0.5)"], "goals[0] = (3, 0.5) lies outside the grid"),
    (["--set", "nx=many"], "--set nx='many': need a number"),
])
def test_bad_input_exits_2_with_one_line(tmp_path, capsys, args, message):
    code = main(["run", "double-gyre-kinematic", "--out", str(tmp_path), *args])
    err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert "Traceback" not in err and err.count("\n") == 1


def test_unknown_scenario_and_list(capsys):
    assert main(["run", "nope"]) == 2
    assert "scenario 'nope' is not registered; registered: double-gyre-kinematic" in capsys.readouterr().err
    assert main(["list"]) == 0
    assert "double-gyre-kinematic" in capsys.readouterr().out

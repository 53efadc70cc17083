"""What no scenario file or option may do: lose data, run without bound, pass nonsense, or
answer with a traceback. Each case gets exit code 2 and one line naming the key."""

import os
import subprocess
import sys

import pytest

from oceanreach.cli.main import main
from oceanreach.scenarios.reading import MAX_DEPTH, MAX_VALUES

BASE = """\
name: reliable
units: nondimensional
domain: {x: [0.0, 2.0], y: [0.0, 1.0], cells: [41, 21]}
flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}
vehicles:
  - {name: glider, start: [0.3, 0.3], goal: [1.7, 0.7], speed: 0.2, release: 0.0}
outputs: {figure: false, netcdf: false}
"""


BOMB = "".join(f"{chr(97 + k)}: &{chr(97 + k)} [{', '.join(['*' + chr(96 + k)] * 9)}]\n" if k else
               "a: &a [x, x, x, x, x, x, x, x, x]\n" for k in range(9))

GYRE_MODEL = ("flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}",
              "flow: {kind: ocean-model, config: double_gyre, parameters: {n: 16}, t_end: 0.1, "
              "save_every: 0.005}")
SI = BASE.replace("units: nondimensional", "units: SI")
# the embedded ocean model's double gyre (on the unit square), a short run
MODEL = BASE.replace(*GYRE_MODEL).replace("x: [0.0, 2.0]", "x: [0.0, 1.0]").replace(
    "cells: [41, 21]", "cells: [21, 21]").replace("goal: [1.7, 0.7]", "goal: [0.7, 0.7]").replace(
    "speed: 0.2", "speed: 20.0")

CASES = [
    # (what, file text, fragment of the one-line message)
    ("name '.'", BASE.replace("name: reliable", "name: ."), "name = '.': need a name"),
    ("name '..'", BASE.replace("name: reliable", "name: .."), "name = '..': need a name"),
    ("hidden name", BASE.replace("name: reliable", "name: .hidden"), "starting with a letter or digit"),
    ("alias bomb", BOMB + BASE, f"expand to 4.9e+08 values; a scenario file expands to at most "
                                f"{MAX_VALUES:,}"),
    ("alias inside its own anchor", BASE + "extra: &x [*x]\n",
     "an alias inside its own anchor (line 8) makes a value that holds itself"),
    ("nesting 5,000 deep", BASE + "planning: {preset: " + "[" * 5000 + "]" * 5000 + "}\n",
     f"values nested more than {MAX_DEPTH} deep"),
    ("a file of 3 MB", BASE + "description: " + "x" * 3_000_000 + "\n", "3.0 MB of text"),
    ("10^12 x 10^12 cells", BASE.replace("cells: [41, 21]", "cells: [1000000000000, 1000000000000]"),
     "domain.cells[0] = 1000000000000: must be less than or equal to 1000000"),
    ("10^5 x 10^5 cells", BASE.replace("cells: [41, 21]", "cells: [100000, 100000]"),
     "domain: 100000 x 100000 = 1e+10 cells, more than planning.max_cells = 1e+07"),
    ("a resolution of 10^-7", BASE.replace("cells: [41, 21]", "resolution: 1.0e-7"),
     "cells, more than planning.max_cells"),
    ("release at 1e308", BASE.replace("release: 0.0", "release: 1.0e+308"),
     "vehicles[0].release = 1e+308: beyond ±1e+06"),
    ("speed 9.2e18", BASE.replace("speed: 0.2", "speed: 9.2e+18"), "vehicles[0].speed = 9.2e+18: beyond"),
    ("gyre amplitude 1e30", BASE.replace("A: 0.1", "A: 1.0e+30"), "flow.A = 1e+30: beyond ±1e+06"),
    ("omega -1e308", BASE.replace("omega: 0.6283", "omega: -1.0e+308"), "flow.omega = -1e+308: beyond"),
    ("amplitude NaN", BASE.replace("A: 0.1", "A: .nan"), "flow.A = nan: need a finite number"),
    ("start equal to goal", BASE.replace("goal: [1.7, 0.7]", "goal: [0.3, 0.3]"),
     "vehicles[0]: goal = start: a route needs a goal away from its start"),
    ("SI speed of 30 m/s", SI.replace("speed: 0.2", "speed: 30 m/s"),
     "vehicles[0].speed = '30 m/s': beyond ±25 m/s"),
    ("SI current of 60 kt", SI.replace(GYRE_MODEL[0], "flow: {kind: uniform, u: 60 kt}"),
     "flow.u = '60 kt': beyond ±25 m/s"),
    ("SI release a century on", SI.replace("release: 0.0", "release: 100 years"),
     "more than ten years from t = 0"),
    ("a value 5,000 characters long", BASE.replace("speed: 0.2", "speed: " + "x" * 5000),
     "vehicles[0].speed = 'xxxxxxxx"),
    ("formation of 10^6 intervals", BASE + """\
formations:
  - name: trio
    leader: {name: lead, start: [0.3, 0.5], goal: [1.7, 0.5], speed: 0.2}
    followers: [{name: a, start: [0.35, 0.5]}, {name: b, start: [0.325, 0.54]}]
    N: 1000000
""", "formations[0].N = 1000000: must be less than or equal to 1000"),
    ("ocean model of 10^9 steps", MODEL.replace("t_end: 0.1", "t_end: 100000.0"),
     "flow.t_end = 100000: 1e+09 time steps of dt = 0.0001 on 16 x 16 cells, more than max_steps"),
    ("ocean model to t = 9.2e18", MODEL.replace("t_end: 0.1", "t_end: 9.2e+18"),
     "flow.t_end = 9.2e+18: beyond ±1e+06"),
    ("ocean model saving more often than it steps",
     MODEL.replace("save_every: 0.005", "save_every: 5.0e-11"),
     "flow.save_every = 5e-11: shorter than the model's time step dt = 0.0001"),
    ("ocean model of 10^6 cells across", MODEL.replace("n: 16", "n: 1000000"),
     "double_gyre n = 1000000: must be an integer from 4 to 1024"),
    ("currents 10^5 times the vehicle's speed", BASE.replace("A: 0.1", "A: 10000.0"),
     "vehicles[0]: crossing at speed 0.2 through currents up to 4.71e+04 takes at least 9.01e+06 "
     "time steps"),
    ("a folder as the current file", BASE.replace(GYRE_MODEL[0], "flow: {kind: file, path: .}")
     .replace("domain: {x: [0.0, 2.0], y: [0.0, 1.0], cells: [41, 21]}\n", ""),
     "flow.path = '.': a folder, and not a Zarr store"),
]


def _run(tmp_path, text, *options):
    path = tmp_path / "scenario.yaml"
    path.write_text(text, encoding="utf-8")
    return main(["run", str(path), "--out", str(tmp_path / "out"), "--quiet", *options])


@pytest.mark.parametrize(("what", "text", "message"), CASES, ids=[c[0] for c in CASES])
def test_refused_before_any_work_with_one_line(tmp_path, capsys, what, text, message):
    code = _run(tmp_path, text)
    err = capsys.readouterr().err
    assert code == 2, err
    assert message in err, err
    assert err.startswith("oceanreach: error: ") and err.count("\n") == 1 and len(err) < 400, err
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("text", [BASE, MODEL], ids=["analytic", "ocean model"])
def test_the_bases_run(tmp_path, text):
    assert _run(tmp_path, text) == 0


def test_a_limit_can_be_raised_by_the_user(tmp_path, capsys):
    text = BASE.replace("cells: [41, 21]", "cells: [400, 200]")
    assert _run(tmp_path, text, "--set", "planning.max_cells=50000") == 2
    assert "more than planning.max_cells = 5e+04" in capsys.readouterr().err
    assert main(["check", str(tmp_path / "scenario.yaml"), "--set", "planning.max_cells=80000"]) == 0


def test_max_memory_refuses_a_grid_before_it_is_built(tmp_path, capsys):
    assert _run(tmp_path, BASE, "--max-memory", "0.0001") == 2
    err = capsys.readouterr().err
    assert "domain: 861 cells take about 0.000431 GB to solve" in err
    assert "more than the 0.0001 GB allowed" in err and "--max-memory" in err


# ---- output folders: nothing but the run's own folder is ever replaced ---------------------

def _cli(cwd, *args):
    env = {**os.environ, "NUMBA_NUM_THREADS": "1"}
    return subprocess.run([sys.executable, "-m", "oceanreach.cli.main", *args], cwd=cwd, env=env,
                          capture_output=True, text=True, timeout=300)


@pytest.fixture
def workspace(tmp_path):
    (tmp_path / "scenario.yaml").write_text(BASE, encoding="utf-8")
    (tmp_path / "runs" / "other").mkdir(parents=True)
    (tmp_path / "runs" / "other" / "summary.json").write_text("{}")  # another run's folder
    return tmp_path


@pytest.mark.parametrize(("out", "message"), [
    (".", "--out .: the current folder; a run needs a folder of its own"),
    ("..", "--out ..: a folder above the current one"),
    ("/", "--out /: the root folder"),
    ("runs", "--out runs: the folder holds other files (other/), not an oceanreach result"),
])
def test_no_out_replaces_a_shared_folder(workspace, out, message):
    p = _cli(workspace, "run", "scenario.yaml", "--out", out, "--force", "--quiet")
    assert p.returncode == 2 and message in p.stderr and p.stderr.count("\n") == 1, p.stderr
    assert (workspace / "runs" / "other" / "summary.json").exists()
    assert (workspace / "scenario.yaml").exists()


def test_force_never_deletes_files_a_run_did_not_write(workspace, capsys):
    out = workspace / "runs" / "mine"
    assert main(["run", str(workspace / "scenario.yaml"), "--out", str(out), "--quiet"]) == 0
    (out / "notes.txt").write_text("my notes")
    (out / "nested").mkdir()
    assert main(["run", str(workspace / "scenario.yaml"), "--out", str(out), "--quiet", "--force"]) == 2
    err = capsys.readouterr().err
    assert "holds nested/, notes.txt besides a result, which replacing it would delete" in err
    assert (out / "notes.txt").read_text() == "my notes"
    (out / "notes.txt").unlink()
    (out / "nested").rmdir()
    assert main(["run", str(workspace / "scenario.yaml"), "--out", str(out), "--quiet", "--force"]) == 0


def test_a_result_holding_another_run_is_not_replaced(workspace, capsys):
    # a run written into runs/ itself (as a name of "." once did), and another run inside it
    runs = workspace / "runs"
    (runs / "summary.json").write_text("{}")
    assert main(["run", str(workspace / "scenario.yaml"), "--out", str(runs), "--quiet", "--force"]) == 2
    assert "holds other/ besides a result" in capsys.readouterr().err
    assert (runs / "other" / "summary.json").exists()


def test_what_a_killed_run_left_is_removed_by_the_next(workspace, capsys):
    runs = workspace / "runs"
    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"], capture_output=True,
                          text=True).stdout.strip()  # a process id no longer alive
    stale = [runs / f".mine.partial-{dead}-abcdef", runs / f".mine.old-{dead}-123456"]
    for p in stale:
        p.mkdir()
        (p / "summary.json").write_text("{}")
    alive = runs / f".mine.partial-{os.getpid()}-fedcba"  # a run under way: left alone
    alive.mkdir()
    assert main(["run", str(workspace / "scenario.yaml"), "--out", str(runs / "mine"), "--quiet"]) == 0
    assert not any(p.exists() for p in stale) and alive.exists()
    assert "left unfinished by a run that was stopped" in capsys.readouterr().err


def test_a_run_killed_while_writing_leaves_the_earlier_result(workspace):
    out = workspace / "runs" / "mine"
    assert _cli(workspace, "run", "scenario.yaml", "--out", str(out), "--quiet").returncode == 0
    before = (out / "summary.json").read_text()
    script = ("import os, signal, sys\n"
              "import oceanreach.scenarios.run\n"
              "run = sys.modules['oceanreach.scenarios.run']\n"
              "def killed(*a, **k):\n"
              "    os.kill(os.getpid(), signal.SIGKILL)\n"
              "run.write_summary = killed\n"
              "from oceanreach.cli.main import main\n"
              f"sys.exit(main(['run', 'scenario.yaml', '--out', {str(out)!r}, '--quiet', '--force']))\n")
    p = subprocess.run([sys.executable, "-c", script], cwd=workspace, capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == -9
    assert (out / "summary.json").read_text() == before
    assert list((workspace / "runs").glob(".mine.partial-*"))  # what the killed run left
    again = _cli(workspace, "run", "scenario.yaml", "--out", str(out), "--quiet")
    assert again.returncode == 2 and "holds an earlier result" in again.stderr
    assert "left unfinished by a run that was stopped" in again.stderr
    assert not list((workspace / "runs").glob(".mine.*"))


# ---- answers that must not mislead ----------------------------------------------------------

def test_a_release_after_the_currents_end_names_the_release(tmp_path, capsys):
    import numpy as np
    import xarray as xr

    x, y = np.linspace(0.0, 2.0, 41), np.linspace(0.0, 1.0, 21)
    still = np.zeros((2, y.size, x.size))
    xr.Dataset({"u": (("time", "y", "x"), still), "v": (("time", "y", "x"), still)},
               coords={"time": [0.0, 1.0], "y": y, "x": x}).to_netcdf(tmp_path / "currents.nc")
    text = BASE.replace(GYRE_MODEL[0], "flow: {kind: file, path: currents.nc}")
    code = _run(tmp_path, text.replace("release: 0.0", "release: 5.0"))
    err = capsys.readouterr().err
    assert code == 2, err
    assert "vehicles[0].release = 5: at or after the end of the currents (t = 0 to 1)" in err, err
    assert "t_max" not in err


def test_a_gap_in_a_current_file_is_named_not_filled(tmp_path, capsys):
    import numpy as np
    import xarray as xr

    x, y = np.linspace(0.0, 2.0, 41), np.linspace(0.0, 1.0, 21)
    u = np.full((3, y.size, x.size), 0.05)
    u[:, :3, :3] = np.nan  # land in every record
    u[2, 10, 20] = np.nan  # at sea, in one record: a gap
    xr.Dataset({"u": (("time", "y", "x"), u), "v": (("time", "y", "x"), np.zeros_like(u))},
               coords={"time": [0.0, 10.0, 20.0], "y": y, "x": x}).to_netcdf(tmp_path / "currents.nc")
    code = _run(tmp_path, BASE.replace(GYRE_MODEL[0], "flow: {kind: file, path: currents.nc}"))
    err = capsys.readouterr().err
    assert code == 2, err
    assert "u" in err and "(x, y) = (1, 0.5)" in err and "t = 20" in err and err.count("\n") == 1, err


@pytest.mark.parametrize(("argv", "message"), [
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3", "--goal", "1.7,0.7",
      "--speed", "1e308"], "vehicles[0].speed = '1e308': beyond ±1e+06"),
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3,0.1", "--goal", "1.7,0.7",
      "--speed", "0.2"], "--start '0.3,0.3,0.1': need 2 comma-separated values"),
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3", "--goal", "0.3,0.3",
      "--speed", "0.2"], "goal = start: a route needs a goal away from its start"),
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3", "--goal", "1.7,0.7",
      "--speed", "[0.2"], "vehicles[0].speed = '[0.2': need a number"),
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3", "--goal", "1.7,0.7",
      "--speed", "0.2", "--flow-set", "A=1e30"], "flow.A = '1e30': beyond ±1e+06"),
    (["plan", "--flow", "kinematic-double-gyre", "--start", "0.3,0.3", "--goal", "1.7,0.7",
      "--speed", "0.2", "--domain", "a,b,c,d"], "--domain 'a,b,c,d': need four numbers x0,x1,y0,y1"),
    (["check", "double-gyre-kinematic", "--max-memory", "-1"],
     "planning.max_memory = -1.0: must be greater than 0"),
    (["check", "double-gyre-kinematic", "--set", "domain.cells=[100000,100000]"],
     "more than planning.max_cells"),
    (["check", "double-gyre-kinematic", "--set", "planning.max_cells=ten"],
     "planning.max_cells = 'ten': must be a valid integer"),
    (["check", "double-gyre-kinematic", "--threads", "0"], "--threads 0: choose 1 to"),
])
def test_options_are_refused_in_one_line(capsys, argv, message):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert message in err and err.startswith("oceanreach: error: ") and err.count("\n") == 1, err


def test_a_goal_in_a_lake_is_enclosed_and_no_t_max_is_offered(tmp_path, capsys):
    import numpy as np
    import xarray as xr

    x, y = np.linspace(0.0, 2.0, 41), np.linspace(0.0, 1.0, 21)
    u = np.zeros((2, y.size, x.size))
    u[:, 10:17, 30:37] = np.nan  # an island (NaN in every record) ...
    u[:, 12:15, 32:35] = 0.0  # ... with a lake in it
    xr.Dataset({"u": (("time", "y", "x"), u), "v": (("time", "y", "x"), np.zeros_like(u))},
               coords={"time": [0.0, 100.0], "y": y, "x": x}).to_netcdf(tmp_path / "lake.nc")
    text = BASE.replace(GYRE_MODEL[0], "flow: {kind: file, path: lake.nc}")
    code = _run(tmp_path, text.replace("goal: [1.7, 0.7]", "goal: [1.65, 0.65]"))
    err = capsys.readouterr().err
    assert code == 2, err
    assert "enclosed: the water there is not joined to the start's on this grid, and no t_max can " \
        "reach it" in err and "t_max, or the end of the currents, limits" not in err, err

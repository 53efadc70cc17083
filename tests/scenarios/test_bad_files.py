"""A catalogue of bad scenario files: each gets exit code 2 and one line that names the key
path and what would be valid, and nothing is written."""

import pytest

from oceanreach.cli.main import main

GOOD = """\
name: bad-file-check
units: nondimensional
domain: {x: [0.0, 2.0], y: [0.0, 1.0], cells: [41, 21]}
flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}
vehicles:
  - {name: glider, start: [0.3, 0.3], goal: [1.7, 0.7], speed: 0.2, release: 0.0}
"""

OBSTACLE = """\
obstacles:
  - name: ship
    shape: {kind: circle, radius: 0.1}
    motion: {kind: patrol, points: [[1.0, 0.2], [1.0, 0.8]], speed: 0.1}
"""

FORMATION = """\
formations:
  - name: trio
    leader: {name: lead, start: [0.3, 0.5], goal: [1.7, 0.5], speed: 0.2}
    followers: [{name: a, start: [0.35, 0.5]}, {name: b, start: [0.325, 0.54]}]
    N: 3
"""

CASES = [
    # (what, file text, expected fragment of the one-line message)
    ("unknown top-level key", GOOD + "speeed: 1\n", "unknown key 'speeed'; valid keys: oceanreach, name"),
    ("unknown vehicle key", GOOD.replace("speed: 0.2,", "sped: 0.2,"),
     "vehicles[0]: unknown key 'sped'; valid keys: name, start, goal, speed, release"),
    ("zero speed", GOOD.replace("speed: 0.2", "speed: 0"), "vehicles[0].speed = 0: must be greater than 0"),
    ("negative speed", GOOD.replace("speed: 0.2", "speed: -1"),
     "vehicles[0].speed = -1: must be greater than 0"),
    ("speed as a word", GOOD.replace("speed: 0.2", "speed: fast"),
     "vehicles[0].speed = 'fast': need a number"),
    ("unit in a nondimensional file", GOOD.replace("speed: 0.2", "speed: 25 cm/s"),
     "vehicles[0].speed = '25 cm/s': this scenario is nondimensional"),
    ("unknown unit", GOOD.replace("units: nondimensional", "units: SI").replace("speed: 0.2",
     "speed: 3 furlongs"),
     "vehicles[0].speed = '3 furlongs': 'furlongs' is not a speed unit ([length]); give a speed such as "
     "'25 cm/s', '0.5 kt', '0.3 m s-1'"),
    ("unknown unit system", GOOD.replace("units: nondimensional", "units: imperial"),
     "units = 'imperial': need nondimensional or SI"),
    ("start outside the domain", GOOD.replace("start: [0.3, 0.3]", "start: [2.5, 0.3]"),
     "vehicles[0].start = [2.5, 0.3]: outside the domain x ∈ [0, 2], y ∈ [0, 1]"),
    ("goal with one coordinate", GOOD.replace("goal: [1.7, 0.7]", "goal: [1.7]"),
     "vehicles[0].goal: need a point [x, y] (two numbers)"),
    ("missing goal", GOOD.replace("goal: [1.7, 0.7], ", ""), "vehicles[0].goal: required key missing"),
    ("unknown flow kind", GOOD.replace("kind: kinematic-double-gyre", "kind: hurricane"),
     "flow.kind = 'hurricane': must be one of uniform, kinematic-double-gyre, ocean-model, file"),
    ("flow without kind", GOOD.replace("kind: kinematic-double-gyre, ", ""),
     "flow: missing 'kind'; one of uniform, kinematic-double-gyre, ocean-model, file"),
    ("flow parameter of the wrong type", GOOD.replace("A: 0.1", "A: [1, 2]"),
     "flow.A: need a number"),
    ("too few cells", GOOD.replace("cells: [41, 21]", "cells: [41, 2]"),
     "domain.cells[1] = 2: must be greater than or equal to 4"),
    ("reversed domain", GOOD.replace("x: [0.0, 2.0]", "x: [2.0, 0.0]"), "x = [2, 0]: need low < high"),
    ("cells and resolution", GOOD.replace("cells: [41, 21]", "cells: [41, 21], resolution: 0.05"),
     "give exactly one of cells: [nx, ny] and resolution"),
    ("no vehicles", GOOD.split("vehicles:")[0] + "vehicles: []\n",
     "nothing to plan: give vehicles or formations"),
    ("duplicate names", GOOD + "  - {name: glider, start: [0.3, 0.3], goal: [1.5, 0.2], speed: 0.2}\n",
     "names must be unique; repeated: glider"),
    ("name with a slash", GOOD.replace("name: glider", "name: a/b"), "vehicles[0].name = 'a/b': need a name"),
    ("patrol with one point", GOOD + OBSTACLE.replace("[[1.0, 0.2], [1.0, 0.8]]", "[[1.0, 0.2]]"),
     "obstacles[0].motion.points = [[1.0, 0.2]]: list should have at least 2 items"),
    ("patrol starting at no point", GOOD + OBSTACLE.replace("speed: 0.1}", "speed: 0.1, start: 5}"),
     "obstacles[0].motion: start = 5: need an index of points, 0 to 1"),
    ("obstacle of unknown shape", GOOD + OBSTACLE.replace("kind: circle", "kind: blob"),
     "obstacles[0].shape.kind = 'blob': must be one of circle, ellipse, polygon"),
    ("zero radius", GOOD + OBSTACLE.replace("radius: 0.1", "radius: 0"),
     "obstacles[0].shape.radius = 0: must be greater than 0"),
    ("formation with N = 0", GOOD + FORMATION.replace("N: 3", "N: 0"),
     "formations[0].N = 0: must be greater than"),
    ("formation with N and times", GOOD + FORMATION.replace("N: 3", "N: 3\n    times: [1.0, 2.0]"),
     "formations[0]: give N or times, not both"),
    ("formation without followers", GOOD + FORMATION.replace(
        "followers: [{name: a, start: [0.35, 0.5]}, {name: b, start: [0.325, 0.54]}]", "followers: []"),
     "formations[0].followers = []: list should have at least 1 item"),
    ("formation slowing to the full speed", GOOD + FORMATION.replace("N: 3", "N: 3\n    slow: [0.9, 1.0]"),
     "formations[0].slow[1] = 1.0: must be less than 1"),
    ("follower outside the domain", GOOD + FORMATION.replace("start: [0.35, 0.5]", "start: [3.0, 0.5]"),
     "formations[0].followers[0].start = [3, 0.5]: outside the domain"),
    ("bad preset", GOOD + "planning: {preset: fastest}\n",
     "planning.preset = 'fastest': must be 'fast', 'default' or 'accurate'"),
    ("flag as a word", GOOD + "outputs: {figure: maybe}\n",
     "outputs.figure = 'maybe': must be a valid boolean"),
    ("blind comparison without obstacles", GOOD + "planning: {compare_blind: true}\n",
     "planning.compare_blind = true needs obstacles"),
    ("ocean-model parameter unknown", GOOD.replace(
        "flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}",
        "flow: {kind: ocean-model, config: double_gyre, parameters: {n: 16, viscosity: 3}, t_end: 0.01, "
        "save_every: 0.005}"),
     "flow.parameters.viscosity: not a parameter of the ocean-model config 'double_gyre'; valid: n, re"),
    ("missing current file", GOOD.replace(
        "flow: {kind: kinematic-double-gyre, A: 0.1, eps: 0.25, omega: 0.6283}",
        "flow: {kind: file, path: no-such-currents.nc}"),
     "flow.path = 'no-such-currents.nc': no such file"),
    ("not YAML", GOOD.replace("vehicles:", "vehicles: [\n"), "not valid YAML at line"),
    ("empty file", "", "the file is empty"),
    ("a list, not a mapping", "- 1\n- 2\n", "need a mapping of sections"),
]


@pytest.mark.parametrize(("what", "text", "message"), CASES, ids=[c[0] for c in CASES])
def test_bad_file_exits_2_with_one_clear_line(tmp_path, capsys, what, text, message):
    path = tmp_path / "scenario.yaml"
    path.write_text(text, encoding="utf-8")
    out = tmp_path / "out"
    code = main(["run", str(path), "--out", str(out), "--quiet"])
    err = capsys.readouterr().err
    assert code == 2, err
    assert message in err, err
    assert err.startswith("oceanreach: error: ") and err.count("\n") == 1 and "Traceback" not in err
    assert not out.exists()


def test_the_catalogue_is_large_and_its_base_is_good(tmp_path):
    assert len(CASES) >= 20
    for extra in ("", OBSTACLE, FORMATION):
        path = tmp_path / "ok.yaml"
        path.write_text(GOOD + extra, encoding="utf-8")
        assert main(["check", str(path)]) == 0

"""Every registered scenario is a scenario file: `show NAME > my.yaml` runs back unchanged."""

import pytest

from oceanreach.cli.main import main
from oceanreach.scenarios import apply_overrides, load, names


@pytest.mark.parametrize("name", names())
def test_show_writes_a_file_that_loads_to_the_same_scenario(name, tmp_path, capsys):
    assert main(["show", name]) == 0
    path = tmp_path / "my.yaml"
    path.write_text(capsys.readouterr().out, encoding="utf-8")
    by_name, doc_name, _ = load(name)
    by_file, doc_file, base = load(str(path))
    assert by_file == by_name and doc_file == doc_name
    assert base == tmp_path
    assert by_name.name == name and by_name.description


def test_registered_scenarios_are_the_papers():
    assert set(names()) >= {"double-gyre-kinematic", "strait-obstacles", "gyre-triangle", "gyre-square"}
    strait = load("strait-obstacles")[0]
    assert len(strait.vehicles) == 9 and len(strait.obstacles) == 3
    assert [o.motion.velocity[0] for o in strait.obstacles] == [-0.85, -0.88, -0.75]


def test_overrides_by_path_by_suffix_and_over_lists():
    doc = {"vehicles": [{"name": "a", "speed": 1}, {"name": "b", "speed": 1}], "flow": {"kind": "uniform"}}
    assert apply_overrides(doc, ["vehicles[1].speed=2"])["vehicles"][1]["speed"] == 2
    assert [v["speed"] for v in apply_overrides(doc, ["vehicles[*].speed=3"])["vehicles"]] == [3, 3]
    assert apply_overrides(doc, ["kind=file"])["flow"]["kind"] == "file"  # a unique leaf
    assert apply_overrides(doc, ["preset=fast"])["planning"] == {"preset": "fast"}  # a section's key
    assert doc["vehicles"][1]["speed"] == 1  # the input is not changed
    from oceanreach.scenarios import ScenarioError

    with pytest.raises(ScenarioError, match=r"--set speed: ambiguous; it matches vehicles\[0\].speed"):
        apply_overrides(doc, ["speed=2"])
    with pytest.raises(ScenarioError, match="--set nope: no such key"):
        apply_overrides(doc, ["nope=2"])

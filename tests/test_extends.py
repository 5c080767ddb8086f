"""Scenario files that extend another (``extends:``, robot/scenario_files.py): merged key by key."""

import pytest

from robot.errors import ScenarioError
from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.core.parameter_sets import behaviour_of
from scenarios.cycle.settings import resolve, scenario_content


def write(path, text):
    path.write_text(text)
    return path


def test_an_extending_file_changes_only_what_it_names(tmp_path):
    shipped = load_scenario(LAYOUTS / "4E1Ep.yaml")
    f = write(
        tmp_path / "mine.yaml",
        f"extends: {LAYOUTS / '4E1Ep.yaml'}\n"
        "body: {senses: {camera: {far: 8.0}}}\nbehaviour: {cruise_speed: 0.3}\n",
    )
    mine = load_scenario(f)
    assert mine.name == "mine" and mine.source == str(f)
    assert scenario_content(mine) == scenario_content(shipped)
    assert mine.body.senses.camera.far == 8.0 and mine.body.senses.camera.width == shipped.body.senses.camera.width
    assert (
        behaviour_of(mine).cruise_speed == 0.3 and behaviour_of(mine).avoid_speed == behaviour_of(shipped).avoid_speed
    )
    assert resolve(mine, None, "cbg", 1800.0).content() != resolve(shipped, None, "cbg", 1800.0).content()


def test_a_plain_copy_has_the_same_settings(tmp_path):
    f = write(tmp_path / "copy.yaml", "extends: " + str(LAYOUTS / "1E1Ep.yaml") + "\n")
    assert (
        resolve(load_scenario(f), None, "cbg", 1800.0).content()
        == resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"), None, "cbg", 1800.0).content()
    )


def test_lists_are_replaced_and_chains_resolve_relative_to_each_file(tmp_path):
    (tmp_path / "a").mkdir()
    write(
        tmp_path / "a" / "base.yaml",
        "name: base\narena: {size: 10}\nresources: {random: {E: 2, Ep: 1}}\n"
        "obstacles: [{position: [1, 1], size: [1, 1]}]\n",
    )
    write(tmp_path / "a" / "mid.yaml", "extends: base.yaml\nobstacles: []\narena: {wall_height: 0.8}\n")
    top = load_scenario(write(tmp_path / "top.yaml", "extends: a/mid.yaml\nduration_s: 60\n"))
    assert top.name == "top" and top.obstacles == () and top.arena.size == 10.0 and top.arena.wall_height == 0.8
    assert top.duration_s == 60.0 and top.resources.random_counts == {"E": 2, "Ep": 1}


@pytest.mark.parametrize(
    "text, words",
    [
        ("extends: 3\n", ["extends", "must name a scenario file"]),
        ("extends: nowhere.yaml\n", ["extends", "nowhere.yaml: no such file"]),
        ("extends: loop.yaml\n", ["extends", "a cycle"]),
    ],
)
def test_bad_extends_are_one_line_errors(tmp_path, text, words):
    f = write(tmp_path / "loop.yaml", text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(f)
    message = str(err.value)
    assert "\n" not in message and all(w in message for w in words), message


def test_a_bad_value_in_the_merge_names_the_extending_file(tmp_path):
    f = write(tmp_path / "bad.yaml", f"extends: {LAYOUTS / '1E1Ep.yaml'}\nbody: {{drive: {{model: stage}}}}\n")
    with pytest.raises(ScenarioError, match=r"bad\.yaml.*body\.drive\.model"):
        load_scenario(f)


def test_the_shipped_kinematic_layouts_extend_the_shipped_ones():
    for name in ("1E1Ep", "4E1Ep", "1E4Ep", "choice"):
        kinematic, shipped = (
            load_scenario(LAYOUTS / "kinematic" / f"{name}.yaml"),
            load_scenario(LAYOUTS / f"{name}.yaml"),
        )
        assert kinematic.body.drive.model == "kinematic" and scenario_content(kinematic) == scenario_content(shipped)

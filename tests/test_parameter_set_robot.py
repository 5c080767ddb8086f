"""A parameter set may carry the robot's settings (``body:``, ``behaviour:``) beside the
selection's: laid under the scenario's own keys and the ``--body`` flag, fingerprinted by the
values they give, refused in one line when wrong (scenarios/core/parameter_sets.py)."""

import subprocess
import sys
from pathlib import Path

import pytest

from robot.errors import ScenarioError
from robot.scenario_files import load_scenario
from robot.scenario_layers import with_drive
from scenarios import LAYOUTS
from scenarios.core.parameter_sets import scenario_under_set
from scenarios.cycle.settings import resolve
from scenarios.cycle.trial import TrialConfig, run_trial
from selection import ParameterError, load_parameters

REPO = Path(__file__).resolve().parents[1]


def test_the_sets_body_and_behaviour_reach_the_trial_and_its_fingerprint(robot_set):
    shipped = load_scenario(LAYOUTS / "1E1Ep.yaml")
    cfg = TrialConfig(shipped, parameters=robot_set)
    assert cfg.settings.body.senses.camera.far == 12.0 and cfg.settings.body.drive.model == "kinematic"
    assert cfg.settings.behaviour.cruise_speed == 0.3
    assert cfg.settings.body.senses.camera.width == shipped.body.senses.camera.width  # the rest as declared
    settings = resolve(shipped, robot_set, "cbg", 1800.0).content()
    assert settings["body"]["senses"]["camera"]["far"] == 12.0 and settings["behaviour"]["cruise_speed"] == 0.3
    assert settings["selection"]["saliences"]["weights"]["Sleep"] == 0.6
    assert settings != resolve(shipped, None, "cbg", 1800.0).content()


def test_a_set_gives_the_same_settings_as_the_same_values_in_an_extending_scenario(robot_set, tmp_path):
    """What the fit runs (its values in ``extends:`` files) and what its preset runs are one setting
    (the scenario's content keeps its raw ``selection:`` overrides, so the fingerprints differ by that)."""
    top = tmp_path / "1E1Ep.yaml"
    top.write_text(
        f"extends: {LAYOUTS / '1E1Ep.yaml'}\nname: 1E1Ep\n"
        "body: {senses: {camera: {far: 12.0}}, drive: {model: kinematic}}\n"
        "behaviour: {cruise_speed: 0.3, avoid_turn_rate: 0.7}\n"
        "selection: {saliences: {weights: {Sleep: 0.6}}}\n"
    )
    fitted = resolve(load_scenario(top), None, "cbg", 1800.0).content()
    preset = resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"), robot_set, "cbg", 1800.0).content()
    assert fitted["scenario"].pop("selection") == {"saliences": {"weights": {"Sleep": 0.6}}}
    assert preset["scenario"].pop("selection") == {}
    assert fitted == preset


def test_the_scenarios_own_keys_and_the_body_flag_win_over_the_set(robot_set, tmp_path):
    own = tmp_path / "own.yaml"
    own.write_text(f"extends: {LAYOUTS / '1E1Ep.yaml'}\nbody: {{senses: {{camera: {{far: 20.0}}}}}}\n")
    cfg = TrialConfig(load_scenario(own), parameters=robot_set)
    assert cfg.settings.body.senses.camera.far == 20.0 and cfg.settings.body.drive.model == "kinematic"
    assert cfg.settings.behaviour.cruise_speed == 0.3
    for model in ("dynamic", "kinematic"):  # --body, even when it names the scenario's own model
        flagged = TrialConfig(with_drive(load_scenario(LAYOUTS / "1E1Ep.yaml"), model), parameters=robot_set)
        assert flagged.settings.body.drive.model == model
    assert (
        TrialConfig(load_scenario(LAYOUTS / "kinematic" / "1E1Ep.yaml"), parameters=robot_set).settings.body.drive.model
        == "kinematic"
    )


def test_a_set_without_robot_groups_changes_no_robot_setting():
    shipped = load_scenario(LAYOUTS / "4E1Ep.yaml")
    assert scenario_under_set(shipped, "v0.2-table1") is shipped
    assert scenario_under_set(shipped, None) is shipped


@pytest.mark.parametrize(
    "text, key",
    [
        ("body: {senses: {camera: {far: -1.0}}}\n", "body.senses.camera.far"),
        ("body: {wheels: 3}\n", "body.wheels"),
        ("behaviour: {cruise_speed: fast}\n", "behaviour.cruise_speed"),
        ("behaviour: [1, 2]\n", "behaviour"),
    ],
)
def test_a_bad_robot_group_in_a_set_is_refused_naming_the_set_and_key(tmp_path, text, key):
    bad = tmp_path / "bad.yaml"
    bad.write_text(text)
    load_parameters(bad)  # the selection's reader skips the robot's groups
    with pytest.raises(ScenarioError) as err:
        scenario_under_set(load_scenario(LAYOUTS / "1E1Ep.yaml"), str(bad))
    assert str(bad) in str(err.value) and key in str(err.value)


def test_robot_groups_are_a_sets_not_a_scenarios_selection_overrides(tmp_path):
    with pytest.raises(
        ParameterError, match="unknown section 'body'; allowed: \\['saliences', 'motivation', 'arbitration'\\]"
    ):
        load_parameters(overrides={"body": {"senses": {}}})


def test_a_bad_robot_group_on_the_command_line_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("behaviour: {cruise_speed: -0.3}\n")
    res = subprocess.run(
        [
            sys.executable,
            "-m",
            "scenarios.survival",
            "--scenario",
            "1E1Ep",
            "--duration",
            "1",
            "--parameters",
            str(bad),
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
    assert res.stderr.startswith("error: --parameters: ") and "behaviour.cruise_speed" in res.stderr


def test_a_short_trial_under_the_set_records_the_sets_robot(robot_set):
    result = run_trial(TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=3, parameters=robot_set, duration_s=2.0))
    params = result.parameters
    assert result.parameter_set == robot_set and result.stall_share is not None
    assert params["body"]["drive"]["model"] == "kinematic" and params["behaviour"]["cruise_speed"] == 0.3

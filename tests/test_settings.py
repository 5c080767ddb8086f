"""One resolution step (scenarios/cycle/settings.py): a scenario, a parameter set and flags
give one frozen `Settings`, which the trial is built from, whose content the fingerprint digests
and the record repeats, and which says where each value came from."""

import dataclasses
import json

import pytest

from robot.errors import ScenarioError
from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.cycle.settings import DEFAULT, resolve
from scenarios.cycle.trial import TrialConfig, build, run_trial
from scenarios.procedures.sweep_folder import claim
from scenarios.procedures.sweep_plan import make_plan
from scenarios.store.fingerprint import trial_fingerprint
from scenarios.store.result_files import read_manifest
from selection import ParameterError


@pytest.fixture
def own_scenario(tmp_path):
    """The shipped 1E1Ep with keys of its own in three groups, one of them over the set's."""
    path = tmp_path / "own.yaml"
    path.write_text(
        f"extends: {LAYOUTS / '1E1Ep.yaml'}\n"
        "body: {senses: {camera: {far: 20.0}}}\n"
        "behaviour: {cruise_speed: 0.35}\n"
        "selection: {saliences: {weights: {WanderE: 0.4}}}\n"
    )
    return load_scenario(path)


def test_each_value_names_the_layer_that_set_it(own_scenario, robot_set):
    settings = resolve(own_scenario, robot_set, selector="wta", duration_s=60.0, drive="dynamic")
    where_set, where_scenario = (
        settings.source_of("behaviour.avoid_turn_rate"),
        settings.source_of("body.senses.camera.far"),
    )
    assert where_set.startswith("parameter set ") and where_set.endswith("robot.yaml")
    assert where_scenario.startswith("scenario ") and where_scenario.endswith("own.yaml")
    # the scenario's own keys win over the set's, the flags over both
    assert settings.body.senses.camera.far == 20.0 and settings.behaviour.cruise_speed == 0.35
    assert settings.source_of("behaviour.cruise_speed") == where_scenario
    assert settings.body.drive.model == "dynamic" and settings.source_of("body.drive.model") == "flag"
    assert settings.source_of("selector") == "flag" and settings.source_of("duration_s") == "flag"
    assert settings.source_of("selection.saliences.weights.Sleep") == where_set
    assert settings.selection.saliences.weights[settings.channels.index("Sleep")] == 0.6
    assert settings.source_of("selection.saliences.weights.WanderE") == where_scenario
    assert settings.source_of("body.clocks.decision_dt") == DEFAULT  # no layer sets it
    assert all(v != DEFAULT for v in settings.sources.values())  # only the keys a layer sets are listed


def test_without_set_or_flags_every_source_is_the_default():
    settings = resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"))
    assert settings.selector == "cbg" and settings.duration_s == 1800.0
    assert dict(settings.sources) == {} and settings.source_of("behaviour.cruise_speed") == DEFAULT


def test_settings_are_frozen(robot_set):
    settings = resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"), robot_set)
    with pytest.raises(dataclasses.FrozenInstanceError):
        settings.selector = "wta"
    with pytest.raises(TypeError):
        settings.sources["body"] = "me"
    with pytest.raises(TypeError):
        settings.selector_settings["gamma"] = 0.3


def test_the_trial_is_built_from_the_settings_and_its_record_repeats_them(robot_set):
    cfg = TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=3, duration_s=2.0, parameters=robot_set)
    settings = cfg.settings
    parts = build(cfg)
    with parts.body as body:
        assert body.params is settings.body and parts.params is settings.selection
        assert parts.agent.repertoire.params is settings.behaviour
        assert parts.duration == settings.duration_s == 2.0
    record = run_trial(cfg).to_record()
    content = json.loads(json.dumps(settings.content()))
    for group in ("selection", "behaviour", "body"):  # one assembly: the record's is the fingerprint's
        assert record["parameters"][group] == content[group]


def test_a_sweeps_fingerprint_is_the_digest_of_the_settings_and_its_manifest_keeps_their_sources(tmp_path, robot_set):
    plan = make_plan(["1E1Ep"], [5], duration=2.0, parameters=robot_set, models=("NA",), drive="dynamic")
    settings = resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"), robot_set, "cbg", 2.0, "dynamic")
    assert plan.keys[0].fingerprint == trial_fingerprint(settings.fingerprint, 5, "NA")
    assert plan.settings["conditions"]["1E1Ep"] == settings.content()
    out = tmp_path / "out"
    out.mkdir()
    claim(out, plan)
    manifest = read_manifest(out)
    assert manifest["sources"]["1E1Ep"] == dict(settings.sources)
    assert manifest["sources"]["1E1Ep"]["body.drive.model"] == "flag"


def test_a_trial_and_its_sweep_agree_on_the_settings(robot_set):
    key = make_plan(["1E1Ep"], [5], duration=2.0, parameters=robot_set, models=("A",)).keys[0]
    cfg = TrialConfig(
        load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=5, adaptive=True, duration_s=2.0, parameters=robot_set
    )
    assert key.fingerprint == trial_fingerprint(cfg.settings.fingerprint, 5, "A")


@pytest.mark.parametrize(
    "kwargs, error, words",
    [
        ({"duration_s": -1.0}, ValueError, "duration_s must be a number in (0,"),
        ({"duration_s": float("nan")}, ValueError, "duration_s must be a number"),
        ({"selector": "nope"}, ValueError, "unknown selector 'nope'; allowed:"),
        ({"parameters": "no-such-preset"}, ParameterError, "no-such-preset"),
    ],
)
def test_a_bad_flag_is_refused_before_anything_is_built(kwargs, error, words):
    with pytest.raises(error, match=None) as caught:
        resolve(load_scenario(LAYOUTS / "1E1Ep.yaml"), **kwargs)
    assert words in str(caught.value)


def test_a_bad_scenario_value_names_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text(f"extends: {LAYOUTS / '1E1Ep.yaml'}\nselector: nope\n")
    with pytest.raises(ScenarioError) as caught:
        resolve(load_scenario(path))
    assert "bad.yaml" in str(caught.value) and "selector" in str(caught.value)


def test_settings_pickle_and_copy_as_they_are(robot_set):
    import copy
    import pickle

    settings = TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), parameters=robot_set).settings
    for twin in (pickle.loads(pickle.dumps(settings)), copy.deepcopy(settings)):
        assert twin == settings and twin.sources == settings.sources and twin.content() == settings.content()
        with pytest.raises(TypeError):
            twin.sources["body"] = "me"

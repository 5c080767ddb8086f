"""The channel table: one place for everything per-channel, and the proof that a ninth channel
needs nothing but a row and its parameters."""

from pathlib import Path

import numpy as np
import pytest
import yaml

from behaviours.registry import BEHAVIOURS as BEHAVIOUR_IMPLEMENTATIONS
from robot.errors import ScenarioError
from robot.percept import Percept, ResourceView
from robot.scenario_files import load_scenario
from robot.scenario_schema import scenario_from_dict
from scenarios import LAYOUTS
from scenarios.analysis.figures import FALLBACK_COLOURS, NONE_COLOUR, channel_colour
from scenarios.cycle.settings import scenario_channels, scenario_content, validate_scenario
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording
from selection import ACTIONS, Action, IfThenElse, ParameterError, load_parameters
from selection.channel_table import ChannelTable
from selection.channels import (
    BEHAVIOURS,
    DEFAULT_CHANNEL_FILE,
    DEFAULT_CHANNELS,
    KINDS,
    channels_from_data,
    load_channels,
)
from selection.inputs import INPUTS, NEEDS
from selection.rho_laws import rho_bounds, rho_laws
from selection.saliences import salience_inputs
from tests.helpers import NINTH, NINTH_PARAMETERS


def nine_channels() -> ChannelTable:
    return channels_from_data(DEFAULT_CHANNELS.to_list() + [NINTH], "nine.yaml")


# -- conformance: every channel has everything -------------------------------------------------


@pytest.mark.parametrize("channel", list(DEFAULT_CHANNELS), ids=lambda c: c.name)
def test_every_channel_of_the_table_has_an_input_a_behaviour_a_colour_and_its_parameters(channel):
    params = load_parameters().to_dict()
    assert channel.kind in KINDS
    assert channel.input in INPUTS
    assert channel.behaviour in BEHAVIOUR_IMPLEMENTATIONS
    assert channel.resource is None or channel.resource in NEEDS
    assert channel_colour(channel.name) == channel.colour and channel.colour.startswith("#")
    assert channel.name in params["saliences"]["weights"]
    assert channel.name in params["saliences"]["persistence"]
    assert channel.name in params["motivation"]["rho0"]


def test_the_table_is_the_papers_eight_channels_and_the_old_names_derive_from_it():
    assert (
        ACTIONS
        == DEFAULT_CHANNELS.names
        == ("WanderEp", "ApproachEp", "ReloadEp", "WanderE", "ApproachE", "ReloadE", "AvoidObstacle", "Sleep")
    )
    assert [a.name for a in Action] == list(ACTIONS) and Action.ReloadE == DEFAULT_CHANNELS.index("ReloadE") == 5
    assert DEFAULT_CHANNELS.resources == ("E", "Ep")
    assert list(DEFAULT_CHANNELS.of_kind("appetitive")) == [0, 1, 3, 4]
    assert list(DEFAULT_CHANNELS.of_kind("consumptive")) == [2, 5]
    assert list(np.flatnonzero(DEFAULT_CHANNELS.mask("appetitive", resource="E"))) == [3, 4]
    assert DEFAULT_CHANNELS.find("rest") == 7 and DEFAULT_CHANNELS.find("avoidance") == 6
    assert set(BEHAVIOURS) == set(BEHAVIOUR_IMPLEMENTATIONS)
    assert load_channels(DEFAULT_CHANNEL_FILE) == DEFAULT_CHANNELS  # the strict reader agrees with the import-time one


def test_the_packaged_parameters_do_not_change_with_the_table():
    names = list(load_parameters().to_dict()["saliences"]["weights"])
    assert names == list(ACTIONS)  # recorded forms keep their order


# -- the strict loader --------------------------------------------------------------------------


@pytest.mark.parametrize(
    "change, message",
    [
        (
            {"kind": "hunting"},
            r"t.yaml: channels\[8\] \(WanderConst\).kind: unknown kind 'hunting'; allowed: "
            r"appetitive, consumptive, avoidance, rest",
        ),
        ({"behaviour": "dance"}, r"\.behaviour: unknown behaviour 'dance'; allowed: wander, approach, avoid, stop"),
        (
            {"input": "hope"},
            r"\.input: unknown input 'hope'; allowed: need_wander, approach, reload, avoid, sleep, constant",
        ),
        ({"resource": "water"}, r"\.resource: unknown resource 'water'; allowed: E, Ep or null"),
        (
            {"behaviour": "approach", "resource": None},
            r"\.resource: behaviour approach needs a resource; allowed: E, Ep",
        ),
        ({"gain": 2.0}, r"\.gain: only transfer f takes a gain \(this transfer is g\)"),
        ({"transfer": "f", "gain": 0}, r"\.gain: must be a number in \(0, 100\], got 0"),
        ({"transfer": "sigmoid"}, r"\.transfer: unknown transfer 'sigmoid'; allowed: g, f, identity"),
        ({"colour": "red"}, r"\.colour: must be a colour '#rrggbb', got 'red'"),
        ({"value": 1.5}, r"\.value: input constant needs a value: a number in \[0, 1\], got 1.5"),
        ({"value": None}, r"\.value: input constant needs a value"),
        ({"input": "need_wander"}, r"\.value: only input constant takes a value"),
        ({"name": "Sleep"}, r"channels\[8\].name: 'Sleep' is given twice"),
        ({"speed": 3}, r"channels\[8\]: unknown key 'speed'; allowed: \['name', 'kind'"),
    ],
)
def test_a_bad_row_is_one_line_naming_the_file_the_key_and_the_allowed_values(change, message):
    row = {**NINTH, **change}
    with pytest.raises(ParameterError, match=message) as err:
        channels_from_data(DEFAULT_CHANNELS.to_list() + [row], "t.yaml")
    assert "\n" not in str(err.value)


def test_a_missing_column_and_a_table_that_is_no_list_are_refused(tmp_path):
    row = {k: v for k, v in NINTH.items() if k != "colour"}
    with pytest.raises(ParameterError, match=r"channels\[0\]: missing key 'colour'; required"):
        channels_from_data([row], "t.yaml")
    path = tmp_path / "bad.yaml"
    path.write_text("channels: {a: 1}\n")
    with pytest.raises(ParameterError, match=r"bad.yaml: channels: must be a list of 1 to 64 rows"):
        load_channels(path)


# -- a ninth channel through every reader ---------------------------------------------------------


def test_a_ninth_channel_gets_a_salience_a_rho_law_a_colour_and_no_if_then_else_rule():
    table = nine_channels()
    params = load_parameters(overrides=NINTH_PARAMETERS, channels=table)
    s = salience_inputs(Percept(E=0.5, Ep=0.5, views={"E": ResourceView(seen=True)}), params.saliences)
    assert s.shape == (9,) and s[8] == 1.0
    np.testing.assert_array_equal(
        s[:8],
        salience_inputs(Percept(E=0.5, Ep=0.5, views={"E": ResourceView(seen=True)}), load_parameters().saliences),
    )
    rho = rho_laws(
        params.motivation, 0.48, 0.4
    )  # Ep scarcer than its reference: the appetitive channels of Ep rise, its ninth too
    assert rho[8] > 0.5 and rho[8] - 0.5 == pytest.approx(rho[ACTIONS.index("WanderEp")] - 0.85)
    assert rho_bounds(params.motivation)[8] == (params.motivation.rho_min, params.motivation.rho_max)
    assert channel_colour("WanderConst", table) == "#e7298a"
    ite = IfThenElse(9, channels=table)
    assert ite.decide(None, Percept(E=0.5, Ep=0.5)).efficiencies.shape == (9,)
    no_sleep = ChannelTable(tuple(c for c in DEFAULT_CHANNELS if c.kind != "rest"))
    with pytest.raises(ValueError, match="0 channels with kind=rest, input=sleep"):
        IfThenElse(channels=no_sleep)


def test_a_table_channel_without_its_parameters_is_refused_naming_the_channel():
    with pytest.raises(
        ParameterError,
        match=r"overrides: saliences.persistence has no value for channel "
        r"'WanderConst'.*saliences: \{persistence: \{WanderConst: ...\}\}",
    ):
        load_parameters(overrides={"saliences": {"weights": {"WanderConst": 0.6}}}, channels=nine_channels())
    with pytest.raises(ParameterError, match=r"saliences.weights.WanderConst: unknown channel; allowed: WanderEp"):
        load_parameters(overrides=NINTH_PARAMETERS)  # the packaged table has no such channel


def _nine_channel_scenario(tmp_path: Path, as_file: bool) -> Path:
    data = yaml.safe_load((LAYOUTS / "1E1Ep.yaml").read_text())
    rows = DEFAULT_CHANNELS.to_list() + [NINTH]
    if as_file:
        (tmp_path / "nine_channels.yaml").write_text(yaml.safe_dump({"channels": rows}))
        data["channels"] = "nine_channels.yaml"  # relative to the scenario's folder
    else:
        data["channels"] = rows
    data["selection"] = NINTH_PARAMETERS
    path = tmp_path / "nine.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


@pytest.mark.parametrize("as_file", [False, True], ids=["inline", "table_file"])
def test_a_trial_runs_with_a_ninth_channel_of_a_scenario_local_table(tmp_path, as_file):
    scenario = load_scenario(_nine_channel_scenario(tmp_path, as_file))
    validate_scenario(scenario)
    r = run_trial(TrialConfig(scenario, seed=3, duration_s=20.0, record=tmp_path / "nine.npz")).to_record()
    rec = load_recording(tmp_path / "nine.npz")
    assert rec["actions"] == [*ACTIONS, "WanderConst"]
    for key in ("saliences", "gpi", "efficiencies", "active", "rho"):
        assert rec[key].shape == (200, 9), key
    assert rec["active"][:, 8].any()  # the ninth channel is selected...
    assert (rec["effect"] == 8).any() and r["action_share"]["WanderConst"] > 0  # ...and takes effect
    assert list(r["action_share"]) == [*ACTIONS, "WanderConst", "none"]
    assert list(r["final"]["rho"]) == [*ACTIONS, "WanderConst"]
    assert r["parameters"]["selection"]["saliences"]["weights"]["WanderConst"] == 0.6
    assert scenario_content(scenario)["channels"][8] == NINTH  # the table decides the outcome: it is fingerprinted


def test_a_scenario_without_a_table_keeps_its_fingerprinted_content():
    scenario = load_scenario(LAYOUTS / "1E1Ep.yaml")
    assert scenario_channels(scenario) is DEFAULT_CHANNELS
    assert "channels" not in scenario_content(scenario)


def test_a_bad_scenario_table_is_a_scenario_error_naming_the_file_and_the_row(tmp_path):
    data = yaml.safe_load((LAYOUTS / "1E1Ep.yaml").read_text())
    data["channels"] = DEFAULT_CHANNELS.to_list() + [{**NINTH, "kind": "hunting"}]
    scenario = scenario_from_dict(data, source="nine.yaml")
    with pytest.raises(
        ScenarioError,
        match=r"^nine.yaml: channels\[8\] \(WanderConst\).kind: unknown kind 'hunting'; "
        r"allowed: appetitive",
    ):
        validate_scenario(scenario)
    data["channels"] = [r for r in DEFAULT_CHANNELS.to_list() if r["resource"] != "E"]
    with pytest.raises(ScenarioError, match=r"nine.yaml: channels: the table serves the resources \['Ep'\]"):
        scenario_channels(scenario_from_dict(data, source="nine.yaml"))
    data["channels"] = DEFAULT_CHANNELS.to_list() + [NINTH]
    with pytest.raises(ScenarioError, match=r"nine.yaml: selection: saliences.persistence has no value for channel"):
        validate_scenario(scenario_from_dict(data, source="nine.yaml"))


def test_figures_colour_any_name_without_a_key_error():
    assert channel_colour("none") == NONE_COLOUR
    colour = channel_colour("SomeChannelOfAnotherTable")
    assert colour in FALLBACK_COLOURS and colour == channel_colour("SomeChannelOfAnotherTable")


def test_parameters_and_tables_survive_pickling_for_the_sweeps_workers():
    import pickle

    params = load_parameters(overrides=NINTH_PARAMETERS, channels=nine_channels())
    again = pickle.loads(pickle.dumps(params))
    assert again == params and hash(again.channels) == hash(params.channels)
    percept = Percept(E=0.3, Ep=0.6, views={"Ep": ResourceView(seen=True, on=True, count=1)}, sfl=0.5)
    np.testing.assert_array_equal(salience_inputs(percept, again.saliences), salience_inputs(percept, params.saliences))

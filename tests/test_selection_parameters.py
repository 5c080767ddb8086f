"""parameters.yaml: loading, partial overrides and clear errors."""

import pytest
import yaml

from selection import ACTIONS, MotivationParams, ParameterError, SalienceParams, load_parameters
from selection.arbitration_params import ArbitrationParams
from selection.params_io import DEFAULT_PARAMETER_FILE


def test_packaged_file_gives_every_key_of_both_sections():
    raw = yaml.safe_load(DEFAULT_PARAMETER_FILE.read_text())
    assert set(raw) == {"saliences", "motivation", "arbitration"}
    assert set(raw["saliences"]) == set(SalienceParams.allowed_keys())
    assert set(raw["motivation"]) == set(MotivationParams.allowed_keys())
    assert set(raw["arbitration"]) == set(ArbitrationParams.allowed_keys())
    params = load_parameters()
    assert params.saliences == SalienceParams.default()
    assert dict(zip(ACTIONS, params.saliences.weights))["ReloadE"] == 0.95
    assert dict(zip(ACTIONS, params.saliences.persistence))["ReloadE"] == 0.6
    assert params.saliences.fc_input == "raw" and params.saliences.avoid_distance_m == 1.5
    assert params.motivation.period_s == 25.0 and params.motivation.count == "appearances"


def test_overrides_change_only_the_named_keys_and_channels():
    params = load_parameters(overrides={"saliences": {"weights": {"Sleep": 0.6}}, "motivation": {"window_periods": 4}})
    default = load_parameters()
    weights = dict(zip(ACTIONS, params.saliences.weights))
    assert weights["Sleep"] == 0.6
    assert {k: v for k, v in weights.items() if k != "Sleep"} == {
        k: v for k, v in zip(ACTIONS, default.saliences.weights) if k != "Sleep"
    }
    assert params.motivation.window_periods == 4
    assert params.motivation.rho0 == default.motivation.rho0


def test_a_scenario_file_overrides_the_defaults(tmp_path):
    path = tmp_path / "scenario_selection.yaml"
    path.write_text("motivation:\n  a_ref_E: 5.5\nsaliences:\n  fc_input: full\n")
    params = load_parameters(path)
    assert params.motivation.a_ref_E == 5.5 and params.saliences.fc_input == "full"
    assert load_parameters(path, overrides={"motivation": {"a_ref_E": 1.0}}).motivation.a_ref_E == 1.0


def test_to_dict_round_trips():
    params = load_parameters()
    again = load_parameters(overrides=params.to_dict())
    assert again == params
    assert yaml.safe_load(yaml.safe_dump(params.to_dict())) == params.to_dict()


@pytest.mark.parametrize(
    "overrides, message",
    [
        ({"salience": {}}, r"unknown section 'salience'; allowed: \['saliences', 'motivation', 'arbitration'\]"),
        ({"saliences": {"weight": {}}}, r"saliences.weight: unknown key; allowed: weights, persistence"),
        (
            {"saliences": {"weights": {"Nap": 0.5}}},
            r"saliences.weights.Nap: unknown channel; allowed: WanderEp, ApproachEp",
        ),
        (
            {"saliences": {"weights": [0.5] * 7}},
            r"saliences.weights: must be a mapping \{channel: number\} .* or a list of 8 numbers in that order, got a list",
        ),
        ({"motivation": {"k_sleep": "high"}}, r"motivation.k_sleep: must be a number in \[0, 100\], got 'high'"),
        (
            {"motivation": {"rho0": {"Sleep": float("nan")}}},
            r"motivation.rho0.Sleep: must be a number in \(0, 1\), got nan",
        ),
    ],
)
def test_bad_overrides_name_the_key_and_the_allowed_ones(overrides, message):
    with pytest.raises(ParameterError, match=message):
        load_parameters(overrides=overrides)


def test_errors_from_a_file_name_the_file(tmp_path):
    path = tmp_path / "bad.yaml"
    path.write_text("motivation:\n  windows: 3\n")
    with pytest.raises(ParameterError, match="bad.yaml: motivation.windows: unknown key; allowed: rho0, period_s"):
        load_parameters(path)
    with pytest.raises(ParameterError, match="cannot read"):
        load_parameters(tmp_path / "missing.yaml")


def test_complete_dict_requires_every_key():
    data = SalienceParams.default().to_dict()
    del data["sleep_threshold"]
    with pytest.raises(ParameterError, match="saliences: missing keys \\['sleep_threshold'\\]"):
        SalienceParams.from_complete_dict(data)
    data = SalienceParams.default().to_dict()
    del data["weights"]["Sleep"]
    with pytest.raises(ParameterError, match="saliences.weights: must map every channel to a number"):
        SalienceParams.from_complete_dict(data)

"""The one parameter mechanism (robot/params.py, param_spec.py, param_values.py): every
parameter class uses it, every declared value refuses what it must, and a scenario can
override the body, the behaviours and the metabolism."""

from __future__ import annotations

import dataclasses
import importlib
import math
import pkgutil
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import behaviours
import robot
import selection
from behaviours.params import BehaviourParams
from robot.body_params import BodyParams, CameraParams
from robot.errors import ScenarioError
from robot.param_spec import SOURCES, param
from robot.param_values import ParameterError
from robot.params import Params, is_context, spec_of
from robot.scenario_files import load_scenario
from scenarios.core.parameter_sets import behaviour_of
from scenarios.cycle.settings import resolve, scenario_content
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.params_table import BEGIN, END, table
from selection import CBGParams, GPRParams, MotivationParams, SalienceParams
from selection.arbitration_params import ArbitrationParams
from tests.helpers import survival_cli

REPO = Path(__file__).resolve().parents[1]
OK = "name: x\nresources: {random: {E: 1, Ep: 1}}\n"


def _all_modules():
    for package in (robot, behaviours, selection):
        for info in pkgutil.iter_modules(package.__path__, package.__name__ + "."):
            yield importlib.import_module(info.name)


def _parameter_classes() -> list[type]:
    """Every dataclass of robot/, behaviours/ and selection/ that holds parameters."""
    found = {}
    for module in _all_modules():
        for obj in vars(module).values():
            if (
                isinstance(obj, type)
                and dataclasses.is_dataclass(obj)
                and obj.__module__ == module.__name__
                and (obj.__name__.endswith("Params") or obj.__name__ == "Clocks")
            ):
                found[obj.__qualname__] = obj
    return list(found.values())


PARAMETER_CLASSES = _parameter_classes()


def _instance(cls):
    return cls.default() if hasattr(cls, "default") else cls()


def _leaves() -> list[tuple[type, str, object]]:
    """(class, field name, declaration) of every settable scalar or per-channel field."""
    out = []
    for cls in PARAMETER_CLASSES:
        for f in dataclasses.fields(cls):
            spec = spec_of(f)
            if f.init and not is_context(f) and not spec.nested:
                out.append((cls, f.name, spec))
    return out


LEAVES = _leaves()


def test_every_parameter_class_of_the_project_uses_the_mechanism():
    names = {cls.__name__ for cls in PARAMETER_CLASSES}
    expected = {
        "Clocks",
        "DriveParams",
        "CameraParams",
        "VisionParams",
        "RangeParams",
        "SensesParams",
        "BodyParams",
        "MetabolismParams",
        "BehaviourParams",
        "SalienceParams",
        "MotivationParams",
        "ArbitrationParams",
        "CBGParams",
        "GPRParams",
        "IfThenElseParams",
    }
    assert expected <= names, expected - names
    for cls in PARAMETER_CLASSES:
        assert issubclass(cls, Params), cls
        assert cls.__dataclass_params__.frozen, cls
        assert cls.group, cls
        for f in dataclasses.fields(cls):
            if is_context(f):  # what the values are read against (the channel table), not a value
                continue
            spec = spec_of(f)
            assert spec is not None, f"{cls.__name__}.{f.name} is not declared with param()"
            assert spec.source in SOURCES, (cls, f.name)
        _instance(cls)  # the defaults pass their own declarations


def _bad_values(spec) -> list:
    """Values the declaration must refuse."""
    bad = [float("nan"), float("inf"), -float("inf"), True, False, "1", None, [1.0]]
    if spec.kind is bool:
        return [0, 1, "true", None, 0.5]
    if spec.kind is str:
        return ["", "no-such-choice", 1, None, True]
    if spec.kind is int:
        bad = [v for v in bad if not isinstance(v, bool)] + [True, 2.5, 2.0]
    lo = spec.gt if spec.gt is not None else spec.ge
    hi = spec.lt if spec.lt is not None else spec.le
    if lo is not None:
        bad.append(lo if spec.gt is not None else lo - 1)
        bad.append(lo - 1e6)
    if hi is not None:
        bad.append(hi if spec.lt is not None else hi + 1)
        bad.append(hi + 1e6)
    return bad


def _good_values(spec) -> list:
    """The bounds themselves (closed ones) and values just inside (open ones)."""
    if spec.kind is bool:
        return [True, False]
    if spec.kind is str:
        return list(spec.choices)
    values = []
    for closed, opened, step in ((spec.ge, spec.gt, 1), (spec.le, spec.lt, -1)):
        if closed is not None:
            values.append(closed)
        if opened is not None:
            values.append(opened + step * (1 if spec.kind is int else max(abs(opened), 1.0) * 1e-9))
    if spec.kind is int:
        values = [int(v) for v in values]
    return values


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_every_declared_value_refuses_nan_inf_bools_strings_and_out_of_bounds(data):
    cls, name, spec = data.draw(st.sampled_from(LEAVES))
    value = data.draw(st.sampled_from(_bad_values(spec)))
    base = _instance(cls)
    if spec.channels is not None:  # one channel at a time, the others valid
        channel = data.draw(st.sampled_from(spec.channels))
        given_value = list(getattr(base, name))
        given_value[spec.channels.index(channel)] = value
        key = f"{cls.group}.{name}.{channel}"
    else:
        given_value, key = value, f"{cls.group}.{name}"
    with pytest.raises(ParameterError) as err:
        dataclasses.replace(base, **{name: given_value})
    text = str(err.value)
    assert text.startswith(f"{key}: must be "), text
    assert ", got " in text and "\n" not in text, text
    # The same through the YAML reader, under the key path it was read from.
    with pytest.raises(ParameterError) as err:
        cls.from_mapping({name: given_value}, base=base, root=f"file.{cls.group}")
    assert str(err.value).startswith(f"file.{key}: must be "), str(err.value)


@settings(max_examples=300, deadline=None)
@given(st.data())
def test_every_declared_value_accepts_its_bounds(data):
    cls, name, spec = data.draw(st.sampled_from(LEAVES))
    for value in _good_values(spec):
        checked = spec.check([value] * len(spec.channels) if spec.channels else value, name)
        expected = spec.kind(value) if spec.channels is None else (float(value),) * len(spec.channels)
        assert checked == expected and type(checked) is type(expected)


def test_a_float_field_takes_an_int_as_a_float_and_an_int_field_refuses_a_float():
    assert BehaviourParams(cruise_speed=1).cruise_speed == 1.0
    assert type(BehaviourParams(cruise_speed=1).cruise_speed) is float
    with pytest.raises(ParameterError, match=r"^camera.width: must be an integer >= 8 and <= 2000, got 80.0$"):
        CameraParams(width=80.0)
    with pytest.raises(ParameterError, match=r"^body.senses.camera.width: must be an integer"):
        BodyParams.from_mapping({"senses": {"camera": {"width": 80.0}}})


def test_a_declaration_names_a_known_provenance_tag():
    with pytest.raises(ValueError, match="unknown provenance tag 'paper2'"):
        param(1.0, source="paper2")


def test_unknown_and_missing_keys():
    with pytest.raises(ParameterError, match=r"^body.drive.speed: unknown key; allowed: model, wheel_radius, track"):
        BodyParams.from_mapping({"drive": {"speed": 1}})
    with pytest.raises(ParameterError, match=r"^body.senses.vision.on_width_deg: unknown key"):
        BodyParams.from_mapping({"senses": {"vision": {"on_width_deg": 30}}})  # recorded, not settable
    with pytest.raises(ParameterError, match=r"^behaviour: must be a mapping with keys cruise_speed, .*got a list"):
        BehaviourParams.from_mapping([1, 2])
    data = ArbitrationParams.default().to_dict()
    del data["idle"]
    with pytest.raises(ParameterError, match=r"^arbitration: missing keys \['idle'\]"):
        ArbitrationParams.from_mapping(data, complete=True)


def test_mappings_round_trip_and_partial_overrides_keep_the_rest():
    body = BodyParams.from_mapping({"drive": {"max_speed": 0.5}, "senses": {"rays": {"max_range": 4}}})
    assert body.drive.max_speed == 0.5 and body.senses.rays.max_range == 4.0
    assert body.drive.track == BodyParams().drive.track and body.clocks == BodyParams().clocks
    assert BodyParams.from_mapping(body.to_dict() | {"senses": {"rays": body.senses.rays.to_dict()}}) == body
    for cls in (SalienceParams, MotivationParams, ArbitrationParams):
        assert cls.from_mapping(cls.default().to_dict(), complete=True) == cls.default()
    assert CBGParams.from_mapping({"tau_fc": 0.1}).tau_fc == 0.1 and GPRParams.from_mapping(None) == GPRParams()


def test_cross_field_rules_name_the_key():
    with pytest.raises(ParameterError, match=r"^clocks.decision_dt: must be a whole number of physics steps"):
        BodyParams().clocks.__class__(physics_dt=0.03)
    with pytest.raises(ParameterError, match=r"^rangefinder.n_rays: must be a multiple of 4, got 6"):
        dataclasses.replace(BodyParams().senses.rays, n_rays=6)
    with pytest.raises(ParameterError, match=r"^camera.far: must be > near"):
        dataclasses.replace(BodyParams().senses.camera, far=0.01)


# -- scenario overrides ---------------------------------------------------------------------------


def _scenario(tmp_path, text: str, name: str = "s.yaml"):
    path = tmp_path / name
    path.write_text(OK + text)
    return path


def test_a_scenario_without_overrides_has_the_default_groups_and_the_same_fingerprint_data(tmp_path):
    scenario = load_scenario(_scenario(tmp_path, ""))
    assert scenario.body == BodyParams() and scenario.behaviour == {} and behaviour_of(scenario) == BehaviourParams()
    cfg = TrialConfig(scenario)
    assert cfg.settings.body == BodyParams() and cfg.settings.behaviour == BehaviourParams()
    content = scenario_content(scenario)
    assert "body" not in content and "behaviour" not in content
    settings_ = resolve(scenario, None, "cbg", 10.0).content()
    body = dataclasses.asdict(BodyParams())
    for key in ("model", "max_accel", "max_turn_accel"):  # the kinematic drive's: left out of a wheeled one's settings
        del body["drive"][key]
    assert settings_["body"] == body
    assert settings_["behaviour"] == dataclasses.asdict(BehaviourParams())


def test_a_body_override_reaches_the_trial(tmp_path):
    path = _scenario(
        tmp_path,
        "robot: {position: [0, 0], yaw_deg: 0}\nbody: {drive: {max_speed: 0.05}, senses: {camera: {hfov_deg: 90}}}\n",
    )
    scenario = load_scenario(path)
    assert scenario.body.drive.max_speed == 0.05 and scenario.body.senses.camera.hfov_deg == 90.0
    result = run_trial(TrialConfig(scenario, seed=1, duration_s=3.0)).to_record()
    recorded = result["parameters"]["body"]
    assert recorded["drive"]["max_speed"] == 0.05 and recorded["senses"]["camera"]["hfov_deg"] == 90.0
    # the wheels never exceed the override: 3 s at 0.05 m/s moves the robot at most ~0.15 m
    moved = math.dist(result["final"]["pose"][:2], (0.0, 0.0))
    assert moved <= 0.05 * 3.0 + 0.02, moved
    default = resolve(load_scenario(_scenario(tmp_path, "", "plain.yaml")), None, "cbg", 3.0).content()
    assert resolve(scenario, None, "cbg", 3.0).content()["body"] != default["body"]
    # a flag/config value still wins over the scenario's
    assert TrialConfig(scenario, body=BodyParams()).body == BodyParams()


def test_a_behaviour_override_reaches_the_behaviours(tmp_path):
    path = _scenario(tmp_path, "behaviour: {cruise_speed: 0.2, avoid_turn_rate: 0.8}\n")
    scenario = load_scenario(path)
    cfg = TrialConfig(scenario, seed=2, duration_s=2.0)
    assert cfg.settings.behaviour.cruise_speed == 0.2 and cfg.settings.behaviour.avoid_turn_rate == 0.8
    result = run_trial(cfg).to_record()
    assert result["parameters"]["behaviour"]["cruise_speed"] == 0.2
    assert resolve(scenario, None, "cbg", 2.0).content()["behaviour"]["cruise_speed"] == 0.2


def test_a_metabolism_override_is_read_by_the_same_reader(tmp_path):
    scenario = load_scenario(_scenario(tmp_path, "metabolism: {e_decay: 0.01}\n"))
    assert scenario.metabolism.e_decay == 0.01 and scenario.metabolism.sleep_decay == 0.0035


@pytest.mark.parametrize(
    "text, message",
    [
        ("body: {drive: {max_speed: -1}}\n", "body.drive.max_speed: must be a number in (0, 5], got -1"),
        (
            "body: {senses: {camera: {hfov_deg: .nan}}}\n",
            "body.senses.camera.hfov_deg: must be a number in [1, 170], got nan",
        ),
        ("body: {clocks: {physics_dt: 0.03}}\n", "body.clocks.decision_dt: must be a whole number of physics steps"),
        ("body: {senses: {rays: {n_rays: 6}}}\n", "body.senses.rays.n_rays: must be a multiple of 4, got 6"),
        ("body: {wheels: 2}\n", "body.wheels: unknown key; allowed: clocks, drive, senses, solver_iterations"),
        ("body: 3\n", "body: must be a mapping with keys clocks, drive, senses"),
        ("behaviour: {cruise_speed: fast}\n", "behaviour.cruise_speed: must be a number in (0, 2], got 'fast'"),
        ("behaviour: {avoid_speed: true}\n", "behaviour.avoid_speed: must be a number in [-2, 2], got True"),
        ("metabolism: {e_decay: 0}\n", "metabolism.e_decay: must be > 0"),
        ("metabolism: {reload_rate: 1}\n", "metabolism.reload_rate: unknown key; allowed: e_decay"),
    ],
)
def test_a_bad_override_names_the_file_and_the_key(tmp_path, text, message):
    path = _scenario(tmp_path, text, "bad.yaml")
    with pytest.raises(ScenarioError) as err:  # the body's when loaded, the behaviours' when resolved
        behaviour_of(load_scenario(path))
    assert str(err.value).startswith(f"{path}: {message}"), str(err.value)


def test_a_bad_override_exits_2_with_one_line_from_the_cli(tmp_path):
    path = _scenario(tmp_path, "body: {senses: {camera: {hfov_deg: 200}}}\n", "bad.yaml")
    record = tmp_path / "trial.npz"
    result = survival_cli(path, "--duration", "1", "--record", str(record))
    assert result.returncode == 2, result.stderr
    assert result.stderr.splitlines() == [
        f"error: {path}: body.senses.camera.hfov_deg: must be a number in [1, 170], got 200"
    ], result.stderr
    assert not record.exists()


def test_the_manuals_table_is_the_one_the_declarations_give():
    text = (REPO / "docs" / "guides" / "scenario-files.md").read_text()
    assert f"{BEGIN}\n{table()}\n{END}" in text, (
        "run: python -m scenarios.params_table --write docs/guides/scenario-files.md"
    )
    for key, _spec, _value in BodyParams.declarations():
        assert f"`{key}`" in text
    assert not math.isnan(BehaviourParams().approach_slow_width)

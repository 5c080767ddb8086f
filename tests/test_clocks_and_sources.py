"""The declared clocks reach the selector, and each quantity has one source.

- `robot.clocks.Clocks`: the loop's CBG/GPR run ``cbg_steps_per_decision`` Euler steps of
  ``cbg_dt``, i.e. exactly one decision period; the default clocks give the same
  recording, bit for bit, as the selector built without them;
- the field of view is the camera's; the on-resource width is `robot.on_resource`'s, read
  by the vision and by the approach behaviour alike.
"""

from __future__ import annotations

import math
import os
import subprocess
import sys
from dataclasses import asdict, fields, replace
from pathlib import Path

import numpy as np
import pytest

from behaviours.approach import approach
from behaviours.params import BehaviourParams
from robot.body import BodyParams
from robot.camera import CameraParams
from robot.clocks import Clocks
from robot.on_resource import ON_WIDTH, ON_WIDTH_DEG
from robot.percept import Percept, ResourceView
from robot.scenario_files import load_scenario
from robot.senses import SensesParams
from robot.vision import BlobDetector, VisionParams
from scenarios.cycle import agent, trial_result
from scenarios.cycle.agent import build_selector
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording
from selection import CBG, GPR, make_selector
from selection.basal_ganglia import rest_steps

REPO = Path(__file__).resolve().parents[1]
LAYOUT = REPO / "scenarios" / "layouts" / "1E1Ep.yaml"


# -- clocks -----------------------------------------------------------------------------


@pytest.mark.parametrize("name", ["cbg", "gpr"])
@pytest.mark.parametrize(
    "decision_dt, cbg_dt, steps", [(0.1, 0.001, 100), (0.2, 0.002, 100), (0.1, 0.0005, 200), (0.2, 0.001, 200)]
)
def test_a_model_selector_integrates_exactly_one_decision_period(name, decision_dt, cbg_dt, steps):
    clocks = Clocks(physics_dt=0.02, decision_dt=decision_dt, cbg_dt=cbg_dt)
    selector = build_selector(name, clocks)
    assert selector.steps_per_decision == steps == clocks.cbg_steps_per_decision
    assert selector.params.dt == cbg_dt
    assert math.isclose(selector.steps_per_decision * selector.params.dt, decision_dt, rel_tol=1e-12)


@pytest.mark.parametrize("name", ["wta", "ite"])
def test_selectors_without_dynamics_ignore_the_clocks(name):
    selector = build_selector(name, Clocks(decision_dt=0.2, cbg_dt=0.002))
    assert type(selector) is type(make_selector(name, 8))


def test_default_clocks_build_the_default_models():
    for model in (CBG, GPR):
        built = build_selector(model.name, Clocks())
        plain = model(8)
        assert built.params == plain.params and built.steps_per_decision == plain.steps_per_decision == 100
        np.testing.assert_array_equal(built.params.vector(), plain.params.vector())


def test_the_rest_level_is_read_after_one_second_of_the_models_dt():
    assert rest_steps(0.001) == 1000 and rest_steps(0.002) == 500 and rest_steps(0.0005) == 2000
    coarse, fine = CBG(8, dt=0.002).rest_level, CBG(8).rest_level
    assert coarse != fine and math.isclose(coarse, fine, rel_tol=1e-2)
    direct = CBG(8, dt=0.002).step(np.zeros(8), 500)[0]
    assert coarse == direct


def _trial(tmp_path, name, clocks=None, selector="cbg", duration=20.0):
    body = BodyParams() if clocks is None else BodyParams(clocks=clocks)
    path = tmp_path / f"{name}.npz"
    result = run_trial(
        TrialConfig(load_scenario(LAYOUT), seed=3, selector=selector, duration_s=duration, record=path, body=body)
    ).to_record()
    return result, load_recording(path)


def _same_recording(a, b):
    assert a.keys() == b.keys()
    for key in a:
        if key in ("meta", "actions"):
            assert a[key] == b[key], key
        else:
            np.testing.assert_array_equal(a[key], b[key], err_msg=key)


@pytest.mark.parametrize("selector", ["cbg", "gpr"])
def test_default_clocks_give_the_recording_of_the_selector_built_without_them(selector, tmp_path, monkeypatch):
    _, wired = _trial(tmp_path, "wired", selector=selector)
    _, explicit = _trial(
        tmp_path, "explicit", Clocks(physics_dt=0.02, decision_dt=0.1, cbg_dt=0.001), selector=selector
    )
    monkeypatch.setattr(agent, "build_selector", lambda name, clocks, *channels: make_selector(name, 8))  # the old loop
    _, legacy = _trial(tmp_path, "legacy", selector=selector)
    assert len(wired["time_s"]) == 200
    _same_recording(wired, explicit)
    _same_recording(wired, legacy)


def test_a_trial_with_other_clocks_hands_them_to_the_selector(tmp_path, monkeypatch):
    built = []
    real = agent.build_selector

    def spy(name, clocks, *channels):
        built.append(real(name, clocks, *channels))
        return built[-1]

    monkeypatch.setattr(agent, "build_selector", spy)
    result, rec = _trial(tmp_path, "slow", Clocks(physics_dt=0.02, decision_dt=0.2, cbg_dt=0.002), duration=4.0)
    (selector,) = built
    assert selector.steps_per_decision == 100 and selector.params.dt == 0.002
    assert result["cycles"] == 20
    np.testing.assert_allclose(np.diff(rec["time_s"]), 0.2, atol=1e-9)


# -- one field of view, one on-resource width ----------------------------------------------


def test_the_vision_has_no_field_of_view_of_its_own():
    assert "hfov_deg" not in {f.name for f in fields(VisionParams)}
    wide = BlobDetector(CameraParams(width=80, hfov_deg=90.0))
    assert math.isclose(wide._edge_angle[0], math.radians(45.0)) and math.isclose(
        wide._edge_angle[-1], -math.radians(45.0)
    )
    default = BlobDetector(80)  # a bare width: the camera's default field of view
    half = math.radians(CameraParams().hfov_deg) / 2
    assert math.isclose(default._edge_angle[0], half)


def test_the_senses_read_the_field_of_view_from_the_camera(body_factory):
    body = body_factory()
    camera = body.senses.params.camera
    assert math.isclose(body.senses.detector._edge_angle[0], math.radians(camera.hfov_deg) / 2)


def test_the_on_resource_width_has_one_source():
    assert ON_WIDTH == math.radians(ON_WIDTH_DEG) and ON_WIDTH_DEG == 45.0
    assert VisionParams().on_width_deg == ON_WIDTH_DEG  # recorded with the parameters ...
    with pytest.raises(TypeError):
        VisionParams(on_width_deg=30.0)  # ... but not a second knob
    assert "on_width" not in {f.name for f in fields(BehaviourParams)}
    assert BlobDetector(80)._on_width == ON_WIDTH
    # the approach reaches its slowest speed exactly at the vision's on-resource width
    p = BehaviourParams()
    at_on = approach(Percept(views={"E": ResourceView(seen=True, width=ON_WIDTH)}), "E", p)
    assert math.isclose(at_on.v, p.cruise_speed * p.approach_min_speed_factor)
    halfway = (p.approach_slow_width + ON_WIDTH) / 2
    assert math.isclose(
        approach(Percept(views={"E": ResourceView(seen=True, width=halfway)}), "E", p).v, p.cruise_speed * 0.5
    )


def test_the_recorded_parameters_keep_one_copy_of_each():
    body = trial_result._jsonable(asdict(BodyParams()))
    assert body["senses"]["camera"]["hfov_deg"] == 60.0
    assert body["senses"]["vision"] == {"on_width_deg": 45.0, "min_blob_px": 1}
    senses = replace(SensesParams(), camera=CameraParams(hfov_deg=90.0))
    assert BlobDetector(senses.camera, senses.vision)._edge_angle[0] == pytest.approx(math.radians(45.0))


def test_behaviours_import_neither_pybullet_nor_opencv():
    script = (
        "import sys, behaviours.approach, behaviours.repertoire\n"
        "print(sorted(m for m in ('pybullet', 'cv2') if m in sys.modules))"
    )
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    out = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=60)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"

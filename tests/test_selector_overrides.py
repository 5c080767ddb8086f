"""A scenario's ``selectors:`` key reaches the selectors' own parameters (CBG/GPR kernels, the
if-then-else thresholds, the WTA threshold), is recorded and fingerprinted only when given."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot.clocks import Clocks
from robot.param_values import ParameterError
from robot.scenario_schema import scenario_from_dict
from scenarios.cycle.agent import build_selector
from scenarios.cycle.settings import resolve, selector_overrides
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording
from selection.registry import selector_settings

REPO = Path(__file__).resolve().parents[1]


def _scenario(selectors=None, source="sel.yaml"):
    data = {"name": "sel", "arena": {"size": 15}, "resources": {"random": {"E": 1, "Ep": 1}}}
    if selectors is not None:
        data["selectors"] = selectors
    return scenario_from_dict(data, source=source)


def test_a_kernel_override_reaches_the_cbg_and_changes_what_it_selects(tmp_path):
    plain, changed = _scenario(), _scenario({"cbg": {"gamma": 0.6, "tau_gpi": 0.02}})
    selector = build_selector("cbg", Clocks(), **selector_overrides(changed, "cbg"))
    assert selector.params.gamma == 0.6 and selector.params.tau_gpi == 0.02
    assert selector.params.dt == Clocks().cbg_dt  # the loop's clock, not the configuration's
    a = run_trial(TrialConfig(plain, seed=2, duration_s=30, record=tmp_path / "a.npz")).to_record()
    b = run_trial(TrialConfig(changed, seed=2, duration_s=30, record=tmp_path / "b.npz")).to_record()
    assert not np.array_equal(load_recording(tmp_path / "a.npz")["gpi"], load_recording(tmp_path / "b.npz")["gpi"])
    assert "selectors" not in a["parameters"]
    assert b["parameters"]["selectors"] == {"cbg": {"gamma": 0.6, "tau_gpi": 0.02}}


def test_rule_and_wta_overrides_reach_their_selectors():
    ite = build_selector("ite", Clocks(), **selector_overrides(_scenario({"ite": {"sleep_above": 0.9}}), "ite"))
    assert ite.params.sleep_above == 0.9
    wta = build_selector("wta", Clocks(), **selector_overrides(_scenario({"wta": {"threshold": 0.2}}), "wta"))
    assert wta.threshold == 0.2
    gpr = selector_settings("gpr", {"config": "reference", "gamma": 0.3})["params"]
    assert gpr.gamma == 0.3


def test_the_fingerprint_follows_selectors_only_when_given():
    plain = resolve(_scenario(), None, "cbg", 60.0).content()
    assert "selectors" not in plain["scenario"]
    changed = resolve(_scenario({"cbg": {"gamma": 0.3}}), None, "cbg", 60.0).content()
    assert changed["scenario"]["selectors"] == {"cbg": {"gamma": 0.3}}


@pytest.mark.parametrize(
    "given, key, allowed",
    [
        ({"cbg": {"gama": 1.0}}, "cbg.gama", "allowed: dt, gamma"),
        ({"cbg": {"gamma": float("nan")}}, "cbg.gamma", "must be a number"),
        ({"cbg": {"dt": 0.002}}, "cbg.dt", "body.clocks.cbg_dt"),
        ({"gpr": {"config": "nope"}}, "gpr.config", "allowed: reference"),
        ({"ite": {"sleep_above": 2}}, "ite.sleep_above", "in [0, 1]"),
        ({"wta": {"threshold": True}}, "wta.threshold", "must be a number"),
        ({"wta": 3}, "wta", "must be a mapping"),
    ],
)
def test_bad_selector_parameters_name_the_key_and_what_is_allowed(given, key, allowed):
    name = next(iter(given))
    with pytest.raises(ParameterError) as err:
        selector_settings(name, given[name])
    assert str(err.value).startswith(f"{key}: ") and allowed in str(err.value)


def test_a_bad_selectors_key_is_one_line_exit_2_naming_the_file(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\narena: {size: 15}\nresources: {random: {E: 1}}\nselectors: {cbg: {gama: 1}, zz: {}}\n")
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", str(bad), "--duration", "5"],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert run.returncode == 2 and run.stdout == ""
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and str(bad) in lines[0] and "selectors" in lines[0], run.stderr
    unknown = tmp_path / "unknown.yaml"
    unknown.write_text("name: u\narena: {size: 15}\nresources: {random: {E: 1}}\nselectors: {zz: {}}\n")
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", str(unknown), "--duration", "5"],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert run.returncode == 2 and "selectors: unknown selector 'zz'; allowed: cbg, gpr, ite, wta" in run.stderr

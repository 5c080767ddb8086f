"""Short end-to-end trials of the sense-select-act loop."""

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot.scenario_files import load_scenario
from robot.scenario_schema import scenario_from_dict
from scenarios import LAYOUTS
from scenarios.cycle.trial import TrialConfig, run_trial
from scenarios.store.recorder import load_recording
from scenarios.store.results import EFFECT_NAMES, without_wall_fields
from selection import ACTIONS

REPO = Path(__file__).resolve().parents[1]


def test_same_seed_same_trial_and_recording(tmp_path):
    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    a = run_trial(TrialConfig(scenario, seed=5, adaptive=True, duration_s=120, record=tmp_path / "a.npz")).to_record()
    b = run_trial(TrialConfig(scenario, seed=5, adaptive=True, duration_s=120, record=tmp_path / "b.npz")).to_record()
    c = run_trial(TrialConfig(scenario, seed=6, adaptive=True, duration_s=120)).to_record()
    assert without_wall_fields(a) == without_wall_fields(b)
    assert without_wall_fields(a) != without_wall_fields(c)
    ra, rb = load_recording(tmp_path / "a.npz"), load_recording(tmp_path / "b.npz")
    for key in ("time_s", "pose", "E", "Ep", "saliences", "gpi", "active", "effect", "command", "rho"):
        np.testing.assert_array_equal(ra[key], rb[key])
    assert ra["meta"]["seed"] == 5 and ra["meta"]["adaptive"] is True
    assert "selection" in ra["meta"]["parameters"]


def test_the_summary_and_the_recording_agree(tmp_path):
    scenario = load_scenario(LAYOUTS / "1E1Ep.yaml")
    r = run_trial(TrialConfig(scenario, seed=2, duration_s=60, record=tmp_path / "t.npz")).to_record()
    rec = load_recording(tmp_path / "t.npz")
    assert r["cycles"] == len(rec["time_s"]) == 600
    assert set(r["action_share"]) == set(EFFECT_NAMES)
    assert sum(r["action_share"].values()) == pytest.approx(1.0)
    effect = np.where(rec["effect"] < 0, len(ACTIONS), rec["effect"])
    for k, name in enumerate(EFFECT_NAMES):
        assert r["action_share"][name] == pytest.approx(np.mean(effect == k))
    assert rec["actions"] == list(ACTIONS)
    assert rec["E"][0] == 1.0 and rec["Ep"][0] == 0.0
    assert np.isfinite(rec["gpi"]).all() and rec["saliences"].shape == (600, 8)
    assert json.loads(json.dumps(r)) == r  # JSON-able as is


def _without_reload_e(extra=()):
    scenario = load_scenario(LAYOUTS / "1E1Ep.yaml")
    return run_trial(TrialConfig(scenario, seed=1, duration_s=400, disabled=("ReloadE", *extra))).to_record()


def test_without_reload_e_the_robot_dies_at_142_9_s():
    r = _without_reload_e(extra=("Sleep",))
    assert not r["survived"]
    assert r["survival_time_s"] == pytest.approx(1 / 0.007, abs=0.1)  # one decision cycle


def test_without_reload_e_sleep_is_the_only_way_to_live_longer():
    r = _without_reload_e()
    sleep_s = r["action_share"]["Sleep"] * r["cycles"] * 0.1
    # E = 1 spent at 0.007 /s awake and 0.0035 /s asleep: T = 1/0.007 + t_sleep / 2
    assert r["survival_time_s"] == pytest.approx(1 / 0.007 + sleep_s / 2, abs=0.1)


def _dither_arena():
    """The robot faces an E resource from 0.55 m: it is on it, with Ep to convert."""
    return scenario_from_dict(
        {
            "name": "dither",
            "resources": {"placed": [{"type": "E", "position": [1.05, 0.0]}]},
            "robot": {"position": [0.0, 0.0], "yaw_deg": 0.0, "E": 0.6, "Ep": 1.0},
        },
        source="dither.yaml",
    )


def _short_reload_bouts(selector, tmp_path):
    """ReloadE bouts shorter than 0.5 s: reloads begun and broken off at once."""
    path = tmp_path / f"{selector}.npz"
    r = run_trial(TrialConfig(_dither_arena(), seed=0, selector=selector, duration_s=30, record=path)).to_record()
    reload_e = np.concatenate(([0], load_recording(path)["effect"] == ACTIONS.index("ReloadE"), [0]))
    edges = np.flatnonzero(np.diff(reload_e.astype(np.int8)))
    lengths = edges[1::2] - edges[::2]
    return int(np.sum(lengths < 5)), r


def test_the_2008_rule_dithers_at_the_e_resource_and_the_cbg_does_not(tmp_path):
    """Girard et al. 2008 §5.2: the if-then-else rule alternates ReloadE and Wander at the E
    resource (E < 1 triggers ReloadE, E = 1 triggers Wander), wasting Ep; the CBG's
    persistence carries the reload through in one bout."""
    ite, r_ite = _short_reload_bouts("ite", tmp_path)
    cbg, r_cbg = _short_reload_bouts("cbg", tmp_path)
    assert ite >= 5, ite
    assert cbg == 0, cbg
    assert r_ite["ep_consumed"] > r_cbg["ep_consumed"]  # the dithering burns Ep at a full E


@pytest.mark.parametrize("selector", ["gpr", "wta", "ite"])
def test_every_selector_runs_a_trial(selector):
    r = run_trial(
        TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=0, selector=selector, duration_s=30)
    ).to_record()
    assert r["selector"] == selector and r["cycles"] == 300


def run_cli(*args):
    return subprocess.run([sys.executable, "-m", *args], cwd=REPO, capture_output=True, text=True, timeout=300)


def test_survival_cli_json(tmp_path):
    res = run_cli(
        "scenarios.survival",
        "--scenario",
        str(LAYOUTS / "4E1Ep.yaml"),
        "--seed",
        "3",
        "--duration",
        "20",
        "--adaptive",
        "--json",
        "--record",
        str(tmp_path / "t.npz"),
        "--frames",
        str(tmp_path / "frames"),
        "--frame-every",
        "50",
        "--figure",
        str(tmp_path / "t.png"),
    )
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    for key in ("survived", "survival_time_s", "ep_consumption_rate", "action_share", "seed", "adaptive", "scenario"):
        assert key in out
    assert out["seed"] == 3 and out["adaptive"] is True and out["scenario"] == "4E1Ep"
    assert (tmp_path / "t.npz").exists() and (tmp_path / "t.png").stat().st_size > 10_000
    assert sorted(p.name for p in (tmp_path / "frames").iterdir()) == [
        "camera_00000.png",
        "camera_00001.png",
        "camera_00002.png",
        "camera_00003.png",
        "overhead_00000.png",
        "overhead_00001.png",
        "overhead_00002.png",
        "overhead_00003.png",
    ]


def test_choice_test_cli_json():
    res = run_cli("scenarios.choice_test", "--E", "0.4", "--Ep", "0.7", "--json")
    assert res.returncode == 0, res.stderr
    out = json.loads(res.stdout)
    assert out["chosen"] in ("E", "Ep", "none") and out["E"] == 0.4 and out["Ep"] == 0.7
    assert out["chosen"] == "none" or 0 < out["time_s"] < 60


@pytest.mark.parametrize(
    "args, words",
    [
        (["scenarios.survival", "--scenario", "nope.yaml"], "nope.yaml: no such file"),
        (
            ["scenarios.survival", "--scenario", "scenarios/layouts/1E1Ep.yaml", "--selector", "x"],
            "--selector: unknown selector 'x'; allowed: cbg, gpr, ite, wta",
        ),
        (["scenarios.survival", "--scenario", "scenarios/layouts/1E1Ep.yaml", "--duration", "-5"], "--duration"),
        (["scenarios.survival", "--scenario", "scenarios/layouts/1E1Ep.yaml", "--disable", "Dance"], "unknown action"),
        (
            ["scenarios.survival", "--scenario", "scenarios/layouts/1E1Ep.yaml", "--record", "/no/such/dir/t.npz"],
            "does not exist",
        ),
        (["scenarios.choice_test", "--E", "1.5", "--Ep", "0.2"], "--E: must be a number in [0, 1]"),
        (["scenarios.choice_test", "--E", "0.5"], "--Ep: required"),
        (["scenarios.choice_test", "--E", "0.5", "--Ep", "0.5", "--exposure", "9E9Ep"], "unknown condition"),
        (["scenarios.choice_test", "--E", "0.5", "--Ep", "0.5", "--rho", "nope.json"], "nope.json: no such file"),
        (["scenarios.choice_test", "--grid", "--step", "0.3"], "--step"),
    ],
)
def test_bad_arguments_are_one_line_and_exit_2(args, words):
    res = run_cli(*args)
    assert res.returncode == 2, res.stderr
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], res.stderr
    assert res.stdout == ""


def test_bad_rho_file_names_the_file_and_the_key(tmp_path):
    bad = tmp_path / "rho.json"
    bad.write_text(json.dumps({"rho": {"WanderEp": 0.5}}))
    res = run_cli("scenarios.choice_test", "--E", "0.5", "--Ep", "0.5", "--rho", str(bad))
    assert res.returncode == 2 and f"{bad}: rho: missing ApproachEp" in res.stderr


def test_a_bad_selection_override_in_a_scenario_is_one_line_and_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nresources: {random: {E: 1, Ep: 1}}\nselection: {saliences: {weights: {Dance: 1}}}\n")
    res = run_cli("scenarios.survival", "--scenario", str(bad), "--duration", "5", "--record", str(tmp_path / "t.npz"))
    assert res.returncode == 2, res.stderr
    line = res.stderr.strip()
    assert (
        "\n" not in line
        and line.startswith(f"error: {bad}: selection: ")
        and "saliences.weights.Dance: unknown channel" in line
    )
    assert "allowed" in line and not (tmp_path / "t.npz").exists()


def test_a_scenario_can_pick_the_selector_and_a_flag_overrides_it(tmp_path):
    path = tmp_path / "ite.yaml"
    path.write_text("name: ite\nresources: {random: {E: 1, Ep: 1}}\nselector: ite\n")
    scenario = load_scenario(path)
    assert run_trial(TrialConfig(scenario, seed=0, duration_s=5)).to_record()["selector"] == "ite"
    assert run_trial(TrialConfig(scenario, seed=0, duration_s=5, selector="gpr")).to_record()["selector"] == "gpr"
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nresources: {random: {E: 1, Ep: 1}}\nselector: basal\n")
    res = run_cli("scenarios.survival", "--scenario", str(bad), "--duration", "5")
    assert res.returncode == 2
    assert res.stderr.strip() == f"error: {bad}: selector: unknown selector 'basal'; allowed: cbg, gpr, ite, wta"


def test_a_committed_record_reads_as_a_typed_record_and_back():
    import json

    from scenarios.store.results import TrialRecord, record_problem

    line = (Path(__file__).resolve().parents[1] / "results" / "table1" / "results.jsonl").read_text().splitlines()[0]
    record = json.loads(line)
    typed = TrialRecord.from_json(record)
    assert record_problem(record) is None
    assert typed.result.survival_time_s == record["survival_time_s"] and typed.condition == record["condition"]
    assert typed.to_json() == record

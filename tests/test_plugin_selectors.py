"""Bring your own selector: ``--selector package.module:ClassName`` (selection/plugins.py)."""

from __future__ import annotations

import json
import subprocess
import sys
import uuid
from pathlib import Path

import numpy as np
import pytest

from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.cli import run
from scenarios.core.errors import SettingsMismatch
from scenarios.cycle.trial import TrialConfig, execute, run_trial
from scenarios.experiment import main as experiment_main
from scenarios.procedures.sweep_plan import make_plan
from scenarios.store.result_files import read_records
from selection.plugins import SelectorError, plugin_identity

ROOT = Path(__file__).resolve().parents[1]
GREEDY = "tests.plugin_selectors:Greedy"


def test_a_plugin_runs_a_trial_and_the_record_names_its_code():
    r = run_trial(
        TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=1, selector=GREEDY, duration_s=30)
    ).to_record()
    assert r["selector"] == GREEDY and r["cycles"] == 300
    identity = r["parameters"]["selector_identity"]
    assert identity == {"path": GREEDY, "version": "1.2.3", "source": plugin_identity(GREEDY)["source"]}
    assert len(identity["source"]) == 64  # the SHA-256 of its source
    assert sum(v for k, v in r["action_share"].items() if k != "none") > 0.5  # it selected things


def test_a_plugin_runs_a_tiny_experiment_with_its_own_fingerprints(tmp_path):
    code = experiment_main(
        [
            "--conditions",
            "1E1Ep",
            "--seeds",
            "0-1",
            "--duration",
            "10",
            "--selector",
            GREEDY,
            "--models",
            "NA",
            "--out",
            str(tmp_path),
            "--workers",
            "1",
            "--quiet",
            "--no-report",
        ]
    )
    assert code == 0
    records = read_records(tmp_path / "results.jsonl").records
    assert len(records) == 2 and {r["selector"] for r in records} == {GREEDY}
    cbg = make_plan(["1E1Ep"], [0, 1], models=["NA"])
    mine = make_plan(["1E1Ep"], [0, 1], GREEDY, models=["NA"])
    assert set(cbg.fingerprints).isdisjoint(mine.fingerprints)
    assert mine.settings["conditions"]["1E1Ep"]["selector_identity"]["version"] == "1.2.3"


@pytest.mark.parametrize(
    "path, message",
    [
        ("tests.plugin_selectors:WrongShape", "broke the protocol: decide returned 9 efficiencies for 8 channels"),
        ("tests.plugin_selectors:ReturnsNaN", "broke the protocol: decide raised ValueError: Decision: efficiencies"),
        ("tests.plugin_selectors:Raises", "broke the protocol: decide raised RuntimeError: the model's own bug"),
    ],
)
def test_a_selector_that_breaks_the_protocol_gets_one_clear_error_naming_it(path, message):
    with pytest.raises(
        SelectorError, match="selector '" + path.replace(".", r"\.") + "' " + message.replace("(", r"\(")
    ):
        run_trial(TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=1, selector=path, duration_s=5))


@pytest.mark.parametrize(
    "path, message",
    [
        ("tests.plugin_selectors:NotASelector", "lacks decide, reset, feedback"),
        ("tests.plugin_selectors:Nope", "has no class Nope"),
        ("no_such_module_xyz:Cls", "cannot import no_such_module_xyz"),
    ],
)
def test_a_bad_plugin_path_is_one_line_exit_2(path, message):
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", "1E1Ep", "--selector", path, "--duration", "5"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2 and run.stdout == ""
    assert len(run.stderr.strip().splitlines()) == 1 and message in run.stderr and path in run.stderr


def test_a_broken_plugin_in_a_trial_is_one_line_exit_2():
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "scenarios.survival",
            "--scenario",
            "1E1Ep",
            "--selector",
            "tests.plugin_selectors:Raises",
            "--duration",
            "5",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2, run.stderr
    assert run.stderr.strip().splitlines() == [
        "error: selector 'tests.plugin_selectors:Raises' broke the protocol: decide raised RuntimeError: "
        "the model's own bug"
    ]


def test_a_scenario_names_a_plugin_and_gives_it_keywords(tmp_path):
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: s\narena: {size: 15}\nresources: {random: {E: 1, Ep: 1}}\n"
        f"selector: '{GREEDY}'\nselectors: {{'{GREEDY}': {{}}}}\n"
    )
    r = run_trial(TrialConfig(load_scenario(scenario), seed=0, duration_s=5)).to_record()
    assert r["selector"] == GREEDY
    print(json.dumps(r["parameters"]["selector_identity"]))


def test_exposure_and_calibration_take_a_plugin_robot_with_their_own_fingerprints():
    from scenarios.procedures import calibration, exposure

    assert exposure.fingerprint("1E1Ep", 2, 30.0, selector=GREEDY) != exposure.fingerprint("1E1Ep", 2, 30.0)
    assert exposure.fingerprint("1E1Ep", 2, 30.0, selector="cbg") == exposure.fingerprint("1E1Ep", 2, 30.0)
    assert calibration.fingerprint(2, 30.0, selector=GREEDY) != calibration.fingerprint(2, 30.0)
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.exposure", "1E1Ep", "--ship", "--selector", GREEDY],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2 and "the CBG robot's" in run.stderr


# -- a plug-in is its source (issue 18, item 5) -----------------------------------------------

GREEDY_SOURCE = (Path(__file__).resolve().parent / "plugin_selectors.py").read_text()


UNVERSIONED_SOURCE = GREEDY_SOURCE.replace('__version__ = "1.2.3"', "")


def _plugin_module(tmp_path, monkeypatch, text=UNVERSIONED_SOURCE):
    """A plug-in module of its own (no __version__ unless ``text`` has one) on sys.path: its name."""
    name = f"plug_{uuid.uuid4().hex[:10]}"
    (tmp_path / f"{name}.py").write_text(text)
    monkeypatch.syspath_prepend(str(tmp_path))
    return name, tmp_path / f"{name}.py"


def test_a_plugin_without_version_edited_between_two_runs_is_not_reused(tmp_path, monkeypatch):
    (tmp_path / "code").mkdir()
    name, file = _plugin_module(tmp_path / "code", monkeypatch)
    out = tmp_path / "out"
    argv = [
        "--conditions",
        "1E1Ep",
        "--seeds",
        "0",
        "--duration",
        "2",
        "--selector",
        f"{name}:Greedy",
        "--models",
        "NA",
        "--out",
        str(out),
        "--workers",
        "1",
        "--quiet",
        "--no-report",
    ]
    assert experiment_main(argv) == 0
    assert plugin_identity(f"{name}:Greedy")["version"] is None
    file.write_text(file.read_text().replace("saliences[winner] > 0", "saliences[winner] > 0.5"))
    with pytest.raises(SettingsMismatch, match=r"selector_identity\.source"):
        experiment_main(argv)  # before: "0 trials run, 1 reused", the stale result kept
    assert len(read_records(out / "results.jsonl").records) == 1


def test_the_plugins_fingerprint_follows_its_source_even_with_a_version(tmp_path, monkeypatch):
    name, file = _plugin_module(tmp_path, monkeypatch, GREEDY_SOURCE)
    before = make_plan(["1E1Ep"], [0], f"{name}:Greedy", 5.0, models=["NA"]).fingerprints
    assert make_plan(["1E1Ep"], [0], f"{name}:Greedy", 5.0, models=["NA"]).fingerprints == before
    file.write_text(file.read_text() + "\n# the same version string, other code\n")
    assert make_plan(["1E1Ep"], [0], f"{name}:Greedy", 5.0, models=["NA"]).fingerprints != before


def test_a_helper_module_of_the_plugins_package_is_part_of_its_source(tmp_path, monkeypatch):
    package = f"plugpkg_{uuid.uuid4().hex[:10]}"
    (tmp_path / package).mkdir()
    (tmp_path / package / "__init__.py").write_text("")
    (tmp_path / package / "helpers.py").write_text("THRESHOLD = 0.0\n")
    (tmp_path / package / "model.py").write_text(
        GREEDY_SOURCE.replace('__version__ = "1.2.3"', f"from {package}.helpers import THRESHOLD")
    )
    monkeypatch.syspath_prepend(str(tmp_path))
    path = f"{package}.model:Greedy"
    before = plugin_identity(path)["source"]
    (tmp_path / package / "helpers.py").write_text("THRESHOLD = 0.5\n")
    assert plugin_identity(path)["source"] != before


def test_built_in_selectors_keep_their_settings_without_identity():
    settings = make_plan(["1E1Ep"], [0], "cbg", 5.0, models=["NA"]).settings["conditions"]["1E1Ep"]
    assert "selector_identity" not in settings


# -- a plug-in gets its own copy of its inputs (issue 18, item 10) ------------------------------


def test_a_plugin_that_writes_into_its_inputs_changes_nothing_of_the_trial():
    scenario = load_scenario(LAYOUTS / "1E1Ep.yaml")
    mine = execute(TrialConfig(scenario, seed=2, selector="tests.plugin_selectors:Scribbler", duration_s=15))
    greedy = execute(TrialConfig(scenario, seed=2, selector=GREEDY, duration_s=15))
    a, b = mine.recorder.arrays(), greedy.recorder.arrays()
    assert a.keys() == b.keys()
    for key in b:
        assert np.array_equal(a[key], b[key], equal_nan=True), key  # gpi: NaN, Greedy has none
    assert not np.all(a["saliences"] == 0.123)


def test_a_plugin_that_changes_its_keywords_does_not_change_the_scenario(tmp_path):
    path = "tests.plugin_selectors:KeepsItsKeywords"
    scenario = tmp_path / "s.yaml"
    scenario.write_text(
        "name: s\narena: {size: 15}\nresources: {random: {E: 1, Ep: 1}}\n"
        f"selectors: {{'{path}': {{weights: [1, 2]}}}}\n"
    )
    r = run_trial(TrialConfig(load_scenario(scenario), seed=0, selector=path, duration_s=1)).to_record()
    assert r["parameters"]["selectors"][path] == {"weights": [1, 2]}


# -- a broken Decision, however it was made, is one line naming the selector ----------------------


@pytest.mark.parametrize(
    "path, message",
    [
        (
            "tests.plugin_selectors:AltersItsDecision",
            "broke the protocol: decide returned a bad Decision (efficiencies (8,) and active (11,) must be 1-D arrays",
        ),
        (
            "tests.plugin_selectors:UncheckedNaN",
            "broke the protocol: decide returned a bad Decision (efficiencies must lie in [0, 1], got [nan nan",
        ),
        (
            "tests.plugin_selectors:ShortGPi",
            "broke the protocol: decide returned a bad Decision (gpi (3,) and efficiencies (8,) differ in shape)",
        ),
        ("tests.plugin_selectors:InitRaises", "InitRaises(8) raised RuntimeError: cannot build my model"),
    ],
)
def test_a_bad_decision_is_one_line_exit_2_from_a_command(path, message, capsys):
    with pytest.raises(SystemExit) as exit_:
        run(
            __import__("scenarios.survival", fromlist=["main"]).main,
            ["--scenario", "1E1Ep", "--selector", path, "--duration", "2"],
        )
    err = capsys.readouterr().err.splitlines()
    assert exit_.value.code == 2 and len(err) == 1, err
    assert err[0].startswith(f"error: selector '{path}'") and message in err[0], err


def test_a_sweep_of_a_plugin_whose_constructor_raises_is_one_line_exit_2(tmp_path, capsys):
    path = "tests.plugin_selectors:InitRaises"
    with pytest.raises(SystemExit) as exit_:
        run(
            experiment_main,
            [
                "--conditions",
                "1E1Ep",
                "--seeds",
                "0-1",
                "--duration",
                "2",
                "--selector",
                path,
                "--models",
                "NA",
                "--out",
                str(tmp_path),
                "--workers",
                "1",
                "--quiet",
            ],
        )
    err = capsys.readouterr().err.splitlines()
    assert exit_.value.code == 2, err
    assert err[-1].startswith(
        "error: every one of the 2 trials crashed, nothing to report (the first: "
        f"SelectorError: selector '{path}': InitRaises(8) raised RuntimeError: cannot build my "
        "model)"
    ), err
    assert err[-1].endswith(f"see {tmp_path / 'errors.jsonl'}") and "Traceback" not in "\n".join(err)
    assert len((tmp_path / "errors.jsonl").read_text().splitlines()) == 2

"""Results name files relative to the repository, never by a machine's absolute path."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

from scenarios.repath import main, relative_text

ROOT = Path(__file__).resolve().parents[1]


def test_an_absolute_checkout_path_loses_its_machine_part():
    assert relative_text('"/home/a/b/scenarios/layouts/1E1Ep.yaml"') == ('"scenarios/layouts/1E1Ep.yaml"', 1)
    assert relative_text("base `/w/selection/parameters.yaml`;") == ("base `selection/parameters.yaml`;", 1)
    for same in ("/tmp/x/arena.yaml", "scenarios/layouts/x.yaml", "http://host/a/scenarios/b", "a/b/results/c"):
        assert relative_text(same) == (same, 0)


def test_repath_rewrites_a_folder_and_check_says_what_is_left(tmp_path, capsys):
    (tmp_path / "sub").mkdir()
    record = {"scenario_file": "/srv/checkout/scenarios/layouts/4E1Ep.yaml", "seed": 1}
    (tmp_path / "sub" / "results.jsonl").write_text(json.dumps(record) + "\n")
    (tmp_path / "notes.txt").write_text("/srv/checkout/scenarios/x\n")  # not a result format: left alone
    assert main([str(tmp_path), "--check"]) == 1
    assert main([str(tmp_path)]) == 0
    assert (
        json.loads((tmp_path / "sub" / "results.jsonl").read_text())["scenario_file"] == "scenarios/layouts/4E1Ep.yaml"
    )
    assert (tmp_path / "notes.txt").read_text() == "/srv/checkout/scenarios/x\n"
    assert main([str(tmp_path), "--check"]) == 0


def test_no_committed_result_names_a_machine_path():
    done = subprocess.run(
        [sys.executable, "-m", "scenarios.repath", "results", "--check"], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stdout


def test_a_trial_names_its_scenario_file_relative_to_the_repository():
    from robot.scenario_files import load_scenario
    from scenarios import LAYOUTS
    from scenarios.cycle.trial import TrialConfig, run_trial

    result = run_trial(TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), seed=0, duration_s=0.5))
    assert result.scenario_file == "scenarios/layouts/1E1Ep.yaml"


def test_a_missing_folder_is_one_line_and_exit_2():
    done = subprocess.run(
        [sys.executable, "-m", "scenarios.repath", "no/such/folder"], cwd=ROOT, capture_output=True, text=True
    )
    assert done.returncode == 2 and done.stderr.strip() == "error: no/such/folder: not a folder"

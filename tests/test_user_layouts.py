"""Your own layouts through the whole pipeline: scenario files as experiment conditions, seeds
from ranges, a reference of one's own for the calibration, the choice test on one's own arena,
shipped scenarios by name from any folder."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from scenarios.experiment import main as experiment_main
from scenarios.procedures import calibration
from scenarios.store.result_files import read_records

ROOT = Path(__file__).resolve().parents[1]
ARENA = """name: pillars
arena: {size: 12.0}
obstacles:
  - {position: [-3.0, -3.0], size: [1.0, 1.0]}
  - {position: [3.0, 3.0], size: [1.0, 1.0]}
resources: {random: {E: 2, Ep: 2}, wall_clearance: 1.0}
robot: {position: random, yaw_deg: random, E: 1.0, Ep: 0.0}
duration_s: 1800
"""


@pytest.fixture
def arena(tmp_path):
    path = tmp_path / "pillars.yaml"
    path.write_text(ARENA)
    return path


def test_a_scenario_file_runs_through_the_experiment_and_gets_its_table1_row(tmp_path, arena):
    out = tmp_path / "out"
    code = experiment_main(
        [
            "--conditions",
            str(arena),
            "1E1Ep",
            "--seeds",
            "100-101",
            "--duration",
            "20",
            "--out",
            str(out),
            "--workers",
            "1",
            "--quiet",
        ]
    )
    assert code == 0
    records = read_records(out / "results.jsonl").records
    assert {(r["condition"], r["seed"]) for r in records} == {(c, s) for c in (str(arena), "1E1Ep") for s in (100, 101)}
    assert {r["scenario"] for r in records} == {"pillars", "1E1Ep"}
    rows = [line for line in (out / "table1.md").read_text().splitlines() if line.startswith(f"| {arena} |")]
    main = [line for line in rows if "[–]" in line]  # Table 1's rows: no paper values for this arena
    assert [line.split(" | ")[1] for line in main] == ["NA", "A"] and len(rows) == 7  # + intervals, KS, action shares


def test_a_bad_condition_file_or_name_is_refused(tmp_path, capsys):
    from scenarios.core.errors import InputError

    with pytest.raises(InputError, match="unknown condition 'nope'; allowed: 1E1Ep"):
        experiment_main(["--conditions", "nope", "--out", str(tmp_path / "x")])
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: bad\narena: {size: -1}\n")
    from robot.errors import ScenarioError

    with pytest.raises(ScenarioError, match="arena.size"):
        experiment_main(["--conditions", str(bad), "--seeds", "0", "--out", str(tmp_path / "y")])


def test_the_calibration_reference_can_be_ones_own_arena(arena):
    default = calibration.fingerprint(2, 30.0)
    mine = calibration.fingerprint(2, 30.0, reference=str(arena))
    assert mine != default and calibration.fingerprint(2, 30.0, reference="1E1Ep") == default


def test_calibrate_write_with_a_reference_needs_a_parameter_set_of_ones_own(arena):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "scenarios.calibrate",
            "--reference",
            str(arena),
            "--seeds",
            "1",
            "--duration",
            "30",
            "--write",
        ],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2 and "give --parameters FILE" in run.stderr


def test_shipped_scenarios_by_name_from_any_folder(tmp_path):
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", "4E1Ep", "--duration", "3"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert run.returncode == 0 and run.stdout.startswith("4E1Ep, seed 0, cbg NA: "), run.stderr
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", "no-such-world", "--duration", "3"],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert run.returncode == 2 and "no such file, nor a shipped scenario (1E1Ep, 4E1Ep, 1E4Ep" in run.stderr


def test_the_choice_test_runs_on_ones_own_arena(tmp_path):
    own = tmp_path / "choice.yaml"
    own.write_text(
        "name: mine\narena: {size: 8.0}\nresources:\n  placed:\n    - {type: E, position: [2.0, 1.5]}\n"
        "    - {type: Ep, position: [2.0, -1.5]}\nrobot: {position: [-1.0, 0.0], yaw_deg: 0}\n"
        "duration_s: 30\n"
    )
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.choice_test", "--E", "0.2", "--Ep", "0.9", "--scenario", str(own)],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 0 and "chose E" in run.stdout, run.stderr
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.choice_test", "--E", "0.2", "--Ep", "0.9", "--scenario", "1E1Ep"],
        capture_output=True,
        text=True,
        cwd=ROOT,
    )
    assert run.returncode == 2 and "cannot mirror" in run.stderr

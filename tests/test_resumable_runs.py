"""Choice grids, calibrations and exposures keep every finished run and resume (issue 18).

They used to keep nothing until the end: an interruption lost every finished run. Each
finished run is now appended at once as one JSON line keyed by its fingerprint
(`scenarios.procedures.runs`); the same call again runs only the others; Ctrl-C exits 130
with them kept, and nothing half-written.
"""

from __future__ import annotations

import json

import pytest

from scenarios import choice_test as choice_cli
from scenarios.cli import run
from scenarios.procedures import calibration, conditions, exposure, runs
from scenarios.procedures import choice_grid as grid

FAST = "motivation:\n  period_s: 5.0\n"


@pytest.fixture(autouse=True)
def private_cache(tmp_path, monkeypatch):
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))


def interrupt_at(monkeypatch, module, name, at: int):
    """Make ``module.name`` raise KeyboardInterrupt on its ``at``-th call (1-based; 0: never);
    return the list of the items it was called with. Wrapping it again counts anew (the
    first wrapper, past its count, only passes calls through)."""
    real = getattr(module, name)
    calls = []

    def wrapped(item):
        calls.append(item)
        if len(calls) == at:
            raise KeyboardInterrupt
        return real(item)

    monkeypatch.setattr(module, name, wrapped)
    return calls


def lines(path):
    return [json.loads(line) for line in path.read_text().splitlines()] if path.exists() else []


def test_an_interrupted_grid_keeps_its_finished_runs_and_resumes(tmp_path, monkeypatch):
    rho = exposure.rho_for("rho0")
    interrupt_at(monkeypatch, grid, "_run", 2)
    with pytest.raises(KeyboardInterrupt):
        grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1)
    assert not list(tmp_path.glob("choice_rho0.json")) and not list(tmp_path.glob("choice_rho0.csv"))
    kept = list(tmp_path.glob("choice_rho0.*.runs.jsonl"))
    assert len(kept) == 1 and len(lines(kept[0])) == 1  # the first run (the arena as shipped), kept
    again = interrupt_at(monkeypatch, grid, "_run", 0)
    summary = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1)
    assert [mirror for _, mirror in again] == [True]  # only the run that was missing
    assert summary["cells"] == 1 and not kept[0].exists()  # the map holds it all: the progress file goes


def test_an_interrupted_grid_command_exits_130_and_the_same_command_resumes(tmp_path, monkeypatch, capsys):
    argv = ["--grid", "--step", "0.5", "--time-limit", "2", "--workers", "1", "--out", str(tmp_path / "maps")]
    interrupt_at(monkeypatch, grid, "_run", 2)
    with pytest.raises(SystemExit) as exit_:
        run(choice_cli.main, argv)
    assert exit_.value.code == 130 and capsys.readouterr().err.strip() == "interrupted"
    assert not (tmp_path / "maps" / "choice_rho0.json").exists()
    calls = interrupt_at(monkeypatch, grid, "_run", 0)
    with pytest.raises(SystemExit) as exit_:
        run(choice_cli.main, argv)
    assert exit_.value.code == 0 and len(calls) == 1
    assert json.loads((tmp_path / "maps" / "choice_rho0.json").read_text())["cells"] == 1


def test_a_damaged_kept_run_is_run_again_with_one_warning(tmp_path, monkeypatch, capsys):
    rho = exposure.rho_for("rho0")
    interrupt_at(monkeypatch, grid, "_run", 2)
    with pytest.raises(KeyboardInterrupt):
        grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1)
    kept = next(tmp_path.glob("choice_rho0.*.runs.jsonl"))
    entry = lines(kept)[0]
    entry["result"]["chosen"] = "X"
    kept.write_text(json.dumps(entry) + "\n" + '{"run": "torn')
    calls = interrupt_at(monkeypatch, grid, "_run", 0)
    grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1)
    assert len(calls) == 2
    warning = [line for line in capsys.readouterr().err.splitlines() if "unusable" in line]
    assert len(warning) == 1 and "line 1 (not a run)" in warning[0] and "line 2 (torn" in warning[0]


def test_an_interrupted_calibration_resumes_from_its_finished_trials(tmp_path, monkeypatch):
    params = tmp_path / "p.yaml"
    params.write_text(FAST)
    calls = interrupt_at(monkeypatch, conditions, "run_one", 2)
    with pytest.raises(KeyboardInterrupt):
        calibration.measure(2, 10.0, workers=1, parameters=str(params))
    fp = calibration.fingerprint(2, 10.0, str(params))
    progress = tmp_path / "cache" / "adaptive-motivation-cbg" / f"calibration-{fp}.runs.jsonl"
    assert len(lines(progress)) == 1
    calls = interrupt_at(monkeypatch, conditions, "run_one", 0)
    resumed = calibration.measure(2, 10.0, workers=1, parameters=str(params))
    assert [k.seed for k in calls] == [calibration.SEED_OFFSET + 1] and not progress.exists()
    fresh = calibration.measure(2, 10.0, workers=1, parameters=str(params), reuse=False)
    assert resumed["a_ref_E"] == fresh["a_ref_E"] and resumed["a_ref_Ep"] == fresh["a_ref_Ep"]


def test_an_interrupted_exposure_resumes_from_its_finished_runs(tmp_path, monkeypatch):
    calls = interrupt_at(monkeypatch, conditions, "run_one", 2)
    with pytest.raises(KeyboardInterrupt):
        exposure.compute("1E1Ep", 2, 5.0, workers=1)
    progress = exposure.progress_file("1E1Ep", exposure.fingerprint("1E1Ep", 2, 5.0))
    assert len(lines(progress)) == 1 and lines(progress)[0]["result"]["seed"] == exposure.SEED_BASE
    calls = interrupt_at(monkeypatch, conditions, "run_one", 0)
    data = exposure.compute("1E1Ep", 2, 5.0, workers=1)
    assert [k.seed for k in calls] == [exposure.SEED_BASE + 1]
    exposure.finished(data)
    assert not progress.exists()


def test_kept_runs_of_other_settings_are_not_reused(tmp_path):
    path = tmp_path / "runs.jsonl"
    path.write_text(json.dumps({"run": "other", "result": 1}) + "\n")
    out = runs.run_kept(lambda x: x * 10, [("a", 1), ("b", 2)], path, lambda r: r, lambda k, r: int(r), workers=1)
    assert out == [10, 20] and [e["run"] for e in lines(path)] == ["other", "a", "b"]
    again = runs.run_kept(
        lambda x: pytest.fail("ran"), [("a", 1), ("b", 2)], path, lambda r: r, lambda k, r: int(r), workers=1
    )
    assert again == [10, 20]

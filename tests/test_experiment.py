"""The sweep: results appended as they finish, resumable, crash-tolerant; the report; Dask."""

import json
import subprocess
import sys
from pathlib import Path

import pytest

from scenarios.procedures import sweep as sweep_module
from scenarios.procedures.sweep import sweep
from scenarios.procedures.sweep_plan import TrialKey, plan
from scenarios.store.result_files import read_records
from scenarios.store.results import without_wall_fields


def read_results(path):
    return read_records(path).records


REPO = Path(__file__).resolve().parents[1]
TINY = dict(conditions=["1E1Ep"], environments=2, duration=20.0)


def _by_key(records):
    return {TrialKey.of(r): without_wall_fields(r) for r in records}


def test_a_sweep_runs_na_and_a_on_every_seed_and_records_its_parameters(tmp_path):
    counts = sweep(tmp_path, workers=2, progress=False, **TINY)
    assert counts["ran"] == 4 and counts["crashed"] == 0
    records = read_results(tmp_path / "results.jsonl")
    assert sorted((r["seed"], r["model"]) for r in records) == [(0, "A"), (0, "NA"), (1, "A"), (1, "NA")]
    for r in records:
        assert r["adaptive"] == (r["model"] == "A") and r["duration_s"] == 20.0
        assert "selection" in r["parameters"] and r["parameters"]["selection"]["motivation"]["rho0"]
    # NA and A of one seed share the layout
    layouts = {(r["seed"], r["model"]): r["layout"] for r in records}
    assert layouts[(0, "NA")] == layouts[(0, "A")] and layouts[(0, "NA")] != layouts[(1, "NA")]


def test_rerunning_reuses_finished_trials_and_a_torn_last_line_is_rerun(tmp_path):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    path = tmp_path / "results.jsonl"
    lines = path.read_bytes().splitlines(keepends=True)
    path.write_bytes(b"".join(lines[:-1]) + lines[-1][: len(lines[-1]) // 2])  # a kill mid-write
    assert len(read_results(path)) == 3
    counts = sweep(tmp_path, workers=1, progress=False, **TINY)
    assert counts == {**counts, "ran": 1, "reused": 3, "crashed": 0}
    records = read_results(path)
    assert len(records) == 4 and len(path.read_bytes().splitlines()) == 4
    assert sweep(tmp_path, workers=1, progress=False, **TINY)["ran"] == 0


def test_a_crashing_trial_is_reported_and_the_rest_go_on(tmp_path, monkeypatch):
    real = sweep_module.run_one

    def flaky(key):
        if key.seed == 1 and key.model == "A":
            raise RuntimeError("boom")
        return real(key)

    monkeypatch.setattr(sweep_module, "run_one", flaky)
    counts = sweep(tmp_path, workers=1, progress=False, **TINY)
    assert counts["ran"] == 3 and counts["crashed"] == 1
    errors = [json.loads(line) for line in (tmp_path / "errors.jsonl").read_text().splitlines()]
    assert errors[0]["error"] == "RuntimeError: boom" and errors[0]["key"]["seed"] == 1
    monkeypatch.setattr(sweep_module, "run_one", real)
    assert sweep(tmp_path, workers=1, progress=False, **TINY)["ran"] == 1  # the crashed one, retried


def test_the_report_is_rebuilt_from_results_jsonl_alone(tmp_path):
    sweep(tmp_path, workers=2, progress=False, **TINY)
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.report", str(tmp_path)], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 0, res.stderr
    md = (tmp_path / "table1.md").read_text()
    assert "| 1E1Ep | NA | 2 |" in md and "| 1E1Ep | A | 2 |" in md and "[926.5]" in md
    assert "Kolmogorov" in md
    csv = (tmp_path / "table1.csv").read_text().splitlines()
    assert csv[0].startswith("condition,model,trials,mean_T_survival_s,mean_C_Ep,n_survived,sleep_share")
    assert any("KS NA vs A: C_Ep" in line for line in csv)
    for name in ("survival.png", "consumption.png", "action_shares.png"):
        assert (tmp_path / name).stat().st_size > 5_000


@pytest.mark.parametrize(
    "args, words",
    [
        (["--conditions", "9E9Ep", "--out", "{tmp}/x"], "unknown condition"),
        (["--environments", "0", "--out", "{tmp}/x"], "--environments"),
        (["--workers", "-1", "--out", "{tmp}/x"], "--workers"),  # 0 is every core
        (["--scheduler", "localhost", "--out", "{tmp}/x"], "--scheduler: expected an address"),
    ],
)
def test_bad_sweep_arguments(tmp_path, args, words):
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.experiment", *[a.format(tmp=tmp_path) for a in args]],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=120,
    )
    assert res.returncode == 2 and words in res.stderr and len(res.stderr.strip().splitlines()) == 1
    assert not (tmp_path / "x").exists()


def test_report_of_a_folder_without_results(tmp_path):
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.report", str(tmp_path)], cwd=REPO, capture_output=True, text=True, timeout=120
    )
    assert res.returncode == 2 and "no results.jsonl" in res.stderr


def test_a_dask_cluster_on_loopback_gives_the_same_results(tmp_path):
    distributed = pytest.importorskip("distributed")
    with distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
    ) as cluster:
        assert cluster.scheduler_address.startswith("tcp://127.0.0.1:")
        counts = sweep(tmp_path / "dask", scheduler=cluster.scheduler_address, progress=False, **TINY)
    assert counts["ran"] == 4
    sweep(tmp_path / "local", workers=2, progress=False, **TINY)
    dask_results = _by_key(read_results(tmp_path / "dask" / "results.jsonl"))
    local_results = _by_key(read_results(tmp_path / "local" / "results.jsonl"))
    assert set(dask_results) == set(plan(TINY["conditions"], 2, "cbg", 20.0))
    assert dask_results == local_results


def test_a_sweep_every_trial_of_which_crashed_ends_with_one_line(tmp_path, monkeypatch, capsys):
    """Not the report's traceback over an empty folder: one line naming errors.jsonl, exit 1 for a bug."""
    from scenarios.cli import run
    from scenarios.experiment import main

    def broken(key):
        raise RuntimeError("a bug\nover two lines")

    monkeypatch.setattr(sweep_module, "run_one", broken)
    with pytest.raises(SystemExit) as exit_:
        run(
            main,
            [
                "--conditions",
                "1E1Ep",
                "--seeds",
                "0",
                "--duration",
                "2",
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
    assert exit_.value.code == 1, err
    assert err[-1] == (
        f"error: every one of the 1 trials crashed, nothing to report (the first: RuntimeError: a bug "
        f"over two lines); see {tmp_path / 'errors.jsonl'}"
    )
    assert len((tmp_path / "errors.jsonl").read_text().splitlines()) == 1
    assert not (tmp_path / "table1.md").exists()

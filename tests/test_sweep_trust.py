"""Results you can trust: one experiment per folder, fingerprints, the lock, bad lines, full disks."""

import errno
import json
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import pytest

from scenarios.analysis import report
from scenarios.cli import run
from scenarios.core.errors import SettingsMismatch
from scenarios.cycle import settings as settings_module
from scenarios.experiment import main as experiment_main
from scenarios.procedures import calibration, exposure, sweep_plan
from scenarios.procedures import choice_grid as grid
from scenarios.procedures import sweep as sweep_module
from scenarios.procedures.sweep import sweep
from scenarios.procedures.sweep_plan import make_plan
from scenarios.store.cache import read_cached
from scenarios.store.lock import FolderBusy, FolderLock
from scenarios.store.result_files import JsonlAppender, read_records
from scenarios.store.results import record_problem

REPO = Path(__file__).resolve().parents[1]
TINY = dict(conditions=["1E1Ep"], environments=2, duration=10.0)


def cli(module, *args, timeout=300):
    return subprocess.run(
        [sys.executable, "-m", module, *map(str, args)], cwd=REPO, capture_output=True, text=True, timeout=timeout
    )


def one_line_error(res, *words, code=2):
    assert res.returncode == code, (res.returncode, res.stderr)
    lines = res.stderr.strip().splitlines()
    # "error: ..." (scenarios.cli.run), or argparse's "python -m scenarios.X: error: argument --flag: ..."
    assert len(lines) == 1 and re.match(r"(python -m scenarios\.\w+: )?error: ", lines[0]), res.stderr
    for w in words:
        assert w in lines[0], (w, lines[0])
    assert "Traceback" not in res.stderr


@pytest.fixture
def layouts(tmp_path, monkeypatch):
    """Condition files in a private folder, so a test can edit them."""
    folder = tmp_path / "layouts"
    folder.mkdir()
    for name in ("1E1Ep", "choice"):
        (folder / f"{name}.yaml").write_text((REPO / "scenarios" / "layouts" / f"{name}.yaml").read_text())
    monkeypatch.setattr(sweep_plan, "condition_path", lambda c: folder / f"{c}.yaml")  # planned
    monkeypatch.setattr(sweep_module, "condition_path", lambda c: folder / f"{c}.yaml")  # run
    monkeypatch.setattr(exposure, "condition_path", lambda c: folder / f"{c}.yaml")
    return folder


# -- 1. a folder holds one experiment, exactly -----------------------------------------------------


def test_a_rerun_with_another_duration_is_refused_naming_it_and_fresh_sets_the_old_aside(tmp_path):
    out = tmp_path / "d"
    assert sweep(out, workers=1, progress=False, **TINY)["ran"] == 4
    before = (out / "results.jsonl").read_bytes()
    res = cli(
        "scenarios.experiment",
        "--conditions",
        "1E1Ep",
        "--environments",
        2,
        "--duration",
        20,
        "--out",
        out,
        "--quiet",
        "--no-report",
    )
    one_line_error(res, "duration_s 10.0 -> 20.0", "--fresh", "another --out")
    assert (out / "results.jsonl").read_bytes() == before  # nothing touched
    counts = sweep(out, workers=1, progress=False, fresh=True, **{**TINY, "duration": 5.0})
    assert counts["ran"] == 4 and counts["reused"] == 0 and counts["set_aside"]
    aside = Path(counts["set_aside"])
    assert (aside / "results.jsonl").read_bytes() == before and (aside / "manifest.json").exists()
    assert {r["duration_s"] for r in read_records(out / "results.jsonl").records} == {5.0}


def test_a_rerun_with_another_selector_is_refused(tmp_path):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    with pytest.raises(SettingsMismatch, match=r"selector cbg -> wta"):
        sweep(tmp_path, workers=1, progress=False, selector="wta", **TINY)


def test_fingerprints_follow_every_setting_that_decides_a_trial(layouts, monkeypatch):
    base = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    assert len(set(base.fingerprints)) == 4  # seeds and models tell trials apart
    assert make_plan(["1E1Ep"], [0, 1], "cbg", 10.0).fingerprints == base.fingerprints  # deterministic
    changed = {
        "seed": make_plan(["1E1Ep"], [2, 3], "cbg", 10.0),
        "selector": make_plan(["1E1Ep"], [0, 1], "gpr", 10.0),
        "duration": make_plan(["1E1Ep"], [0, 1], "cbg", 11.0),
    }
    path = layouts / "1E1Ep.yaml"
    text = path.read_text()
    path.write_text(text + "metabolism: {e_decay: 0.008}\n")  # the file's content, not its name
    changed["scenario content"] = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    path.write_text(text + "selection: {saliences: {weights: {Sleep: 0.6}}}\n")
    changed["selection override"] = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    path.write_text(text + "behaviour: {cruise_speed: 0.41}\n")
    changed["behaviour override"] = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    path.write_text(text + "body: {senses: {camera: {hfov_deg: 61}}}\n")
    changed["body override"] = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    path.write_text(text)
    with monkeypatch.context() as patched:  # the version a condition's Settings.content() carries
        patched.setattr(settings_module, "__version__", "9.9.9")
        changed["project version"] = make_plan(["1E1Ep"], [0, 1], "cbg", 10.0)
    for what, p in changed.items():
        assert not set(p.fingerprints) & set(base.fingerprints), what
    # a comment or the key order of the file decides nothing
    path.write_text("# a comment\n" + text)
    assert make_plan(["1E1Ep"], [0, 1], "cbg", 10.0).fingerprints == base.fingerprints


def test_changing_a_selection_parameter_refuses_the_folder_and_names_the_key(tmp_path, layouts):
    out = tmp_path / "d"
    sweep(out, workers=1, progress=False, **TINY)
    path = layouts / "1E1Ep.yaml"
    path.write_text(path.read_text() + "selection: {saliences: {weights: {Sleep: 0.6}}}\n")
    with pytest.raises(
        SettingsMismatch, match=r"conditions\.1E1Ep\.selection\.saliences\.weights\.Sleep 0\.55 -> 0\.6"
    ):
        sweep(out, workers=1, progress=False, **TINY)


def test_the_report_counts_only_planned_trials_once_and_skips_bad_lines(tmp_path, capsys):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    path = tmp_path / "results.jsonl"
    lines = path.read_text().splitlines(keepends=True)
    foreign = json.loads(lines[0])
    foreign["fingerprint"] = "f" * 20  # a valid record of some other experiment
    path.write_text(
        lines[0]
        + '{"condition": "1E1Ep"}\n'
        + "not json\n"
        + lines[0]
        + json.dumps(foreign)
        + "\n"
        + "".join(lines[1:])
    )
    capsys.readouterr()
    report.build_report(tmp_path)
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "skipped 2 unusable line(s)" in err[0] and "line 2 (no 'fingerprint')" in err[0]
    md = (tmp_path / "table1.md").read_text()
    assert "| 1E1Ep | NA | 2 |" in md and "| 1E1Ep | A | 2 |" in md  # duplicate and foreign lines not counted
    assert "Planned settings (manifest.json): selector cbg, duration 10 s, seeds 0, 1" in md
    # and the resume reuses the four valid trials, runs nothing
    assert sweep(tmp_path, workers=1, progress=False, **TINY)["ran"] == 0


def test_report_of_a_corrupt_manifest_is_one_line(tmp_path):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    (tmp_path / "manifest.json").write_text("{not json")
    one_line_error(cli("scenarios.report", tmp_path), "manifest.json", "not JSON", "--fresh")


def test_a_folder_with_results_but_no_manifest_is_refused(tmp_path):
    (tmp_path / "results.jsonl").write_text('{"seed": 0}\n')
    res = cli(
        "scenarios.experiment",
        "--conditions",
        "1E1Ep",
        "--environments",
        1,
        "--duration",
        5,
        "--out",
        tmp_path,
        "--quiet",
        "--no-report",
    )
    one_line_error(res, "no manifest.json", "scenarios.migrate")
    assert (tmp_path / "results.jsonl").read_text() == '{"seed": 0}\n'


def test_the_committed_table1_is_fully_reused_and_any_change_reuses_none():
    folder = REPO / "results" / "table1"
    the_plan = make_plan(["1E1Ep", "4E1Ep", "1E4Ep"], range(50), "cbg", 1800.0)
    stored = {r["fingerprint"] for r in read_records(folder / "results.jsonl").records}
    assert set(the_plan.fingerprints) == stored and len(stored) == 300
    manifest = json.loads((folder / "manifest.json").read_text())
    assert manifest["fingerprints"] == the_plan.fingerprints
    other = make_plan(["1E1Ep", "4E1Ep", "1E4Ep"], range(50), "cbg", 1799.0)
    assert not set(other.fingerprints) & stored


# -- 2. concurrency and faults --------------------------------------------------------------------


def test_a_second_sweep_on_a_busy_folder_is_refused_naming_the_process(tmp_path):
    with FolderLock(tmp_path):
        res = cli(
            "scenarios.experiment",
            "--conditions",
            "1E1Ep",
            "--environments",
            1,
            "--duration",
            5,
            "--out",
            tmp_path,
            "--quiet",
            "--no-report",
        )
        one_line_error(res, f"in use by process {os.getpid()}", "--wait")
        with pytest.raises(FolderBusy):
            with FolderLock(tmp_path):
                pass
    assert not (tmp_path / "results.jsonl").exists()


def test_wait_queues_behind_the_lock_holder(tmp_path):
    lock = FolderLock(tmp_path).__enter__()
    threading.Timer(1.0, lock.__exit__, (None, None, None)).start()
    t0 = time.monotonic()
    counts = sweep(tmp_path, workers=1, progress=False, wait=True, conditions=["1E1Ep"], environments=1, duration=5.0)
    assert time.monotonic() - t0 >= 0.9 and counts["ran"] == 2


def test_a_full_disk_stops_the_sweep_keeping_every_finished_trial(tmp_path, monkeypatch, capsys):
    real = JsonlAppender.append
    calls = {"n": 0}

    def failing(self, record):
        if self.path.name == "results.jsonl":
            calls["n"] += 1
            if calls["n"] == 2:
                raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(self, record)

    monkeypatch.setattr(JsonlAppender, "append", failing)
    with pytest.raises(SystemExit) as stopped:  # through the command line's error handling
        run(
            experiment_main,
            [
                "--conditions",
                "1E1Ep",
                "--environments",
                "2",
                "--duration",
                "5",
                "--out",
                str(tmp_path),
                "--workers",
                "1",
                "--quiet",
                "--no-report",
            ],
        )
    code = stopped.value.code
    err = capsys.readouterr().err.strip().splitlines()
    assert (
        code == 1 and len(err) == 1 and "No space left on device" in err[0] and "1 finished trials are kept" in err[0]
    )
    assert len(read_records(tmp_path / "results.jsonl").records) == 1
    monkeypatch.setattr(JsonlAppender, "append", real)
    counts = sweep(tmp_path, workers=1, progress=False, conditions=["1E1Ep"], environments=2, duration=5.0)
    assert counts["reused"] == 1 and counts["ran"] == 3


def test_workers_are_capped_at_the_trials_to_run(tmp_path, monkeypatch):
    import scenarios.store.parallel as parallel

    made = []
    real = parallel.multiprocessing.Pool

    def pool(n, **kw):
        made.append(n)
        return real(n, **kw)

    monkeypatch.setattr(parallel.multiprocessing, "Pool", pool)
    sweep(tmp_path, workers=64, progress=False, conditions=["1E1Ep"], environments=1, duration=5.0)
    assert made == [2]


def test_a_torn_trailing_line_is_named_and_rerun(tmp_path):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    path = tmp_path / "results.jsonl"
    data = path.read_bytes()
    path.write_bytes(data[:-40])
    reading = read_records(path)
    assert len(reading.records) == 3 and reading.torn_tail and "torn" in reading.warning(path)
    assert sweep(tmp_path, workers=1, progress=False, **TINY)["ran"] == 1


def test_record_schema_names_the_problem():
    assert record_problem({"condition": "1E1Ep"}) == "no 'fingerprint'"
    assert record_problem("x") == "not a JSON object"
    good = read_records(REPO / "results" / "table1-v0.2" / "results.jsonl").records[0]
    assert record_problem(good) is None
    assert record_problem({**good, "survival_time_s": float("nan")}) == "'survival_time_s' is not a number >= 0"
    assert record_problem({**good, "adaptive": not good["adaptive"]}) == "'adaptive' contradicts 'model'"


# -- caches: exposure rho, choice maps, calibration ----------------------------------------------


def test_the_exposure_fingerprint_covers_the_condition_file(layouts):
    before = exposure.fingerprint("1E1Ep", 2, 10.0)
    path = layouts / "1E1Ep.yaml"
    path.write_text(path.read_text() + "metabolism: {e_decay: 0.008}\n")
    assert exposure.fingerprint("1E1Ep", 2, 10.0) != before


@pytest.mark.parametrize(
    "content, warned",
    [
        ('"just a string"', False),  # not ours: simply absent
        ('{"fingerprint": "FP"}', True),  # ours, but no rho
        ('{"fingerprint": "FP", "rho": {"WanderE": 0.5}}', True),  # missing channels
        (
            '{"fingerprint": "FP", "rho": {"WanderEp": 0.85, "ApproachEp": 0.8, "ReloadEp": 0.9, "WanderE": 0.95, '
            '"ApproachE": 0.8, "ReloadE": 0.9, "AvoidObstacle": 0.75, "Sleep": 0.5}}',
            True,
        ),  # 0.95 > rho_max
        ("{torn", True),
    ],
)
def test_a_corrupt_exposure_cache_is_treated_as_absent(tmp_path, capsys, content, warned):
    path = tmp_path / "rho.json"
    path.write_text(content)
    assert read_cached(path, "FP", exposure.stored_problem) is None
    assert bool(capsys.readouterr().err) == warned


def test_a_choice_map_is_reused_only_with_its_fingerprint(tmp_path, monkeypatch):
    runs = []
    real = grid.run_grid

    def counting(*a, **k):
        runs.append(a)
        return real(*a, **k)

    monkeypatch.setattr(grid, "run_grid", counting)
    rho = exposure.rho_for("rho0")
    first = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=5.0, workers=1)
    again = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=5.0, workers=1)
    assert len(runs) == 1 and again["reused"] and again["fingerprint"] == first["fingerprint"]
    other = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=6.0, workers=1)
    assert len(runs) == 2 and not other.get("reused") and other["fingerprint"] != first["fingerprint"]


def test_the_calibration_fingerprint_ignores_only_its_own_outputs():
    assert calibration.fingerprint(2, 30.0) == calibration.fingerprint(2, 30.0)
    assert calibration.fingerprint(2, 30.0) != calibration.fingerprint(3, 30.0)
    assert calibration.fingerprint(2, 30.0) != calibration.fingerprint(2, 31.0)


@pytest.mark.parametrize(
    "key, value, read",
    [
        ("a_ref_E", 0.7, False),
        ("k_appetitive", 0.3, False),
        ("rho_max_sleep", 0.8, False),
        ("law", "log", False),
        ("window_periods", 3, False),
        ("start_at_reference", True, False),
        ("period_s", 20.0, True),
        ("count", "frames", True),
        ("normalise", "waking_time", True),
    ],
)
def test_the_calibration_fingerprint_follows_what_model_na_reads(tmp_path, key, value, read):
    changed = tmp_path / "p.yaml"
    changed.write_text(json.dumps({"motivation": {key: value}}))
    assert (calibration.fingerprint(2, 30.0, str(changed)) != calibration.fingerprint(2, 30.0)) == read


def _legacy(folder):
    """Turn a sweep folder into one made before fingerprints (no manifest, no fingerprint)."""
    (folder / "manifest.json").unlink()
    lines = [json.loads(line) for line in (folder / "results.jsonl").read_text().splitlines()]
    for r in lines:
        r.pop("fingerprint"), r.pop("version")
    return lines


def test_migrate_stamps_a_legacy_folder_only_when_every_record_checks_out(tmp_path):
    sweep(tmp_path, workers=1, progress=False, **TINY)
    stamped = (tmp_path / "results.jsonl").read_text()
    lines = _legacy(tmp_path)
    bad = json.loads(json.dumps(lines))
    bad[2]["parameters"]["selection"]["saliences"]["weights"]["Sleep"] = 0.6
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in bad))
    res = cli("scenarios.migrate", tmp_path, "--conditions", "1E1Ep", "--environments", 2, "--duration", 10)
    one_line_error(res, "line 3", "selection.saliences.weights.Sleep 0.6 -> 0.55")
    assert not (tmp_path / "manifest.json").exists()
    (tmp_path / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in lines))
    res = cli("scenarios.migrate", tmp_path, "--conditions", "1E1Ep", "--environments", 2, "--duration", 10)
    assert res.returncode == 0, res.stderr
    assert {r["fingerprint"] for r in read_records(tmp_path / "results.jsonl").records} == {
        json.loads(line)["fingerprint"] for line in stamped.splitlines()
    }
    counts = sweep(tmp_path, workers=1, progress=False, **TINY)
    assert counts["ran"] == 0 and counts["reused"] == 4


@pytest.mark.parametrize(
    "module, args, words",
    [
        ("scenarios.experiment", ["--duration", "inf", "--out", "{tmp}/x"], "--duration"),
        ("scenarios.experiment", ["--duration", "1e15", "--out", "{tmp}/x"], "at most 86400"),
        ("scenarios.experiment", ["--environments", "1000000", "--out", "{tmp}/x"], "--environments"),
        ("scenarios.experiment", ["--conditions", "1E1Ep", "1E1Ep", "--out", "{tmp}/x"], "named twice"),
        ("scenarios.experiment", ["--out", "{tmp}/file/x"], "a file, not a folder"),
        ("scenarios.exposure", ["1E1Ep", "--duration", "nan"], "--duration"),
        ("scenarios.exposure", ["1E1Ep", "--seeds", "0"], "--seeds"),
        ("scenarios.calibrate", ["--duration", "-5"], "--duration"),
        ("scenarios.calibrate", ["--workers", "-1"], "--workers"),  # 0 is every core
        ("scenarios.migrate", ["{tmp}", "--duration", "inf"], "--duration"),
    ],
)
def test_absurd_sweep_values_are_one_line_before_anything_runs(tmp_path, module, args, words):
    (tmp_path / "file").write_text("")
    res = cli(module, *[a.format(tmp=tmp_path) for a in args], timeout=60)
    one_line_error(res, words)
    assert not (tmp_path / "x").exists() and sorted(p.name for p in tmp_path.iterdir()) == ["file"]

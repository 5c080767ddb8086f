"""`python -m scenarios.verify`: committed trials rerun on the machine at hand, compared field by
field, and where two runs part read from their traces (`scenarios.store.trace`)."""

from __future__ import annotations

import base64
import json
import subprocess
import sys

import numpy as np
import pytest

from scenarios.store.trace import WINDOW, first_difference, trace_of
from tests import golden

ROOT = golden.ROOT


def _run(*args, cwd=ROOT):
    return subprocess.run([sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True, timeout=900)


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("verify") / "sweep"
    done = _run(
        "scenarios.experiment",
        "--conditions",
        "1E1Ep",
        "4E1Ep",
        "--seeds",
        "3",
        "--duration",
        "12",
        "--out",
        str(out),
        "--quiet",
    )
    assert done.returncode == 0, done.stderr
    return out


def _lines(folder):
    return [json.loads(x) for x in (folder / "results.jsonl").read_text().splitlines()]


def _write(folder, records):
    (folder / "results.jsonl").write_text("".join(json.dumps(r) + "\n" for r in records))


def test_a_folder_made_here_is_reproduced_trial_for_trial(folder):
    done = _run("scenarios.verify", str(folder), "--sample", "4")
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.splitlines()[-1] == "4 of 4 identical"
    assert "numerics portable" in done.stdout or "numerics other" in done.stdout


def test_a_changed_record_is_named_with_the_window_and_signals_where_it_parts(folder, tmp_path):
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(folder, copy)
    records = _lines(copy)
    target = next(r for r in records if (r["condition"], r["model"]) == ("4E1Ep", "A"))
    target["final"]["pose"][0] += 1e-12
    marks = bytearray(base64.b64decode(target["trace"]["windows"]["command"]))
    marks[2 * 1] ^= 0xFF  # the second window (cycles 50-99)
    target["trace"]["windows"]["command"] = base64.b64encode(bytes(marks)).decode()
    target["trace"]["digests"]["command"] = "0" * 64
    _write(copy, records)
    done = _run("scenarios.verify", str(copy), "--trials", "4E1Ep:3:A", "1E1Ep:3:NA")
    assert done.returncode == 1
    out = done.stdout.splitlines()
    assert "4E1Ep:3:A: DIFFERS: fields final; first differs in cycles 50-99 (t = 5 s): command" in out
    assert "1E1Ep:3:NA: identical" in out
    assert out[-1] == "1 of 2 identical"


@pytest.mark.parametrize(
    "args,message",
    [
        (["--trials", "4E1Ep:3"], "is not CONDITION:SEED:MODEL"),
        (["--trials", "4E1Ep:99:A"], "no trial 4E1Ep:99:A"),
        (["--sample", "0"], "--sample"),
    ],
)
def test_bad_flags_get_one_line_and_exit_2(folder, args, message):
    done = _run("scenarios.verify", str(folder), *args)
    assert done.returncode == 2 and message in done.stderr and len(done.stderr.strip().splitlines()) == 1
    assert "Traceback" not in done.stderr


def test_a_folder_of_another_version_is_refused_in_one_line(folder, tmp_path):
    import shutil

    copy = tmp_path / "old"
    shutil.copytree(folder, copy)
    records = _lines(copy)
    for r in records:
        r["version"] = "0.3.0"
    _write(copy, records)
    done = _run("scenarios.verify", str(copy))
    assert done.returncode == 2 and "made by version 0.3.0" in done.stderr
    assert len(done.stderr.strip().splitlines()) == 1


def test_a_folder_without_a_manifest_is_refused(tmp_path):
    done = _run("scenarios.verify", str(tmp_path))
    assert done.returncode == 2 and "no manifest.json" in done.stderr


def test_two_committed_table1_trials_are_reproduced_bit_for_bit():
    """Whole 30-min trials of results/table1 (its README command made them), rerun here."""
    done = _run("scenarios.verify", "results/table1", "--trials", "4E1Ep:0:A", "1E4Ep:1:NA")
    assert done.returncode == 0, done.stdout + done.stderr
    assert done.stdout.splitlines()[-1] == "2 of 2 identical"


def _arrays(n, seed=0):
    rng = np.random.default_rng(seed)
    return {
        "time_s": np.arange(n) * 0.1,
        "pose": rng.normal(size=(n, 3)),
        "E": rng.random(n),
        "Ep": rng.random(n),
        "saliences": rng.random((n, 8)),
        "gpi": rng.random((n, 8)),
        "efficiencies": rng.random((n, 8)),
        "active": rng.random((n, 8)) > 0.5,
        "effect": rng.integers(-1, 8, n).astype(np.int8),
        "command": rng.normal(size=(n, 2)),
        "a_E": rng.random(n),
        "a_Ep": rng.random(n),
        "rho": rng.random((n, 8)),
    }


@pytest.mark.parametrize("cycle", [0, 49, 50, 777, 1234])
def test_a_trace_finds_the_window_of_the_first_differing_cycle(cycle):
    a = _arrays(1300)
    b = {k: v.copy() for k, v in a.items()}
    b["saliences"][cycle, 3] = np.nextafter(b["saliences"][cycle, 3], 2.0)  # one bit
    b["pose"][cycle + 1 :, 0] += 1.0  # and what follows from it
    diff = first_difference(trace_of(b), trace_of(a))
    start = cycle // WINDOW * WINDOW
    assert (diff.cycle, diff.until) == (start, start + WINDOW - 1)
    assert "saliences" in diff.groups
    assert first_difference(trace_of(a), trace_of({k: v.copy() for k, v in a.items()})) is None


def test_a_shorter_run_is_a_difference_too():
    a = _arrays(300)
    b = {k: v[:260] for k, v in a.items()}
    diff = first_difference(trace_of(b), trace_of(a))
    assert diff is not None and diff.cycle == 250


def test_trials_whose_parameter_set_was_edited_since_are_refused_before_any_rerun(tmp_path):
    """A preset or parameter file changed after the trials were made: rerunning by its name would
    run other settings, so verify refuses in one line (exit 2) instead of reporting a difference."""
    params = tmp_path / "robot.yaml"
    params.write_text("motivation:\n  a_ref_E: 0.5\n  a_ref_Ep: 0.5\n")
    out = tmp_path / "sweep"
    made = _run(
        "scenarios.experiment",
        "--conditions",
        "1E1Ep",
        "--seeds",
        "1",
        "--duration",
        "12",
        "--parameters",
        str(params),
        "--out",
        str(out),
        "--quiet",
    )
    assert made.returncode == 0, made.stderr
    assert _run("scenarios.verify", str(out), "--trials", "1E1Ep:1:A").returncode == 0
    params.write_text("motivation:\n  a_ref_E: 0.7\n  a_ref_Ep: 0.5\n")
    done = _run("scenarios.verify", str(out), "--trials", "1E1Ep:1:A", "1E1Ep:1:NA")
    assert done.returncode == 2 and len(done.stderr.strip().splitlines()) == 1, done.stderr
    assert "2 of the 2 trials (1E1Ep:1:A, 1E1Ep:1:NA) were made with other settings" in done.stderr
    assert str(params) in done.stderr and "Traceback" not in done.stderr and not done.stdout


def test_a_comparison_folder_names_each_selector_s_trial_and_reruns_the_one_named(tmp_path):
    """In a folder of several selectors a trial is CONDITION:SEED:MODEL:SELECTOR (the CBG's keeps
    the short name): the one named is rerun, not another selector's on the same layout."""
    out = tmp_path / "compare"
    made = _run(
        "scenarios.experiment", "--conditions", "1E1Ep", "--seeds", "3", "--duration", "12",
        "--models", "NA", "--selectors", "cbg", "wta", "--out", str(out), "--quiet",
    )  # fmt: skip
    assert made.returncode == 0, made.stderr
    records = _lines(out)
    wta = next(r for r in records if r["selector"] == "wta")
    wta["final"]["pose"][0] += 1e-12  # only the WTA's record is changed
    _write(out, records)
    done = _run("scenarios.verify", str(out), "--trials", "1E1Ep:3:NA", "1E1Ep:3:NA:wta")
    assert done.returncode == 1, done.stdout + done.stderr
    lines = done.stdout.splitlines()
    assert "1E1Ep:3:NA: identical" in lines
    assert any(x.startswith("1E1Ep:3:NA:wta: DIFFERS: fields final") for x in lines), lines
    missing = _run("scenarios.verify", str(out), "--trials", "1E1Ep:3:NA:ite")
    assert missing.returncode == 2 and "no trial 1E1Ep:3:NA:ite" in missing.stderr


def test_a_trial_named_without_its_selector_is_the_folder_s_only_selector_s(tmp_path):
    out = tmp_path / "wta"
    made = _run(
        "scenarios.experiment", "--conditions", "1E1Ep", "--seeds", "3", "--duration", "12",
        "--models", "NA", "--selectors", "wta", "--out", str(out), "--quiet",
    )  # fmt: skip
    assert made.returncode == 0, made.stderr
    done = _run("scenarios.verify", str(out), "--trials", "1E1Ep:3:NA")
    assert done.returncode == 0, done.stdout + done.stderr
    assert "1E1Ep:3:NA:wta: identical" in done.stdout.splitlines()

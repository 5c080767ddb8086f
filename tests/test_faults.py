"""Faults a user or the machine can produce: colliding writers, unwritable outputs, corrupt
inputs and caches, a closed pipe, absurd durations, a bad scenario given to the renderer.

Every CLI case checks the exit code, a one-line message and that no file was corrupted,
lost or left behind. CLIs run in-process through `scenarios.cli.run` where that is enough
(fast), and in a subprocess where the fault needs one (pipes, the numba cache).
"""

from __future__ import annotations

import json
import os
import re
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import pytest

from scenarios import choice_test, render, survival
from scenarios import figures as figures_cli  # the command lines
from scenarios import report as report_cli
from scenarios.cli import BROKEN_PIPE, OUTPUT_ERROR, USAGE_ERROR, check_duration, run
from scenarios.core.errors import InputError
from scenarios.store.files import atomic_path, write_text

REPO = Path(__file__).resolve().parents[1]
LAYOUT = REPO / "scenarios" / "layouts" / "1E1Ep.yaml"


def _env(**extra) -> dict:
    env = dict(os.environ, **extra)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    return env


def call(main, argv, capsys):
    """Run an entry point as ``python -m`` would: (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as exc:
        run(main, argv)
    out, err = capsys.readouterr()
    return exc.value.code, out, err


def one_error_line(err: str) -> str:
    lines = err.splitlines()
    assert len(lines) == 1, err
    # "error: ..." (scenarios.cli.run), or argparse's "python -m scenarios.X: error: argument --flag: ..."
    assert re.match(r"(python -m scenarios\.\w+: )?error: ", lines[0]) and "Traceback" not in err, err
    assert len(lines[0]) < 500
    return lines[0]


def tree(folder: Path) -> list[str]:
    return sorted(str(p.relative_to(folder)) for p in folder.rglob("*"))


def no_simulation(monkeypatch):
    def refuse(*args, **kwargs):
        raise AssertionError("a trial ran although an argument was bad")

    monkeypatch.setattr(survival, "run_trial", refuse)
    for name in ("run_cell", "choice_grid"):
        monkeypatch.setattr(choice_test, name, refuse)
    monkeypatch.setattr(render, "render_frames", refuse)


# -- 1. atomic writes: unique temporary names ---------------------------------------------


def test_threads_writing_the_same_file_at_once_all_succeed_and_leave_no_temp_file(tmp_path):
    target = tmp_path / "survival.png"
    errors, texts = [], [f"writer {k} " * 2000 for k in range(8)]

    def writer(text):
        try:
            for _ in range(30):
                write_text(target, text)
        except Exception as exc:  # noqa: BLE001 - collected and asserted below
            errors.append(exc)

    threads = [threading.Thread(target=writer, args=(t,)) for t in texts]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert errors == []
    assert target.read_text() in texts  # one writer's file, whole
    assert tree(tmp_path) == ["survival.png"]


def test_two_processes_writing_the_same_png_at_once_both_succeed(tmp_path):
    script = (
        "import sys, numpy as np\n"
        "from robot.frames import write_png\n"
        "from scenarios.store.files import atomic_path\n"
        "img = np.full((16, 80, 3), int(sys.argv[2]), np.uint8)\n"
        "for _ in range(150):\n"
        "    write_png(sys.argv[1] + '/frame.png', img)\n"
        "    with atomic_path(sys.argv[1] + '/survival.png') as tmp:\n"
        "        tmp.write_bytes(bytes(5000))\n"
    )
    procs = [
        subprocess.Popen(
            [sys.executable, "-c", script, str(tmp_path), str(v)], env=_env(), stderr=subprocess.PIPE, text=True
        )
        for v in (10, 200)
    ]
    for p in procs:
        _, err = p.communicate(timeout=120)
        assert p.returncode == 0, err
    assert tree(tmp_path) == ["frame.png", "survival.png"]
    import cv2

    assert cv2.imread(str(tmp_path / "frame.png")).shape == (16, 80, 3)


def test_a_failing_writer_leaves_nothing_and_keeps_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "table.csv"
    target.write_text("old")
    with pytest.raises(RuntimeError):
        with atomic_path(target) as tmp:
            tmp.write_text("half a tab")
            raise RuntimeError("disk full")
    assert tree(tmp_path) == ["table.csv"] and target.read_text() == "old"

    import cv2

    from robot import frames

    monkeypatch.setattr(frames.cv2, "imwrite", lambda name, img: False)
    with pytest.raises(OSError):
        frames.write_png(tmp_path / "camera.png", np.zeros((4, 8, 3), np.uint8))
    monkeypatch.setattr(frames.cv2, "imwrite", cv2.imwrite)
    assert tree(tmp_path) == ["table.csv"]


def test_atomic_files_get_the_mode_of_a_plain_file(tmp_path):
    write_text(tmp_path / "a.txt", "x")
    (tmp_path / "b.txt").write_text("x")
    assert (tmp_path / "a.txt").stat().st_mode == (tmp_path / "b.txt").stat().st_mode


# -- 2. output paths checked before anything runs -----------------------------------------


def _bad_file_outputs(tmp_path: Path) -> dict[str, str]:
    (tmp_path / "a_file").write_text("keep me")
    (tmp_path / "a_folder").mkdir()
    return {
        "a folder": str(tmp_path / "a_folder"),
        "missing parent": str(tmp_path / "missing" / "out.x"),
        "parent is a file": str(tmp_path / "a_file" / "out.x"),
        "unwritable (proc)": "/proc/out.x",
    }


@pytest.mark.parametrize("flag, suffix", [("--record", ".npz"), ("--figure", ".png")])
def test_survival_refuses_an_output_file_it_cannot_write_before_simulating(flag, suffix, tmp_path, capsys, monkeypatch):
    no_simulation(monkeypatch)
    for why, path in _bad_file_outputs(tmp_path).items():
        path = path.replace("out.x", "out" + suffix)
        before = tree(tmp_path)
        start = time.perf_counter()
        code, out, err = call(survival.main, ["--scenario", str(LAYOUT), flag, path], capsys)
        assert code == USAGE_ERROR, why
        assert flag in one_error_line(err), why
        assert out == "" and time.perf_counter() - start < 5, why
        assert tree(tmp_path) == before, why
    assert (tmp_path / "a_file").read_text() == "keep me"


def test_survival_refuses_a_frames_folder_that_is_a_file_or_unwritable(tmp_path, capsys, monkeypatch):
    no_simulation(monkeypatch)
    (tmp_path / "a_file").write_text("keep me")
    for path in (tmp_path / "a_file", tmp_path / "a_file" / "frames", Path("/proc/frames")):
        code, out, err = call(survival.main, ["--scenario", str(LAYOUT), "--frames", str(path)], capsys)
        assert code == USAGE_ERROR and "--frames" in one_error_line(err) and out == ""
    assert tree(tmp_path) == ["a_file"] and (tmp_path / "a_file").read_text() == "keep me"


def test_render_and_the_choice_grid_refuse_a_bad_output_folder(tmp_path, capsys, monkeypatch):
    no_simulation(monkeypatch)
    (tmp_path / "a_file").write_text("keep me")
    for path in (tmp_path / "a_file", tmp_path / "a_file" / "out", Path("/proc/out")):
        code, out, err = call(render.main, [str(LAYOUT), "--out", str(path)], capsys)
        assert code == USAGE_ERROR and "--out" in one_error_line(err) and out == ""
        code, out, err = call(choice_test.main, ["--grid", "--exposure", "4E1Ep", "--out", str(path)], capsys)
        assert code == USAGE_ERROR and "--out" in one_error_line(err) and out == ""
    assert tree(tmp_path) == ["a_file"]


def test_figures_refuses_an_output_it_cannot_write(tmp_path, capsys):
    rec = _recording(tmp_path / "ok.npz")
    code, out, err = call(figures_cli.main, [str(rec), "--out", str(tmp_path / "nope" / "x.png")], capsys)
    assert code == USAGE_ERROR and "--out" in one_error_line(err)
    assert tree(tmp_path) == ["ok.npz"]


def test_a_result_is_printed_when_its_recording_cannot_be_written_at_the_end(tmp_path, capsys, monkeypatch):
    out_dir = tmp_path / "run"
    out_dir.mkdir()
    real = survival.run_trial

    def folder_removed_during_the_run(cfg):
        out_dir.rmdir()
        return real(cfg)

    monkeypatch.setattr(survival, "run_trial", folder_removed_during_the_run)
    code, out, err = call(
        survival.main,
        [
            "--scenario",
            str(LAYOUT),
            "--duration",
            "3",
            "--json",
            "--record",
            str(out_dir / "trial.npz"),
            "--figure",
            str(tmp_path / "trial.png"),
        ],
        capsys,
    )
    assert code == OUTPUT_ERROR
    line = one_error_line(err)
    assert "cannot write the recording" in line and "trial.npz" in line
    result = json.loads(out)  # the computed result, whole
    assert result["cycles"] == 30 and result["survived"]
    assert tree(tmp_path) == ["trial.png"]  # the figure came from the recording in memory


def test_the_summary_is_printed_when_the_figure_cannot_be_written_at_the_end(tmp_path, capsys, monkeypatch):
    fig_dir = tmp_path / "figs"
    fig_dir.mkdir()
    real = survival.run_trial

    def folder_removed_during_the_run(cfg):
        fig_dir.rmdir()
        return real(cfg)

    monkeypatch.setattr(survival, "run_trial", folder_removed_during_the_run)
    code, out, err = call(
        survival.main, ["--scenario", str(LAYOUT), "--duration", "2", "--figure", str(fig_dir / "trial.png")], capsys
    )
    assert code == OUTPUT_ERROR and "cannot write the figure" in one_error_line(err)
    assert "survived at 2.0 s" in out
    assert tree(tmp_path) == []


# -- 3. a corrupt numba cache ---------------------------------------------------------------

CBG_SCRIPT = "from selection import CBG; print(repr(float(CBG(8).decide([0.5, 0.2] * 4).gpi[0])))"


@pytest.mark.skipif(os.environ.get("SELECTION_NO_JIT", "") not in ("", "0", "false", "no"), reason="numba disabled")
def test_garbage_or_empty_numba_cache_files_are_rebuilt_with_one_warning(tmp_path):
    env = _env(NUMBA_CACHE_DIR=str(tmp_path))

    def py(*args):
        return subprocess.run([sys.executable, *args], env=env, cwd=REPO, capture_output=True, text=True, timeout=300)

    first = py("-c", CBG_SCRIPT)
    assert first.returncode == 0 and first.stderr == "", first.stderr
    files = sorted(tmp_path.rglob("*.nb[ic]"))
    assert any(f.suffix == ".nbi" for f in files) and any(f.suffix == ".nbc" for f in files)

    for f in files:  # garbage everywhere
        f.write_bytes(b"garbage\n" * 10)
    broken = py("-c", CBG_SCRIPT)
    assert broken.returncode == 0, broken.stderr
    assert broken.stdout == first.stdout  # the same numbers
    lines = broken.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("warning: ") and "numba cache" in lines[0], broken.stderr

    again = py("-c", CBG_SCRIPT)  # the rebuilt cache is good
    assert again.returncode == 0 and again.stderr == "" and again.stdout == first.stdout

    for f in tmp_path.rglob("*.nbc"):  # empty data files behind a good index
        f.write_bytes(b"")
    cli = py("-m", "scenarios.survival", "--scenario", str(LAYOUT), "--duration", "1", "--json")
    assert cli.returncode == 0, cli.stderr
    assert json.loads(cli.stdout)["cycles"] == 10
    lines = cli.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("warning: "), cli.stderr


# -- 4. figures on corrupt recordings --------------------------------------------------------


def _recording(path: Path, drop: str | None = None, **replace) -> Path:
    from selection import ACTIONS

    n, k = 5, len(ACTIONS)
    arrays = {
        "actions": np.array(ACTIONS),
        "meta": np.array(json.dumps({"seed": 1})),
        "time_s": np.arange(n) * 0.1,
        "E": np.ones(n),
        "Ep": np.zeros(n),
        "effect": np.zeros(n, np.int8),
        "gpi": np.full((n, k), 0.1),
        "rho": np.full((n, k), 0.5),
    }
    arrays.update(replace)
    arrays.pop(drop, None)
    np.savez(path, **arrays)
    return path


def _corrupt(kind: str, folder: Path) -> Path:
    path = folder / f"{kind}.npz"
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "garbage":
        path.write_bytes(os.urandom(3000))
    elif kind == "truncated":
        data = _recording(folder / "whole.npz").read_bytes()
        (folder / "whole.npz").unlink()
        path.write_bytes(data[: len(data) // 2])
    elif kind == "missing_key":
        _recording(path, drop="gpi")
    elif kind == "bad_meta":
        _recording(path, meta=np.array("{not json"))
    elif kind == "bad_shape":
        _recording(path, rho=np.zeros((5, 3)))
    elif kind == "json_text":
        path.write_text('{"not": "an npz"}')
    return path


@pytest.mark.parametrize("kind", ["empty", "garbage", "truncated", "missing_key", "bad_meta", "bad_shape", "json_text"])
def test_figures_on_a_corrupt_recording_is_one_line_and_writes_nothing(kind, tmp_path, capsys):
    bad = _corrupt(kind, tmp_path)
    before = bad.read_bytes()
    code, out, err = call(figures_cli.main, [str(bad), "--out", str(tmp_path / "x.png")], capsys)
    assert code == USAGE_ERROR and out == ""
    assert str(bad) in one_error_line(err) and "not a trial recording" in err
    assert tree(tmp_path) == [bad.name] and bad.read_bytes() == before


def test_figures_draws_a_good_recording(tmp_path, capsys):
    code, out, err = call(
        figures_cli.main, [str(_recording(tmp_path / "ok.npz")), "--out", str(tmp_path / "x.png")], capsys
    )
    assert code == 0 and err == "" and (tmp_path / "x.png").stat().st_size > 1000
    assert tree(tmp_path) == ["ok.npz", "x.png"]


# -- 5. a closed pipe -------------------------------------------------------------------------


def _with_closed_stdout(*args, timeout=300):
    """Run python with a stdout pipe whose reader is gone before the first write."""
    read, write = os.pipe()
    os.close(read)
    try:
        proc = subprocess.run(
            [sys.executable, *args],
            stdout=write,
            stderr=subprocess.PIPE,
            env=_env(),
            cwd=REPO,
            text=True,
            timeout=timeout,
        )
    finally:
        os.close(write)
    return proc


def test_a_closed_stdout_pipe_gives_no_traceback():
    proc = _with_closed_stdout("-m", "scenarios.survival", "--scenario", str(LAYOUT), "--duration", "2", "--json")
    assert proc.returncode == BROKEN_PIPE
    assert proc.stderr == "", proc.stderr
    # argparse's --help swallows write errors itself (and exits 0): still no traceback
    proc = _with_closed_stdout("-m", "scenarios.choice_test", "--help")
    assert proc.returncode in (0, BROKEN_PIPE) and proc.stderr == "", proc.stderr


def test_piping_into_head_prints_no_traceback(tmp_path):
    cmd = f"{sys.executable} -m scenarios.choice_test --help | head -1"
    proc = subprocess.run(["bash", "-c", cmd], capture_output=True, text=True, env=_env(), cwd=REPO, timeout=120)
    assert proc.returncode == 0 and len(proc.stdout.splitlines()) == 1
    assert "Traceback" not in proc.stderr and "BrokenPipe" not in proc.stderr


# -- 6. durations on the command line ---------------------------------------------------------

BAD_DURATIONS = ["inf", "nan", "-inf", "1e15", "-1", "0", "86401"]


@pytest.mark.parametrize("value", BAD_DURATIONS)
def test_survival_refuses_an_absurd_duration_before_anything_runs(value, capsys, monkeypatch):
    no_simulation(monkeypatch)
    code, out, err = call(survival.main, ["--scenario", str(LAYOUT), f"--duration={value}"], capsys)
    assert code == USAGE_ERROR and out == "" and "--duration" in one_error_line(err)


@pytest.mark.parametrize("value", BAD_DURATIONS)
def test_choice_test_refuses_an_absurd_time_limit_before_anything_runs(value, capsys, monkeypatch):
    no_simulation(monkeypatch)
    for grid in ([], ["--grid", "--out", "/nonexistent-never-written"]):
        argv = (grid or ["--E", "0.4", "--Ep", "0.7"]) + [f"--time-limit={value}"]
        code, out, err = call(choice_test.main, argv, capsys)
        assert code == USAGE_ERROR and out == "" and "--time-limit" in one_error_line(err)
    assert not Path("/nonexistent-never-written").exists()


def test_check_duration_is_the_one_rule():
    from robot.scenario_schema import MAX_DURATION_S

    assert check_duration(None, "--x") is None
    assert check_duration(1800, "--x") == 1800.0 and check_duration(MAX_DURATION_S, "--x") == MAX_DURATION_S
    for bad in (float("inf"), float("nan"), -1.0, 0.0, MAX_DURATION_S * 1.0001, 1e300, True, "10"):
        with pytest.raises(InputError, match="--x"):
            check_duration(bad, "--x")
    with pytest.raises(InputError, match="at most 60 s"):
        check_duration(61, "--x", maximum=60)


# -- 7. render validates the whole scenario ------------------------------------------------


@pytest.mark.parametrize(
    "extra, key",
    [
        ("selector: softmax\n", "selector"),
        ("selection:\n  motivation:\n    bogus: 1\n", "selection"),
        ("selection:\n  motivation:\n    rho0: {WanderE: 7}\n", "selection"),
    ],
)
def test_render_refuses_a_bad_selector_or_selection_naming_file_and_key(extra, key, tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(LAYOUT.read_text() + extra)
    out_dir = tmp_path / "frames"
    code, out, err = call(render.main, [str(bad), "--out", str(out_dir)], capsys)
    line = one_error_line(err)
    assert code == USAGE_ERROR and out == ""
    assert str(bad) in line and f": {key}" in line
    assert tree(tmp_path) == ["bad.yaml"]
    # survival refuses the same file the same way, before any trial
    code, out, err = call(survival.main, ["--scenario", str(bad)], capsys)
    assert code == USAGE_ERROR and one_error_line(err) == line


# -- every command that writes checks its output paths before anything runs -----------------------


def _refuse_work(monkeypatch):
    """Every procedure the writing commands start raises: a refusal must come before any of them."""
    from scenarios import calibrate, migrate, sensitivity, study
    from scenarios.analysis import report

    no_simulation(monkeypatch)

    def refuse(*args, **kwargs):
        raise AssertionError("work started although an output path was bad")

    monkeypatch.setattr(study, "run_variant", refuse)
    monkeypatch.setattr(study, "read_plan", refuse)  # the output is checked first of all
    monkeypatch.setattr(sensitivity, "run_variant", refuse)
    monkeypatch.setattr(sensitivity, "check_plan", refuse)  # the plan it would write, checked in memory
    monkeypatch.setattr(calibrate, "measure", refuse)
    monkeypatch.setattr(report, "build_report", refuse)
    monkeypatch.setattr(migrate, "stamp", refuse)


def _bad_folders(tmp_path: Path) -> dict[str, str]:
    (tmp_path / "a_file").write_text("keep me")
    return {
        "a file": str(tmp_path / "a_file"),
        "under a file": str(tmp_path / "a_file" / "out"),
        "unwritable (proc)": "/proc/out",
    }


@pytest.mark.parametrize("command", ["study", "sensitivity"])
def test_a_study_refuses_an_output_folder_that_is_a_file_or_unwritable_before_anything(
    command, tmp_path, capsys, monkeypatch
):
    from scenarios import sensitivity, study

    _refuse_work(monkeypatch)
    plan = tmp_path / "plan.yaml"
    plan.write_text("base: v0.2-table1\nseeds: '1000'\nvariants: {a: {}}\n")
    for why, path in _bad_folders(tmp_path).items():
        before = tree(tmp_path)
        argv = [str(plan), "--out", path] if command == "study" else ["--out", path]
        code, out, err = call(study.main if command == "study" else sensitivity.main, argv, capsys)
        assert code == USAGE_ERROR and "--out" in one_error_line(err) and out == "", (why, err)
        assert tree(tmp_path) == before, why
    assert (tmp_path / "a_file").read_text() == "keep me"


@pytest.mark.parametrize(
    "argv, flag, allowed",
    [
        (["--figure", "{tmp}/x.npz"], "--figure", ".png, .pdf or .svg"),
        (["--figure", "{tmp}/x"], "--figure", "no suffix"),
        (["--record", "{tmp}/x.png"], "--record", ".npz"),
    ],
)
def test_survival_refuses_an_output_whose_suffix_names_no_format_it_writes(
    argv, flag, allowed, tmp_path, capsys, monkeypatch
):
    """``--figure x.npz`` used to run the trial, then fail in matplotlib with a traceback."""
    _refuse_work(monkeypatch)
    argv = [a.replace("{tmp}", str(tmp_path)) for a in argv]
    code, out, err = call(survival.main, ["--scenario", str(LAYOUT), *argv], capsys)
    assert code == USAGE_ERROR and out == ""
    line = one_error_line(err)
    assert flag in line and allowed in line, line
    assert tree(tmp_path) == []


def test_figures_refuses_a_time_course_whose_suffix_names_no_image_format(tmp_path, capsys):
    rec = _recording(tmp_path / "ok.npz")
    for name in ("x.npz", "x"):
        code, out, err = call(figures_cli.main, [str(rec), "--out", str(tmp_path / name)], capsys)
        assert code == USAGE_ERROR and "--out" in one_error_line(err) and ".png" in err and out == ""
    assert tree(tmp_path) == ["ok.npz"]


def test_commands_writing_into_a_given_file_or_folder_refuse_an_unwritable_one_first(tmp_path, capsys, monkeypatch):
    """calibrate --write (the parameter file), report, migrate and repath (the folder they read): a folder
    that cannot be written is refused before the work, not after it (simulated with a probe
    that fails there: root writes anywhere but on read-only mounts)."""
    import tempfile

    from scenarios import calibrate, migrate, repath

    _refuse_work(monkeypatch)
    locked = tmp_path / "locked"
    locked.mkdir()
    (locked / "results.jsonl").write_text("")
    (locked / "mine.yaml").write_text((REPO / "selection" / "parameters.yaml").read_text())
    real = tempfile.mkstemp

    def mkstemp(*args, dir=None, **kwargs):
        if dir is not None and Path(dir).resolve() == locked.resolve():
            raise PermissionError(13, "Permission denied")
        return real(*args, dir=dir, **kwargs)

    monkeypatch.setattr(tempfile, "mkstemp", mkstemp)
    cases = [
        (calibrate.main, ["--parameters", str(locked / "mine.yaml"), "--write"], "--write"),
        (report_cli.main, [str(locked)], "cannot write"),
        (migrate.main, [str(locked)], "cannot write"),
        (repath.main, [str(locked)], "cannot write"),
    ]
    for main, argv, word in cases:
        code, out, err = call(main, argv, capsys)
        assert code == USAGE_ERROR and word in one_error_line(err) and out == "", (main.__module__, err)
    assert sorted(p.name for p in locked.iterdir()) == ["mine.yaml", "results.jsonl"]

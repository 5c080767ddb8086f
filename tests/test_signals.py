"""A signal ends a sweep whole: SIGTERM, SIGHUP, Ctrl-C or kill -9 to ``experiment --workers 2``
leaves no worker running, keeps every finished trial, frees the folder's lock and (but for
kill -9) exits 128 + the signal's number with one line on stderr."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from scenarios.store.lock import FolderLock
from scenarios.store.result_files import read_records
from tests.helpers import alive, default_signals

REPO = Path(__file__).resolve().parents[1]


def _start(out: Path) -> subprocess.Popen:
    """A sweep of 8 short trials on 2 workers, in a session of its own (so that a test can
    signal its whole process group, as a terminal's Ctrl-C does)."""
    cmd = [
        sys.executable,
        "-m",
        "scenarios.experiment",
        "--conditions",
        "1E1Ep",
        "--seeds",
        "0-3",
        "--duration",
        "20",
        "--workers",
        "2",
        "--out",
        str(out),
        "--quiet",
        "--no-report",
    ]
    return subprocess.Popen(
        cmd,
        cwd=REPO,
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=default_signals,
    )


def _first_result(proc: subprocess.Popen, out: Path, timeout: float = 120) -> list[psutil.Process]:
    """Wait for the first line of results.jsonl; return the sweep's worker processes."""
    results = out / "results.jsonl"
    deadline = time.monotonic() + timeout
    while not (results.exists() and results.read_bytes().count(b"\n") >= 1):
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no trial finished"
        time.sleep(0.05)
    workers = psutil.Process(proc.pid).children(recursive=True)
    assert len(workers) == 2, workers
    return workers


def _check_left_clean(out: Path, workers: list[psutil.Process], grace: float = 0.0) -> None:
    """Right after the sweep's process ended: the lock is free (a rerun starts at once), no
    worker is left (``grace``: the moment the kernel takes to deliver a parent-death signal, far
    less than a trial's wall time) and every line of results.jsonl is a whole, valid trial."""
    with FolderLock(out):  # raises FolderBusy if anything still holds it
        pass
    deadline = time.monotonic() + grace
    while alive(workers) and time.monotonic() < deadline:
        time.sleep(0.01)
    assert alive(workers) == [], "workers outlived the sweep"
    reading = read_records(out / "results.jsonl")
    assert reading.records and not reading.skipped and not reading.torn_tail


@pytest.fixture
def sweep_proc(tmp_path):
    procs = []

    def start():
        procs.append(_start(tmp_path / "out"))
        return procs[-1]

    yield start
    for p in procs:  # never leave a test's processes behind, whatever failed
        try:
            os.killpg(p.pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        p.communicate()


@pytest.mark.parametrize("signum", [signal.SIGTERM, signal.SIGHUP, signal.SIGINT])
def test_a_signal_to_the_sweep_ends_its_workers_and_frees_the_lock(sweep_proc, tmp_path, signum):
    out = tmp_path / "out"
    proc = sweep_proc()
    workers = _first_result(proc, out)
    proc.send_signal(signum)
    proc.wait(timeout=120)  # generous for a loaded CI machine
    _check_left_clean(out, workers)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 128 + signum, err
    lines = err.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in err, err
    assert lines[0].startswith("interrupted" if signum == signal.SIGINT else "terminated"), lines


def test_ctrl_c_to_the_process_group_gives_one_line_and_exit_130(sweep_proc, tmp_path):
    """A terminal sends SIGINT to every process of the group, the workers too: none of them
    prints a traceback."""
    out = tmp_path / "out"
    proc = sweep_proc()
    workers = _first_result(proc, out)
    os.killpg(proc.pid, signal.SIGINT)
    proc.wait(timeout=120)  # generous for a loaded CI machine
    _check_left_clean(out, workers)
    _, err = proc.communicate(timeout=30)
    assert proc.returncode == 130, err
    assert err.strip().splitlines() == ["interrupted"], err


def test_kill_9_of_the_sweep_ends_its_workers_and_frees_the_lock(sweep_proc, tmp_path):
    out = tmp_path / "out"
    proc = sweep_proc()
    workers = _first_result(proc, out)
    proc.kill()
    proc.wait(timeout=120)  # generous for a loaded CI machine
    _check_left_clean(out, workers, grace=0.2)


def _hold(started, seconds: float) -> None:
    started.set()
    time.sleep(seconds)


def test_a_forked_child_does_not_keep_its_parents_folder_lock(tmp_path):
    """The root of the stale lock: flock belongs to the open file, which fork shares; it is
    freed when the last descriptor of it closes, as when its holder is killed."""
    import multiprocessing

    lock = FolderLock(tmp_path).__enter__()
    fork = multiprocessing.get_context("fork")
    started = fork.Event()
    child = fork.Process(target=_hold, args=(started, 30))
    child.start()
    try:
        assert started.wait(30)
        os.close(lock.fd)  # what the kernel does for a killed holder: no LOCK_UN, its child still runs
        lock.fd = -1
        assert child.is_alive()
        with FolderLock(tmp_path):
            pass
    finally:
        child.terminate()
        child.join()


def test_run_turns_sigterm_into_one_line_and_puts_the_callers_handler_back(capsys):
    from scenarios.cli import run

    before = signal.getsignal(signal.SIGTERM)

    def main(argv):
        os.kill(os.getpid(), signal.SIGTERM)
        time.sleep(5)  # the handler raises before this ends
        return 0

    with pytest.raises(SystemExit) as exc:
        run(main, [])
    assert exc.value.code == 143
    assert capsys.readouterr().err == "terminated (SIGTERM)\n"
    assert signal.getsignal(signal.SIGTERM) is before

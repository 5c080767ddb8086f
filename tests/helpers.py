"""Small helpers several test modules share (not tests themselves)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from scenarios.cli import run

REPO = Path(__file__).resolve().parents[1]
#: A ninth channel for the packaged table (a constant-drive wander of Ep), and what it needs
#: besides its row: its per-channel parameters.
NINTH = {
    "name": "WanderConst",
    "kind": "appetitive",
    "behaviour": "wander",
    "input": "constant",
    "value": 1.0,
    "resource": "Ep",
    "colour": "#e7298a",
}
NINTH_PARAMETERS = {
    "saliences": {"weights": {"WanderConst": 0.6}, "persistence": {"WanderConst": 0.0}},
    "motivation": {"rho0": {"WanderConst": 0.5}},
}


def survival_cli(scenario, *argv: str, timeout: float = 120) -> subprocess.CompletedProcess:
    """``python -m scenarios.survival --scenario SCENARIO ARGV...`` in a fresh interpreter."""
    return subprocess.run(
        [sys.executable, "-m", "scenarios.survival", "--scenario", str(scenario), *argv],
        cwd=REPO,
        capture_output=True,
        text=True,
        timeout=timeout,
    )


def run_cli(module: str, argv: list[str], capsys) -> tuple[int, list[str]]:
    """Run an entry point in-process as ``python -m scenarios.module argv``: (exit code, stderr lines)."""
    main = __import__(f"scenarios.{module}", fromlist=["main"]).main
    with pytest.raises(SystemExit) as exit_:
        run(main, argv)
    return exit_.value.code, capsys.readouterr().err.splitlines()


def refused(module: str, argv: list[str], capsys, *words: str) -> str:
    """The one ``error:`` line (exit 2) with which ``module`` refuses ``argv``; it holds every word."""
    code, err = run_cli(module, argv, capsys)
    assert code == 2 and len(err) == 1 and err[0].startswith("error:"), err
    for word in words:
        assert word in err[0], err[0]
    return err[0]


def alive(procs) -> list[int]:
    """The pids of the psutil processes ``procs`` still running (zombies count as ended)."""
    import psutil

    out = []
    for p in procs:
        try:
            if p.is_running() and p.status() != psutil.STATUS_ZOMBIE:
                out.append(p.pid)
        except psutil.NoSuchProcess:
            pass
    return out


def default_signals() -> None:
    """``preexec_fn`` for a child that a test signals: SIGINT, SIGTERM and SIGHUP at their defaults,
    whatever this process inherited (under nohup, as CI may run, SIGHUP is ignored, and an ignored
    signal stays ignored in every command: `scenarios.cli`)."""
    import signal

    for signum in (signal.SIGINT, signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, signal.SIG_DFL)


def same_steps(a, b) -> bool:
    """Whether two records of vector steps (nested dicts, lists and tuples of arrays, scalars,
    strings and None) hold the same values with the same dtypes and types."""
    if isinstance(a, dict):
        return isinstance(b, dict) and a.keys() == b.keys() and all(same_steps(a[k], b[k]) for k in a)
    if isinstance(a, (tuple, list)):
        return isinstance(b, (tuple, list)) and len(a) == len(b) and all(same_steps(x, y) for x, y in zip(a, b))
    if a is None or b is None:
        return a is b
    if isinstance(a, (str, bool, int, float)):
        return type(a) is type(b) and a == b
    return np.asarray(a).dtype == np.asarray(b).dtype and np.array_equal(a, b)

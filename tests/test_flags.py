"""Every numeric (and output) flag of every command refuses each bad value the same way.

The flags are defined once (`scenarios.options`); a bad value is argparse's one line,
``prog: error: argument --flag: ...``, exit 2, before anything is written or run. The
cases come from one table, `BAD`, and `test_every_checked_flag_has_bad_values` reads every
command's own parser, so a new flag without a row here fails. Nothing is simulated.
"""

from __future__ import annotations

import argparse
from pathlib import Path
from unittest import mock

import numpy as np
import pytest

from scenarios import MAX_FRAMES, MAX_RUNS, MAX_SEEDS, options
from scenarios.cli import ArgumentParser, run
from scenarios.core.seeding import MAX_SEED, MAX_SEED_COUNT
from scenarios.store.recorder import Recorder
from selection.decision import Decision

#: Every command with a ``main`` (``python -m scenarios.X``) and the arguments it needs
#: besides the flag under test ({tmp}: an empty folder but for ``file``, a file).
COMMANDS = {
    "calibrate": [],
    "choice_test": ["--out", "{tmp}/out"],
    "experiment": ["--out", "{tmp}/out"],
    "exposure": ["1E1Ep"],
    "figures": ["{tmp}/missing.npz", "--out", "{tmp}/out.png"],
    "migrate": ["{tmp}"],
    "render": ["1E1Ep", "--out", "{tmp}/out"],
    "report": ["{tmp}"],
    "sensitivity": ["--out", "{tmp}/out"],
    "study": ["{tmp}/plan.yaml", "--out", "{tmp}/out"],
    "survival": ["--scenario", "1E1Ep"],
    "verify": ["{tmp}"],
    "repath": ["{tmp}"],
}

NOT_NUMBERS = ["nan", "inf", "-inf", "x", ""]
INTEGER = ["1.5", "2.0", "1e3", *NOT_NUMBERS]
SECONDS = ["0", "-1", "86401", "1e400", *NOT_NUMBERS]

#: The bad values of each checked flag: (command, flag) first, then the flag alone.
BAD = {
    "--workers": ["-1", "1025", *INTEGER],
    "--seed": ["-1", str(MAX_SEED + 1), "9" * 5000, *INTEGER],
    "--environments": ["0", "-1", str(MAX_SEED_COUNT + 1), *INTEGER],
    "--duration": SECONDS,
    "--time-limit": SECONDS,
    "--speed": ["0", "-1", "86401", *NOT_NUMBERS],
    "--fps": ["0", "-1", "61", *INTEGER],
    "--step": ["0", "-0.1", "0.6", "0.3", "0.001", "5e-324", *NOT_NUMBERS],
    "--E": ["-0.1", "1.1", *NOT_NUMBERS],
    "--Ep": ["-0.1", "1.1", *NOT_NUMBERS],
    "--out": ["{tmp}/file", "{tmp}/file/x", ""],
    "--frame-every": ["0", "-1", "864001", *INTEGER],
    "--trajectories": ["0", "101", *INTEGER],
    "--levels": ["1", "21", *INTEGER],
    "--calibrate-seeds": ["-1", str(MAX_SEEDS + 1), *INTEGER],
    "--sample": ["0", "-1", "10001", *INTEGER],
    "--pick-seed": ["-1", str(MAX_SEED + 1), *INTEGER],
    "--hires": ["big", "0x0", "4097x128", "640x1", "nanxnan", "640x", ""],
    ("calibrate", "--seeds"): ["0", "-1", str(MAX_SEEDS + 1), *INTEGER],
    ("exposure", "--seeds"): ["0", "-1", str(MAX_SEEDS + 1), *INTEGER],
    ("experiment", "--seeds"): ["-1", "5-3", "1.5", "x", "nan", "inf", f"0-{MAX_SEED_COUNT}", str(MAX_SEED + 1)],
    ("sensitivity", "--seeds"): ["-1", "5-3", "1.5", "x", "nan", "inf", f"0-{MAX_SEED_COUNT}", str(MAX_SEED + 1)],
    ("figures", "--out"): ["{tmp}", "{tmp}/file/x", "{tmp}/missing/x.png", ""],
}


def main_of(command: str):
    return __import__(f"scenarios.{command}", fromlist=["main"]).main


class _Parsed(Exception):
    pass


def parser_of(command: str) -> argparse.ArgumentParser:
    """The parser ``command``'s main builds: caught when main asks it to parse (nothing runs)."""
    seen = []

    def capture(self, args=None, namespace=None):
        seen.append(self)
        raise _Parsed

    with mock.patch.object(ArgumentParser, "parse_args", capture):
        with pytest.raises(_Parsed):
            main_of(command)([])
    return seen[0]


def checked_flags(parser: argparse.ArgumentParser) -> dict[str, argparse.Action]:
    """Every option whose value is checked as it is read (a ``type=`` or the seed-list action)."""
    return {
        a.option_strings[-1]: a
        for a in parser._actions
        if a.option_strings and (a.type is not None or isinstance(a, options.SeedList))
    }


PARSERS = {command: parser_of(command) for command in COMMANDS}


def bad_values(command: str, flag: str) -> list[str]:
    return BAD.get((command, flag), BAD.get(flag, []))


CASES = [
    (command, flag, value)
    for command in COMMANDS
    for flag in checked_flags(PARSERS[command])
    for value in bad_values(command, flag)
]


@pytest.fixture
def folder(tmp_path: Path) -> Path:
    (tmp_path / "file").write_text("")
    return tmp_path


def call(command: str, argv: list[str], capsys) -> tuple[int, str, list[str]]:
    with pytest.raises(SystemExit) as exit_:
        run(main_of(command), argv)
    out, err = capsys.readouterr()
    return exit_.value.code, out, err.splitlines()


def test_every_checked_flag_has_bad_values():
    missing = [(c, f) for c in COMMANDS for f in checked_flags(PARSERS[c]) if not bad_values(c, f)]
    assert not missing, f"flags without bad values in BAD: {missing}"
    assert len(CASES) > 300


@pytest.mark.parametrize("command", COMMANDS)
def test_every_numeric_flag_is_a_shared_definition(command):
    """No ad-hoc ``type=int`` / ``type=float``: each checked flag's type comes from
    `scenarios.options` (render's ``--hires`` is render's own)."""
    for flag, action in checked_flags(PARSERS[command]).items():
        if (command, flag) == ("render", "--hires"):
            continue
        assert isinstance(action, options.SeedList) or action.type.__module__ == "scenarios.options", (command, flag)
    for action in PARSERS[command]._actions:
        assert action.type not in (int, float), (command, action.option_strings)


def _short(value) -> str:
    text = str(value)
    return text if len(text) <= 20 else f"{text[:8]}...({len(text)} characters)"


@pytest.mark.parametrize("command, flag, value", CASES, ids=_short)
def test_a_bad_value_is_one_line_exit_2_before_anything_is_written(folder, capsys, command, flag, value):
    argv = [a.format(tmp=folder) for a in COMMANDS[command]] + [f"{flag}={value.format(tmp=folder)}"]
    code, out, err = call(command, argv, capsys)
    assert code == 2 and out == "", (code, out, err)
    assert len(err) == 1 and err[0].startswith(f"python -m scenarios.{command}: error: argument {flag}: "), err
    assert "Traceback" not in err[0] and len(err[0]) < 400
    assert sorted(p.name for p in folder.iterdir()) == ["file"]  # no --out folder, no file


# ---------------------------------------------------------------------------------------------
# What the flags accept, and what they mean
# ---------------------------------------------------------------------------------------------


def parse(command: str, *argv: str) -> argparse.Namespace:
    return PARSERS[command].parse_args(list(argv))


@pytest.mark.parametrize("command", [c for c in COMMANDS if "--workers" in checked_flags(PARSERS[c])])
def test_workers_zero_or_omitted_is_every_core(folder, command):
    base = [a.format(tmp=folder) for a in COMMANDS[command]]
    assert parse(command, *base).workers is None
    assert parse(command, *base, "--workers", "0").workers is None
    assert parse(command, *base, "--workers", "3").workers == 3
    assert parse(command, *base, "--workers", "1024").workers == 1024


def test_the_bounds_themselves_are_accepted(folder):
    out = str(folder / "out")
    args = parse(
        "choice_test",
        "--E",
        "0",
        "--Ep",
        "1",
        "--seed",
        str(MAX_SEED),
        "--time-limit",
        "86400",
        "--step",
        "0.5",
        "--out",
        out,
    )
    assert (args.E, args.Ep, args.seed, args.time_limit, args.step) == (0.0, 1.0, MAX_SEED, 86400.0, 0.5)
    assert parse("choice_test", "--step", "0.25").step == 0.25
    assert parse("choice_test", "--step", str(1 / 707)).step == 1 / 707  # 2 x 706**2 runs: within MAX_RUNS
    assert parse("calibrate", "--seeds", str(MAX_SEEDS)).seeds == MAX_SEEDS
    assert parse("experiment", "--out", out, "--seeds", f"0-{MAX_SEED_COUNT - 1}").seeds == list(range(MAX_SEED_COUNT))
    assert parse("experiment", "--out", out, "--seeds", "1000-1002", "7,5", "1001").seeds == [1000, 1001, 1002, 7, 5]
    assert parse("experiment", "--out", out, "--environments", str(MAX_SEED_COUNT)).environments == MAX_SEED_COUNT
    args = parse("survival", "--scenario", "x", "--speed", "0.001", "--fps", "60", "--frame-every", "864000")
    assert (args.speed, args.fps, args.frame_every) == (0.001, 60, 864000)
    assert parse("sensitivity", "--out", out).seeds == [1030, 1031, 1032, 1033]  # the default, parsed
    assert parse("sensitivity", "--out", out, "--calibrate-seeds", "0").calibrate_seeds == 0
    assert parse("render", "x", "--hires", "8x2").hires == (8, 2)
    assert sorted(p.name for p in folder.iterdir()) == ["file"]


# ---------------------------------------------------------------------------------------------
# Plans and videos too large for one command are refused with their size
# ---------------------------------------------------------------------------------------------


def refused(command: str, argv: list[str], folder: Path, capsys, *words: str) -> str:
    """``command argv`` exits 2 with one line holding ``words``, and adds nothing to ``folder``."""
    before = sorted(p.name for p in folder.iterdir())
    code, out, err = call(command, argv, capsys)
    assert code == 2 and out == "" and len(err) == 1, (code, out, err)
    assert all(w in err[0] for w in words), err
    assert sorted(p.name for p in folder.iterdir()) == before
    return err[0]


def test_an_experiment_of_more_than_max_runs_is_refused_with_its_size(folder, capsys):
    line = refused(
        "experiment",
        ["--out", str(folder / "out"), "--environments", str(MAX_SEED_COUNT), "--selectors", "cbg", "gpr"],
        folder,
        capsys,
        f"the plan is {3 * MAX_SEED_COUNT * 2 * 2} runs",
        "3 conditions x 100000 seeds x 2 models x 2 selectors",
        str(MAX_RUNS),
    )
    assert line.startswith("error: --conditions, --environments/--seeds, --models, --selectors: ")


def test_a_sensitivity_study_of_more_than_max_runs_is_refused_with_its_size(folder, capsys):
    pytest.importorskip("SALib")
    refused(
        "sensitivity",
        ["--out", str(folder / "out"), "--seeds", "1000-50999"],
        folder,
        capsys,
        "the plan is",
        "50000 seeds x 2 models x 3 conditions",
        str(MAX_RUNS),
    )


def test_a_study_of_more_than_max_runs_is_refused_with_its_size(folder, capsys):
    plan = folder / "plan.yaml"
    plan.write_text("base: v0.2-table1\nseeds: 1000-100999\nvariants: {a: {}, b: {}, c: {}}\n")
    refused(
        "study",
        [str(plan), "--out", str(folder / "out")],
        folder,
        capsys,
        f"the plan is {3 * 100_000 * 3 * 2} runs",
        "3 variants x (100000 seeds x 3 conditions x 2 models",
    )
    refused(
        "study",
        [str(plan), "--out", str(folder / "out"), "--only", "a", "b"],
        folder,
        capsys,
        f"the plan is {2 * 100_000 * 3 * 2} runs",
        "2 variants x",
    )


def test_a_choice_grid_of_more_than_max_runs_is_refused_with_its_size(folder, capsys):
    refused(
        "choice_test",
        ["--grid", "--step", "0.001", "--out", str(folder / "out")],
        folder,
        capsys,
        "argument --step: step 0.001 makes a grid of 1996002 runs (2 per cell)",
        str(MAX_RUNS),
    )


def test_a_video_of_more_than_max_frames_is_refused_with_its_size(folder, capsys):
    video = str(folder / "v.mp4")
    refused(
        "render",
        ["1E1Ep", "--video", video, "--duration", "86400", "--speed", "0.5", "--fps", "60"],
        folder,
        capsys,
        "error: --speed, --fps: ",
        f"would be {86400 * 120 + 1} frames",
        str(MAX_FRAMES),
    )
    refused(
        "survival",
        ["--scenario", "1E1Ep", "--video", video, "--speed", "0.001", "--fps", "60"],
        folder,
        capsys,
        "error: --speed, --fps: ",
        "frames, more than",
    )  # the scenario's own duration
    recording = folder / "trial.npz"
    _recording(recording, cycles=5)
    refused(
        "figures",
        [str(recording), "--video", video, "--speed", "1e-9"],
        folder,
        capsys,
        "error: --speed, --fps: ",
        "frames, more than",
    )


def _recording(path: Path, cycles: int) -> None:
    recorder = Recorder(cycles)
    for i in range(cycles):
        active = np.zeros(8, dtype=bool)
        active[i % 8] = True
        decision = Decision(np.full(8, 0.5), np.full(8, 0.1), active)
        recorder.record(
            i * 0.1, (0.0, 0.0, 0.0), 1.0, 0.0, np.full(8, 0.5), decision, 0, (0.0, 0.0), np.full(8, 0.5), (0.0, 0.0)
        )
    recorder.save(path, {"scenario": "x", "seed": 0})


def test_write_video_refuses_too_many_frames_from_code(folder):
    from scenarios.analysis import video

    with pytest.raises(ValueError, match="more than 1000000"):
        video.check_video_frames(86400.0, 0.01, 5)
    video.check_video_frames(86400.0, 0.5, 5)  # 864001 frames
    with pytest.raises(ValueError, match="too many frames"):
        video.check_video_frames(86400.0, 1e-320, 60)

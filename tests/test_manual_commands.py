"""Every command the manual (docs/) and the README show is run here, in the order of its page,
in a scratch folder that sees the repository (its results copied, so nothing committed is
touched), except the long ones, named in `LONG` with the reason. A fenced Python block whose
first line is ``# NAME.py`` is written to that file first (the plug-in selector's page).

Optional parts of a usage line (``[--selector cbg|gpr]``) are left out; a command that exits
other than 0 fails the test with its output."""

from __future__ import annotations

import os
import re
import shlex
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
STARTS = ("python -m ", "pip install ", "mkdocs ")

#: Commands not run here, by their start, and why (each a few minutes to hours, or run elsewhere).
LONG = {
    "pip install": "installs packages (CI runs the README's install lines)",
    "python -m pytest": "the test suite itself",
    "python -m scenarios.experiment": "a sweep of 30-min trials (minutes to hours); tests/test_experiment.py runs short ones",
    "python -m scenarios.study": "37 min of exploration trials",
    "python -m scenarios.sensitivity": "48 min of sensitivity trials",
    "python -m scenarios.fit ": "the fit of issue 20: hours",
    "python -m scenarios.fit_check": "hundreds of 30-min trials after the fit",
    "python -m scenarios.calibrate": "ten 30-min trials, and --write edits the example's file",
    "python -m scenarios.rl": "the RL benchmark: 250 episodes, and training for tens of minutes; "
    "tests/test_rl.py and tests/test_sb3.py run every subcommand shorter",
    "python -m scenarios.verify results/table1 --sample": "twelve 30-min trials",
    "python -m scenarios.choice_test --grid": "162 choice runs (the map and its mirror)",
    # a single 30-min trial takes 15-25 s here; these are run shorter by the tests named
    "python -m scenarios.survival --scenario scenarios/layouts/1E1Ep.yaml --record": "a 30-min trial (18 s), "
    "whose recording the two figures commands after it re-render (tests/test_video.py does it on a short one)",
    "python -m scenarios.figures trial.npz": "re-renders that 30-min recording (19 s as MP4, 73 s as GIF)",
    "python -m scenarios.survival --scenario scenarios/layouts/4E1Ep.yaml --seed 3 --adaptive": "a 30-min trial "
    "(21 s); tests/test_trial.py runs the command shorter",
    "python -m scenarios.survival --scenario 4E1Ep --selector my_models:Greedy": "a 30-min trial (20 s); "
    "tests/test_plugin_selectors.py runs the plug-in shorter",
    "python -m scenarios.verify results/table1 --trials": "two 30-min trials rerun (25 s); tests/test_verify.py "
    "checks the same",
}


def commands(page: Path) -> list[str]:
    """The page's commands: indented or fenced lines starting with one of `STARTS`, with their
    backslash continuations, trailing comments and optional parts removed."""
    out, lines, i = [], page.read_text().splitlines(), 0
    while i < len(lines):
        text = lines[i].strip()
        if lines[i].startswith(("    ", "\t")) and text.startswith(STARTS):
            while text.endswith("\\") and i + 1 < len(lines):
                i += 1
                text = text[:-1].rstrip() + " " + lines[i].strip()
            text = re.sub(r"\s+#\s.*$", "", text)
            text = re.sub(r"\s+\[[^\]]*\]", "", text)  # optional parts of a usage line
            out.append(" ".join(text.split()))
        i += 1
    return out


def files(page: Path) -> dict[str, str]:
    """The page's ``# NAME.py`` Python blocks, by file name."""
    blocks = re.findall(r"```python\n# (\w+\.py)[^\n]*\n(.*?)```", page.read_text(), re.S)
    return {name: body for name, body in blocks}


def reason_to_skip(command: str) -> str | None:
    for start, why in LONG.items():
        if command.startswith(start):
            return why
    return None


CASES = [(page, commands(page)) for page in PAGES if commands(page)]


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """A folder in which the repository's folders are visible (linked) but its results are a copy."""
    root = tmp_path_factory.mktemp("manual")
    for entry in ROOT.iterdir():
        if entry.name in ("results", ".git") or entry.name.startswith("."):
            continue
        (root / entry.name).symlink_to(entry)
    shutil.copytree(ROOT / "results", root / "results", ignore=shutil.ignore_patterns("*.npz"))
    return root


def test_the_pages_show_commands_and_the_long_ones_are_named():
    shown = [part for _, cs in CASES for c in cs for part in c.split(" && ")]
    assert len(shown) >= 30
    run = [c for c in shown if reason_to_skip(c) is None]
    assert len(run) >= 8, run
    for start in LONG:  # no stale entry: each names a command some page shows
        assert any(c.startswith(start) for c in shown), start


@pytest.mark.parametrize("page, shown", CASES, ids=[str(p.relative_to(ROOT)) for p, _ in CASES])
def test_every_command_of_the_page_runs(page, shown, scratch, tmp_path):
    cwd = tmp_path / "cwd"
    cwd.mkdir()
    for entry in scratch.iterdir():
        (cwd / entry.name).symlink_to(entry)
    for name, body in files(page).items():
        (cwd / name).write_text(body)
    env = {**os.environ, "PYTHONPATH": str(cwd), "NO_MKDOCS_2_WARNING": "1"}
    ran = 0
    for command in shown:
        for part in command.split(" && "):
            if reason_to_skip(part) is not None:
                continue
            argv = shlex.split(part)
            argv[0] = sys.executable if argv[0] == "python" else argv[0]
            res = subprocess.run(argv, cwd=cwd, env=env, capture_output=True, text=True, timeout=600)
            assert res.returncode == 0, f"{page.name}: {part}\n{res.stdout[-1500:]}\n{res.stderr[-1500:]}"
            ran += 1
    if ran == 0:
        pytest.skip(f"every command of {page.name} is long: " + "; ".join(sorted({reason_to_skip(c) for c in shown})))

"""What `pip install .` installs runs from anywhere: every module imports and the quick start's
command answers, run from a folder outside the checkout (in CI, where the install is not
editable, this imports the installed copy, so a subpackage or a data file missing from
setup.py fails here)."""

from __future__ import annotations

import importlib.util
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("robot", "selection", "behaviours", "scenarios")


def _modules() -> list[str]:
    out = []
    for package in PACKAGES:
        for path in sorted((ROOT / package).rglob("*.py")):
            parts = path.relative_to(ROOT).with_suffix("").parts
            out.append(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    return out


#: Modules that need the .[rl] extra (Stable-Baselines3, PyTorch), which the README's test
#: install leaves out: imported here where it is installed (.ci/run's third line runs this file).
NEEDS_RL = (
    "scenarios.cycle.gym_extractor",
    "scenarios.cycle.gym_vector",
    "scenarios.cycle.shared_step",
    "scenarios.procedures.rl_learned",
)


def test_every_module_imports_from_outside_the_checkout(tmp_path):
    has_rl = importlib.util.find_spec("stable_baselines3") is not None and importlib.util.find_spec("torch") is not None
    modules = [m for m in _modules() if has_rl or m not in NEEDS_RL]
    assert has_rl or len(modules) == len(_modules()) - len(NEEDS_RL)  # every name in NEEDS_RL is a module
    code = "import importlib, sys\nfor m in sys.argv[1:]:\n    importlib.import_module(m)\n"
    run = subprocess.run([sys.executable, "-c", code, *modules], capture_output=True, text=True, cwd=tmp_path)
    assert run.returncode == 0, run.stderr[-2000:]


def test_the_quick_start_runs_from_outside_the_checkout(tmp_path):
    run = subprocess.run(
        [
            sys.executable,
            "-m",
            "scenarios.choice_test",
            "--E",
            "0.4",
            "--Ep",
            "0.7",
            "--exposure",
            "4E1Ep",
            "--time-limit",
            "8",
        ],
        capture_output=True,
        text=True,
        cwd=tmp_path,
    )
    assert run.returncode == 0, run.stderr[-2000:]
    assert run.stdout.startswith("E=0.4, Ep=0.7, rho 4E1Ep: "), run.stdout
    assert list(tmp_path.iterdir()) == []  # nothing written where it was run

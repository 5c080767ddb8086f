"""The selection package stands alone: no PyBullet, and the public names are there."""

import os
import subprocess
import sys
from pathlib import Path

import selection

REPO = Path(__file__).resolve().parents[1]


#: The robot modules `selection` may use: the Percept contract and the shared, pure parameter and YAML
#: modules (robot/params.py, robot/param_spec.py and what they import, robot/strict_yaml.py), none of which
#: loads a simulator.
PURE = ("robot.percept", "robot.params", "robot.param_spec", "robot.param_values", "robot.errors", "robot.strict_yaml")


def test_importing_selection_does_not_import_pybullet():
    script = (
        "import sys, selection, selection.registry, selection.motivation, selection.saliences\n"
        "bad = sorted(m for m in sys.modules if m.split('.')[0] in ('pybullet', 'pybullet_data', 'cv2')"
        f" or (m.startswith('robot.') and m not in {PURE!r}))\n"
        "print(','.join(bad))\n"
    )
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    result = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == ""


def test_public_api():
    for name in (
        "CBG",
        "CBGParams",
        "GPR",
        "GPRParams",
        "WTA",
        "IfThenElse",
        "Decision",
        "SELECTORS",
        "make_selector",
        "ACTIONS",
        "Action",
        "g",
        "f",
        "SalienceParams",
        "compute_saliences",
        "AdaptiveMotivation",
        "MotivationParams",
        "load_parameters",
    ):
        assert hasattr(selection, name), name
    assert selection.ACTIONS == (
        "WanderEp",
        "ApproachEp",
        "ReloadEp",
        "WanderE",
        "ApproachE",
        "ReloadE",
        "AvoidObstacle",
        "Sleep",
    )
    assert [int(a) for a in selection.Action] == list(range(8))
    assert selection.Action.Sleep.name == selection.ACTIONS[7]

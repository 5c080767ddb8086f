"""Issue 9: the choice test run in the arena and its mirror image."""

import json
import math
import subprocess
import sys

import pytest

from robot.errors import ScenarioError
from robot.scenario import mirrored
from robot.scenario_files import load_scenario
from robot.scenario_schema import scenario_from_dict
from scenarios.procedures import choice as choice_test
from scenarios.procedures import choice_grid as grid
from scenarios.procedures import exposure


def _by_type(scenario):
    return {r.type: r.position for r in scenario.resources.placed}


def test_mirrored_choice_arena_swaps_sides_and_keeps_distances():
    arena = load_scenario(choice_test.ARENA)
    mirror = mirrored(arena)
    before, after = _by_type(arena), _by_type(mirror)
    assert before["E"][1] > 0 > before["Ep"][1]  # shipped: E on the left
    assert after["E"][1] < 0 < after["Ep"][1]  # mirrored: E on the right
    robot = mirror.robot.position
    for t in ("E", "Ep"):
        assert after[t] == (before[t][0], -before[t][1])
        assert math.dist(after[t], robot) == pytest.approx(math.dist(before[t], arena.robot.position))
    assert mirror.robot.yaw_deg == -arena.robot.yaw_deg
    assert mirrored(mirror) == arena


def test_mirrored_reflects_obstacles_and_robot_pose():
    s = scenario_from_dict(
        {
            "name": "m",
            "obstacles": [{"position": [1.0, 2.0], "size": [0.5, 1.0], "yaw_deg": 30}],
            "resources": {"placed": [{"type": "E", "position": [3.0, 1.0]}]},
            "robot": {"position": [0.5, -1.0], "yaw_deg": 40},
        }
    )
    m = mirrored(s)
    assert m.obstacles[0].position == (1.0, -2.0) and m.obstacles[0].yaw_deg == -30
    assert m.robot.position == (0.5, 1.0) and m.robot.yaw_deg == -40
    assert mirrored(m) == s


@pytest.mark.parametrize(
    "data",
    [
        {"name": "r", "resources": {"random": {"E": 2}}, "robot": {"position": [0, 0], "yaw_deg": 0}},
        {"name": "r", "resources": {"placed": [{"type": "E", "position": [3.0, 1.0]}]}, "robot": {"yaw_deg": 0}},
        {"name": "r", "resources": {"placed": [{"type": "E", "position": [3.0, 1.0]}]}, "robot": {"position": [0, 0]}},
    ],
)
def test_a_random_scenario_is_refused(data):
    with pytest.raises(ScenarioError):
        mirrored(scenario_from_dict(data))


def test_a_mirrored_cell_has_E_on_the_right():
    rho = exposure.rho_for("rho0")
    setting = choice_test.CellSetting(0.5, 0.5, rho, time_limit=1.0)
    run = choice_test.run_choice(setting, mirror=True)
    E = next(r for r in run.layout["resources"] if r["type"] == "E")
    rx, ry = run.layout["robot"]["position"]
    yaw = run.layout["robot"]["yaw"]
    bearing_e = math.atan2(E["position"][1] - ry, E["position"][0] - rx) - yaw
    assert bearing_e < 0 and isinstance(run.co_selected, bool)
    plain = choice_test.run_choice(setting)
    E0 = next(r for r in plain.layout["resources"] if r["type"] == "E")
    assert E0["position"][1] > 0


def test_the_grid_summary_reports_the_split_share(tmp_path):
    rho = exposure.rho_for("rho0")
    s = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=5.0, workers=1)
    assert s["cells"] == 1 and 0.0 <= s["split_share"] <= 1.0 and 0.0 <= s["share_E_mirrored"] <= 1.0
    saved = json.loads((tmp_path / "choice_rho0.json").read_text())
    assert saved["split_share"] == s["split_share"]
    header = (tmp_path / "choice_rho0.csv").read_text().splitlines()[0].split(",")
    for col in ("chosen_mirror", "time_s_mirror", "co_selected", "co_selected_mirror"):
        assert col in header


def test_the_grid_fingerprint_marks_mirrored_maps():
    from scenarios.cycle.settings import resolve
    from scenarios.store.fingerprint import digest

    rho = exposure.rho_for("rho0")
    old = digest(
        {
            "kind": "choice-grid",
            "arena": resolve(load_scenario(choice_test.ARENA), None, "cbg", 60.0).content(),
            "rho": [float(v) for v in rho.values()],
            "step": 0.1,
            "seed": 0,
        }
    )
    assert grid.grid_fingerprint(rho, 0.1, 0, "cbg", 60.0) != old


def test_the_one_cell_command_says_whether_the_answers_agree():
    out = subprocess.run(
        [sys.executable, "-m", "scenarios.choice_test", "--E", "0.4", "--Ep", "0.7", "--time-limit", "10"],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    assert "mirrored arena:" in out and ("same answer" in out or "DIFFERENT answer" in out)
    js = json.loads(
        subprocess.run(
            [
                sys.executable,
                "-m",
                "scenarios.choice_test",
                "--E",
                "0.4",
                "--Ep",
                "0.7",
                "--time-limit",
                "10",
                "--json",
            ],
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    )
    assert set(js["mirror"]) == {"chosen", "time_s", "co_selected"}
    assert js["same_in_mirror"] == (js["chosen"] == js["mirror"]["chosen"])

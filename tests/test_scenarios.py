"""Scenario files: the shipped layouts, random placement, and every kind of bad input."""

import itertools
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from robot.errors import ScenarioError
from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.core.seeding import streams

REPO = Path(__file__).resolve().parents[1]
CONDITIONS = {"1E1Ep": (1, 1), "4E1Ep": (4, 1), "1E4Ep": (1, 4)}


@pytest.mark.parametrize("name", CONDITIONS)
def test_conditions_place_resources_at_random_from_a_seed(name):
    scenario = load_scenario(LAYOUTS / f"{name}.yaml")
    assert scenario.arena.size == 15.0 and scenario.duration_s == 1800.0
    n_e, n_ep = CONDITIONS[name]
    for seed in range(30):
        layout = scenario.layout(streams(seed).layout)
        assert (layout.count("E"), layout.count("Ep")) == (n_e, n_ep)
        for r in layout.resources:
            assert max(abs(r.position[0]), abs(r.position[1])) <= 7.5 - 1.0  # >= 1 m from the walls
        for a, b in itertools.combinations(layout.resources, 2):
            assert math.dist(a.position, b.position) >= 1.0  # no overlap
        x, y = layout.robot_position
        assert max(abs(x), abs(y)) <= 6.5
        assert layout == scenario.layout(streams(seed).layout)  # same seed, same layout
    assert scenario.layout(streams(1).layout) != scenario.layout(streams(2).layout)


def test_choice_arena_has_both_resources_in_view_at_equal_distance(body_factory):
    scenario = load_scenario(LAYOUTS / "choice.yaml")
    layout = scenario.layout(streams(0).layout)
    (e,), (ep,) = ([r for r in layout.resources if r.type == t] for t in ("E", "Ep"))
    assert math.dist(e.position, layout.robot_position) == pytest.approx(math.dist(ep.position, layout.robot_position))
    from robot.body import Body

    with Body(scenario, layout) as body:
        p = body.perceive()
    assert p.view("E").seen and p.view("Ep").seen and not p.view("E").on and not p.view("Ep").on
    assert p.view("E").bearing == pytest.approx(-p.view("Ep").bearing, abs=0.02)


BAD = [
    # (yaml text, key named in the message, words of the allowed values)
    ("name: x\nresources: {random: {E: 1}}\ncolour: red\n", "colour", "allowed: name"),
    ("name: x\nresources: {random: {E: 1}}\narena: {size: big}\n", "arena.size", "number in [2, 100]"),
    ("name: x\nresources: {random: {E: -1}}\n", "resources.random.E", "integer >= 0"),
    ("name: x\nresources: {random: {X: 1}}\n", "resources.random.X", "allowed: E, Ep"),
    (
        "name: x\nresources: {placed: [{type: food, position: [0, 0]}]}\n",
        "resources.placed[0].type",
        "allowed types are E, Ep",
    ),
    (
        "name: x\nresources: {placed: [{type: E, position: [9, 0]}]}\n",
        "resources.placed[0].position",
        "outside the arena",
    ),
    (
        "name: x\nresources: {placed: [{type: E, position: [1, 0]}, {type: Ep, position: [1.2, 0]}]}\n",
        "resources.placed[1].position",
        "overlaps resources.placed[0]",
    ),
    ("name: x\nresources: {placed: [{type: E, position: [1]}]}\n", "resources.placed[0].position", "two numbers"),
    ("name: x\nresources: {random: {E: 1}}\nrobot: {E: 1.5}\n", "robot.E", "in [0, 1]"),
    ("name: x\nresources: {random: {E: 1}}\nrobot: {Ep: -0.1}\n", "robot.Ep", "in [0, 1]"),
    ("name: x\nresources: {random: {E: 1}}\nmetabolism: {e_decay: -0.007}\n", "metabolism.e_decay", "in [0, 1000]"),
    (
        "name: x\nresources: {random: {E: 1}}\nmetabolism: {reload_rate: 1}\n",
        "metabolism.reload_rate",
        "allowed: e_decay",
    ),
    ("name: x\nresources: {random: {E: 1}}\nduration_s: 0\n", "duration_s", "> 0"),
    ("name: x\nresources: {random: {E: 1}}\nobstacles: {a: 1}\n", "obstacles", "list"),
    (
        "name: x\nresources: {random: {E: 1}}\nobstacles: [{position: [0, 0], size: [0, 1]}]\n",
        "obstacles[0].size",
        "> 0",
    ),
    (
        "name: x\nresources: {placed: [{type: E, position: [0, 0]}]}\nobstacles: [{position: [0, 0], size: [2, 2]}]\n",
        "resources.placed[0].position",
        "overlaps obstacles[0]",
    ),
    (
        "name: x\nresources: {random: {E: 1}}\nrobot: {position: [0, 0]}\nobstacles: [{position: [0, 0], size: [2, 2]}]\n",
        "robot.position",
        "inside obstacles[0]",
    ),
    ("name: x\n", "resources.placed", "no resources"),
    ("- just\n- a list\n", "(top level)", "must be a mapping"),
    ("name: x\nresources: {random: {E: 1}}\nselection: 3\n", "selection", "mapping"),
    ("name: x\nresources: {random: {E: true}}\n", "resources.random.E", "integer >= 0"),
]


@pytest.mark.parametrize("text, key, allowed", BAD)
def test_bad_scenarios_name_the_file_the_key_and_what_is_allowed(tmp_path, text, key, allowed):
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert message.startswith(f"{path}: {key}: "), message
    assert allowed in message
    assert "\n" not in message


def test_not_yaml_and_unreadable_files(tmp_path):
    broken = tmp_path / "broken.yaml"
    broken.write_text("name: [unclosed\n")
    with pytest.raises(ScenarioError, match=r"broken.yaml: is not valid YAML at line \d+"):
        load_scenario(broken)
    binary = tmp_path / "binary.yaml"
    binary.write_bytes(b"\xff\xfe\x00\x01")
    with pytest.raises(ScenarioError, match="binary.yaml: cannot be read"):
        load_scenario(binary)
    with pytest.raises(ScenarioError, match="missing.yaml: no such file"):
        load_scenario(tmp_path / "missing.yaml")
    with pytest.raises(ScenarioError, match="cannot be read"):
        load_scenario(tmp_path)  # a folder


def test_a_scenario_can_never_construct_objects(tmp_path):
    evil = tmp_path / "evil.yaml"
    marker = tmp_path / "pwned"
    evil.write_text(f"name: !!python/object/apply:os.system ['touch {marker}']\nresources: {{random: {{E: 1}}}}\n")
    with pytest.raises(ScenarioError, match="not valid YAML"):
        load_scenario(evil)
    assert not marker.exists()


def test_too_many_random_resources_is_a_clear_error(tmp_path):
    path = tmp_path / "crowded.yaml"
    path.write_text("name: crowded\narena: {size: 3}\nresources: {random: {E: 30}, wall_clearance: 0.5}\n")
    scenario = load_scenario(path)
    with pytest.raises(ScenarioError, match="resources.random: cannot place"):
        scenario.layout(np.random.default_rng(0))


def run_cli(*args, cwd=REPO):
    return subprocess.run([sys.executable, "-m", *args], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_render_cli_writes_camera_and_overhead_pngs(tmp_path):
    out = tmp_path / "frames"
    res = run_cli("scenarios.render", str(LAYOUTS / "4E1Ep.yaml"), "--seed", "3", "--out", str(out))
    assert res.returncode == 0, res.stderr
    names = sorted(p.name for p in out.iterdir())
    assert names == ["camera_00000.png", "camera_hires_00000.png", "overhead_00000.png"]
    import cv2

    overhead = cv2.imread(str(out / "overhead_00000.png"))
    assert overhead.shape[0] == overhead.shape[1] > 500
    reds = (overhead[:, :, 2] > 200) & (overhead[:, :, 1] < 80) & (overhead[:, :, 0] < 80)
    assert reds.sum() > 4 * 200  # four 50 cm E squares of 20 x 20 px
    hires = cv2.imread(str(out / "camera_hires_00000.png"))
    assert hires.shape[:2] == (128, 640)


@pytest.mark.parametrize(
    "args, words",
    [
        (["scenarios.render", "{tmp}/nope.yaml", "--out", "{tmp}/out"], "nope.yaml: no such file"),
        (["scenarios.render", "{bad}", "--out", "{tmp}/out"], "bad.yaml: robot.E: must be a number in [0, 1]"),
        (
            ["scenarios.render", "{bad}", "--seed", "x", "--out", "{tmp}/out"],
            "argument --seed: must be an integer in [0, ",
        ),
        (["scenarios.render", "{bad}", "--seed", "-1", "--out", "{tmp}/out"], "--seed: must be an integer in [0, "),
        (["scenarios.render", "{bad}", "--hires", "big", "--out", "{tmp}/out"], "--hires: expected WIDTHxHEIGHT"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path, args, words):
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: b\nresources: {random: {E: 1}}\nrobot: {E: 2}\n")
    args = [a.format(tmp=tmp_path, bad=bad) for a in args]
    res = run_cli(*args)
    assert res.returncode == 2
    assert res.stdout == ""
    lines = res.stderr.strip().splitlines()
    assert len(lines) == 1 and words in lines[0], res.stderr
    assert "Traceback" not in res.stderr
    assert not (tmp_path / "out").exists()

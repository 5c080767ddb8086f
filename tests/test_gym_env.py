"""The Gymnasium environment of the survival task (scenarios.cycle.gym_env): the trial's own loop."""

import os
import shutil
import subprocess
import sys
from pathlib import Path

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env

from robot.scenario_files import load_scenario
from scenarios import LAYOUTS
from scenarios.cycle.gym_env import ENV_ID, SurvivalEnv
from scenarios.cycle.trial import TrialConfig, execute


def _rollout(env, seed, actions):
    obs, _ = env.reset(seed=seed)
    trajectory = [obs]
    for a in actions:
        obs, reward, terminated, truncated, info = env.step(a)
        trajectory.append((obs, reward, terminated, truncated, info["effect"], info["E"]))
        if terminated or truncated:
            break
    return trajectory


def _same(a, b):
    if isinstance(a, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, tuple):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return np.array_equal(a, b)


@pytest.mark.parametrize("mode", ["discrete", "saliences", "agent"])
def test_env_checker_passes(mode):
    env = SurvivalEnv(action_mode=mode, duration_s=2.0, render_mode="rgb_array", camera_image=True)
    try:
        check_env(env, skip_render_check=False)
    finally:
        env.close()


def test_spaces_follow_the_channel_table():
    env = SurvivalEnv(action_mode="saliences", duration_s=1.0, camera_image=True)
    assert env.action_space.shape == (8,)
    assert env.channels == (
        "WanderEp",
        "ApproachEp",
        "ReloadEp",
        "WanderE",
        "ApproachE",
        "ReloadE",
        "AvoidObstacle",
        "Sleep",
    )
    assert SurvivalEnv(duration_s=1.0).action_space.n == 8
    obs, _ = env.reset(seed=0)
    assert env.observation_space.contains(obs)
    assert obs["ranges"].shape == (16,) and obs["camera"].shape == (3, 16, 80)  # channel first
    assert np.array_equal(obs["camera"].transpose(1, 2, 0), env.parts.body.image)
    assert obs["E"][0] == np.float32(env.parts.body.metabolism.E)
    env.close()


def test_registered_id_makes_the_env():
    env = gymnasium.make(ENV_ID, scenario="1E1Ep", duration_s=1.0)
    obs, _ = env.reset(seed=3)
    _, reward, terminated, truncated, _ = env.step(0)
    assert reward == pytest.approx(0.1) and not terminated and not truncated
    env.close()


def test_same_seed_same_trajectory_and_other_seed_differs():
    actions = [k % 8 for k in range(25)]
    env = SurvivalEnv(duration_s=3.0)
    first = _rollout(env, 11, actions)
    second = _rollout(env, 11, actions)
    other = _rollout(env, 12, actions)
    env.close()
    assert _same(tuple(first), tuple(second))
    assert not _same(first[0], other[0])  # another layout, another first percept


def test_reset_without_seed_follows_the_last_seed():
    env = SurvivalEnv(duration_s=1.0)
    env.reset(seed=5)
    a = env.reset()[1]["seed"]
    env.reset(seed=5)
    b = env.reset()[1]["seed"]
    env.close()
    assert a == b


def test_agent_mode_reproduces_run_trial_exactly():
    """The CBG robot driven through the environment is run_trial's trial: same survival, same signals,
    in a world built in the client an earlier episode's world was (robot.world's ``client``)."""
    scenario = load_scenario(LAYOUTS / "4E1Ep.yaml")
    run = execute(TrialConfig(scenario, seed=4, E=0.02, duration_s=20.0))
    assert not run.result.survived  # dies within the duration: termination is tested too
    env = SurvivalEnv(scenario=str(LAYOUTS / "4E1Ep.yaml"), action_mode="agent", E=0.02, duration_s=20.0)
    env.reset(seed=9)
    while not any(env.step(0)[2:4]):  # another world first, in the same client
        pass
    client = env._client
    env.reset(seed=4)
    assert env._client == client
    steps, total, done = 0, 0.0, False
    while not done:
        _, reward, terminated, truncated, info = env.step(0)
        steps, total, done = steps + 1, total + reward, terminated or truncated
    assert terminated and not truncated and not info["alive"] and info["E"] == 0.0
    assert env.parts.body.metabolism.death_time == run.result.survival_time_s
    # the rewards add up to the survival time: the dying step pays only the time alive in it
    assert steps == run.result.cycles and total == pytest.approx(run.result.survival_time_s, abs=1e-9)
    assert 0.0 < reward == info["lived_s"] < 0.1
    assert reward == pytest.approx(run.result.survival_time_s - info["time_s"], abs=1e-9)
    mine, theirs = env.parts.recorder.arrays(), run.recorder.arrays()
    assert mine.keys() == theirs.keys()
    for key in theirs:
        assert np.array_equal(mine[key], theirs[key]), key
    assert info["gpi"].shape == (8,) and info["gpi"].min() >= 0.0
    with pytest.raises(RuntimeError, match="reset"):
        env.step(0)
    env.close()


def test_truncated_at_the_duration():
    env = SurvivalEnv(action_mode="discrete", duration_s=1.0)
    env.reset(seed=0)
    flags = [env.step(env.channels.index("Sleep"))[2:4] for _ in range(10)]  # E lasts
    assert flags[:-1] == [(False, False)] * 9 and flags[-1] == (False, True)
    env.close()


def test_discrete_action_takes_effect_alone():
    env = SurvivalEnv(action_mode="discrete", duration_s=2.0)
    env.reset(seed=2)
    for k, name in enumerate(env.channels):
        _, _, _, _, info = env.step(k)
        decision = env.parts.agent.last_decision
        assert decision.active.tolist() == [i == k for i in range(8)]
        assert np.array_equal(info["gpi"], np.full(8, -1.0))  # no selector ran
        # a movement or Sleep takes effect as the lone active channel; a reload needs its resource under the robot
        if not name.startswith("Reload"):
            assert info["action"] == name
    env.close()


def test_saliences_mode_goes_through_the_selector():
    env = SurvivalEnv(action_mode="saliences", duration_s=2.0)
    env.reset(seed=0)
    s = np.full(8, -1.0, np.float32)  # saliences 0 ...
    sleep = env.channels.index("Sleep")
    s[sleep] = 1.0  # ... but Sleep's, 1: the CBG selects it
    for _ in range(5):
        _, _, _, _, info = env.step(s)
    assert int(np.argmin(info["gpi"])) == sleep and info["gpi"].min() >= 0.0
    assert np.array_equal(env.parts.agent.last_saliences, (s.astype(np.float64) + 1.0) / 2.0)
    assert info["action"] == "Sleep"
    with pytest.raises(ValueError, match="saliences must be 8 finite"):
        env.step(np.full(8, np.nan))
    env.close()


def test_custom_reward_and_rendering():
    seen = []
    env = SurvivalEnv(duration_s=1.0, render_mode="rgb_array", reward=lambda info: (seen.append(info), -info["E"])[1])
    env.reset(seed=1)
    _, reward, _, _, info = env.step(0)
    assert reward == -info["E"] and seen == [info]
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.ndim == 3 and frame.shape[2] == 3
    assert frame.shape[0] > frame.shape[1]  # the overhead square above the camera strip
    env.close()


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"action_mode": "joystick"}, "action_mode: 'joystick' is not allowed; allowed: discrete, saliences, agent"),
        (
            {"render_mode": "ansi"},
            "render_mode: 'ansi' is not allowed; allowed: None, " + ", ".join(SurvivalEnv.metadata["render_modes"]),
        ),
        ({"scenario": "5E5Ep"}, "scenario: no shipped layout '5E5Ep'; allowed: "),
        ({"reward": 1.0}, "reward: must be a callable"),
    ],
)
def test_bad_arguments_are_one_line_errors(kwargs, message):
    with pytest.raises(ValueError) as err:
        SurvivalEnv(**kwargs)
    assert str(err.value).startswith(message) and "\n" not in str(err.value)


def test_the_manuals_example_runs(capsys):
    import re
    from pathlib import Path

    page = (Path(__file__).resolve().parents[1] / "docs" / "guides" / "gym.md").read_text()
    code = re.search(r"# Gymnasium environment.*?```python\n(.*?)```", page, re.S).group(1)
    exec(compile(code.replace("duration_s=60.0", "duration_s=2.0"), "docs/guides/gym.md", "exec"), {})
    assert capsys.readouterr().out.startswith("lived 2.0 s, E = ")


@pytest.mark.skipif(shutil.which("xvfb-run") is None, reason="needs Xvfb (Debian package xvfb) for PyBullet's window")
def test_the_human_mode_opens_pybullets_window_under_xvfb(tmp_path):
    root = Path(__file__).resolve().parents[1]
    run = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1024x768x24", sys.executable, str(root / "examples" / "gym_human.py")],
        capture_output=True,
        text=True,
        cwd=root,
        timeout=300,
        env={**os.environ, "PYTHONPATH": str(root)},
    )
    assert run.returncode == 0, run.stderr[-1500:]
    assert "stepped 14.8" in run.stdout or "stepped 14.9" in run.stdout, run.stdout[-500:]


# -- issue 18: the environment checks what it is given, frees its client, refuses to share it ------


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"E": 2}, "E must be a number in [0, 1] or None (the scenario's start state), got 2"),
        (
            {"E": "x"},
            "E: must be None (the scenario's), a number in [0, 1] or a (low, high) pair with 0 <= low <= high",
        ),
        ({"E": "01"}, "E: must be None (the scenario's), a number in [0, 1] or a (low, high) pair"),
        ({"Ep": (0.6, 0.2)}, "Ep: must be None (the scenario's), a number in [0, 1] or a (low, high) pair"),
        ({"Ep": (0.0, 1.5)}, "Ep: must be None (the scenario's), a number in [0, 1] or a (low, high) pair"),
        ({"E": (True, 0.5)}, "E: must be None (the scenario's), a number in [0, 1] or a (low, high) pair"),
        ({"flatten": "yes"}, "flatten: must be True or False"),
        ({"time_left": None}, "time_left: must be True or False"),
        ({"flatten": True, "camera_image": True}, "flatten: the flat observation holds no camera image"),
        ({"Ep": float("nan")}, "Ep must be a number in [0, 1] or None"),
        ({"E": True}, "E: must be None (the scenario's), a number in [0, 1] or a (low, high) pair"),
        ({"parameters": "bogus"}, "parameters 'bogus': neither a preset"),
        ({"parameters": 5}, "parameters: must be None, a preset name or a YAML file, got 5"),
        ({"adaptive": "no"}, "adaptive: must be True or False (True: model A, rho adapts; False: model NA), got 'no'"),
        ({"camera_image": 1}, "camera_image: must be True or False"),
        ({"selector": "nope"}, "unknown selector 'nope'; allowed: "),
        ({"duration_s": -1}, "duration_s must be a number in (0, "),
    ],
)
def test_bad_constructor_arguments_are_refused_naming_them(kwargs, message):
    with pytest.raises(ValueError) as err:
        SurvivalEnv(**kwargs)
    assert str(err.value).startswith(message) and "\n" not in str(err.value), str(err.value)


def _client_ids():
    """The id the next PyBullet client gets: it grows by one for every client ever leaked."""
    import pybullet as pb

    client = pb.connect(pb.DIRECT)
    pb.disconnect(physicsClientId=client)
    return client


def test_a_failed_reset_leaks_no_client_and_close_frees_the_one_it_holds(monkeypatch):
    from robot import body as body_module

    env = SurvivalEnv(duration_s=1.0)
    before = _client_ids()

    class Broken(body_module.Senses):
        def __init__(self, *args, **kwargs):
            raise RuntimeError("the camera broke")

    monkeypatch.setattr(body_module, "Senses", Broken)
    for _ in range(5):
        with pytest.raises(RuntimeError, match="the camera broke"):
            env.reset(seed=0)
    with pytest.raises(ValueError, match="options: E must be a number in"):
        env.reset(seed=0, options={"E": 2})
    assert _client_ids() == before + 1  # the environment's own, for every episode (before 0.5: 5 leaked)
    monkeypatch.undo()
    env.reset(seed=0)  # and the environment still works
    env.close()
    assert _client_ids() == before
    env.close()


def test_reset_options_set_the_start_state_of_that_episode_only():
    env = SurvivalEnv(duration_s=1.0, E=0.9)
    obs, info = env.reset(seed=0, options={"E": 0.1, "Ep": 0.7})
    assert (info["E"], info["Ep"]) == (0.1, 0.7) and obs["E"][0] == np.float32(0.1)
    assert env.reset(seed=0)[1]["E"] == 0.9  # the constructor's again
    for options, message in [
        ({"e": 0.1}, "options: unknown key 'e'; allowed: E, Ep"),
        ({"E": 1.5}, "options: E must be a number in [0, 1]"),
        ([("E", 0.1)], "options: must be None or a mapping with keys among E, Ep"),
    ]:
        with pytest.raises(ValueError) as err:
            env.reset(seed=0, options=options)
        assert str(err.value).startswith(message), str(err.value)
    env.close()


@pytest.mark.parametrize(
    "action",
    [np.zeros((2, 4)), np.full(8, -1.01), np.full(8, 1e6), np.zeros(9), np.array(["a"] * 8), [0.5] * 7, None, 3],
)
def test_a_saliences_action_outside_its_box_is_refused(action):
    env = SurvivalEnv(action_mode="saliences", duration_s=1.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action: saliences must be 8 finite numbers in \[-1, 1\]"):
        env.step(action)
    assert env.trial.cycle == 0  # nothing of the episode changed
    env.step(np.full(8, 0.5))
    env.close()


@pytest.mark.parametrize(
    "mode, action",
    [
        ("discrete", 8),
        ("discrete", -1),
        ("discrete", True),
        ("discrete", 1.0),
        ("discrete", "0"),
        ("agent", 1),
        ("agent", None),
    ],
)
def test_a_discrete_action_outside_its_space_is_refused(mode, action):
    env = SurvivalEnv(action_mode=mode, duration_s=1.0)
    env.reset(seed=0)
    with pytest.raises(ValueError, match=r"^action: .* is not allowed; allowed: "):
        env.step(action)
    assert env.trial.cycle == 0
    env.step(np.int64(0))
    env.close()


def test_an_env_mid_episode_refuses_to_be_copied_and_copies_outside_one():
    import copy
    import pickle

    env = SurvivalEnv(duration_s=2.0)
    env.reset(seed=3)
    for copier in (copy.copy, copy.deepcopy, pickle.dumps):
        with pytest.raises(TypeError, match="cannot be copied or pickled mid-episode: its world is a PyBullet client"):
            copier(env)
    env.step(0)  # the original is untouched
    env.close()
    twin = copy.deepcopy(env)
    clone = pickle.loads(pickle.dumps(env))
    a, b, c = (e.reset(seed=4)[0] for e in (env, twin, clone))
    assert _same(a, b) and _same(a, c)
    assert len({e.parts.body.world.client for e in (env, twin, clone)}) == 3  # a client each
    twin.close()
    env.step(0)  # closing the copy leaves the original working
    env.close()
    clone.close()


def test_human_mode_without_a_display_is_an_exception_not_the_end_of_the_interpreter():
    root = Path(__file__).resolve().parents[1]
    script = (
        "from scenarios.cycle.gym_env import SurvivalEnv\n"
        "print('modes', SurvivalEnv.metadata['render_modes'])\n"
        "try:\n"
        "    SurvivalEnv(render_mode='human', duration_s=1.0).reset(seed=0)\n"
        "except ValueError as err:\n"
        "    print('env:', err)\n"
        "from robot.scenario_files import load_scenario\n"
        "from robot.world import World\n"
        "from scenarios import LAYOUTS\n"
        "from scenarios.core.seeding import streams\n"
        "s = load_scenario(LAYOUTS / '1E1Ep.yaml')\n"
        "try:\n"
        "    World(s, s.layout(streams(0).layout), gui=True)\n"
        "except RuntimeError as err:\n"
        "    print('world:', err)\n"
    )
    for display in (None, ":87"):  # none set, and one that is not there
        env = {k: v for k, v in os.environ.items() if k != "DISPLAY"}
        if display is not None:
            env["DISPLAY"] = display
        run = subprocess.run(
            [sys.executable, "-c", script], capture_output=True, text=True, cwd=root, env=env, timeout=120
        )
        assert run.returncode == 0, run.stderr[-800:]
        lines = [line for line in run.stdout.splitlines() if not line.startswith("pybullet build")]
        assert lines[0] == "modes ['rgb_array']"
        assert lines[1].startswith(
            "env: render_mode: 'human' needs PyBullet's window, which cannot open here (no display: DISPLAY"
        ), lines
        assert lines[2].startswith("world: PyBullet's window cannot open: no display"), lines

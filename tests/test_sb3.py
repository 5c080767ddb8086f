"""Stable-Baselines3 on the survival environment (the ``.[rl]`` extra): its checker on made
environments in every mode, a few hundred steps of PPO with each observation (the Dict, the
camera through the shipped extractor, the flat one under VecNormalize), DQN, and the command
line's train and evaluate. Skipped without the extra, which the README's test install leaves
out (PyTorch); .ci/run installs it and runs this file."""

import json
import warnings

import gymnasium
import pytest

sb3 = pytest.importorskip("stable_baselines3", reason="needs the .[rl] extra: pip install -c constraints.txt '.[rl]'")

from stable_baselines3 import DQN, PPO  # noqa: E402
from stable_baselines3.common.env_checker import check_env  # noqa: E402
from stable_baselines3.common.env_util import make_vec_env  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv, VecNormalize  # noqa: E402

from scenarios import rl  # noqa: E402
from scenarios.cli import run  # noqa: E402
from scenarios.cycle import gym_env  # noqa: E402
from scenarios.cycle.gym_extractor import SurvivalExtractor  # noqa: E402
from scenarios.procedures.rl_episodes import EPISODES  # noqa: E402
from scenarios.store.result_files import read_log  # noqa: E402

SHORT = "AdaptiveMotivation/SurvivalShort-v0"
SMALL = {"n_steps": 64, "batch_size": 32, "n_epochs": 1, "device": "cpu", "seed": 0}


@pytest.mark.parametrize("observation", [{}, {"camera_image": True}, {"flatten": True, "time_left": True}])
@pytest.mark.parametrize("mode", ["discrete", "saliences", "agent"])
def test_sb3s_checker_passes_on_a_made_env(mode, observation):
    env = gymnasium.make(gym_env.ENV_ID, action_mode=mode, duration_s=2.0, **observation)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        check_env(env.unwrapped)
    # the one warning left: NatureCNN's 36 x 36 minimum, which SurvivalExtractor answers
    assert all("minimal resolution" in str(w.message) for w in caught), [str(w.message) for w in caught]
    env.close()


def test_ppo_learns_a_few_hundred_steps_with_each_observation():
    env = gymnasium.make(SHORT)
    PPO("MultiInputPolicy", env, **SMALL).learn(128)
    camera = gymnasium.make(SHORT, camera_image=True)
    model = PPO("MultiInputPolicy", camera, policy_kwargs={"features_extractor_class": SurvivalExtractor}, **SMALL)
    model.learn(128)
    assert model.policy.features_extractor.features_dim == 30 + 64
    flat = VecNormalize(make_vec_env(SHORT, n_envs=2, env_kwargs={"flatten": True}, vec_env_cls=DummyVecEnv))
    PPO("MlpPolicy", flat, **SMALL).learn(256)
    DQN("MlpPolicy", gymnasium.make(SHORT, flatten=True), learning_starts=10, buffer_size=1000, device="cpu").learn(100)


def test_train_then_evaluate_from_the_command_line(tmp_path, capsys):
    out = tmp_path / "ppo"
    argv = ["train", "--task", "SurvivalShort-v0", "--algorithm", "ppo", "--steps", "256", "--envs", "2"]
    with pytest.raises(SystemExit) as exc:
        run(rl.main, [*argv, "--vector", "dummy", "--out", str(out)])
    assert exc.value.code == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["steps"] == 256 and manifest["seed"] == 0 and manifest["env"]["flatten"] is True
    assert "torch" in manifest["environment"] and manifest["command"][:3] == ["python", "-m", "scenarios.rl"]
    assert sorted(p.name for p in (out / "monitor").iterdir()) == ["0.monitor.csv", "1.monitor.csv"]
    with pytest.raises(SystemExit) as exc:
        run(rl.main, ["evaluate", str(out), "--seeds", "0-1", "--workers", "1"])
    assert exc.value.code == 0
    records = read_log(out / EPISODES)
    assert [r["seed"] for r in records] == [0, 1] and records[0]["policy"] == "ppo (256 steps, seed 0)"
    assert "| SurvivalShort-v0 | ppo (256 steps, seed 0) | 2 (0-1) |" in capsys.readouterr().out

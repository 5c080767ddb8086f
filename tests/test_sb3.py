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
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecNormalize  # noqa: E402

from scenarios import rl  # noqa: E402
from scenarios.cli import run  # noqa: E402
from scenarios.cycle import gym_env  # noqa: E402
from scenarios.cycle.gym_extractor import SurvivalExtractor  # noqa: E402
from scenarios.procedures.rl_episodes import EPISODES  # noqa: E402
from scenarios.store.result_files import read_log  # noqa: E402
from tests.helpers import same_steps  # noqa: E402

SHORT = "AdaptiveMotivation/SurvivalShort-v0"
#: gymnasium's "module:id": a subprocess imports the module (which registers the id) first
IMPORTED = f"scenarios.cycle.gym_env:{SHORT}"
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


def test_a_resumed_training_logs_beside_its_earlier_episodes(tmp_path):
    """Resumed from a checkpoint, a training keeps the Monitor log of the steps before it (which
    Monitor would overwrite) and logs the rest in monitor/from-N; the learning curve joins them."""
    import shutil

    from scenarios.analysis.rl_report import learning_curve
    from scenarios.procedures.rl_learned import train

    out = tmp_path / "ppo"
    train(SHORT, "ppo", 2048, 0, 1, out, vector="dummy")  # one rollout of SB3's default 2048 steps
    before = (out / "monitor" / "0.monitor.csv").read_text()
    (out / "checkpoints").mkdir(exist_ok=True)
    shutil.copy(out / "model.zip", out / "checkpoints" / "model_2048_steps.zip")
    manifest = train(SHORT, "ppo", 4096, 0, 1, out, vector="dummy")
    assert manifest["resumed_from_step"] == 2048
    assert (out / "monitor" / "0.monitor.csv").read_text() == before
    assert (out / "monitor" / "from-2048" / "0.monitor.csv").is_file()
    steps, _ = learning_curve(out)
    assert (steps[1:] > steps[:-1]).all() and steps[0] <= 2048 < steps[-1] <= 4096


@pytest.mark.parametrize("transport", ["shared", "pipe"])
@pytest.mark.parametrize("observation", [{"flatten": True}, {}], ids=["flat", "dict"])
def test_local_first_gives_the_same_trajectories_as_a_dummy_vector(observation, transport):
    """Environment 0 in this process, 1 in a subprocess (through shared memory or a pipe): seeded,
    the same observations, rewards, dones and terminal observations as DummyVecEnv (and float32
    rewards as it has)."""
    import numpy as np

    from scenarios.cycle.gym_vector import LocalFirstVecEnv

    def roll(cls):
        kwargs = {"transport": transport} if cls is LocalFirstVecEnv else {}
        venv = make_vec_env(IMPORTED, n_envs=2, seed=3, env_kwargs=observation, vec_env_cls=cls, vec_env_kwargs=kwargs)
        rng = np.random.default_rng(0)
        out = [venv.reset()]
        for _ in range(1000):  # random channels: episodes end (E < 0.7: 100 s at most unreloaded) and auto-reset
            obs, rewards, dones, infos = venv.step(rng.integers(8, size=2))
            out.append((obs, rewards, dones, [i.get("terminal_observation") for i in infos]))
        names = venv.get_attr("channels")
        venv.close()
        return out, names

    (dummy, names), (local, names2) = roll(DummyVecEnv), roll(LocalFirstVecEnv)
    assert same_steps(dummy, local) and names == names2 and len(names) == 2
    assert any(d for _, _, dones, _ in dummy[1:] for d in dones)  # an episode did end


@pytest.mark.parametrize("transport", ["shared", "pipe"])
def test_local_first_reaches_each_environment_by_index(transport):
    from scenarios.cycle.gym_vector import LocalFirstVecEnv

    venv = LocalFirstVecEnv([lambda: gymnasium.make(IMPORTED, flatten=True)] * 3, transport=transport)
    assert venv.transport == transport
    venv.set_attr("marker", "x", indices=[0, 2])
    assert venv.get_attr("marker", indices=[0, 2]) == ["x", "x"]
    assert venv.env_method("get_wrapper_attr", "max_steps") == [3000, 3000, 3000]
    assert venv.env_is_wrapped(gymnasium.wrappers.TimeLimit) == [True, True, True]
    venv.close()


def test_the_transport_follows_the_cores_and_a_wrong_one_is_refused(monkeypatch):
    """Shared memory where every process has a core to spin on (the learner and the workers),
    pipes where they would take turns; a RenderCollector-sized message (an rgb_array frame)
    crosses the shared channel whole through its side pipe."""
    import numpy as np

    from scenarios.cycle import gym_vector

    make = [lambda: gymnasium.make(IMPORTED, flatten=True, render_mode="rgb_array")] * 2
    monkeypatch.setattr(gym_vector, "cores", lambda: 1)
    turns = gym_vector.LocalFirstVecEnv(make)
    assert turns.transport == "pipe" and isinstance(turns.remote, SubprocVecEnv)
    turns.close()
    monkeypatch.setattr(gym_vector, "cores", lambda: 2)
    venv = gym_vector.LocalFirstVecEnv(make)
    assert venv.transport == ("shared" if gym_vector.spin_safe() else "pipe")
    assert isinstance(venv.remote, gym_vector.SharedMemoryVecEnv) == gym_vector.spin_safe()
    venv.reset()
    local, remote = venv.env_method("render")
    assert remote.nbytes > 1 << 20  # more than the 1 MiB mailbox: it came through the side pipe
    assert remote.shape == local.shape and remote.dtype == local.dtype == np.uint8
    venv.close()
    with pytest.raises(ValueError, match="transport: 'udp' is not one of auto, shared, pipe"):
        gym_vector.LocalFirstVecEnv(make, transport="udp")


def test_the_command_lines_choices_are_the_learners():
    from scenarios.cycle.gym_vector import LocalFirstVecEnv
    from scenarios.procedures import rl_learned

    assert rl.MISSING is None and list(rl_learned.VECTOR_CLASSES) == list(rl.VECTORS)
    assert [rl_learned.algorithm_class(name).__name__ for name in rl.ALGORITHMS] == ["PPO", "DQN"]
    assert rl_learned.VECTOR_CLASSES["local-first"] is LocalFirstVecEnv

"""Learned policies on a benchmark task, with Stable-Baselines3 (the ``.[rl]`` extra, which importing
this module needs): `train` one
(PPO or DQN, fixed seeds, episode logs for the learning curve, checkpoints to resume from) and
`play_learned`, the episode player of a trained one (`scenarios.procedures.rl_episodes`).

What a learned baseline sees and does (`LEARNED_ENV`): the flat observation with the time left
(`scenarios.cycle.gym_spaces`, 32 floats in [-1, 1]) and one channel per step (``"discrete"``:
the same eight behaviours the basal ganglia choose among, through the same arbitration), so it
competes with the CBG robot on its own repertoire. Training episodes take the seeds a reset
draws (from 2**20 up, `scenarios.cycle.gym_arguments.DRAWN_SEEDS`) after the first, ``seed + i``
for environment i; evaluation uses held-out seeds.

Hyperparameters (`HYPERPARAMETERS`): Stable-Baselines3's defaults but the discount, 0.999 (a
horizon of about 1000 steps, 100 s, the time it takes to find a resource; the default 0.99 looks
10 s ahead). PyTorch runs on one thread per process.
"""

from __future__ import annotations

import json
import time
from functools import lru_cache, partial
from pathlib import Path

import gymnasium
import stable_baselines3
import torch
from stable_baselines3.common.callbacks import CheckpointCallback
from stable_baselines3.common.env_util import make_vec_env
from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv

from ..analysis.rl_report import monitor_folder
from ..core.portable import environment
from ..core.version import __version__
from ..cycle import gym_env  # noqa: F401 (registers the benchmark ids)
from ..cycle.gym_vector import LocalFirstVecEnv
from ..store.files import write_text
from .rl_choices import ALGORITHMS, HYPERPARAMETERS, LEARNED_ENV, VECTORS  # noqa: F401 (re-exported)
from .rl_episodes import Episode, play

VECTOR_CLASSES = dict(zip(VECTORS, (LocalFirstVecEnv, SubprocVecEnv, DummyVecEnv), strict=True))


def algorithm_class(name: str):
    """Stable-Baselines3's class of algorithm ``name`` (one of `ALGORITHMS`)."""
    return getattr(stable_baselines3, name.upper())


MODEL, MANIFEST, CHECKPOINTS = "model.zip", "manifest.json", "checkpoints"


def make_task(task: str, **kwargs) -> gymnasium.Env:
    """The benchmark ``task``'s environment (a top-level function: a worker process imports this
    module, which registers the ids, whatever its start method)."""
    return gymnasium.make(task, **kwargs)


def _latest_checkpoint(out: Path) -> tuple[Path, int] | None:
    found = []
    for path in (out / CHECKPOINTS).glob("model_*_steps.zip"):
        try:
            found.append((int(path.stem.split("_")[1]), path))
        except ValueError:
            continue
    return (max(found)[1], max(found)[0]) if found else None


def train(
    task: str, algorithm: str, steps: int, seed: int, n_envs: int, out: Path, vector: str = "local-first", command=()
) -> dict:
    """Train ``algorithm`` ("ppo" or "dqn") for ``steps`` environment steps on ``task`` with
    ``n_envs`` environments (``vector``: one of `VECTORS`), seeded by ``seed``; everything
    goes to ``out``: the model, its manifest, the episode logs (``monitor/``) and checkpoints
    every 50,000 steps, from the latest of which an interrupted training resumes. A resumed
    training logs its episodes beside the earlier ones, in ``monitor/from-N/`` (N the
    checkpoint's step; `scenarios.analysis.rl_report.monitor_folder`), since Monitor overwrites
    its files. Returns the manifest."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    torch.set_num_threads(1)
    cls = algorithm_class(algorithm)
    resumed = _latest_checkpoint(out)
    env = make_vec_env(
        partial(make_task, task),
        n_envs=n_envs,
        seed=seed,
        env_kwargs=dict(LEARNED_ENV),
        vec_env_cls=VECTOR_CLASSES[vector],
        monitor_dir=str(monitor_folder(out, 0 if resumed is None else resumed[1])),
    )
    started = time.perf_counter()
    try:
        if resumed is None:
            model = cls("MlpPolicy", env, seed=seed, device="cpu", verbose=0, **HYPERPARAMETERS[algorithm])
            done = 0
        else:
            model = cls.load(resumed[0], env=env, device="cpu")
            done = resumed[1]
        save_every = max(1, 50_000 // n_envs)
        checkpoints = CheckpointCallback(save_every, str(out / CHECKPOINTS), name_prefix="model")
        if steps > done:
            model.learn(steps - done, callback=checkpoints, reset_num_timesteps=resumed is None)
        model.save(out / MODEL)
    finally:
        env.close()
    manifest = {
        "command": list(command),
        "task": task,
        "algorithm": algorithm,
        "policy": "MlpPolicy",
        "hyperparameters": HYPERPARAMETERS[algorithm],
        "steps": steps,
        "seed": seed,
        "n_envs": n_envs,
        "vector": vector,
        "env": LEARNED_ENV,
        "resumed_from_step": None if resumed is None else resumed[1],
        "wall_s": time.perf_counter() - started,
        "version": __version__,
        "environment": {
            **environment(),
            "stable-baselines3": stable_baselines3.__version__,
            "torch": torch.__version__,
            "gymnasium": gymnasium.__version__,
        },
    }
    write_text(out / MANIFEST, json.dumps(manifest, indent=1, sort_keys=True) + "\n")
    return manifest


@lru_cache(maxsize=4)
def _model(path: str):
    torch.set_num_threads(1)
    manifest = json.loads((Path(path).parent / MANIFEST).read_text())
    return algorithm_class(manifest["algorithm"]).load(path, device="cpu")


def play_learned(episode: Episode) -> dict:
    """Play ``episode`` with the trained model ``episode.model`` (its greedy action at every step)."""
    model = _model(episode.model)

    def choose(env, obs, rng):
        action, _ = model.predict(obs, deterministic=True)
        return int(action)

    return play(episode, choose)

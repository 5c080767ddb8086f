"""The survival environment's Gymnasium ids, registered on import (``pip install ".[gym]"``):

    import gymnasium, scenarios.cycle.gym_env
    env = gymnasium.make("AdaptiveMotivation/Survival-v0", scenario="4E1Ep", action_mode="discrete")
    task = gymnasium.make("AdaptiveMotivation/SurvivalShort-v0", flatten=True)

- ``AdaptiveMotivation/Survival-v0`` (`ENV_ID`): `scenarios.cycle.gym_survival.SurvivalEnv`, any
  scenario and duration. Its spec has no ``max_episode_steps``: its length is the scenario's or
  ``duration_s`` (``env.unwrapped.max_steps``), and a registered limit would truncate a longer
  ``duration_s`` without a word (gymnasium's TimeLimit, which the environment cannot see).
- the benchmark tasks of `scenarios.cycle.gym_benchmarks`, whose scenario, duration and start
  state are fixed: their specs carry ``max_episode_steps``.
"""

from __future__ import annotations

import gymnasium

from .gym_benchmarks import BENCHMARKS
from .gym_survival import SurvivalEnv

__all__ = ["ENV_ID", "SurvivalEnv"]

#: The free-form id: keyword arguments are `SurvivalEnv`'s.
ENV_ID = "AdaptiveMotivation/Survival-v0"

if ENV_ID not in gymnasium.registry:
    gymnasium.register(id=ENV_ID, entry_point="scenarios.cycle.gym_survival:SurvivalEnv")
for _task in BENCHMARKS.values():
    if _task.id not in gymnasium.registry:
        gymnasium.register(
            id=_task.id,
            entry_point="scenarios.cycle.gym_benchmarks:make_benchmark",
            kwargs={"benchmark": _task.id},
            max_episode_steps=_task.max_episode_steps,
        )

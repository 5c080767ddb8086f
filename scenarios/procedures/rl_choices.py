"""What a learned baseline may be, as data that needs no Stable-Baselines3, so that
``python -m scenarios.rl`` offers the same choices with or without the ``.[rl]`` extra
(`scenarios.procedures.rl_learned` builds them).

- `ALGORITHMS`: Stable-Baselines3's PPO and DQN.
- `VECTORS`: the vector environments a training may step, by name: `scenarios.cycle.gym_vector`'s
  LocalFirstVecEnv, SB3's SubprocVecEnv and DummyVecEnv (`rl_learned.VECTOR_CLASSES`).
- `LEARNED_ENV`: what the learner sees and does (the flat observation with the time left, one
  channel per step); `HYPERPARAMETERS`: SB3's defaults but these (rl_learned's docstring says why).
"""

ALGORITHMS = ("ppo", "dqn")
VECTORS = ("local-first", "subproc", "dummy")
LEARNED_ENV = {"action_mode": "discrete", "flatten": True, "time_left": True}
HYPERPARAMETERS = {"ppo": {"gamma": 0.999}, "dqn": {"gamma": 0.999}}

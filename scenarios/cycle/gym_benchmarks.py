"""The registered benchmark tasks of the survival environment: fixed tasks, each a shipped layout,
a duration and a start state, so that a score means the same thing in every paper that quotes it.

    import gymnasium, scenarios.cycle.gym_env                  # registers these ids too
    env = gymnasium.make("AdaptiveMotivation/SurvivalShort-v0", flatten=True)

- ``AdaptiveMotivation/SurvivalPaper-v0``: the paper's minimal survival task, 30 min in its
  reference world (1 E, 1 Ep) from E = 1, Ep = 0 (Coninx et al. §2.2, Table 1's first row).
- ``AdaptiveMotivation/SurvivalShort-v0``: 5 min in the same world from a random start state
  (E in [0.3, 0.7], Ep in [0, 1], drawn from the episode's seed). Sleeping is no answer here: it
  halves E's fall, so always-Sleep lives E / 0.0035 s, 143 s of the 300 on average and at most
  200, where in 5-min episodes from E = 1 it lives 286 s and is nearly optimal (issue 22).
  The range was chosen on the exploration seeds 1000-1019, among [0.1, 0.5], [0.3, 0.7] and
  [0.5, 0.8], as the one where always-Sleep's mean score is at most half the duration and the
  CBG robot (NA) survives at least 3 episodes in 4: it survived 8, 16 and 18 of 20 (mean
  143, 261 and 279 s), always-Sleep 86, 143 and 186 s.

The score of an episode is its survival time in seconds: the sum of ``info["lived_s"]`` (the
default reward; a custom ``reward`` does not change the score). The task's keywords (scenario,
duration_s, E, Ep, parameters: the world, the episode and the robot) are fixed; any other of
`scenarios.cycle.gym_env.SurvivalEnv`'s (the action mode, the observation, rendering, the
selector of the "agent" and "saliences" modes) may be given. The reference scores of the
non-learned policies are made by ``python -m scenarios.rl reference`` (results/rl).
"""

from __future__ import annotations

from dataclasses import dataclass

from .gym_survival import SurvivalEnv

#: The keywords a benchmark fixes: its task and its robot.
FIXED = ("scenario", "duration_s", "E", "Ep", "parameters")


@dataclass(frozen=True)
class Benchmark:
    """One registered task: ``scenario`` (a shipped layout), ``duration_s``, the start state ``E``,
    ``Ep`` (a number, or a (low, high) range drawn per episode) and what it tests."""

    id: str
    scenario: str
    duration_s: float
    E: float | tuple[float, float]
    Ep: float | tuple[float, float]
    about: str

    @property
    def max_episode_steps(self) -> int:
        return int(round(self.duration_s / 0.1))  # decision_dt: 100 ms (SurvivalEnv checks it at reset)

    def task(self) -> dict:
        return {"scenario": self.scenario, "duration_s": self.duration_s, "E": self.E, "Ep": self.Ep}


BENCHMARKS = {
    b.id: b
    for b in (
        Benchmark(
            "AdaptiveMotivation/SurvivalPaper-v0",
            "1E1Ep",
            1800.0,
            1.0,
            0.0,
            "the paper's task: 30 min in the reference world (1 E, 1 Ep) from E = 1, Ep = 0",
        ),
        Benchmark(
            "AdaptiveMotivation/SurvivalShort-v0",
            "1E1Ep",
            300.0,
            (0.3, 0.7),
            (0.0, 1.0),
            "5 min in the reference world from E in [0.3, 0.7], Ep in [0, 1]: always-Sleep lives at most 200 s",
        ),
    )
}


def make_benchmark(benchmark: str, **kwargs):
    """The environment of the registered ``benchmark`` (the entry point of its id); ``kwargs``:
    any of `SurvivalEnv`'s but the task's (`FIXED`), which is a ValueError naming them."""
    b = BENCHMARKS[benchmark]
    fixed = [k for k in kwargs if k in FIXED]
    if fixed:
        raise ValueError(
            f"{fixed[0]}: fixed by the benchmark {b.id} ({b.about}); allowed: any other keyword of "
            "SurvivalEnv, or AdaptiveMotivation/Survival-v0 for another task"
        )
    return SurvivalEnv(**b.task(), **kwargs)

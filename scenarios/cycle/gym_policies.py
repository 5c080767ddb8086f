"""The non-learned policies a benchmark task's learned scores stand beside
(`scenarios.cycle.gym_benchmarks`): each the environment's keywords it runs under and the action it
takes at every step.

- ``random``: a channel drawn uniformly at every step (``"discrete"`` mode; the draws come from
  the episode's seed, so an episode is the same every time);
- ``always-sleep``: Sleep at every step (``"discrete"``): what PPO first learned on 5-min episodes
  from E = 1 (issue 22), which halves E's fall;
- ``cbg-na``, ``cbg-a``: the robot's own mind, the contracting basal ganglia with fixed or adapted
  rho (``"agent"`` mode, models NA and A of the paper);
- ``if-then-else``: the robot's own saliences and behaviours arbitrated by the rule of
  Girard et al. 2008 instead (``"agent"`` mode, selector ``ite``).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np


@dataclass(frozen=True)
class ReferencePolicy:
    """``env``: the environment's keywords; ``choose(env, rng) -> action`` at every step, of the
    unwrapped environment and a generator seeded by the episode's seed."""

    name: str
    about: str
    env: Mapping = field(default_factory=dict)
    choose: Callable = lambda env, rng: 0


def _random(env, rng: np.random.Generator) -> int:
    return int(rng.integers(len(env.channels)))


def _sleep(env, rng: np.random.Generator) -> int:
    return env.channels.index("Sleep")


REFERENCE_POLICIES = MappingProxyType(
    {
        p.name: p
        for p in (
            ReferencePolicy("random", "a channel drawn uniformly at every step", {"action_mode": "discrete"}, _random),
            ReferencePolicy("always-sleep", "Sleep at every step", {"action_mode": "discrete"}, _sleep),
            ReferencePolicy(
                "cbg-na", "the CBG robot, model NA (fixed rho)", {"action_mode": "agent", "adaptive": False}
            ),
            ReferencePolicy("cbg-a", "the CBG robot, model A (rho adapts)", {"action_mode": "agent", "adaptive": True}),
            ReferencePolicy(
                "if-then-else",
                "the robot's saliences arbitrated by the if-then-else rule of Girard et al. 2008",
                {"action_mode": "agent", "selector": "ite"},
            ),
        )
    }
)

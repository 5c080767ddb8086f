"""Episodes of a policy on a benchmark task (`scenarios.cycle.gym_benchmarks`), one record each,
kept in a resumable folder: ``OUT/episodes.jsonl``, one JSON object per line, written as each
episode ends, so an interrupted run loses no finished episode and a rerun plays only the rest.

A record: ``task``, ``policy``, ``seed`` (the environment seed: the layout, the behaviour noise
and a drawn start state), ``env`` (the environment's keywords), ``task_settings`` (what the task
fixes: scenario, duration, start state or its ranges), ``score_s`` (the survival time,
the sum of ``info["lived_s"]``), ``steps``, ``survived`` (not terminated), ``start`` (E and Ep
at the reset), ``sleep_share`` (the share of steps in which Sleep took effect), ``wall_s``,
``version`` and ``environment`` (the package's version and the numeric libraries'). Reference
policies (`scenarios.cycle.gym_policies`) need no learning library; a learned one brings its
own ``choose`` (`scenarios.procedures.rl_learned`).
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import gymnasium
import numpy as np

from ..core.portable import environment
from ..core.version import __version__
from ..cycle import gym_env  # noqa: F401 (registers the benchmark ids)
from ..cycle.gym_benchmarks import BENCHMARKS
from ..cycle.gym_policies import REFERENCE_POLICIES
from ..store.parallel import imap_unordered
from ..store.result_files import JsonlAppender, read_log

EPISODES = "episodes.jsonl"


@dataclass(frozen=True)
class Episode:
    """One episode to play: ``policy`` is a reference policy's name or a learned policy's label;
    ``env`` its environment keywords (a reference policy's own when empty); ``model``: a learned
    policy's saved model (its player loads it)."""

    task: str
    policy: str
    seed: int
    env: Mapping = field(default_factory=dict)
    model: str | None = None

    @property
    def key(self) -> tuple[str, str, int]:
        return self.task, self.policy, self.seed


def play(episode: Episode, choose: Callable | None = None) -> dict:
    """Play ``episode`` to its end and return its record (module docstring). ``choose(env, obs,
    rng) -> action``: the policy's; None for a reference policy (by its name)."""
    if episode.task not in BENCHMARKS:
        raise ValueError(f"task: {episode.task!r} is not a benchmark; allowed: {', '.join(BENCHMARKS)}")
    kwargs = dict(episode.env)
    if choose is None:
        reference = REFERENCE_POLICIES[episode.policy]
        kwargs = {**reference.env, **kwargs}
        choose = lambda env, obs, rng: reference.choose(env, rng)  # noqa: E731
    started = time.perf_counter()
    env = gymnasium.make(episode.task, **kwargs)
    try:
        obs, info = env.reset(seed=episode.seed)
        start = {"E": info["E"], "Ep": info["Ep"]}
        rng = np.random.default_rng([episode.seed, 0xA11CE])
        score, steps, sleeps, done, terminated = 0.0, 0, 0, False, False
        while not done:
            obs, _, terminated, truncated, info = env.step(choose(env.unwrapped, obs, rng))
            score += info["lived_s"]
            steps += 1
            sleeps += info["action"] == "Sleep"
            done = terminated or truncated
    finally:
        env.close()
    return {
        "task": episode.task,
        "policy": episode.policy,
        "seed": episode.seed,
        "env": kwargs,
        "task_settings": BENCHMARKS[episode.task].task(),
        "score_s": score,
        "steps": steps,
        "survived": not terminated,
        "start": start,
        "sleep_share": sleeps / steps,
        "wall_s": time.perf_counter() - started,
        "version": __version__,
        "environment": environment(),
    }


def done_keys(out: Path) -> set[tuple[str, str, int]]:
    """The (task, policy, seed) of every episode already recorded in ``out``."""
    return {(r["task"], r["policy"], r["seed"]) for r in read_log(Path(out) / EPISODES) if "score_s" in r}


def play_all(
    episodes: Sequence[Episode],
    out: Path,
    workers: int | None = None,
    player: Callable[[Episode], dict] = play,
    progress: Callable[[dict], None] | None = None,
) -> list[dict]:
    """Play the ``episodes`` not yet in ``out`` (``player``: `play`, or a learned policy's, a
    top-level function so that worker processes can take it), each record appended as it ends;
    returns the new records. The first episode that fails raises, after the others are kept."""
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    done = done_keys(out)
    todo = [e for e in episodes if e.key not in done]
    records, failure = [], None
    with JsonlAppender(out / EPISODES) as log:
        for _, record in imap_unordered(player, todo, workers):
            if isinstance(record, BaseException):
                failure = failure or record
                continue
            log.append(record)
            records.append(record)
            if progress is not None:
                progress(record)
    if failure is not None:
        raise failure
    return records

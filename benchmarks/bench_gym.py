"""What stepping the Gymnasium environment costs against a trial's decision cycle, and what a
vector of environments in subprocesses gains over one (``--vector``).

    python benchmarks/bench_gym.py [--seconds 60] [--repeat 3] [--scenario 4E1Ep] [--seed 0]
    python benchmarks/bench_gym.py --vector [--steps 1000] [--repeat 20]

``--vector`` (needs the ``.[rl]`` extra): steps per second, all environments together, of the
benchmark task SurvivalShort-v0 under a random channel per step (resets included, each episode
a new world), for Stable-Baselines3's ``DummyVecEnv`` of 1 and 2, its ``SubprocVecEnv`` of 2
(start method fork, and forkserver: SB3's default) and
`scenarios.cycle.gym_vector.LocalFirstVecEnv` of 2 (one in this process, one in a subprocess:
through a pipe, through shared memory with every step pickled, and through shared memory with
the steps' arrays and infos in shared slots, the default), with the Dict observation and the
flat one; the processes' start-up (imports, numba's cache) is timed apart. Each vector is made
alone, with a replay of its environments in this process (`Replay`: the same environments,
seeds and actions, stepped one after the other in a loop), and stepped in short blocks taken
in turn with the replay's; "1 env" is the replay's steps per second, the very steps the vector
takes, and ratios are taken within a pair of blocks (`vector_main`). Last, the lock-step
ceiling: what two environments stepped together could reach with free transport, since each
vector step waits for the slower of the two. Target (issue 22): two environments, stepped in
parallel on two cores, at least 1.5 x one. Each case's ratio is printed against one bare
environment ("x 1 env") and against what Stable-Baselines3 steps for a learner with one
environment, a ``DummyVecEnv`` of 1 made by ``make_vec_env`` (its Monitor and its copy of every
info included: "x Dummy x1"). Before each observation's cases and after the last, a line says how
evenly the two cores ran just then (`bench_cores.evenness`, both busy for 5 s): a vector in
lock-step waits for the slower core at every step, where one environment alone does not.

Trial: `scenarios.cycle.trial.build` then `Trial.run` (the loop of `run_trial`, CBG, model NA), its
loop timed alone (building the world is outside). Environment (`scenarios.cycle.gym_env.SurvivalEnv`,
same scenario, seed and duration): `reset` then `step` to the end, the steps timed alone, in each
action mode: "agent" (the robot's own mind: the same cycle plus the observation and the info),
"saliences" (the agent's saliences fed back as the action, through the CBG), "discrete"
(a fixed random sequence of channels; no selector). Cases are interleaved, ``--repeat`` times,
after one uncounted warm-up round,
and the median per cycle is printed with its ratio to the trial's (target: at most 1.2).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from bench_cores import evenness  # noqa: E402 (this folder's)

import scenarios.cycle.gym_env  # noqa: E402, F401 (registers the benchmark ids)
from scenarios.cycle.gym_arguments import resolve_scenario  # noqa: E402
from scenarios.cycle.gym_survival import SurvivalEnv  # noqa: E402
from scenarios.cycle.loop import Trial  # noqa: E402
from scenarios.cycle.trial import TrialConfig, build  # noqa: E402


def time_trial(scenario, seed: int, seconds: float) -> float:
    parts = build(TrialConfig(scenario, seed=seed, duration_s=seconds))
    with parts.body as body:
        trial = Trial(body, parts.agent, parts.recorder, parts.stops)
        start = time.perf_counter()
        trial.run()
        wall = time.perf_counter() - start
    return wall / trial.cycle


def time_env(scenario, seed: int, seconds: float, mode: str) -> float:
    env = SurvivalEnv(scenario, action_mode=mode, duration_s=seconds)
    env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    n, done = 0, False
    start = time.perf_counter()
    while not done:
        if mode == "saliences":
            s, _ = env.parts.agent.saliences(env._percept)  # what the robot's own Eq. 1 gives
            action = 2.0 * s - 1.0  # the action box is [-1, 1]
        elif mode == "discrete":
            action = int(rng.integers(env.action_space.n))
        else:
            action = 0
        _, _, terminated, truncated, _ = env.step(action)
        n, done = n + 1, terminated or truncated
    wall = time.perf_counter() - start
    env.close()
    return wall / n


SHORT = "AdaptiveMotivation/SurvivalShort-v0"


def cpu_ticks() -> tuple[int, int] | None:
    """(stolen, all) clock ticks of every CPU so far, from /proc/stat (Linux), else None: the
    time a virtual machine's host gave its CPUs to others ("steal")."""
    try:
        fields = [int(v) for v in Path("/proc/stat").read_text().split("\n", 1)[0].split()[1:]]
    except (OSError, ValueError):
        return None
    return (fields[7], sum(fields[:8])) if len(fields) >= 8 else None


def steal_percent(before, after) -> str:
    if before is None or after is None or after[1] == before[1]:
        return "-"
    return f"{100 * (after[0] - before[0]) / (after[1] - before[1]):.1f}"


class Replay:
    """The vector's environments made again in this process (``make_task`` in a ``Monitor``, as
    ``make_vec_env`` makes them, seeded alike), each stepped alone in a loop with the actions
    the vector gets: so the bare steps timed are the very steps the vector takes (the same
    layouts, the same renders, the same resets), and the ratio is free of which trajectory
    happened to be cheaper. Their step times are kept for the lock-step ceiling."""

    def __init__(self, kwargs: dict, n: int, seed: int = 0):
        from stable_baselines3.common.monitor import Monitor  # noqa: PLC0415

        from scenarios.procedures.rl_learned import make_task  # noqa: PLC0415

        self.envs = [Monitor(make_task(SHORT, **kwargs)) for _ in range(n)]
        for i, env in enumerate(self.envs):
            env.reset(seed=seed + i)
        self.times: list[np.ndarray] = []
        self.rewards: list[np.ndarray] = []

    def block(self, actions: np.ndarray) -> float:
        """Steps/s over ``actions`` (steps x n), environment after environment."""
        times, rewards = np.empty(actions.shape), np.empty(actions.shape)
        start = time.perf_counter()
        for i, env in enumerate(self.envs):
            for k, action in enumerate(actions[:, i]):
                began = time.perf_counter()
                _, rewards[k, i], terminated, truncated, _ = env.step(action)
                if terminated or truncated:
                    env.reset()
                times[k, i] = time.perf_counter() - began
        wall = time.perf_counter() - start
        self.times.append(times)
        self.rewards.append(rewards)
        return actions.size / wall

    def ceiling(self) -> float:
        """What these environments in lock-step could reach with free transport: their steps'
        total time over the total of each step's slowest."""
        times = np.concatenate(self.times)
        return times.sum() / times.max(axis=1).sum()

    def close(self) -> None:
        for env in self.envs:
            env.close()


class Vector:
    """A vector of ``n`` environments made as the learner makes it; its start-up is timed."""

    def __init__(self, kwargs: dict, n: int, kind: str, **extra):
        from functools import partial  # noqa: PLC0415

        from stable_baselines3.common.env_util import make_vec_env  # noqa: PLC0415

        from scenarios.procedures.rl_learned import VECTOR_CLASSES, make_task  # noqa: PLC0415

        started = time.perf_counter()
        self.venv = make_vec_env(
            partial(make_task, SHORT),
            n_envs=n,
            seed=0,
            env_kwargs=kwargs,
            vec_env_cls=VECTOR_CLASSES[kind],
            vec_env_kwargs=extra,
        )
        self.venv.reset()
        self.startup = time.perf_counter() - started
        self.rewards: list[np.ndarray] = []

    def block(self, actions: np.ndarray) -> float:
        """Steps/s over ``actions`` (vector steps x n)."""
        rewards = np.empty(actions.shape, np.float32)
        start = time.perf_counter()
        for k, action in enumerate(actions):
            _, rewards[k], _, _ = self.venv.step(action)
        wall = time.perf_counter() - start
        self.rewards.append(rewards)
        return actions.size / wall

    def close(self) -> None:
        self.venv.close()


def vector_main(steps: int, rounds: int) -> None:
    """One vector at a time, as a learner has it: made (its start-up timed) with its replay
    (`Replay`), a warm-up block, then ``rounds`` pairs of blocks of ``steps`` environment steps,
    the same random channels for the vector and its replay, in turn (which goes first
    alternates); a ratio is taken within a pair (the machine's speed drifts, here by 25 % within
    a minute), and the median over the pairs is printed with its interquartile range. "x Dummy
    x1" is that median over Dummy x1's. Each vector's rewards are checked against its replay's:
    the same steps, or the line says they were not. "steal %": the share of the CPUs' time the
    host gave to others while the case ran (a virtual machine's; two spinning processes need
    both cores, and a case with steal is slowed by it)."""
    vectors = {"Dummy x1": (1, "dummy", {}), "Dummy x2": (2, "dummy", {})}
    for method in ("fork", "forkserver"):
        vectors[f"Subproc x2 {method}"] = (2, "subproc", {"start_method": method})
    for label, extra in (
        ("pipe", {"transport": "pipe"}),
        ("shared pickled", {"transport": "shared", "slots": False}),
        ("shared slots", {"transport": "shared"}),
    ):
        vectors[f"LocalFirst x2 {label}"] = (2, "local-first", {"start_method": "forkserver", **extra})
    print(f"SurvivalShort-v0, random channels, {rounds} pairs of blocks of {steps} steps per vector")
    print(
        f"{'case':<36}{'steps/s':>9}{'1 env':>7}{'x 1 env':>9}{'quartiles':>13}{'x Dummy x1':>12}{'start-up (s)':>14}{'steal %':>8}"
    )
    for obs, kwargs in (("dict", {}), ("flat", {"flatten": True})):
        _print_evenness()
        medians, ceilings = {}, {}
        for name, (n, kind, extra) in vectors.items():
            vector, replay = Vector(kwargs, n, kind, **extra), Replay(kwargs, n)
            ticks = cpu_ticks()
            rng = np.random.default_rng(0)
            warm = rng.integers(8, size=(max(1, steps // (4 * n)), n))
            vector.block(warm), replay.block(warm)  # warm-up (numba's and the caches' first calls)
            replay.times.clear()
            rates, alone, ratios = [], [], []
            for r in range(rounds):
                actions = rng.integers(8, size=(steps // n, n))
                first, second = (vector, replay) if r % 2 else (replay, vector)
                one, two = first.block(actions), second.block(actions)
                rate, base = (one, two) if first is vector else (two, one)
                rates.append(rate)
                alone.append(base)
                ratios.append(rate / base)
            stolen = steal_percent(ticks, cpu_ticks())
            same = all(
                np.array_equal(a.astype(np.float32), b) for a, b in zip(replay.rewards, vector.rewards, strict=True)
            )
            vector.close()
            if n == 2:
                ceilings[name] = replay.ceiling()
            replay.close()
            medians[name] = statistics.median(ratios)
            q1, q3 = np.percentile(ratios, [25, 75])
            print(
                f"{name + ', ' + obs:<36}{statistics.median(rates):>9.0f}{statistics.median(alone):>7.0f}"
                f"{medians[name]:>9.2f}{q1:>7.2f}-{q3:.2f}{medians[name] / medians['Dummy x1']:>12.2f}"
                f"{vector.startup:>14.2f}{stolen:>8}" + ("" if same else "  (NOT the replay's steps)"),
                flush=True,
            )
        low, high = min(ceilings.values()), max(ceilings.values())
        print(
            f"lock-step ceiling of 2, {obs}: {low:.2f}-{high:.2f} x "
            "(the replays' steps: their total time over the total of each pair's slower; no transport)",
            flush=True,
        )
    _print_evenness()


def _print_evenness() -> None:
    """How evenly the two cores run just now (`bench_cores.evenness`): a vector in lock-step
    waits for the slower one at every step, one environment alone does not."""
    line = evenness()
    if line is not None:
        print(line, flush=True)


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vector", action="store_true", help="the vector-env benchmark instead (needs .[rl])")
    ap.add_argument("--steps", type=int, default=1000, help="steps per vector case and round (default 1000)")
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run (default 60)")
    ap.add_argument(
        "--repeat", type=int, default=None, help="rounds (default 3; --vector: pairs of blocks, default 20)"
    )
    ap.add_argument("--scenario", default="4E1Ep")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if args.vector:
        vector_main(args.steps, 20 if args.repeat is None else args.repeat)
        return
    repeat = 3 if args.repeat is None else args.repeat
    scenario = resolve_scenario(args.scenario)
    cases = {"trial": lambda: time_trial(scenario, args.seed, args.seconds)}
    for mode in ("agent", "saliences", "discrete"):
        cases[f"env {mode}"] = lambda mode=mode: time_env(scenario, args.seed, args.seconds, mode)
    for run in cases.values():  # a warm-up round, not counted (numba's and the caches' first calls)
        run()
    times = {name: [] for name in cases}
    for _ in range(repeat):
        for name, run in cases.items():
            times[name].append(run())
    base = statistics.median(times["trial"])
    print(f"{args.scenario}, seed {args.seed}, {args.seconds:g} s, median of {repeat}")
    print(f"{'case':<16}{'per cycle (ms)':>16}{'x trial':>10}")
    for name, t in times.items():
        m = statistics.median(t)
        print(f"{name:<16}{1000 * m:>16.3f}{m / base:>10.3f}")


if __name__ == "__main__":
    main()

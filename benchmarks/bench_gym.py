"""What stepping the Gymnasium environment costs against a trial's decision cycle, and what a
vector of environments in subprocesses gains over one (``--vector``).

    python benchmarks/bench_gym.py [--seconds 60] [--repeat 3] [--scenario 4E1Ep] [--seed 0]
    python benchmarks/bench_gym.py --vector [--steps 4000] [--repeat 3]

``--vector`` (needs the ``.[rl]`` extra): steps per second, all environments together, of the
benchmark task SurvivalShort-v0 under a random channel per step (resets included, each episode
a new world), for one environment stepped in this process, Stable-Baselines3's ``DummyVecEnv``
of 2, its ``SubprocVecEnv`` of 2 (start method fork, and forkserver: SB3's default) and
`scenarios.cycle.gym_vector.LocalFirstVecEnv` of 2 (one in this process, one in a subprocess,
through a pipe and through shared memory), with the Dict observation and the flat one; the
processes' start-up (imports, numba's cache) is timed apart. Ratios are taken within a round
(`vector_main`). Last, the lock-step ceiling: what two environments stepped together could reach
with free transport, since each vector step waits for the slower of the two. Target (issue 22):
two environments, stepped in parallel on two cores, at least 1.5 x one.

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


def single_rate(kwargs: dict, steps: int) -> tuple[float, float]:
    """(steps per second of one environment, random channels, resets included; the lock-step
    ceiling of two such environments, from the spread of this run's step times: the mean of
    two steps over the mean of the longer of two steps drawn at random from them)."""
    import gymnasium  # noqa: PLC0415 (the vector benchmark's own imports)

    env = gymnasium.make(SHORT, **kwargs)
    env.reset(seed=0)
    env.action_space.seed(0)
    times = np.empty(steps)
    start = time.perf_counter()
    for i in range(steps):
        began = time.perf_counter()
        _, _, terminated, truncated, _ = env.step(env.action_space.sample())
        if terminated or truncated:
            env.reset()
        times[i] = time.perf_counter() - began
    wall = time.perf_counter() - start
    env.close()
    pairs = np.random.default_rng(0).choice(times, (20000, 2))
    return steps / wall, 2 * times.mean() / pairs.max(axis=1).mean()


def vector_rate(kwargs: dict, steps: int, n: int, kind: str, **extra) -> tuple[float, float]:
    """(steps per second of all ``n`` environments together, start-up seconds) of a vector env."""
    from functools import partial  # noqa: PLC0415

    from stable_baselines3.common.env_util import make_vec_env  # noqa: PLC0415

    from scenarios.procedures.rl_learned import VECTOR_CLASSES, make_task  # noqa: PLC0415

    started = time.perf_counter()
    cls = VECTOR_CLASSES[kind]
    venv = make_vec_env(
        partial(make_task, SHORT), n_envs=n, seed=0, env_kwargs=kwargs, vec_env_cls=cls, vec_env_kwargs=extra
    )
    venv.reset()
    startup = time.perf_counter() - started
    rng = np.random.default_rng(0)
    start = time.perf_counter()
    for _ in range(steps // n):
        venv.step(rng.integers(8, size=n))
    wall = time.perf_counter() - start
    venv.close()
    return (steps // n) * n / wall, startup


def vector_main(steps: int, repeat: int) -> None:
    """Each round runs every case once, one environment first; a case's ratio is taken against
    the one environment of its own round (the machine's speed drifts between rounds), and the
    median over rounds is printed."""
    cases = {}
    for obs, kwargs in (("dict", {}), ("flat", {"flatten": True})):
        cases[f"1 env, {obs}"] = lambda kwargs=kwargs: single_rate(kwargs, steps)
        cases[f"Dummy x2, {obs}"] = lambda kwargs=kwargs: vector_rate(kwargs, steps, 2, "dummy")
        for method in ("fork", "forkserver"):
            cases[f"Subproc x2 {method}, {obs}"] = lambda kwargs=kwargs, m=method: vector_rate(
                kwargs, steps, 2, "subproc", start_method=m
            )
        for transport in ("pipe", "shared"):
            cases[f"LocalFirst x2 {transport}, {obs}"] = lambda kwargs=kwargs, t=transport: vector_rate(
                kwargs, steps, 2, "local-first", start_method="forkserver", transport=t
            )
    results = {name: [] for name in cases}
    for _ in range(repeat):
        for name, run in cases.items():
            results[name].append(run())
    print(f"SurvivalShort-v0, random channels, {steps} steps per case, median of {repeat} rounds")
    print(f"{'case':<32}{'steps/s':>10}{'x 1 env':>9}{'start-up (s)':>14}")
    for name, runs in results.items():
        base = results[f"1 env, {name.split(', ')[1]}"]
        rate = statistics.median(r[0] for r in runs)
        ratio = statistics.median(r[0] / b[0] for r, b in zip(runs, base))
        extra = "" if name.startswith("1 env") else f"{statistics.median(r[1] for r in runs):>14.2f}"
        print(f"{name:<32}{rate:>10.0f}{ratio:>9.2f}{extra}")
    for obs in ("dict", "flat"):
        ceiling = statistics.median(r[1] for r in results[f"1 env, {obs}"])
        print(f"lock-step ceiling of 2, {obs}: {ceiling:.2f} x (from the spread of one env's step times, no transport)")


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--vector", action="store_true", help="the vector-env benchmark instead (needs .[rl])")
    ap.add_argument("--steps", type=int, default=4000, help="steps per vector case (default 4000)")
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run (default 60)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenario", default="4E1Ep")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
    if args.vector:
        vector_main(args.steps, args.repeat)
        return
    scenario = resolve_scenario(args.scenario)
    cases = {"trial": lambda: time_trial(scenario, args.seed, args.seconds)}
    for mode in ("agent", "saliences", "discrete"):
        cases[f"env {mode}"] = lambda mode=mode: time_env(scenario, args.seed, args.seconds, mode)
    for run in cases.values():  # a warm-up round, not counted (numba's and the caches' first calls)
        run()
    times = {name: [] for name in cases}
    for _ in range(args.repeat):
        for name, run in cases.items():
            times[name].append(run())
    base = statistics.median(times["trial"])
    print(f"{args.scenario}, seed {args.seed}, {args.seconds:g} s, median of {args.repeat}")
    print(f"{'case':<16}{'per cycle (ms)':>16}{'x trial':>10}")
    for name, t in times.items():
        m = statistics.median(t)
        print(f"{name:<16}{1000 * m:>16.3f}{m / base:>10.3f}")


if __name__ == "__main__":
    main()

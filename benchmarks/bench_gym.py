"""What stepping the Gymnasium environment costs against a trial's decision cycle.

    python benchmarks/bench_gym.py [--seconds 60] [--repeat 3] [--scenario 4E1Ep] [--seed 0]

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

from scenarios.cycle.gym_arguments import resolve_scenario  # noqa: E402
from scenarios.cycle.gym_env import SurvivalEnv  # noqa: E402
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


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=60.0, help="simulated seconds per run (default 60)")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--scenario", default="4E1Ep")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args(argv)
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

"""What two lock-stepped environments on two cores can reach before any vector-environment
machinery: the bound for `scenarios.cycle.gym_vector.LocalFirstVecEnv` (issue 22, item 4).

    python benchmarks/bench_lockstep.py [--blocks 16] [--steps 500] [--glue none,worker,learner,both]

Two processes step one SurvivalShort-v0 environment each (random channels, Monitor-wrapped as
``make_vec_env`` wraps them), kept in lock-step by two shared counters only: the learner bumps
a bell and steps its own, the worker steps on the bell and bumps an answer, and the learner
waits for it. Nothing else moves unless ``--glue`` asks for the shared slots' own work
(`scenarios.cycle.shared_step`, `scenarios.cycle.info_codec`): "worker" adds the worker's (its
reward, done and observation written to its row, its info encoded and copied in), "learner" the
learner's (its row written; the other's info decoded, the batch, rewards and dones copied),
"both" both. Blocks of ``--steps`` lock-steps alternate with a replay of the same steps in
this process (each environment alone in a loop), and the median ratio (replay time over
lock-step time) is printed with its quartiles: what is lost to the lock-step and to two busy
cores ("none"), and to the slots' work. Fork start method (Linux).
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

import scenarios.cycle.gym_env  # noqa: E402, F401 (registers the benchmark ids)
from scenarios.cycle.info_codec import decode, encode  # noqa: E402
from scenarios.cycle.shared_step import INFO_CAPACITY, StepSlots  # noqa: E402

SHORT = "AdaptiveMotivation/SurvivalShort-v0"
GLUES = ("none", "worker", "learner", "both")


def _env():
    from stable_baselines3.common.monitor import Monitor  # noqa: PLC0415 (the .[rl] extra)

    from scenarios.procedures.rl_learned import make_task  # noqa: PLC0415

    return Monitor(make_task(SHORT))


def _counter(raw) -> memoryview:
    return memoryview(raw).cast("B").cast("q")


def _worker(bell, answer, slots: StepSlots, actions: np.ndarray, glue: str) -> None:
    env = _env()
    env.reset(seed=1)
    bell, answer, k = _counter(bell), _counter(answer), 0
    slots._ready()
    for action in actions.reshape(-1, 2)[:, 1]:
        while bell[0] == k:
            pass
        k += 1
        obs, reward, terminated, truncated, info = env.step(action)
        if terminated or truncated:
            obs, _ = env.reset()
        if glue in ("worker", "both"):
            slots.rewards[1], slots.dones[1] = reward, terminated or truncated
            slots.write(1, obs)
            data = encode(info, None)  # None where Monitor's episode record (a dict) is in it
            if data is not None:
                slots._info_bytes[INFO_CAPACITY : INFO_CAPACITY + len(data)] = data
                slots._counters[2][1] = len(data)
        answer[0] = k


def run(glue: str, blocks: int, steps: int) -> list[float]:
    """Replay time over lock-step time, one ratio per block."""
    ctx = mp.get_context("fork")
    probe = _env()
    slots = StepSlots.of(ctx, probe.observation_space, probe.action_space, 2)
    probe.close()
    actions = np.random.default_rng(0).integers(8, size=(blocks, steps, 2))
    bell_raw, answer_raw = ctx.RawArray("q", 1), ctx.RawArray("q", 1)
    worker = ctx.Process(target=_worker, args=(bell_raw, answer_raw, slots, actions, glue), daemon=True)
    worker.start()
    env, replays = _env(), [_env(), _env()]
    env.reset(seed=0)
    for i, replay in enumerate(replays):
        replay.reset(seed=i)
    bell, answer, k, ratios = _counter(bell_raw), _counter(answer_raw), 0, []
    slots._ready()
    for block in actions:
        start = time.perf_counter()
        for action in block[:, 0]:
            k += 1
            bell[0] = k
            obs, reward, terminated, truncated, _ = env.step(action)
            if terminated or truncated:
                obs, _ = env.reset()
            if glue in ("learner", "both"):
                slots.rewards[0], slots.dones[0] = reward, terminated or truncated
                slots.write(0, obs)
            while answer[0] != k:
                pass
            if glue in ("learner", "both"):
                length = slots._counters[2][1]
                if length > 0:
                    decode(bytes(slots._info_bytes[INFO_CAPACITY : INFO_CAPACITY + length]))
                slots.batch(0), slots.rewards.astype(np.float32), slots.dones.copy()
        locked = time.perf_counter() - start
        start = time.perf_counter()
        for i, replay in enumerate(replays):
            for action in block[:, i]:
                _, _, terminated, truncated, _ = replay.step(action)
                if terminated or truncated:
                    replay.reset()
        ratios.append((time.perf_counter() - start) / locked)
    worker.join()
    for e in (env, *replays):
        e.close()
    return ratios


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--blocks", type=int, default=16)
    ap.add_argument("--steps", type=int, default=500, help="lock-steps per block (default 500)")
    ap.add_argument("--glue", default=",".join(GLUES), help=f"comma-separated, of {', '.join(GLUES)}")
    args = ap.parse_args(argv)
    glues = args.glue.split(",")
    for glue in glues:
        if glue not in GLUES:
            ap.error(f"--glue: {glue!r} is not one of {', '.join(GLUES)}")
    print(f"SurvivalShort-v0, two environments in lock-step, {args.blocks} blocks of {args.steps} steps")
    print(f"{'glue':<10}{'x the same steps alone':>24}{'quartiles':>13}")
    for glue in glues:
        ratios = run(glue, args.blocks, args.steps)
        q1, q3 = np.percentile(ratios, [25, 75])
        print(f"{glue:<10}{np.median(ratios):>24.2f}{q1:>7.2f}-{q3:.2f}", flush=True)


if __name__ == "__main__":
    main()

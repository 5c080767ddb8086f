"""What two lock-stepped environments on two cores can reach before any vector-environment
machinery: the bound for `scenarios.cycle.gym_vector.LocalFirstVecEnv` (issue 22, item 4).

    python benchmarks/bench_lockstep.py [--blocks 16] [--steps 500] [--glue free,none,worker,learner,both]

Two processes step one SurvivalShort-v0 environment each (random channels, Monitor-wrapped as
``make_vec_env`` wraps them), kept in lock-step by the shared slots' bell and answer only
(`scenarios.cycle.shared_step.StepSlots`: the learner rings, steps its own and waits; the worker
steps on the bell and answers). Nothing else moves unless ``--glue`` asks for the slots' other
work (`scenarios.cycle.info_codec`): "worker" adds the worker's (its reward, done and
observation written to its row, its info encoded into the slots), "learner" the learner's (its
row written; the other's info decoded, the batch, rewards and dones copied), "both" both;
"free" has no lock-step at all (one bell per block: each process steps its block's steps on
its own, and the block ends when both have): what two busy cores give this machine's steps.
Blocks of ``--steps`` lock-steps alternate with a replay of the same steps in this process
(`bench_gym.Replay`: each environment alone in a loop), and the median ratio (replay time over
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
from bench_gym import SHORT, Replay  # noqa: E402 (this folder's: the same replay)

import scenarios.cycle.gym_env  # noqa: E402, F401 (registers the benchmark ids)
from scenarios.cycle.info_codec import decode, encode  # noqa: E402
from scenarios.cycle.shared_step import StepSlots  # noqa: E402

GLUES = ("free", "none", "worker", "learner", "both")


def _env():
    from stable_baselines3.common.monitor import Monitor  # noqa: PLC0415 (the .[rl] extra)

    from scenarios.procedures.rl_learned import make_task  # noqa: PLC0415

    return Monitor(make_task(SHORT))


def _step(env, action):
    """One step, the episode's end reset as a vector resets it: (obs, reward, done, info)."""
    obs, reward, terminated, truncated, info = env.step(action)
    done = terminated or truncated
    if done:
        obs, _ = env.reset()
    return obs, reward, done, info


def _worker(slots: StepSlots, actions: np.ndarray, glue: str) -> None:
    env = _env()
    env.reset(seed=1)
    slots._ready()  # `rang` reads the counters' views (shared_step._StepServer does the same)
    answered = 0
    if glue == "free":  # a bell per block, none per step
        for block in actions[..., 1]:
            while not slots.rang(1, answered):
                pass
            for action in block:
                _step(env, action)
            answered = slots.answer(1, None)
        return
    for action in actions[..., 1].ravel():
        while not slots.rang(1, answered):
            pass
        obs, reward, done, info = _step(env, action)
        data = None
        if glue in ("worker", "both"):
            slots.rewards[1], slots.dones[1] = reward, done
            slots.write(1, obs)
            data = encode(info, None)  # None where Monitor's episode record (a dict) is in it
            data = data if slots.fits(data) else None
        answered = slots.answer(1, data)


def _free_block(env, slots: StepSlots, actions: np.ndarray, alive) -> None:
    """The learner's steps of a "free" block: one bell, its own steps, the worker's answer."""
    slots.ring(1)
    for action in actions:
        _step(env, action)
    slots.wait(1, alive)


def _lockstep_block(env, slots: StepSlots, actions: np.ndarray, alive, glue: str) -> None:
    """The learner's steps of a lock-stepped block: a bell and an answer per step."""
    for action in actions:
        slots.ring(1)
        obs, reward, done, _ = _step(env, action)
        if glue in ("learner", "both"):
            slots.rewards[0], slots.dones[0] = reward, done
            slots.write(0, obs)
        data = slots.wait(1, alive)
        if glue in ("learner", "both"):
            if data is not None:
                decode(data)
            slots.batch(0), slots.rewards.astype(np.float32), slots.dones.copy()


def run(glue: str, blocks: int, steps: int) -> list[float]:
    """Replay time over lock-step time, one ratio per block."""
    ctx = mp.get_context("fork")
    probe = _env()
    slots = StepSlots.of(ctx, probe.observation_space, probe.action_space, 2)
    probe.close()
    actions = np.random.default_rng(0).integers(8, size=(blocks, steps, 2))
    worker = ctx.Process(target=_worker, args=(slots, actions, glue), daemon=True)
    worker.start()
    env, replay, ratios = _env(), Replay({}, 2), []
    env.reset(seed=0)
    for block in actions:
        start = time.perf_counter()
        if glue == "free":
            _free_block(env, slots, block[:, 0], worker.is_alive)
        else:
            _lockstep_block(env, slots, block[:, 0], worker.is_alive, glue)
        locked = time.perf_counter() - start
        ratios.append(block.size / replay.block(block) / locked)
    worker.join()
    env.close()
    replay.close()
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

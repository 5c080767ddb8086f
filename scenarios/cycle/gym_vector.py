"""A vector of environments for Stable-Baselines3 (the ``.[rl]`` extra) that steps the first one
in the learner's own process while the others step in subprocesses: `LocalFirstVecEnv`.

Why: SB3's ``SubprocVecEnv`` sends every step to a subprocess and waits for the answer. On this
2-core machine (a nested virtual machine) a message there and back through a pipe costs about
0.09 ms, but a lock-step of two subprocesses adds 0.3-0.4 ms to a step of about 0.6 ms, so two
subprocess environments ran at 0.75-0.9 x one environment's steps per second (``python
benchmarks/bench_gym.py --vector``): the learner's process sleeps while they work, and waking a
sleeping process costs more than the step's transport. Here the learner sends the others their
actions, steps its own environment meanwhile, and then collects answers that are usually
waiting: one process fewer to wake per step, and the learner's core is not idle.

    from scenarios.cycle.gym_vector import LocalFirstVecEnv
    venv = LocalFirstVecEnv([lambda: gymnasium.make("AdaptiveMotivation/SurvivalShort-v0")] * 2)

It is a ``VecEnv`` like the others (`make_vec_env(..., vec_env_cls=LocalFirstVecEnv)` works):
environments 1.. are a ``SubprocVecEnv`` (``start_method`` as its own), environment 0 is stepped
as ``DummyVecEnv`` steps one (auto-reset, ``terminal_observation``, ``TimeLimit.truncated``,
seeds and options used once), without its deep copy of every step's info (0.13 ms of the
learner's time per step here), so a seeded vector gives the same trajectories as a
``DummyVecEnv`` of the same environments (tests/test_sb3.py).

``transport``: how the subprocesses are reached.

- ``"shared"``: `SharedMemoryVecEnv`, SB3's workers over `scenarios.cycle.spin_channel`
  (shared memory, read by spinning: no system call and no sleeping process per step). It wants a
  core for every process that waits (the learner and each worker) and x86-64's store order.
  Its steps go through shared arrays (`scenarios.cycle.shared_step`), not pickled, where the
  spaces are Boxes or a Dict of them (``slots=False``: pickled, for comparison).
- ``"pipe"``: SB3's ``SubprocVecEnv`` as it is.
- ``"auto"`` (the default): shared where the machine is x86-64 and the environments are no more
  than the cores this process may use (`cores`), pipes elsewhere (more environments than cores:
  spinning processes would take turns on a core, 0.2 x measured). A container's CPU quota is not
  an affinity and is not seen: give ``transport="pipe"`` where the quota is below the cores.

Measured by the benchmark (eleven runs, `results/rl/vector-speed.md`), two environments against
their own steps stepped one at a time: LocalFirst through the shared slots 1.28-1.48 x (Dict
observation) and 1.00-1.54 x (flat; medians 1.40 and 1.30), with every step pickled over shared
memory 1.08-1.21 x and 0.97-1.36 x, through pipes 0.39-1.11 x, SB3's SubprocVecEnv 0.32-0.84 x;
against SB3's DummyVecEnv of one environment (what a learner with one environment steps), the
slots give 1.49-1.72 x and 1.07-1.74 x. What stops short of 1.5 x one environment is the
lock-step itself: each vector step waits for the slower of two steps whose times spread from
0.2 to 0.8 ms (the camera is rendered only when a resource may be in view), which caps two
lock-stepped environments at 1.63-1.71 x before any transport (the benchmark's last lines);
on this virtual machine each step also waits for the slower of two cores whose speeds differ
from moment to moment (``benchmarks/bench_cores.py``: a lock-step of two equal halves keeps
0.81-0.97 of both cores' speed); and the work SB3's interface asks of every step (the batch,
the infos) brings two environments with no vector class at all to 1.39-1.58 x
(``benchmarks/bench_lockstep.py``; docs/guides/gym.md).
"""

from __future__ import annotations

import multiprocessing as mp
import os
from collections.abc import Callable, Sequence
from typing import Any

import gymnasium
import numpy as np
from stable_baselines3.common.env_util import is_wrapped
from stable_baselines3.common.vec_env import SubprocVecEnv
from stable_baselines3.common.vec_env.base_vec_env import CloudpickleWrapper, VecEnv, VecEnvIndices
from stable_baselines3.common.vec_env.subproc_vec_env import _worker

from .info_codec import decode
from .shared_step import StepSlots, serve
from .spin_channel import channel_pair, spin_safe

TRANSPORTS = ("auto", "shared", "pipe")


def cores() -> int:
    """The cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _start_method(start_method: str | None) -> str:
    """SubprocVecEnv's default where none is given."""
    if start_method is not None:
        return start_method
    return "forkserver" if "forkserver" in mp.get_all_start_methods() else "spawn"


class SharedMemoryVecEnv(SubprocVecEnv):
    """SB3's ``SubprocVecEnv``, its workers and every method as they are, with the pipes replaced
    by `scenarios.cycle.spin_channel` channels: no system call per step, and the learner spins
    instead of sleeping while it waits. Meant for fewer environments than cores, on x86-64
    (`spin_safe`): the learner and every worker hold a core while they wait (alone, two of them
    on this 2-core machine ran at 0.18 x one environment). ``LocalFirstVecEnv`` uses it for its
    environments 1.., whose learner steps environment 0 instead of waiting."""

    def __init__(
        self,
        env_fns: list[Callable[[], gymnasium.Env]],
        start_method: str | None = None,
        slots: StepSlots | None = None,
    ):
        if not spin_safe():
            raise ValueError("SharedMemoryVecEnv needs an x86-64 machine; use SubprocVecEnv here")
        self.waiting = False
        self.closed = False
        ctx = mp.get_context(_start_method(start_method))
        # shared arrays for the steps (scenarios.cycle.shared_step), made from the environments'
        # spaces before they are: these environments take their last rows (the caller, the first)
        self.slots, self.first = slots, (slots.n - len(env_fns) if slots is not None else 0)
        self.remotes, self.work_remotes = zip(*[channel_pair(ctx) for _ in env_fns], strict=True)
        self.processes = []
        for i, (work_remote, remote, env_fn) in enumerate(zip(self.work_remotes, self.remotes, env_fns, strict=True)):
            made = CloudpickleWrapper(env_fn)
            target, args = (
                (_worker, (work_remote, remote, made))
                if self.slots is None
                else (serve, (work_remote, remote, made, self.slots, self.first + i))
            )
            process = ctx.Process(target=target, args=args, daemon=True)
            process.start()
            remote.peer = process
            self.processes.append(process)
        self.remotes[0].send(("get_spaces", None))
        observation_space, action_space = self.remotes[0].recv()
        VecEnv.__init__(self, len(env_fns), observation_space, action_space)
        self._fast = False

    def step_async(self, actions: np.ndarray) -> None:
        slots, first = self.slots, self.first
        self._fast = slots is not None and slots.takes_rows(actions, first)
        if not self._fast:
            return super().step_async(actions)
        slots.actions[first:] = actions
        slots.ring(first)
        self.waiting = True

    def collect(self) -> tuple[list, list]:
        """A fast step's infos, and the observations that did not fit their slots (None for
        those that did); the rewards, the dones and the other observations are in the slots."""
        answers = []
        for i, (remote, process) in enumerate(zip(self.remotes, self.processes, strict=True)):
            data = self.slots.wait(self.first + i, process.is_alive)
            answers.append(remote.recv() if data is None else (*decode(data), None))
        self.waiting = False
        infos, resets, unslotted = zip(*answers, strict=True)
        self.reset_infos = [old if new is None else new for old, new in zip(self.reset_infos, resets, strict=True)]
        return list(infos), list(unslotted)

    def step_wait(self):
        if not self._fast:
            return super().step_wait()
        infos, unslotted = self.collect()
        slots, first = self.slots, self.first
        obs = slots.gather(unslotted, self.observation_space, first)
        return obs, slots.rewards[first:].copy(), slots.dones[first:].copy(), tuple(infos)

    def close(self) -> None:
        if self.waiting and self._fast:  # SB3's close would wait on the channels for the answers
            self.collect()
        super().close()


def _stack(local, remote, space: gymnasium.Space):
    """The local observation (one) before the remote ones (stacked), as one batch."""
    if isinstance(space, gymnasium.spaces.Dict):
        return {
            k: np.concatenate([np.asarray(local[k])[None], remote[k]])
            if remote is not None
            else np.asarray(local[k])[None]
            for k in space.spaces
        }
    one = np.asarray(local)[None]
    return one if remote is None else np.concatenate([one, remote])


class LocalFirstVecEnv(VecEnv):
    """Environment 0 in this process, the rest in subprocesses (module docstring)."""

    def __init__(
        self,
        env_fns: Sequence[Callable[[], gymnasium.Env]],
        start_method: str | None = None,
        transport: str = "auto",
        slots: bool = True,
    ):
        if transport not in TRANSPORTS:
            raise ValueError(f"transport: {transport!r} is not one of {', '.join(TRANSPORTS)}")
        if transport == "auto":
            transport = "shared" if spin_safe() and len(env_fns) <= cores() else "pipe"
        self.transport = transport
        self.env = env_fns[0]()
        rest, self.slots = list(env_fns[1:]), None
        if not rest:
            self.remote = None
        elif transport == "shared":  # the others' spaces are environment 0's, known before they are made
            start_method = _start_method(start_method)
            spaces = (self.env.observation_space, self.env.action_space)
            self.slots = StepSlots.of(mp.get_context(start_method), *spaces, len(env_fns)) if slots else None
            self.remote = SharedMemoryVecEnv(rest, start_method, self.slots)
        else:
            self.remote = SubprocVecEnv(rest, start_method)
        super().__init__(len(env_fns), self.env.observation_space, self.env.action_space)
        self._action = None

    def reset(self):
        if self.remote is not None:
            self.remote._seeds, self.remote._options = self._seeds[1:], self._options[1:]
            remote = self.remote.reset()
        options = {"options": self._options[0]} if self._options[0] else {}
        obs, info = self.env.reset(seed=self._seeds[0], **options)
        self.reset_infos = [info, *(self.remote.reset_infos if self.remote is not None else ())]
        self._reset_seeds()
        self._reset_options()
        return _stack(obs, remote if self.remote is not None else None, self.observation_space)

    def step_async(self, actions: np.ndarray) -> None:
        if self.remote is not None:
            self.remote.step_async(actions[1:])  # the others start at once ...
        self._action = actions[0]

    def step_wait(self):
        obs, reward, terminated, truncated, info = self.env.step(self._action)  # ... while this one steps here
        done = terminated or truncated
        info["TimeLimit.truncated"] = truncated and not terminated
        local_reset = self.reset_infos[0] if self.reset_infos else {}
        if done:
            info["terminal_observation"] = obs
            obs, local_reset = self.env.reset()
        if self.remote is None:
            self.reset_infos = [local_reset]
            return _stack(obs, None, self.observation_space), np.array([reward], np.float32), np.array([done]), [info]
        if self.slots is not None and self.remote._fast:
            return self._slotted(obs, reward, done, info, local_reset)
        r_obs, r_rews, r_dones, r_infos = self.remote.step_wait()
        self.reset_infos = [local_reset, *self.remote.reset_infos]
        rewards = np.concatenate([np.array([reward], np.float32), r_rews]).astype(np.float32)  # DummyVecEnv's
        return _stack(obs, r_obs, self.observation_space), rewards, np.concatenate([[done], r_dones]), [info, *r_infos]

    def _slotted(self, obs, reward, done: bool, info: dict, local_reset: dict):
        """A step through the slots: environment 0's answer in their row 0 (written while the
        others may still be stepping), the others' in theirs, and the batch one copy of them
        (scenarios.cycle.shared_step)."""
        slots = self.slots
        slots.rewards[0], slots.dones[0] = reward, done
        local = None if slots.write(0, obs) else obs
        r_infos, unslotted = self.remote.collect()
        self.reset_infos = [local_reset, *self.remote.reset_infos]
        batch = slots.gather([local, *unslotted], self.observation_space)
        return batch, slots.rewards.astype(np.float32), slots.dones.copy(), [info, *r_infos]

    def close(self) -> None:
        self.env.close()
        if self.remote is not None:
            self.remote.close()

    def _split(self, indices: VecEnvIndices) -> tuple[bool, list[int]]:
        chosen = self._get_indices(indices)
        return 0 in chosen, [i - 1 for i in chosen if i > 0]

    def get_attr(self, attr_name: str, indices: VecEnvIndices = None) -> list[Any]:
        local, remote = self._split(indices)
        out = [self.env.get_wrapper_attr(attr_name)] if local else []
        return out + (self.remote.get_attr(attr_name, remote) if remote else [])

    def set_attr(self, attr_name: str, value: Any, indices: VecEnvIndices = None) -> None:
        local, remote = self._split(indices)
        if local:
            setattr(self.env, attr_name, value)
        if remote:
            self.remote.set_attr(attr_name, value, remote)

    def env_method(self, method_name: str, *method_args, indices: VecEnvIndices = None, **method_kwargs) -> list[Any]:
        local, remote = self._split(indices)
        out = [self.env.get_wrapper_attr(method_name)(*method_args, **method_kwargs)] if local else []
        if remote:
            out += self.remote.env_method(method_name, *method_args, indices=remote, **method_kwargs)
        return out

    def env_is_wrapped(self, wrapper_class, indices: VecEnvIndices = None) -> list[bool]:
        local, remote = self._split(indices)
        out = [is_wrapped(self.env, wrapper_class)] if local else []
        return out + (self.remote.env_is_wrapped(wrapper_class, remote) if remote else [])

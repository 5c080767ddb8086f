"""A vector environment's step without pickling: `StepSlots`, shared arrays that hold every
subprocess environment's action, observation, reward, done and encoded info, with a bell and an
answer counter per environment, and `serve`, the worker that steps through them
(`scenarios.cycle.gym_vector.SharedMemoryVecEnv` starts one per environment).

Why: through SB3's ``SubprocVecEnv`` a step's action and its answer (the observation, the reward,
the done and the info) are pickled, sent and unpickled every step. With the Dict observation of
`scenarios.cycle.gym_spaces` (ten small arrays) that cost about 70 us of pickling (41 us to
write the answer, 27 us to read it) and 110 us of the learner's time in all per step, beside a
step of 0.35-0.6 ms here; stacking the answers into a batch took 25 us more. Even the channel's
own message (`scenarios.cycle.spin_channel`), pickling only the info, cost 25-30 us to write
and 13-16 us to read, run cold between two environment steps. Through the slots the learner
writes the actions into one array and rings each worker's bell (a counter); the worker, which
watches its bell beside its channel, reads its action, steps, writes its observation, reward
and done into its row and its info (and the last reset's, when new) as a few bytes
(`scenarios.cycle.info_codec`), and answers (another counter), on which the learner spins.
Nothing goes through the channel but what the codec cannot keep exactly (the step that ends
an episode: its info holds the terminal observation), which is pickled there as before.

Exactness: a step through the slots gives what the pickled step gives, the same values and
dtypes. The actions go through them only when the batch has the action space's dtype and shape
(else that step is pickled); a row is written only when the observation has the space's dtype
and shape (else it comes pickled in the message, and the batch is stacked as SB3 stacks it); an
info goes as bytes only when the codec keeps every value's type and bits.

Every other command (reset, render, get_attr, env_method, close...) is SB3's own worker's
(``stable_baselines3.common.vec_env.subproc_vec_env._worker``): `serve` hands it a channel that
answers the fast steps itself and passes every other message on.
"""

from __future__ import annotations

import ctypes
from collections.abc import Callable
from typing import Any

import gymnasium
import numpy as np
from stable_baselines3.common.vec_env.subproc_vec_env import _stack_obs, _worker

from .info_codec import encode
from .spin_channel import spin_until

COUNTERS = ("bells", "answers", "info_lengths")
INFO_CAPACITY = 1 << 14  # bytes of each row's encoded info; a longer one goes through the channel


def _shared(ctx, shape: tuple[int, ...], dtype) -> tuple[Any, tuple, np.dtype]:
    dtype = np.dtype(dtype)
    return ctx.RawArray(ctypes.c_ubyte, max(1, int(np.prod(shape)) * dtype.itemsize)), shape, dtype


class StepSlots:
    """Shared arrays for ``n`` environments: ``actions`` (n, *action shape), ``observations``
    (a dict of (n, *shape) arrays, one per key of a Dict space, or the one array of a Box under
    the key None), ``rewards`` (float64) and ``dones`` (bool). `of` makes them, or None where a
    space is neither a Box nor a Dict of Boxes (there the steps are pickled)."""

    def __init__(self, raw: dict, dict_observation: bool, n: int):
        self._raw, self.dict_observation, self.n = raw, dict_observation, n
        self.keys = [key[1] for key in raw if isinstance(key, tuple)]  # the observation's, in order
        self._views = self._rows = self._tails = self._counters = self._info_bytes = None
        self.rung = 0  # the learner's: fast steps asked of every row

    @classmethod
    def of(cls, ctx, observation_space: gymnasium.Space, action_space: gymnasium.Space, n: int) -> StepSlots | None:
        spaces = observation_space.spaces if isinstance(observation_space, gymnasium.spaces.Dict) else None
        parts = spaces.values() if spaces is not None else [observation_space]
        if not all(isinstance(s, gymnasium.spaces.Box) for s in parts) or action_space.dtype is None:
            return None
        boxes = spaces or {None: observation_space}
        raw = {("obs", k): _shared(ctx, (n, *s.shape), s.dtype) for k, s in boxes.items()}
        raw["actions"] = _shared(ctx, (n, *action_space.shape), action_space.dtype)
        raw["rewards"], raw["dones"] = _shared(ctx, (n,), np.float64), _shared(ctx, (n,), np.bool_)
        for key in COUNTERS:
            raw[key] = _shared(ctx, (n,), np.int64)
        raw["infos"] = _shared(ctx, (n, INFO_CAPACITY), np.uint8)
        return cls(raw, spaces is not None, n)

    def __getstate__(self):  # the shared memory travels to the worker; the views are remade there
        return {**self.__dict__, "_views": None, "_rows": None, "_tails": None, "_counters": None, "_info_bytes": None}

    def _ready(self) -> dict:
        """The views of the shared arrays and each row's observation parts, made once in each
        process."""
        if self._views is None:
            self._views = {
                k: np.frombuffer(raw, dtype, int(np.prod(shape))).reshape(shape)
                for k, (raw, shape, dtype) in self._raw.items()
            }
            parts = [(k, self._views["obs", k]) for k in self.keys]
            self._rows = [[(k, v[i], v.dtype, v.shape[1:]) for k, v in parts] for i in range(self.n)]
            self._tails = [[(k, v[first:]) for k, v in parts] for first in range(self.n)]
            # read and written one at a time, as Python ints: memoryviews, not numpy's scalars
            self._counters = [memoryview(self._raw[k][0]).cast("B").cast("q") for k in COUNTERS]
            self._info_bytes = memoryview(self._raw["infos"][0]).cast("B")
        return self._views

    def _view(self, key) -> np.ndarray:
        return self._ready()[key]

    @property
    def actions(self) -> np.ndarray:
        return self._view("actions")

    @property
    def rewards(self) -> np.ndarray:
        return self._view("rewards")

    @property
    def dones(self) -> np.ndarray:
        return self._view("dones")

    def observation(self, key=None) -> np.ndarray:
        return self._view(("obs", key))

    def takes_rows(self, actions: np.ndarray, first: int = 0) -> bool:
        """Whether ``actions`` fit the rows ``first``.. exactly (else the step is pickled)."""
        a = self.actions[first:]
        return isinstance(actions, np.ndarray) and actions.dtype == a.dtype and actions.shape == a.shape

    def write(self, index: int, obs) -> bool:
        """Environment ``index``'s observation into its row; False, and the row not to be read,
        if a part of it has not its slot's dtype and shape."""
        self._ready()
        for k, row, dtype, shape in self._rows[index]:
            v = obs[k] if self.dict_observation else obs
            if type(v) is not np.ndarray or (v.dtype is not dtype and v.dtype != dtype) or v.shape != shape:
                return False
            row[...] = v
        return True

    def read(self, index: int):
        """A copy of environment ``index``'s observation, as its environment returned it."""
        if self.dict_observation:
            return {k: self.observation(k)[index].copy() for k in self.keys}
        return self.observation()[index].copy()

    def batch(self, first: int = 0):
        """A copy of the observations of environments ``first``.. (one array per key)."""
        self._ready()
        if self.dict_observation:
            return {k: v.copy() for k, v in self._tails[first]}
        return self._tails[first][0][1].copy()

    def gather(self, unslotted: list, space: gymnasium.Space, first: int = 0):
        """The batch of environments ``first``..: `batch`, or, where an observation did not fit
        its slot (``unslotted`` holds it, None where it did fit), all of them stacked as SB3
        stacks pickled ones."""
        if all(obs is None for obs in unslotted):
            return self.batch(first)
        return _stack_obs([self.read(first + i) if o is None else o for i, o in enumerate(unslotted)], space)

    # The bell and the answer of a fast step, without the channel: the learner writes the actions
    # and then rings the rows' bells (`ring`); a worker waiting on its channel sees its bell
    # (`rang`), steps, writes its row and its info's bytes, and answers last (`answer`); the
    # learner spins on the answers (`wait`). x86-64 keeps stores in order as other cores see
    # them, which is what makes the bytes whole before the answer (spin_channel.spin_safe).

    def ring(self, first: int = 0) -> None:
        """Learner: the actions of rows ``first``.. are written; ask those rows to step."""
        self._ready()
        self.rung += 1
        bells = self._counters[0]
        for i in range(first, self.n):
            bells[i] = self.rung

    def rang(self, index: int, answered: int) -> bool:
        """Worker: whether row ``index``'s bell has rung since its ``answered``-th answer."""
        return self._counters[0][index] != answered

    def answer(self, index: int, info: bytes | None) -> int:
        """Worker: row ``index`` has stepped; ``info`` is its encoded info, or None where the
        info went through the channel (sent before this). Returns the bell answered."""
        self._ready()
        bells, answers, lengths = self._counters
        if info is None:
            lengths[index] = -1
        else:
            start = index * INFO_CAPACITY
            self._info_bytes[start : start + len(info)] = info
            lengths[index] = len(info)
        answered = bells[index]
        answers[index] = answered  # last
        return answered

    def wait(self, index: int, alive: Callable[[], bool], check_s: float = 0.001) -> bytes | None:
        """Learner: spin until row ``index`` has answered the last bell; its info's bytes, or
        None where they come through its channel. EOFError if ``alive()`` turns False."""
        answers, lengths, rung = self._counters[1], self._counters[2], self.rung
        spin_until(lambda: answers[index] == rung, alive, check_s, gone="a worker of the shared slots has gone")
        length = lengths[index]
        start = index * INFO_CAPACITY
        return None if length < 0 else bytes(self._info_bytes[start : start + length])

    def info_slotted(self, index: int) -> bool:
        """Whether row ``index``'s last answer had its info in the slots (not the channel)."""
        self._ready()
        return self._counters[2][index] >= 0

    @staticmethod
    def fits(info: bytes | None) -> bool:
        """Whether an encoded info (None: refused by the codec) goes in a row's info slot."""
        return info is not None and len(info) <= INFO_CAPACITY


class _StepServer:
    """The worker's end of the channel as SB3's worker sees it: `recv` answers the fast steps
    itself and returns every other message; `send` passes every answer on. The last reset's
    info, which SB3's worker sends with every step, is kept here (SB3's worker does not see the
    resets of the fast steps) and sent with a fast step only when it is new (None otherwise)."""

    def __init__(self, remote, env: gymnasium.Env, slots: StepSlots, index: int):
        self.remote, self.env, self.slots, self.index = remote, env, slots, index
        self.reset_info: dict = {}
        self._sent = None  # the reset info the learner holds
        self._last = None
        self._answered = 0  # fast steps answered

    def recv(self):
        slots, i = self.slots, self.index
        slots._ready()
        while True:
            if self.remote.wait(lambda: slots.rang(i, self._answered)):
                message = self.remote.recv()
                self._last = message[0]
                return message
            self._step()

    def _step(self) -> None:
        slots, i = self.slots, self.index
        action = slots.actions[i]  # a scalar (Discrete) or a row, which is copied (as a pickled one is)
        obs, reward, terminated, truncated, info = self.env.step(
            action.copy() if isinstance(action, np.ndarray) else action
        )
        done = terminated or truncated
        info["TimeLimit.truncated"] = truncated and not terminated  # as SB3's worker
        if done:
            info["terminal_observation"] = obs
            obs, self.reset_info = self.env.reset()
        slots.rewards[i], slots.dones[i] = reward, done
        new = None if self.reset_info is self._sent else self.reset_info
        self._sent = self.reset_info
        unslotted = None if slots.write(i, obs) else obs
        data = encode(info, new) if unslotted is None else None
        if not slots.fits(data):  # pickled, through the channel, before the answer
            self.remote.send((info, new, unslotted))
            data = None
        self._answered = slots.answer(i, data)

    def send(self, obj) -> None:
        if self._last == "reset":  # (observation, reset info)
            self.reset_info = obj[1]
        elif self._last == "step":  # SB3's (observation, reward, done, info, reset info)
            if obj[2]:
                self.reset_info = obj[4]
            else:  # SB3's worker's own may be older than a fast step's reset
                obj = (*obj[:4], self.reset_info)
        if self._last in ("reset", "step"):
            self._sent = self.reset_info
        self.remote.send(obj)

    def close(self) -> None:
        self.remote.close()


class _Made:
    """What SB3's worker calls to make its environment (``.var()``): the one already made."""

    def __init__(self, env: gymnasium.Env):
        self.var = lambda: env


def serve(remote, parent_remote, env_fn_wrapper, slots: StepSlots, index: int) -> None:
    """A worker process: SB3's worker, with the fast steps answered through ``slots``
    (environment ``index``'s row)."""
    from stable_baselines3.common.vec_env.patch_gym import _patch_env  # noqa: PLC0415 (as SB3's worker)

    env = _patch_env(env_fn_wrapper.var())
    _worker(_StepServer(remote, env, slots, index), parent_remote, _Made(env))

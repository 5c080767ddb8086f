"""The vector step through shared slots (scenarios.cycle.shared_step): the slots keep dtypes and
shapes, refuse what does not fit them, and a LocalFirst vector through them gives what the
pickled steps give, whatever the actions' dtype and even where an observation is not its space's
dtype. Needs the ``.[rl]`` extra."""

import contextlib
import multiprocessing as mp
import os
import signal

import gymnasium
import numpy as np
import pytest

pytest.importorskip("stable_baselines3", reason="needs the .[rl] extra: pip install -c constraints.txt '.[rl]'")

from stable_baselines3.common.env_util import make_vec_env  # noqa: E402
from stable_baselines3.common.vec_env import DummyVecEnv  # noqa: E402

from scenarios.cycle import gym_env  # noqa: E402, F401 (registers the ids)
from scenarios.cycle.gym_vector import LocalFirstVecEnv, spin_safe  # noqa: E402
from scenarios.cycle.shared_step import StepSlots  # noqa: E402
from tests.helpers import same_steps  # noqa: E402

SHORT = "AdaptiveMotivation/SurvivalShort-v0"
IMPORTED = f"scenarios.cycle.gym_env:{SHORT}"
FREE = "scenarios.cycle.gym_env:AdaptiveMotivation/Survival-v0"  # any duration
needs_x86 = pytest.mark.skipif(not spin_safe(), reason="shared memory read by spinning needs x86-64")


def test_slots_keep_each_key_s_dtype_and_refuse_what_does_not_fit():
    space = gymnasium.spaces.Dict(
        {
            "a": gymnasium.spaces.Box(0, 1, (2,), np.float32),
            "b": gymnasium.spaces.Box(0, 255, (3, 4), np.uint8),
        }
    )
    slots = StepSlots.of(mp.get_context(), space, gymnasium.spaces.Discrete(3), 3)
    one = {"a": np.array([0.25, 0.5], np.float32), "b": np.arange(12, dtype=np.uint8).reshape(3, 4)}
    assert slots.write(2, one) and same_steps(slots.read(2), one)
    batch = slots.batch(1)
    assert batch["a"].shape == (2, 2) and batch["b"].dtype == np.uint8 and same_steps(batch["a"][1], one["a"])
    batch["a"][1] = 0.0  # a copy: the slots are not changed through it
    assert slots.read(2)["a"][0] == 0.25
    assert not slots.write(1, {**one, "a": one["a"].astype(np.float64)})  # another dtype: not slotted
    assert not slots.write(1, {**one, "b": one["b"][:2]})  # another shape
    assert slots.takes_rows(np.array([1, 2], np.int64), 1)
    assert not slots.takes_rows(np.array([1, 2], np.int32), 1) and not slots.takes_rows(np.array([1, 2, 0]), 1)
    # a space that is not Boxes: no slots (its steps are pickled)
    tuple_space = gymnasium.spaces.Tuple((gymnasium.spaces.Discrete(2),))
    assert StepSlots.of(mp.get_context(), tuple_space, gymnasium.spaces.Discrete(3), 2) is None


def _roll(cls, kwargs: dict, env_kwargs: dict, actions, env_id=FREE, wrapper=None):
    venv = make_vec_env(
        env_id, n_envs=2, seed=5, env_kwargs=env_kwargs, vec_env_cls=cls, vec_env_kwargs=kwargs, wrapper_class=wrapper
    )
    out = [venv.reset(), list(venv.reset_infos)]
    for a in actions:
        obs, rewards, dones, infos = venv.step(a)
        for info in infos:  # Monitor's episode record holds its wall time, which no two runs share
            info.get("episode", {}).pop("t", None)
        out.append((obs, rewards, dones, infos, list(venv.reset_infos)))
    venv.close()
    return out


@needs_x86
@pytest.mark.parametrize("mode", ["discrete", "saliences"])
def test_slotted_steps_are_the_dummy_vector_s_whatever_the_actions_dtype(mode):
    """Actions of the space's dtype go through the slots, others are pickled: in both, the same
    observations, rewards, dones, infos and reset infos as DummyVecEnv's, episodes ending."""
    rng = np.random.default_rng(1)
    if mode == "discrete":
        actions = [rng.integers(8, size=2).astype(np.int64 if k % 3 else np.int32) for k in range(700)]
    else:
        actions = [rng.uniform(-1, 1, (2, 8)).astype(np.float32 if k % 3 else np.float64) for k in range(700)]
    env_kwargs = {"action_mode": mode, "duration_s": 25.0, "E": (0.3, 0.7)}  # short episodes
    dummy = _roll(DummyVecEnv, {}, env_kwargs, actions)
    slotted = _roll(LocalFirstVecEnv, {"transport": "shared"}, env_kwargs, actions)
    assert same_steps(dummy, slotted)
    assert sum(step[2][1] for step in dummy[2:]) >= 2  # the subprocess's episodes ended, and were reset


class _SometimesFloat64(gymnasium.ObservationWrapper):
    """Every third observation's E in float64, not its space's float32 (a careless environment)."""

    def __init__(self, env):
        super().__init__(env)
        self.k = 0

    def observation(self, obs):
        self.k += 1
        return {**obs, "E": obs["E"].astype(np.float64)} if self.k % 3 == 0 else obs


@needs_x86
def test_an_observation_off_its_space_s_dtype_comes_as_sb3_stacks_it():
    """Not slotted but sent whole, and stacked as SubprocVecEnv stacks (float64 where any is):
    the same batches as through pipes (fork: the wrapper is this module's)."""
    rng = np.random.default_rng(2)
    actions = [rng.integers(8, size=2) for _ in range(120)]
    kwargs = {"start_method": "fork"}
    piped = _roll(LocalFirstVecEnv, {**kwargs, "transport": "pipe"}, {}, actions, IMPORTED, _SometimesFloat64)
    slotted = _roll(LocalFirstVecEnv, {**kwargs, "transport": "shared"}, {}, actions, IMPORTED, _SometimesFloat64)
    assert same_steps(piped, slotted)
    assert {step[0]["E"].dtype for step in slotted[2:]} == {np.dtype(np.float32), np.dtype(np.float64)}


@needs_x86
def test_a_shared_memory_vector_of_its_own_is_sb3_s_subprocess_vector():
    """SharedMemoryVecEnv with slots for all its environments (no LocalFirst in front): the same
    batches as SubprocVecEnv's, rewards in float64 as it gives them."""
    from stable_baselines3.common.vec_env import SubprocVecEnv

    from scenarios.cycle.gym_vector import SharedMemoryVecEnv

    def shared(env_fns, start_method=None):
        probe = env_fns[0]()
        slots = StepSlots.of(mp.get_context(start_method), probe.observation_space, probe.action_space, len(env_fns))
        probe.close()
        return SharedMemoryVecEnv(env_fns, start_method, slots)

    rng = np.random.default_rng(3)
    actions = [rng.integers(8, size=2) for _ in range(500)]
    env_kwargs = {"duration_s": 25.0, "E": (0.3, 0.7)}
    piped = _roll(SubprocVecEnv, {"start_method": "fork"}, env_kwargs, actions)
    slotted = _roll(shared, {"start_method": "fork"}, env_kwargs, actions)
    assert same_steps(piped, slotted)
    assert slotted[2][1].dtype == np.float64 and sum(step[2].sum() for step in slotted[2:]) >= 2


@needs_x86
def test_infos_come_through_the_slots_and_those_they_cannot_keep_through_the_channel():
    """A step's info is encoded into the slots (its length >= 0); the step that ends an episode,
    whose info holds the terminal observation (a dict), is pickled through the channel (-1)."""
    venv = make_vec_env(FREE, n_envs=2, seed=5, env_kwargs={"duration_s": 25.0}, vec_env_cls=LocalFirstVecEnv)
    venv.reset()
    paths = {}
    for _ in range(400):
        _, _, dones, infos = venv.step(np.array([0, 0]))
        paths.setdefault(bool(dones[1]), set()).add(venv.slots.info_slotted(1))
        if dones[1]:
            assert isinstance(infos[1]["terminal_observation"], dict)
    venv.close()
    assert paths == {False: {True}, True: {False}}


@contextlib.contextmanager
def _within(seconds: int):
    """A hang fails the test (TimeoutError) instead of the suite: the waits spin in Python."""

    def ring(signum, frame):
        raise TimeoutError(f"still waiting after {seconds} s")

    old = signal.signal(signal.SIGALRM, ring)
    signal.alarm(seconds)
    try:
        yield
    finally:
        signal.alarm(0)
        signal.signal(signal.SIGALRM, old)


class _DiesAtStep(gymnasium.Wrapper):
    def __init__(self, env, at: int = 5):
        super().__init__(env)
        self.k, self.at = 0, at

    def step(self, action):
        self.k += 1
        if self.k == self.at and mp.parent_process() is not None:  # only in the worker
            os._exit(3)
        return self.env.step(action)


@needs_x86
def test_a_worker_dying_in_a_fast_step_ends_the_learner_s_wait():
    venv = make_vec_env(
        IMPORTED,
        n_envs=2,
        seed=5,
        wrapper_class=_DiesAtStep,
        vec_env_cls=LocalFirstVecEnv,
        vec_env_kwargs={"start_method": "fork"},
    )
    venv.reset()
    with _within(30), pytest.raises(EOFError):
        for _ in range(10):
            venv.step(np.array([0, 0]))
    venv.remote.closed = True  # nothing to close: the worker is gone
    venv.env.close()


@needs_x86
def test_closing_a_vector_in_the_middle_of_a_fast_step_does_not_hang():
    venv = make_vec_env(IMPORTED, n_envs=2, seed=5, vec_env_cls=LocalFirstVecEnv)
    venv.reset()
    venv.step_async(np.array([1, 2]))
    with _within(30):
        venv.close()
    assert not any(p.is_alive() for p in venv.remote.processes)

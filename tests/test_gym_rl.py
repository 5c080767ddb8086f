"""What a reinforcement-learning library needs of the survival environment
(scenarios.cycle.gym_env, gym_spaces, gym_benchmarks): both checkers on made environments in
every mode, tight float32 bounds, the flat observation, fresh terminal observations, one info
shape, the registered benchmarks and their time limits."""

import math

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from hypothesis import given, settings
from hypothesis import strategies as st

from robot.body_params import CameraParams
from robot.vision import BlobDetector
from scenarios.cycle.gym_arguments import DRAWN_SEEDS
from scenarios.cycle.gym_benchmarks import BENCHMARKS
from scenarios.cycle.gym_env import ENV_ID, SurvivalEnv

OBSERVATIONS = [{}, {"camera_image": True}, {"flatten": True}, {"flatten": True, "time_left": True}]


@pytest.mark.parametrize("observation", OBSERVATIONS, ids=["dict", "camera", "flat", "flat+time"])
@pytest.mark.parametrize("mode", ["discrete", "saliences", "agent"])
def test_gymnasiums_checker_passes_on_a_made_env(mode, observation):
    env = gymnasium.make(ENV_ID, action_mode=mode, duration_s=2.0, render_mode="rgb_array", **observation)
    try:
        check_env(env.unwrapped, skip_render_check=False)
        check_env(env)  # as made: the wrappers gymnasium.make puts around it
    finally:
        env.close()


@pytest.mark.parametrize("task_id", sorted(BENCHMARKS))
def test_a_benchmark_is_made_with_its_time_limit_and_passes_the_checker(task_id):
    b = BENCHMARKS[task_id]
    env = gymnasium.make(task_id, flatten=True)
    assert env.spec.max_episode_steps == b.max_episode_steps == env.unwrapped.max_steps
    assert env.unwrapped.scenario.name == b.scenario
    check_env(env.unwrapped)
    env.close()


def test_a_benchmark_refuses_to_change_its_task():
    for key, value in [("duration_s", 60.0), ("scenario", "4E1Ep"), ("E", 1.0), ("parameters", "coninx2011")]:
        with pytest.raises(ValueError) as err:
            gymnasium.make("AdaptiveMotivation/SurvivalShort-v0", **{key: value})
        message = str(err.value)
        assert (
            message.startswith(f"{key}: fixed by the benchmark AdaptiveMotivation/SurvivalShort-v0")
            and "\n" not in message
        )


def test_the_free_form_id_has_no_time_limit_and_ends_at_its_own_duration():
    """Survival-v0 takes any duration: a registered limit would truncate a longer one silently."""
    env = gymnasium.make(ENV_ID, duration_s=0.5)
    assert env.spec.max_episode_steps is None and env.unwrapped.max_steps == 5
    env.reset(seed=0)
    assert [env.step(0)[3] for _ in range(5)] == [False] * 4 + [True]
    env.close()


def test_bounds_are_float32_and_tight():
    env = SurvivalEnv(duration_s=1.0, time_left=True)
    space = env.observation_space
    half = math.radians(env._config.settings.body.senses.camera.hfov_deg) / 2
    assert all(s.dtype == np.float32 for s in space.values())
    assert space["bearing"].high[0] == np.float32(half) and space["width"].high[0] == np.float32(2 * half)
    assert space["count"].high[0] == 40  # an 80-column image holds at most 40 separate runs
    assert space["seen"].high[0] == space["on"].high[0] == 1.0
    assert space["ranges"].high[0] == np.float32(env._config.settings.body.senses.rays.max_range)
    env.close()


@settings(max_examples=200, deadline=None)
@given(
    width=st.integers(8, 120),
    hfov=st.floats(20.0, 170.0),
    columns=st.lists(st.booleans(), min_size=120, max_size=120),
)
def test_every_blob_lies_within_the_observation_bounds(width, hfov, columns):
    """Any image: each colour's bearing within +-hfov/2, width within [0, hfov], count <= ceil(W/2),
    in float32 as the observation holds them."""
    camera = CameraParams(width=width, hfov_deg=hfov)
    image = np.zeros((4, width, 3), np.uint8)
    image[:, [k for k in range(width) if columns[k]]] = (255, 0, 0)  # red: E
    half = np.float32(math.radians(hfov) / 2)
    for view in BlobDetector(camera).detect(image).values():
        s = view.summary()
        assert -half <= np.float32(s.bearing) <= half and 0 <= np.float32(s.width) <= 2 * half
        assert s.count <= (width + 1) // 2


def test_the_flat_observation_is_the_dict_scaled_in_the_same_order():
    flat, full = SurvivalEnv(duration_s=3.0, flatten=True), SurvivalEnv(duration_s=3.0)
    a, _ = flat.reset(seed=7)
    b, _ = full.reset(seed=7)
    for _ in range(20):
        assert flat.observation_space.contains(a) and a.dtype == np.float32
        names = flat.layout.names()
        assert len(names) == a.shape[0] == 2 + 5 * 2 + 2 + 16
        half, far = flat.layout.half_fov, flat.layout.far
        assert a[names.index("E")] == b["E"][0] and a[names.index("seen[Ep]")] == b["seen"][1]
        assert a[names.index("bearing[E]")] == np.float32(b["bearing"][0] / np.float32(half)) or math.isclose(
            a[names.index("bearing[E]")], b["bearing"][0] / half, rel_tol=1e-6, abs_tol=1e-7
        )
        assert math.isclose(a[names.index("ranges[3]")], b["ranges"][3] / far, rel_tol=1e-6)
        a = flat.step(3)[0]
        b = full.step(3)[0]
    flat.close()
    full.close()


def test_time_left_counts_down_to_zero_at_the_last_step():
    env = SurvivalEnv(duration_s=1.0, time_left=True, action_mode="discrete")
    obs, _ = env.reset(seed=0)
    left = [obs["time_left"][0]]
    done = False
    while not done:
        obs, _, terminated, truncated, _ = env.step(env.channels.index("Sleep"))
        left.append(obs["time_left"][0])
        done = terminated or truncated
    assert truncated and np.allclose(left, np.linspace(1.0, 0.0, 11), atol=1e-7)
    env.close()


@pytest.mark.parametrize("end", ["terminated", "truncated"])
def test_the_last_observation_is_the_state_the_episode_ends_in(end):
    """A learner bootstraps a truncated episode from its last observation: the state after the
    last cycle, not the one before it."""
    kwargs = {"E": 0.002} if end == "terminated" else {"duration_s": 0.5}
    env = SurvivalEnv(action_mode="discrete", **kwargs)
    env.reset(seed=1)
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(0)
        done = terminated or truncated
    assert (terminated, truncated) == ((True, False) if end == "terminated" else (False, True))
    assert obs["E"][0] == np.float32(info["E"]) and obs["Ep"][0] == np.float32(info["Ep"])
    if end == "terminated":
        assert info["E"] == 0.0
    env.close()


@pytest.mark.parametrize("mode", ["discrete", "saliences", "agent"])
def test_info_has_one_shape_at_every_reset_and_step(mode):
    env = SurvivalEnv(action_mode=mode, duration_s=1.0)
    _, first = env.reset(seed=2)
    _, _, _, _, later = env.step(env.action_space.sample())
    for info in (first, later):
        assert info.keys() == {"E", "Ep", "time_s", "lived_s", "effect", "action", "gpi", "alive", "seed"}
        assert info["gpi"].shape == (8,) and info["gpi"].dtype == np.float64 and info["seed"] == 2
    assert np.array_equal(first["gpi"], np.full(8, -1.0)) and first["lived_s"] == 0.0
    assert (later["gpi"] == -1.0).all() == (mode == "discrete")
    env.close()


def test_a_start_range_is_drawn_per_episode_from_its_seed():
    env = SurvivalEnv(duration_s=1.0, E=(0.1, 0.5), Ep=(0.0, 1.0))
    starts = {s: (env.reset(seed=s)[1]["E"], env.reset(seed=s)[1]["Ep"]) for s in range(6)}
    again = {s: (env.reset(seed=s)[1]["E"], env.reset(seed=s)[1]["Ep"]) for s in range(6)}
    assert starts == again and len(set(starts.values())) == 6
    assert all(0.1 <= e <= 0.5 and 0.0 <= ep <= 1.0 for e, ep in starts.values())
    assert env.reset(seed=0, options={"E": 0.9})[1]["E"] == 0.9  # options still win
    env.close()


def test_drawn_seeds_keep_the_reported_and_exploration_seeds_out():
    env = SurvivalEnv(duration_s=0.5)
    env.reset(seed=0)
    seeds = [env.reset()[1]["seed"] for _ in range(20)]
    assert all(DRAWN_SEEDS[0] <= s < DRAWN_SEEDS[1] for s in seeds) and DRAWN_SEEDS[0] > 3219
    env.close()


def test_episode_videos_are_written_whole_for_every_kth_episode(tmp_path):
    pytest.importorskip("imageio_ffmpeg")
    import imageio.v3 as iio

    from scenarios.cycle.gym_video import EpisodeVideo

    env = EpisodeVideo(SurvivalEnv(duration_s=0.5, render_mode="rgb_array"), tmp_path / "v", every=2)
    for seed in range(3):
        env.reset(seed=seed)
        done = False
        while not done:
            done = any(env.step(0)[2:4])
    env.close()
    assert [p.name for p in env.written] == ["episode-0.mp4", "episode-2.mp4"]
    assert sorted(p.name for p in (tmp_path / "v").iterdir()) == ["episode-0.mp4", "episode-2.mp4"]  # no temporary left
    frames = iio.imread(tmp_path / "v" / "episode-0.mp4")
    assert frames.shape[0] == 6  # the reset's frame and one per step
    with pytest.raises(ValueError, match="render_mode: EpisodeVideo needs 'rgb_array', got None"):
        EpisodeVideo(SurvivalEnv(duration_s=0.5), tmp_path / "w")

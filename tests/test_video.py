"""Trial videos (scenarios.analysis.video, video_frames): frame count and size read back, the GIF fallback, the overhead
view's arena, and the --video flags of scenarios.analysis.figures and scenarios.survival."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

iio = pytest.importorskip("imageio.v3")

from robot.scenario_files import load_scenario  # noqa: E402
from scenarios import figures as figures_cli  # noqa: E402 (the command lines)
from scenarios import survival  # noqa: E402
from scenarios.analysis import video, video_frames  # noqa: E402
from scenarios.cli import OUTPUT_ERROR, USAGE_ERROR, run  # noqa: E402
from scenarios.cycle.trial import TrialConfig, run_trial  # noqa: E402
from scenarios.store.recorder import load_recording  # noqa: E402
from tests.helpers import alive, default_signals  # noqa: E402

REPO = Path(__file__).resolve().parents[1]
LAYOUT = REPO / "scenarios" / "layouts" / "1E1Ep.yaml"


@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> Path:
    """A 20 s trial's recording (200 cycles, the last at t = 19.9 s)."""
    path = tmp_path_factory.mktemp("rec") / "trial.npz"
    run_trial(TrialConfig(load_scenario(LAYOUT), seed=1, duration_s=20.0, record=path))
    return path


def call(main, argv, capsys):
    with pytest.raises(SystemExit) as exc:
        run(main, argv)
    out, err = capsys.readouterr()
    return exc.value.code, out, err


def one_error_line(err: str) -> str:
    lines = err.splitlines()
    # "error: ..." (scenarios.cli.run), or argparse's "python -m scenarios.X: error: argument --flag: ..."
    assert len(lines) == 1 and re.match(r"(python -m scenarios\.\w+: )?error: ", lines[0]), err
    assert "Traceback" not in err
    return lines[0]


def files(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir())


def test_frame_count_is_one_frame_per_speed_over_fps_seconds_from_zero():
    assert video.frame_count(19.9, speed=10, fps=5) == 10  # frames at 0, 2, ..., 18 s
    assert video.frame_count(20.0, speed=10, fps=5) == 11
    assert video.frame_count(0.0, speed=10, fps=5) == 1
    assert video.frame_count(119.9, speed=10, fps=10) == 120


def test_a_short_mp4_has_the_asserted_frame_count_and_size(recording, tmp_path):
    out = video.write_video(load_recording(recording), tmp_path / "trial.mp4", speed=10, fps=5, progress=False)
    assert out == tmp_path / "trial.mp4" and files(tmp_path) == ["trial.mp4"]  # no temporary file left
    frames = iio.imread(out)
    width, height = video_frames.FRAME_SIZE
    assert frames.shape == (10, height, width, 3)
    assert iio.immeta(out)["fps"] == pytest.approx(5)
    # the robot moves and its trail grows: the first and last frames differ
    assert np.abs(frames[0].astype(int) - frames[-1].astype(int)).sum() > 0


def test_a_gif_path_gives_a_gif_of_the_same_frames(recording, tmp_path):
    out = video.write_video(load_recording(recording), tmp_path / "trial.gif", speed=20, fps=4, progress=False)
    frames = iio.imread(out)
    width, height = video_frames.FRAME_SIZE
    assert out.suffix == ".gif" and frames.shape[:3] == (video.frame_count(19.9, 20, 4), height, width)
    assert frames.shape[0] == 4
    assert iio.immeta(out)["duration"] == 250  # ms a frame at 4 fps


def test_without_ffmpeg_an_mp4_request_writes_a_gif_and_says_so(recording, tmp_path, monkeypatch, capsys):
    monkeypatch.setattr(video, "ffmpeg_available", lambda: False)
    out = video.write_video(load_recording(recording), tmp_path / "trial.mp4", speed=10, fps=5, progress=False)
    assert out == tmp_path / "trial.gif" and files(tmp_path) == ["trial.gif"]
    assert iio.imread(out).shape[0] == 10
    assert "ffmpeg" in capsys.readouterr().err


def test_the_frames_follow_the_recording_in_time(recording):
    renderer = video_frames.FrameRenderer(load_recording(recording))
    try:
        assert renderer.row_at(0.0) == 0 and renderer.row_at(2.0) == 20 and renderer.row_at(2.05) == 20
        assert renderer.row_at(1e9) == 199 and renderer.row_at(-5.0) == 0
        a, b = renderer.frame(0), renderer.frame(199)
        assert a.shape == (video_frames.FRAME_SIZE[1], video_frames.FRAME_SIZE[0], 3) and a.dtype == np.uint8
        assert not np.array_equal(a, b)
        assert np.array_equal(renderer.frame(0), a)  # a frame depends only on its cycle (blitting restores the rest)
    finally:
        renderer.close()


def test_the_arena_comes_from_the_scenario_file_else_from_the_path(recording, tmp_path):
    rec = load_recording(recording)
    arena = video_frames.arena_of(rec)
    assert arena["half"] == 7.5 and arena["obstacles"] == []  # 1E1Ep: a 15 m square
    assert sorted(t for t, _ in arena["resources"]) == ["E", "Ep"]
    lost = dict(rec, meta=dict(rec["meta"], scenario_file=str(tmp_path / "gone.yaml")))
    half = video_frames.arena_of(lost)["half"]
    reach = max(np.abs(rec["pose"][:, :2]).max(), *(np.abs(p).max() for _, p in arena["resources"]))
    assert half == pytest.approx(reach + 0.5)
    elsewhere = dict(rec, meta=dict(rec["meta"], scenario_file="../somewhere/scenarios/layouts/girard2008.yaml"))
    assert video_frames.arena_of(elsewhere)["half"] == 5.0  # a shipped layout found by name (a 10 m arena)
    walled = tmp_path / "walled.yaml"
    walled.write_text(
        "name: walled\narena: {size: 8.0}\nobstacles:\n  - {position: [1.0, 2.0], size: [1.0, 0.5], "
        "yaw_deg: 30}\nresources:\n  placed:\n    - {type: E, position: [-2, -2]}\n"
        "robot: {position: [2, -2], yaw_deg: 0}\n"
    )
    with_obstacle = dict(rec, meta=dict(rec["meta"], scenario_file=str(walled)))
    assert video_frames.arena_of(with_obstacle)["half"] == 4.0
    assert video_frames.arena_of(with_obstacle)["obstacles"] == [((1.0, 2.0), (1.0, 0.5), 30.0)]


def test_figures_writes_the_video_of_a_recording(recording, tmp_path, capsys):
    code, out, err = call(
        figures_cli.main, [str(recording), "--video", str(tmp_path / "v.mp4"), "--speed", "20", "--fps", "4"], capsys
    )
    assert code == 0 and out.strip() == str(tmp_path / "v.mp4")
    assert iio.imread(tmp_path / "v.mp4").shape[0] == 4
    code, out, err = call(
        figures_cli.main,
        [str(recording), "--out", str(tmp_path / "t.png"), "--video", str(tmp_path / "w.gif"), "--fps", "2"],
        capsys,
    )
    assert code == 0 and files(tmp_path) == ["t.png", "v.mp4", "w.gif"]


@pytest.mark.parametrize(
    "argv, needle",
    [
        ([], "give --out PNG, --video MP4 or both"),
        (["--video", "{tmp}/v.avi"], "--video: "),
        (["--video", "{tmp}/v"], "a video must end in .mp4 or .gif"),
        (["--video", "{tmp}/v.mp4", "--speed", "0"], "--speed: must be a number > 0"),
        (["--video", "{tmp}/v.mp4", "--speed", "inf"], "--speed: must be a number > 0"),
        (["--video", "{tmp}/v.mp4", "--fps", "0"], "--fps: must be an integer in [1, 60]"),
        (["--video", "{tmp}/v.mp4", "--fps", "61"], "--fps: must be an integer in [1, 60]"),
        (["--video", "{tmp}/no/v.mp4"], "--video"),
    ],
)
def test_figures_refuses_bad_video_flags_in_one_line(recording, tmp_path, capsys, argv, needle):
    argv = [a.format(tmp=tmp_path) for a in argv]
    code, out, err = call(figures_cli.main, [str(recording), *argv], capsys)
    assert code == USAGE_ERROR and needle in one_error_line(err) and out == ""
    assert files(tmp_path) == []


@pytest.mark.parametrize(
    "argv, needle",
    [
        (["--video", "{tmp}/v.webm"], "--video: "),
        (["--video", "{tmp}/v.mp4", "--speed", "-1"], "--speed"),
        (["--video", "{tmp}/v.mp4", "--fps", "100"], "--fps"),
        (["--video", "{tmp}/missing/v.mp4"], "--video"),
    ],
)
def test_survival_refuses_bad_video_flags_before_simulating(tmp_path, capsys, monkeypatch, argv, needle):
    def refuse(*args, **kwargs):
        raise AssertionError("a trial ran although an argument was bad")

    monkeypatch.setattr(survival, "run_trial", refuse)
    argv = [a.format(tmp=tmp_path) for a in argv]
    code, out, err = call(survival.main, ["--scenario", str(LAYOUT), *argv], capsys)
    assert code == USAGE_ERROR and needle in one_error_line(err) and out == ""
    assert files(tmp_path) == []


def test_survival_writes_a_video_without_a_record_and_keeps_json_clean(tmp_path, capsys):
    code, out, err = call(
        survival.main,
        ["--scenario", str(LAYOUT), "--duration", "5", "--json", "--video", str(tmp_path / "trial.mp4")],
        capsys,
    )
    assert code == 0 and json.loads(out)["cycles"] == 50
    assert files(tmp_path) == ["trial.mp4"]  # the recording went to a temporary folder
    assert iio.imread(tmp_path / "trial.mp4").shape[0] == video.frame_count(4.9) == 3  # 0, 2, 4 s


def test_survival_reports_a_video_it_cannot_write_at_the_end(tmp_path, capsys, monkeypatch):
    out_dir = tmp_path / "videos"
    out_dir.mkdir()
    real = survival.run_trial

    def folder_removed_during_the_run(cfg):
        out_dir.rmdir()
        return real(cfg)

    monkeypatch.setattr(survival, "run_trial", folder_removed_during_the_run)
    code, out, err = call(
        survival.main, ["--scenario", str(LAYOUT), "--duration", "2", "--video", str(out_dir / "trial.mp4")], capsys
    )
    assert code == OUTPUT_ERROR and "cannot write the video" in one_error_line(err)
    assert "survived at 2.0 s" in out and files(tmp_path) == []


def test_the_effect_label_changes_with_the_action_that_took_effect(recording):
    rec = load_recording(recording)
    renderer = video_frames.FrameRenderer(rec)
    try:
        effect = rec["effect"]
        i = 0
        j = int(np.flatnonzero(effect != effect[i])[0])
        x, y = renderer.effect_at
        band = (slice(y - 12, y + 12), slice(x, x + 150))
        assert not np.array_equal(renderer.frame(i)[band], renderer.frame(j)[band])
        assert np.array_equal(renderer.frame(i)[band], renderer.frame(i)[band])
        assert (renderer.frame(i)[band] < 200).any()  # ink, not blank
    finally:
        renderer.close()


def test_the_camera_strip_holds_the_image_scaled_to_its_height_and_centred():
    frame = np.zeros((video_frames.FRAME_SIZE[1], video_frames.FRAME_SIZE[0], 3), np.uint8)
    camera = np.zeros((16, 80, 3), np.uint8)
    camera[:, :40] = (255, 0, 0)  # left half red, right half black
    out = video_frames.with_camera_strip(frame, camera)
    assert out.shape == (video_frames.FRAME_SIZE[1] + video_frames.CAMERA_STRIP_HEIGHT, video_frames.FRAME_SIZE[0], 3)
    strip = out[video_frames.FRAME_SIZE[1] :]
    left = (video_frames.FRAME_SIZE[0] - 640) // 2  # 80 x 16 scaled to 128 px high: 640 wide
    assert (strip[5:-5, left + 1 : left + 319] == (255, 0, 0)).all() and (
        strip[5:-5, left + 321 : left + 639] == 0
    ).all()
    assert (strip[:, : left - 1] == 255).all() and (strip[:, left + 641 :] == 255).all()
    assert (video_frames.with_camera_strip(frame, None)[video_frames.FRAME_SIZE[1] :] == 255).all()


def test_survival_camera_strip_puts_the_robots_view_under_each_frame(tmp_path, capsys):
    code, out, err = call(
        survival.main,
        [
            "--scenario",
            str(REPO / "scenarios" / "layouts" / "choice.yaml"),
            "--duration",
            "5",
            "--video",
            str(tmp_path / "trial.mp4"),
            "--camera-strip",
        ],
        capsys,
    )
    assert code == 0 and files(tmp_path) == ["trial.mp4"]  # the camera frames went to a temporary folder
    frames = iio.imread(tmp_path / "trial.mp4")
    width, height = video_frames.FRAME_SIZE
    assert frames.shape == (video.frame_count(4.9), height + video_frames.CAMERA_STRIP_HEIGHT, width, 3)
    strip = frames[0, height + 4 : -4, (width - 640) // 2 + 4 : (width + 640) // 2 - 4].astype(int)
    assert (np.abs(strip - 255).sum(axis=2) > 150).any()  # the choice arena's resources are in view at the start


def test_render_writes_a_trials_video_from_a_shipped_name(tmp_path):
    import imageio.v3 as iio

    out = tmp_path / "r.mp4"
    run = subprocess.run(
        [sys.executable, "-m", "scenarios.render", "4E1Ep", "--seed", "3", "--video", str(out), "--duration", "20"],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert run.returncode == 0, run.stderr
    assert iio.imread(out).shape == (10, 544, 960, 3)  # 20 s at 10x and 5 fps: frames at 0, 2, ..., 18 s
    run = subprocess.run([sys.executable, "-m", "scenarios.render", "4E1Ep"], capture_output=True, text=True, cwd=REPO)
    assert run.returncode == 2 and "give --out FOLDER" in run.stderr


# -- an interrupted or failed video leaves nothing behind ------------------------------------------


def _hidden(folder: Path) -> list[str]:
    return sorted(p.name for p in folder.iterdir() if p.name.startswith("."))


@pytest.mark.skipif(not video.ffmpeg_available(), reason="needs imageio's ffmpeg")
@pytest.mark.parametrize("signum, group", [(15, False), (1, False), (2, True)], ids=["SIGTERM", "SIGHUP", "Ctrl-C"])
def test_a_signal_during_a_video_leaves_no_temporary_file_and_no_encoder(recording, tmp_path, signum, group):
    """``timeout``, a closed terminal or Ctrl-C (SIGINT to the whole process group) while ffmpeg
    encodes: exit 128 + the signal, one line, no hidden file, no ffmpeg left encoding it."""
    import os
    import signal
    import time

    import psutil

    folder = tmp_path / "v"
    folder.mkdir()
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "scenarios.figures",
            str(recording),
            "--video",
            str(folder / "v.mp4"),
            "--speed",
            "0.1",
            "--fps",
            "60",
        ],
        cwd=REPO,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
        preexec_fn=default_signals,
    )
    try:
        deadline = time.monotonic() + 120
        while not (encoders := psutil.Process(proc.pid).children(recursive=True)):  # ffmpeg has started
            assert proc.poll() is None and time.monotonic() < deadline, proc.communicate()
            time.sleep(0.05)
        time.sleep(0.5)  # a few frames in
        (os.killpg if group else os.kill)(proc.pid, signum)
        proc.wait(timeout=120)  # seconds on an idle machine; generous for a loaded CI one
        time.sleep(0.2)  # what a surviving encoder would write
        assert alive(encoders) == []
        assert files(folder) == []
        _, err = proc.communicate(timeout=30)
        assert proc.returncode == 128 + signum, err
        assert len(err.strip().splitlines()[-1:]) == 1 and "Traceback" not in err, err
        assert err.strip().splitlines()[-1] in ("interrupted", f"terminated ({signal.Signals(signum).name})"), err
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, 9)
        proc.communicate()


@pytest.mark.parametrize("fmt", [".mp4", ".gif"])
@pytest.mark.parametrize("error", [RuntimeError("a frame failed"), KeyboardInterrupt()], ids=["error", "Ctrl-C"])
def test_a_video_that_fails_or_is_interrupted_midway_leaves_nothing(recording, tmp_path, monkeypatch, fmt, error):
    import psutil

    real = video_frames.FrameRenderer.frame
    calls = {"n": 0}

    def frame(self, i):
        calls["n"] += 1
        if calls["n"] == 5:
            raise error
        return real(self, i)

    monkeypatch.setattr(video_frames.FrameRenderer, "frame", frame)
    before = psutil.Process().children()
    with pytest.raises(type(error)):
        video.write_video(load_recording(recording), tmp_path / f"v{fmt}", speed=1, fps=10, progress=False)
    assert files(tmp_path) == []
    left = [p for p in psutil.Process().children() if p not in before]
    assert alive(left) == [], [(p.status(), p.ppid(), p.cmdline()[-3:]) for p in left]
    # not even a zombie: the encoder was waited for before its temporary file went, so it cannot
    # create the file again after it is removed (a race seen once under load in CI)
    assert left == [], [(p.status(), p.ppid()) for p in left]


def test_the_longest_video_speed_is_the_longest_trial():
    from robot.scenario_schema import MAX_DURATION_S
    from scenarios import MAX_SPEED

    assert MAX_SPEED == MAX_DURATION_S


@pytest.mark.skipif(not video.ffmpeg_available(), reason="needs imageio's ffmpeg")
def test_an_interrupt_inside_the_encoder_pipe_waits_for_the_killed_encoder(recording, tmp_path, monkeypatch):
    """Ctrl-C while a frame is written to ffmpeg's pipe: imageio-ffmpeg kills the encoder without
    waiting; write_video waits for it before the temporary file goes (no zombie is left)."""
    import psutil

    class Pipe:
        def __init__(self, pipe):
            self.pipe, self.n = pipe, 0

        def write(self, data):
            self.n += 1
            if self.n == 5:
                raise KeyboardInterrupt
            return self.pipe.write(data)

        def __getattr__(self, name):
            return getattr(self.pipe, name)

    class Encoder(subprocess.Popen):
        def __init__(self, *args, **kwargs):
            super().__init__(*args, **kwargs)
            self.stdin = Pipe(self.stdin)

    before = psutil.Process().children()
    monkeypatch.setattr(subprocess, "Popen", Encoder)
    with pytest.raises(KeyboardInterrupt):
        video.write_video(load_recording(recording), tmp_path / "v.mp4", speed=1, fps=10, progress=False)
    monkeypatch.undo()
    assert files(tmp_path) == []
    left = [p for p in psutil.Process().children() if p not in before]
    assert left == [], [(p.status(), p.ppid()) for p in left]

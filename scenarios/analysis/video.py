"""Trial videos from a recording (matplotlib Agg frames, written through imageio).

    write_video(load_recording("trial.npz"), "trial.mp4", speed=10.0, fps=5)

Each frame shows the overhead view (the arena's walls, its obstacles and resources, the
robot's trail and heading), the E and Ep gauges, the action that took effect and the GPi
output of every channel, at the recording's cycle nearest before the frame's time. Frame
``k`` shows trial time ``k * speed / fps`` (``frame_count`` frames in all); the frames are
`scenarios.analysis.video_frames`'s. A command line's ``--video``, ``--speed`` and ``--fps``
are checked here before anything runs (`check_video_request`, `check_video_frames`).

MP4 (H.264) needs imageio's ffmpeg plugin (``pip install ".[video]"``); without it, or for a
``.gif`` path, the video is a GIF (an ``.mp4`` path then becomes ``.gif``, said on stderr).
The module imports no simulator: a saved recording is all it needs.
"""

from __future__ import annotations

import contextlib
import math
import subprocess
import sys
from collections.abc import Callable, Mapping
from pathlib import Path

import numpy as np
from tqdm import tqdm

from .. import DEFAULT_FPS, DEFAULT_SPEED, MAX_FPS, MAX_FRAMES, MAX_SPEED  # speed-up and frame rate: defaults, bounds
from ..core.checks import check_integer, check_number
from ..store.files import atomic_path
from .video_frames import FrameRenderer, with_camera_strip

#: Video suffixes and their format.
FORMATS = {".mp4": "mp4", ".gif": "gif"}


def frame_count(duration_s: float, speed: float = DEFAULT_SPEED, fps: float = DEFAULT_FPS) -> int:
    """Frames of a recording whose last cycle is at ``duration_s``: frame k at k * speed / fps <= duration_s."""
    return int(math.floor(max(duration_s, 0.0) * fps / speed + 1e-9)) + 1


def ffmpeg_available() -> bool:
    """Can imageio write MP4 (its ffmpeg plugin and an ffmpeg binary are there)?"""
    try:
        import imageio_ffmpeg  # noqa: PLC0415  (optional dependency)

        imageio_ffmpeg.get_ffmpeg_exe()
    except (ImportError, RuntimeError, OSError):
        return False
    return True


def video_format(path: str | Path) -> str:
    """The format of ``path`` from its suffix; ValueError naming the allowed suffixes otherwise."""
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise ValueError(f"{path}: a video must end in {' or '.join(FORMATS)} (got {suffix or 'no suffix'!r})")
    return FORMATS[suffix]


def check_video_options(speed: float, fps: int) -> None:
    """ValueError naming the option unless 0 < speed <= MAX_SPEED (finite) and 1 <= fps <= MAX_FPS
    (the checks of the ``--speed`` and ``--fps`` flags, `scenarios.options`)."""
    check_number(speed, "--speed", 0.0, MAX_SPEED, above=True)
    check_integer(fps, "--fps", 1, MAX_FPS)


def check_video_frames(duration_s: float, speed: float, fps: int) -> None:
    """ValueError naming the flags unless a video of ``duration_s`` of trial has at most
    `scenarios.MAX_FRAMES` frames (`frame_count`, counted without building the number)."""
    frames = max(duration_s, 0.0) * fps / speed
    if not frames < MAX_FRAMES:  # frame_count is frames + 1
        shown = f"{frame_count(duration_s, speed, fps)}" if math.isfinite(frames) else "too many"
        raise ValueError(
            f"--speed, --fps: a video of {duration_s:g} s of trial at {fps} frames per {speed:g} s "
            f"would be {shown} frames, more than {MAX_FRAMES}: raise --speed or lower --fps"
        )


def check_video_request(path: str | Path | None, speed: float, fps: int) -> None:
    """A command line's ``--video PATH --speed S --fps F`` (nothing when ``path`` is None):
    ValueError naming the flag and the allowed values."""
    if path is None:
        return
    try:
        video_format(path)
    except ValueError as err:
        raise ValueError(f"--video: {str(err)[-300:]}") from None
    check_video_options(speed, fps)


def _encoder_of(writer) -> subprocess.Popen | None:
    """The ffmpeg process behind an imageio FFMPEG writer, or None (a GIF writer, or none started).

    imageio-ffmpeg (0.8, pinned) keeps it as the local ``p`` of the writer's frame generator, read
    while the generator runs. An interrupt that lands inside the generator makes it kill ffmpeg
    without waiting; an encoder still creating its output could then recreate the temporary file
    after it is removed, so `write_video` waits for it first."""
    generator = getattr(writer, "_write_gen", None)
    frame = getattr(generator, "gi_frame", None)
    process = frame.f_locals.get("p") if frame is not None else None
    return process if isinstance(process, subprocess.Popen) else None


def _wait_for(encoder: subprocess.Popen | None) -> None:
    """Wait (at most 10 s) for a stopped encoder to end, and kill it if it does not."""
    if encoder is None:
        return
    try:
        encoder.wait(timeout=10)
    except subprocess.TimeoutExpired:
        encoder.kill()
        encoder.wait()


def write_video(
    rec: Mapping,
    path: str | Path,
    speed: float = DEFAULT_SPEED,
    fps: int = DEFAULT_FPS,
    title: str = "",
    progress: bool = True,
    camera: Callable[[int], np.ndarray | None] | None = None,
) -> Path:
    """Write the video of recording ``rec`` to ``path`` (.mp4 or .gif) and return the path
    written: ``path``, or ``path`` with ``.gif`` when MP4 is asked for and ffmpeg is absent.
    ``speed`` trial seconds per video second, ``fps`` frames per second; a tqdm bar on stderr
    unless ``progress`` is False. ``camera`` (optional) maps a recorded cycle to the robot's
    camera image then (or None): each frame gets a camera strip below (`with_camera_strip`).
    The file appears whole or not at all: an error or an interrupt (Ctrl-C, or SIGTERM through
    `scenarios.cli.run`) stops the encoder and removes the temporary file."""
    import imageio.v2 as imageio  # noqa: PLC0415  (optional dependency, needed only here)

    check_video_options(speed, fps)
    path = Path(path)
    fmt = video_format(path)
    if fmt == "mp4" and not ffmpeg_available():
        path = path.with_suffix(".gif")
        fmt = "gif"
        print(f"note: imageio's ffmpeg plugin is missing: writing a GIF, {path}", file=sys.stderr)
    time_s = np.asarray(rec["time_s"])
    if len(time_s) == 0:
        raise ValueError("the recording holds no cycle: no video")
    check_video_frames(float(time_s[-1]), speed, fps)
    n = frame_count(float(time_s[-1]), speed, fps)
    step = speed / fps
    renderer = FrameRenderer(rec, title)
    try:
        with atomic_path(path) as tmp:
            if fmt == "mp4":
                writer = imageio.get_writer(
                    tmp,
                    format="FFMPEG",
                    mode="I",
                    fps=fps,
                    codec="libx264",
                    macro_block_size=16,
                    quality=7,
                    ffmpeg_log_level="error",
                    output_params=["-preset", "ultrafast"],
                )
            else:
                writer = imageio.get_writer(tmp, format="GIF", mode="I", duration=1000.0 / fps, loop=0)
            encoder = None
            try:
                with tqdm(
                    total=n, desc=f"video {path.name}", unit="frame", disable=not progress, file=sys.stderr
                ) as bar:
                    for k in range(n):
                        row = renderer.row_at(k * step)
                        image = renderer.frame(row)
                        writer.append_data(image if camera is None else with_camera_strip(image, camera(row)))
                        encoder = encoder or _encoder_of(writer)  # started by the first frame
                        bar.update()
            except BaseException:
                # imageio's own ``with writer`` does not close it on an error: ffmpeg would go on
                # writing the temporary file (removed below, or left if the process ends first)
                # until the writer is collected. Close it now, without hiding the first error.
                with contextlib.suppress(Exception):
                    writer.close()
                _wait_for(encoder)
                raise
            writer.close()
    finally:
        renderer.close()
    return path

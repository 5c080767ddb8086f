"""Off-screen frame dumps of a scenario at the robot's start pose.

    python -m scenarios.render scenarios/layouts/4E1Ep.yaml --seed 3 --out frames/
    python -m scenarios.render 4E1Ep --seed 3 --video trial.mp4 [--duration 60 --speed 10 --fps 5]

writes ``camera_00000.png`` (the sensor image, enlarged), ``camera_hires_00000.png`` (a
larger render from the same pose, for figures) and ``overhead_00000.png`` (walls,
resources, robot, heading and field of view). ``render_frames`` does the same from code.
The whole scenario is checked first, ``selector:`` and ``selection:`` included, and the
output folder too: a bad file or folder is one line and exit 2, with nothing written.
Trials write frame sequences with ``--frames`` (see ``scenarios.survival``).
"""

from __future__ import annotations

import argparse
import tempfile
from collections.abc import Sequence
from pathlib import Path

from robot.body import Body, BodyParams
from robot.frames import FrameWriter
from robot.scenario import Scenario
from robot.scenario_files import load_scenario

from .analysis.video import check_video_frames, check_video_request, write_video
from .cli import ArgumentParser, OutputError, UsageError, check_output, run, shorten
from .core.checks import scenario_file
from .core.seeding import streams
from .cycle.settings import validate_scenario
from .cycle.trial import TrialConfig, run_trial
from .options import add_duration, add_fps, add_out, add_seed, add_speed
from .store.recorder import load_recording


def render_frames(
    scenario: Scenario, seed: int, out_dir: str | Path, hires: tuple[int, int] = (640, 128)
) -> list[Path]:
    """Build the world of ``scenario`` for ``seed`` and dump its frames into ``out_dir``."""
    layout = scenario.layout(streams(seed).layout)
    # walls drawn for the figure; trials hide them from the camera (robot/world.py)
    params = BodyParams(render_walls=True)
    with Body(scenario, layout, params) as body:
        writer = FrameWriter(out_dir, scenario, layout, hfov_deg=params.senses.camera.hfov_deg)
        pose = body.robot.camera_pose()
        sensor = body.senses.camera.render(*pose)
        still = body.senses.still(*pose, width=hires[0], height=hires[1])
        return writer.write(sensor, body.robot.pose(), extra=[("camera_hires", still)])


def parse_size(text: str) -> tuple[int, int]:
    """``--hires WIDTHxHEIGHT`` (an argparse type): width in [8, 4096], height in [2, 4096]."""
    try:
        w, h = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT such as 640x128 (got {shorten(repr(text))})") from None
    if not (8 <= w <= 4096 and 2 <= h <= 4096):
        raise argparse.ArgumentTypeError(
            f"width must lie in [8, 4096] and height in [2, 4096] (got {shorten(repr(text))})"
        )
    return w, h


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.render", description=__doc__.splitlines()[0])
    parser.add_argument("scenario", help="scenario YAML file")
    add_seed(parser, "layout seed (default 0)")
    add_out(parser, "output folder (created) for the start pose's frames")
    parser.add_argument(
        "--hires", type=parse_size, default="640x128", metavar="WxH", help="size of the figure render (default 640x128)"
    )
    parser.add_argument(
        "--video",
        default=None,
        metavar="PATH",
        help="also run the scenario's trial (model NA) from this layout and write its video (.mp4/.gif)",
    )
    add_duration(parser, 60.0, "s of trial for --video (default 60)")
    add_speed(parser)
    add_fps(parser)
    args = parser.parse_args(argv)
    if args.out is None and args.video is None:
        raise UsageError("give --out FOLDER (the start pose's frames), --video PATH (a trial's video) or both")
    hires = args.hires
    check_output(args.video, "--video")
    try:
        check_video_request(args.video, args.speed, args.fps)
        if args.video is not None:
            check_video_frames(args.duration, args.speed, args.fps)
    except ValueError as err:
        raise UsageError(str(err)) from None
    scenario = load_scenario(scenario_file(args.scenario))  # validated before anything is written
    validate_scenario(scenario)
    paths = []
    if args.out is not None:
        try:
            paths += render_frames(scenario, args.seed, args.out, hires)
        except OSError as err:
            raise OutputError(
                f"cannot write the frames into {shorten(args.out, 200)} ({shorten(err.strerror or err)})"
            ) from None
    if args.video is not None:
        with tempfile.TemporaryDirectory(prefix="render-") as scratch:
            record = Path(scratch) / "trial.npz"
            run_trial(TrialConfig(scenario, seed=args.seed, duration_s=args.duration, record=record))
            try:
                paths.append(
                    write_video(
                        load_recording(record),
                        args.video,
                        speed=args.speed,
                        fps=args.fps,
                        title=f"{scenario.name}, seed {args.seed}",
                    )
                )
            except OSError as err:
                raise OutputError(
                    f"cannot write the video {shorten(args.video, 200)} ({shorten(err.strerror or err)})"
                ) from None
    for path in paths:
        print(path)
    return 0


if __name__ == "__main__":
    run(main)

"""One survival trial of the minimal survival task (Coninx et al. §2.2).

    python -m scenarios.survival --scenario scenarios/layouts/4E1Ep.yaml --seed 3 \\
        [--adaptive] [--selector cbg|gpr|wta|ite] [--duration 1800] [--record trial.npz] \\
        [--frames DIR] [--frame-every 10] [--figure trial.png] [--video trial.mp4 [--speed 10] [--fps 5] [--camera-strip]] \\
        [--disable ReloadE] [--body dynamic|kinematic] [--json]

Stops at E = 0 or at the duration. ``--json`` prints one JSON object (survived,
survival_time_s, ep_consumption_rate, action_share, seed, adaptive, scenario, the
parameters, ...); the same seed gives the same object apart from the ``wall_*`` fields.

Every output path is checked before the trial runs; a file that still cannot be written
at the end does not lose the result: it is printed, then ``error: cannot write ...``
(exit 1).
"""

from __future__ import annotations

import json
import tempfile
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

from robot.scenario_files import load_scenario
from selection import ACTIONS

from .analysis.figures import FIGURE_SUFFIXES, time_course
from .analysis.video import check_video_frames, check_video_request, write_video
from .cli import ArgumentParser, OutputError, UsageError, check_output, check_parameters, run, shorten
from .core.checks import scenario_file
from .cycle.settings import scenario_channels, validate_scenario
from .cycle.trial import TrialConfig, run_trial
from .cycle.trial_result import RecordWriteError
from .flags import check_selector_flags
from .options import add_body, add_duration, add_fps, add_integer, add_seed, add_speed
from .store.recorder import RECORDING_SUFFIXES, load_recording

#: Most decision cycles between two dumped frames (``--frame-every``): a day of trial.
MAX_FRAME_EVERY = 864_000


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.survival", description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", required=True, help="scenario YAML file")
    add_seed(parser, "environment seed (layout and behaviour noise; default 0)")
    parser.add_argument("--adaptive", action="store_true", help="model A: rho adapts (default: model NA)")
    parser.add_argument(
        "--selector",
        default=None,
        metavar="NAME|MODULE:CLASS",
        help="default: the scenario's selector:, else cbg; or a plug-in package.module:ClassName",
    )
    add_duration(parser, None, "s (default: the scenario's)")
    parser.add_argument("--record", default=None, help="save every cycle's signals to this .npz")
    parser.add_argument("--frames", default=None, help="dump camera and overhead PNGs into this folder")
    add_integer(parser, "--frame-every", 1, MAX_FRAME_EVERY, 1, "decision cycles between frames (default 1)")
    parser.add_argument("--figure", default=None, help="time-course figure, .png, .pdf or .svg (needs no --record)")
    parser.add_argument("--video", default=None, help="video of the trial, .mp4 or .gif (needs no --record)")
    add_speed(parser)
    add_fps(parser)
    parser.add_argument(
        "--camera-strip",
        action="store_true",
        help="with --video: the robot's camera under each frame (dumps camera frames to a temp folder, "
        "or uses --frames)",
    )
    parser.add_argument(
        "--disable",
        action="append",
        default=[],
        metavar="ACTION",
        help=f"force a channel off (repeatable): {', '.join(ACTIONS)}, or a channel of the scenario's table",
    )
    parser.add_argument(
        "--parameters",
        default=None,
        metavar="PRESET|FILE",
        help="parameter set under the scenario's own overrides (a preset name or a YAML file)",
    )
    add_body(parser)
    parser.add_argument("--json", action="store_true", help="print one JSON object")
    args = parser.parse_args(argv)
    check_parameters(args.parameters)
    check_selector_flags([args.selector])
    # every output is checked before anything is simulated
    check_output(args.record, "--record", suffixes=RECORDING_SUFFIXES)
    check_output(args.figure, "--figure", suffixes=FIGURE_SUFFIXES)
    try:
        check_video_request(args.video, args.speed, args.fps)
    except ValueError as err:
        raise UsageError(str(err)) from None
    check_output(args.video, "--video")
    check_output(args.frames, "--frames", folder=True)
    scenario = load_scenario(scenario_file(args.scenario))
    validate_scenario(scenario)
    names = scenario_channels(scenario).names  # the scenario's own table may have other channels
    for action in args.disable:
        if action not in names:
            raise UsageError(f"--disable: unknown action {shorten(repr(action))}; allowed: {', '.join(names)}")
    if args.video:
        try:
            check_video_frames(scenario.duration_s if args.duration is None else args.duration, args.speed, args.fps)
        except ValueError as err:
            raise UsageError(str(err)) from None

    with tempfile.TemporaryDirectory(prefix="survival-") as scratch:
        record = args.record
        if (args.figure or args.video) and not record:
            record = Path(scratch) / "trial.npz"
        frames, frame_every = args.frames, args.frame_every
        if args.video and args.camera_strip and frames is None:  # one camera image per video frame
            frames = Path(scratch) / "frames"
            frame_every = None
        cfg = TrialConfig(
            scenario,
            seed=args.seed,
            adaptive=args.adaptive,
            selector=args.selector,
            duration_s=args.duration,
            disabled=tuple(args.disable),
            record=record,
            frames=frames,
            frame_every=frame_every or 1,
            parameters=args.parameters,
            drive=args.body,
        )
        if frame_every is None:
            frame_every = max(1, int(round(args.speed / args.fps / cfg.settings.body.clocks.decision_dt)))
            cfg = replace(cfg, frame_every=frame_every)
        failures = []  # files that could not be written once the result was computed
        recording = None
        try:
            result = run_trial(cfg).to_record()
        except RecordWriteError as err:
            result, recording = err.result.to_record(), err.recording
            failures.append(str(err))
        except OSError as err:
            if args.frames is None:
                raise
            raise OutputError(
                f"cannot write the frames into {shorten(args.frames, 200)} ({shorten(err.strerror or err)})"
            ) from None
        title = f"{scenario.name}, seed {args.seed}, {result['selector'].upper()} {'A' if args.adaptive else 'NA'}"
        if (args.figure or args.video) and recording is None:
            try:
                recording = load_recording(record)
            except OSError as err:
                failures.append(
                    f"cannot read back the recording {shorten(record, 200)} ({shorten(err.strerror or err)})"
                )
        if args.figure and recording is not None:
            try:
                time_course(recording, args.figure, title)
            except OSError as err:
                failures.append(f"cannot write the figure {shorten(args.figure, 200)} ({shorten(err.strerror or err)})")
        if args.video and recording is not None:
            try:
                camera = None
                if args.camera_strip:
                    import imageio.v2 as imageio  # noqa: PLC0415  (optional dependency: the "video" extra)

                    def camera(row, folder=Path(frames), every=frame_every):
                        png = folder / f"camera_{row // every:05d}.png"
                        return imageio.imread(png) if png.is_file() else None

                write_video(recording, args.video, speed=args.speed, fps=args.fps, title=title, camera=camera)
            except OSError as err:
                failures.append(f"cannot write the video {shorten(args.video, 200)} ({shorten(err.strerror or err)})")
    if args.json:
        print(json.dumps(result))
    else:
        fate = "survived" if result["survived"] else "ran out of energy"
        print(
            f"{scenario.name}, seed {args.seed}, {result['selector']} {'A' if args.adaptive else 'NA'}: {fate} at "
            f"{result['survival_time_s']:.1f} s; C_Ep = {result['ep_consumption_rate']:.5f} Ep/s; "
            f"real-time factor {result['wall_rtf']:.0f}"
        )
        shares = ", ".join(f"{k} {v:.1%}" for k, v in result["action_share"].items() if v > 0)
        print(f"  time share: {shares}")
        if result.get("stall_share") is not None:  # the kinematic drive
            print(f"  kinematic drive: a move was refused (a stall) in {result['stall_share']:.1%} of the cycles")
    if failures:
        raise OutputError("; ".join(failures))
    return 0


if __name__ == "__main__":
    run(main)

"""python -m scenarios.figures RECORDING.npz [--out trial.png] [--video trial.mp4]: a recorded
trial's time course and its video, re-rendered without re-simulating (`scenarios.analysis.figures`)."""

from __future__ import annotations

import zipfile
import zlib

from .analysis.figures import FIGURE_SUFFIXES, check_recording, time_course
from .analysis.video import check_video_frames, check_video_request, write_video
from .cli import ArgumentParser, UsageError, check_output, run, shorten
from .options import add_fps, add_out, add_speed
from .store.recorder import load_recording


def main(argv=None) -> int:
    """python -m scenarios.figures RECORDING.npz [--out trial.png] [--video trial.mp4 [--speed 10] [--fps 5]]:
    a recording's time course and/or its video (at least one of --out and --video).

    A file that is not a readable trial recording (empty, truncated, garbage, missing
    arrays) is one line and exit 2, and nothing is written."""
    parser = ArgumentParser(prog="python -m scenarios.figures", description="time course or video of a recorded trial")
    parser.add_argument("recording")
    add_out(parser, "time-course PNG", folder=False)
    parser.add_argument("--video", default=None, help="video of the trial (.mp4, or .gif)")
    add_speed(parser)
    add_fps(parser)
    args = parser.parse_args(argv)
    if args.out is None and args.video is None:
        raise UsageError("give --out PNG, --video MP4 or both")
    check_output(args.out, "--out", suffixes=FIGURE_SUFFIXES)
    try:
        check_video_request(args.video, args.speed, args.fps)
    except ValueError as err:
        raise UsageError(str(err)) from None
    check_output(args.video, "--video")
    source = shorten(args.recording, 200)
    try:
        rec = check_recording(load_recording(args.recording), source)
        if len(rec["time_s"]) == 0:
            raise ValueError(f"{source}: not a trial recording (no cycles)")
    except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error) as err:
        text = (
            str(err)
            if str(err).startswith(source)
            else (f"{source}: not a trial recording ({type(err).__name__}: {shorten(err)})")
        )
        raise UsageError(text) from None
    if args.video is not None:
        try:
            check_video_frames(float(rec["time_s"][-1]), args.speed, args.fps)
        except ValueError as err:
            raise UsageError(str(err)) from None
    meta = rec["meta"]
    title = (
        f"{shorten(meta.get('scenario'), 60)}, seed {shorten(meta.get('seed'), 20)}, "
        f"{shorten(meta.get('selector'), 20).upper()} {'A' if meta.get('adaptive') else 'NA'}"
    )
    if args.out is not None:
        print(time_course(rec, args.out, title))
    if args.video is not None:
        print(write_video(rec, args.video, speed=args.speed, fps=args.fps, title=title))
    return 0


if __name__ == "__main__":
    run(main)

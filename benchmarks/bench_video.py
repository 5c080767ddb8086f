"""Cost of a trial's video against the trial itself, both measured in one run.

    python benchmarks/bench_video.py [--seconds 120] [--speed 10] [--fps 5] [--repeat 2]

- trial: `scenarios.cycle.trial.run_trial` (1E1Ep, seed 1, model NA, CBG) recording to a .npz;
- video: `scenarios.analysis.video.write_video` of that recording (MP4 through imageio-ffmpeg, or
  GIF when it is absent), at the given speed-up and frame rate (the defaults of
  ``--video``), without the progress bar.

Each is run ``--repeat`` times, interleaved, and the fastest of each is reported (the
machine is shared). The target (issue 12) is video time <= trial time at the default
frame rate.
"""

from __future__ import annotations

import argparse
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robot.scenario_files import load_scenario  # noqa: E402
from scenarios import DEFAULT_FPS, DEFAULT_SPEED, LAYOUTS  # noqa: E402
from scenarios.analysis.video import ffmpeg_available, frame_count, write_video  # noqa: E402
from scenarios.cycle.trial import TrialConfig, run_trial  # noqa: E402
from scenarios.store.recorder import load_recording  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=120.0, help="simulated trial duration (s)")
    parser.add_argument("--speed", type=float, default=DEFAULT_SPEED)
    parser.add_argument("--fps", type=int, default=DEFAULT_FPS)
    parser.add_argument("--repeat", type=int, default=2)
    args = parser.parse_args()
    scenario = load_scenario(LAYOUTS / "1E1Ep.yaml")
    suffix = ".mp4" if ffmpeg_available() else ".gif"
    trial_s, video_s = [], []
    with tempfile.TemporaryDirectory() as tmp:
        record = Path(tmp) / "trial.npz"
        for _ in range(args.repeat):
            start = time.perf_counter()
            run_trial(TrialConfig(scenario, seed=1, duration_s=args.seconds, record=record))
            trial_s.append(time.perf_counter() - start)
            start = time.perf_counter()
            rec = load_recording(record)
            out = write_video(rec, Path(tmp) / f"trial{suffix}", speed=args.speed, fps=args.fps, progress=False)
            video_s.append(time.perf_counter() - start)
        frames = frame_count(float(rec["time_s"][-1]), args.speed, args.fps)
        size = out.stat().st_size
    t, v = min(trial_s), min(video_s)
    print(f"{args.seconds:g} s trial (1E1Ep, seed 1, CBG NA): trial {t:.2f} s wall")
    print(
        f"video ({suffix[1:]}, {args.speed:g}x, {args.fps} fps, {frames} frames, {size / 1e6:.2f} MB): "
        f"{v:.2f} s wall ({1e3 * v / frames:.1f} ms/frame)"
    )
    print(f"video / trial = {v / t:.2f} ({'within' if v <= t else 'OVER'} the target <= 1)")


if __name__ == "__main__":
    main()

"""The mind and the loop's Python alone: a real trial's percepts replayed through `Trial.step`.

    python benchmarks/bench_mind.py [--seconds 300] [--repeat 7] [--baseline REV] [--json]

One 4E1Ep survival trial (seed 1, model A, CBG) is run once with the real body, and every
cycle's `Percept` and pose is kept. The replay then drives a fresh agent and recorder with the
same seed through the real `scenarios.cycle.loop.Trial.step`, with a `ReplayBody` in place of the
body: ``perceive`` hands back the recorded percept, ``pose`` the recorded pose, ``drive``
does nothing, ``live`` steps a real `robot.metabolism.Metabolism`. So each replayed cycle
costs exactly the non-body work of a trial cycle (saliences, the selector, arbitration,
behaviours, recorder, motivation, metabolism, stop conditions and the step's own Python),
without physics, render, vision or rays and without their noise. The agent sees the same
percepts and draws the same random numbers, so the replay's recording must equal the trial's
bit for bit: the benchmark checks it (and refuses to report a figure otherwise).

Printed: µs per replayed cycle, the best and the median of ``--repeat`` replays.

``--baseline REV`` also replays the same percepts through the code of git revision REV
(exported with ``git archive`` into a temporary folder; this script's ``--worker`` runs in a
subprocess with that folder first on its path), interleaved
with the current code, and prints the ratio current / baseline measured in this one run;
the baseline's recording is compared with the current one too (digests).

Measured on the shared 2-core machine, ``--seconds 300 --repeat 7 --baseline 91b8dd8``
(91b8dd8: before issue 10's mind fast paths): see docs/speed.md.
"""

from __future__ import annotations

import argparse
import hashlib
import json
import os
import pickle
import statistics
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if __name__ == "__main__" and "--worker" not in sys.argv:
    sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

CASE = ("4E1Ep.yaml", 1)  # layout, seed; model A, CBG


class ReplayBody:
    """What `Trial.step` needs of a body, replaying recorded percepts and poses."""

    def __init__(self, frames, params, metabolism):
        self._frames, self.params, self.metabolism = frames, params, metabolism
        self._i = -1

    def perceive(self):
        self._i += 1
        return self._frames[self._i][0]

    @property
    def pose(self):
        return self._frames[self._i][1]

    @property
    def alive(self) -> bool:
        return self.metabolism.alive

    def drive(self, v: float, omega: float) -> None:
        pass

    def live(self, activity) -> None:
        self.metabolism.step(self.params.clocks.decision_dt, activity)


def _config(seconds: float):
    from robot.scenario_files import load_scenario
    from scenarios import LAYOUTS
    from scenarios.cycle.trial import TrialConfig

    layout, seed = CASE
    return TrialConfig(load_scenario(LAYOUTS / layout), seed=seed, adaptive=True, duration_s=seconds)


def capture(seconds: float):
    """Run the real trial; return its (percept, pose) per cycle, its start state and its recording."""
    from robot.body import Body
    from scenarios.cycle.trial import execute

    frames = []
    original = Body.perceive

    def perceive(self):
        percept = original(self)
        frames.append((percept, self.pose))
        return percept

    Body.perceive = perceive
    try:
        run = execute(_config(seconds))
    finally:
        Body.perceive = original
    return frames, dict(run.result.start), run.recorder.arrays()


def build(frames, start, seconds: float):
    """A fresh trial (agent, recorder, stops) as `scenarios.cycle.trial.execute` builds it, on a ReplayBody."""
    from robot.metabolism import Metabolism
    from scenarios.core.seeding import streams
    from scenarios.cycle.agent import Agent
    from scenarios.cycle.loop import Duration, EnergyOut, Trial
    from scenarios.store.recorder import Recorder

    cfg = _config(seconds)
    settings = cfg.settings
    rng = streams(cfg.seed)
    settings.scenario.layout(rng.layout)
    length = Duration.of(settings.duration_s, settings.body.clocks.decision_dt)
    agent = Agent.of(settings, rng.behaviour, cfg.adaptive)
    recorder = Recorder(length.cycles, settings.channels.names)
    body = ReplayBody(frames, settings.body, Metabolism(settings.scenario.metabolism, start["E"], start["Ep"]))
    return Trial(body, agent, recorder, (length, EnergyOut())), recorder


def replay(frames, start, seconds: float) -> tuple[float, dict]:
    """One timed replay: (µs per cycle, recording)."""
    trial, recorder = build(frames, start, seconds)
    n = len(frames)
    step = trial.step
    t = time.perf_counter()
    for _ in range(n):
        step()
    elapsed = time.perf_counter() - t
    return elapsed / n * 1e6, recorder.arrays()


def digest(arrays: dict) -> str:
    h = hashlib.sha256()
    for k in sorted(arrays):
        a = np.ascontiguousarray(arrays[k])
        h.update(k.encode() + str(a.dtype).encode() + str(a.shape).encode() + a.tobytes())
    return h.hexdigest()


def worker(path: str, seconds: float, repeat: int) -> int:
    """In a subprocess (the baseline's code on sys.path): replay the pickled percepts."""
    with open(path, "rb") as fh:
        frames, start = pickle.load(fh)
    replay(frames[:50], start, seconds)  # warm: numba cache, first calls
    times, arrays = [], None
    for _ in range(repeat):
        us, arrays = replay(frames, start, seconds)
        times.append(us)
    print(json.dumps({"us": times, "digest": digest(arrays)}))
    return 0


def export(rev: str, into: Path) -> Path:
    archive = into / "baseline.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "--format=tar", "-o", str(archive), rev], check=True)
    tree = into / "tree"
    with tarfile.open(archive) as tar:
        tar.extractall(tree, filter="data")
    return tree


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated seconds of the captured trial")
    parser.add_argument("--repeat", type=int, default=7)
    parser.add_argument("--baseline", metavar="REV", help="also replay through git revision REV, interleaved")
    parser.add_argument("--json", action="store_true")
    parser.add_argument("--worker", nargs=1, help=argparse.SUPPRESS)
    args = parser.parse_args()
    if args.worker:
        return worker(args.worker[0], args.seconds, args.repeat)
    frames, start, recorded = capture(args.seconds)
    replay(frames[:50], start, args.seconds)  # warm
    current, baseline, base_digest = [], [], None
    with tempfile.TemporaryDirectory() as tmp:
        tree = None
        if args.baseline:
            tree = export(args.baseline, Path(tmp))
            with open(Path(tmp) / "frames.pkl", "wb") as fh:
                pickle.dump((frames, start), fh)
        for _ in range(args.repeat):
            us, arrays = replay(frames, start, args.seconds)
            if digest(arrays) != digest(recorded):
                print("the replay's recording differs from the trial's: no figure", file=sys.stderr)
                return 1
            current.append(us)
            if tree is not None:
                out = subprocess.run(
                    [
                        sys.executable,
                        __file__,
                        "--worker",
                        str(Path(tmp) / "frames.pkl"),
                        "--seconds",
                        str(args.seconds),
                        "--repeat",
                        "1",
                    ],
                    cwd=tree,
                    env={**os.environ, "PYTHONPATH": str(tree)},
                    check=True,
                    capture_output=True,
                    text=True,
                )
                got = json.loads(out.stdout)
                baseline += got["us"]
                base_digest = got["digest"]
    same = None if base_digest is None else base_digest == digest(recorded)
    result = {
        "cycles": len(frames),
        "repeat": args.repeat,
        "current_us": current,
        "baseline": args.baseline,
        "baseline_us": baseline or None,
        "baseline_recording_equal": same,
    }
    if args.json:
        print(json.dumps(result, indent=1))
        return 0
    layout, seed = CASE
    print(
        f"mind + loop without the body: {layout[:-5]} seed {seed}, model A, CBG, {len(frames)} replayed cycles; "
        f"best / median of {args.repeat}"
    )
    print(
        f"  current              {min(current):7.2f} µs per cycle  (median {statistics.median(current):.2f})"
        "  recording = the trial's"
    )
    if baseline:
        print(
            f"  baseline {args.baseline:<11} {min(baseline):7.2f} µs per cycle  (median "
            f"{statistics.median(baseline):.2f})  recording {'=' if same else '!='} the current one"
        )
        print(
            f"  current / baseline   {min(current) / min(baseline):.3f}  (medians "
            f"{statistics.median(current) / statistics.median(baseline):.3f})"
        )
    return 0 if same in (None, True) else 1


if __name__ == "__main__":
    sys.exit(main())

"""Where a decision cycle's time goes: physics, render, vision, rays, the rest of perceive,
and the mind with the loop's Python, measured in one run on whole trials.

    python benchmarks/bench_cycle.py [--seconds 300] [--repeat 3] [--json] [--profile] [--no-skip | --compare]
        [--drives dynamic kinematic]

Each case is one survival trial (`scenarios.cycle.trial.run_trial`, model A, CBG, a fixed seed) in
1E1Ep, 4E1Ep, 1E4Ep and a sparse arena (one E and one Ep in a 30 x 30 m arena, where the
resources are out of view most of the time). The trial itself is not touched: the body's
methods are wrapped from outside, at class level, for the duration of a run:

- physics: `robot.world.World.step` (5 physics steps of 20 ms: Bullet's for the dynamic drive,
  `robot.kinematic`'s arcs and collision queries for the kinematic one);
- perceive: `robot.senses.Senses.perceive`, and inside it
  render (`robot.camera.Camera.render`), vision (`robot.vision.BlobDetector.detect`) and
  rays (`robot.rangefinder.RangeRing.read`); "rest of perceive" is perceive minus those three
  (poses, the frustum test, building the `Percept`);
- cycle: the time between the starts of the first and the last perceive, over the cycles
  between them (world building and the result's assembly are outside);
- mind + loop: cycle minus perceive minus physics: saliences, the selector, arbitration,
  behaviours, metabolism, motivation, recorder and the loop's own Python (plus the few
  tenths of a microsecond of the two outer timers).

Skipped renders: the share of perceives that did not call the render (the frustum test of
`robot.senses` proved that no resource could appear). ``--no-skip`` turns that test off
(`Senses.frustum_skip = False`); ``--compare`` runs every case both ways, interleaved, and
prints both tables and the ratio of their cycles (a fair comparison on a noisy machine).

Every case runs with each drive model of ``--drives`` (default both, side by side in one run,
with the ratio of their cycles). Each case is run ``--repeat`` times, interleaved, and the median of each column is shown
(the machine is shared). Times are wall times (`time.perf_counter`); ``--cpu`` takes this
process's CPU time instead (`time.process_time`, about 0.3 us a reading against 0.07, so
each part reads about 0.5 us more), which other processes on the machine disturb less. ``--profile`` adds a cProfile top 20 of the mind side of one 4E1Ep
trial: own time per cycle of every function outside `robot/`, counting for the builtins
and numpy functions only their calls from outside `robot/` (cProfile's own cost inflates
small Python functions; compare rows with each other, not with the table above).
"""

from __future__ import annotations

import argparse
import cProfile
import dataclasses
import json
import pstats
import statistics
import sys
import time
from contextlib import contextmanager
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robot.body_params import DRIVE_MODELS  # noqa: E402
from robot.camera import Camera  # noqa: E402
from robot.rangefinder import RangeRing  # noqa: E402
from robot.scenario_files import load_scenario  # noqa: E402
from robot.scenario_schema import scenario_from_dict  # noqa: E402
from robot.senses import Senses  # noqa: E402
from robot.vision import BlobDetector  # noqa: E402
from robot.world import World  # noqa: E402
from scenarios import LAYOUTS  # noqa: E402
from scenarios.core.portable import relaunch_portable  # noqa: E402
from scenarios.cycle.trial import TrialConfig, run_trial  # noqa: E402

SPARSE = {
    "name": "sparse-30m",
    "arena": {"size": 30.0},
    "resources": {"random": {"E": 1, "Ep": 1}},
    "robot": {"position": "random", "yaw_deg": "random"},
}
#: case -> (scenario, seed)
CASES = {
    "1E1Ep": (LAYOUTS / "1E1Ep.yaml", 1),
    "4E1Ep": (LAYOUTS / "4E1Ep.yaml", 1),
    "1E4Ep": (LAYOUTS / "1E4Ep.yaml", 1),
    "sparse": (SPARSE, 1),
}
PARTS = ("physics", "render", "vision", "rays", "perceive_rest", "mind")
COLUMNS = ("cycle", *PARTS)


def scenario_of(spec, drive: str = "dynamic"):
    """The case's scenario with the drive model ``drive`` (`robot.body_params.DriveParams.model`)."""
    scenario = scenario_from_dict(spec, source="<bench sparse>") if isinstance(spec, dict) else load_scenario(spec)
    body = scenario.body
    return dataclasses.replace(
        scenario, body=dataclasses.replace(body, drive=dataclasses.replace(body.drive, model=drive))
    )


CLOCK = time.perf_counter


@contextmanager
def instrumented():
    """Wrap the body's methods with timers; yield the accumulators (seconds, calls)."""
    clock = CLOCK
    spent = {"physics": 0.0, "render": 0.0, "vision": 0.0, "rays": 0.0, "perceive": 0.0}
    calls = dict.fromkeys(spent, 0)
    starts: list[float] = []
    targets = {
        "physics": (World, "step"),
        "render": (Camera, "render"),
        "vision": (BlobDetector, "detect"),
        "rays": (RangeRing, "read"),
        "perceive": (Senses, "perceive"),
    }
    originals = {key: getattr(cls, name) for key, (cls, name) in targets.items()}

    def timed(key, method):
        def wrapper(*args, **kwargs):
            t = clock()
            if key == "perceive":
                starts.append(t)
            out = method(*args, **kwargs)
            spent[key] += clock() - t
            calls[key] += 1
            return out

        return wrapper

    for key, (cls, name) in targets.items():
        setattr(cls, name, timed(key, originals[key]))
    try:
        yield spent, calls, starts
    finally:
        for key, (cls, name) in targets.items():
            setattr(cls, name, originals[key])


def run_case(spec, seed: int, seconds: float, skip: bool = True, drive: str = "dynamic") -> dict[str, float]:
    """One instrumented trial: ms per cycle of each part, and the share of skipped renders."""
    scenario = scenario_of(spec, drive)
    default = Senses.frustum_skip
    Senses.frustum_skip = skip
    try:
        with instrumented() as (spent, calls, starts):
            result = run_trial(TrialConfig(scenario, seed=seed, adaptive=True, duration_s=seconds))
    finally:
        Senses.frustum_skip = default
    n = calls["perceive"]
    cycle = (starts[-1] - starts[0]) / (len(starts) - 1)
    ms = {k: v / n * 1e3 for k, v in spent.items()}
    ms["perceive_rest"] = ms["perceive"] - ms["render"] - ms["vision"] - ms["rays"]
    ms["cycle"] = cycle * 1e3
    ms["mind"] = ms["cycle"] - ms["perceive"] - ms["physics"]
    ms["skipped"] = 1.0 - calls["render"] / n
    ms["cycles"] = result.cycles
    return ms


def mind_profile(seconds: float, top: int = 20) -> list[dict]:
    """cProfile of one 4E1Ep trial, reduced to the mind side (see the module's docstring)."""
    spec, seed = CASES["4E1Ep"]
    scenario = scenario_of(spec)
    run_trial(TrialConfig(scenario, seed=seed, adaptive=True, duration_s=5.0))  # warm
    prof = cProfile.Profile()
    prof.enable()
    result = run_trial(TrialConfig(scenario, seed=seed, adaptive=True, duration_s=seconds))
    prof.disable()
    cycles = result.cycles
    stats = pstats.Stats(prof).stats
    body = str(ROOT / "robot")

    def in_body(func) -> bool:
        return func[0].startswith(body) or "pybullet" in func[2]

    rows = []
    for func, (_, nc, tt, ct, callers) in stats.items():
        if in_body(func):
            continue
        if func[0] == "~" or not func[0].startswith(str(ROOT)):  # builtins and libraries: count mind callers only
            mind = [c for caller, c in callers.items() if not in_body(caller)]
            nc, tt, ct = sum(c[1] for c in mind), sum(c[2] for c in mind), sum(c[3] for c in mind)
        if nc == 0:
            continue
        where = func[0].replace(str(ROOT) + "/", "") if func[0] != "~" else ""
        rows.append(
            {
                "function": f"{where}:{func[1]}({func[2]})" if where else func[2],
                "calls_per_cycle": nc / cycles,
                "own_us": tt / cycles * 1e6,
                "cum_us": ct / cycles * 1e6,
            }
        )
    rows.sort(key=lambda r: -r["own_us"])
    return rows[:top]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=300.0, help="simulated seconds per trial (at most)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", action="store_true", help="print the medians as JSON instead of a table")
    parser.add_argument("--profile", action="store_true", help="add a cProfile top 20 of the mind side")
    modes = parser.add_mutually_exclusive_group()
    modes.add_argument("--no-skip", action="store_true", help="render every cycle (frustum test off)")
    modes.add_argument("--compare", action="store_true", help="every case with the frustum skip on and off")
    parser.add_argument("--cpu", action="store_true", help="this process's CPU time instead of wall time")
    parser.add_argument(
        "--drives",
        nargs="+",
        default=list(DRIVE_MODELS),
        choices=DRIVE_MODELS,
        help="the drive models to run, side by side (default: both)",
    )
    args = parser.parse_args()
    relaunch_portable()  # measure what `python -m scenarios.NAME` runs (ADAPTIVE_MOTIVATION_NATIVE=1: native)
    global CLOCK
    if args.cpu:
        CLOCK = time.process_time
    skips = (True, False) if args.compare else (not args.no_skip,)
    run_trial(TrialConfig(load_scenario(LAYOUTS / "4E1Ep.yaml"), seed=1, duration_s=5.0))  # numba cache, warm-up
    drives = list(dict.fromkeys(args.drives))
    variants = [(skip, drive) for drive in drives for skip in skips]
    runs: dict[tuple[bool, str, str], list[dict]] = {(*v, name): [] for v in variants for name in CASES}
    for _ in range(args.repeat):  # interleaved: every case and variant once per round
        for name, (spec, seed) in CASES.items():
            for skip, drive in variants:
                runs[skip, drive, name].append(run_case(spec, seed, args.seconds, skip, drive))
    medians = {key: {k: statistics.median(r[k] for r in rs) for k in rs[0]} for key, rs in runs.items()}
    tables = {v: {name: medians[(*v, name)] for name in CASES} for v in variants}
    profile = mind_profile(min(args.seconds, 120.0)) if args.profile else None
    if args.json:
        print(
            json.dumps(
                {
                    "seconds": args.seconds,
                    "repeat": args.repeat,
                    "ms_per_cycle": {
                        f"{drive}_{'skip_on' if skip else 'skip_off'}": t for (skip, drive), t in tables.items()
                    },
                    "mind_profile": profile,
                },
                indent=1,
            )
        )
        return 0
    for (skip, drive), table in tables.items():
        print(
            f"{drive} drive: ms per decision cycle ({'CPU' if args.cpu else 'wall'} time), median of "
            f"{args.repeat} runs; model A, CBG, up to {args.seconds:g} simulated s per trial; frustum skip "
            f"{'on' if skip else 'off'}"
        )
        print(f"| case | cycles | {' | '.join(COLUMNS)} | senses+physics | renders skipped |")
        print("|---" * (len(COLUMNS) + 4) + "|")
        for name, r in table.items():
            bare = r["cycle"] - r["mind"]
            cols = " | ".join(f"{r[k]:.4f}" for k in COLUMNS)
            print(f"| {name} | {r['cycles']:.0f} | {cols} | {bare:.4f} | {r['skipped'] * 100:.1f} % |")
        print()
    if args.compare:
        for drive in drives:
            print(
                f"{drive}: cycle with the skip / cycle without: "
                + ", ".join(
                    f"{name} {tables[True, drive][name]['cycle'] / tables[False, drive][name]['cycle']:.3f}"
                    for name in CASES
                )
            )
    if len(drives) == 2:
        for skip in skips:
            k, d = tables[skip, "kinematic"], tables[skip, "dynamic"]
            print(
                f"kinematic cycle / dynamic cycle (frustum skip {'on' if skip else 'off'}, same run): "
                + ", ".join(f"{name} {k[name]['cycle'] / d[name]['cycle']:.3f}" for name in CASES)
                + f"; all cases {sum(k[n]['cycle'] for n in CASES) / sum(d[n]['cycle'] for n in CASES):.3f}"
            )
    if profile is not None:
        print("\nmind side, cProfile of one 4E1Ep trial (seed 1): own time per cycle, top 20")
        print("| function | calls/cycle | own us/cycle | cum us/cycle |")
        print("|---|---|---|---|")
        for row in profile:
            print(f"| {row['function']} | {row['calls_per_cycle']:.2f} | {row['own_us']:.2f} | {row['cum_us']:.2f} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

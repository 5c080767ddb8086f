"""Speed of a whole trial against the bare floor, both measured in one run.

    python benchmarks/bench_trial.py [--seconds 600] [--repeat 3]

- trial: `scenarios.cycle.trial.run_trial` (4E1Ep, seed 1, model A, CBG): senses, saliences,
  CBG, arbitration, behaviours, physics, metabolism, adaptation, recorder;
- floor: the same world, physics rate, camera and ray schedule (``Body.perceive`` every
  100 ms with a render every time, the frustum skip of `robot.senses` turned off, then one
  cycle of physics) with no selection and no behaviours: the wheel
  commands are replayed from the trial's recording. Bullet is deterministic, so the
  floor drives exactly the trial's path and renders exactly its views (a floor that
  drove a fixed curve would mostly look at empty walls and flatter the senses).

Each is run ``--repeat`` times, interleaved, and the fastest of each is reported (the
machine is shared); the ratio is trial time over floor time for the same simulated time.
The share of the trial's cycles whose render the frustum test skipped is counted on the
(untimed) recorded run.
Then the wall time of one choice-test cell from the command line (a fresh Python
process, warm numba and rho caches) is measured.
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from robot.body import Body  # noqa: E402
from robot.camera import Camera  # noqa: E402
from robot.scenario_files import load_scenario  # noqa: E402
from scenarios import LAYOUTS  # noqa: E402
from scenarios.core.seeding import streams  # noqa: E402
from scenarios.cycle.trial import TrialConfig, run_trial  # noqa: E402
from scenarios.store.recorder import load_recording  # noqa: E402

SCENARIO = LAYOUTS / "4E1Ep.yaml"


def floor(commands: np.ndarray, seed: int) -> tuple[float, np.ndarray]:
    """Replay ``commands``; return the wall time and the pose before the last physics cycle
    (where the trial's recorder read its last pose)."""
    scenario = load_scenario(SCENARIO)
    start = time.perf_counter()
    with Body(scenario, scenario.layout(streams(seed).layout)) as body:
        body.senses.frustum_skip = False  # the floor renders every cycle
        for v, omega in commands[:-1].tolist():
            body.perceive()
            body.robot.set_velocity(v, omega)
            body.world.step()
        body.perceive()
        body.robot.set_velocity(*commands[-1])
        pose = np.array(body.robot.pose())
        body.world.step()
    return time.perf_counter() - start, pose


def trial(seconds: float, seed: int, record: Path | None = None) -> tuple[float, float]:
    start = time.perf_counter()
    result = run_trial(
        TrialConfig(load_scenario(SCENARIO), seed=seed, adaptive=True, duration_s=seconds, record=record)
    )
    return time.perf_counter() - start, result.cycles * 0.1


def choice_cell_seconds() -> float:
    cmd = [sys.executable, "-m", "scenarios.choice_test", "--E", "0.4", "--Ep", "0.7", "--json"]
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)  # warm the caches
    start = time.perf_counter()
    subprocess.run(cmd, cwd=ROOT, check=True, capture_output=True)
    return time.perf_counter() - start


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=600.0)
    parser.add_argument("--seed", type=int, default=1, help="4E1Ep seed (1: model A survives the 10 minutes)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-cli", action="store_true", help="skip the choice-test cell timing")
    args = parser.parse_args()
    trial(5.0, args.seed)  # load the numba cache and warm up before timing
    renders = []
    render = Camera.render

    def counted(self, *a, **k):
        renders.append(1)
        return render(self, *a, **k)

    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "trial.npz"
        Camera.render = counted
        try:
            trial(args.seconds, args.seed, record=path)
        finally:
            Camera.render = render
        rec = load_recording(path)
    skipped = 1.0 - len(renders) / len(rec["command"])
    commands = rec["command"]
    floors, trials, simulated = [], [], None
    for _ in range(args.repeat):
        wall, simulated = trial(args.seconds, args.seed)
        trials.append(wall)
        wall, pose = floor(commands, args.seed)
        floors.append(wall)
    # the replay drove the trial's path (the pose after the last command of the trial)
    drift = float(np.hypot(*(pose[:2] - rec["pose"][-1][:2])))
    t, f = min(trials), min(floors)
    print(f"4E1Ep seed {args.seed}, model A, CBG: {simulated:.0f} simulated s per run, fastest of {args.repeat}")
    print(
        f"  bare floor   {f:7.3f} s wall  real-time factor {simulated / f:7.1f}  ({f / simulated * 100:.3f} ms per cycle)"
    )
    print(
        f"  whole trial  {t:7.3f} s wall  real-time factor {simulated / t:7.1f}  ({t / simulated * 100:.3f} ms per cycle)"
        "  (target >= 150)"
    )
    print(f"  trial / floor  {t / f:.2f}  (target <= 1.05)")
    print(f"  renders skipped by the frustum test: {skipped * 100:.1f} % of the trial's cycles")
    print(
        f"  the floor drove the trial's path: {drift * 1000:.3f} mm from the trial's last recorded pose "
        f"after {len(commands)} cycles"
    )
    if not args.no_cli:
        print(f"  choice-test cell from the command line (warm caches): {choice_cell_seconds():.2f} s  (target <= 10)")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Speed of the simulated body: world build, physics, camera, rays over 60 simulated s.

    python benchmarks/bench_world.py [--scenario scenarios/layouts/4E1Ep.yaml] [--seconds 60]

The robot drives a slow curve (so the camera sees walls and resources from changing
poses) and, every 100 ms decision cycle, the body renders the camera, runs the blob
vision, casts the 16 rays, and steps the physics for one cycle. Each part is timed
separately; the real-time factor is simulated time over wall time of the whole loop.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from robot.body import Body  # noqa: E402
from robot.scenario_files import load_scenario  # noqa: E402
from scenarios import LAYOUTS  # noqa: E402
from scenarios.core.seeding import streams  # noqa: E402


def measure(scenario_path: Path, seconds: float, seed: int) -> dict[str, float]:
    scenario = load_scenario(scenario_path)
    layout = scenario.layout(streams(seed).layout)
    t0 = time.perf_counter()
    body = Body(scenario, layout)
    build = time.perf_counter() - t0
    world, senses, robot = body.world, body.senses, body.robot
    cycles = round(seconds / world.clocks.decision_dt)
    cost = {"physics": 0.0, "camera": 0.0, "vision": 0.0, "rays": 0.0}
    clock = time.perf_counter
    start = clock()
    for i in range(cycles):
        robot.set_velocity(0.4, 0.25 if (i // 100) % 2 == 0 else -0.25)
        a = clock()
        image = senses.camera.render(*robot.camera_pose())
        b = clock()
        senses.detector.detect(image)
        c = clock()
        x, y, yaw = robot.pose()
        senses.rays.front(senses.rays.read(x, y, yaw))
        d = clock()
        world.step()
        e = clock()
        cost["camera"] += b - a
        cost["vision"] += c - b
        cost["rays"] += d - c
        cost["physics"] += e - d
    total = clock() - start
    body.close()
    per_cycle = {k: v / cycles * 1e3 for k, v in cost.items()}
    return {
        "build_ms": build * 1e3,
        "total_s": total,
        "rtf": cycles * world.clocks.decision_dt / total,
        "cycles": cycles,
        **{f"{k}_ms": v for k, v in per_cycle.items()},
        "physics_steps": world.clocks.physics_steps_per_decision,
    }


def solver_sweep(iterations=(10, 15, 20, 30, 50), metres: float = 5.0) -> list[tuple[int, float, float]]:
    """(iterations, heading drift in degrees after ``metres`` of straight driving, physics ms
    per decision cycle) for each solver setting."""
    import math

    from robot.body import BodyParams
    from robot.scenario_schema import scenario_from_dict

    scenario = scenario_from_dict(
        {"name": "straight", "resources": {"random": {"E": 1}}, "robot": {"position": [-6.0, 0.0], "yaw_deg": 0.0}}
    )
    rows = []
    for n in iterations:
        with Body(scenario, scenario.layout(streams(0).layout), BodyParams(solver_iterations=n)) as body:
            body.robot.set_velocity(0.4, 0.0)
            x0, cycles, spent = body.robot.pose()[0], 0, 0.0
            while body.robot.pose()[0] - x0 < metres:
                t = time.perf_counter()
                body.world.step()
                spent += time.perf_counter() - t
                cycles += 1
            rows.append((n, abs(math.degrees(body.robot.pose()[2])), spent / cycles * 1e3))
    return rows


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--scenario", type=Path, default=LAYOUTS / "4E1Ep.yaml")
    parser.add_argument("--seconds", type=float, default=60.0)
    parser.add_argument("--seed", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=3, help="runs; the fastest is shown (shared machine)")
    parser.add_argument(
        "--solver-sweep",
        action="store_true",
        help="heading drift over 5 m and physics cost for 10 to 50 solver iterations",
    )
    args = parser.parse_args()
    if args.solver_sweep:
        print("| solver iterations | heading drift over 5 m | physics per 100 ms cycle |")
        print("|---|---|---|")
        for n, drift, ms in solver_sweep():
            print(f"| {n} | {drift:.2f} deg | {ms:.3f} ms |")
        return 0
    r = min(
        (measure(args.scenario, args.seconds, args.seed) for _ in range(args.repeat)), key=lambda run: run["total_s"]
    )
    print(
        f"scenario {args.scenario.name}, seed {args.seed}: {args.seconds:g} simulated s, "
        f"{r['cycles']} decision cycles of 100 ms, {r['physics_steps']} physics steps each "
        f"(fastest of {args.repeat} runs)"
    )
    print(f"  world build          {r['build_ms']:8.2f} ms (once)")
    for part in ("physics", "camera", "vision", "rays"):
        print(f"  {part:<20} {r[part + '_ms']:8.3f} ms per cycle")
    senses = r["camera_ms"] + r["rays_ms"]
    print(f"  camera + rays        {senses:8.3f} ms per cycle = {senses / r['physics_ms']:.2f} x physics (target <= 1)")
    print(f"  whole loop           {r['total_s'] * 1e3 / r['cycles']:8.3f} ms per cycle")
    print(f"  real-time factor     {r['rtf']:8.1f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

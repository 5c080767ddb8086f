"""What the portable numerics cost: the decision cycle of this checkout, portable and native,
beside another checkout's (the code before the change), measured in one run.

    python benchmarks/bench_portable.py --baseline PATH [--seconds 120] [--rounds 3] [--cpu]

PATH is a checkout of the code to compare with (e.g. ``git worktree add /tmp/before 810ba30``).
Each round runs ``benchmarks/bench_cycle.py --json --repeat 1`` once per variant, in fresh
interpreters, in turn (the machine is shared: interleaving spreads its noise over all three):

- before: the baseline checkout, as it runs (its own numerics);
- portable: this checkout as ``python -m scenarios.NAME`` runs it (glibc's FMA variants off);
- native: this checkout with ``ADAPTIVE_MOTIVATION_NATIVE=1`` (the variants the CPU picks).

It prints the median ms per cycle of each trial case and variant, and the ratios to "before".
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def one(checkout: Path, seconds: float, native: bool, cpu: bool) -> dict[str, float]:
    env = {**os.environ, **({"ADAPTIVE_MOTIVATION_NATIVE": "1"} if native else {})}
    out = subprocess.run(
        [
            sys.executable,
            str(checkout / "benchmarks" / "bench_cycle.py"),
            "--json",
            "--repeat",
            "1",
            "--seconds",
            str(seconds),
            *(["--cpu"] if cpu else []),
        ],
        cwd=checkout,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    table = json.loads(out.stdout)["ms_per_cycle"]["skip_on"]
    return {case: row["cycle"] for case, row in table.items()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", type=Path, required=True, help="a checkout of the code before")
    parser.add_argument("--seconds", type=float, default=120.0, help="simulated s per trial case")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument(
        "--cpu",
        action="store_true",
        help="CPU time of the trial's process (less disturbed by other work on the machine) instead of wall time",
    )
    args = parser.parse_args()
    variants = {"before": (args.baseline.resolve(), False), "portable": (ROOT, False), "native": (ROOT, True)}
    runs: dict[str, list[dict[str, float]]] = {v: [] for v in variants}
    for _ in range(args.rounds):
        for name, (checkout, native) in variants.items():
            runs[name].append(one(checkout, args.seconds, native, args.cpu))
    cases = list(runs["before"][0])
    med = {v: {c: statistics.median(r[c] for r in rs) for c in cases} for v, rs in runs.items()}
    print(
        f"ms per decision cycle ({'CPU' if args.cpu else 'wall'} time), median of {args.rounds} interleaved rounds, "
        f"{args.seconds:g} simulated s per case"
    )
    print("| case | before | portable | native | portable / before | native / before |")
    print("|---|---|---|---|---|---|")
    for c in cases:
        b = med["before"][c]
        print(
            f"| {c} | {b:.4f} | {med['portable'][c]:.4f} | {med['native'][c]:.4f} | "
            f"{med['portable'][c] / b:.3f} | {med['native'][c] / b:.3f} |"
        )
    total = {v: sum(m.values()) for v, m in med.items()}
    print(
        f"all cases: portable / before {total['portable'] / total['before']:.3f}, "
        f"native / before {total['native'] / total['before']:.3f}"
    )
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

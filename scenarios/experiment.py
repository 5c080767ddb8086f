"""The survival experiment of Coninx et al. (Table 1), in parallel and resumable.

    python -m scenarios.experiment --conditions 1E1Ep 4E1Ep 1E4Ep --environments 50 \\
        --out results/table1 [--workers N] [--duration 1800] [--selector cbg] \\
        [--scheduler tcp://HOST:PORT] [--choice] [--no-report]

Every environment seed 0 .. N-1 of every condition runs twice on the same layout, with
model NA (rho frozen) and model A (rho adapts). One process per trial (``--workers``,
default: every core), or the workers of a Dask distributed cluster (``--scheduler``,
needs ``pip install .[distributed]``). A progress bar shows the time left.

Every finished trial is appended at once, as one line, to ``OUT/results.jsonl``, with
its parameters and seed; a trial that raises is appended to ``OUT/errors.jsonl`` and the
rest go on. An interrupted run (Ctrl-C, kill -9) loses no finished trial: running the
same command again reads ``results.jsonl``, skips every trial already there and runs the
others. A truncated last line (a kill during a write) is ignored and its trial rerun.
At the end the report (``scenarios.report``) is written into OUT, and with ``--choice``
the choice maps after exposure to each condition (``OUT/choice/``).
"""

from __future__ import annotations

import json
import os
import sys
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Iterator, Sequence

from robot.scenario import load_scenario
from selection import SELECTORS

from . import CONDITIONS, LAYOUTS
from .cli import ArgumentParser, UsageError, run
from .parallel import default_workers, imap_unordered
from .trial import TrialConfig, run_trial

MODELS = {"NA": False, "A": True}


@dataclass(frozen=True)
class TrialKey:
    condition: str
    seed: int
    model: str  # "NA" or "A"
    selector: str
    duration_s: float

    @classmethod
    def of(cls, record: dict) -> "TrialKey":
        return cls(record["condition"], int(record["seed"]), record["model"], record["selector"],
                   float(record["duration_s"]))


def run_one(key: TrialKey) -> dict:
    """One trial of the sweep, as the line written to results.jsonl."""
    scenario = load_scenario(LAYOUTS / f"{key.condition}.yaml")
    result = run_trial(TrialConfig(scenario, seed=key.seed, adaptive=MODELS[key.model], selector=key.selector,
                                   duration_s=key.duration_s))
    return {"condition": key.condition, "model": key.model, **result}


def _guarded(key: TrialKey):
    """Run a trial in a worker; a crash comes back as data, not as an exception."""
    try:
        return run_one(key)
    except Exception as err:  # reported and written to errors.jsonl; the sweep goes on
        return {"error": f"{err.__class__.__name__}: {err}", "traceback": traceback.format_exc(),
                "key": key.__dict__}


def read_results(path: Path) -> list[dict]:
    """Every complete line of a results.jsonl (a truncated last line is skipped)."""
    if not path.exists():
        return []
    out = []
    with open(path, "rb") as fh:
        for line in fh:
            if not line.endswith(b"\n"):
                break  # killed during a write: that trial is not finished
            try:
                out.append(json.loads(line))
            except ValueError:
                continue
    return out


class JsonlAppender:
    """Appends one JSON object per line, each with a single write on an O_APPEND file,
    flushed to disk, so a crash or kill leaves every earlier line intact."""

    def __init__(self, path: Path):
        self.path = path
        self._repair()
        self.fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)

    def _repair(self) -> None:
        """Cut a truncated last line (from a kill mid-write) so the next line starts clean."""
        if not self.path.exists():
            return
        data = self.path.read_bytes()
        if data and not data.endswith(b"\n"):
            keep = data.rfind(b"\n") + 1
            with open(self.path, "r+b") as fh:
                fh.truncate(keep)

    def append(self, record: dict) -> None:
        os.write(self.fd, (json.dumps(record, sort_keys=True) + "\n").encode())
        os.fsync(self.fd)

    def close(self) -> None:
        os.close(self.fd)


def plan(conditions: Sequence[str], environments: int, selector: str, duration: float) -> list[TrialKey]:
    return [TrialKey(c, seed, model, selector, float(duration))
            for c in conditions for seed in range(environments) for model in MODELS]


def _local(keys: list[TrialKey], workers: int) -> Iterator[tuple[TrialKey, dict]]:
    for i, result in imap_unordered(_guarded, keys, workers):
        yield keys[i], result


def _dask(keys: list[TrialKey], address: str) -> Iterator[tuple[TrialKey, dict]]:
    try:
        from distributed import Client, as_completed
    except ImportError:
        raise UsageError("--scheduler needs Dask's distributed scheduler: pip install '.[distributed]'") from None
    try:
        client = Client(address, timeout=10)
    except (OSError, TimeoutError) as err:
        raise UsageError(f"--scheduler: cannot reach a Dask scheduler at {address} ({err})") from None
    try:
        futures = {client.submit(_guarded, key, pure=False, key=f"trial-{i}"): key for i, key in enumerate(keys)}
        for fut in as_completed(futures):
            yield futures[fut], fut.result()
    finally:
        client.close()


def sweep(out: Path, conditions: Sequence[str], environments: int, selector: str = "cbg",
          duration: float = 1800.0, workers: int | None = None, scheduler: str | None = None,
          progress: bool = True) -> dict:
    """Run every trial not yet in OUT/results.jsonl; return counts of what happened."""
    out.mkdir(parents=True, exist_ok=True)
    results_path = out / "results.jsonl"
    done = {TrialKey.of(r) for r in read_results(results_path) if "error" not in r}
    keys = [k for k in plan(conditions, environments, selector, duration) if k not in done]
    results = JsonlAppender(results_path)
    errors = JsonlAppender(out / "errors.jsonl")
    stream = _dask(keys, scheduler) if scheduler else _local(keys, workers or default_workers())
    from tqdm import tqdm

    bar = tqdm(total=len(keys), unit="trial", disable=not progress or not keys, file=sys.stderr,
               dynamic_ncols=True, desc="trials")
    counts = {"planned": len(keys) + len(done), "reused": len(done), "ran": 0, "crashed": 0}
    started = time.time()
    try:
        for key, result in stream:
            if "error" in result:
                errors.append(result)
                counts["crashed"] += 1
                bar.write(f"trial {key.condition} seed {key.seed} {key.model} crashed: {result['error']}")
            else:
                results.append(result)
                counts["ran"] += 1
            bar.update(1)
    finally:
        bar.close()
        results.close()
        errors.close()
    counts["wall_s"] = time.time() - started
    return counts


def main(argv: Sequence[str] | None = None) -> int:
    parser = ArgumentParser(prog="python -m scenarios.experiment", description=__doc__.splitlines()[0])
    parser.add_argument("--conditions", nargs="+", default=list(CONDITIONS), metavar="CONDITION",
                        help=f"any of {', '.join(CONDITIONS)}")
    parser.add_argument("--environments", type=int, default=50, help="environment seeds 0 .. N-1")
    parser.add_argument("--out", required=True, help="output folder (results.jsonl, table1.*, figures)")
    parser.add_argument("--workers", type=int, default=None, help="processes (default: every core)")
    parser.add_argument("--duration", type=float, default=1800.0, help="s per trial (default 1800)")
    parser.add_argument("--selector", default="cbg", choices=sorted(SELECTORS))
    parser.add_argument("--scheduler", default=None, help="Dask scheduler address, e.g. tcp://127.0.0.1:8786")
    parser.add_argument("--choice", action="store_true", help="also write the choice maps after each exposure")
    parser.add_argument("--no-report", action="store_true", help="skip the report at the end")
    parser.add_argument("--quiet", action="store_true", help="no progress bar")
    args = parser.parse_args(argv)
    for c in args.conditions:
        if c not in CONDITIONS:
            raise UsageError(f"--conditions: unknown condition {c!r}; allowed: {', '.join(CONDITIONS)}")
    if args.environments < 1:
        raise UsageError(f"--environments: must be an integer >= 1 (got {args.environments})")
    if args.workers is not None and args.workers < 1:
        raise UsageError(f"--workers: must be an integer >= 1 (got {args.workers})")
    if not args.duration > 0:
        raise UsageError(f"--duration: must be > 0 s (got {args.duration})")
    if args.scheduler is not None and "://" not in args.scheduler:
        raise UsageError(f"--scheduler: expected an address such as tcp://HOST:PORT (got {args.scheduler!r})")
    out = Path(args.out)
    if out.exists() and not out.is_dir():
        raise UsageError(f"--out: {out} exists and is not a folder")

    started = time.time()
    counts = sweep(out, args.conditions, args.environments, args.selector, args.duration, args.workers,
                   args.scheduler, progress=not args.quiet)
    print(f"{counts['ran']} trials run, {counts['reused']} reused from {out / 'results.jsonl'}, "
          f"{counts['crashed']} crashed (see {out / 'errors.jsonl'}); {counts['wall_s']:.0f} s")
    if args.choice:
        from .choice_test import choice_grid
        from .exposure import rho_for

        for label in ("rho0", *CONDITIONS):
            s = choice_grid(out / "choice", label, rho_for(label), selector=args.selector, workers=args.workers)
            print(f"choice after {label}: E chosen in {s['share_E']:.0%} of cells, Ep in {s['share_Ep']:.0%}")
    wall = time.time() - started
    log = JsonlAppender(out / "runs.jsonl")  # one line per invocation: what ran and how long it took
    log.append({"argv": list(sys.argv[1:] if argv is None else argv), "counts": counts, "wall_s_total": wall,
                "finished": time.strftime("%Y-%m-%dT%H:%M:%S%z")})
    log.close()
    if not args.no_report:
        from .report import build_report

        for path in build_report(out):
            print(path)
    return 0


if __name__ == "__main__":
    run(main)

"""How evenly this machine's two cores run at the same moment: what a lock-step of two
processes, one per core, is paced by (issue 22, item 4).

    python benchmarks/bench_cores.py [--seconds 20] [--window 0.1] [--cores 0,1]

The same pure-Python work (a loop of one to two milliseconds here, the kind of interpreted code
between an environment's native calls) runs in chunks in one process pinned to each core: first
on each core alone (the other idle), then on both at once for ``--seconds``. The chunks' start
times (``time.perf_counter``, the one monotonic clock of every process) are counted in windows
of ``--window`` seconds, and the lines printed are:

- each core's speed in chunks per second, alone and with both busy (median and quartiles of the
  windows);
- within a window, the slower core's speed over the faster one's (median, quartiles, lowest);
- what two equal halves of a job kept in lock-step, one per core, would get of the two cores'
  combined speed: the windows' total of twice the slower speed over their total of both speeds.

On a machine of its own each core runs as fast as the other and the last figure is near 1.
In a virtual machine, a virtual core's speed is what its host gives it at that moment; a
vector of environments in lock-step waits for the slower core at every step, while one
environment alone runs on whichever core it is given.
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import sys
import time

import numpy as np

CHUNK = 30_000  # loop iterations of a chunk: 1.2-2.3 ms of interpreted Python on this machine


def _chunk() -> int:
    x = 0
    for i in range(CHUNK):
        x += i * i
    return x


def _run(core: int, seconds: float, start, out) -> None:
    """Pinned to ``core``, after ``start`` (a barrier), chunks for ``seconds``; their start times
    go to ``out``."""
    os.sched_setaffinity(0, {core})
    for _ in range(50):  # warm-up
        _chunk()
    start.wait()
    starts, stop = [], time.perf_counter() + seconds
    while (now := time.perf_counter()) < stop:
        _chunk()
        starts.append(now)
    out.send(np.array(starts))
    out.close()


def timed(cores: list[int], seconds: float) -> list[np.ndarray]:
    """Chunks' start times on each of ``cores``, all of them working at once."""
    ctx = mp.get_context("fork")
    start = ctx.Barrier(len(cores))
    pipes = [ctx.Pipe(duplex=False) for _ in cores]
    workers = [ctx.Process(target=_run, args=(c, seconds, start, w)) for c, (_, w) in zip(cores, pipes, strict=True)]
    for w in workers:
        w.start()
    starts = [r.recv() for r, _ in pipes]
    for w in workers:
        w.join()
    return starts


def rates(starts: list[np.ndarray], window: float) -> np.ndarray:
    """Chunks per second of each core (rows) in each window (columns) of their common span."""
    first, last = max(e[0] for e in starts), min(e[-1] for e in starts)
    edges = np.arange(first, last, window)
    return np.array([np.histogram(e, bins=edges)[0] / window for e in starts])


def slower_over_faster(both: np.ndarray) -> np.ndarray:
    """Per window, the slower core's speed over the faster one's."""
    return both.min(axis=0) / both.max(axis=0)


def keeps(both: np.ndarray) -> float:
    """What two equal halves of a job in lock-step, one per core, keep of the two cores' speed:
    the windows' total of twice the slower core's speed over their total of both."""
    return float(2 * both.min(axis=0).sum() / both.sum())


def evenness(seconds: float = 5.0, window: float = 0.1) -> str | None:
    """One line on how evenly this process's first two cores run now (both busy for
    ``seconds``), for another benchmark to print beside its figures; None with fewer cores."""
    cores = sorted(os.sched_getaffinity(0))[:2] if hasattr(os, "sched_getaffinity") else []
    if len(cores) < 2:
        return None
    both = rates(timed(cores, seconds), window)
    return (
        f"cores {cores[0]} and {cores[1]}, both busy for {seconds:g} s (bench_cores.py): the slower at "
        f"{np.median(slower_over_faster(both)):.2f} of the faster (median of {window:g}-s windows); "
        f"a lock-step of two equal halves keeps {keeps(both):.2f}"
    )


def _quartiles(x: np.ndarray, fmt: str = "{:.0f}") -> str:
    q1, q2, q3 = np.percentile(x, [25, 50, 75])
    return f"{fmt.format(q2):>8} ({fmt.format(q1)}-{fmt.format(q3)})"


def main(argv=None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seconds", type=float, default=20.0, help="seconds with both cores busy (default 20)")
    ap.add_argument("--window", type=float, default=0.1, help="seconds of a window (default 0.1)")
    ap.add_argument("--cores", default="0,1", help="the two cores, comma-separated (default 0,1)")
    args = ap.parse_args(argv)
    try:
        cores = [int(c) for c in args.cores.split(",")]
        allowed = os.sched_getaffinity(0)
    except (ValueError, AttributeError):
        ap.error(f"--cores: two core numbers this Linux process may use, comma-separated (got {args.cores!r})")
    if len(cores) != 2 or len(set(cores)) != 2 or not set(cores) <= allowed:
        ap.error(f"--cores: two different cores of {sorted(allowed)} (got {args.cores!r})")
    if args.seconds <= 0 or not 0 < args.window <= args.seconds / 10:
        ap.error("--seconds must be > 0 and --window in (0, seconds / 10]")
    alone = [rates(timed([c], args.seconds / 4), args.window)[0] for c in cores]
    both = rates(timed(cores, args.seconds), args.window)
    print(f"chunks of {CHUNK} Python loop iterations, windows of {args.window:g} s; median (quartiles)")
    print(f"{'core':<6}{'alone, chunks/s':>24}{'both busy, chunks/s':>24}{'both / alone':>14}")
    for core, one, two in zip(cores, alone, both, strict=True):
        print(f"{core:<6}{_quartiles(one):>24}{_quartiles(two):>24}{np.median(two) / np.median(one):>14.2f}")
    ratio = slower_over_faster(both)
    print(f"slower core over faster, per window: {_quartiles(ratio, '{:.2f}').strip()}, lowest {np.min(ratio):.2f}")
    print(
        f"two equal halves in lock-step keep {keeps(both):.2f} of both cores' speed "
        f"({len(ratio)} windows over {args.seconds:g} s)"
    )


if __name__ == "__main__":
    sys.exit(main())

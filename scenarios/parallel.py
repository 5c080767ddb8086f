"""Running many independent trials: a process pool (one process per trial at a time).

Each trial builds its own world (its own PyBullet client) in its worker process, so
nothing is shared. ``imap_unordered`` yields results as they finish, in completion
order, together with the index of the item that produced them. If the consumer stops
early (an error writing a result, Ctrl-C), the workers are terminated at once rather
than left to finish trials whose results nobody would keep.
"""

from __future__ import annotations

import multiprocessing
import os
from typing import Callable, Iterable, Iterator, Sequence, TypeVar

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def _call(args):
    fn, i, item = args
    try:
        return i, fn(item)
    except Exception as err:  # reported by the caller, the rest goes on
        return i, err


def imap_unordered(fn: Callable[[T], R], items: Sequence[T], workers: int | None = None
                   ) -> Iterator[tuple[int, R | BaseException]]:
    """(index, result or the exception it raised) for every item, as they finish.

    ``workers`` is capped at the number of items; one worker runs in this process.
    """
    workers = min(workers or default_workers(), max(1, len(items)))
    if workers == 1:
        for i, item in enumerate(items):
            yield _call((fn, i, item))
        return
    pool = multiprocessing.Pool(workers)
    finished = False
    try:
        yield from pool.imap_unordered(_call, [(fn, i, item) for i, item in enumerate(items)])
        finished = True
    finally:
        if finished:
            pool.close()
        else:
            pool.terminate()
        pool.join()


def run_all(fn: Callable[[T], R], items: Iterable[T], workers: int | None = None) -> list[R]:
    """Every result in item order; the first exception is raised."""
    items = list(items)
    out: list = [None] * len(items)
    for i, res in imap_unordered(fn, items, workers):
        if isinstance(res, BaseException):
            raise res
        out[i] = res
    return out

"""Running many independent trials: a process pool (one process per trial at a time).

Each trial builds its own world (its own PyBullet client) in its worker process, so
nothing is shared. ``imap_trials`` yields results as they finish, in completion order,
together with the index of the config that produced them.
"""

from __future__ import annotations

import os
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from typing import Callable, Iterable, Iterator, Sequence, TypeVar

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


def imap_unordered(fn: Callable[[T], R], items: Sequence[T], workers: int | None = None
                   ) -> Iterator[tuple[int, R | BaseException]]:
    """(index, result or the exception it raised) for every item, as they finish."""
    workers = workers or default_workers()
    if workers == 1:
        for i, item in enumerate(items):
            try:
                yield i, fn(item)
            except Exception as err:  # reported by the caller, the rest goes on
                yield i, err
        return
    with ProcessPoolExecutor(workers) as pool:
        pending = {pool.submit(fn, item): i for i, item in enumerate(items)}
        try:
            while pending:
                done, _ = wait(pending, return_when=FIRST_COMPLETED)
                for fut in done:
                    i = pending.pop(fut)
                    err = fut.exception()
                    yield i, (err if err is not None else fut.result())
        finally:
            for fut in pending:
                fut.cancel()


def run_all(fn: Callable[[T], R], items: Iterable[T], workers: int | None = None) -> list[R]:
    """Every result in item order; the first exception is raised."""
    items = list(items)
    out: list = [None] * len(items)
    for i, res in imap_unordered(fn, items, workers):
        if isinstance(res, BaseException):
            raise res
        out[i] = res
    return out

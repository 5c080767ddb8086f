"""Running many independent trials: a process pool (one process per trial at a time).

Each trial builds its own world (its own PyBullet client) in its worker process, so
nothing is shared. ``imap_unordered`` yields results as they finish, in completion
order, together with the index of the item that produced them. If the consumer stops
early (an error writing a result, Ctrl-C, a SIGTERM turned into an exception by
`scenarios.cli.run`), the workers are terminated at once rather than left to finish trials
whose results nobody would keep.

A worker leaves signals to its parent: it ignores SIGINT (a terminal's Ctrl-C reaches the
whole process group; the parent stops the pool, and no worker prints a traceback) and
dies of SIGTERM and SIGHUP (the parent's handlers, copied by ``fork``, are undone). On
Linux it also dies when its parent does, however the parent ended (``kill -9``
included: ``PR_SET_PDEATHSIG``), so no orphan keeps computing, or holding the folder's
lock (`scenarios.store.lock`).
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import signal
import sys
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import TypeVar

T = TypeVar("T")
R = TypeVar("R")


def default_workers() -> int:
    return max(1, len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count() or 1)


#: prctl(2)'s option: the signal a process gets when the thread that forked it ends.
_PR_SET_PDEATHSIG = 1


def _die_with_parent(parent: int) -> None:
    """Ask the kernel for SIGTERM when the parent ends (Linux); exit now if it already has."""
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, int(signal.SIGTERM), 0, 0, 0)
        except (OSError, AttributeError):  # no prctl in this C library: the pool's own terminate remains
            pass
    if os.getppid() != parent:  # the parent ended before the request was made
        os._exit(1)


def _worker_init(parent: int) -> None:
    """A pool worker's signals (see the module's docstring)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    for signum in (signal.SIGTERM, signal.SIGHUP):
        signal.signal(signum, signal.SIG_DFL)
    _die_with_parent(parent)


def _call(args):
    fn, i, item = args
    try:
        return i, fn(item)
    except Exception as err:  # reported by the caller, the rest goes on
        return i, err


def imap_unordered(
    fn: Callable[[T], R], items: Sequence[T], workers: int | None = None
) -> Iterator[tuple[int, R | BaseException]]:
    """(index, result or the exception it raised) for every item, as they finish.

    ``workers`` is capped at the number of items; one worker runs in this process.
    """
    workers = min(workers or default_workers(), max(1, len(items)))
    if workers == 1:
        for i, item in enumerate(items):
            yield _call((fn, i, item))
        return
    pool = multiprocessing.Pool(workers, initializer=_worker_init, initargs=(os.getpid(),))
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

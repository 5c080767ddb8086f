"""Compile the model kernels with numba, or leave them as plain Python.

A kernel is written once, as a Python function over NumPy arrays and floats. `kernel`
compiles it with ``numba.njit(cache=True)`` so that a whole decision cycle (100 Euler
steps) runs inside one compiled call; the uncompiled original stays reachable as
``compiled.py_func``, which is the pure-Python path. There is no second copy of any
equation.

Set the environment variable ``SELECTION_NO_JIT=1`` (before importing `selection`) to
skip numba entirely; `JIT_ENABLED` then is False and every kernel is the plain function.
If numba cannot cache on disk (no writable cache location), the kernel is compiled
without the disk cache rather than failing at import.

A cache file that cannot be read (garbage, empty, truncated: numba finds out lazily, when
the first call looks the kernel up in ``__pycache__/*.nbi|*.nbc`` or ``NUMBA_CACHE_DIR``)
does not fail the call either: the unreadable files are removed, the kernel is compiled
afresh (and cached again when it can be), and one line goes to stderr, once per process.
The numbers are the same either way: the cache only saves compile time.
"""

from __future__ import annotations

import glob
import os
import sys
import warnings
from collections.abc import Callable

#: False when SELECTION_NO_JIT is set to anything but "", "0", "false" or "no".
JIT_ENABLED: bool = os.environ.get("SELECTION_NO_JIT", "").strip().lower() in ("", "0", "false", "no")


def kernel(func: Callable) -> Callable:
    """Return `func` compiled by numba (disk-cached), or `func` itself without JIT.

    Either way the result has a ``py_func`` attribute holding the plain Python function.
    """
    if not JIT_ENABLED:
        func.py_func = func  # the same interface as a numba dispatcher
        return func
    import numba

    try:
        compiled = numba.njit(cache=True)(func)
    except RuntimeError as exc:  # numba: "cannot cache function ...: no locator available"
        warnings.warn(
            f"numba disk cache unavailable for {func.__qualname__} ({exc}); compiling without it", stacklevel=2
        )
        return numba.njit(cache=False)(func)
    _guard_cache(compiled, func.__qualname__)
    return compiled


_warned = False


def _warn_once(message: str) -> None:
    """One line on stderr, the first time a kernel's cache is found unusable in this process."""
    global _warned
    if not _warned:
        _warned = True
        print(f"warning: {message[:300]}", file=sys.stderr)


def _guard_cache(dispatcher, name: str) -> None:
    """Make the dispatcher's disk cache fail soft: an unreadable entry is a cache miss.

    numba reads the cache inside the first call (`Dispatcher.compile` calls
    ``_cache.load_overload``); a garbage index or data file raises there (pickle errors:
    ValueError, EOFError, UnpicklingError ...), and again when the fresh compile is saved
    (``save_overload`` re-reads the index). Both are wrapped here, on the one cache object.
    """
    cache = getattr(dispatcher, "_cache", None)
    load, save = getattr(cache, "load_overload", None), getattr(cache, "save_overload", None)
    if load is None or save is None:  # not numba's FunctionCache: nothing to guard
        return

    def load_overload(sig, target_context):
        try:
            return load(sig, target_context)
        except Exception as exc:  # noqa: BLE001 - any unreadable entry is a miss
            where = _discard_entries(cache)
            _warn_once(
                f"numba cache of {name} is unreadable ({type(exc).__name__} in {where}); "
                "removed it and compiled the kernels afresh"
            )
            return None

    def save_overload(sig, data):
        try:
            save(sig, data)
        except Exception as exc:  # noqa: BLE001 - the kernel is compiled; only the cache is lost
            cache.disable()
            _warn_once(f"numba cache of {name} cannot be written ({type(exc).__name__}: {exc}); running without it")

    cache.load_overload = load_overload
    cache.save_overload = save_overload


def _discard_entries(cache) -> str:
    """Remove this kernel's index and data files; if that fails, stop using the cache."""
    index = getattr(getattr(cache, "_cache_file", None), "_index_path", None)
    if index is None:
        cache.disable()
        return "its cache files"
    base = index[: -len(".nbi")] if index.endswith(".nbi") else index
    try:
        for path in [index, *glob.glob(glob.escape(base) + ".*.nbc")]:
            if os.path.exists(path):
                os.remove(path)
    except OSError:
        cache.disable()  # cannot clean up: compile without the cache rather than fail each save
    return index


def is_compiled(func: Callable) -> bool:
    """True when `func` is a numba dispatcher rather than the plain Python function."""
    return getattr(func, "py_func", func) is not func

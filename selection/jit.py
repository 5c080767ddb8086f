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
"""

from __future__ import annotations

import os
import warnings
from typing import Callable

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
        return numba.njit(cache=True)(func)
    except RuntimeError as exc:  # numba: "cannot cache function ...: no locator available"
        warnings.warn(f"numba disk cache unavailable for {func.__qualname__} ({exc}); compiling without it")
        return numba.njit(cache=False)(func)


def is_compiled(func: Callable) -> bool:
    """True when `func` is a numba dispatcher rather than the plain Python function."""
    return getattr(func, "py_func", func) is not func

"""A step's info as a few bytes and back, exactly, without pickle: `encode` and `decode`, for
the worker's answer in `scenarios.cycle.shared_step`.

Why: an environment step's info is a small flat dict (``E``, ``Ep``, ``time_s``, ``action``, an
array ``gpi``...). Pickled and unpickled between two environment steps, whose PyBullet, numba and
OpenCV code has pushed pickle's out of the caches, it took 25-30 us of the worker's time and
13-16 us of the learner's per step on this machine, a tenth of a step. ``marshal`` writes and
reads such a dict in about 1 us warm, but keeps only a few exact types and no arrays; here a
plain numeric array goes beside them as its dtype, shape and bytes.

Exactness: ``decode(encode(d))`` is a dict equal to ``d`` key for key, in the same order, each
value of the same type: ``str``, ``int``, ``float`` (every bit, NaNs' too), ``bool``, ``bytes``
or ``None`` exactly (not a subclass such as ``numpy.float64`` or an ``IntEnum``), or a plain
C-ordered ``numpy.ndarray`` of a bool, integer, float or complex dtype (byte order kept), which
comes back writeable and owning its bytes' buffer (a ``bytearray``), as
`scenarios.cycle.spin_channel` unpickles one. Anything else (a nested dict, a list, a key that
is not a ``str``, another array) makes `encode` return None, and the caller pickles the info
instead: nothing is ever changed on the way.
"""

from __future__ import annotations

import marshal

import numpy as np

_PLAIN = frozenset({str, int, float, bool, bytes, type(None)})
_ARRAY_KINDS = frozenset("biufc")


def encode(*infos: dict | None) -> bytes | None:
    """``infos`` (dicts, or None for "none") as bytes for `decode`; None where one of them has a
    key or a value this codec does not keep exactly (module docstring). Each dict goes as its
    keys, its values (None in an array's place) and its arrays (place, dtype, shape, bytes)."""
    out = []
    for info in infos:
        if info is None:
            out.append(None)
            continue
        if type(info) is not dict:
            return None
        keys, values, arrays = tuple(info), list(info.values()), []
        for place, value in enumerate(values):
            kind = type(value)
            if kind in _PLAIN:
                continue
            if kind is not np.ndarray or value.dtype.kind not in _ARRAY_KINDS or not value.flags.c_contiguous:
                return None
            arrays.append((place, value.dtype.str, value.shape, value.tobytes()))
            values[place] = None
        for key in keys:
            if type(key) is not str:
                return None
        out.append((keys, tuple(values), tuple(arrays)))
    return marshal.dumps(tuple(out))


def decode(data: bytes) -> list[dict | None]:
    """The dicts (or Nones) given to `encode`, in order."""
    out = []
    for entry in marshal.loads(data):
        if entry is None:
            out.append(None)
            continue
        keys, values, arrays = entry
        info = dict(zip(keys, values, strict=True))
        for place, dtype, shape, raw in arrays:  # in its key's place: the order is kept
            array = np.frombuffer(bytearray(raw), dtype=dtype)
            info[keys[place]] = array if len(shape) == 1 else array.reshape(shape)
        out.append(info)
    return out

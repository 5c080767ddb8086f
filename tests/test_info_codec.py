"""The info codec of the shared slots' fast step (`scenarios.cycle.info_codec`): what it keeps
comes back the same, key for key, in order, of the same type and to the bit; what it cannot
keep exactly it refuses (None), so that the caller pickles it."""

import enum
import math
import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenarios.cycle.info_codec import decode, encode


def _same(a, b) -> bool:
    """Equal, of the same type, to the bit (floats' NaNs and signed zeros too)."""
    if type(a) is not type(b):
        return False
    if isinstance(a, dict):
        return list(a) == list(b) and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, np.ndarray):
        return a.dtype == b.dtype and a.shape == b.shape and a.tobytes() == b.tobytes()
    if isinstance(a, float):
        return struct.pack("<d", a) == struct.pack("<d", b)
    return a == b


def test_a_step_s_info_comes_back_as_it_was():
    info = {
        "E": 0.45926247640031237,
        "Ep": 0.6832420064708109,
        "time_s": 0.0,
        "effect": 3,
        "action": "WanderE",
        "gpi": np.array([-1.0, 0.25, -0.0, np.nan, np.inf, 1e-310, 0.1, 2.0]),
        "alive": True,
        "seed": 2**70,
        "TimeLimit.truncated": False,
        "none": None,
        "raw": b"\x00\xff",
    }
    reset = {"E": 0.5, "action": None}
    back, back_reset = decode(encode(info, reset))
    assert _same(back, info) and _same(back_reset, reset)
    assert decode(encode(info, None))[1] is None
    gpi = back["gpi"]
    assert gpi.flags.writeable and gpi.flags.c_contiguous
    gpi[0] = 7.0  # its own bytes: the original is untouched
    assert info["gpi"][0] == -1.0


@pytest.mark.parametrize(
    "array",
    [
        np.arange(6, dtype=">i4").reshape(2, 3),
        np.array(3.5),
        np.zeros((0, 3)),
        np.array([True, False]),
        np.array([1 + 2j], np.complex64),
        np.arange(4, dtype=np.uint8),
        np.array([np.float32("nan")]),
    ],
)
def test_plain_numeric_arrays_keep_dtype_byte_order_shape_and_bits(array):
    (back,) = decode(encode({"a": array}))
    assert _same(back["a"], array)


class _Level(enum.IntEnum):
    LOW = 1


class _Str(str):
    pass


@pytest.mark.parametrize(
    "info",
    [
        {"x": np.float64(1.0)},  # numpy's scalar, not a float
        {"x": np.bool_(True)},
        {"x": _Level.LOW},  # an int subclass
        {"x": _Str("a")},
        {"x": bytearray(b"a")},  # marshal would give bytes back
        {"x": (1, 2)},
        {"x": [1.0]},
        {"x": {"nested": 1}},  # the terminal observation is a dict: pickled
        {1: "not a str key"},
        {"x": np.zeros((3, 2), order="F")},
        {"x": np.zeros(4)[::2]},  # not C-ordered
        {"x": np.array(["a"])},
        {"x": np.array([object()])},
        {"x": np.ma.masked_array([1.0])},
        {"x": np.zeros(2, dtype="datetime64[s]")},
    ],
)
def test_what_it_cannot_keep_exactly_it_refuses(info):
    assert encode(info) is None
    assert encode({"ok": 1.0}, info) is None  # a refused reset info refuses the whole answer


def test_a_non_dict_is_refused():
    class Info(dict):
        pass

    assert encode(Info(a=1)) is None and encode([("a", 1)]) is None


_values = st.one_of(
    st.floats(allow_nan=True, allow_infinity=True),
    st.integers(),
    st.booleans(),
    st.none(),
    st.text(max_size=20),
    st.binary(max_size=20),
    st.lists(st.floats(allow_nan=True), max_size=6).map(np.array),
    st.lists(st.integers(-(2**31), 2**31 - 1), max_size=6).map(lambda v: np.array(v, np.int32)),
)


@settings(max_examples=200, deadline=None)
@given(st.lists(st.dictionaries(st.text(max_size=12), _values, max_size=12) | st.none(), min_size=1, max_size=3))
def test_any_flat_info_of_kept_types_round_trips(infos):
    back = decode(encode(*infos))
    assert len(back) == len(infos)
    for b, i in zip(back, infos, strict=True):
        assert b is None if i is None else _same(b, i)


def test_nan_payloads_are_kept():
    quiet = struct.unpack("<d", bytes.fromhex("0100000000f8ff7f"))[0]
    (back,) = decode(encode({"x": quiet}))
    assert math.isnan(back["x"]) and _same(back["x"], quiet)

"""The shared-memory channel behind the vector environments' fast path
(`scenarios.cycle.spin_channel`): messages arrive whole and in order whatever their size (the
mailbox or the side pipe), a dead worker ends the parent's wait, a gone parent ends the worker's,
and a closed end refuses."""

import multiprocessing as mp
import os
import time

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scenarios.cycle.spin_channel import SpinConnection, channel_pair, spin_safe

pytestmark = pytest.mark.skipif(not spin_safe(), reason="the channel is for x86-64 machines")
CTX = mp.get_context("fork")


def _echo(conn, parent):
    parent.close()
    while True:
        try:
            message = conn.recv()
        except EOFError:
            return
        if isinstance(message, str) and message == "stop":
            return
        conn.send(message)


def _start(capacity=64, target=_echo):
    parent, worker = channel_pair(CTX, capacity=capacity, spin_s=0.001)
    process = CTX.Process(target=target, args=(worker, parent), daemon=True)
    process.start()
    parent.peer = process
    return parent, process


@pytest.fixture(scope="module")
def echo():
    parent, process = _start()
    yield parent
    parent.send("stop")
    process.join(5)


@settings(max_examples=40, deadline=None)
@given(st.lists(st.binary(max_size=200), min_size=1, max_size=6))
def test_messages_come_back_whole_and_in_order_on_both_sides_of_the_capacity(echo, payloads):
    """A 64-byte mailbox: short messages go through it, long ones through the side pipe."""
    for payload in payloads:
        echo.send(payload)
        assert echo.recv() == payload


def test_a_message_longer_than_the_pipes_buffer_does_not_deadlock(echo):
    """The side pipe holds 64 KiB: the writer blocks in it until the reader, told by the
    mailbox, reads; an image-sized message comes back whole."""
    frame = np.random.default_rng(0).integers(0, 256, (749, 624, 3), dtype=np.uint8)
    echo.send(frame)
    assert np.array_equal(echo.recv(), frame)


def test_arrays_and_dicts_come_back_equal(echo):
    message = ({"E": np.float32(0.5), "gpi": np.arange(8.0)}, np.zeros((3, 16, 80), np.uint8), True)
    echo.send(message)
    info, image, flag = echo.recv()
    assert np.array_equal(info["gpi"], message[0]["gpi"]) and image.shape == (3, 16, 80) and flag is True
    assert info["E"].dtype == np.float32


ARRAYS = [
    np.arange(6, dtype=np.float32).reshape(2, 3),
    np.array([True, False]),
    np.arange(4, dtype=">i4"),  # big-endian: the byte order travels with the dtype
    np.array(2.5),  # 0-d
    np.zeros((0, 3), np.uint16),
    np.array([1 + 2j], np.complex128),
    np.asfortranarray(np.arange(6.0).reshape(2, 3)),  # not C-ordered: numpy's own pickling
    np.array(["a", "bc"]),  # not numeric: numpy's own
    np.array([None, 1], dtype=object),
    np.ma.masked_array([1.0, 2.0], mask=[False, True]),  # a subclass: numpy's own
]


def test_every_array_comes_back_with_its_dtype_shape_order_and_values_and_shared_ones_stay_shared(echo):
    shared = np.arange(3.0)
    echo.send((ARRAYS, shared, shared))
    back, one, same = echo.recv()
    for sent, got in zip(ARRAYS, back, strict=True):
        assert type(got) is type(sent) and got.dtype == sent.dtype and got.shape == sent.shape
        assert got.flags.c_contiguous == sent.flags.c_contiguous and got.flags.writeable
        assert np.array_equal(got, sent) if sent.dtype != object else list(got) == list(sent)
    assert np.array_equal(back[-1].mask, ARRAYS[-1].mask)
    assert one is same  # one object sent twice is one object received, as pickle does
    back[0][0, 0] = 9.0  # writeable, and its own
    assert ARRAYS[0][0, 0] == 0.0


def _die(conn, parent):
    os._exit(3)


def test_a_dead_worker_ends_the_parents_wait_with_eof():
    parent, process = _start(target=_die)
    process.join(5)
    started = time.perf_counter()
    with pytest.raises(EOFError):
        parent.recv()
    assert time.perf_counter() - started < 1.0


def test_a_gone_parent_ends_the_workers_wait_with_eof():
    parent, worker = channel_pair(CTX, capacity=64, spin_s=0.001)
    child = CTX.Process(target=os._exit, args=(0,))
    child.start()
    child.join()
    worker.parent_pid = child.pid  # a process that has gone
    with pytest.raises(EOFError):
        worker.recv()


def test_poll_sees_a_waiting_message_and_times_out_without_one(echo):
    assert echo.poll() is False
    echo.send("x")
    assert echo.poll(1.0) is True
    assert echo.recv() == "x"


def test_a_closed_end_refuses():
    parent, _ = channel_pair(CTX, capacity=64)
    parent.close()
    with pytest.raises(OSError):
        parent.send(1)
    with pytest.raises(OSError):
        parent.recv()


def test_the_ends_are_connections_that_travel_to_a_spawned_child():
    """forkserver and spawn pickle the process's arguments: the mailboxes go, the views do not."""
    parent, worker = channel_pair(mp.get_context("spawn"), capacity=64, spin_s=0.001)
    assert isinstance(parent, SpinConnection)
    process = mp.get_context("spawn").Process(target=_echo, args=(worker, parent), daemon=True)
    process.start()
    parent.peer = process
    parent.send(b"y" * 500)
    assert parent.recv() == b"y" * 500
    parent.send("stop")
    process.join(10)
    assert process.exitcode == 0

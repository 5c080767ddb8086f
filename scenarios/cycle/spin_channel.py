"""A two-way message channel between two processes through shared memory, read by spinning:
`channel_pair`, a drop-in for ``multiprocessing.Pipe()`` where both ends' ``send``/``recv``
make no system call on the hot path.

Why: on a virtual machine, blocking on a pipe puts the virtual CPU to sleep, and waking it costs
more than a small message's transport (on this project's 2-core machine, an environment step of
about 0.6 ms is followed by 0.2-0.3 ms of waiting for the answer through a pipe; see
`scenarios.cycle.gym_vector`). Here each direction is a mailbox in shared memory: the writer
puts the pickled message in the buffer and then bumps a counter; the reader spins on the
counter.

- **Ordering.** The counter is written after the message, and read before it. x86-64 keeps stores
  in order as other cores see them (TSO), which is what this relies on; `spin_safe()` says whether
  this machine is one, and `gym_vector` uses pipes elsewhere.
- **Waiting.** The worker's end spins for ``spin_s`` and then sleeps in short, growing naps (up to
  1 ms, and 10 ms once it has waited 0.1 s), so a worker waiting through a learner's gradient
  update, or an idle vector, does not hold its core; it gives
  up (EOFError, as a pipe does) when its parent is gone. The parent's end spins while it waits for
  an answer, and checks every ``check_s`` that the worker process is still alive (EOFError if not).
- **Size.** A message longer than the mailbox (``capacity`` bytes) goes through an ordinary pipe
  kept beside it, flagged in the mailbox; order is kept, since the mailbox says where to read.
- **Arrays.** A plain numeric array (bool, integer, float or complex; C-ordered; not a subclass)
  is pickled as its shape, its dtype and its bytes, and comes back a writeable C-ordered array of
  the same dtype, shape and values (viewing the bytearray it came in: ``owndata`` is False):
  read cold, between two environment steps, a step's info took 10.7 us against numpy's own
  pickling's 19.3 us here. Any other array is pickled as numpy pickles it.
- **One message in flight per direction**: a writer waits until the reader has taken the previous
  message, so nothing is overwritten (the request-answer protocol of SB3's workers never has
  two).
"""

from __future__ import annotations

import ctypes
import io
import multiprocessing as mp
import os
import pickle
import platform
import time

import numpy as np

SEQ, ACK, LENGTH = 0, 1, 2  # the mailbox header: messages written, messages read, this one's length
VIA_PIPE = -1  # LENGTH when the message went through the side pipe


def spin_safe() -> bool:
    """True where stores reach other cores in program order (x86-64), which the mailboxes need."""
    return platform.machine().lower() in {"x86_64", "amd64"}


def spin_until(ready, alive, check_s: float = 0.001, spin_s: float | None = None, gone: str = "gone") -> None:
    """Spin until ``ready()``, asking ``alive()`` every ``check_s`` seconds (EOFError(``gone``)
    once it is False); after ``spin_s`` seconds (None: never) nap between looks, in growing naps
    (module docstring, "Waiting")."""
    if ready():
        return
    start = last_check = time.perf_counter()
    nap = 20e-6
    while not ready():
        now = time.perf_counter()
        if now - last_check >= check_s:
            last_check = now
            if not alive():
                raise EOFError(gone)
        if spin_s is not None and now - start >= spin_s:
            time.sleep(nap)
            nap = min(2 * nap, 0.001 if now - start < 0.1 else 0.01)


class _Pickler(pickle.Pickler):
    """pickle's, with a plain numeric array as its shape, dtype and bytes (module docstring)."""

    def reducer_override(self, obj):
        if type(obj) is np.ndarray and obj.dtype.kind in "biufc" and obj.flags.c_contiguous:
            return np.ndarray, (obj.shape, obj.dtype.str, bytearray(obj.data))
        return NotImplemented


def dumps(obj) -> bytes:
    """``obj`` pickled as the channel sends it; ``pickle.loads`` reads it."""
    out = io.BytesIO()
    _Pickler(out, protocol=pickle.HIGHEST_PROTOCOL).dump(obj)
    return out.getvalue()


class _Mailbox:
    """One direction: a header of three counters and a byte buffer, both in shared memory."""

    def __init__(self, ctx, capacity: int):
        self.header = ctx.RawArray(ctypes.c_longlong, 3)
        self.buffer = ctx.RawArray(ctypes.c_ubyte, capacity)
        self.capacity = capacity


class SpinConnection:
    """One end of a channel: ``send(obj)``, ``recv()``, ``poll()``, ``close()``, like a
    ``multiprocessing.connection.Connection`` (module docstring)."""

    def __init__(self, outbox: _Mailbox, inbox: _Mailbox, side_pipe, spin_s: float | None, check_s: float = 0.001):
        self._outbox, self._inbox, self._pipe = outbox, inbox, side_pipe
        self.spin_s, self.check_s = spin_s, check_s  # spin_s None: spin for ever (the parent's end)
        self.peer = None  # the parent's end: the worker process, whose death ends a wait
        self.parent_pid = None  # the worker's end: its parent, whose death ends a wait
        self.closed = False
        self._views = None

    def __getstate__(self):  # the mailboxes travel to the child (fork/forkserver/spawn); views do not
        state = dict(self.__dict__)
        state["_views"], state["peer"] = None, None
        return state

    def _memory(self):
        if self._views is None:
            self._views = (memoryview(self._outbox.buffer).cast("B"), memoryview(self._inbox.buffer).cast("B"))
        return self._views

    def _alive(self) -> bool:
        if self.peer is not None:
            return self.peer.is_alive()
        if self.parent_pid is not None:  # not getppid(): a forkserver's child has the server as its parent
            try:
                os.kill(self.parent_pid, 0)
            except ProcessLookupError:
                return False
        return True

    def _wait(self, ready) -> None:
        """Spin until ``ready()``; then nap (worker's end); EOFError when the other side is gone."""
        spin_until(ready, self._alive, self.check_s, self.spin_s, "the other end of the channel has gone")

    def send(self, obj) -> None:
        if self.closed:
            raise OSError("the channel is closed")
        out = self._outbox.header
        self._wait(lambda: out[ACK] == out[SEQ])  # the previous message has been taken
        data = dumps(obj)
        if len(data) <= self._outbox.capacity:
            self._memory()[0][: len(data)] = data
            out[LENGTH] = len(data)
            out[SEQ] = out[SEQ] + 1  # last: the reader sees the message whole
        else:  # flagged first: a long message blocks the pipe until the reader, told, drains it
            out[LENGTH] = VIA_PIPE
            out[SEQ] = out[SEQ] + 1
            self._pipe.send_bytes(data)

    def poll(self, timeout: float = 0.0) -> bool:
        box = self._inbox.header
        end = time.perf_counter() + timeout
        while box[SEQ] == box[ACK]:
            if time.perf_counter() >= end:
                return False
        return True

    def wait(self, also) -> bool:
        """Wait (spin, then nap, as `recv` does) until a message is here (True) or ``also()``
        is (False): a worker waiting for either its next message or a bell beside the channel
        (`scenarios.cycle.shared_step`)."""
        box = self._inbox.header
        self._wait(lambda: box[SEQ] != box[ACK] or also())
        return box[SEQ] != box[ACK]

    def recv(self):
        if self.closed:
            raise OSError("the channel is closed")
        box = self._inbox.header
        self._wait(lambda: box[SEQ] != box[ACK])
        length = box[LENGTH]
        data = self._pipe.recv_bytes() if length == VIA_PIPE else bytes(self._memory()[1][:length])
        box[ACK] = box[ACK] + 1  # the buffer is free again
        return pickle.loads(data)

    def close(self) -> None:
        self.closed = True


def channel_pair(ctx=None, capacity: int = 1 << 20, spin_s: float = 0.005):
    """(parent's end, worker's end) of a new channel, like ``ctx.Pipe()``. The parent's end spins
    while it waits; the worker's end spins for ``spin_s`` and then naps. The worker's end knows
    this process as its parent; set the parent's ``peer`` to the worker process once it is
    started (`gym_vector.SharedMemoryVecEnv` does), so that a dead worker ends a wait."""
    ctx = ctx or mp.get_context()
    down, up = _Mailbox(ctx, capacity), _Mailbox(ctx, capacity)
    parent_pipe, worker_pipe = ctx.Pipe()
    parent = SpinConnection(down, up, parent_pipe, spin_s=None)
    worker = SpinConnection(up, down, worker_pipe, spin_s=spin_s)
    worker.parent_pid = os.getpid()
    return parent, worker

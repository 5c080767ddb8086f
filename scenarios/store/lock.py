"""One sweep per folder at a time: an advisory lock on ``OUT/.lock``.

``flock`` is held by the open file, so the kernel releases it when the process ends in
any way (Ctrl-C, ``kill -9``, a crash): a stale lock never blocks a rerun. The holder's
process id is written into the file so that the refusal can name it.

The kernel releases it only when *every* descriptor of that open file is closed, and a
forked child (a worker of `scenarios.store.parallel`) gets a copy of each: a worker outliving the
sweep would keep the folder locked in the name of a dead process. So a forked child closes
its copies at once (``os.register_at_fork``; closing, not unlocking, which would free the
parent's lock too), and the descriptor is not inherited across ``exec`` either.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path

#: The locks this process holds (their descriptors are closed in a forked child, see above).
_HELD: set[FolderLock] = set()


def _close_in_child() -> None:
    for lock in _HELD:
        try:
            os.close(lock.fd)
        except OSError:
            pass
        lock.fd = -1  # the child's ``__exit__``, if it ever ran one, must not unlock the parent's lock
    _HELD.clear()


os.register_at_fork(after_in_child=_close_in_child)


def _alive(pid: str) -> bool:
    """Whether process ``pid`` (as written in a lock file) still exists."""
    try:
        os.kill(int(pid), 0)
    except ProcessLookupError:
        return False
    except (ValueError, OverflowError, OSError):  # not a number, or another user's process
        return True
    return True


class FolderBusy(RuntimeError):
    """Another process holds the folder's lock."""

    def __init__(self, folder: Path, pid: str):
        self.folder, self.pid = folder, pid
        if not pid:
            who = "another process"
        elif _alive(pid):
            who = f"process {pid}"
        else:  # a process that inherited the lock without the hook above (forked by C code)
            who = f"another process (the lock names process {pid}, which has ended: a child of it?)"
        super().__init__(
            f"{folder}: in use by {who} (another sweep); wait for it to finish, or pass --wait to queue behind it"
        )


class FolderLock:
    """``with FolderLock(out, wait=False): ...``; raises `FolderBusy` unless ``wait``."""

    def __init__(self, folder: Path, wait: bool = False):
        self.folder = Path(folder)
        self.path = self.folder / ".lock"
        self.wait = wait
        self.fd = -1

    def __enter__(self) -> FolderLock:
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT | os.O_CLOEXEC, 0o644)
        _HELD.add(self)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX if self.wait else fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(self.fd, 32, 0).decode(errors="replace").strip()
            self._close()
            raise FolderBusy(self.folder, pid) from None
        except BaseException:  # a signal while waiting with --wait
            self._close()
            raise
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, f"{os.getpid()}\n".encode(), 0)
        return self

    def _close(self) -> None:
        _HELD.discard(self)
        os.close(self.fd)
        self.fd = -1

    def __exit__(self, *exc) -> None:
        if self.fd >= 0:
            os.ftruncate(self.fd, 0)
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            self._close()

"""One sweep per folder at a time: an advisory lock on ``OUT/.lock``.

``flock`` is held by the open file, so the kernel releases it when the process ends in
any way (Ctrl-C, ``kill -9``, a crash): a stale lock never blocks a rerun. The holder's
process id is written into the file so that the refusal can name it.
"""

from __future__ import annotations

import fcntl
import os
from pathlib import Path


class FolderBusy(RuntimeError):
    """Another process holds the folder's lock."""

    def __init__(self, folder: Path, pid: str):
        self.folder, self.pid = folder, pid
        who = f"process {pid}" if pid else "another process"
        super().__init__(f"{folder}: in use by {who} (another sweep); wait for it to finish, "
                         "or pass --wait to queue behind it")


class FolderLock:
    """``with FolderLock(out, wait=False): ...``; raises `FolderBusy` unless ``wait``."""

    def __init__(self, folder: Path, wait: bool = False):
        self.folder = Path(folder)
        self.path = self.folder / ".lock"
        self.wait = wait
        self.fd = -1

    def __enter__(self) -> "FolderLock":
        self.fd = os.open(self.path, os.O_RDWR | os.O_CREAT, 0o644)
        try:
            fcntl.flock(self.fd, fcntl.LOCK_EX if self.wait else fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            pid = os.pread(self.fd, 32, 0).decode(errors="replace").strip()
            os.close(self.fd)
            self.fd = -1
            raise FolderBusy(self.folder, pid) from None
        os.ftruncate(self.fd, 0)
        os.pwrite(self.fd, f"{os.getpid()}\n".encode(), 0)
        return self

    def __exit__(self, *exc) -> None:
        if self.fd >= 0:
            os.ftruncate(self.fd, 0)
            fcntl.flock(self.fd, fcntl.LOCK_UN)
            os.close(self.fd)
            self.fd = -1

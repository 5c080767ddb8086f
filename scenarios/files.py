"""Result files are written whole: to a hidden temporary name beside them, then renamed.

An interrupted run (Ctrl-C, kill -9, a full disk) therefore never leaves a truncated
table, figure or recording under the real name.
"""

from __future__ import annotations

import os
from contextlib import contextmanager
from pathlib import Path
from typing import Iterator


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``, on error it goes.

    The temporary name keeps ``path``'s suffix, so writers that pick a format from the
    suffix (matplotlib, OpenCV) still do.
    """
    path = Path(path)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        yield tmp
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path: str | Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)

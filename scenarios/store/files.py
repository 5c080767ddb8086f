"""Result files are written whole: to a hidden temporary name beside them, then renamed.

An interrupted run (Ctrl-C, kill -9, a full disk) therefore never leaves a truncated
table, figure or recording under the real name. The temporary name is unique
(`tempfile.mkstemp` in the target's folder), so two processes writing the same file at
once do not trample each other's temporary file: the last rename wins, whole.

`check_output_file` and `check_output_folder` let an entry point refuse an output path
before it simulates anything.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path

from robot.errors import quote

# mkstemp creates its file 0600; a result file gets the mode a plain open() would give it.
_UMASK = os.umask(0o022)
os.umask(_UMASK)


#: The folder holding the project's packages (a checkout, or site-packages): file names inside
#: it go into results relative to it, the same on every machine.
REPOSITORY = Path(__file__).resolve().parents[2]


def repository_name(path: str | Path | None) -> str | None:
    """``path`` as results name it: relative to `REPOSITORY` when inside it (``scenarios/layouts/
    1E1Ep.yaml`` in a checkout and in an installed package alike), else relative to the working
    folder when inside that, else as given. POSIX separators."""
    if path is None:
        return None
    resolved = Path(path).resolve()
    for base in (REPOSITORY, Path.cwd().resolve()):
        if resolved.is_relative_to(base):
            return resolved.relative_to(base).as_posix()
    return Path(path).as_posix()


def _shorten(value, limit: int = 200) -> str:
    return quote(value, limit, plain=True)


@contextmanager
def atomic_path(path: str | Path) -> Iterator[Path]:
    """Yield a temporary path to write; on success it replaces ``path``, on error it goes.

    The temporary name (``.<stem>.<random>.tmp<suffix>`` in ``path``'s folder) keeps
    ``path``'s suffix, so writers that pick a format from the suffix (matplotlib,
    OpenCV) still do. The file exists (empty) when the block starts.
    """
    path = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{path.stem}.", suffix=f".tmp{path.suffix}", dir=path.parent)
    tmp = Path(name)
    try:  # from the moment it exists: an interrupt (Ctrl-C, SIGTERM) at any point removes it
        os.close(fd)
        yield tmp
        os.chmod(tmp, 0o666 & ~_UMASK)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_text(path: str | Path, text: str) -> Path:
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


class OutputPathError(ValueError):
    """An output path that cannot be written (a folder where a file is expected, ...)."""


def _probe(folder: Path, what: str, shown: str) -> None:
    """Create and remove a unique file in ``folder``: the only test of writability that
    holds for root, read-only mounts and pseudo file systems alike."""
    try:
        fd, name = tempfile.mkstemp(prefix=".write-probe.", dir=folder)
    except OSError as err:
        raise OutputPathError(
            f"{what} {shown}: cannot write in {_shorten(folder)} ({_shorten(err.strerror or err, 80)})"
        ) from None
    os.close(fd)
    os.unlink(name)


def check_suffix(path: str | Path, what: str, suffixes: Sequence[str]) -> None:
    """Refuse ``path`` unless it ends in one of ``suffixes`` (any case): the writers pick the
    format from it (matplotlib, imageio), and a wrong one fails only after the work is done."""
    suffix = Path(path).suffix
    if suffix.lower() not in suffixes:
        allowed = ", ".join(suffixes[:-1]) + (" or " if len(suffixes) > 1 else "") + suffixes[-1]
        raise OutputPathError(
            f"{what} {_shorten(path)}: must end in {allowed} (got {_shorten(suffix) if suffix else 'no suffix'})"
        )


def check_output_file(path: str | Path, what: str = "output", suffixes: Sequence[str] | None = None) -> Path:
    """Refuse ``path`` as an output file unless its folder exists and can be written,
    ``path`` itself is not a folder and (if ``suffixes`` are given) it ends in one of them.
    Returns the path; raises `OutputPathError`."""
    path = Path(path)
    shown = _shorten(path)
    if suffixes is not None:
        check_suffix(path, what, suffixes)
    if path.is_dir():
        raise OutputPathError(f"{what} {shown} is a folder, not a file")
    parent = path.parent
    if not parent.exists():
        if any(p.exists() and not p.is_dir() for p in parent.parents):
            raise OutputPathError(f"{what} {shown}: a parent of it is a file, not a folder")
        raise OutputPathError(f"{what} {shown}: its folder {_shorten(parent)} does not exist")
    if not parent.is_dir():
        raise OutputPathError(f"{what} {shown}: {_shorten(parent)} is a file, not a folder")
    _probe(parent, what, shown)
    return path


def check_output_folder(path: str | Path, what: str = "output folder") -> Path:
    """Refuse ``path`` as an output folder (created with its missing parents when written)
    unless it is, or can be made, a writable folder: not a file, under no file, and its
    nearest existing ancestor writable. Nothing is created. Raises `OutputPathError`."""
    path = Path(path)
    shown = _shorten(path)
    if path.exists() and not path.is_dir():
        raise OutputPathError(f"{what} {shown} is a file, not a folder")
    existing = path
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        raise OutputPathError(f"{what} {shown}: {_shorten(existing)} is a file, not a folder")
    _probe(existing, what, shown)
    return path

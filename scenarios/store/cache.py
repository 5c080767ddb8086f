"""The per-user cache of computed results (exposure rho, calibrations), keyed by fingerprint.

``$XDG_CACHE_HOME/adaptive-motivation-cbg/`` (or ``~/.cache/...``). Every file in it is
named and stamped with the fingerprint of the settings that produced it
(`scenarios.store.fingerprint`), and read back only when that fingerprint matches; a file that
cannot be read is treated as absent, so a cache can be deleted or damaged at any time.
"""

from __future__ import annotations

import json
import os
import sys
from collections.abc import Callable
from pathlib import Path

from .files import write_text


def cache_dir() -> Path:
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "adaptive-motivation-cbg"


def read_cached(path: Path, fp: str, problem: Callable[[dict], str | None] = lambda d: None) -> dict | None:
    """The JSON object at ``path`` if its ``fingerprint`` is ``fp`` and ``problem(data)`` is
    None; otherwise None (a damaged file with our fingerprint gets one warning)."""
    try:
        data = json.loads(Path(path).read_text(encoding="utf-8"))
    except FileNotFoundError:
        return None
    except (OSError, ValueError, RecursionError) as err:  # RecursionError: JSON nested past the parser's depth
        print(f"warning: {path}: unreadable ({err.__class__.__name__}); ignored and recomputed", file=sys.stderr)
        return None
    if not isinstance(data, dict) or data.get("fingerprint") != fp:
        return None
    why = problem(data)
    if why is not None:
        print(f"warning: {path}: {why}; ignored and recomputed", file=sys.stderr)
        return None
    return data


def write_cached(path: Path, data: dict) -> bool:
    """Write a cache file; a failure (read-only home, full disk) is a warning, not an error."""
    try:
        Path(path).parent.mkdir(parents=True, exist_ok=True)
        write_text(path, json.dumps(data, indent=1, sort_keys=True) + "\n")
        return True
    except OSError as err:
        print(f"warning: could not write the cache file {path} ({err.strerror or err})", file=sys.stderr)
        return False

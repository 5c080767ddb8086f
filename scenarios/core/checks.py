"""Checks of values shared by command-line flags and plan files: one line, InputError."""

from __future__ import annotations

import math
import numbers
from collections.abc import Sequence
from pathlib import Path

from robot.errors import quote
from robot.param_values import is_real
from robot.scenario_schema import MAX_DURATION_S

from .. import CONDITIONS, LAYOUTS, in_paper_order
from .errors import InputError


def shorten(value, limit: int = 80) -> str:
    """``str(value)`` for a message, on one line and cut to ``limit`` characters
    (`robot.errors.quote` without the quotes)."""
    return quote(value, limit, plain=True)


def _prefix(flag: str) -> str:
    return f"{flag}: " if flag else ""


def _shown(value) -> str:
    """A refused value for a message: text quoted (so an empty one shows), numbers as they are."""
    return shorten(repr(value) if isinstance(value, str) else value)


def check_duration(value: float | None, flag: str, maximum: float = MAX_DURATION_S) -> float | None:
    """A duration in seconds from the command line: finite, > 0 and at most ``maximum``
    (`robot.scenario_schema.MAX_DURATION_S`, one day). None (flag not given) passes through."""
    if value is None:
        return None
    if not is_real(value):
        raise InputError(f"{_prefix(flag)}must be a number of seconds (got {_shown(value)})")
    if not math.isfinite(value) or value <= 0:
        raise InputError(f"{_prefix(flag)}must be a finite number of seconds > 0 (got {_shown(value)})")
    if value > maximum:
        raise InputError(f"{_prefix(flag)}must be at most {maximum:g} s (got {shorten(f'{value:g}')})")
    return float(value)


def check_integer(value, flag: str, lo: int, hi: int, note: str = "") -> int:
    """An integer in [lo, hi]: not a bool, nor a float (2.0 too), NaN or infinity; InputError
    naming ``flag`` (and ``note``, what a special value means) otherwise."""
    if isinstance(value, bool) or not isinstance(value, numbers.Integral) or not lo <= value <= hi:
        raise InputError(f"{_prefix(flag)}must be an integer in [{lo}, {hi}]{note} (got {_shown(value)})")
    return int(value)


def check_number(value, flag: str, lo: float, hi: float, above: bool = False) -> float:
    """A finite real number (not a bool) in [lo, hi], or in (lo, hi] with ``above``; InputError
    naming ``flag`` otherwise."""
    if is_real(value) and math.isfinite(value) and (value > lo if above else value >= lo) and value <= hi:
        return float(value)
    bounds = f"> {lo:g} and at most {hi:g}" if above else f"in [{lo:g}, {hi:g}]"
    raise InputError(f"{_prefix(flag)}must be a number {bounds} (got {_shown(value)})")


def layout_names() -> tuple[str, ...]:
    """The shipped scenarios (``scenarios/layouts/*.yaml``): the paper's conditions first."""
    return tuple(in_paper_order(sorted(p.stem for p in LAYOUTS.glob("*.yaml"))))


def scenario_file(value: str) -> Path:
    """The scenario file a ``--scenario`` names: the file at that path when there is one, else
    the shipped scenario of that name (`layout_names`, from any folder), else InputError."""
    path = Path(value)
    if path.exists() or value not in layout_names():
        if not path.exists():
            raise InputError(
                f"{shorten(value, 200)}: no such file, nor a shipped scenario ({', '.join(layout_names())})"
            )
        return path
    return LAYOUTS / f"{value}.yaml"


def check_conditions(names: Sequence[str], flag: str = "", allowed: Sequence[str] = CONDITIONS) -> None:
    """Refuse any name that is not one of ``allowed`` (default: the paper's conditions, `scenarios.CONDITIONS`)."""
    for name in names:
        if name not in allowed:
            prefix = f"{flag}: " if flag else ""
            raise InputError(f"{prefix}unknown condition {shorten(repr(name))}; allowed: {', '.join(allowed)}")

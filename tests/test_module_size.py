"""Modules of one job: none of the packages' modules over `LIMIT` lines (issue 21, item 3).

`STILL_OVER` names the modules not yet split, with their length when the limit was set. The
list only shrinks: a module not on it may not grow past the limit, and a module on it that has
been split must leave the list (so that it cannot grow back unnoticed)."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("robot", "selection", "behaviours", "scenarios")
LIMIT = 300
#: Modules still over the limit (path: lines when listed). Remove a module once it is split.
STILL_OVER = {}


def _lengths() -> dict[str, int]:
    return {
        path.relative_to(ROOT).as_posix(): len(path.read_text().splitlines())
        for package in PACKAGES
        for path in (ROOT / package).rglob("*.py")
    }


def test_no_new_module_is_over_the_limit():
    over = {p: n for p, n in _lengths().items() if n > LIMIT and p not in STILL_OVER}
    assert not over, f"split these modules (at most {LIMIT} lines each): {over}"


@pytest.mark.parametrize("path", sorted(STILL_OVER))
def test_a_listed_module_does_not_grow_and_leaves_the_list_once_split(path):
    lines = _lengths().get(path)
    assert lines is not None, f"{path} is gone: remove it from STILL_OVER"
    assert lines > LIMIT, f"{path} has {lines} lines, within the limit: remove it from STILL_OVER"
    assert lines <= STILL_OVER[path], f"{path} grew from {STILL_OVER[path]} to {lines} lines: split it"

"""Modules of one job: none of the packages' modules over `LIMIT` lines (issue 21, item 3)."""

from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("robot", "selection", "behaviours", "scenarios")
LIMIT = 300


def test_no_module_is_over_the_limit():
    lengths = {
        path.relative_to(ROOT).as_posix(): len(path.read_text().splitlines())
        for package in PACKAGES
        for path in (ROOT / package).rglob("*.py")
    }
    assert len(lengths) > 100  # the packages were found
    over = {p: n for p, n in lengths.items() if n > LIMIT}
    assert not over, f"split these modules (at most {LIMIT} lines each): {over}"

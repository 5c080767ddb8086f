"""Command-line checks that need the mind's parts (the base `scenarios.cli` imports none of them).

The numeric and path flags every command shares are defined once in `scenarios.options`."""

from __future__ import annotations

from collections.abc import Sequence

from selection.plugins import SelectorError

from .cli import UsageError
from .cycle.settings import check_selector


def check_selector_flags(names: Sequence[str | None], flag: str = "--selector") -> None:
    """Refuse a selector that is neither built in nor an importable plug-in, before anything runs."""
    for name in names:
        if name is None:
            continue
        try:
            check_selector(name)
        except (ValueError, SelectorError) as err:
            raise UsageError(f"{flag}: {err}") from None

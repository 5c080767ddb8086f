"""The records a report counts: a sweep folder's planned settings and its records of them.

Only the trials of the folder's planned settings are counted: a record is used when its
fingerprint is one of those in ``manifest.json`` (once, even if the file holds it twice);
lines that are not complete records are skipped and named in one warning (`planned_records`).
Conditions of the manifest with the same settings have the same trials, counted once
(`merged_conditions`). `ReportError`: the folder cannot be reported on. Read by the report
(`scenarios.analysis.report`), the drive comparison (`scenarios.analysis.drives`) and a
study's summary; no simulator.
"""

from __future__ import annotations

from pathlib import Path

from ..store.fingerprint import digest
from ..store.result_files import MANIFEST, read_folder, read_manifest


class ReportError(ValueError):
    """The folder cannot be reported on (no manifest, no usable trial, a corrupt file)."""


def planned_records(out: Path, warn=None) -> tuple[dict, list[dict]]:
    """(the folder's planned settings, its valid records of those settings, one per trial)."""
    out = Path(out)
    try:
        manifest = read_manifest(out)
    except ValueError as err:
        raise ReportError(str(err)) from None
    if manifest is None:
        raise ReportError(
            f"{out}: no {MANIFEST} (not a sweep folder, or made before fingerprints: see python -m scenarios.migrate)"
        )
    planned = set(manifest["fingerprints"])
    records = [r for r in read_folder(out, warn) if r["fingerprint"] in planned]
    return manifest["settings"], records


def merged_conditions(settings: dict) -> list[tuple[str, str]]:
    """Pairs (first, later) of the manifest's conditions with the same settings: their trials
    have the same fingerprints, so the report counts them once, in one row. Plans made now
    refuse such conditions (`scenarios.procedures.sweep_plan.check_distinct`); a folder made before may hold them."""
    first_of: dict[str, str] = {}
    pairs = []
    for condition, cond_settings in settings.get("conditions", {}).items():
        first = first_of.setdefault(digest(cond_settings), condition)
        if first != condition:
            pairs.append((first, condition))
    return pairs

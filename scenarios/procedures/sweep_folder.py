"""A sweep's folder holds exactly one experiment; `claim` makes a folder that of a plan.

``manifest.json`` is written once, when the folder is first used (`write_manifest`): the
settings of the experiment (every condition's full settings, see
`scenarios.store.fingerprint`; the seeds, models, selector, duration, project version), the
sources of its values and the fingerprint of every planned trial. A later sweep into the
folder with other settings is refused (`SettingsMismatch`, naming the settings that differ)
unless it asks to start afresh, which moves the old files aside into ``old-<time>/``
(`set_aside`); nothing is ever deleted.
"""

from __future__ import annotations

import json
import shutil
import time
from collections.abc import Sequence
from pathlib import Path

from ..core.errors import SettingsMismatch
from ..core.portable import environment
from ..store.files import write_text
from ..store.fingerprint import describe_diff, diff
from ..store.result_files import ERRORS, MANIFEST, RESULTS, read_manifest
from .sweep_plan import Plan

#: Files and folders of an experiment, moved aside together by a fresh start.
EXPERIMENT_FILES = (
    MANIFEST,
    RESULTS,
    ERRORS,
    "runs.jsonl",
    "table1.md",
    "table1.csv",
    "survival.png",
    "consumption.png",
    "action_shares.png",
    "choice",
)


def write_manifest(out: Path, the_plan: Plan, command: Sequence[str] | None = None) -> Path:
    data = {
        "settings": the_plan.settings,
        "sources": the_plan.sources,  # where each value not a default came from (not compared)
        "fingerprints": the_plan.fingerprints,
        "created": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
        "command": list(command or []),
        "environment": environment(),
    }  # the numerics and package versions that made it
    return write_text(Path(out) / MANIFEST, json.dumps(data, indent=1, sort_keys=True) + "\n")


def set_aside(out: Path) -> Path | None:
    """Move the folder's experiment files into ``old-<time>/``; return it (None if nothing)."""
    out = Path(out)
    present = [out / name for name in EXPERIMENT_FILES if (out / name).exists()]
    if not present:
        return None
    aside = out / time.strftime("old-%Y%m%d-%H%M%S")
    n = 1
    while aside.exists():
        n += 1
        aside = out / time.strftime(f"old-%Y%m%d-%H%M%S-{n}")
    aside.mkdir()
    for p in present:
        shutil.move(str(p), str(aside / p.name))
    return aside


def claim(out: Path, the_plan: Plan, fresh: bool = False, command: Sequence[str] | None = None) -> Path | None:
    """Make ``out`` the folder of ``the_plan``: check or write its manifest.

    Refuses (`SettingsMismatch`) a folder that holds another experiment, or results made
    before manifests existed, unless ``fresh``, which sets its files aside first (returns
    where they went)."""
    out = Path(out)
    aside = set_aside(out) if fresh else None
    manifest = read_manifest(out)
    how = "use another --out, or --fresh to move the old files aside and start afresh"
    if manifest is None:
        if (out / RESULTS).exists() and (out / RESULTS).stat().st_size:
            raise SettingsMismatch(
                f"{out}: holds results but no {MANIFEST} (made before fingerprints); {how}, "
                "or check and stamp them with python -m scenarios.migrate"
            )
        write_manifest(out, the_plan, command)
        return aside
    differences = diff(manifest["settings"], the_plan.settings)
    top = {key for key, _, _ in differences if "." not in key}
    # each condition's settings repeat the selector, duration and version: name them once
    differences = [d for d in differences if not (d[0].startswith("conditions.") and d[0].rsplit(".", 1)[-1] in top)]
    if differences:
        raise SettingsMismatch(f"{out}: holds another experiment, settings differ: {describe_diff(differences)}; {how}")
    return aside

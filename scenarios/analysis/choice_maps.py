"""The choice maps made for an experiment (Coninx et al., Fig. 6): which of ``OUT/choice/`` a
report uses, and their grid in words.

A map carries the key of the experiment it was made for (`choice_key`: the fingerprint of its
selector, parameters, version and grid, `EXPERIMENT_GRID`); `choice_summaries` keeps only the
maps of ``OUT/choice/`` that carry the experiment's key and state its selector and grid, and
leaves any other out with one warning naming it (issue 18, item 3). The maps kept are
tabulated in ``table1.md`` (`scenarios.analysis.table1`) and scored as claim (e)
(`scenarios.analysis.choice_claim`). No simulator.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path

from .. import CONDITIONS
from ..store.fingerprint import digest

#: The grid of the choice maps an experiment makes (``scenarios.experiment --choice``, a study's
#: ``choice:``), in the shipped arena: what `choice_key` asks of a map.
EXPERIMENT_GRID = {"step": 0.1, "seed": 0, "time_limit_s": 60.0}


def choice_key(settings: Mapping) -> str:
    """The key a choice map must carry (its summary's ``experiment``) for the report of the
    experiment whose planned settings (its manifest's) are ``settings`` to use it: the
    fingerprint of what makes the experiment's maps, i.e. its selector, its parameters (each
    condition's selection parameters, which hold the parameter set's content, and the
    parameter set's name), the project version, the grid (`EXPERIMENT_GRID`) and a drive model
    imposed on it (``--body``)."""
    conditions = settings.get("conditions") or {}
    key = {
        "kind": "choice-maps-of-an-experiment",
        "selector": settings.get("selector"),
        "selectors": settings.get("selectors"),
        "parameter_set": settings.get("parameter_set"),
        "selection": {c: v.get("selection") if isinstance(v, Mapping) else None for c, v in conditions.items()},
        "version": settings.get("version"),
        "grid": EXPERIMENT_GRID,
    }
    if settings.get("drive") is not None:  # a drive model imposed (``--body``): its maps are made with it
        key["drive"] = settings["drive"]
    return digest(key)


def choice_summaries(out: Path, settings: Mapping, warn=None) -> list[dict]:
    """The choice maps in ``out/choice/`` made for this experiment: a summary is used only if
    it carries the experiment's `choice_key` (its selector, parameters and grid) and states
    that selector and grid itself; any other
    (a map made by hand with ``choice_test --grid``, another experiment's) is left out with
    one warning naming it."""
    found = []
    key = choice_key(settings)
    for label in ("rho0", *CONDITIONS):
        path = out / "choice" / f"choice_{label}.json"
        if not path.exists():
            continue
        try:
            data = json.loads(path.read_text(encoding="utf-8"))
            float(data["share_E"]), float(data["share_Ep"]), float(data["share_none"]), str(data["exposure"])
            int(data["cells"])
        except (OSError, ValueError, KeyError, TypeError) as err:
            if warn is not None:
                warn(f"warning: {path}: not a choice-map summary ({err.__class__.__name__}); left out of the report")
            continue
        made_here = (
            data.get("experiment") == key
            and data["exposure"] == label
            and data.get("selector") == settings.get("selector")
            and all(data.get(k) == v for k, v in EXPERIMENT_GRID.items())
        )
        if not made_here:
            if warn is not None:
                made = ", ".join(
                    f"{k} {data.get(k)}" for k in ("selector", "parameter_set", "step", "seed", "time_limit_s")
                )
                warn(
                    f"warning: {path}: not made for this experiment (its selector, parameters or grid: {made}; "
                    f"rerun the experiment with --choice to make its maps); left out of the report"
                )
            continue
        found.append(data)
    return found


def grid_text(summary: Mapping) -> str:
    """The grid of a choice map in words: "9 × 9 (E, Ep) cells (step 0.1)"."""
    cells = int(summary["cells"])
    side = math.isqrt(cells)
    size = f"{side} × {side}" if side * side == cells else str(cells)
    step = summary.get("step")
    return f"{size} (E, Ep) cells" + ("" if step is None else f" (grid step {float(step):g})")

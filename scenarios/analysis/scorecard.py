"""The claims scorecard: every claim's checks and verdict, the effect sizes, and the settings.

`scorecard` puts together claims (a)-(d) (`scenarios.analysis.claims`, with the criteria fixed
before any exploration, issue 9), claim (e) (`scenarios.analysis.choice_claim`), the effect
sizes beside the paper's (`scenarios.analysis.effect_sizes`, reported, not targeted) and the
folder's planned settings, with which seed set they are: the reported seeds (0-49) or
exploration seeds (>= 1000). ``python -m scenarios.report DIR`` writes it as ``claims.md`` and
``claims.json`` (`scenarios.analysis.scorecard_render`). No simulator.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

from .choice_claim import claim_e
from .claims import claim_a, claim_b, claim_c, claim_d
from .effect_sizes import effect_sizes

REPORTED_SEEDS = range(0, 50)
EXPLORATION_SEED_MIN = 1000


def seed_set(seeds: Iterable[int]) -> str:
    """Which seed set: the reported seeds (0-49), exploration seeds (>= 1000), or another set."""
    seeds = set(int(s) for s in seeds)
    if not seeds:
        return "no seeds"
    if seeds <= set(REPORTED_SEEDS):
        return "reported"
    if min(seeds) >= EXPLORATION_SEED_MIN:
        return "exploration"
    return "mixed" if seeds & set(REPORTED_SEEDS) else "other"


def settings_summary(settings: dict | None, records: Sequence[dict]) -> dict:
    settings = settings or {}
    used = sorted({int(r["seed"]) for r in records})
    planned = [int(s) for s in settings.get("seeds", used)]
    return {
        "selector": settings.get("selector"),
        "duration_s": settings.get("duration_s"),
        "seeds": planned,
        "seeds_in_records": used,
        "seed_set": seed_set(planned),
        "version": settings.get("version"),
        "trials": len(records),
    }


def scorecard(records: Sequence[dict], choice: dict | None = None, settings: dict | None = None) -> dict:
    """Every claim's checks and verdict, the effect sizes, and the folder's planned settings."""
    records = list(records)
    claims = [claim_a(records), claim_b(records), claim_c(records), claim_d(records), claim_e(choice or {})]
    return {"claims": claims, "effect_sizes": effect_sizes(records), "settings": settings_summary(settings, records)}

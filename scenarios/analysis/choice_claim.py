"""Claim (e), the choice test (Coninx et al., Fig. 6), scored from the choice maps.

(e) choice maps: the share of cells choosing E lower after 4E1Ep and higher after 1E4Ep
than after 1E1Ep, and each map used has been run in the arena and its mirror image with at
most 10 % of the cells answering differently (``split_share`` <= 0.10). A map without
``split_share`` fails (e) with "maps not mirrored"; a missing map makes (e) not testable.
The rho0 map (before any exposure) is only shown.

The criterion was fixed before any exploration (issue 9), with the others, in
`scenarios.analysis.claims` (its thresholds `CHOICE_MAPS` and `SPLIT_MAX` are there). A pure
function of a dict of choice-map summaries keyed by exposure label (no simulator).
"""

from __future__ import annotations

from .claim_stats import check, combine
from .claims import CHOICE_MAPS, SPLIT_MAX, claim_result


def mirrored_share_e(summary: dict) -> float | None:
    """The E share of the mirror-image map, if the summary carries one."""
    mirror = summary.get("mirror")
    if isinstance(mirror, dict) and "share_E" in mirror:
        return float(mirror["share_E"])
    if "share_E_mirrored" in summary:
        return float(summary["share_E_mirrored"])
    return None


def claim_e(choice: dict) -> dict:
    """``choice``: {exposure label: choice-map summary (share_E, ..., optionally split_share)}."""
    missing = [m for m in CHOICE_MAPS if m not in choice]
    if missing:
        return claim_result("e", [], None, "not testable: choice maps missing: " + ", ".join(missing))
    e = {m: float(choice[m]["share_E"]) for m in CHOICE_MAPS}
    checks = [
        check(
            "E share after 4E1Ep lower than after 1E1Ep",
            "share_E(4E1Ep) - share_E(1E1Ep)",
            e["4E1Ep"] - e["1E1Ep"],
            "< 0",
            e["4E1Ep"] < e["1E1Ep"],
            f"4E1Ep {e['4E1Ep']:.1%}, 1E1Ep {e['1E1Ep']:.1%}",
        ),
        check(
            "E share after 1E4Ep higher than after 1E1Ep",
            "share_E(1E4Ep) - share_E(1E1Ep)",
            e["1E4Ep"] - e["1E1Ep"],
            "> 0",
            e["1E4Ep"] > e["1E1Ep"],
            f"1E4Ep {e['1E4Ep']:.1%}, 1E1Ep {e['1E1Ep']:.1%}",
        ),
    ]
    unmirrored = []
    for m in CHOICE_MAPS:
        split = choice[m].get("split_share")
        mirrored = mirrored_share_e(choice[m])
        extra = "" if mirrored is None else f"; E share of the mirrored map {mirrored:.1%}"
        if split is None:
            unmirrored.append(m)
            checks.append(
                check(
                    f"map {m} survives mirroring",
                    "split_share",
                    None,
                    "<= 0.10",
                    False,
                    "maps not mirrored: the map was not run in the arena's mirror image" + extra,
                )
            )
        else:
            split = float(split)
            checks.append(
                check(
                    f"map {m} survives mirroring",
                    "split_share",
                    split,
                    "<= 0.10",
                    split <= SPLIT_MAX + 1e-12,
                    f"{split:.1%} of the cells answer differently in the mirror image" + extra,
                )
            )
    if "rho0" in choice:
        split = choice["rho0"].get("split_share")
        rho0 = f"; rho0 (shown, not used): E share {float(choice['rho0']['share_E']):.1%}" + (
            "" if split is None else f", split share {float(split):.1%}"
        )
    else:
        rho0 = ""
    passed = combine(checks)
    if unmirrored:
        note = (
            "FAIL: maps not mirrored (" + ", ".join(unmirrored) + "); a choice is a choice only if it survives "
            "mirroring, and the criterion requires it"
        )
        directions = [c["pass"] for c in checks[:2]]
        note += "; the directions " + ("hold" if all(directions) else "do not hold") + " in the unmirrored maps"
    else:
        failing = [c["name"] for c in checks if c["pass"] is False]
        note = "all checks pass" if passed else "fails: " + "; ".join(failing)
    return claim_result("e", checks, passed, note + rho0)

"""A study's summary: one row per variant (its verdicts, survival, Sleep and idle shares,
C_Ep: `summarise_variant`, or `summarise_folder` from the variant's folder) and the Markdown
that puts every variant's row side by side (`render_summary`).
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

from ..analysis import claim_stats
from ..analysis.records import planned_records
from ..store.result_files import read_json_object


def summarise_folder(folder: Path, name: str, changes: Mapping, calibration=None, counts=None) -> dict:
    """`summarise_variant` of a variant folder's scorecard and planned records."""
    card = read_json_object(
        folder / "claims.json",
        "a claims scorecard",
        {"claims": list, "effect_sizes": dict},
        f"rebuild it: python -m scenarios.report {folder}",
    )
    return summarise_variant(name, changes, card, planned_records(folder)[1], calibration, counts or {})


def records_version(records: Sequence[Mapping]) -> str:
    """The project version(s) that made ``records`` ("0.3.0", or "0.2.0, 0.3.0" for a mixed folder)."""
    return ", ".join(sorted({str(r.get("version", "?")) for r in records})) or "?"


def with_versions(rows: Sequence[dict], out: Path) -> list[dict]:
    """``rows`` of a summary made before rows carried the version, each given its folder's."""
    return [
        row if row.get("version") else {**row, "version": records_version(planned_records(out / row["variant"])[1])}
        for row in rows
    ]


def summarise_variant(name: str, changes: Mapping, card: dict, records: Sequence[dict], calibration, counts) -> dict:
    """One row of the study's summary: verdicts, survival, Sleep and idle shares, C_Ep."""
    g = claim_stats.groups(records)
    row: dict[str, Any] = {
        "variant": name,
        "changes": changes,
        "verdicts": {c["id"]: c["pass"] for c in card["claims"]},
        "effect_sizes": {k: v["ours"] for k, v in card["effect_sizes"].items()},
        "calibration": None if calibration is None else {k: calibration[k] for k in ("a_ref_E", "a_ref_Ep", "periods")},
        "trials_run": counts.get("ran"),
        "wall_s": counts.get("wall_s"),
        "version": records_version(records),
    }
    for (condition, model), rs in sorted(g.items()):
        survivors = [r for r in rs if r["survived"]]
        row[f"{condition}_{model}"] = {
            "n": len(rs),
            "survived": len(survivors),
            "sleep": claim_stats.mean_share(rs, "Sleep"),
            "idle": claim_stats.mean_share(rs, "none"),
            "c_ep": sum(r["ep_consumption_rate"] for r in rs) / len(rs),
            "c_ep_survivors": (
                sum(r["ep_consumption_rate"] for r in survivors) / len(survivors) if survivors else None
            ),
        }
    return row


def _v(passed) -> str:
    return "–" if passed is None else "PASS" if passed else "fail"


def _f(x, fmt="{:.1%}") -> str:
    return "–" if x is None else fmt.format(x)


def render_summary(plan: dict, rows: Sequence[dict], left_out: Sequence[str] = ()) -> str:
    """The summary's Markdown; ``left_out``: variants whose folders hold rows this plan did not make."""
    seeds = plan["seeds"]
    made = records_version([{"version": v} for r in rows for v in str(r.get("version", "?")).split(", ")])
    lines = [
        f"# Study summary ({len(rows)} variants)",
        "",
        f"Made by project version {made} (the variants' records).",
        "",
        f"Base {plan['base'].name}; conditions {', '.join(plan['conditions'])}; seeds {seeds[0]}..{seeds[-1]} "
        f"({len(seeds)}); {plan['duration_s']:g} s per trial; a_ref re-measured per variant: "
        f"{'yes, ' + str(plan['calibrate_seeds']) + ' seeds' if plan['calibrate_seeds'] else 'no'}.",
        "",
        plan.get("note", "").strip(),
        "",
        "| variant | (a) | (b) | (c) | (d) | (e) | 4E1Ep survived NA→A | Sleep 4E1Ep NA→A | idle 4E1Ep A | "
        "C_Ep survivors 4E1Ep NA→A | 1E1Ep survived NA→A | 1E4Ep survived NA→A | Sleep ratio | C_Ep fall |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in rows:
        v = r["verdicts"]
        na, a = r.get("4E1Ep_NA", {}), r.get("4E1Ep_A", {})

        def surv(c):
            x, y = r.get(f"{c}_NA"), r.get(f"{c}_A")
            return "–" if not x or not y else f"{x['survived']}/{x['n']} → {y['survived']}/{y['n']}"

        lines.append(
            f"| {r['variant']} | {_v(v.get('a'))} | {_v(v.get('b'))} | {_v(v.get('c'))} | {_v(v.get('d'))} | "
            f"{_v(v.get('e'))} | {surv('4E1Ep')} | {_f(na.get('sleep'))} → {_f(a.get('sleep'))} | "
            f"{_f(a.get('idle'))} | {_f(na.get('c_ep_survivors'), '{:.5f}')} → {_f(a.get('c_ep_survivors'), '{:.5f}')} | "
            f"{surv('1E1Ep')} | {surv('1E4Ep')} | {_f(r['effect_sizes'].get('sleep_ratio_4E1Ep'), '{:.2f}')} | "
            f"{_f(r['effect_sizes'].get('c_ep_relative_fall_4E1Ep'))} |"
        )
    lines += [
        "",
        "Each variant's parameters, scorecard (claims.md) and records are in its folder. "
        "(e) is scored only for the variants with choice maps.",
        "",
    ]
    if left_out:
        lines += [
            f"Not in this summary: {', '.join(left_out)}: their folders hold results of another plan (or "
            "of a run before study rows were fingerprinted); run them with --only to add them.",
            "",
        ]
    lines += ["| variant | changes from the base |", "|---|---|"]
    lines += [f"| {r['variant']} | `{json.dumps(r['changes'], sort_keys=True)}` |" for r in rows]
    return "\n".join(lines) + "\n"

"""The claims scorecard written out: ``claims.md`` (tables of checks, one section a claim) and
``claims.json``, and the one-line-per-claim PASS/FAIL table the report prints.

The card is `scenarios.analysis.scorecard.scorecard`'s; the page states which seed set it was
scored on (a warning for the reported seeds 0-49) and that the criteria were fixed before any
exploration (issue 9; `scenarios/analysis/claims.py`).
"""

from __future__ import annotations

import json


def verdict(passed: bool | None) -> str:
    return "NOT TESTABLE" if passed is None else "PASS" if passed else "FAIL"


def _fmt(v) -> str:
    if v is None:
        return "n/a"
    if isinstance(v, list):
        return json.dumps(v)
    v = float(v)
    if v != 0 and abs(v) < 0.001:
        return f"{v:.2e}"
    return f"{v:.4g}"


def _seed_words(summary: dict) -> str:
    kind = summary["seed_set"]
    seeds = summary["seeds"]
    span = f"{min(seeds)}..{max(seeds)}" if seeds else "none"
    if kind == "reported":
        return f"**Warning: seeds {span} are the REPORTED seeds (0–49), not exploration seeds (>= 1000).**"
    if kind == "exploration":
        return f"**Seeds {span}: EXPLORATION seeds (>= 1000), not the reported set (0–49).**"
    if kind == "mixed":
        return f"**Seeds {span}: a MIX that includes reported seeds (0–49) with others.**"
    return f"**Seeds {span}: neither the reported set (0–49) nor the exploration set (>= 1000).**"


def _cell(text) -> str:
    """Text for a Markdown table cell (a literal | would end the cell)."""
    return str(text).replace("|", "\\|")


def summary_table(card: dict) -> str:
    """The one-line-per-claim PASS/FAIL table (also printed by the report)."""
    lines = ["| claim | verdict | note |", "|---|---|---|"]
    for c in card["claims"]:
        lines.append(f"| ({c['id']}) | {verdict(c['pass'])} | {_cell(c['note'])} |")
    return "\n".join(lines)


def render_markdown(card: dict) -> str:
    s = card["settings"]
    duration = "?" if s["duration_s"] is None else f"{s['duration_s']:g}"
    md = [
        "# The paper's claims, scored",
        "",
        _seed_words(s),
        "",
        f"Planned settings (manifest.json): selector {s['selector']}, duration {duration} s, "
        f"{len(s['seeds'])} seeds, project version {s['version']}; {s['trials']} trials counted "
        f"from {len(s['seeds_in_records'])} seeds.",
        "",
        "The criteria were fixed before any exploration (issue 9; `scenarios/analysis/claims.py`): KS is the two-sample "
        "two-sided `scipy.stats.ks_2samp`, Fisher the two-sided `scipy.stats.fisher_exact`.",
        "",
        "## Summary",
        "",
        summary_table(card),
        "",
    ]
    for c in card["claims"]:
        md += [f"## ({c['id']}) {verdict(c['pass'])}", "", f"> {c['claim']}", ""]
        if c["checks"]:
            md += ["| check | statistic | value | threshold | result | detail |", "|---|---|---|---|---|---|"]
            for k in c["checks"]:
                md.append(
                    f"| {_cell(k['name'])} | {_cell(k['statistic'])} | {_fmt(k['value'])} | "
                    f"{_cell(k['threshold'])} | {verdict(k['pass'])} | {_cell(k.get('detail', ''))} |"
                )
            md.append("")
        md += [f"Note: {c['note']}.", ""]
    md += [
        "## Effect sizes beside the paper's (reported, not targeted)",
        "",
        "| effect | ours | paper |",
        "|---|---|---|",
    ]
    for e in card["effect_sizes"].values():
        md.append(f"| {e['what']} | {_fmt(e['ours'])} | {_fmt(e['paper'])} |")
    if not card["effect_sizes"]:
        md.append("| (4E1Ep and 1E4Ep not run) | n/a | n/a |")
    return "\n".join(md) + "\n"


def render_json(card: dict) -> str:
    return json.dumps(card, indent=1, allow_nan=False) + "\n"

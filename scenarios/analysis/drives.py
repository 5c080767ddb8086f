"""The two drive models side by side, from the records of one sweep that ran both.

    python -m scenarios.drives results/drives

A sweep whose conditions hold each layout with both drives (``1E1Ep`` and
``scenarios/layouts/kinematic/1E1Ep.yaml``, say: the same scenario name, the same seeds)
gives per scenario and model (NA, A) one row per drive: trials, survivors, mean and sd of the
survival time, mean C_Ep (Ep consumed per second alive), the Sleep and idle shares (mean and
between-environment sd), the share of stalled cycles (kinematic only); and the kinematic
robot against the wheeled one: a two-sided Fisher exact test of the survivor counts and
two-sample Kolmogorov-Smirnov tests of the survival times and of C_Ep (the comparison
results/drives/PLAN.md fixed before the run). Writes ``drives.md`` and ``drives.csv`` into
the folder. Analysis from the records alone: imports no simulator.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from scipy.stats import fisher_exact, ks_2samp

from .. import in_paper_order
from ..store.files import atomic_path, write_text
from .records import ReportError, planned_records

DRIVES = ("dynamic", "kinematic")
COLUMNS = (
    "scenario",
    "model",
    "drive",
    "trials",
    "survived",
    "T_mean",
    "T_sd",
    "C_Ep",
    "sleep",
    "sleep_sd",
    "idle",
    "idle_sd",
    "stalled",
    "fisher_p",
    "ks_T_p",
    "ks_C_p",
)


def drive_of(record: Mapping) -> str:
    """The drive model a record's trial ran (records of the wheeled drive do not name it)."""
    body = (record.get("parameters") or {}).get("body") or {}
    return (body.get("drive") or {}).get("model", "dynamic")


def rows_of(records: Sequence[Mapping]) -> list[dict]:
    """One row per (scenario, model, drive), the kinematic rows carrying the tests against the wheeled."""
    groups: dict = {}
    for r in records:
        groups.setdefault((r["scenario"], r["model"], drive_of(r)), []).append(r)
    rows = []
    for scenario in in_paper_order(sorted({k[0] for k in groups})):
        for model in ("NA", "A"):
            base = sorted(groups.get((scenario, model, "dynamic"), []), key=lambda r: r["seed"])
            for drive in DRIVES:
                rs = sorted(groups.get((scenario, model, drive), []), key=lambda r: r["seed"])
                if rs:
                    rows.append(_row(scenario, model, drive, rs, base if drive == "kinematic" else []))
    return rows


def _row(scenario: str, model: str, drive: str, rs: list, base: list) -> dict:
    T = np.array([r["survival_time_s"] for r in rs], float)
    C = np.array([r["ep_consumption_rate"] for r in rs], float)
    sleep = np.array([r["action_share"].get("Sleep", 0.0) for r in rs])
    idle = np.array([r["action_share"].get("none", 0.0) for r in rs])
    stalls = [r["stall_share"] for r in rs if r.get("stall_share") is not None]
    row = {
        "scenario": scenario,
        "model": model,
        "drive": drive,
        "trials": len(rs),
        "survived": int(sum(r["survived"] for r in rs)),
        "T_mean": float(T.mean()),
        "T_sd": float(T.std(ddof=1)) if len(T) > 1 else 0.0,
        "C_Ep": float(C.mean()),
        "sleep": float(sleep.mean()),
        "sleep_sd": float(sleep.std(ddof=1)) if len(rs) > 1 else 0.0,
        "idle": float(idle.mean()),
        "idle_sd": float(idle.std(ddof=1)) if len(rs) > 1 else 0.0,
        "stalled": float(np.mean(stalls)) if stalls else None,
        "seeds": [r["seed"] for r in rs],
        "fisher_p": None,
        "ks_T_p": None,
        "ks_C_p": None,
    }
    if base:
        bT = np.array([r["survival_time_s"] for r in base], float)
        bC = np.array([r["ep_consumption_rate"] for r in base], float)
        b_alive = int(sum(r["survived"] for r in base))
        row["fisher_p"] = float(
            fisher_exact([[row["survived"], len(rs) - row["survived"]], [b_alive, len(base) - b_alive]])[1]
        )
        row["ks_T_p"] = float(ks_2samp(T, bT).pvalue)
        row["ks_C_p"] = float(ks_2samp(C, bC).pvalue)
        row["paired"] = [r["seed"] for r in base] == row["seeds"]
    return row


def _p(value) -> str:
    if value is None:
        return ""
    return "< 0.001" if value < 0.001 else f"{value:.3f}"


def markdown(rows: Sequence[dict], settings: Mapping) -> str:
    seeds = sorted({s for r in rows for s in r["seeds"]})
    lines = [
        "# The wheeled and the kinematic robot side by side",
        "",
        f"Seeds {seeds[0]}-{seeds[-1]} ({len(seeds)} environments, the same for both drives), version "
        f"{settings.get('version')}, selector {settings.get('selector')}, {settings.get('duration_s'):g} s a "
        "trial. Tests of the kinematic robot against the wheeled one in the same scenario and model: Fisher "
        "(survivors, two-sided), KS (survival time T, C_Ep). Shares are means over environments (sd).",
        "",
        "| scenario | model | drive | survived | mean T (sd) | C_Ep | Sleep (sd) | idle (sd) | stalled | "
        "Fisher p | KS T p | KS C_Ep p |",
        "|---" * 12 + "|",
    ]
    for r in rows:
        stalled = "" if r["stalled"] is None else f"{r['stalled']:.1%}"
        lines.append(
            f"| {r['scenario']} | {r['model']} | {r['drive']} | {r['survived']}/{r['trials']} | "
            f"{r['T_mean']:.0f} ({r['T_sd']:.0f}) | {r['C_Ep']:.4f} | {r['sleep']:.1%} ({r['sleep_sd']:.1%}) | "
            f"{r['idle']:.1%} ({r['idle_sd']:.1%}) | {stalled} | {_p(r['fisher_p'])} | {_p(r['ks_T_p'])} | "
            f"{_p(r['ks_C_p'])} |"
        )
    return "\n".join(lines) + "\n"


def write(out: Path) -> list[Path]:
    """drives.md and drives.csv of the sweep folder ``out``; ReportError if it has no such pairs."""
    settings, records = planned_records(out)
    rows = rows_of(records)
    if not any(r["drive"] == "kinematic" for r in rows) or not any(r["drive"] == "dynamic" for r in rows):
        raise ReportError(f"{out}: its records do not hold both drive models")
    md = write_text(Path(out) / "drives.md", markdown(rows, settings))
    path = Path(out) / "drives.csv"
    with atomic_path(path) as tmp, open(tmp, "w", newline="") as fh:
        writer = csv.DictWriter(fh, COLUMNS, extrasaction="ignore")
        writer.writeheader()
        writer.writerows(rows)
    return [md, path]

"""The report of a survival experiment, rebuilt from ``results.jsonl`` alone.

    python -m scenarios.report results/table1

writes ``table1.md`` and ``table1.csv`` (per condition and model: trials, mean survival
time, mean C_Ep, survivors, Sleep share and idle share, with the paper's Table 1 values
beside ours; two-sample Kolmogorov-Smirnov D and p between NA and A for the survival
times, the durations of the unsuccessful runs and C_Ep) and the figures
``survival.png``, ``consumption.png``, ``action_shares.png``. If ``choice/`` holds
choice maps made for this experiment (``scenarios.experiment --choice``: each carries the
experiment's `choice_key`, the fingerprint of its selector, parameters and grid), their E
shares are tabulated, with their real grid, and scored as claim (e); any other map there is
left out with one warning naming it.
It also writes ``claims.md`` and ``claims.json``: the paper's claims (a)-(e) scored with
criteria fixed before any exploration (`scenarios.analysis.claims`), each check's statistic,
threshold and pass/fail, and the effect sizes beside the paper's.

Only the trials of the folder's planned settings are counted (`scenarios.analysis.records`),
each table and file by its own module: ``table1.md`` / ``.csv`` (`scenarios.analysis.table1`),
the figures (`scenarios.analysis.figures`), the choice maps (`scenarios.analysis.choice_maps`),
the scorecard (`scenarios.analysis.scorecard`, written by `scenarios.analysis.scorecard_render`);
a sweep of several selectors gets the comparison instead (`scenarios.analysis.compare`).
The report's header states the settings (selector, duration, seeds, version, parameter digests).
"""

from __future__ import annotations

import sys
from pathlib import Path

from ..store.files import write_text
from ..store.result_files import MANIFEST, RESULTS
from . import compare, scorecard, scorecard_render
from .choice_maps import choice_summaries
from .figures import table1_figures
from .records import ReportError, merged_conditions, planned_records
from .table1 import write_tables
from .table1_rows import summarise, tests


def build_report(out: Path, warn=lambda m: print(m, file=sys.stderr), echo=print) -> list[Path]:
    """Write table1.md/.csv, the figures and the claims scorecard (claims.md/.json) of a sweep folder
    (of a sweep that ran several selectors: the comparison, `scenarios.analysis.compare`).

    ``echo`` receives the scorecard's PASS/FAIL table (None: silent). ReportError if the folder has
    nothing to report.
    """
    out = Path(out)
    settings, records = planned_records(out, warn)
    if not records:
        raise ReportError(f"{out / RESULTS}: no finished trial of the planned settings to report")
    for first, later in merged_conditions(settings):
        if warn is not None:
            warn(
                f"warning: {out / MANIFEST}: conditions {first!r} and {later!r} have the same settings, so the "
                "same trials: the report counts them once, in one row (rerun them as one condition)"
            )
    if len(settings.get("selectors", ())) > 1:  # several selectors on the same environments: compare them
        return compare.write_comparison(out, records, settings)
    rows = summarise(records)
    ks_results = tests(rows)
    choice = choice_summaries(out, settings, warn)
    paths = write_tables(out, rows, ks_results, choice, settings)
    paths += table1_figures(out, rows)
    card = scorecard.scorecard(records, {c["exposure"]: c for c in choice}, settings)
    paths += [
        write_text(out / "claims.json", scorecard_render.render_json(card)),
        write_text(out / "claims.md", scorecard_render.render_markdown(card)),
    ]
    if echo is not None:
        echo(scorecard_render.summary_table(card))
    return paths

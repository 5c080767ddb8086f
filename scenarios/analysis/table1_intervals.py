"""The interval section of ``table1.md``: Table 1's values with their 95 % intervals.

Survivors with the 95 % Wilson interval, as counts, beside the paper's (Wilson over its 50
environments); mean survival time, C_Ep and Sleep share ± 1.96 sd / √n over the environments
(`scenarios.analysis.intervals`). The paper gives no sd, so its means have none.
"""

from __future__ import annotations

from .intervals import mean_half_width, wilson
from .table1_rows import paper_rows


def interval_table(rows: dict) -> list[str]:
    """The main table's values with their 95 % intervals (`scenarios.analysis.intervals`), beside the paper's
    survivor counts with theirs (Wilson, n = 50); the paper gives no sd, so its means have none."""
    md = [
        "## 95 % intervals",
        "",
        "Survivors: the 95 % Wilson interval, as counts (the paper's over its 50 environments in brackets); "
        "means: ± 1.96 sd / √n over the environments.",
        "",
        "| resources | model | n_survival (95 %) | ⟨T_survival⟩ (s) | ⟨C_Ep⟩ (Ep/s) | Sleep share |",
        "|---|---|---|---|---|---|",
    ]
    for c, m, r, p in paper_rows(rows):
        n, k = r["trials"], int(r["survived"].sum())
        lo, hi = wilson(k, n)
        paper = ""
        if p["n"] is not None:
            plo, phi = wilson(p["n"], 50)
            paper = f" [{p['n']}/50: {plo * 50:.1f}–{phi * 50:.1f}]"
        md.append(
            f"| {c} | {m} | {k}/{n}: {lo * n:.1f}–{hi * n:.1f}{paper} | {r['T'].mean():.1f} ± "
            f"{mean_half_width(r['T']):.1f} | {r['C'].mean():.4f} ± {mean_half_width(r['C']):.4f} | "
            f"{r['sleep']:.1%} ± {mean_half_width(r['sleep_values']):.1%} |"
        )
    return md

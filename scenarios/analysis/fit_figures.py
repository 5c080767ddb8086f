"""The fit's two figures (issue 20), from its files only (matplotlib, off-screen Agg backend).

- `trajectory`: the loss of every evaluation in the order run, and the best so far
  (from ``fit.csv``, which `scenarios.fit` writes);
- `targets`: each target of the paper's NA column beside the fitted setting's value on the
  validation seeds, both with 95 % intervals (from ``validation.json``, which
  `scenarios.fit_check` writes): survivor shares by the Wilson interval, means by 1.96 sd / √n.
  The paper publishes no sd, so its means carry the interval of ours at the paper's n.
"""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from .figures import save  # noqa: E402
from .intervals import Z95, wilson  # noqa: E402

LABELS = {"survivors": "survivors (share)", "T": "mean survival T (s)", "C_Ep": "C_Ep (Ep/s)", "sleep": "Sleep share"}


def trajectory(fit_csv: str | Path, path: str | Path, startup: int | None = None) -> Path:
    """Loss over evaluations (log scale), the running best, and where the sampler's random start ends."""
    with open(fit_csv, newline="") as fh:
        rows = sorted(csv.DictReader(fh), key=lambda r: int(r["evaluation"]))
    n = np.array([int(r["evaluation"]) for r in rows])
    loss = np.array([float(r["loss"]) for r in rows])
    fig, ax = plt.subplots(figsize=(7, 3.6))
    ax.scatter(n, loss, s=14, color="0.45", label="evaluation")
    ax.step(n, np.minimum.accumulate(loss), where="post", color="C3", label="best so far")
    if startup:
        ax.axvline(startup - 0.5, color="0.7", ls=":", label=f"TPE after {startup} random")
    ax.set_yscale("log")
    ax.set_xlabel("evaluation")
    ax.set_ylabel("loss L = Σ z²")
    ax.set_title(f"The fit: {len(rows)} evaluations, best L = {loss.min():.1f}")
    ax.legend(frameon=False, fontsize=8)
    return save(fig, path)


def targets(validation_json: str | Path, path: str | Path, paper_n: int = 50) -> Path:
    """Each target (one panel per kind) for each condition: the paper's and ours, with 95 % intervals."""
    data = json.loads(Path(validation_json).read_text())
    rows = data["rows"]
    kinds = [k for k in LABELS if any(r["target"] == k for r in rows)]
    fig, axes = plt.subplots(1, len(kinds), figsize=(3.2 * len(kinds), 3.3), squeeze=False)
    for ax, kind in zip(axes[0], kinds):
        these = [r for r in rows if r["target"] == kind]
        for i, r in enumerate(these):
            n = r["n"]
            if kind == "survivors":
                ours, paper = r["ours"] / n, r["paper"] / paper_n
                o_lo, o_hi = wilson(r["ours"], n)
                p_lo, p_hi = wilson(r["paper"], paper_n)
            else:
                col = data["columns"][r["condition"]]
                ours, paper = r["ours"], r["paper"]
                sd = col[f"{kind}_sd"]
                o_lo, o_hi = ours - r["ours_ci"], ours + r["ours_ci"]  # the half-width the criterion's table shows
                p_lo, p_hi = paper - Z95 * sd / math.sqrt(paper_n), paper + Z95 * sd / math.sqrt(paper_n)
            ax.errorbar(
                i - 0.12,
                paper,
                yerr=[[paper - p_lo], [p_hi - paper]],
                fmt="s",
                color="k",
                capsize=3,
                label="paper" if i == 0 else None,
            )
            ax.errorbar(
                i + 0.12,
                ours,
                yerr=[[ours - o_lo], [o_hi - ours]],
                fmt="o",
                color="C2" if r["passed"] else "C3",
                capsize=3,
                label="fitted" if i == 0 else None,
            )
        ax.set_xticks(range(len(these)), [r["condition"] for r in these])
        ax.set_xlim(-0.6, len(these) - 0.4)
        ax.set_title(LABELS[kind], fontsize=10)
    axes[0][0].legend(frameon=False, fontsize=8)
    seeds = data["seeds"]
    fig.suptitle(
        f"Paper's NA column vs the fitted setting (seeds {min(seeds)}-{max(seeds)}; "
        "green: within the plan's criterion)",
        fontsize=10,
    )
    fig.tight_layout()
    return save(fig, path)

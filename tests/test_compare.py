"""Selectors side by side: the per-trial selection statistics and the comparison report."""

from __future__ import annotations

import csv
import json

import numpy as np
import pytest

from scenarios.analysis.compare import CSV_COLUMNS, STATS
from scenarios.analysis.report import build_report
from scenarios.experiment import main as experiment_main
from scenarios.store.metrics import selection_stats


def test_switches_bouts_and_dithering_are_counted_from_the_effects():
    # channels: 0 wander, 1 reload (consumptive); -1: nothing took effect; 0.1 s per cycle
    effect = np.array([0, 0, 1, 1, 1, 1, 1, 1, 0, 1, 0, 1, 1, -1, 0])
    e = np.zeros((effect.size, 2))
    gpi = np.full((effect.size, 2), np.nan)
    s = selection_stats(effect, e, gpi, consumptive=[1], dt=0.1)
    assert s["switches_per_min"] == pytest.approx(7 / (1.5 / 60))  # 7 changes in 1.5 s
    assert s["consumptive_bouts"] == 3 and s["short_consumptive_bouts"] == 2  # 0.6 s, 0.1 s, 0.2 s
    assert s["winner_efficiency"] == 0.0 and s["distortion"] == 0.0  # no GPi: reported as 0


def test_the_winner_efficiency_and_distortion_follow_the_efficiencies():
    effect = np.array([0, 0, 1, -1])
    e = np.array([[1.0, 0.5], [0.8, 0.0], [0.2, 0.4], [0.0, 0.0]])
    s = selection_stats(effect, e, np.zeros_like(e), consumptive=[], dt=0.1)
    assert s["winner_efficiency"] == pytest.approx((1.0 + 0.8 + 0.4) / 3)
    assert s["distortion"] == pytest.approx((0.5 / 1.0 + 0.0 / 0.8 + 0.2 / 0.4) / 3)


def test_a_tiny_comparison_has_every_column(tmp_path, capsys):
    out = tmp_path / "cmp"
    code = experiment_main(
        [
            "--conditions",
            "1E1Ep",
            "--seeds",
            "0-1",
            "--duration",
            "15",
            "--selectors",
            "cbg",
            "gpr",
            "wta",
            "ite",
            "--models",
            "NA",
            "--out",
            str(out),
            "--workers",
            "1",
            "--quiet",
        ]
    )
    assert code == 0
    manifest = json.loads((out / "manifest.json").read_text())
    assert manifest["settings"]["selectors"] == ["cbg", "gpr", "wta", "ite"] and manifest["settings"]["models"] == [
        "NA"
    ]
    rows = list(csv.DictReader((out / "compare.csv").open()))
    assert [r["selector"] for r in rows] == ["cbg", "gpr", "wta", "ite"]
    assert set(CSV_COLUMNS) <= set(rows[0]) and any(k.startswith("share_") for k in rows[0])
    for r in rows:
        assert r["trials"] == "2" and all(r[k] != "" for k in ("survival_mean_s", "c_ep_mean", *STATS))
    assert rows[0]["vs"] == "" and all(r["vs"] == "cbg" and r["ks_survival_p"] != "" for r in rows[1:])
    text = (out / "compare.md").read_text()
    for header in (
        "T mean (sd)",
        "survived",
        "C_Ep mean (sd)",
        "switches/min",
        "dithering",
        "e_w",
        "distortion",
        "KS T vs ref",
        "KS C_Ep vs ref",
        "Action shares",
    ):
        assert header in text
    assert (out / "compare_survival.png").stat().st_size > 0
    assert not (out / "table1.md").exists()  # a comparison folder gets the comparison, not Table 1
    (out / "compare.md").unlink()
    build_report(out, echo=None)  # rebuilt from the results files alone
    assert (out / "compare.md").read_text() == text


def test_one_selector_and_both_models_keep_the_old_settings():
    from scenarios.procedures.sweep_plan import make_plan

    plan = make_plan(["1E1Ep"], [0, 1])
    assert "selectors" not in plan.settings and plan.settings["selector"] == "cbg"
    assert plan.settings["models"] == ["NA", "A"] and len(plan.keys) == 4
    several = make_plan(["1E1Ep"], [0, 1], ["cbg", "ite"], models=["NA"])
    assert [(k.selector, k.model) for k in several.keys] == [("cbg", "NA")] * 2 + [("ite", "NA")] * 2
    assert len(set(several.fingerprints)) == 4
    with pytest.raises(ValueError, match="models"):
        make_plan(["1E1Ep"], [0], models=["B"])


def test_selector_flags_are_checked(capsys):
    from scenarios.cli import UsageError

    with pytest.raises(UsageError, match="--selector and --selectors"):
        experiment_main(
            [
                "--conditions",
                "1E1Ep",
                "--seeds",
                "0",
                "--selector",
                "cbg",
                "--selectors",
                "cbg",
                "ite",
                "--out",
                "/tmp/never-written",
            ]
        )
    with pytest.raises(UsageError, match="named twice"):
        experiment_main(["--conditions", "1E1Ep", "--seeds", "0", "--selectors", "cbg", "cbg", "--out", "/tmp/x"])


@pytest.mark.parametrize(
    "folder", ["results/compare", "results/girard2008/layouts-20", "results/girard2008/layouts-200"]
)
def test_a_committed_comparison_is_rebuilt_from_its_results_files(tmp_path, folder):
    import shutil
    from pathlib import Path

    source = Path(__file__).resolve().parents[1] / folder
    copy = tmp_path / "folder"
    shutil.copytree(source, copy, ignore=shutil.ignore_patterns("compare*", ".lock"))
    paths = build_report(copy, echo=None)
    assert (copy / "compare.md").read_text() == (source / "compare.md").read_text()
    assert (copy / "compare.csv").read_text() == (source / "compare.csv").read_text()
    assert ((copy / "compare_timecourse.png") in paths) == (source / "timecourse").is_dir()

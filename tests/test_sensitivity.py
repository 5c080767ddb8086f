"""scenarios.sensitivity: the one-at-a-time variants, the Morris points and their analysis."""

from pathlib import Path

import numpy as np
import pytest

from scenarios import sensitivity as sens
from scenarios.analysis import sensitivity as analysis
from scenarios.procedures import sensitivity as plan_points
from scenarios.procedures.study_plan import variant_parameters
from selection.parameters import resolve_parameter_set

BASE = resolve_parameter_set("v0.2-table1")


def test_factor_changes_set_pairs_of_channels_and_round_integers():
    changes = plan_points.factor_changes({"rho0_approach": 0.7, "window_periods": 6.6667, "k_sleep": 0.2})
    assert changes == {
        "motivation": {"rho0": {"ApproachE": 0.7, "ApproachEp": 0.7}, "window_periods": 7, "k_sleep": 0.2}
    }


def test_every_morris_point_is_a_valid_parameter_set_and_moves_one_factor_per_step():
    points = plan_points.morris_points(2, 4)
    k = len(analysis.FACTORS)
    assert points.shape == (2 * (k + 1), k)
    for changes in plan_points.morris_variants(points).values():
        variant_parameters(BASE, changes)  # raises if any point is out of bounds
    for t in range(2):
        steps = np.diff(points[t * (k + 1) : (t + 1) * (k + 1)], axis=0)
        assert ((np.abs(steps) > 1e-12).sum(axis=1) == 1).all()  # one factor at a time
    lows = np.array([lo for _, lo, _, _ in analysis.FACTORS.values()])
    highs = np.array([hi for _, _, hi, _ in analysis.FACTORS.values()])
    assert (points >= lows - 1e-9).all() and (points <= highs + 1e-9).all()


def test_oat_variants_change_one_option_to_each_other_value():
    base = variant_parameters(BASE, {})
    variants = plan_points.oat_variants(base)
    assert variants["base"] == {}
    assert variants["oat-sleep_input-product"] == {"saliences": {"sleep_input": "product"}}
    assert "oat-sleep_input-thresholded" not in variants  # the base's own value
    assert {n for n in variants if n.startswith("oat-blend")} == {"oat-blend-mean", "oat-blend-most_disinhibited"}
    for changes in variants.values():
        assert sum(len(v) for v in changes.values()) <= 1


def _row(sleep_na=0.1, sleep_a=0.25, c_na=0.0064, c_a=0.006, surv_na=10, surv_a=9, idle=0.05):
    g = lambda survived, sleep, c: {
        "n": 10,
        "survived": survived,
        "sleep": sleep,
        "idle": idle,
        "c_ep": c,
        "c_ep_survivors": c,
    }
    return {
        "4E1Ep_NA": g(surv_na, sleep_na, c_na),
        "4E1Ep_A": g(surv_a, sleep_a, c_a),
        "1E1Ep_NA": g(8, 0.1, 0.006),
        "1E1Ep_A": g(7, 0.1, 0.006),
        "1E4Ep_NA": g(9, 0.1, 0.006),
        "1E4Ep_A": g(9, 0.12, 0.006),
        "verdicts": {"a": True, "b": False, "c": True, "d": None},
    }


def test_outcomes_of_a_row():
    out = analysis.outcomes(_row())
    assert out["sleep_ratio_4E1Ep"] == pytest.approx(2.5)
    assert out["c_ep_fall_survivors_4E1Ep"] == pytest.approx(0.0004 / 0.0064)
    assert out["survival_change_4E1Ep"] == pytest.approx(-0.1)
    assert out["survival_change_1E1Ep"] == pytest.approx(-0.1)
    assert out["sleep_change_gap"] == pytest.approx(0.02 - 0.15)
    assert out["c_ep_fall_1E4Ep"] == pytest.approx(0.0)
    assert analysis.outcomes({})["sleep_ratio_4E1Ep"] is None


def test_morris_analysis_ranks_the_factor_that_drives_an_outcome_first():
    points = plan_points.morris_points(4, 4)
    names = list(analysis.FACTORS)
    rows = {}
    for i, p in enumerate(points):
        k = p[names.index("k_sleep")]
        row = _row(sleep_a=0.1 + k)  # Sleep under A grows with k_sleep only
        row["outcomes"] = analysis.outcomes(row)
        row["verdicts"] = {"a": True, "b": True, "c": bool(k > 0.15), "d": False}
        rows[f"morris-{i:03d}"] = row
    result = analysis.analyse_morris(points, rows, 4)
    mu = result["outcomes"]["sleep_ratio_4E1Ep"]
    assert max(mu, key=lambda f: mu[f]["mu_star"]) == "k_sleep"
    assert all(mu[f]["mu_star"] == pytest.approx(0.0) for f in names if f != "k_sleep")
    by_level = result["claims"]["k_sleep"]
    assert by_level["0.0"]["c"] == 0.0 and by_level["0.3"]["c"] == 1.0
    text = analysis.render(
        None,
        [],
        result,
        {"base": "b", "seeds": [1030, 1033], "calibrate_seeds": 4, "points": 40, "trials": 960, "wall_s": 60.0},
    )
    assert "| k_sleep | 0–0.3 |" in text


def test_the_sensitivity_study_refuses_reported_seeds(tmp_path):
    from scenarios.cli import UsageError

    with pytest.raises(UsageError, match="exploration seeds only"):
        sens.main(["--out", str(tmp_path), "--seeds", "0-3"])


def test_the_written_plan_is_a_study_plan_that_finds_the_same_base(tmp_path, monkeypatch):
    from scenarios.procedures.study_plan import check_plan, read_plan

    monkeypatch.chdir(tmp_path)
    (tmp_path / "mine.yaml").write_text("motivation: {rho0: {Sleep: 0.3}}\n")
    out = tmp_path / "deep" / "out"
    out.mkdir(parents=True)
    for base in ("mine.yaml", "v0.2-table1"):
        where = plan_points.plan_places(out / "plan.yaml")
        plan = check_plan(plan_points.plan_data(base, "1030", 1, {"base": {}}), where, Path.cwd())
        again = read_plan(plan_points.write_plan(out, plan))
        assert again["base"].resolve() == plan["base"].resolve() and again["seeds"] == [1030]

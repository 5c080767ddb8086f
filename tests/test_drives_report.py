"""scenarios.analysis.drives: the two drive models side by side, from records alone."""

import pytest

from scenarios.analysis.drives import drive_of, markdown, rows_of


def record(seed, model, drive, survived, T, C=0.006, sleep=0.1, stall=None):
    body = {"drive": {"model": drive}} if drive != "dynamic" else {"drive": {"track": 0.33}}
    out = {
        "scenario": "1E1Ep",
        "model": model,
        "seed": seed,
        "survived": survived,
        "survival_time_s": T,
        "ep_consumption_rate": C,
        "action_share": {"Sleep": sleep, "none": 0.02},
        "parameters": {"body": body},
    }
    if stall is not None:
        out["stall_share"] = stall
    return out


def test_rows_pair_the_drives_and_test_the_kinematic_one_against_the_wheeled():
    records = [record(s, "NA", "dynamic", True, 1800.0) for s in range(10)] + [
        record(s, "NA", "kinematic", s < 2, 1800.0 if s < 2 else 300.0 + s, C=0.004, stall=0.01) for s in range(10)
    ]
    rows = rows_of(records)
    assert [(r["drive"], r["survived"]) for r in rows] == [("dynamic", 10), ("kinematic", 2)]
    wheeled, kinematic = rows
    assert wheeled["fisher_p"] is None and wheeled["stalled"] is None
    assert kinematic["fisher_p"] == pytest.approx(0.000714, rel=1e-2)  # 2/10 against 10/10
    assert kinematic["ks_T_p"] < 0.01 and kinematic["ks_C_p"] < 0.001 and kinematic["paired"]
    assert kinematic["stalled"] == pytest.approx(0.01)
    text = markdown(rows, {"version": "0.4.0", "selector": "cbg", "duration_s": 1800.0})
    assert "| 1E1Ep | NA | kinematic | 2/10 |" in text and "Seeds 0-9" in text


def test_a_record_without_a_drive_model_is_the_wheeled_robot():
    assert drive_of({"parameters": {"body": {"drive": {"track": 0.33}}}}) == "dynamic"
    assert drive_of({}) == "dynamic"
    assert drive_of(record(0, "A", "kinematic", True, 1.0)) == "kinematic"

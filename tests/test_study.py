"""scenarios.study: variants of a parameter set run side by side (issue 9, items 3 and 4)."""

import json
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from scenarios.core.errors import InputError
from scenarios.procedures.study_plan import deep_merge, read_plan, variant_parameters
from selection import load_parameters
from selection.parameters import resolve_parameter_set

REPO = Path(__file__).resolve().parents[1]


def _plan(tmp_path, **data):
    path = tmp_path / "plan.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def test_deep_merge_changes_only_the_named_keys():
    base = {"a": {"b": 1, "c": {"d": 2, "e": 3}}, "f": [1, 2]}
    out = deep_merge(base, {"a": {"c": {"d": 9}}, "f": [3]})
    assert out == {"a": {"b": 1, "c": {"d": 9, "e": 3}}, "f": [3]}
    assert base["a"]["c"]["d"] == 2  # the base is not touched


def test_a_variant_is_the_base_with_its_changes_and_complete():
    base = resolve_parameter_set("v0.2-table1")
    params = variant_parameters(base, {"saliences": {"sleep_input": "product"}, "motivation": {"rho0": {"Sleep": 0.3}}})
    legacy = load_parameters(base).to_dict()
    assert params["saliences"]["sleep_input"] == "product" and params["motivation"]["rho0"]["Sleep"] == 0.3
    params["saliences"]["sleep_input"], params["motivation"]["rho0"]["Sleep"] = "thresholded", 0.5
    assert params == legacy


@pytest.mark.parametrize(
    "data, message",
    [
        ({"seeds": "1000-1001", "variants": {"x": {}}}, "missing key 'base'"),
        ({"base": "v0.2-table1", "seeds": "1000-1001", "variants": {"x": {}}, "colour": 1}, "unknown key 'colour'"),
        ({"base": "nope", "seeds": "1000-1001", "variants": {"x": {}}}, "base: parameters 'nope'"),
        ({"base": "v0.2-table1", "seeds": "a-b", "variants": {"x": {}}}, "seeds"),
        ({"base": "v0.2-table1", "seeds": "1", "variants": {}}, "variants: must map"),
        (
            {"base": "v0.2-table1", "seeds": "1", "variants": {"x": {}}, "choice": ["y"]},
            "choice: must list variant names",
        ),
        ({"base": "v0.2-table1", "seeds": "1", "variants": {"x": {}}, "conditions": ["9E9Ep"]}, "unknown condition"),
    ],
)
def test_bad_plans_are_one_line_usage_errors(tmp_path, data, message):
    with pytest.raises(InputError, match=message):
        read_plan(_plan(tmp_path, **data))


def test_a_variant_with_a_bad_parameter_is_refused_before_anything_runs(tmp_path):
    plan = _plan(
        tmp_path,
        base="v0.2-table1",
        seeds="1000",
        duration_s=30,
        variants={"good": {}, "bad": {"motivation": {"law": "cubic"}}},
    )
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.study", str(plan), "--out", str(tmp_path / "out")],
        capture_output=True,
        text=True,
        cwd=REPO,
    )
    assert res.returncode == 2 and res.stderr.count("\n") == 1 and "motivation.law: must be one of" in res.stderr
    assert not (tmp_path / "out" / "good").exists()


def test_a_tiny_study_runs_calibrates_each_variant_and_resumes(tmp_path):
    plan = _plan(
        tmp_path,
        base="v0.2-table1",
        conditions=["1E1Ep"],
        seeds="1000",
        duration_s=30,
        calibrate_seeds=1,
        variants={
            "legacy": {},
            "product": {"saliences": {"sleep_input": "product"}, "motivation": {"rho0": {"Sleep": 0.3}}},
        },
    )
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "scenarios.study", str(plan), "--out", str(out), "--quiet"]
    res = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    assert res.returncode == 0, res.stderr
    summary = json.loads((out / "summary.json").read_text())
    assert [r["variant"] for r in summary["rows"]] == ["legacy", "product"]
    for name in ("legacy", "product"):
        params = yaml.safe_load((out / name / "parameters.yaml").read_text())
        assert params["motivation"]["a_ref_E"] == round(
            summary["rows"][[r["variant"] for r in summary["rows"]].index(name)]["calibration"]["a_ref_E"], 4
        )
        assert (out / name / "claims.md").exists() and (out / name / "manifest.json").exists()
    assert "| legacy |" in (out / "summary.md").read_text()
    again = subprocess.run(cmd, capture_output=True, text=True, cwd=REPO)
    assert again.returncode == 0
    assert [r["trials_run"] for r in json.loads((out / "summary.json").read_text())["rows"]] == [0, 0]


# --- issue 18: the plan is checked whole before anything runs, and its messages name the right thing ----


@pytest.mark.parametrize(
    "seeds, expected", [([0, 1], [0, 1]), ([1000, "1003-1004"], [1000, 1003, 1004]), (7, [7]), ("3,5", [3, 5])]
)
def test_seeds_as_a_yaml_list_a_number_or_a_string(tmp_path, seeds, expected):
    assert read_plan(_plan(tmp_path, base="v0.2-table1", seeds=seeds, variants={"x": {}}))["seeds"] == expected


@pytest.mark.parametrize(
    "data, message",
    [
        ({"seeds": [0, True]}, r"seeds: True is not a seed"),
        ({"seeds": [[0]]}, r"seeds: \[0\] is not a seed"),
        ({"note": 5}, r"note: must be text"),
        ({"conditions": "1E1Ep"}, r"conditions: must be a list of conditions"),
        ({"conditions": ["1E1Ep", "1E1Ep"]}, r"conditions: '1E1Ep' is named twice"),
        ({"variants": {"x": {"motivation": {"law": "cubic"}}}}, r"variants\.x: motivation\.law: must be one of"),
    ],
)
def test_every_key_is_checked_when_the_plan_is_read(tmp_path, data, message):
    plan = {"base": "v0.2-table1", "seeds": "1000", "variants": {"x": {}}, **data}
    with pytest.raises(InputError, match=message) as err:
        read_plan(_plan(tmp_path, **plan))
    assert str(err.value).startswith(str(tmp_path / "plan.yaml")) and "\n" not in str(err.value)


def test_a_relative_base_is_the_plans_neighbour_not_the_working_folders(tmp_path, monkeypatch):
    folder = tmp_path / "study"
    folder.mkdir()
    (folder / "mine.yaml").write_text("motivation: {rho0: {Sleep: 0.3}}\n")
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    plan = read_plan(_plan(folder, base="mine.yaml", seeds="1000", variants={"x": {}}))
    assert plan["base"].resolve() == (folder / "mine.yaml").resolve()
    (elsewhere / "mine.yaml").write_text("motivation: {rho0: {Sleep: 0.9}}\n")  # a decoy beside the caller
    assert (
        read_plan(_plan(folder, base="mine.yaml", seeds="1000", variants={"x": {}}))["base"].resolve()
        == (folder / "mine.yaml").resolve()
    )


def test_the_duration_is_the_conditions_own_unless_the_plan_sets_it(tmp_path):
    plan = read_plan(_plan(tmp_path, base="v0.2-table1", seeds="1000", variants={"x": {}}))
    assert plan["duration_s"] == 1800.0 and plan["selector"] == "cbg"
    assert (
        read_plan(_plan(tmp_path, base="v0.2-table1", seeds="1000", duration_s=30, variants={"x": {}}))["duration_s"]
        == 30.0
    )


def test_a_bad_note_is_refused_before_any_variant_runs(tmp_path):
    from scenarios.study import main

    plan = _plan(
        tmp_path, base="v0.2-table1", conditions=["1E1Ep"], seeds="1000", duration_s=2, note=5, variants={"x": {}}
    )
    with pytest.raises(InputError, match="note"):
        main([str(plan), "--out", str(tmp_path / "out"), "--quiet"])
    assert not (tmp_path / "out").exists()


def test_sensitivity_names_its_flag_not_its_plan_file(tmp_path, capsys):
    pytest.importorskip("SALib")
    from scenarios.cli import run
    from scenarios.sensitivity import main

    out = tmp_path / "out"
    for argv, flag in ((["--calibrate-seeds", "-1"], "--calibrate-seeds"), (["--base", "nope"], "--base")):
        with pytest.raises(SystemExit) as exit_:
            run(main, ["--out", str(out), "--seeds", "1030", *argv])
        err = capsys.readouterr().err.splitlines()
        assert exit_.value.code == 2 and len(err) == 1, err
        assert err[0].startswith(f"error: {flag}: ") or f": error: argument {flag}: " in err[0], err  # or argparse's
        assert "plan.yaml" not in err[0]
    assert not out.exists()  # nothing written


def test_study_rows_come_only_from_the_plan_that_made_them(tmp_path):
    """PLAN2 --only c into PLAN1's folder: rows a and b, made with PLAN1's seeds and duration,
    are left out of PLAN2's summary (and named), not mixed with c under PLAN2's header."""
    from scenarios.study import main

    variants = {"a": {}, "b": {"motivation": {"rho0": {"Sleep": 0.3}}}, "c": {"motivation": {"rho0": {"Sleep": 0.4}}}}
    one = _plan(tmp_path, base="v0.2-table1", conditions=["1E1Ep"], seeds="1000", duration_s=2, variants=variants)
    out = tmp_path / "S"
    assert main([str(one), "--out", str(out), "--quiet", "--workers", "1", "--only", "a", "b"]) == 0
    again = tmp_path / "again"
    again.mkdir()
    two = _plan(again, base="v0.2-table1", conditions=["1E1Ep"], seeds="1001", duration_s=3, variants=variants)
    assert main([str(two), "--out", str(out), "--quiet", "--workers", "1", "--only", "c"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [r["variant"] for r in summary["rows"]] == ["c"]
    with pytest.raises(
        InputError,
        match=r"S/a: holds the sweep of another plan \(seeds \[1000\] -> \[1001\]; "
        r"duration_s 2.0 -> 3.0\)",
    ):
        main([str(two), "--out", str(out), "--quiet", "--workers", "1", "--only", "b", "a"])
    assert json.loads((out / "b" / "row.json").read_text())["row"]["trials_run"] == 2  # b not rerun
    assert summary["left_out"] == ["a", "b"]
    text = (out / "summary.md").read_text()
    assert "| c |" in text and "| a |" not in text and "a, b" in text
    # the same plan again: every row is its own, reused
    assert main([str(one), "--out", str(out), "--quiet", "--workers", "1", "--only", "a"]) == 0
    summary = json.loads((out / "summary.json").read_text())
    assert [r["variant"] for r in summary["rows"]] == ["a", "b"] and summary["left_out"] == ["c"]

"""scenarios.fit_check: the plan's criterion, the ±10 % moves, the ten best within the
tolerance, and a tiny fit checked end to end through every stage (issue 20)."""

import csv
import json
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest
import yaml

pytest.importorskip("optuna")

from robot.scenario_files import load_scenario  # noqa: E402
from scenarios import LAYOUTS  # noqa: E402
from scenarios.analysis.intervals import mean_half_width, wilson  # noqa: E402
from scenarios.core.errors import InputError  # noqa: E402
from scenarios.cycle.settings import resolve  # noqa: E402
from scenarios.fit_check import main  # noqa: E402
from scenarios.procedures.conditions import motivation_of  # noqa: E402
from scenarios.procedures.fit_answer import reported, write_preset  # noqa: E402
from scenarios.procedures.fit_checks import completed, judge, setting_file, study_of, survivor_interval, sweep  # noqa: E402
from scenarios.procedures.fit_dependence import moves  # noqa: E402
from scenarios.procedures.fit_plan import evaluation_files, parameter_set, read_plan  # noqa: E402
from scenarios.procedures.fit_reference import reference_of  # noqa: E402
from scenarios.procedures.fit_ten_best import write_ten_best  # noqa: E402
from scenarios.procedures.fitting import fit  # noqa: E402

TINY = """name: tiny-check
conditions: [1E1Ep, 4E1Ep]
seeds: 3000-3001
duration_s: 4
evaluations: 3
sampler: {seed: 2, startup: 3}
knobs:
  drive: {keys: [body.drive.model], choices: [dynamic, kinematic]}
  sleep_weight: {keys: [selection.saliences.weights.Sleep], low: 0.4, high: 0.8}
  far: {keys: [body.senses.camera.far], low: 5.0, high: 30.0, log: true}
targets:
  1E1Ep: {survivors: 11, T: 926.5, C_Ep: 0.0062}
  4E1Ep: {survivors: 37, T: 1591.4, C_Ep: 0.0060, sleep: 0.174}
"""


@pytest.fixture
def plan(tmp_path):
    path = tmp_path / "plan.yaml"
    path.write_text(TINY)
    return read_plan(path)


def trial_of(plan, out, number):
    return next(t for t in completed(study_of(plan, out)) if t.number == number)


def column(n, survivors, T, C, sleep, sd=10.0):
    return {
        "n": n,
        "survivors": survivors,
        "T": T,
        "T_sd": sd,
        "C_Ep": C,
        "C_Ep_sd": 1e-4,
        "sleep": sleep,
        "sleep_sd": 0.01,
    }


def test_the_survivor_interval_is_the_central_95_percent_of_the_papers_binomial():
    from scipy.stats import binom

    for k in (0, 11, 37, 50):
        lo, hi = survivor_interval(50, k, 50)
        p = k / 50
        assert lo <= k <= hi and 0 <= lo and hi <= 50
        assert binom.cdf(lo - 1, 50, p) <= 0.025 < binom.cdf(lo, 50, p)  # at most 2.5 % below, each side
        assert binom.sf(hi, 50, p) <= 0.025
    assert survivor_interval(50, 11, 50) == (6, 17)  # Binomial(50, 0.22)


def test_the_criterion_blocks_on_survivors_T_and_sleep_but_not_on_C_Ep(plan):
    on = {"1E1Ep": column(50, 11, 926.5, 0.0062, 0.1), "4E1Ep": column(50, 37, 1591.4, 0.0060, 0.174)}
    assert judge(plan, on)["default"] and judge(plan, on)["c_ep"]
    for c, key, value, blocks in [
        ("1E1Ep", "survivors", 25, True),
        ("4E1Ep", "T", 1591.4 + 151, True),
        ("4E1Ep", "T", 1591.4 - 149, False),
        ("4E1Ep", "sleep", 0.174 + 0.051, True),
        ("1E1Ep", "C_Ep", 0.0062 - 0.0004, False),
    ]:
        off = {k: dict(v) for k, v in on.items()}
        off[c][key] = value
        verdict = judge(plan, off)
        assert verdict["default"] is not blocks, (c, key, value)
    off = {k: dict(v) for k, v in on.items()}
    off["1E1Ep"]["C_Ep"] = 0.0058
    assert judge(plan, off)["default"] and not judge(plan, off)["c_ep"]  # reported, not blocking


def test_every_continuous_knob_moves_both_ways_one_at_a_time(plan):
    values = {"drive": "kinematic", "sleep_weight": 0.5, "far": 10.0}
    got = moves(plan, values, 0.1)
    assert [(k, f) for k, f, _ in got] == [("sleep_weight", 0.9), ("sleep_weight", 1.1), ("far", 0.9), ("far", 1.1)]
    for knob, factor, moved in got:
        assert moved[knob] == pytest.approx(values[knob] * factor)
        assert {k: v for k, v in moved.items() if k != knob} == {k: v for k, v in values.items() if k != knob}


def test_a_setting_as_a_parameter_set_is_the_setting_of_its_evaluation(plan, tmp_path):
    values = {"drive": "kinematic", "sleep_weight": 0.7, "far": 12.0}
    pset = tmp_path / "set.yaml"
    import yaml

    pset.write_text(yaml.safe_dump(parameter_set(plan, values)))
    for path in evaluation_files(plan, tmp_path, values):
        fitted = resolve(load_scenario(path), None, "cbg", 4.0).content()
        preset = resolve(load_scenario(LAYOUTS / f"{load_scenario(path).name}.yaml"), str(pset), "cbg", 4.0).content()
        fitted["scenario"].pop("selection"), preset["scenario"].pop("selection")
        assert fitted == preset


def test_wilson_interval_holds_the_share():
    lo, hi = wilson(11, 50)
    assert lo < 0.22 < hi and 0.0 <= lo and hi <= 1.0
    assert wilson(0, 20)[0] == 0.0 and wilson(0, 20)[1] > 0.1 and wilson(20, 20)[1] == 1.0
    assert mean_half_width([1.0]) == 0.0
    assert mean_half_width([0.0, 2.0] * 50) == pytest.approx(1.96 * 1.005 / 10, rel=1e-3)


def test_a_tiny_fit_checked_through_every_stage(plan, tmp_path, capsys):
    out = tmp_path / "fit"
    fit(plan, out, workers=1, progress=False)
    assert (
        main(
            [
                plan.source,
                "--out",
                str(out),
                "--workers",
                "1",
                "--validation-seeds",
                "3100-3102",
                "--ten-best-seeds",
                "3200-3201",
                "--tolerance",
                "1e9",
                "--most",
                "2",
                "--reference-seeds",
                "1",
                "--reference-duration",
                "30",
            ]
        )
        == 0
    )
    validation = json.loads((out / "validation.json").read_text())
    assert validation["seeds"] == [3100, 3101, 3102] and len(validation["rows"]) == 7
    assert {r["condition"] for r in validation["rows"]} == {"1E1Ep", "4E1Ep"}
    assert all(c["n"] == 3 for c in validation["columns"].values())
    text = (out / "validation.md").read_text()
    assert "| 4E1Ep | sleep |" in text and "By the plan's criterion" in text
    robust = (out / "robustness.csv").read_text().splitlines()
    assert len(robust) == 1 + 1 + 4  # header, the best, two knobs x two moves
    rows = list(csv.DictReader(robust))
    centre = rows[0]
    assert centre["knob"] == "best" and float(centre["max_shift"]) == 0
    survivors = int(centre["1E1Ep.survived"])
    mean_T, sleep = float(centre["1E1Ep.mean_T_s"]), float(centre["1E1Ep.sleep_share"])
    assert 0 < mean_T <= 1800 and 0 <= sleep <= 1
    assert (
        f"| best | 1 | {survivors}/{len(plan.seeds)}, {mean_T:.0f} s, {sleep:.0%} |"
        in (out / "robustness.md").read_text()
    )
    trials = list(csv.DictReader((out / "robustness-trials.csv").read_text().splitlines()))
    assert {r["folder"] for r in trials} == {r["folder"] for r in rows} and len({r["folder"] for r in rows}) == 5
    assert len(trials) == 5 * len(plan.conditions) * len(plan.seeds)
    best = json.loads((out / "ten-best.json").read_text())
    assert [e["rank"] for e in best["settings"]] == [1, 2] and best["complete"] and best["chosen"] == 2
    assert "Partial" not in (out / "ten-best.md").read_text()
    assert "Effect sizes across the settings: 4E1Ep Sleep A/NA " in (out / "ten-best.md").read_text()
    rows = list(csv.DictReader((out / "ten-best-trials.csv").read_text().splitlines()))
    assert len(rows) == 2 * len(plan.conditions) * 2 * len(best["seeds"])
    assert {r["folder"] for r in rows} == {e["parameter_set"].split("/")[-1][:-5] for e in best["settings"]}
    # a stage stopped after its first setting shows it, and says so
    partial = tmp_path / "partial"
    partial.mkdir()
    write_ten_best(plan, partial, best["seeds"], best["tolerance"], best["command"], best["settings"][:1], 2)
    assert not json.loads((partial / "ten-best.json").read_text())["complete"]
    text = (partial / "ten-best.md").read_text()
    assert "**Partial: 1 of the 2 settings done; the same command resumes.**" in text and "\n| 1 | " in text
    assert "\n| 2 | " not in text
    for e in best["settings"]:
        assert set(e["columns"]) == {"1E1Ep/NA", "1E1Ep/A", "4E1Ep/NA", "4E1Ep/A"}
        assert set(e["verdicts"]) == {"a", "b", "c", "d", "e"} and e["verdicts"]["e"] is None
        records = [
            json.loads(line)
            for line in (out / "ten-best" / e["parameter_set"].split("/")[-1][:-5] / "results.jsonl").open()
        ]
        assert {r["model"] for r in records} == {"NA", "A"} and {r["seed"] for r in records} == {3200, 3201}
        # model A compares against the setting's own reference, measured on it (amendment 1)
        measured = reference_of(setting_file(plan, out, trial_of(plan, out, e["evaluation"])), 1, 1, 30.0)
        assert e["reference"] == {k: measured[k] for k in ("a_ref_E", "a_ref_Ep")}
        used = yaml.safe_load(Path(e["parameter_set"]).read_text())["motivation"]
        assert {k: used[k] for k in e["reference"]} == e["reference"]
        row = f"| {e['rank']} | {e['evaluation']} | {e['loss']:.1f} | {used['a_ref_E']:g}, {used['a_ref_Ep']:g} |"
        na, a = (e["columns"][f"1E1Ep/{m}"]["survivors"] for m in ("NA", "A"))
        row += f" {na} → {a} of 2 |"  # NA and A survivors, under the paper's in the header
        assert row in (out / "ten-best.md").read_text()
        assert "| 1E1Ep survived NA → A [11 → 18 of 50] |" in (out / "ten-best.md").read_text()
    reach = (out / "reach.md").read_text()
    rows = [line.split(" | ")[0][2:] for line in reach.splitlines() if line.startswith(("| 1E1Ep.", "| 4E1Ep."))]
    assert (
        rows == ["1E1Ep.C_Ep", "1E1Ep.T", "1E1Ep.survivors", "4E1Ep.C_Ep", "4E1Ep.T", "4E1Ep.sleep", "4E1Ep.survivors"]
        and "Unreached by every evaluation" in reach
    )
    assert (out / "fit-trajectory.png").stat().st_size > 1000 and (out / "fit-targets.png").stat().st_size > 1000

    # the preset: the best setting as written, with its own reference availabilities, under a
    # header that says where it comes from; refused before the reference is measured
    preset = tmp_path / "presets" / "fitted.yaml"
    with pytest.raises(InputError, match="reference.json: missing; --stage reference measures"):
        write_preset(plan, out, preset, ["x"])
    stage = [plan.source, "--out", str(out), "--workers", "1", "--reference-seeds", "1", "--reference-duration", "30"]
    assert main([*stage, "--stage", "reference"]) == 0
    best = completed(study_of(plan, out))[0]
    reference = json.loads((out / "reference.json").read_text())
    assert reference["evaluation"] == best.number and reference["seeds"] == [100000]
    assert reference["a_ref_E"] > 0 and reference["a_ref_Ep"] > 0
    assert main([plan.source, "--out", str(out), "--stage", "preset", "--preset", str(preset)]) == 0
    text = preset.read_text()
    assert yaml.safe_load(text) == parameter_set(plan, best.params, reference)
    loaded = motivation_of(str(preset))  # as an experiment's --parameters reads it
    assert (loaded.a_ref_E, loaded.a_ref_Ep) == (reference["a_ref_E"], reference["a_ref_Ep"])
    header = [line for line in text.splitlines() if line.startswith("#")]
    assert f"evaluation {best.number}, loss {best.value:.2f}" in " ".join(header)
    assert "seeds 3100..3102" in " ".join(header) and "--stage preset" in header[-1]
    # the test on "reported" seeds (two here): the preset's NA trials, all of them, and A's are not judged
    table = tmp_path / "table1-fit"
    with pytest.raises(InputError, match="0 of the preset's 4 NA trials on seeds 0, 1; python -m scenarios.experiment"):
        reported(plan, out, table, str(preset), preset, ["x"], seeds=[0, 1])
    sweep(table, plan.conditions, [0, 1], plan.duration_s, str(preset), ("NA", "A"), 1, ["x"])
    reported(plan, out, table, str(preset), preset, ["x"], seeds=[0, 1])
    got = json.loads((out / "reported.json").read_text())
    assert got["seeds"] == [0, 1] and all(c["n"] == 2 for c in got["columns"].values())
    assert got["within"] is False and got["evaluation"] == best.number  # 4-s trials are nowhere near 926 s
    assert {r["target"] for r in got["rows"]} == {"survivors", "T", "C_Ep", "sleep"}
    md = (out / "reported.md").read_text()
    assert "| 1E1Ep | T |" in md and "Not within the paper's sampling error on every target: misses" in md
    other = tmp_path / "other.yaml"
    other.write_text(
        yaml.safe_dump({**parameter_set(plan, best.params, reference), "saliences": {"weights": {"Sleep": 0.99}}})
    )
    with pytest.raises(InputError, match=f"not the study's best setting \\(evaluation {best.number}\\)"):
        reported(plan, out, table, str(other), other, ["x"], seeds=[0, 1])

    # refused: before the budget is spent, and with the validation of another evaluation
    with pytest.raises(InputError, match="1 of the plan's 4 evaluations|3 of the plan's 4 evaluations"):
        write_preset(replace(plan, evaluations=4), out, preset, ["x"])
    validation["evaluation"] = best.number + 1
    (out / "validation.json").write_text(json.dumps(validation))
    with pytest.raises(InputError, match=f"but the best is evaluation {best.number}; run --stage validate again"):
        write_preset(plan, out, preset, ["x"])
    validation["evaluation"] = best.number
    (out / "validation.json").write_text(json.dumps(validation))
    (out / "reference.json").write_text(json.dumps({**reference, "evaluation": best.number + 1}))
    with pytest.raises(InputError, match=f"but the best is evaluation {best.number}; run --stage reference again"):
        write_preset(plan, out, preset, ["x"])


@pytest.mark.parametrize(
    "flags, word",
    [
        (["--validation-seeds", "0-49"], "--validation-seeds"),
        (["--ten-best-seeds", "3000-3001"], "--ten-best-seeds"),  # the fit's own seeds
        (["--step", "1.5"], "--step"),
        (["--stage", "everything"], "--stage"),
    ],
)
def test_bad_flags_are_one_line_exit_2(plan, tmp_path, flags, word):
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.fit_check", plan.source, "--out", str(tmp_path / "o"), *flags],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1 and word in res.stderr, res.stderr


def test_checking_before_the_fit_says_so(plan, tmp_path):
    res = subprocess.run(
        [sys.executable, "-m", "scenarios.fit_check", plan.source, "--out", str(tmp_path / "o"), "--stage", "validate"],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 2 and "no fit here" in res.stderr and len(res.stderr.strip().splitlines()) == 1


def test_a_setting_s_file_is_named_by_its_values_and_reference_not_by_how_the_reference_was_got(plan, tmp_path):
    """A reference measured now and the same one read from the calibration cache (which adds
    ``reused`` and keeps the measurement's statistics) name one file: a resumed ten-best stage
    finds its sweeps again instead of running them a second time."""
    out = tmp_path / "fit"
    fit(plan, out, workers=1, progress=False)
    trial = completed(study_of(plan, out))[0]
    fresh = {"a_ref_E": 0.7051, "a_ref_Ep": 0.8362, "periods": 824, "fingerprint": "abc"}
    reused = {**fresh, "reused": "/somewhere/calibration-abc.json", "periods": 824.0}
    assert setting_file(plan, out, trial, fresh) == setting_file(plan, out, trial, reused)
    other = setting_file(plan, out, trial, {**fresh, "a_ref_E": 0.7052})
    assert other != setting_file(plan, out, trial, fresh) and setting_file(plan, out, trial) != other

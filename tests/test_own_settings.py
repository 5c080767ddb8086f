"""Every command runs a scenario with its own ``selector:`` and ``duration_s:`` unless a flag
(or a plan's key) sets them explicitly; scenarios of one experiment that disagree are refused in
one line naming them and the flag that decides (issue 18, item 8)."""

from __future__ import annotations

from pathlib import Path

import pytest

from robot.scenario_files import load_scenario
from scenarios.core.errors import InputError
from scenarios.procedures.sweep_plan import make_plan, run_settings
from tests.helpers import refused

REPO = Path(__file__).resolve().parents[1]
LAYOUT = REPO / "scenarios" / "layouts" / "1E1Ep.yaml"


def own(tmp_path: Path, name: str = "mine", selector: str | None = "wta", duration: float = 7.0) -> Path:
    text = LAYOUT.read_text().replace("duration_s: 1800", f"duration_s: {duration:g}")
    if selector is not None:
        text += f"\nselector: {selector}\n"
    path = tmp_path / f"{name}.yaml"
    path.write_text(text)
    return path


def test_a_plan_honours_the_scenarios_own_selector_and_duration(tmp_path):
    mine = str(own(tmp_path))
    plan = make_plan([mine], [0], models=["NA"])
    assert {(k.selector, k.duration_s) for k in plan.keys} == {("wta", 7.0)}
    assert plan.settings["selector"] == "wta" and plan.settings["duration_s"] == 7.0
    # a flag given overrides them, explicitly
    assert {(k.selector, k.duration_s) for k in make_plan([mine], [0], "gpr", 3.0, models=["NA"]).keys} == {
        ("gpr", 3.0)
    }


def test_the_shipped_conditions_keep_their_fingerprints():
    assert (
        make_plan(["1E1Ep", "4E1Ep"], [0, 1]).fingerprints
        == make_plan(["1E1Ep", "4E1Ep"], [0, 1], "cbg", 1800.0).fingerprints
    )


def test_conditions_that_disagree_are_refused_unless_a_flag_decides(tmp_path, capsys):
    mine = str(own(tmp_path, selector=None, duration=7.0))
    with pytest.raises(InputError, match="duration_s"):
        run_settings({"1E1Ep": load_scenario(LAYOUT), mine: load_scenario(mine)})
    assert run_settings({"1E1Ep": load_scenario(LAYOUT), mine: load_scenario(mine)}, duration=5.0) == ("cbg", 5.0)
    out = tmp_path / "X"
    refused(
        "experiment",
        ["--conditions", "1E1Ep", mine, "--seeds", "0", "--out", str(out)],
        capsys,
        "--duration",
        "1800",
        "7",
    )
    wta = str(own(tmp_path, "wta", selector="wta", duration=1800))
    refused(
        "experiment",
        ["--conditions", "1E1Ep", wta, "--seeds", "0", "--out", str(out)],
        capsys,
        "--selector",
        "wta",
        "cbg",
    )
    assert not out.exists()


def test_experiment_runs_a_scenario_with_its_own_selector_and_duration(tmp_path, capsys):
    from scenarios.experiment import main
    from scenarios.store.result_files import read_records

    mine = str(own(tmp_path, duration=3.0))
    out = tmp_path / "X"
    assert (
        main(
            [
                "--conditions",
                mine,
                "--seeds",
                "0",
                "--models",
                "NA",
                "--out",
                str(out),
                "--workers",
                "1",
                "--quiet",
                "--no-report",
            ]
        )
        == 0
    )
    (record,) = read_records(out / "results.jsonl").records
    assert record["selector"] == "wta" and record["duration_s"] == 3.0


def test_calibrate_uses_its_references_own_selector_and_duration(tmp_path):
    from scenarios.procedures import calibration

    mine = str(own(tmp_path, duration=30.0))
    assert calibration.fingerprint(2, reference=mine) == calibration.fingerprint(
        2, 30.0, reference=mine, selector="wta"
    )
    assert calibration.fingerprint(2, reference=mine) != calibration.fingerprint(
        2, 30.0, reference=mine, selector="cbg"
    )
    assert calibration.fingerprint(2) == calibration.fingerprint(2, 1800.0, selector="cbg")  # the packaged one


def test_choice_test_runs_its_arena_with_the_arenas_own_selector(tmp_path, capsys):
    import json

    arena = REPO / "scenarios" / "layouts" / "choice.yaml"
    mine = tmp_path / "arena.yaml"
    mine.write_text(arena.read_text().replace("duration_s: 60", "duration_s: 2") + "\nselector: wta\n")
    from scenarios.choice_test import main

    assert main(["--E", "0.5", "--Ep", "0.5", "--scenario", str(mine), "--json"]) == 0
    cell = json.loads(capsys.readouterr().out)
    assert cell["selector"] == "wta"


def test_exposures_and_choice_maps_of_the_shipped_worlds_keep_their_fingerprints():
    import json

    from scenarios.procedures import exposure

    shipped = json.loads((REPO / "scenarios" / "rho" / "4E1Ep.json").read_text())
    assert (
        exposure.fingerprint("4E1Ep", 6)
        == exposure.fingerprint("4E1Ep", 6, 1800.0, selector="cbg")
        == shipped["fingerprint"]
    )


def test_a_calibration_reference_with_a_bad_selector_of_its_own_is_refused_before_running(tmp_path, capsys):
    mine = own(tmp_path, selector="nosuch")
    refused("calibrate", ["--reference", str(mine), "--seeds", "1"], capsys, "selector", "nosuch")

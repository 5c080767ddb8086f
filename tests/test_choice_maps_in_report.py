"""A report uses only the choice maps made for its experiment (issue 18, item 3).

Any ``OUT/choice/choice_*.json`` used to be scored as claim (e), e.g. one-cell WTA maps
written there by ``choice_test --grid --selector wta --step 0.5 --out OUT/choice``, under a
text that said "9 × 9 cells" whatever the grid. A map now carries the key of the experiment
it was made for (`scenarios.analysis.choice_maps.choice_key`: the fingerprint of its selector, parameters
and grid); any other is left out with one warning naming it, and the text states the real grid.
"""

from __future__ import annotations

import json

import pytest

from scenarios.analysis import choice_maps, report
from scenarios.procedures import choice_grid as grid
from scenarios.procedures import exposure
from scenarios.procedures.sweep import sweep
from scenarios.store.result_files import read_manifest

MAPS = ("1E1Ep", "4E1Ep", "1E4Ep")
TINY_GRID = {"step": 0.5, "seed": 0, "time_limit_s": 2.0}


@pytest.fixture(scope="module")
def folder(tmp_path_factory):
    out = tmp_path_factory.mktemp("experiment")
    sweep(out, ["1E1Ep"], 1, duration=5.0, workers=1, progress=False)
    return out


def claim_e(out):
    return next(c for c in json.loads((out / "claims.json").read_text())["claims"] if c["id"] == "e")


def test_maps_not_made_for_the_experiment_are_left_out_with_one_warning_each(folder, tmp_path):
    out = tmp_path / "x"
    out.mkdir()
    for name in ("manifest.json", "results.jsonl"):
        (out / name).write_bytes((folder / name).read_bytes())
    for label in MAPS:  # what choice_test --grid --selector wta --step 0.5 --out OUT/choice writes
        grid.choice_grid(
            out / "choice", label, exposure.rho_for(label), step=0.5, selector="wta", time_limit=2.0, workers=1
        )
    warnings = []
    report.build_report(out, warn=warnings.append, echo=None)
    for label in MAPS:
        named = [w for w in warnings if f"choice_{label}.json" in w]
        assert len(named) == 1 and "not made for this experiment" in named[0], warnings
    assert claim_e(out)["pass"] is None and "choice maps missing" in claim_e(out)["note"]
    assert "9 × 9" not in (out / "table1.md").read_text()


def test_the_experiments_own_maps_are_scored_and_their_grid_stated(folder, tmp_path, monkeypatch):
    out = tmp_path / "y"
    out.mkdir()
    for name in ("manifest.json", "results.jsonl"):
        (out / name).write_bytes((folder / name).read_bytes())
    monkeypatch.setattr(choice_maps, "EXPERIMENT_GRID", TINY_GRID)  # the experiment's grid, made tiny
    key = choice_maps.choice_key(read_manifest(out)["settings"])
    for label in MAPS:
        grid.choice_grid(
            out / "choice", label, exposure.rho_for(label), step=0.5, time_limit=2.0, workers=1, experiment=key
        )
    warnings = []
    report.build_report(out, warn=warnings.append, echo=None)
    assert not [w for w in warnings if "choice_" in w], warnings
    assert "not testable" not in claim_e(out)["note"]
    md = (out / "table1.md").read_text()
    assert "1 × 1 (E, Ep) cells (grid step 0.5)" in md and "9 × 9" not in md


def test_the_key_follows_the_selector_the_parameters_and_the_grid(folder, monkeypatch, tmp_path):
    settings = read_manifest(folder)["settings"]
    key = choice_maps.choice_key(settings)
    assert choice_maps.choice_key(json.loads(json.dumps(settings))) == key
    assert choice_maps.choice_key({**settings, "selector": "wta"}) != key
    changed = json.loads(json.dumps(settings))
    changed["conditions"]["1E1Ep"]["selection"]["saliences"]["weights"]["Sleep"] = 0.6
    assert choice_maps.choice_key(changed) != key
    monkeypatch.setattr(choice_maps, "EXPERIMENT_GRID", TINY_GRID)
    assert choice_maps.choice_key(settings) != key


def test_a_reused_map_is_stamped_for_the_experiment_that_reuses_it(tmp_path, monkeypatch):
    runs = []
    real = grid.run_grid
    monkeypatch.setattr(grid, "run_grid", lambda *a, **k: runs.append(1) or real(*a, **k))
    rho = exposure.rho_for("rho0")
    grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1)
    again = grid.choice_grid(tmp_path, "rho0", rho, step=0.5, time_limit=2.0, workers=1, experiment="K")
    assert len(runs) == 1 and again["reused"] and again["experiment"] == "K"
    assert json.loads((tmp_path / "choice_rho0.json").read_text())["experiment"] == "K"

"""rho crosses by channel name, never by position (issue 18, item 2).

A choice arena may hold a channel table of its own: the packaged channels in another order,
or a ninth. A rho file, an exposure or rho0 must reach each channel under its own name, the
JSON must print what the robot used, ``co_selected`` must read the arena's approach
channels, and a rho that misses a channel of the arena's table is one line naming it.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest
import yaml

from scenarios.cli import run
from scenarios.procedures import choice, choice_grid
from selection.channels import DEFAULT_CHANNELS, channels_from_data
from selection.motivation import AdaptiveMotivation
from selection.motivation_params import MotivationParams
from tests.helpers import NINTH, NINTH_PARAMETERS

REPO = Path(__file__).resolve().parents[1]
#: An exposure-like rho: every value different, so that a value on the wrong channel shows.
RHO = {
    "WanderEp": 0.87,
    "ApproachEp": 0.83,
    "ReloadEp": 0.9,
    "WanderE": 0.7,
    "ApproachE": 0.65,
    "ReloadE": 0.88,
    "AvoidObstacle": 0.75,
    "Sleep": 0.42,
}


def arena(tmp_path: Path, name: str, rows: list[dict], selection: dict | None = None) -> Path:
    data = yaml.safe_load((REPO / "scenarios" / "layouts" / "choice.yaml").read_text())
    data.update(name=name, channels=rows)
    if selection:
        data["selection"] = selection
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def rho_file(tmp_path: Path, rho: dict, name: str = "mine.json") -> Path:
    path = tmp_path / name
    path.write_text(json.dumps({"rho": rho}))
    return path


@pytest.fixture
def seen(monkeypatch):
    """Every choice run's recorder (channel names and rho rows) and its ``co_selected`` recomputed
    from the recorder by channel name."""
    runs = []
    real = choice.execute

    def execute(cfg, extra_stops=()):
        out = real(cfg, extra_stops)
        rec = out.recorder
        names = list(rec.actions)
        active = rec.active[: rec.n]
        co = bool(active.size and np.any(active[:, names.index("ApproachE")] & active[:, names.index("ApproachEp")]))
        runs.append({"rho": dict(zip(names, map(float, rec.rho[0]))), "co_selected": co})
        return out

    monkeypatch.setattr(choice, "execute", execute)
    return runs


def choice_cli(argv, capsys):
    from scenarios.choice_test import main

    with pytest.raises(SystemExit) as exit_:
        run(main, argv)
    out = capsys.readouterr()
    return exit_.value.code, out.out, out.err.splitlines()


def test_an_arena_whose_table_is_in_another_order_gets_each_rho_on_its_own_channel(tmp_path, capsys, seen):
    reversed_arena = arena(tmp_path, "reversed", list(reversed(DEFAULT_CHANNELS.to_list())))
    code, out, err = choice_cli(
        [
            "--E",
            "0.3",
            "--Ep",
            "0.8",
            "--rho",
            str(rho_file(tmp_path, RHO)),
            "--scenario",
            str(reversed_arena),
            "--time-limit",
            "8",
            "--json",
        ],
        capsys,
    )
    assert code == 0, err
    cell = json.loads(out)
    assert len(seen) == 2  # the arena and its mirror image
    for run_ in seen:
        assert run_["rho"] == pytest.approx(RHO)  # what the robot used, by name: the file's
    assert cell["rho"] == pytest.approx(RHO)  # what the JSON says is what it used
    assert cell["co_selected"] == seen[0]["co_selected"] and cell["mirror"]["co_selected"] == seen[1]["co_selected"]


def test_co_selected_reads_the_approach_channels_of_the_arenas_table():
    table = channels_from_data(list(reversed(DEFAULT_CHANNELS.to_list())), "reversed.yaml")
    to_E, to_Ep = choice.approach_channels(table)
    assert list(np.flatnonzero(to_E)) == [table.index("ApproachE")]
    assert list(np.flatnonzero(to_Ep)) == [table.index("ApproachEp")]


def test_a_nine_channel_arena_takes_a_nine_channel_rho_file_and_its_own_rho0(tmp_path, capsys, seen):
    nine = arena(tmp_path, "nine", DEFAULT_CHANNELS.to_list() + [NINTH], NINTH_PARAMETERS)
    code, out, err = choice_cli(
        [
            "--E",
            "0.3",
            "--Ep",
            "0.8",
            "--rho",
            str(rho_file(tmp_path, {**RHO, "WanderConst": 0.3})),
            "--scenario",
            str(nine),
            "--time-limit",
            "1",
            "--json",
        ],
        capsys,
    )
    assert code == 0, err
    assert json.loads(out)["rho"]["WanderConst"] == 0.3 and seen[0]["rho"]["WanderConst"] == pytest.approx(0.3)
    seen.clear()
    code, out, err = choice_cli(
        ["--E", "0.3", "--Ep", "0.8", "--scenario", str(nine), "--time-limit", "1", "--json"], capsys
    )
    assert code == 0, err
    assert json.loads(out)["rho"]["WanderConst"] == 0.5 and seen[0]["rho"]["WanderConst"] == pytest.approx(0.5)


@pytest.mark.parametrize("extra", [[], ["--grid", "--step", "0.5"]])
def test_a_rho_missing_a_channel_of_the_arenas_table_is_one_line_naming_it(tmp_path, capsys, seen, extra):
    nine = arena(tmp_path, "nine", DEFAULT_CHANNELS.to_list() + [NINTH], NINTH_PARAMETERS)
    mine = rho_file(tmp_path, RHO)
    cell = [] if extra else ["--E", "0.3", "--Ep", "0.8"]
    code, out, err = choice_cli(
        [
            *cell,
            *extra,
            "--rho",
            str(mine),
            "--scenario",
            str(nine),
            "--time-limit",
            "1",
            "--out",
            str(tmp_path / "maps"),
        ],
        capsys,
    )
    assert code == 2 and len(err) == 1 and err[0].startswith(f"error: {mine}: rho: missing WanderConst"), err
    code, out, err = choice_cli(
        [
            *cell,
            *extra,
            "--exposure",
            "4E1Ep",
            "--scenario",
            str(nine),
            "--time-limit",
            "1",
            "--out",
            str(tmp_path / "maps"),
        ],
        capsys,
    )
    assert code == 2 and len(err) == 1 and "--exposure 4E1Ep: rho: missing WanderConst" in err[0], err
    assert not seen and not (tmp_path / "maps").exists()


def test_a_rho_file_naming_a_channel_the_arena_lacks_is_refused(tmp_path, capsys):
    code, _, err = choice_cli(
        ["--E", "0.3", "--Ep", "0.8", "--rho", str(rho_file(tmp_path, {**RHO, "Dance": 0.5})), "--time-limit", "1"],
        capsys,
    )
    assert code == 2 and len(err) == 1 and "rho: unknown channel 'Dance'" in err[0], err


def test_the_motivation_takes_rho_by_name_in_its_own_table_order():
    table = channels_from_data(list(reversed(DEFAULT_CHANNELS.to_list())), "reversed.yaml")
    m = AdaptiveMotivation(MotivationParams.default(table), adaptive=False)
    m.set_rho(RHO)
    assert dict(zip(table.names, m.rho)) == pytest.approx(RHO)
    with pytest.raises(ValueError, match="rho: missing Sleep"):
        m.set_rho({k: v for k, v in RHO.items() if k != "Sleep"})


def test_a_choice_grid_fingerprint_takes_rho_by_name(tmp_path):
    """The same rho given in another key order is the same map; for the shipped arena the
    fingerprint is the one it always was (rho in the table's order)."""
    again = dict(reversed(list(RHO.items())))
    assert choice_grid.grid_fingerprint(RHO, 0.5, 0, "cbg", 5.0) == choice_grid.grid_fingerprint(
        again, 0.5, 0, "cbg", 5.0
    )

"""Written parameter files are validated before they replace the old one (issue 18, item 6).

``calibrate --reference ARENA_WITHOUT_Ep --parameters MINE --write`` exited 0 and wrote
``a_ref_Ep: 0.0000`` (any a_ref below 5e-5 rounded to 0), after which every command using
that file failed. Now the new file is loaded back through the loader every command uses
before it replaces the old one, a small reference keeps its digits, and a measurement that
cannot make a valid file is refused in one line with nothing written.
"""

from __future__ import annotations

import pytest

from scenarios import calibrate
from scenarios.cli import run
from scenarios.core.errors import InputError
from scenarios.procedures import calibration
from selection import load_parameters

REPO_PARAMETERS = "selection/parameters.yaml"
MINE = "motivation:\n  period_s: 5.0\n  a_ref_E: 0.5  # measured\n  a_ref_Ep: 0.5\n"
NO_EP = "name: noEp\nresources: {random: {E: 1}}\nrobot: {position: [0, 0], yaw_deg: 0}\nduration_s: 10\n"


def measured(a_E: float, a_Ep: float) -> dict:
    return {
        "a_ref_E": a_E,
        "a_ref_Ep": a_Ep,
        "periods": 2,
        "sd_E": 0.0,
        "sd_Ep": 0.0,
        "seeds": [100000],
        "duration_s": 10.0,
        "reference": "1E1Ep",
        "survived": 1,
        "fingerprint": "F",
        "parameter_set": "x",
    }


def calibrate_cli(argv, capsys):
    with pytest.raises(SystemExit) as exit_:
        run(calibrate.main, argv)
    return exit_.value.code, capsys.readouterr().err.splitlines()


@pytest.fixture
def mine(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_text(MINE)
    return path


@pytest.mark.parametrize("a_Ep", [3e-5, 4.9e-5, 0.0123456])
def test_a_small_reference_is_written_with_its_digits_and_the_file_loads(mine, a_Ep):
    calibration.write_references(measured(0.4836, a_Ep), mine)
    loaded = load_parameters(mine).motivation
    assert loaded.a_ref_Ep == pytest.approx(a_Ep, rel=1e-3) and loaded.a_ref_E == 0.4836
    assert "# measured" in mine.read_text()  # its other lines untouched


@pytest.mark.parametrize("a_Ep", [0.0, 1e-9, float("nan")])
def test_a_measurement_that_cannot_make_a_valid_file_is_refused_and_nothing_written(mine, tmp_path, a_Ep):
    with pytest.raises(InputError, match=r"mine.yaml: not written: the measured a_ref_Ep") as err:
        calibration.write_references(measured(0.5, a_Ep), mine)
    assert "\n" not in str(err.value)
    assert mine.read_text() == MINE and [p.name for p in tmp_path.iterdir()] == ["mine.yaml"]


def test_calibrate_write_of_a_zero_reference_exits_2_and_keeps_the_file(mine, capsys, monkeypatch):
    monkeypatch.setattr(calibrate, "measure", lambda *a, **k: measured(0.5, 0.0))
    code, err = calibrate_cli(["--seeds", "1", "--duration", "10", "--parameters", str(mine), "--write"], capsys)
    assert code == 2 and len(err) == 1 and err[0].startswith(f"error: {mine}: not written:"), err
    assert mine.read_text() == MINE
    load_parameters(mine)  # every command can still use it


def test_calibrate_write_with_a_reference_world_lacking_a_resource_is_refused_before_measuring(
    mine, tmp_path, capsys, monkeypatch
):
    world = tmp_path / "noEp.yaml"
    world.write_text(NO_EP)
    monkeypatch.setattr(calibrate, "measure", lambda *a, **k: pytest.fail("measured"))
    code, err = calibrate_cli(
        ["--seeds", "1", "--duration", "10", "--reference", str(world), "--parameters", str(mine), "--write"], capsys
    )
    assert code == 2 and len(err) == 1 and "holds no Ep resource" in err[0], err
    assert mine.read_text() == MINE


def test_calibrate_write_into_a_file_without_the_lines_is_refused_before_measuring(tmp_path, capsys, monkeypatch):
    partial = tmp_path / "partial.yaml"
    partial.write_text("motivation:\n  period_s: 5.0\n")
    monkeypatch.setattr(calibrate, "measure", lambda *a, **k: pytest.fail("measured"))
    code, err = calibrate_cli(["--seeds", "1", "--duration", "10", "--parameters", str(partial), "--write"], capsys)
    assert code == 2 and len(err) == 1 and "no line 'a_ref_E: <number>'" in err[0], err


def test_the_real_measurement_in_a_world_without_ep_writes_nothing(mine, tmp_path, monkeypatch):
    """End to end, without the command line's early check: 10 s in a world without Ep."""
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "cache"))
    world = tmp_path / "noEp.yaml"
    world.write_text(NO_EP)
    values = calibration.measure(1, 10.0, workers=1, parameters=str(mine), reference=str(world))
    assert values["a_ref_Ep"] == 0.0
    with pytest.raises(InputError, match="not written"):
        calibration.write_references(values, mine)
    assert mine.read_text() == MINE


def test_a_study_variant_file_is_validated_before_it_replaces_the_old_one(tmp_path):
    from scenarios.procedures.study import write_parameters

    path = tmp_path / "parameters.yaml"
    path.write_text(MINE)
    with pytest.raises(InputError, match=r"parameters.yaml: not written: the variant's parameters: not a valid"):
        write_parameters(path, {"motivation": {"a_ref_Ep": 0.0}}, "# header\n")
    assert path.read_text() == MINE

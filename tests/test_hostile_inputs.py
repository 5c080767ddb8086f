"""Hostile and nonsensical inputs get one short line, before anything is simulated or allocated.

Four classes: YAML constructs that explode or mislead (alias bombs, duplicate keys, deep
nesting), wrong types in a scenario's ``selection:`` overrides, values that make no
physical sense in a scenario, and a recorder asked for an absurd number of cycles.
"""

from __future__ import annotations

import math
import time
from pathlib import Path

import numpy as np
import pytest

from robot import strict_yaml
from robot.clocks import Clocks
from robot.errors import ScenarioError, quote
from robot.scenario import MAX_RESOURCES, max_random_resources
from robot.scenario_files import load_scenario
from robot.scenario_schema import MAX_DURATION_S
from scenarios.cli import run
from scenarios.cycle.settings import selection_parameters
from scenarios.store.recorder import INITIAL_ROWS, Recorder
from selection import ParameterError, load_parameters
from selection.decision import Decision
from selection.motivation_params import MIN_PERIOD_S
from tests.helpers import survival_cli

REPO = Path(__file__).resolve().parents[1]
LAYOUTS = REPO / "scenarios" / "layouts"
OK = "name: x\nresources: {random: {E: 1, Ep: 1}}\n"

#: "Billion laughs": 9 levels of 9 aliases, a few hundred bytes, 9**9 strings once expanded.
BOMB = (
    "a: &a [lol, lol, lol, lol, lol, lol, lol, lol, lol]\n"
    + "".join(f"{chr(98 + i)}: &{chr(98 + i)} [{', '.join([f'*{chr(97 + i)}'] * 9)}]\n" for i in range(8))
    + "name: bomb\nresources: {random: {E: 1}}\n"
)


def write(tmp_path: Path, text: str, name: str = "bad.yaml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def scenario_error(path: Path) -> str:
    with pytest.raises(ScenarioError) as err:
        load_scenario(path)
    message = str(err.value)
    assert "\n" not in message and len(message) < 400, message
    return message


def run_cli(module: str, argv: list[str], capsys) -> tuple[int, list[str]]:
    """Run an entry point in-process as ``python -m module argv``: (exit code, stderr lines)."""
    main = __import__(f"scenarios.{module}", fromlist=["main"]).main
    with pytest.raises(SystemExit) as exit_:
        run(main, argv)
    return exit_.value.code, capsys.readouterr().err.splitlines()


def assert_refused_by_clis(tmp_path: Path, scenario: Path, key: str, capsys) -> None:
    """survival and render both exit 2 with one line naming ``key`` and write nothing."""
    record, frames, out = tmp_path / "trial.npz", tmp_path / "frames", tmp_path / "render"
    code, err = run_cli(
        "survival",
        ["--scenario", str(scenario), "--duration", "1", "--record", str(record), "--frames", str(frames)],
        capsys,
    )
    assert code == 2 and len(err) == 1 and err[0].startswith(f"error: {scenario}: ") and key in err[0], err
    assert not record.exists() and not frames.exists()
    if key.startswith("selection"):
        return  # rendering a layout does not apply selection parameters
    code, err = run_cli("render", [str(scenario), "--out", str(out)], capsys)
    assert code == 2 and len(err) == 1 and key in err[0], err
    assert not out.exists()


# ---------------------------------------------------------------------------------------------
# 1. YAML: alias bombs, anchors, duplicate keys, deep nesting
# ---------------------------------------------------------------------------------------------


def test_an_alias_bomb_is_refused_at_once_by_the_cli(tmp_path):
    path = write(tmp_path, BOMB)
    assert len(BOMB) < 600
    record = tmp_path / "trial.npz"
    start = time.perf_counter()
    result = survival_cli(path, "--duration", "1", "--record", str(record))
    assert time.perf_counter() - start < 60
    assert result.returncode == 2, result.stderr
    lines = result.stderr.splitlines()
    assert len(lines) == 1, result.stderr
    assert lines[0].startswith(f"error: {path}: is not valid YAML at line 1, column 4: anchor &a in a: "), lines[0]
    assert "anchors and aliases" in lines[0] and "not allowed" in lines[0]
    assert not record.exists()


def test_an_alias_bomb_in_a_parameter_file_is_refused(tmp_path):
    path = write(
        tmp_path,
        "saliences:\n  weights: {Sleep: 0.5}\n"
        + BOMB.replace("name: bomb\n", "").replace("resources: {random: {E: 1}}\n", ""),
        "params.yaml",
    )
    with pytest.raises(
        ParameterError,
        match=r"params.yaml: cannot read parameters: not valid YAML at line 3, "
        r"column 4: anchor &a in a: anchors and aliases",
    ):
        load_parameters(path)


@pytest.mark.parametrize(
    "text, line, problem",
    [
        (OK + "robot: {E: 1.0}\nother: *nowhere\n", 4, "alias *nowhere in other: anchors and aliases"),
        (OK + "arena: &arena {size: 10}\n", 3, "anchor &arena in arena: anchors and aliases"),
        (OK + "obstacles:\n  - &o {position: [1, 1], size: [1, 1]}\n", 4, "anchor &o in obstacles[0]"),
        (OK + "name: y\n", 3, "duplicate key 'name' in (top level) (first given at line 1)"),
        (
            "name: x\nresources:\n  random: {E: 1, Ep: 1, E: 4}\n",
            3,
            "duplicate key 'E' in resources.random (first given at line 3)",
        ),
        (
            OK + "obstacles:\n  - position: [1, 1]\n    size: [1, 1]\n    position: [2, 2]\n",
            6,
            "duplicate key 'position' in obstacles[0] (first given at line 4)",
        ),
        (OK + "arena: {<<: {size: 10}, wall_height: 1}\n", 3, "merge key << in arena is not allowed"),
        (OK + "selection: " + "{a: " * 25 + "1" + "}" * 25 + "\n", 3, "is nested deeper than 20 levels"),
        (OK + "obstacles: " + "[" * 40 + "]" * 40 + "\n", 3, "is nested deeper than 20 levels"),
    ],
)
def test_anchors_duplicate_keys_and_deep_nesting_are_refused_with_the_line(tmp_path, text, line, problem):
    path = write(tmp_path, text)
    message = scenario_error(path)
    assert message.startswith(f"{path}: is not valid YAML at line {line}, "), message
    assert problem in message, message


def test_yaml_refusals_reach_the_cli_as_one_line(tmp_path, capsys):
    path = write(tmp_path, OK + "name: y\n")
    code, err = run_cli("survival", ["--scenario", str(path), "--duration", "1"], capsys)
    assert code == 2 and len(err) == 1 and "duplicate key 'name'" in err[0] and "line 3" in err[0], err


def test_parameter_files_refuse_duplicate_keys_and_deep_nesting(tmp_path):
    path = write(tmp_path, "motivation:\n  period_s: 10\n  period_s: 20\n", "params.yaml")
    with pytest.raises(
        ParameterError,
        match=r"params.yaml: cannot read parameters: not valid YAML at line 3, "
        r"column 3: duplicate key 'period_s' in motivation",
    ):
        load_parameters(path)
    write(tmp_path, "saliences: " + "[" * 30 + "]" * 30 + "\n", "params.yaml")
    with pytest.raises(ParameterError, match="nested deeper than 20 levels") as err:
        load_parameters(path)
    assert "\n" not in str(err.value)


def test_nesting_up_to_the_limit_is_fine_and_shipped_files_still_load():
    assert strict_yaml.load("a: " + "[" * 19 + "]" * 19)["a"] is not None
    for path in sorted(LAYOUTS.glob("*.yaml")):
        load_scenario(path)
    load_parameters()  # the packaged parameters.yaml, read with the same loader


def test_oversized_files_are_refused_before_reading(tmp_path):
    path = tmp_path / "huge.yaml"
    path.write_text(OK + "# " + "x" * strict_yaml.MAX_FILE_BYTES + "\n")
    message = scenario_error(path)
    assert message.startswith(f"{path}: cannot be read: it is larger than {strict_yaml.MAX_FILE_BYTES} bytes")
    with pytest.raises(ParameterError, match="larger than"):
        load_parameters(path)


def test_quoted_values_are_cut(tmp_path):
    assert quote("x" * 10_000).endswith("…") and len(quote("x" * 10_000)) == 60
    assert quote("a\nb", plain=True) == "a\\nb"
    message = scenario_error(write(tmp_path, OK + "arena: {size: '" + "9" * 5000 + "'}\n"))
    assert "arena.size" in message and "…" in message and len(message) < 200
    message = scenario_error(write(tmp_path, OK + "robot: {" + "k" * 1000 + ": 1}\n"))
    assert "robot.kkkk" in message and len(message) < 300


# ---------------------------------------------------------------------------------------------
# 2. Wrong types in selection overrides
# ---------------------------------------------------------------------------------------------

BAD_OVERRIDES = [
    ({"saliences": 3}, "saliences: must be a mapping with keys weights"),
    ({"saliences": [1, 2]}, "saliences: must be a mapping with keys weights"),
    ({"motivation": "fast"}, "motivation: must be a mapping with keys rho0"),
    ({"saliences": {"weights": None}}, "saliences.weights: must be a mapping {channel: number}"),
    ({"saliences": {"weights": "abcdefgh"}}, "saliences.weights: must be a mapping {channel: number}"),
    ({"saliences": {"persistence": 0.2}}, "saliences.persistence: must be a mapping {channel: number}"),
    ({"saliences": {"weights": True}}, "saliences.weights: must be a mapping {channel: number}"),
    ({"saliences": {"weights": [0.5] * 9}}, "saliences.weights: must be a mapping {channel: number}"),
    ({"saliences": {"weights": [True] * 8}}, "saliences.weights.WanderEp: must be a number in [0, 100], got True"),
    ({"saliences": {"weights": {"Sleep": None}}}, "saliences.weights.Sleep: must be a number in [0, 100], got None"),
    ({"saliences": {"weights": {"Sleep": "0.5"}}}, "saliences.weights.Sleep: must be a number in [0, 100], got '0.5'"),
    ({"saliences": {"weights": {"Sleep": -0.1}}}, "saliences.weights.Sleep: must be a number in [0, 100], got -0.1"),
    (
        {"saliences": {"persistence": {"ReloadE": -1}}},
        "saliences.persistence.ReloadE: must be a number in [0, 100], got -1",
    ),
    ({"saliences": {"weights": {1: 0.5}}}, "saliences.weights.1: unknown channel; allowed: WanderEp"),
    ({"saliences": {"avoid_distance_m": "far"}}, "saliences.avoid_distance_m: must be a number in (0, 100], got 'far'"),
    ({"saliences": {"sleep_threshold": False}}, "saliences.sleep_threshold: must be a number in [0, 1), got False"),
    ({"saliences": {"fc_input": None}}, "saliences.fc_input: must be one of ['raw', 'full'], got None"),
    ({"saliences": {"fc_input": ["raw"]}}, "saliences.fc_input: must be one of ['raw', 'full'], got ['raw']"),
    ({"motivation": {"rho0": None}}, "motivation.rho0: must be a mapping {channel: number}"),
    ({"motivation": {"rho0": {"Sleep": 1.0}}}, "motivation.rho0.Sleep: must be a number in (0, 1), got 1.0"),
    (
        {"motivation": {"rho0": {"Sleep": 0.95}}},
        "motivation.rho0.Sleep: must lie within [rho_min_sleep, rho_max_sleep] = [0.1, 0.9], got 0.95",
    ),
    ({"motivation": {"rho0": {"Sleep": 0}}}, "motivation.rho0.Sleep: must be a number in (0, 1), got 0"),
    ({"motivation": {"rho_min": 0.0}}, "motivation.rho_min: must be a number in (0, 1), got 0.0"),
    ({"motivation": {"rho_max": 1.5}}, "motivation.rho_max: must be a number in (0, 1), got 1.5"),
    ({"motivation": {"period_s": 0.05}}, "motivation.period_s: must be a number in [0.1, 86400], got 0.05"),
    ({"motivation": {"period_s": 1e300}}, "motivation.period_s: must be a number in [0.1, 86400], got 1e+300"),
    ({"motivation": {"period_s": float("inf")}}, "motivation.period_s: must be a number in [0.1, 86400], got inf"),
    ({"motivation": {"period_s": "25"}}, "motivation.period_s: must be a number in [0.1, 86400], got '25'"),
    (
        {"motivation": {"window_periods": 10**12}},
        "motivation.window_periods: must be an integer >= 1 and <= 10000, got 1000000000000",
    ),
    (
        {"motivation": {"window_periods": 2.0}},
        "motivation.window_periods: must be an integer >= 1 and <= 10000, got 2.0",
    ),
    (
        {"motivation": {"window_periods": None}},
        "motivation.window_periods: must be an integer >= 1 and <= 10000, got None",
    ),
    ({"motivation": {"count": None}}, "motivation.count: must be one of ['appearances', 'frames'], got None"),
    ({"motivation": {"a_ref_E": 1e-300}}, "motivation.a_ref_E: must be a number in [1e-06, 1e+06], got 1e-300"),
    ({"motivation": {"a_ref_Ep": None}}, "motivation.a_ref_Ep: must be a number in [1e-06, 1e+06], got None"),
    ({"motivation": {"k_sleep": -1.0}}, "motivation.k_sleep: must be a number in [0, 100], got -1.0"),
    ({"motivation": {None: 1}}, "motivation.None: unknown key; allowed: rho0"),
]


@pytest.mark.parametrize("overrides, message", BAD_OVERRIDES)
def test_bad_overrides_are_one_line_parameter_errors(overrides, message):
    with pytest.raises(ParameterError) as err:
        load_parameters(overrides=overrides)
    text = str(err.value)
    assert text.startswith("overrides: ") and message in text, text
    assert "\n" not in text and len(text) < 300


def test_a_null_section_changes_nothing():
    assert load_parameters(overrides={"saliences": None}) == load_parameters()


@pytest.mark.parametrize(
    "selection, key",
    [
        ("{saliences: {weights: null}}", "saliences.weights"),
        ("{saliences: 3}", "saliences: must be a mapping"),
        ("{motivation: {period_s: 0.01}}", "motivation.period_s"),
        ("{saliences: {weights: {Sleep: -1}}}", "saliences.weights.Sleep"),
    ],
)
def test_bad_overrides_in_a_scenario_are_refused_by_the_cli(tmp_path, capsys, selection, key):
    path = write(tmp_path, OK + f"selection: {selection}\n")
    scenario = load_scenario(path)  # the overrides are checked by selection, not by the scenario reader
    with pytest.raises(ScenarioError, match=f"{path}: selection: "):
        selection_parameters(scenario)
    assert_refused_by_clis(tmp_path, path, "selection: " + key, capsys)


def test_the_shortest_period_is_one_decision_cycle():
    assert MIN_PERIOD_S == Clocks().decision_dt
    assert load_parameters(overrides={"motivation": {"period_s": MIN_PERIOD_S}}).motivation.period_s == 0.1


# ---------------------------------------------------------------------------------------------
# 3. Values that make no physical sense
# ---------------------------------------------------------------------------------------------

NONSENSE = [
    ("arena: {size: 10, wall_thickness: 6}\n", "arena.wall_thickness", "in (0, 5]"),
    ("arena: {wall_thickness: 1.0e+300}\n", "arena.wall_thickness", "in (0, 7.5]"),
    ("arena: {wall_height: 11}\n", "arena.wall_height", "in (0, 10]"),
    ("obstacles: [{position: [1, 1], size: [1.0e+300, 1]}]\n", "obstacles[0].size", "at most the arena size 15 m"),
    ("obstacles: [{position: [1, 1], size: [1, 1], height: 1.0e+300}]\n", "obstacles[0].height", "in (0, 10]"),
    ("obstacles: [{position: [1, 1], size: [1, 1], height: .inf}]\n", "obstacles[0].height", "in (0, 10]"),
    (
        "obstacles: [" + ", ".join(["{position: [1, 1], size: [0.1, 0.1]}"] * 1001) + "]\n",
        "obstacles",
        "at most 1000 obstacles",
    ),
    ("resources: {random: {E: 1}, height: 1.0e+300}\n", "resources.height", "in (0, 10]"),
    ("resources: {random: {E: 1}, size: 1.0e+300}\n", "resources.size", "in [0.05, 5]"),
    ("resources: {random: {E: 1}, min_separation: 1.0e+300}\n", "resources.min_separation", "in [0, 15]"),
    ("resources: {random: {E: 1000000000}}\n", "resources.random.E", f"integer >= 0 and <= {MAX_RESOURCES}"),
    ("resources: {random: {E: 600, Ep: 600}}\n", "resources.random", f"at most {MAX_RESOURCES} resources"),
    (
        "resources: {placed: [" + ", ".join(["{type: E, position: [0, 0]}"] * 1001) + "]}\n",
        "resources.placed",
        f"at most {MAX_RESOURCES} resources",
    ),
    ("duration_s: 1.0e+15\n", "duration_s", "> 0 and at most 86400 (24 h)"),
    ("duration_s: .inf\n", "duration_s", "> 0 and at most 86400"),
    ("duration_s: .nan\n", "duration_s", "> 0 and at most 86400"),
    ("duration_s: -5\n", "duration_s", "> 0"),
    ("duration_s: '1800'\n", "duration_s", "number of seconds"),
    ("duration_s: true\n", "duration_s", "number of seconds"),
    ("name: '" + "n" * 500 + "'\n", "name", "at most 100 printable characters"),
    ('name: "two\\nlines"\n', "name", "on one line"),
]


@pytest.mark.parametrize("extra, key, allowed", NONSENSE)
def test_physically_absurd_scenarios_are_refused(tmp_path, extra, key, allowed):
    text = "name: x\nresources: {random: {E: 1, Ep: 1}}\n"
    if extra.split(":")[0] in ("resources", "name"):
        text = "name: x\n" if extra.startswith("resources") else "resources: {random: {E: 1, Ep: 1}}\n"
    path = write(tmp_path, text + extra)
    message = scenario_error(path)
    assert message.startswith(f"{path}: {key}: "), message
    assert allowed in message, message


@pytest.mark.parametrize(
    "extra, key",
    [
        ("arena: {size: 10, wall_thickness: 6}\n", "arena.wall_thickness"),
        ("obstacles: [{position: [1, 1], size: [1.0e+300, 1]}]\n", "obstacles[0].size"),
        ("duration_s: 1.0e+15\n", "duration_s"),
    ],
)
def test_absurd_scenarios_are_refused_by_the_clis(tmp_path, capsys, extra, key):
    assert_refused_by_clis(tmp_path, write(tmp_path, OK + extra), key, capsys)


def test_the_longest_duration_is_a_named_constant(tmp_path):
    assert MAX_DURATION_S == 86_400.0
    assert load_scenario(write(tmp_path, OK + "duration_s: 86400\n")).duration_s == MAX_DURATION_S


def test_random_counts_that_cannot_fit_are_refused_before_any_sampling(tmp_path, capsys):
    most = max_random_resources(15.0, 1.0, 1.0, 0.5)
    assert most == math.floor(13.0**2 / (math.pi / 4))
    path = write(tmp_path, f"name: x\nresources: {{random: {{E: {most}, Ep: 1}}}}\n")
    scenario = load_scenario(path)  # a count within MAX_RESOURCES loads; the layout refuses it at once
    start = time.perf_counter()
    with pytest.raises(ScenarioError) as err:
        scenario.layout(np.random.default_rng(0))
    assert time.perf_counter() - start < 0.1
    assert str(err.value).startswith(
        f"{path}: resources.random: cannot place {most + 1} random resources: at most {most} fit in this arena"
    )
    assert_refused_by_clis(tmp_path, path, "resources.random: cannot place", capsys)


def test_the_packing_bound():
    assert max_random_resources(15.0, 7.5, 1.0, 0.5) == 0  # no free square
    assert max_random_resources(3.0, 1.0, 1.0, 0.5) == 1  # a free square of 1 m: one at least
    assert max_random_resources(100.0, 1.0, 0.0, 0.05) == MAX_RESOURCES


# ---------------------------------------------------------------------------------------------
# 4. The recorder allocates what it records
# ---------------------------------------------------------------------------------------------


def _cycle(recorder: Recorder, i: int, gpi: bool = True) -> None:
    active = np.zeros(8, dtype=bool)
    active[i % 8] = True
    decision = Decision(np.full(8, i + 0.5) if gpi else None, np.full(8, (i % 10) / 10.0), active)
    recorder.record(
        i * 0.1,
        (i, -i, 0.5 * i),
        1.0 - i * 1e-6,
        i * 1e-6,
        np.full(8, float(i)),
        decision,
        i % 9 - 1,
        (i / 7.0, i / 11.0),
        np.full(8, 0.5),
        (0.1 * i, -0.2 * i),
    )


def _nbytes(recorder: Recorder) -> int:
    return sum(getattr(recorder, name).nbytes for name in recorder.arrays())


def test_a_huge_recorder_allocates_little_and_grows_past_its_first_chunk():
    recorder = Recorder(10**13)
    assert _nbytes(recorder) < 10 * 2**20
    n = INITIAL_ROWS * 2 + 17
    for i in range(n):
        _cycle(recorder, i, gpi=i % 3 != 0)
    assert recorder.n == n and _nbytes(recorder) < 10 * 2**20
    arrays = recorder.arrays()
    assert all(len(v) == n for v in arrays.values())
    assert np.array_equal(
        recorder.effect[: recorder.n], [i % 9 - 1 for i in range(n)]
    )  # as scenarios.cycle.trial reads it
    assert arrays["time_s"][n - 1] == (n - 1) * 0.1 and tuple(arrays["pose"][INITIAL_ROWS]) == (
        INITIAL_ROWS,
        -INITIAL_ROWS,
        0.5 * INITIAL_ROWS,
    )
    assert np.isnan(arrays["gpi"][0]).all() and (arrays["gpi"][1] == 1.5).all()
    assert arrays["active"].dtype == bool and arrays["effect"].dtype == np.int8


def test_the_recorder_stops_at_max_cycles_and_saves_what_it_recorded(tmp_path):
    recorder = Recorder(5)
    for i in range(5):
        _cycle(recorder, i)
    with pytest.raises(IndexError, match="at most 5 cycles"):
        _cycle(recorder, 5)
    from scenarios.store.recorder import load_recording

    path = recorder.save(tmp_path / "r.npz", {"seed": 1})
    loaded = load_recording(path)
    for name, values in recorder.arrays().items():
        assert loaded[name].dtype == values.dtype and np.array_equal(loaded[name], values, equal_nan=True), name
    assert Recorder(0).n == 0
    with pytest.raises(ValueError, match="max_cycles"):
        Recorder(-1)


@pytest.mark.parametrize("duration", [float("inf"), float("nan"), 1e15, 0.0, -1.0])
def test_a_trial_config_refuses_absurd_durations_given_in_code(duration):
    from robot.scenario_files import load_scenario
    from scenarios import LAYOUTS
    from scenarios.cycle.trial import TrialConfig

    with pytest.raises(ValueError, match="duration_s must be a number in"):
        TrialConfig(load_scenario(LAYOUTS / "1E1Ep.yaml"), duration_s=duration)

"""Issue 9: the choices the paper leaves open, as named options, each tested; parameter sets."""

import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from behaviours.command import STOP
from behaviours.repertoire import Repertoire
from robot.metabolism import Activity
from robot.percept import Percept, ResourceView
from scenarios.core.errors import InputError
from scenarios.core.seeding import parse_seeds
from scenarios.cycle.arbitration import NONE, arbitrate
from selection import ACTIONS, Action, AdaptiveMotivation, Decision, ParameterError, load_parameters
from selection.arbitration_params import ArbitrationParams
from selection.channels import DEFAULT_CHANNELS
from selection.motivation_params import MotivationParams
from selection.parameters import preset_names, resolve_parameter_set
from selection.rho_laws import law_form, period_availabilities, rho_laws
from selection.saliences import SalienceParams, salience_inputs

REPO = Path(__file__).resolve().parents[1]
IDX = {a: i for i, a in enumerate(ACTIONS)}
SLEEP = Action.Sleep


# -- Sleep's input ----------------------------------------------------------------------------------


@pytest.mark.parametrize("E, Ep", [(0.6, 0.7), (0.9, 0.9), (0.3, 0.5), (1.0, 1.0)])
def test_sleep_input_thresholded_is_2008_and_product_is_E_times_Ep(E, Ep):
    thresholded = SalienceParams.default().override(sleep_input="thresholded")
    product = SalienceParams.default().override(sleep_input="product")
    p = Percept(E=E, Ep=Ep)
    assert salience_inputs(p, thresholded)[SLEEP] == pytest.approx(max(E * Ep - 0.5, 0.0) / 0.5)
    assert salience_inputs(p, product)[SLEEP] == pytest.approx(E * Ep)
    # the other channels do not depend on the option
    keep = [i for i in range(len(ACTIONS)) if i != SLEEP]
    np.testing.assert_array_equal(salience_inputs(p, thresholded)[keep], salience_inputs(p, product)[keep])


def test_sleep_input_product_is_not_zero_where_the_wander_drive_is_active():
    """The seed's "Sleep is then in competition with WanderE": at E = 0.5, Ep = 0.9 the
    2008 form gives Sleep no input at all, the product does."""
    p = Percept(E=0.5, Ep=0.9)
    assert salience_inputs(p, SalienceParams.default().override(sleep_input="thresholded"))[SLEEP] == 0.0
    assert salience_inputs(p, SalienceParams.default().override(sleep_input="product"))[SLEEP] == pytest.approx(0.45)


def test_unknown_sleep_input_is_one_clear_error():
    with pytest.raises(ParameterError, match=r"saliences.sleep_input: must be one of \['thresholded', 'product'\]"):
        load_parameters(overrides={"saliences": {"sleep_input": "sum"}})


# -- the rho laws ---------------------------------------------------------------------------------------


def _motivation(**keys):
    return MotivationParams.default().override(keys)


@pytest.mark.parametrize(
    "law, x, expected",
    [
        ("linear", 2.0, 1.0),
        ("linear", 0.5, -0.5),
        ("log", 2.0, math.log(2.0)),
        ("log", 0.5, math.log(0.5)),
        ("log", 0.0, math.log(1e-3)),
        ("saturating", 2.0, math.tanh(1.0)),
        ("saturating", 100.0, math.tanh(99.0)),
    ],
)
def test_law_forms(law, x, expected):
    assert law_form(law, x) == pytest.approx(expected)


@pytest.mark.parametrize("law", ["linear", "log", "saturating"])
def test_every_law_is_rho0_at_the_reference_and_moves_the_right_way(law):
    m = _motivation(law=law, k_appetitive=0.1, k_sleep=0.1)
    rho0 = np.array(m.rho0)
    np.testing.assert_allclose(rho_laws(m, m.a_ref_E, m.a_ref_Ep), rho0)
    rich_e = rho_laws(m, 3 * m.a_ref_E, m.a_ref_Ep)
    assert rich_e[Action.WanderE] < rho0[Action.WanderE] and rich_e[Action.ApproachE] < rho0[Action.ApproachE]
    assert rich_e[Action.WanderEp] == rho0[Action.WanderEp]
    assert rich_e[SLEEP] > rho0[SLEEP]
    for fixed in (Action.ReloadE, Action.ReloadEp, Action.AvoidObstacle):
        assert rich_e[fixed] == rho0[fixed]


def test_log_law_gives_equal_steps_for_equal_ratios_and_saturating_is_bounded():
    m = _motivation(law="log", k_appetitive=0.1, rho_min=0.01, rho_max=0.99)
    a = m.a_ref_E
    steps = [rho_laws(m, a * 2**k, m.a_ref_Ep)[Action.WanderE] for k in range(4)]
    np.testing.assert_allclose(np.diff(steps), -0.1 * math.log(2.0))
    s = _motivation(law="saturating", k_appetitive=0.1, rho_min=0.01, rho_max=0.99)
    far = rho_laws(s, 1000 * a, s.a_ref_Ep)[Action.WanderE]
    assert far == pytest.approx(s.rho0[Action.WanderE] - 0.1, abs=1e-9)  # k * tanh(inf) = k


def test_bounds_are_per_group():
    m = _motivation(rho_min=0.5, rho_max=0.9, rho_min_sleep=0.2, rho_max_sleep=0.6, k_appetitive=1.0, k_sleep=1.0)
    rich = rho_laws(m, 10 * m.a_ref_E, 10 * m.a_ref_Ep)
    assert rich[Action.WanderE] == 0.5 and rich[Action.ApproachEp] == 0.5  # appetitive floor
    assert rich[SLEEP] == 0.6  # Sleep's own ceiling, not rho_max
    poor = rho_laws(m, 0.0, 0.0)
    assert poor[Action.WanderE] == 0.9 and poor[SLEEP] == 0.2


@pytest.mark.parametrize(
    "keys, message",
    [
        ({"law": "quadratic"}, r"motivation.law: must be one of \['linear', 'log', 'saturating'\]"),
        (
            {"rho_min_sleep": 0.7, "rho_max_sleep": 0.6},
            r"motivation.rho_max_sleep: must be > rho_min_sleep \(0.7\): 0 < rho_min_sleep < rho_max_sleep < 1",
        ),
        (
            {"rho_min_sleep": 0.6},
            r"motivation.rho0.Sleep: must lie within \[rho_min_sleep, rho_max_sleep\] = \[0.6, 0.9\], got 0.3",
        ),
        ({"normalise": "hour"}, r"motivation.normalise: must be one of \['period', 'waking_time'\]"),
        ({"start_at_reference": "yes"}, "motivation.start_at_reference: must be true or false, got 'yes'"),
    ],
)
def test_bad_law_and_estimator_options_are_one_clear_error(keys, message):
    with pytest.raises(ParameterError, match=message):
        load_parameters(overrides={"motivation": keys})


# -- the availability estimator ----------------------------------------------------------------------------


def _sightings(m: AdaptiveMotivation, periods: int, per_period: int, asleep_s: float = 0.0, dt: float = 0.1):
    """Feed ``periods`` periods, each with ``per_period`` E appearances and ``asleep_s``
    seconds asleep at its end."""
    cycles = int(round(m.params.period_s / dt))
    for _ in range(periods):
        for k in range(cycles):
            n = 1 if (k % 2 == 0 and k // 2 < per_period) else 0
            m.observe(
                Percept(views={"E": ResourceView(count=n, seen=bool(n))}),
                dt,
                awake=(k * dt < m.params.period_s - asleep_s),
            )


def test_start_at_reference_fills_the_window_with_a_ref():
    base = dict(period_s=10.0, window_periods=4)
    plain = AdaptiveMotivation(_motivation(**base))
    filled = AdaptiveMotivation(_motivation(**base, start_at_reference=True))
    _sightings(plain, 1, 3)
    _sightings(filled, 1, 3)
    a_ref = plain.params.a_ref_E
    assert plain.availability[0] == pytest.approx(3.0)
    assert filled.availability[0] == pytest.approx((3 * a_ref + 3.0) / 4)
    _sightings(filled, 3, 3)
    assert filled.availability[0] == pytest.approx(3.0)  # the reference has left the window


def test_waking_time_normalisation_does_not_read_sleep_as_scarcity():
    base = dict(period_s=10.0, window_periods=2)
    per_period = AdaptiveMotivation(_motivation(**base))
    waking = AdaptiveMotivation(_motivation(**base, normalise="waking_time"))
    for m in (per_period, waking):
        _sightings(m, 1, 2, asleep_s=5.0)  # 2 sightings in 5 s awake
    assert per_period.availability[0] == pytest.approx(2.0)
    assert waking.availability[0] == pytest.approx(4.0)  # 2 per 5 s awake = 4 per period awake
    assert waking.period_awake_s == [pytest.approx(5.0)]
    # a period slept through adds nothing to the waking-time average
    _sightings(waking, 1, 0, asleep_s=10.0)
    assert waking.availability[0] == pytest.approx(4.0)
    assert period_availabilities(waking.params, waking.period_counts, waking.period_awake_s) == [
        (pytest.approx(4.0), 0.0)
    ]


def test_count_frames_counts_cycles_in_view_appearances_counts_rising_edges():
    frames = AdaptiveMotivation(_motivation(period_s=1.0, count="frames"))
    edges = AdaptiveMotivation(_motivation(period_s=1.0, count="appearances"))
    for m in (frames, edges):
        for _ in range(10):
            m.observe(Percept(views={"E": ResourceView(count=1, seen=True)}), 0.1)
    assert frames.period_counts == [(10, 0)] and edges.period_counts == [(1, 0)]


# -- what the robot does when nothing is selected ------------------------------------------------------------


def _decision(gpi=None, **eff):
    e = np.zeros(len(ACTIONS))
    for name, value in eff.items():
        e[IDX[name]] = value
    g = None if gpi is None else np.array([gpi.get(a, 0.2) for a in ACTIONS])
    return Decision(g, e, e > 0)


@pytest.fixture
def rep():
    return Repertoire(np.random.default_rng(0), channels=DEFAULT_CHANNELS)


def test_idle_stand_still_stops_and_idle_wander_moves_slowly(rep):
    still = arbitrate(_decision(), Percept(), rep, ArbitrationParams.default().override(idle="stand_still"))
    assert still.command == STOP and still.effect == NONE
    params = ArbitrationParams.default().override(idle="wander", idle_wander_factor=0.5)
    moving = arbitrate(_decision(), Percept(), Repertoire(np.random.default_rng(0), channels=DEFAULT_CHANNELS), params)
    wander = Repertoire(np.random.default_rng(0), channels=DEFAULT_CHANNELS).command("WanderE", Percept())
    assert moving.effect == NONE and moving.activity is Activity.AWAKE  # recorded as idle all the same
    assert moving.command.v == pytest.approx(0.5 * wander.v) and moving.command.v > 0
    assert moving.command.omega == pytest.approx(0.5 * wander.omega)


def test_idle_wander_does_not_override_sleep_or_reload(rep):
    params = ArbitrationParams.default().override(idle="wander")
    assert arbitrate(_decision(Sleep=1.0), Percept(), rep, params).command == STOP
    out = arbitrate(_decision(ReloadE=1.0), Percept(views={"E": ResourceView(on=True)}), rep, params)
    assert out.command == STOP and out.activity is Activity.RELOAD_E


# -- the blend rule and ties ----------------------------------------------------------------------------------

TWO_SIDES = Percept(
    E=0.1,
    Ep=0.7,
    views={
        "E": ResourceView(seen=True, bearing=0.26, width=0.1),
        "Ep": ResourceView(seen=True, bearing=-0.26, width=0.1),
    },
    time_s=1.0,
)


def _blend(rule):
    return ArbitrationParams.default().override(blend=rule)


def test_sum_blend_of_two_full_approaches_cancels_their_turns(rep):
    both = _decision(gpi={"ApproachE": 0.001, "ApproachEp": 0.01}, ApproachE=1.0, ApproachEp=1.0)
    out = arbitrate(both, TWO_SIDES, rep, _blend("sum"))
    assert out.command.omega == pytest.approx(0.0, abs=1e-12)  # the flaw the mirrored maps show


def test_most_disinhibited_follows_the_lowest_gpi_whatever_the_channel_order(rep):
    e_wins = _decision(gpi={"ApproachE": 0.001, "ApproachEp": 0.01}, ApproachE=1.0, ApproachEp=1.0)
    ep_wins = _decision(gpi={"ApproachE": 0.01, "ApproachEp": 0.001}, ApproachE=1.0, ApproachEp=1.0)
    toward_e = arbitrate(e_wins, TWO_SIDES, rep, _blend("most_disinhibited"))
    toward_ep = arbitrate(ep_wins, TWO_SIDES, rep, _blend("most_disinhibited"))
    assert toward_e.command == rep.command("ApproachE", TWO_SIDES) and toward_e.command.omega > 0
    assert toward_ep.command == rep.command("ApproachEp", TWO_SIDES) and toward_ep.command.omega < 0
    # the recorded effect breaks the efficiency tie the same way, in every blend rule
    for rule in ("sum", "mean", "most_disinhibited"):
        assert arbitrate(e_wins, TWO_SIDES, rep, _blend(rule)).effect == IDX["ApproachE"]
        assert arbitrate(ep_wins, TWO_SIDES, rep, _blend(rule)).effect == IDX["ApproachEp"]


def test_most_disinhibited_still_adds_the_avoidance(rep):
    p = Percept(views={"E": ResourceView(seen=True, bearing=0.2, width=0.1)}, sfl=0.8, sfr=2.0, time_s=3.0)
    d = _decision(gpi={"ApproachE": 0.01, "WanderE": 0.1}, ApproachE=0.9, WanderE=0.4, AvoidObstacle=0.3)
    out = arbitrate(d, p, rep, _blend("most_disinhibited"))
    approach, avoid = rep.command("ApproachE", p), rep.command("AvoidObstacle", p)
    assert out.command.v == pytest.approx(0.9 * approach.v + 0.3 * avoid.v)
    assert out.command.omega == pytest.approx(0.9 * approach.omega + 0.3 * avoid.omega)


def test_mean_blend_is_the_efficiency_weighted_mean(rep):
    p = Percept(views={"E": ResourceView(seen=True, bearing=0.2, width=0.1)}, sfl=0.8, sfr=2.0, time_s=3.0)
    approach, avoid = rep.command("ApproachE", p), rep.command("AvoidObstacle", p)
    out = arbitrate(_decision(ApproachE=0.6, AvoidObstacle=0.2), p, rep, _blend("mean"))
    assert out.command.v == pytest.approx((0.6 * approach.v + 0.2 * avoid.v) / 0.8)
    lone = arbitrate(_decision(ApproachE=0.45), p, rep, _blend("mean"))
    assert lone.command.v == pytest.approx(approach.v)  # a barely selected channel no longer crawls


def test_unknown_blend_is_one_clear_error():
    with pytest.raises(
        ParameterError, match=r"arbitration.blend: must be one of \['sum', 'mean', 'most_disinhibited'\]"
    ):
        load_parameters(overrides={"arbitration": {"blend": "max"}})


# -- parameter sets (presets) ---------------------------------------------------------------------------


def test_presets_resolve_by_name_and_files_by_path(tmp_path):
    assert "v0.2-table1" in preset_names()
    assert resolve_parameter_set("v0.2-table1").is_file()
    own = tmp_path / "mine.yaml"
    own.write_text("arbitration: {blend: mean}\n")
    assert load_parameters(resolve_parameter_set(str(own))).arbitration.blend == "mean"
    with pytest.raises(ParameterError, match="neither a preset .*v0.2-table1.* nor an existing .yaml file"):
        resolve_parameter_set("no-such-preset")


def test_the_v02_preset_pins_every_key():
    import yaml

    data = yaml.safe_load(resolve_parameter_set("v0.2-table1").read_text())
    for section, cls in (
        ("saliences", SalienceParams),
        ("motivation", MotivationParams),
        ("arbitration", ArbitrationParams),
    ):
        assert set(data[section]) == set(cls.allowed_keys()), section
    p = load_parameters(resolve_parameter_set("v0.2-table1"))
    assert (p.saliences.sleep_input, p.motivation.law, p.arbitration.blend, p.arbitration.idle) == (
        "thresholded",
        "linear",
        "sum",
        "stand_still",
    )


def test_a_bad_parameter_set_on_the_command_line_is_one_line_exit_2(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("motivation: {law: cubic}\n")
    for value in ("nope", str(bad)):
        res = subprocess.run(
            [
                sys.executable,
                "-m",
                "scenarios.survival",
                "--scenario",
                str(REPO / "scenarios/layouts/1E1Ep.yaml"),
                "--duration",
                "1",
                "--parameters",
                value,
            ],
            capture_output=True,
            text=True,
            cwd=REPO,
        )
        assert res.returncode == 2 and len(res.stderr.strip().splitlines()) == 1, res.stderr
        assert res.stderr.startswith("error: --parameters: ")


@pytest.mark.parametrize(
    "given, seeds",
    [
        (["0-4"], [0, 1, 2, 3, 4]),
        (["1000", "1003"], [1000, 1003]),
        (["3,5,7"], [3, 5, 7]),
        (["10-12", "11-13"], [10, 11, 12, 13]),
    ],
)
def test_seed_ranges_and_lists(given, seeds):
    assert parse_seeds(given) == seeds


@pytest.mark.parametrize("given", [["a"], ["5-3"], ["-1"], ["1-"], [""]])
def test_bad_seeds_are_usage_errors(given):
    with pytest.raises(InputError, match="--seeds"):
        parse_seeds(given)


# -- whole trials ---------------------------------------------------------------------------------------------


def test_the_v02_preset_still_gives_the_committed_table1_v02_settings_and_layouts():
    """The committed results/table1-v0.2 trials were made with the numerics before version 0.4.0
    (tests/test_portable.py says why those part a trajectory in its last bits; their folder is rerun
    once the fit issue settles the default). What holds across that change: the preset resolves to
    the parameters those records hold (every one they name; options added since are additions), and
    the seed to the same layout."""
    from scenarios.procedures.sweep import run_one
    from scenarios.procedures.sweep_plan import TrialKey
    from scenarios.store.result_files import read_records

    stored = next(
        r
        for r in read_records(REPO / "results/table1-v0.2/results.jsonl").records
        if (r["condition"], r["seed"], r["model"]) == ("1E1Ep", 0, "NA")
    )
    again = run_one(TrialKey("1E1Ep", 0, "NA", "cbg", 1.0, "", "v0.2-table1"))
    assert again["parameter_set"] == "v0.2-table1"
    assert again["layout"] == stored["layout"]

    def shared(a, b, path=""):
        if isinstance(a, dict) and isinstance(b, dict):
            for k in set(a) & set(b):
                shared(a[k], b[k], f"{path}.{k}")
        else:
            assert a == b, path

    shared(again["parameters"], stored["parameters"])
    weights = again["parameters"]["selection"]["saliences"]["weights"]
    assert weights == stored["parameters"]["selection"]["saliences"]["weights"]


OPTIONS = {
    "saliences": {"sleep_input": "product"},
    "motivation": {
        "rho0": {"Sleep": 0.3},
        "law": "log",
        "normalise": "waking_time",
        "start_at_reference": True,
        "period_s": 5.0,
    },
    "arbitration": {"blend": "most_disinhibited", "idle": "wander"},
}


def test_a_trial_with_every_new_option_runs_and_is_deterministic(tmp_path):
    import yaml

    from robot.scenario_files import load_scenario
    from scenarios.cycle.trial import TrialConfig, run_trial
    from scenarios.store.results import without_wall_fields

    preset = tmp_path / "options.yaml"
    preset.write_text(yaml.safe_dump(OPTIONS))
    scenario = load_scenario(REPO / "scenarios/layouts/4E1Ep.yaml")
    cfg = TrialConfig(scenario, seed=3, adaptive=True, duration_s=40.0, parameters=str(preset))
    first, second = run_trial(cfg).to_record(), run_trial(cfg).to_record()
    assert without_wall_fields(first) == without_wall_fields(second)
    sel = first["parameters"]["selection"]
    assert sel["saliences"]["sleep_input"] == "product" and sel["arbitration"]["idle"] == "wander"
    assert sel["motivation"]["law"] == "log" and len(first["period_awake_s"]) == len(first["period_counts"]) == 8
    default = run_trial(TrialConfig(scenario, seed=3, adaptive=True, duration_s=40.0)).to_record()
    assert without_wall_fields(default)["final"] != without_wall_fields(first)["final"]


@pytest.mark.parametrize("E, Ep", [(0.2, 0.9), (0.8, 0.2)])
def test_a_mirrored_choice_arena_gives_the_mirrored_trajectory(tmp_path, E, Ep):
    """A cell where one approach alone is selected: the trajectory in the mirror image is
    the reflection (y -> -y, yaw -> -yaw) of the shipped one, to within Bullet's drift."""
    from scenarios.cycle.loop import OnResource
    from scenarios.cycle.trial import TrialConfig, execute
    from scenarios.procedures.choice import choice_arena
    from scenarios.store.recorder import load_recording

    motivation = load_parameters().motivation
    rho0 = dict(zip(motivation.channels.names, motivation.rho0))  # rho crosses by channel name
    poses = []
    for mirror in (False, True):
        path = tmp_path / f"m{int(mirror)}.npz"
        on = OnResource()
        execute(
            TrialConfig(choice_arena(mirror), E=E, Ep=Ep, rho=rho0, duration_s=20.0, record=path), extra_stops=(on,)
        )
        assert on.resource == ("E" if E < 0.5 else "Ep")
        poses.append(load_recording(path)["pose"])
    shipped, mirrored = poses
    assert len(shipped) == len(mirrored) and len(shipped) > 20
    assert np.abs(shipped[:, 1]).max() > 0.3  # it really turned towards one side
    np.testing.assert_allclose(mirrored[:, 0], shipped[:, 0], atol=0.02)
    np.testing.assert_allclose(mirrored[:, 1], -shipped[:, 1], atol=0.02)
    np.testing.assert_allclose(mirrored[:, 2], -shipped[:, 2], atol=0.02)


def test_when_efficiency_and_gpi_both_tie_the_higher_salience_wins_not_the_channel_order(rep):
    """Two strong inputs drive both approaches' GPi to 0 (measured in the choice arena at
    E = 0.1, Ep = 0.7): the salience settles the command and the recorded effect."""
    tied = _decision(gpi={"ApproachE": 0.0, "ApproachEp": 0.0}, ApproachE=1.0, ApproachEp=1.0)
    for high, low in (("ApproachE", "ApproachEp"), ("ApproachEp", "ApproachE")):
        saliences = np.zeros(len(ACTIONS))
        saliences[IDX[high]], saliences[IDX[low]] = 0.91, 0.62
        out = arbitrate(tied, TWO_SIDES, rep, _blend("most_disinhibited"), saliences)
        assert out.command == rep.command(high, TWO_SIDES) and out.effect == IDX[high]
        assert arbitrate(tied, TWO_SIDES, rep, _blend("sum"), saliences).effect == IDX[high]
    # without saliences an exact tie is blended half and half: the straight line between the two
    both = arbitrate(tied, TWO_SIDES, rep, _blend("most_disinhibited"))
    assert both.command.omega == pytest.approx(0.0, abs=1e-12)

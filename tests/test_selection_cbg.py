"""The CBG: the paper's §4.2 selection test, rest level, contraction, configurations, inputs."""

from dataclasses import replace

import numpy as np
import pytest

from selection import cbg_kernel
from selection.basal_ganglia import _rest_level
from selection.cbg import CBG, CBG_CONFIGURATIONS, CBGParams

TWO_SECONDS = 2000  # Euler steps of 1 ms


def test_paper_selection_test_section_4_2():
    """Girard et al. 2008 §4.2 (N = 6, paper configuration, each vector held 2 s, from zero)."""
    bg = CBG(6)
    s = np.zeros(6)

    gpi = bg.step(s, TWO_SECONDS)
    np.testing.assert_allclose(gpi, 0.0955, atol=1e-3)

    s[0] = 0.4
    gpi = bg.step(s, TWO_SECONDS)
    assert gpi[0] == pytest.approx(0.0145, abs=1e-3)
    assert list(np.flatnonzero(bg.active())) == [0]

    s[1] = 0.6
    gpi = bg.step(s, TWO_SECONDS)
    assert gpi[1] == pytest.approx(0.0, abs=1e-3)
    assert list(np.flatnonzero(bg.active())) == [1]

    s[0] = 0.6
    gpi = bg.step(s, TWO_SECONDS)
    assert gpi[0] == pytest.approx(0.030, abs=1e-3)
    assert gpi[1] == pytest.approx(0.029, abs=1e-3)
    assert list(np.flatnonzero(bg.active())) == [0, 1]

    s[0] = 0.4
    gpi = bg.step(s, TWO_SECONDS)
    assert gpi[1] == pytest.approx(0.0, abs=1e-3)
    assert list(np.flatnonzero(bg.active())) == [1]


def test_rest_level_depends_on_the_number_of_channels():
    assert CBG(6).rest_level == pytest.approx(0.0955, abs=1e-4)
    assert CBG(8).rest_level < CBG(6).rest_level - 0.01


def test_rest_level_is_gpi_after_one_second_of_zero_salience_and_is_cached():
    bg = CBG(5)
    np.testing.assert_array_equal(bg.step(np.zeros(5), 1000), bg.rest_level)
    hits = _rest_level.cache_info().hits
    assert CBG(5).rest_level == bg.rest_level
    assert _rest_level.cache_info().hits == hits + 1


def test_efficiencies_and_active_follow_eq_17():
    bg = CBG(8)
    gpi = bg.step([0.1, 0.7, 0.0, 0.3, 0.0, 0.0, 0.5, 0.0], 300)
    rest = bg.rest_level
    np.testing.assert_array_equal(bg.efficiencies(), np.maximum(0.0, 1.0 - gpi / rest))
    np.testing.assert_array_equal(bg.active(), gpi < rest)
    assert bg.active()[1] and not bg.active()[2]
    assert np.all((bg.efficiencies() >= 0) & (bg.efficiencies() <= 1))


def test_contraction_two_random_initial_states_converge_to_the_same_gpi():
    rng = np.random.default_rng(3)
    s = rng.uniform(0, 1, 8)
    runs = []
    for _ in range(2):
        bg = CBG(8)
        bg.set_state(rng.uniform(0, 1, (7, 8)), rng.uniform(0, 1, 2))
        first = bg.step(s, 1)
        runs.append((first, bg.step(s, 3000)))
    assert np.abs(runs[0][0] - runs[1][0]).max() > 0.05  # the starts really differ
    np.testing.assert_allclose(runs[0][1], runs[1][1], atol=1e-9)


def test_the_two_configurations_are_one_model_with_the_same_steady_state():
    paper, reference = CBG(6, config="paper"), CBG(6, config="reference")
    s = np.array([0.4, 0.6, 0.1, 0.0, 0.0, 0.2])
    np.testing.assert_allclose(paper.step(s, 5000), reference.step(s, 5000), atol=1e-7)
    assert paper.kernel is reference.kernel
    p, r = CBG_CONFIGURATIONS["paper"], CBG_CONFIGURATIONS["reference"]
    assert (p.tau_d, p.tau_gpe, p.tau_gpi, p.tau_fs, p.tau_stn, p.tau_th, p.tau_trn, p.tau_fc) == (
        0.04,
        0.04,
        0.04,
        0.005,
        0.005,
        0.005,
        0.005,
        0.08,
    )
    assert (r.tau_d, r.tau_gpe, r.tau_gpi, r.tau_fs, r.tau_stn) == (0.02, 0.02, 0.02, 0.005, 0.005)
    assert (r.u_th, r.u_fc, r.u_trn, r.u_d, r.u_gpi) == (2.0, 2.0, 2.0, 1.0, 1.0)
    assert CBG(6).params == p


def test_custom_parameters_by_params_or_config():
    stronger_gpi = replace(CBGParams(), i_gpi=0.2)
    s = np.array([0.3, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    a = CBG(8, params=stronger_gpi).step(s, 500)
    b = CBG(8, config=stronger_gpi).step(s, 500)
    np.testing.assert_array_equal(a, b)
    assert np.abs(a - CBG(8).step(s, 500)).max() > 1e-2
    assert CBG(8, params=stronger_gpi).rest_level > CBG(8).rest_level + 1e-2


def test_state_carries_over_and_reset_returns_to_zero():
    s = np.full(8, 0.3)
    bg = CBG(8)
    bg.step(s, 50)
    second = bg.step(s, 50)
    np.testing.assert_array_equal(second, CBG(8).step(s, 100))
    bg.reset()
    np.testing.assert_array_equal(bg.gpi, np.zeros(8))
    np.testing.assert_array_equal(bg.fc, np.zeros(8))
    np.testing.assert_array_equal(bg.step(s, 100), second)


def test_returned_arrays_are_copies():
    bg = CBG(8)
    gpi = bg.step(np.full(8, 0.2), 100)
    gpi[:] = -1.0
    bg.fc[:] = -1.0
    assert np.all(bg.gpi >= 0) and np.all(bg.fc >= 0)


def test_fc_input_can_differ_from_the_striatal_salience():
    s = np.array([0.5, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    same = CBG(8)
    same.step(s, 300)
    lower_fc = CBG(8)
    lower_fc.step(s, 300, fc_input=0.5 * s)
    assert lower_fc.fc[0] < same.fc[0] - 0.05


def test_kernel_layout_constants_match_the_parameter_names():
    for index, name in enumerate(cbg_kernel.PARAMETERS):
        assert getattr(cbg_kernel, name.upper()) == index
    assert [f for f in CBGParams.__dataclass_fields__] == list(cbg_kernel.PARAMETERS)
    np.testing.assert_array_equal(CBGParams().vector()[cbg_kernel.W_GPI_TH], 0.18)


@pytest.mark.parametrize(
    "saliences, n_steps, message",
    [
        (np.zeros(7), 100, "shape"),
        (np.zeros((2, 8)), 100, "shape"),
        ([0.1] * 7 + [float("nan")], 100, "finite"),
        ([0.1] * 7 + [float("inf")], 100, "finite"),
        (["a"] * 8, 100, "numbers"),
        (np.zeros(8), -1, "non-negative"),
        (np.zeros(8), 2.5, "non-negative"),
        (np.zeros(8), True, "non-negative"),
    ],
)
def test_bad_inputs_raise_value_error(saliences, n_steps, message):
    bg = CBG(8)
    with pytest.raises(ValueError, match=message):
        bg.step(saliences, n_steps)
    np.testing.assert_array_equal(bg.gpi, np.zeros(8))  # nothing was integrated


def test_bad_construction_raises_value_error():
    with pytest.raises(ValueError, match="allowed"):
        CBG(8, config="nonsense")
    with pytest.raises(ValueError, match="n_channels"):
        CBG(0)
    with pytest.raises(ValueError, match="tau_fc"):
        replace(CBGParams(), tau_fc=0.0)
    with pytest.raises(ValueError, match="w_fc_d"):
        replace(CBGParams(), w_fc_d=float("nan"))
    with pytest.raises(ValueError, match="steps_per_decision"):
        CBG(8, steps_per_decision=-5)


def test_zero_steps_changes_nothing():
    bg = CBG(8)
    np.testing.assert_array_equal(bg.step(np.ones(8), 0), np.zeros(8))


def test_an_idle_cbg_selects_nothing_despite_the_rest_level_creep():
    bg = CBG(8)
    gpi = bg.step(np.zeros(8), 5000)
    assert (gpi < bg.rest_level).all()  # the creep: every GPi a hair below the 1 s rest level
    assert not bg.active().any()  # ... which the activity margin does not count as selection
    strict = CBG(8, activity_margin=0.0)
    strict.step(np.zeros(8), 5000)
    assert strict.active().all()
    with pytest.raises(ValueError, match="activity_margin"):
        CBG(8, activity_margin=1.0)

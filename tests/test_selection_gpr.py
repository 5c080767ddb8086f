"""The GPR baseline: its interface, and where it differs from the CBG (it is not contracting)."""

from dataclasses import replace

import numpy as np
import pytest

from selection import CBG, GPR, GPRParams, gpr_kernel

TWO_SECONDS = 2000
TEN_SECONDS = 10000


def _select_then_equalise(model):
    """§4.2 steps 3 then 4: S = (0.4, 0.6) for 2 s, then (0.6, 0.6) for 10 s; GPi and active set."""
    bg = model(6)
    bg.step([0.4, 0.6, 0, 0, 0, 0], TWO_SECONDS)
    gpi = bg.step([0.6, 0.6, 0, 0, 0, 0], TEN_SECONDS)
    return gpi, bg.active()


def _fresh(model):
    """S = (0.6, 0.6) for 10 s from the zero state."""
    bg = model(6)
    gpi = bg.step([0.6, 0.6, 0, 0, 0, 0], TEN_SECONDS)
    return gpi, bg.active()


def test_gpr_result_depends_on_history_where_the_cbg_does_not():
    """Same saliences S1 = S2 = 0.6 held 10 s, two histories (§4.2 step 4 vs from zero).

    The CBG is contracting: it forgets the history (slowly: after 2 s it is at the paper's
    0.030 / 0.029, after 10 s at 0.02976 for both) and selects channels 1 and 2 together,
    exactly as from zero. The GPR is not: after channel 2 was selected it keeps channel 2
    alone for good and never selects channel 1, whereas from zero it treats the two alike
    and selects both.
    """
    cbg_history, cbg_active = _select_then_equalise(CBG)
    cbg_fresh, _ = _fresh(CBG)
    np.testing.assert_allclose(cbg_history, cbg_fresh, atol=1e-6)
    assert list(np.flatnonzero(cbg_active)) == [0, 1]

    gpr_history, gpr_active = _select_then_equalise(GPR)
    gpr_fresh, gpr_fresh_active = _fresh(GPR)
    assert list(np.flatnonzero(gpr_active)) == [1]  # channel 1 not selected
    assert gpr_history[0] - gpr_history[1] > 0.2
    assert gpr_fresh[0] == gpr_fresh[1]
    assert np.abs(gpr_history - gpr_fresh).max() > 0.1
    assert list(np.flatnonzero(gpr_fresh_active)) == [0, 1]


def test_gpr_selects_the_single_salient_channel():
    bg = GPR(8)
    bg.step(np.zeros(8), 1000)
    gpi = bg.step([0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0], TWO_SECONDS)
    assert list(np.flatnonzero(bg.active())) == [2]
    assert gpi[2] == pytest.approx(0.0, abs=1e-9)
    assert bg.efficiencies()[2] == 1.0 and np.all(bg.efficiencies()[[0, 1, 3]] == 0.0)


def test_gpr_fc_is_the_unclipped_activation():
    bg = GPR(6)
    bg.step([0.4, 0, 0, 0, 0, 0], TWO_SECONDS)
    assert bg.fc[0] > 1.0  # FC output is clipped to 1, its activation is not
    assert bg.feedback[0] == bg.fc[0]


def test_gpr_interface_matches_the_cbg():
    for name in ("step", "reset", "rest_level", "fc", "gpi", "efficiencies", "active", "decide", "feedback"):
        assert hasattr(GPR, name) and hasattr(CBG, name)
    bg = GPR(8)
    bg.step(np.full(8, 0.3), 100)
    bg.reset()
    np.testing.assert_array_equal(bg.gpi, np.zeros(8))
    assert bg.rest_level == pytest.approx(0.1707317, abs=1e-6)


def test_gpr_parameters_are_data():
    assert list(GPRParams.__dataclass_fields__) == list(gpr_kernel.PARAMETERS)
    for index, name in enumerate(gpr_kernel.PARAMETERS):
        assert getattr(gpr_kernel, name.upper()) == index
    weaker_stn = replace(GPRParams(), w_stn_gpi=0.5)
    assert GPR(6, params=weaker_stn).rest_level < GPR(6).rest_level - 0.01
    with pytest.raises(ValueError, match="tau"):
        replace(GPRParams(), tau=-1.0)
    with pytest.raises(ValueError, match="allowed"):
        GPR(6, config="paper")


def test_gpr_bad_inputs_raise():
    bg = GPR(8)
    with pytest.raises(ValueError, match="shape"):
        bg.step(np.zeros(6))
    with pytest.raises(ValueError, match="finite"):
        bg.step(np.full(8, np.nan))
    with pytest.raises(ValueError, match="non-negative"):
        bg.step(np.zeros(8), -3)

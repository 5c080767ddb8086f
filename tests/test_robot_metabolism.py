"""The E / Ep metabolism of the survival task: exact arithmetic (Coninx et al. §2.2)."""

import pytest
from hypothesis import given
from hypothesis import strategies as st

from robot.metabolism import Activity, Metabolism, MetabolismParams


def live(m: Metabolism, activity=Activity.AWAKE, dt=0.1, limit=10_000.0):
    while m.alive and m.time_s < limit:
        m.step(dt, activity)
    return m.death_time


def test_full_energy_lasts_142_9_seconds():
    assert live(Metabolism(E=1.0, Ep=0.0)) == pytest.approx(1 / 0.007, abs=1e-9)
    assert round(1 / 0.007, 1) == 142.9  # 2 min 23 s, as the paper says


def test_sleep_halves_consumption_and_doubles_life():
    assert live(Metabolism(E=1.0), Activity.SLEEP) == pytest.approx(2 / 0.007, abs=1e-9)


@pytest.mark.parametrize("dt", [0.1, 0.02, 0.7])
def test_death_time_does_not_depend_on_the_step(dt):
    assert live(Metabolism(E=0.5), dt=dt) == pytest.approx(0.5 / 0.007, abs=1e-9)


def test_reload_ep_fills_at_0_2_per_second_and_caps():
    m = Metabolism(E=1.0, Ep=0.0)
    for _ in range(25):
        m.step(0.1, Activity.RELOAD_EP)
    assert m.Ep == pytest.approx(0.5)
    assert m.E == pytest.approx(1.0 - 2.5 * 0.007)
    for _ in range(100):
        m.step(0.1, Activity.RELOAD_EP)
    assert m.Ep == 1.0


def test_reload_e_transforms_ep_into_e():
    m = Metabolism(E=0.2, Ep=0.6)
    used = sum(m.step(0.1, Activity.RELOAD_E) for _ in range(10))
    assert used == pytest.approx(0.2)
    assert m.Ep == pytest.approx(0.4)
    assert m.E == pytest.approx(0.2 + 0.2 - 0.007)
    assert m.ep_consumed == pytest.approx(0.2)


def test_reload_e_wastes_ep_when_e_is_full():
    m = Metabolism(E=1.0, Ep=0.5)
    m.step(1.0, Activity.RELOAD_E)
    assert m.E == 1.0
    assert m.Ep == pytest.approx(0.3)  # consumed at the full rate although E was capped


def test_reload_e_cannot_use_more_ep_than_there_is():
    m = Metabolism(E=0.5, Ep=0.01)
    used = m.step(1.0, Activity.RELOAD_E)
    assert used == pytest.approx(0.01) and m.Ep == 0.0
    assert m.E == pytest.approx(0.5 + 0.01 - 0.007)


def test_dead_robot_stays_dead():
    m = Metabolism(E=0.001)
    m.step(1.0)
    assert not m.alive and m.E == 0.0
    t = m.death_time
    m.step(1.0, Activity.RELOAD_E)
    assert m.death_time == t and m.E == 0.0


def test_bad_values_are_refused():
    with pytest.raises(ValueError, match="E and Ep"):
        Metabolism(E=1.5)
    with pytest.raises(ValueError, match="e_decay"):
        MetabolismParams(e_decay=-0.1)


@given(st.floats(0, 1), st.floats(0, 1), st.lists(st.sampled_from(list(Activity)), min_size=1, max_size=200))
def test_inner_state_stays_in_the_unit_square(E, Ep, activities):
    m = Metabolism(E=E, Ep=Ep)
    total = 0.0
    for a in activities:
        total += m.step(0.1, a)
        assert 0.0 <= m.E <= 1.0 and 0.0 <= m.Ep <= 1.0
    assert m.ep_consumed == pytest.approx(total)

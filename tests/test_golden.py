"""Refactors, and other machines, reproduce the trials bit for bit (tests/golden.py says how).

The cases run in a fresh interpreter, as a user's command would: a portable process
(`scenarios.core.portable`), whose bits do not depend on the CPU. With other package versions
than the golden file's, the bit-for-bit cases say so in one line and
`test_the_first_cycles_agree_within_a_tolerance` is what holds.
"""

from __future__ import annotations

import numpy as np
import pytest

from tests import golden

GOLDEN = golden.read_golden()
#: Fields a record may have gained since the golden digests were written (each an addition that
#: changes no earlier field). None today: the digests were rewritten for the portable numerics.
ADDED_FIELDS: set[str] = set()
#: Largest difference in the first cycles allowed with other package versions (m, rad, energy,
#: salience, m/s): far below anything a figure shows, far above a last-bit difference's growth in 20 s.
TOLERANCE = 1e-6


def _same_with_additions(got: dict, want: dict) -> None:
    """Every field of ``want`` is reproduced exactly; ``got`` may only add `ADDED_FIELDS`."""
    assert set(got) - set(want) <= ADDED_FIELDS, set(got) - set(want)
    assert {k: got[k] for k in want} == want


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    heads = tmp_path_factory.mktemp("golden")
    got = golden.digests_in_subprocesses({"normal": {}}, heads=heads)["normal"]
    return got, golden.read_head(heads / "normal.npz")


def test_every_case_has_a_golden_digest():
    assert sorted(GOLDEN["cases"]) == sorted(golden.CASES)
    assert sorted(golden.read_head()) == sorted(golden.CASES)


def _versions_differ(got: dict) -> str | None:
    want = GOLDEN["versions"]
    if got["versions"] == want:
        return None
    changed = {
        k: (want["packages"].get(k), v) for k, v in got["versions"]["packages"].items() if want["packages"].get(k) != v
    }
    if got["versions"]["python"] != want["python"]:
        changed["python"] = (want["python"], got["versions"]["python"])
    return ", ".join(f"{k} {a} (golden) vs {b}" for k, (a, b) in changed.items())


@pytest.mark.parametrize("name", sorted(golden.CASES))
def test_a_golden_trial_is_reproduced_bit_for_bit(run, name):
    got, _ = run
    differ = _versions_differ(got)
    if differ:
        pytest.skip(
            f"bit-for-bit digests hold for the golden file's versions only: {differ} "
            f"(pip install -c constraints.txt); the tolerance check runs instead"
        )
    case, want = got["cases"][name], GOLDEN["cases"][name]
    changed = [k for k in want["signals"] if case["signals"].get(k) != want["signals"][k]]
    assert not changed, f"{name}: signals changed: {changed}"
    assert sorted(case["signals"]) == sorted(want["signals"])
    _same_with_additions(case["summary"], want["summary"])


@pytest.mark.parametrize("name", sorted(golden.CASES))
def test_the_first_cycles_agree_within_a_tolerance(run, name):
    """What holds with any versions: the first 20 s of every case, signal by signal."""
    _, head = run
    want = golden.read_head()[name]
    for signal in golden.HEAD_SIGNALS:
        a, b = head[name][signal], want[signal]
        assert a.shape == b.shape, (name, signal)
        worst = float(np.max(np.abs(a - b))) if a.size else 0.0
        assert worst <= TOLERANCE, f"{name}: {signal} differs by {worst:.3g} within the first {len(a)} cycles"


def test_the_constraints_pin_the_versions_the_goldens_were_made_with():
    """`pip install -c constraints.txt` (the README's commands, .ci/run) installs what the golden file holds for."""
    pins = dict(
        line.split("==")
        for line in (golden.ROOT / "constraints.txt").read_text().splitlines()
        if line and not line.startswith("#")
    )
    pins = {k.lower(): v for k, v in pins.items()}
    for name, version in GOLDEN["versions"]["packages"].items():
        assert pins.get(name.lower()) == version, name

"""The same bits on every x86-64 machine (`scenarios.core.portable`).

The golden cases (tests/golden.py) run in fresh interpreters with each layer of CPU dispatch
switched off in turn, as a machine without those features would run them, and every run
must give the normal run's digests: NumPy's SIMD kernels above its baseline
(``NPY_DISABLE_CPU_FEATURES``), glibc's FMA/AVX2 variants of libm given from outside (what an
x86-64-v2 CPU runs natively), numba's generic target (``NUMBA_CPU_NAME``), OpenCV's
dispatched kernels (``OPENCV_CPU_DISABLE``), all of them at once; and a run in which NumPy's
dispatch-dependent ufuncs raise when called. The native run (the tunable refused) is the
negative control: on a CPU with FMA it must differ, or this test could not see the libm layer.
"""

from __future__ import annotations

import math
import os

import numpy as np
import pytest

from scenarios.core import portable
from tests import golden


def _numpy_dispatch() -> str:
    from numpy._core import _multiarray_umath as umath

    return " ".join(f for f in umath.__cpu_dispatch__ if umath.__cpu_features__.get(f))


def _opencv_dispatch() -> str:
    import cv2

    return ",".join(t.strip("*") for t in cv2.getCPUFeaturesLine().split() if t.startswith("*") and "?" not in t)


DISABLED = {
    "numpy": {"NPY_DISABLE_CPU_FEATURES": _numpy_dispatch()},
    "glibc": {"GLIBC_TUNABLES": "glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4"},
    "numba": {"NUMBA_CPU_NAME": "generic"},
    "opencv": {"OPENCV_CPU_DISABLE": _opencv_dispatch()},
}
CONFIGS = {
    "normal": {},
    **DISABLED,
    "all": {k: v for env in DISABLED.values() for k, v in env.items()},
    "numpy-poisoned": {golden.POISON: "1"},
    "native": {portable.OPT_OUT: "1"},
}


@pytest.fixture(scope="module")
def runs():
    return golden.digests_in_subprocesses(CONFIGS)


def _changed(a: dict, b: dict) -> dict[str, list[str]]:
    return {
        case: sorted(
            k for k in a["cases"][case]["signals"] if a["cases"][case]["signals"][k] != b["cases"][case]["signals"][k]
        )
        for case in a["cases"]
    }


@pytest.mark.parametrize("config", [*DISABLED, "all", "numpy-poisoned"])
def test_switching_off_a_layer_of_dispatch_changes_no_bit(runs, config):
    changed = {case: v for case, v in _changed(runs[config], runs["normal"]).items() if v}
    assert not changed, f"with {CONFIGS[config]}: signals changed: {changed}"
    for case in runs["normal"]["cases"]:
        assert runs[config]["cases"][case]["summary"] == runs["normal"]["cases"][case]["summary"]


def test_the_normal_run_is_the_golden_one(runs):
    want = golden.read_golden()
    if runs["normal"]["versions"] != want["versions"]:
        pytest.skip("other package versions than the golden file's (tests/test_golden.py says which)")
    assert not {c: v for c, v in _changed(runs["normal"], want).items() if v}


@pytest.mark.skipif(
    portable.numerics() == "other" or not portable._cpu_has_fma(),
    reason="a CPU without FMA runs libm's portable variants natively",
)
def test_without_the_tunable_a_cpu_with_fma_computes_other_bits(runs):
    """The negative control: the comparison above sees libm's variants (so the tunable matters)."""
    assert any(_changed(runs["native"], runs["normal"]).values())


def test_the_dispatched_ufuncs_give_other_bits_than_math_on_some_argument():
    """Why `golden.DISPATCHED_UFUNCS` are banned from the path: even on this machine, some of
    them differ from the scalar libm call for some arguments (NumPy's own SIMD kernels)."""
    x = np.random.default_rng(0).uniform(-4.0, 4.0, 20000)
    differs = [
        name
        for name in ("tanh", "sin", "cos", "exp", "log", "arctan")
        if name in golden.DISPATCHED_UFUNCS
        and (
            getattr(np, name)(np.abs(x) if name == "log" else x)
            != [getattr(math, {"arctan": "atan"}.get(name, name))(abs(v) if name == "log" else v) for v in x]
        ).any()
    ]
    if not differs:
        pytest.skip("on this CPU NumPy sends these ufuncs to libm itself")
    assert differs


def test_a_portable_process_says_so():
    env = {**os.environ}
    import subprocess
    import sys

    out = subprocess.run(
        [sys.executable, "-c", "from scenarios.core.portable import numerics; print(numerics())"],
        env=portable.portable_environment(env),
        capture_output=True,
        text=True,
        check=True,
        cwd=golden.ROOT,
    )
    assert out.stdout.strip() == ("other" if portable.numerics() == "other" else "portable")

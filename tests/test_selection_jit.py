"""The compiled kernels and the uncompiled ones (same source) give identical numbers."""

import json
import os
import subprocess
import sys
import timeit
from pathlib import Path

import numpy as np
import pytest

from selection import CBG, GPR, cbg_kernel, gpr_kernel
from selection.jit import JIT_ENABLED, is_compiled, kernel

REPO = Path(__file__).resolve().parents[1]
SCHEDULE_SEED = 11


def _schedule(n_channels, rows=25):
    return np.random.default_rng(SCHEDULE_SEED).uniform(0.0, 1.0, (rows, n_channels)).round(3)


def _run(model, jit, n_channels=8):
    bg = model(n_channels, jit=jit)
    return np.array([np.concatenate([bg.step(s, 100), bg.fc]) for s in _schedule(n_channels)])


@pytest.mark.skipif(not JIT_ENABLED, reason="SELECTION_NO_JIT is set: numba disabled in this process")
def test_kernels_are_compiled_when_jit_is_enabled():
    assert is_compiled(cbg_kernel.integrate) and is_compiled(gpr_kernel.integrate)
    assert CBG(8).kernel is cbg_kernel.integrate
    assert CBG(8, jit=False)._integrate is cbg_kernel.integrate.py_func


@pytest.mark.parametrize("model", [CBG, GPR])
def test_compiled_and_pure_python_paths_are_bitwise_identical(model):
    np.testing.assert_array_equal(_run(model, jit=True), _run(model, jit=False))


def test_selection_no_jit_environment_variable_forces_the_pure_path():
    script = (
        "import json, numpy as np\n"
        "from selection import CBG, GPR, cbg_kernel, gpr_kernel\n"
        "from selection.jit import JIT_ENABLED, is_compiled\n"
        f"s = np.random.default_rng({SCHEDULE_SEED}).uniform(0.0, 1.0, (25, 8)).round(3)\n"
        "out = {'jit': JIT_ENABLED, 'compiled': is_compiled(cbg_kernel.integrate) or is_compiled(gpr_kernel.integrate)}\n"
        "for M in (CBG, GPR):\n"
        "    bg = M(8)\n"
        "    out[M.__name__] = [list(bg.step(row, 100)) + list(bg.fc) for row in s]\n"
        "print(json.dumps(out))\n"
    )
    env = dict(os.environ, SELECTION_NO_JIT="1")
    env["PYTHONPATH"] = os.pathsep.join(filter(None, [str(REPO), env.get("PYTHONPATH", "")]))
    result = subprocess.run([sys.executable, "-c", script], env=env, capture_output=True, text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    out = json.loads(result.stdout)
    assert out["jit"] is False and out["compiled"] is False
    for model in (CBG, GPR):
        np.testing.assert_array_equal(np.array(out[model.__name__]), _run(model, jit=True))


@pytest.mark.skipif(not JIT_ENABLED, reason="SELECTION_NO_JIT is set: numba disabled in this process")
def test_kernel_compiles_without_disk_cache_when_numba_has_nowhere_to_cache():
    namespace = {}
    exec("def add(a, b):\n    return a + b\n", namespace)  # no source file: numba cannot cache it
    with pytest.warns(UserWarning, match="disk cache unavailable"):
        compiled = kernel(namespace["add"])
    assert is_compiled(compiled) and compiled(2, 3) == 5


@pytest.mark.skipif(not JIT_ENABLED, reason="SELECTION_NO_JIT is set: numba disabled in this process")
@pytest.mark.parametrize("model", [CBG, GPR])
def test_a_100_step_cycle_of_8_channels_costs_at_most_50_microseconds(model):
    bg = model(8)
    s = np.random.default_rng(0).uniform(0, 1, 8)
    bg.step(s, 100)
    # the best of 25 short runs over about half a second: a neighbour's burst on a shared
    # machine (or the other xdist worker) slows some runs, not the best one
    best = min(timeit.repeat(lambda: bg.step(s, 100), number=200, repeat=25)) / 200
    assert best <= 50e-6, f"{model.__name__}: {best * 1e6:.1f} µs per cycle"


def test_a_long_silent_channel_does_not_slow_the_kernel_down():
    """States decaying to zero are flushed before they become subnormal (selection/numerics.py)."""
    import timeit

    from selection import CBG, GPR

    for model in (CBG, GPR):
        bg = model(8)
        s = np.array([0.38, 0, 0, 0, 0, 0, 0.9, 0.2])
        bg.step(s, 200_000)  # 200 s: long enough for the silent channels to reach 1e-308
        state = np.concatenate([np.ravel(a) for a in bg._state])
        assert not ((state != 0) & (np.abs(state) < 1e-200)).any()
        busy = min(timeit.repeat(lambda: bg.step(s, 100), number=200, repeat=3))
        bg.reset()
        fresh = min(timeit.repeat(lambda: bg.step(s, 100), number=200, repeat=3))
        assert busy < 3 * fresh

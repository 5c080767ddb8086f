"""Golden trials: what every refactor, and every machine, must reproduce bit for bit.

Each case runs ``scenarios.survival`` (through its ``main``: the command-line contract that
every refactor keeps) with ``--record`` and reduces the recording to one SHA-256 per signal,
plus the trial's JSON summary without wall-clock fields, and keeps the first `HEAD_CYCLES`
cycles of the main signals for a tolerance check. ``python -m tests.golden --write`` writes
them (tests/data/golden.json, golden_head.npz) with the versions of the packages that made
them; ``--digests`` prints them. Both run as a portable process (`scenarios.core.portable`): the
digests are the same on every x86-64 machine with those versions. `tests/test_golden.py`
recomputes them in a subprocess; `tests/test_portable.py` recomputes them with the CPU
dispatch of NumPy, glibc, numba and OpenCV switched off.
"""

from __future__ import annotations

import contextlib
import hashlib
import io
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
GOLDEN = Path(__file__).with_name("data") / "golden.json"
HEAD = GOLDEN.with_name("golden_head.npz")
#: Cycles of each case kept as numbers for the tolerance check (20 s of trial).
HEAD_CYCLES = 200
#: The signals kept for it.
HEAD_SIGNALS = ("pose", "E", "Ep", "saliences", "command")
LAYOUTS = ROOT / "scenarios" / "layouts"

#: name -> arguments of ``scenarios.survival`` (short trials that still cross several
#: 25-s motivation periods, reload, sleep and avoid).
CASES: dict[str, list[str]] = {
    "1E1Ep-NA-cbg": ["--scenario", str(LAYOUTS / "1E1Ep.yaml"), "--seed", "3", "--duration", "150"],
    "4E1Ep-A-cbg": ["--scenario", str(LAYOUTS / "4E1Ep.yaml"), "--seed", "5", "--adaptive", "--duration", "200"],
    "1E4Ep-A-gpr": [
        "--scenario",
        str(LAYOUTS / "1E4Ep.yaml"),
        "--seed",
        "7",
        "--adaptive",
        "--selector",
        "gpr",
        "--duration",
        "120",
    ],
    "4E1Ep-NA-wta": [
        "--scenario",
        str(LAYOUTS / "4E1Ep.yaml"),
        "--seed",
        "2",
        "--selector",
        "wta",
        "--duration",
        "120",
    ],
    "4E1Ep-NA-ite": [
        "--scenario",
        str(LAYOUTS / "4E1Ep.yaml"),
        "--seed",
        "2",
        "--selector",
        "ite",
        "--duration",
        "120",
    ],
    "1E1Ep-NA-noavoid": [
        "--scenario",
        str(LAYOUTS / "1E1Ep.yaml"),
        "--seed",
        "11",
        "--disable",
        "AvoidObstacle",
        "--duration",
        "120",
    ],
    "1E1Ep-A-v0.2": [
        "--scenario",
        str(LAYOUTS / "1E1Ep.yaml"),
        "--seed",
        "4",
        "--adaptive",
        "--parameters",
        "v0.2-table1",
        "--duration",
        "150",
    ],
    "choice-arena": ["--scenario", str(LAYOUTS / "choice.yaml"), "--seed", "0", "--duration", "60"],
    # the kinematic drive (robot/kinematic.py): the flag, and a layout that extends a shipped one
    "4E1Ep-A-cbg-kinematic": [
        "--scenario",
        str(LAYOUTS / "4E1Ep.yaml"),
        "--seed",
        "5",
        "--adaptive",
        "--body",
        "kinematic",
        "--duration",
        "200",
    ],
    "1E1Ep-NA-cbg-kinematic": [
        "--scenario",
        str(LAYOUTS / "kinematic" / "1E1Ep.yaml"),
        "--seed",
        "3",
        "--duration",
        "150",
    ],
    "1E1Ep-NA-noavoid-kinematic": [
        "--scenario",
        str(LAYOUTS / "1E1Ep.yaml"),
        "--seed",
        "4",
        "--disable",
        "AvoidObstacle",
        "--body",
        "kinematic",
        "--duration",
        "120",
    ],  # stalls
}


def _digest(array: np.ndarray) -> str:
    a = np.ascontiguousarray(array)
    return hashlib.sha256(str(a.dtype).encode() + str(a.shape).encode() + a.tobytes()).hexdigest()


def run_case(args: list[str], head: dict | None = None) -> dict:
    """The summary (no wall fields) and the per-signal digests of one survival run; with
    ``head``, its first `HEAD_CYCLES` cycles of `HEAD_SIGNALS` are put there too."""
    from scenarios.store.recorder import load_recording
    from scenarios.survival import main

    with tempfile.TemporaryDirectory() as tmp:
        record = Path(tmp) / "trial.npz"
        out = io.StringIO()
        with contextlib.redirect_stdout(out):
            code = main([*args, "--record", str(record), "--json"])
        if code not in (0, None):
            raise RuntimeError(f"scenarios.survival {' '.join(args)} exited with {code}")
        summary = comparable(json.loads(out.getvalue()))
        rec = load_recording(record)
    signals = {k: _digest(v) for k, v in rec.items() if isinstance(v, np.ndarray) and k not in ("actions", "meta")}
    if head is not None:
        head.update({k: rec[k][:HEAD_CYCLES] for k in HEAD_SIGNALS})
    return {"summary": summary, "signals": signals}


def versions() -> dict:
    """What the bits depend on, less the numerics mode (which `--digests` forces portable)."""
    from scenarios.core.portable import environment

    env = environment()
    return {"python": env["python"], "packages": env["packages"]}


def read_golden() -> dict:
    """{"versions": ..., "cases": {name: {"summary", "signals"}}} as written by ``--write``."""
    return json.loads(GOLDEN.read_text())


def read_head(path: Path = HEAD) -> dict[str, dict[str, np.ndarray]]:
    """{case: {signal: first HEAD_CYCLES rows}} as written by ``--write`` (or ``--digests PATH``)."""
    with np.load(path, allow_pickle=False) as data:
        out: dict[str, dict[str, np.ndarray]] = {}
        for key in data.files:
            case, signal = key.split("/")
            out.setdefault(case, {})[signal] = data[key]
    return out


def comparable(record: dict) -> dict:
    """A trial's record without what legitimately differs between runs: wall-clock fields,
    the package version, and the checkout's location in the scenario file's path."""
    out = {k: v for k, v in record.items() if not k.startswith("wall_") and k != "version"}
    if "scenario_file" in out:
        out["scenario_file"] = Path(out["scenario_file"]).name
    return out


#: NumPy's ufuncs whose float64 results depend on its SIMD dispatch (SVML kernels on AVX-512,
#: its own AVX2/FMA3 ones): none may be on a trial's path (scalar `math` calls instead).
DISPATCHED_UFUNCS = (
    "sin",
    "cos",
    "tan",
    "arcsin",
    "arccos",
    "arctan",
    "arctan2",
    "sinh",
    "cosh",
    "tanh",
    "arcsinh",
    "arccosh",
    "arctanh",
    "exp",
    "exp2",
    "expm1",
    "log",
    "log2",
    "log10",
    "log1p",
    "power",
    "float_power",
    "cbrt",
    "hypot",
    "logaddexp",
    "logaddexp2",
)
#: Set in the environment of ``--digests`` to make each of them raise when called.
POISON = "GOLDEN_POISON_NUMPY"


def poison_numpy() -> None:
    """Replace `DISPATCHED_UFUNCS` in the numpy module by functions that raise, naming the call
    (after numba has read the real ones into its registry of ufuncs, and the simulator is imported)."""
    from numba.core.registry import cpu_target

    import scenarios.survival  # noqa: F401

    cpu_target.target_context.refresh()

    def poisoned(name):
        def call(*args, **kwargs):
            raise RuntimeError(
                f"numpy.{name} on a trial's path: its float64 result depends on the CPU's "
                f"SIMD dispatch (use math's function per element)"
            )

        return call

    for name in DISPATCHED_UFUNCS:
        setattr(np, name, poisoned(name))


def digests_in_subprocesses(envs: dict[str, dict], heads: Path | None = None) -> dict[str, dict]:
    """``python -m tests.golden --digests`` in fresh interpreters (the way a user runs a command),
    one per entry of ``envs`` (name -> variables added to this process's environment), all at
    once; with ``heads``, each run's first cycles go to ``heads / NAME.npz``."""
    import os
    import subprocess

    procs = {}
    for name, env in envs.items():
        cmd = [sys.executable, "-m", "tests.golden", "--digests", *([str(heads / f"{name}.npz")] if heads else [])]
        procs[name] = (
            cmd,
            subprocess.Popen(
                cmd, cwd=ROOT, env={**os.environ, **env}, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True
            ),
        )
    out = {}
    for name, (cmd, proc) in procs.items():
        stdout, stderr = proc.communicate(timeout=1200)
        if proc.returncode:
            raise RuntimeError(f"{name}: {' '.join(cmd)} exited with {proc.returncode}: {stderr[-2000:]}")
        out[name] = json.loads(stdout)
    return out


def main(argv: list[str]) -> int:
    from scenarios.core.portable import relaunch_portable

    if not (argv == ["--write"] or argv[:1] == ["--digests"] and len(argv) <= 2):
        print(
            "usage: python -m tests.golden --write | --digests [HEAD.npz]   (rewrite tests/data/golden.json "
            "and golden_head.npz from the current code | print every case's digests as JSON, and write "
            "the first cycles to HEAD.npz)",
            file=sys.stderr,
        )
        return 2
    relaunch_portable()
    import os

    if os.environ.get(POISON):
        poison_numpy()
    heads: dict[str, dict] = {name: {} for name in CASES}
    cases = {name: run_case(args, heads[name]) for name, args in CASES.items()}
    golden = {"versions": versions(), "cases": cases}
    flat = {f"{case}/{k}": v for case, signals in heads.items() for k, v in signals.items()}
    if argv[0] == "--digests":
        if len(argv) == 2:
            np.savez_compressed(argv[1], **flat)
        print(json.dumps(golden, sort_keys=True))
        return 0
    GOLDEN.write_text(json.dumps(golden, indent=1, sort_keys=True) + "\n")
    np.savez_compressed(HEAD, **flat)
    print(f"wrote {GOLDEN} and {HEAD.name} ({len(cases)} cases)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

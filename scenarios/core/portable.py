"""The same bits on every x86-64 machine: the simulator's processes fix the C library's math.

A trial is chaotic: one last-bit difference in one cycle parts two trajectories for good.
Two layers of CPU dispatch can make such differences:

- NumPy sends float64 transcendental ufuncs (``sin``, ``tan``, ``arctan``, ``power``,
  ``tanh``, ...) to CPU-specific SIMD kernels (SVML on AVX-512 machines, its own FMA3
  ``tanh``). The trial's path uses none of them: scalar `math` calls instead
  (`selection.transfer`, `robot.vision`, `robot.rangefinder`; tested).
- glibc's libm resolves ``sin``, ``cos``, ``tan``, ``atan``, ``atan2``, ``exp``, ``log``,
  ``pow`` (and their float versions) to an FMA variant on CPUs with FMA and AVX2, to an SSE2
  one elsewhere, and the two differ in the last bit for about one argument in a thousand.
  `math` calls libm, and so does Bullet, inside the physics step (the wheeled robot's
  quaternion and joint updates) and `getEulerFromQuaternion`. The variant is chosen when
  the process starts and cannot be changed afterwards; glibc's tunable
  ``glibc.cpu.hwcaps=-AVX2,-FMA,-FMA4`` makes every machine choose the SSE2 variant, the one an
  x86-64-v2 CPU runs anyway.

So every process the simulator starts runs with that tunable: ``python -m scenarios.NAME``
re-executes itself with it before anything is imported (`relaunch_portable`, called from
``scenarios/__init__.py``), worker processes inherit it, and a script of one's own can call
`relaunch_portable` first thing. A process started without it (a notebook, a test runner) is
*native*: its trials are reproducible on machines of its own CPU level, not on every one;
`numerics()` says which, and results record it.

What stays outside this guarantee: other versions of the packages (constraints.txt pins the
ones the committed results were made with) and of glibc itself (its double-precision
functions are unchanged since 2.28 except ``atan``/``atan2``/``tan``'s rare slow paths).
"""

from __future__ import annotations

import functools
import os
import platform
import sys

#: glibc's names for the CPU features that select libm's FMA variants: ``AVX2``, ``FMA``,
#: ``FMA4`` since glibc 2.33, ``AVX2_Usable``, ``FMA_Usable``, ``FMA4_Usable`` before (an unknown
#: name is ignored, so both spellings are given).
HWCAPS_OFF = ("-AVX2_Usable", "-FMA_Usable", "-FMA4_Usable", "-AVX2", "-FMA", "-FMA4")
#: Set in a process re-executed by `relaunch_portable`, so that it never loops.
MARK = "ADAPTIVE_MOTIVATION_PORTABLE"
#: Set (to anything) to keep a command's process native: for measuring what the tunable costs,
#: or what a machine of this CPU level computes without it.
OPT_OUT = "ADAPTIVE_MOTIVATION_NATIVE"
#: The packages whose versions decide a trial's bits (constraints.txt pins them).
NUMERIC_PACKAGES = ("numpy", "pybullet", "numba", "llvmlite", "opencv-python-headless", "scipy", "PyYAML")
#: CPU flags (as /proc/cpuinfo spells them) without which libm's default is already the SSE2 variant.
_FMA_FLAGS = ("fma", "fma4")


def _applies() -> bool:
    """Only Linux with glibc on x86-64 has this dispatch (and this tunable)."""
    return (
        sys.platform.startswith("linux")
        and platform.machine() in ("x86_64", "AMD64")
        and platform.libc_ver()[0] == "glibc"
    )


def _initial_environment() -> dict[str, str]:
    """The environment this process started with (what glibc read), not today's os.environ."""
    try:
        raw = open("/proc/self/environ", "rb").read()
    except OSError:
        return dict(os.environ)
    pairs = (item.split(b"=", 1) for item in raw.split(b"\0") if b"=" in item)
    return {k.decode(errors="replace"): v.decode(errors="replace") for k, v in pairs}


def _cpu_has_fma() -> bool:
    try:
        text = open("/proc/cpuinfo").read()
    except OSError:
        return True  # unknown: assume the variant that needs the tunable
    for line in text.splitlines():
        if line.startswith("flags"):
            flags = set(line.split(":", 1)[1].split())
            return any(f in flags for f in _FMA_FLAGS)
    return True


def _hwcaps(tunables: str) -> tuple[list[str], int | None]:
    """The items of a ``GLIBC_TUNABLES`` value and the index of its ``glibc.cpu.hwcaps=`` item (or None)."""
    items = tunables.split(":") if tunables else []
    return items, next((i for i, item in enumerate(items) if item.startswith("glibc.cpu.hwcaps=")), None)


def tunable_value(existing: str | None) -> str:
    """``GLIBC_TUNABLES`` with libm's FMA variants switched off, keeping any tunable already set."""
    items, at = _hwcaps(existing or "")
    if at is None:
        return ":".join([*items, "glibc.cpu.hwcaps=" + ",".join(HWCAPS_OFF)])
    have = [h for h in items[at].split("=", 1)[1].split(",") if h]
    items[at] = "glibc.cpu.hwcaps=" + ",".join(have + [h for h in HWCAPS_OFF if h not in have])
    return ":".join(items)


def _tunable_active(env: dict[str, str]) -> bool:
    items, at = _hwcaps(env.get("GLIBC_TUNABLES", ""))
    caps = [] if at is None else items[at].split("=", 1)[1].split(",")
    return ("-FMA" in caps or "-FMA_Usable" in caps) and ("-FMA4" in caps or "-FMA4_Usable" in caps)


@functools.cache
def numerics() -> str:
    """How this process's results compare across machines (fixed when the process started):

    - ``"portable"``: libm's SSE2 variants (the tunable was set when the process started, or
      the CPU has no FMA): the same bits as every other portable process;
    - ``"native"``: the FMA variants of a CPU that has them: the same bits as other native
      processes on CPUs with FMA, not as portable ones;
    - ``"other"``: not Linux/glibc/x86-64, where this dispatch does not exist (reproducible
      on the same platform).
    """
    if not _applies():
        return "other"
    if _tunable_active(_initial_environment()) or not _cpu_has_fma():
        return "portable"
    return "native"


def portable_environment(base: dict[str, str] | None = None) -> dict[str, str]:
    """A copy of ``base`` (default: os.environ) for starting a portable process."""
    env = dict(os.environ if base is None else base)
    env["GLIBC_TUNABLES"] = tunable_value(env.get("GLIBC_TUNABLES"))
    env[MARK] = "1"
    return env


def relaunch_portable() -> None:
    """Re-execute this interpreter, with the same arguments, as a portable process, unless it
    already is one (or the dispatch does not exist here). Call it before any work is done:
    the process is replaced, so nothing of it survives but its arguments and environment.

    A process that was already re-executed once and is still not portable (glibc ignoring
    the tunable, as it does for setuid programs) is left as it is, with one line on stderr.
    """
    if numerics() != "native" or os.environ.get(OPT_OUT):
        return
    if os.environ.get(MARK):
        print(
            "warning: glibc ignored GLIBC_TUNABLES; this process's numerics are native "
            "(results reproducible only on CPUs of this one's level)",
            file=sys.stderr,
        )
        return
    argv = [sys.executable, *sys.orig_argv[1:]]
    sys.stdout.flush()
    sys.stderr.flush()
    os.execve(sys.executable, argv, portable_environment())


def started_as_module_of(package: str) -> bool:
    """True while ``python -m PACKAGE.NAME`` is importing PACKAGE (sys.argv[0] is ``-m`` then)."""
    if sys.argv[:1] != ["-m"]:
        return False
    orig = sys.orig_argv
    for i, arg in enumerate(orig[1:], 1):
        if arg.startswith("-m"):
            target = arg[2:] or (orig[i + 1] if i + 1 < len(orig) else "")
            return target == package or target.startswith(package + ".")
    return False


def environment() -> dict:
    """What a result's bits depend on besides its parameters and seed: the numerics of this
    process (`numerics`), the interpreter, the C library and the `NUMERIC_PACKAGES` versions."""
    from importlib import metadata

    def version(name: str) -> str | None:
        try:
            return metadata.version(name)
        except metadata.PackageNotFoundError:
            return None

    libc, libc_version = platform.libc_ver()
    return {
        "numerics": numerics(),
        "python": platform.python_version(),
        "machine": platform.machine(),
        "libc": f"{libc} {libc_version}".strip(),
        "packages": {n: version(n) for n in NUMERIC_PACKAGES},
    }

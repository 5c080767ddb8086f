"""Scenario files (``layouts/``) and the runnable entry points of the simulator."""

import os as _os
import signal as _signal

from .core.portable import relaunch_portable, started_as_module_of


def quit_while_starting(signum: int, frame) -> None:
    """Ctrl-C (or SIGTERM, SIGHUP) while a command is still importing: nothing has been written
    yet, so one line and 128 + the signal, no traceback. `scenarios.cli.run` takes over from here."""
    name = _signal.Signals(signum).name
    _os.write(2, b"interrupted\n" if signum == _signal.SIGINT else f"terminated ({name})\n".encode())
    _os._exit(128 + signum)


if started_as_module_of(__name__):  # python -m scenarios.NAME
    relaunch_portable()  # the same bits on every machine
    for _signum in (_signal.SIGINT, _signal.SIGTERM, _signal.SIGHUP):
        if _signal.getsignal(_signum) is not _signal.SIG_IGN:  # one ignored (nohup) stays so
            _signal.signal(_signum, quit_while_starting)

from collections.abc import Iterable  # noqa: E402 (after the portable relaunch, which must come first)
from pathlib import Path  # noqa: E402

LAYOUTS = Path(__file__).resolve().parent / "layouts"
#: The resource conditions of the paper's Table 1, each a layout in LAYOUTS.
CONDITIONS = ("1E1Ep", "4E1Ep", "1E4Ep")


def in_paper_order(names: Iterable[str]) -> list[str]:
    """Condition names, each once: the paper's (`CONDITIONS`) first, in its order, then any
    other (a scenario of one's own) in the order given."""
    present = list(dict.fromkeys(names))
    return [c for c in CONDITIONS if c in present] + [c for c in present if c not in CONDITIONS]


#: Most environments one procedure (an exposure, a calibration) may run.
MAX_SEEDS = 1000
#: Most trials (or choice runs) one command may plan: a larger plan is refused with its size.
MAX_RUNS = 1_000_000
#: Most frames one video may have.
MAX_FRAMES = 1_000_000
#: The videos' speed-up (trial s per video s) and frame rate: defaults and bounds (`scenarios.options`).
DEFAULT_SPEED = 10.0
DEFAULT_FPS = 5
MAX_FPS = 60
MAX_SPEED = 86_400.0  # the longest trial, robot.scenario_schema.MAX_DURATION_S (tests/test_video.py checks)

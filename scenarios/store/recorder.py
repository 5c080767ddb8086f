"""The recorder: every signal of every decision cycle, in arrays grown in chunks, saved as .npz.

Arrays (one row per cycle): ``time_s``, ``pose`` (x, y, yaw), ``E``, ``Ep``,
``saliences`` (one column per channel: 8 for the packaged table), ``gpi`` (per channel; NaN for
selectors without one), ``efficiencies`` (per channel), ``active`` (per channel, bool), ``command`` (v m/s, omega rad/s sent to the wheels), ``effect`` (index in ``actions`` of the action that took effect,
-1 for none), ``a_E``, ``a_Ep``, ``rho`` (per channel), and with ``stalls=True`` (a kinematic drive, `robot.kinematic`)
``stalled`` (bool: the cycle's move was refused at least once). ``actions`` names the
channels and ``meta`` is the JSON of the trial's parameters and seed.

The arrays start at :data:`INITIAL_ROWS` rows (fewer when ``max_cycles`` is smaller) and
double when full, never beyond ``max_cycles``: a trial that asks for an absurd duration
(``Recorder(10**13)``) allocates only what it records. The saved recording is the same as
with arrays preallocated for the whole duration.
"""

from __future__ import annotations

import json
import operator
from pathlib import Path

import numpy as np

from selection import ACTIONS

from .files import atomic_path

N = len(ACTIONS)  # columns of the per-channel signals with the packaged table
#: What a recording is written as (``np.load`` reads any name, but the commands look for this one).
RECORDING_SUFFIXES = (".npz",)
#: Rows allocated at first (6000 cycles = 10 min of 100 ms decision cycles, about 2.5 MB).
INITIAL_ROWS = 6000
#: name -> (columns or None for one value per row, dtype, fill value), in the saved order.
FIELDS = {
    "time_s": (None, np.float64, 0.0),
    "pose": (3, np.float64, 0.0),
    "E": (None, np.float64, 0.0),
    "Ep": (None, np.float64, 0.0),
    "saliences": ("channels", np.float64, 0.0),
    "gpi": ("channels", np.float64, np.nan),
    "efficiencies": ("channels", np.float64, 0.0),
    "active": ("channels", np.bool_, False),
    "effect": (None, np.int8, -1),
    "command": (2, np.float64, 0.0),
    "a_E": (None, np.float64, 0.0),
    "a_Ep": (None, np.float64, 0.0),
    "rho": ("channels", np.float64, 0.0),
    "stalled": (None, np.bool_, False),  # only with ``stalls=True``
}
#: The signals recorded only when asked for (recordings without them keep their form).
OPTIONAL = ("stalled",)


#: The buffers in the order `Recorder.record` fills them.
_RECORD_ORDER = (
    "time_s",
    "pose",
    "E",
    "Ep",
    "saliences",
    "gpi",
    "efficiencies",
    "active",
    "effect",
    "a_E",
    "a_Ep",
    "rho",
    "command",
)


def _column(name: str):
    def read(self: Recorder) -> np.ndarray:
        return self._arrays[name]

    return property(read, doc=f"The ``{name}`` buffer (rows beyond ``n`` unused: read ``[:recorder.n]``).")


class Recorder:
    """Every signal of up to ``max_cycles`` decision cycles of the channels named ``actions``
    (the packaged table's by default): the per-channel signals have one column per channel.

    ``record(...)`` appends one cycle; ``n`` is the number recorded; the attributes named in
    :data:`FIELDS` (``recorder.effect`` etc.) are the current buffers, valid up to row ``n``;
    ``arrays()`` gives the recorded rows; ``save(path, meta)`` writes them.
    """

    def __init__(self, max_cycles: int, actions: tuple[str, ...] = ACTIONS, stalls: bool = False):
        try:
            max_cycles = operator.index(max_cycles)
        except TypeError:
            raise ValueError(f"max_cycles must be an integer >= 0, got {max_cycles!r}") from None
        if max_cycles < 0:
            raise ValueError(f"max_cycles must be an integer >= 0, got {max_cycles!r}")
        self.max_cycles = max_cycles
        self.actions = tuple(actions)
        self.n = 0
        self.names = tuple(name for name in FIELDS if name not in OPTIONAL or (name == "stalled" and stalls))
        self._arrays = {name: self._allocate(name, min(max_cycles, INITIAL_ROWS)) for name in self.names}
        self._rows = tuple(self._arrays[name] for name in _RECORD_ORDER)

    def _allocate(self, name: str, rows: int) -> np.ndarray:
        columns, dtype, fill = FIELDS[name]
        columns = len(self.actions) if columns == "channels" else columns
        return np.full(rows if columns is None else (rows, columns), fill, dtype=dtype)

    @property
    def capacity(self) -> int:
        """Rows allocated now (at most ``max_cycles``)."""
        return len(self._arrays["time_s"])

    def _grow(self) -> None:
        """Double the buffers (at most to ``max_cycles``), keeping the recorded rows."""
        rows = min(self.max_cycles, max(2 * self.capacity, 1))
        if rows <= self.capacity:
            raise IndexError(f"the recorder is full: it holds at most {self.max_cycles} cycles")
        for name, old in self._arrays.items():
            new = self._allocate(name, rows)
            new[: self.n] = old[: self.n]
            self._arrays[name] = new
        self._rows = tuple(self._arrays[name] for name in _RECORD_ORDER)

    def record(self, time_s, pose, E, Ep, saliences, decision, effect, availability, rho, command) -> None:
        """Append one decision cycle's signals (IndexError beyond ``max_cycles``)."""
        i = self.n
        if i >= self.capacity:
            self._grow()
        t, pose_, E_, Ep_, saliences_, gpi_, efficiencies_, active_, effect_, a_E, a_Ep, rho_, command_ = self._rows
        t[i] = time_s
        pose_[i] = pose
        E_[i], Ep_[i] = E, Ep
        saliences_[i] = saliences
        gpi = decision.gpi
        if gpi is not None:
            gpi_[i] = gpi
        efficiencies_[i] = decision.efficiencies
        active_[i] = decision.active
        effect_[i] = effect
        a_E[i], a_Ep[i] = availability
        rho_[i] = rho
        command_[i] = command
        self.n = i + 1

    def record_stall(self, stalled: bool) -> None:
        """Whether the last recorded cycle's move was refused (a recorder made with ``stalls=True``)."""
        self._arrays["stalled"][self.n - 1] = stalled

    def arrays(self) -> dict[str, np.ndarray]:
        """The recorded rows of every signal (views, in the saved order)."""
        n = self.n
        return {k: self._arrays[k][:n] for k in self.names}  # FIELDS' order, the optional ones if recorded

    def save(self, path: str | Path, meta: dict) -> Path:
        """Write the recording atomically (temporary file, then rename)."""
        with atomic_path(path) as tmp, open(tmp, "wb") as fh:
            np.savez_compressed(
                fh, actions=np.array(self.actions), meta=np.array(json.dumps(meta, sort_keys=True)), **self.arrays()
            )
        return Path(path)


for _name in FIELDS:
    setattr(Recorder, _name, _column(_name))
del _name


def load_recording(path: str | Path) -> dict:
    with np.load(path, allow_pickle=False) as data:
        out = {k: data[k] for k in data.files}
    out["meta"] = json.loads(str(out["meta"]))
    out["actions"] = [str(a) for a in out["actions"]]
    return out

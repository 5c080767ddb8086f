"""The recorder: every signal of every decision cycle, in preallocated arrays, saved as .npz.

Arrays (one row per cycle): ``time_s``, ``pose`` (x, y, yaw), ``E``, ``Ep``,
``saliences`` (8), ``gpi`` (8; NaN for selectors without one), ``efficiencies`` (8),
``active`` (8, bool), ``command`` (v m/s, omega rad/s sent to the wheels), ``effect`` (index in ``actions`` of the action that took effect,
-1 for none), ``a_E``, ``a_Ep``, ``rho`` (8). ``actions`` names the channels and
``meta`` is the JSON of the trial's parameters and seed.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np

from selection import ACTIONS

from .files import atomic_path

N = len(ACTIONS)


class Recorder:
    def __init__(self, max_cycles: int):
        self.n = 0
        self.time_s = np.zeros(max_cycles)
        self.pose = np.zeros((max_cycles, 3))
        self.E = np.zeros(max_cycles)
        self.Ep = np.zeros(max_cycles)
        self.saliences = np.zeros((max_cycles, N))
        self.gpi = np.full((max_cycles, N), np.nan)
        self.efficiencies = np.zeros((max_cycles, N))
        self.active = np.zeros((max_cycles, N), dtype=bool)
        self.effect = np.full(max_cycles, -1, dtype=np.int8)
        self.command = np.zeros((max_cycles, 2))
        self.a_E = np.zeros(max_cycles)
        self.a_Ep = np.zeros(max_cycles)
        self.rho = np.zeros((max_cycles, N))

    def record(self, time_s, pose, E, Ep, saliences, decision, effect, availability, rho, command) -> None:
        i = self.n
        self.time_s[i] = time_s
        self.pose[i] = pose
        self.E[i], self.Ep[i] = E, Ep
        self.saliences[i] = saliences
        if decision.gpi is not None:
            self.gpi[i] = decision.gpi
        self.efficiencies[i] = decision.efficiencies
        self.active[i] = decision.active
        self.effect[i] = effect
        self.a_E[i], self.a_Ep[i] = availability
        self.rho[i] = rho
        self.command[i] = command
        self.n = i + 1

    def arrays(self) -> dict[str, np.ndarray]:
        n = self.n
        names = ("time_s", "pose", "E", "Ep", "saliences", "gpi", "efficiencies", "active", "effect",
                 "command", "a_E", "a_Ep", "rho")
        return {k: getattr(self, k)[:n] for k in names}

    def save(self, path: str | Path, meta: dict) -> Path:
        """Write the recording atomically (temporary file, then rename)."""
        with atomic_path(path) as tmp, open(tmp, "wb") as fh:
            np.savez_compressed(fh, actions=np.array(ACTIONS), meta=np.array(json.dumps(meta, sort_keys=True)),
                                **self.arrays())
        return Path(path)


def load_recording(path: str | Path) -> dict:
    with np.load(path, allow_pickle=False) as data:
        out = {k: data[k] for k in data.files}
    out["meta"] = json.loads(str(out["meta"]))
    out["actions"] = [str(a) for a in out["actions"]]
    return out

"""A trial's fingerprint of its path: where two runs of one trial first part, from records alone.

A record (one line of results.jsonl) summarises a trial; two runs that agree on it almost
surely agree cycle by cycle, but when they do not, the summary cannot say where they
parted. The trace can: for each group of signals (`GROUPS`) it keeps the SHA-256 of the
whole run and a 16-bit digest of every window of `WINDOW` decision cycles (5 s), about
6 kB a trial. `first_difference` compares two traces: the first window whose digests
differ, and which groups differ there. A 16-bit window digest misses a difference with
probability 1/65536, and the whole-run SHA-256 does not (a difference it finds but no
window shows is reported as such).
"""

from __future__ import annotations

import base64
import hashlib
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

#: Decision cycles per window (5 s at 100 ms).
WINDOW = 50
#: Group -> the recorder's signals it digests, in order.
GROUPS = {
    "pose": ("pose",),
    "energy": ("E", "Ep"),
    "saliences": ("saliences",),
    "selection": ("gpi", "efficiencies", "active", "effect"),
    "command": ("command",),
    "motivation": ("a_E", "a_Ep", "rho"),
    "stalls": ("stalled",),  # a kinematic drive's only (`scenarios.store.recorder.OPTIONAL`)
}


def _rows(arrays: Mapping[str, np.ndarray], names: tuple[str, ...], n: int) -> np.ndarray:
    """One byte row per cycle: the group's signals side by side."""
    parts = [np.ascontiguousarray(arrays[k][:n]).reshape(n, -1).view(np.uint8).reshape(n, -1) for k in names]
    return np.ascontiguousarray(np.concatenate(parts, axis=1))


def trace_of(arrays: Mapping[str, np.ndarray], window: int = WINDOW) -> dict:
    """The trace of a recording (`scenarios.store.recorder.Recorder.arrays`): JSON-able."""
    n = len(arrays["time_s"])
    digests, windows = {}, {}
    for group, names in GROUPS.items():
        if not all(k in arrays for k in names):  # an optional signal not recorded
            continue
        rows = _rows(arrays, names, n)
        digests[group] = hashlib.sha256(rows.tobytes()).hexdigest()
        marks = bytearray()
        for start in range(0, n, window):
            marks += hashlib.blake2b(rows[start : start + window].tobytes(), digest_size=2).digest()
        windows[group] = base64.b64encode(bytes(marks)).decode("ascii")
    return {"cycles": n, "window": window, "digests": digests, "windows": windows}


@dataclass(frozen=True)
class Difference:
    """Where two traces part: ``cycle`` (the first cycle of the first differing window, or of
    the shorter run's end), ``until`` (the window's last cycle), the ``groups`` that differ there."""

    cycle: int
    until: int
    groups: tuple[str, ...]
    note: str = ""

    def __str__(self) -> str:
        where = f"cycles {self.cycle}-{self.until}" if self.until > self.cycle else f"cycle {self.cycle}"
        return f"first differs in {where} (t = {self.cycle / 10:g} s): {', '.join(self.groups)}" + (
            f" ({self.note})" if self.note else ""
        )


def _marks(trace: Mapping, group: str) -> list[bytes]:
    raw = base64.b64decode(trace["windows"][group])
    return [raw[i : i + 2] for i in range(0, len(raw), 2)]


def first_difference(got: Mapping, want: Mapping) -> Difference | None:
    """None when the two traces are the same run; else where they first part."""
    if got["window"] != want["window"] or set(got["digests"]) != set(want["digests"]):
        return Difference(
            0,
            0,
            tuple(sorted(set(got["digests"]) | set(want["digests"]))),
            "traces of another layout: windows or groups differ",
        )
    if got["digests"] == want["digests"] and got["cycles"] == want["cycles"]:
        return None
    window = got["window"]
    marks = {g: (_marks(got, g), _marks(want, g)) for g in got["digests"]}
    count = min((min(len(a), len(b)) for a, b in marks.values()), default=0)
    for w in range(count):
        groups = tuple(g for g, (a, b) in marks.items() if a[w] != b[w])
        if groups:
            start = w * window
            last = min(start + window, got["cycles"], want["cycles"]) - 1
            return Difference(start, last, groups)
    shorter = min(got["cycles"], want["cycles"])
    if got["cycles"] != want["cycles"]:
        return Difference(
            shorter, shorter, ("cycles",), f"one run has {got['cycles']} cycles, the other {want['cycles']}"
        )
    groups = tuple(g for g in got["digests"] if got["digests"][g] != want["digests"][g])
    return Difference(0, shorter - 1, groups, "no window shows it: a 16-bit window digest matched by chance")

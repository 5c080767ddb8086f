"""Fingerprints: one hash of everything that decides a result, so nothing stale is reused.

A trial's outcome is decided by the validated scenario (every value, defaults included,
but not the file's name or path), the selection parameters after the scenario's
overrides, the body (clocks, drive, camera, vision, rays, physics solver), the behaviour
parameters, the selector, the model (NA or A), the duration, the seed, a fixed ρ if one is
imposed, and the project version (`scenarios.core.version`). `scenarios.cycle.settings.Settings.content`
gathers the part shared by every trial of a condition; `trial_fingerprint` adds the rest.
This module is plain data in, plain data out: it imports no simulator.

`digest` hashes plain data canonically (JSON with sorted keys, floats written by
``repr``, so 0.1 and 0.1000000001 differ), and `diff` names the keys in which two
settings mappings differ, for the one-line refusals of the sweep and the caches.

Every cache the project keeps (stored trials, exposure ρ, choice maps, calibrations)
stores the fingerprint of the settings that made it and is used only when it matches
exactly.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Iterator, Mapping
from dataclasses import fields, is_dataclass
from typing import Any

#: Hex digits kept of the SHA-256 (80 bits: no collision among any realistic number of trials).
DIGITS = 20


def plain(value: Any) -> Any:
    """``value`` as JSON-able plain data: dataclasses and mappings to dicts, tuples to lists.
    A dataclass's fields named by its ``plain_omitted()`` (`robot.params.Params.plain_omitted`:
    values that are inert as set) are left out."""
    if is_dataclass(value) and not isinstance(value, type):
        omitted = value.plain_omitted() if hasattr(value, "plain_omitted") else ()
        return {f.name: plain(getattr(value, f.name)) for f in fields(value) if f.name not in omitted}
    if isinstance(value, Mapping):
        return {str(k): plain(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [plain(v) for v in value]
    if isinstance(value, float) and not math.isfinite(value):
        return repr(value)
    return value


def digest(data: Any) -> str:
    """SHA-256 of the canonical JSON of ``data`` (sorted keys), first `DIGITS` hex digits."""
    text = json.dumps(plain(data), sort_keys=True, separators=(",", ":"), allow_nan=False)
    return hashlib.sha256(text.encode()).hexdigest()[:DIGITS]


def trial_fingerprint(condition_fp: str, seed: int, model: str, extra: Mapping | None = None) -> str:
    """The fingerprint of one trial: its condition's settings digest, seed and model."""
    return digest({"condition": condition_fp, "seed": int(seed), "model": model, **(extra or {})})


def _walk(a: Any, b: Any, prefix: str) -> Iterator[tuple[str, Any, Any]]:
    if isinstance(a, Mapping) and isinstance(b, Mapping):
        for key in sorted(set(a) | set(b), key=str):
            name = f"{prefix}.{key}" if prefix else str(key)
            if key not in a or key not in b:
                yield name, a.get(key, "(absent)"), b.get(key, "(absent)")
            else:
                yield from _walk(a[key], b[key], name)
    elif a != b:
        yield prefix or "(all)", a, b


def diff(old: Any, new: Any) -> list[tuple[str, Any, Any]]:
    """(dotted key, old value, new value) for every leaf in which two settings differ."""
    return list(_walk(plain(old), plain(new), ""))


def short(value: Any, limit: int = 40) -> str:
    """``repr``-like text of a value, cut to ``limit`` characters (never echo a huge value)."""
    text = json.dumps(value) if not isinstance(value, str) else value
    return text if len(text) <= limit else text[: limit - 1] + "…"


def describe_diff(differences: list[tuple[str, Any, Any]], most: int = 3) -> str:
    """One line: the first few differing keys with old -> new values, and how many more."""
    parts = [f"{key} {short(a)} -> {short(b)}" for key, a, b in differences[:most]]
    if len(differences) > most:
        parts.append(f"and {len(differences) - most} more")
    return "; ".join(parts)

"""Typed access to one mapping of a scenario file, every refusal naming the file and the key.

`Reader` checks a mapping's keys against those allowed and reads its values: bounded
numbers and integers, short one-line names, ``[x, y]`` pairs, bounded lists and the
parameter groups declared with `robot.params` (over their defaults). Every refusal is a
:class:`~robot.errors.ScenarioError` naming the file, the dotted key and what is allowed.
`robot.scenario_schema` reads a whole scenario file with it; `robot.scenario_layers`
reads a parameter set's groups.
"""

from __future__ import annotations

import math
from typing import Any

from .errors import ScenarioError, quote
from .param_values import ParameterError, is_real, kind_of
from .params import Params

#: Longest scenario name (or other text value), characters.
MAX_NAME_LENGTH = 100


class Reader:
    """Typed access to one mapping of a scenario, with errors naming file and key."""

    def __init__(self, source: str, data: Any, prefix: str, allowed: tuple[str, ...]):
        self.source, self.prefix = source, prefix
        if data is None:
            data = {}
        if not isinstance(data, dict):
            raise ScenarioError(
                source,
                prefix or "(top level)",
                f"must be a mapping with keys {', '.join(allowed)}, got {kind_of(data)}",
            )
        unknown = [k for k in data if k not in allowed]
        if unknown:
            raise ScenarioError(
                source, self.key(quote(unknown[0], 40, plain=True)), f"unknown key; allowed: {', '.join(allowed)}"
            )
        self.data = data

    def key(self, name: str) -> str:
        return f"{self.prefix}.{name}" if self.prefix else name

    def fail(self, name: str, message: str) -> ScenarioError:
        return ScenarioError(self.source, self.key(name), message)

    def number(
        self, name: str, default: float, lo: float | None = None, hi: float | None = None, lo_open: bool = False
    ) -> float:
        value = self.data.get(name, default)
        if (
            not is_real(value)
            or not math.isfinite(value)
            or (lo is not None and (value < lo or (lo_open and value == lo)))
            or (hi is not None and value > hi)
        ):
            allowed = _range_text(lo, hi, lo_open)
            raise self.fail(
                name, f"must be {'a number ' + allowed if allowed else 'a finite number'}, got {quote(value)}"
            )
        return float(value)

    def integer(self, name: str, default: int, lo: int = 0, hi: int | None = None) -> int:
        value = self.data.get(name, default)
        if not is_real(value) or not isinstance(value, int) or value < lo or (hi is not None and value > hi):
            upper = f" and <= {hi}" if hi is not None else ""
            raise self.fail(name, f"must be an integer >= {lo}{upper}, got {quote(value)}")
        return value

    def text(self, name: str, default: str) -> str:
        value = self.data.get(name, default)
        if not isinstance(value, str) or not value or len(value) > MAX_NAME_LENGTH or not value.isprintable():
            raise self.fail(
                name,
                f"must be a non-empty string of at most {MAX_NAME_LENGTH} printable "
                f"characters on one line, got {quote(value)}",
            )
        return value

    def pair(self, name: str, key: str | None = None) -> tuple[float, float]:
        value = self.data.get(name)
        if (
            not isinstance(value, (list, tuple))
            or len(value) != 2
            or any(not is_real(v) or not math.isfinite(v) for v in value)
        ):
            raise ScenarioError(
                self.source,
                key or self.key(name),
                f"must be a list of two numbers [x, y] in metres, got {quote(value)}",
            )
        return float(value[0]), float(value[1])

    def items(self, name: str, what: str, noun: str, maximum: int) -> list:
        """The list under ``name`` (empty if absent), of at most ``maximum`` entries of ``what``."""
        value = self.data.get(name) or []
        if not isinstance(value, list):
            raise self.fail(name, f"must be a list of {what}, got {kind_of(value)}")
        if len(value) > maximum:
            raise self.fail(name, f"at most {maximum} {noun} are allowed, got {len(value)}")
        return value

    def mapping(self, name: str) -> Any:
        return self.data.get(name)

    def group(self, name: str, cls: type[Params]):
        """The parameter group under ``name`` over its declared defaults (`robot.params`), errors naming the file."""
        try:
            return cls.from_mapping(self.data.get(name), root=self.key(name))
        except ParameterError as err:
            raise ScenarioError(self.source, err.path, err.detail) from None


def _range_text(lo, hi, lo_open) -> str:
    if lo is not None and hi is not None:
        return f"in {'(' if lo_open else '['}{lo:g}, {hi:g}]"
    if lo is not None:
        return f"{'>' if lo_open else '>='} {lo:g}"
    return ""

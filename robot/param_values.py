"""Refusing a parameter value: `ParameterError`, and the value tests every reader shares.

Every refusal of the parameter mechanism (`robot.params`, `robot.param_spec`) and of the
readers built on it (scenario files, the selection's parameter files, the command lines) is
a :class:`ParameterError` whose text is one line ``KEY.PATH: must be ALLOWED, got VALUE``; a
reader that knows the file prefixes it (``FILE: KEY.PATH: ...``). `is_real` and
`finite_number` say what counts as a number (never a bool), `described` what a YAML value
is, in words.

This module imports nothing but the standard library and `robot.errors`.
"""

from __future__ import annotations

import math
import numbers
from typing import Any

from .errors import quote


class ParameterError(ValueError):
    """A parameter value, key or file refused; one line of text.

    ``ParameterError(detail, key, root)``: ``str`` is ``"ROOT.KEY: DETAIL"`` (the dotted path
    of the value and what was wrong with it). ``ParameterError(message)`` alone is a
    message that already says where (a file that cannot be read, for instance).
    """

    def __init__(self, detail: str, key: str | None = None, root: str = ""):
        self.detail, self.key, self.root = detail, key, root
        super().__init__(detail if key is None else f"{self.path}: {detail}")

    @property
    def path(self) -> str:
        """The dotted key of the refused value ("" for a free-form message)."""
        return join(self.root, self.key or "")

    def with_root(self, root: str) -> ParameterError:
        """The same error for the group found at ``root`` (e.g. ``body.drive``)."""
        return self if self.key is None else ParameterError(self.detail, self.key, root)


def join(*parts: str) -> str:
    """Dotted path of the non-empty ``parts``."""
    return ".".join(p for p in parts if p)


def number_text(x: float) -> str:
    return f"{x:g}"


def is_real(value: Any) -> bool:
    """A real number, not a bool (numbers.Real covers int, float and numpy's)."""
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and type(value).__name__ != "bool_"


def finite_number(value: Any, key: str, root: str = "") -> float:
    """``value`` as a float; ParameterError ("must be a finite number") otherwise."""
    if not is_real(value) or not math.isfinite(value):
        raise ParameterError(f"must be a finite number, got {quote(value)}", key, root)
    return float(value)


def kind_of(value: Any) -> str:
    """What a YAML value is, in words, for messages ("a mapping", "a list", "nothing (null)", ...)."""
    return {
        dict: "a mapping",
        list: "a list",
        str: "a string",
        type(None): "nothing (null)",
        bool: "a bool",
        int: "a number",
        float: "a number",
    }.get(type(value), type(value).__name__)


def described(value: Any) -> str:
    """What a YAML value is, in words, with the (cut) value: "a mapping {...}", "nothing (null)"."""
    kind = kind_of(value)
    return kind if value is None else f"{kind} {quote(value)}"

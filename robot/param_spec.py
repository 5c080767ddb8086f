"""Declaring one parameter value: `param`, its `Spec`, and the provenance tags (`SOURCES`).

:func:`param` is the ``dataclasses.field`` of every value of a `robot.params.Params` group:
its default (or none, when the default lives in a data file such as
``selection/parameters.yaml``), its bounds or allowed values, the channel names of a
per-channel value, its provenance tag (a key of :data:`SOURCES`) and a line of
documentation, kept as a :class:`Spec` in the field's metadata. `Spec.check` is the check
of one value against its declaration, run on construction: a float field takes a finite
real number, never a bool or a string, and becomes a ``float``; an int field an integral
number; a bool field true or false; a choice one of its allowed strings; a per-channel field
one number per channel. :func:`context` declares what a group's values are read against
(the channel table), not a value.

Like `robot.params`, it imports nothing but the standard library and the mechanism's own
modules (`robot.errors`, `robot.param_values`, `robot.params`): no PyBullet.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

from .errors import quote
from .param_values import ParameterError, is_real, number_text
from .params import CONTEXT_KEY, SPEC_KEY, Params

#: The provenance tags a declaration may name, and what each stands for.
SOURCES = {
    "seed": "Coninx, Guillot & Girard, the paper this project reproduces",
    "2008": "Girard et al. 2008, Neural Networks 21(4):628-641 (text, Table 1, Appendix B)",
    "modeldb": "the reference code of Girard et al. 2008 (ModelDB 124111), not in the paper",
    "pioneer": "the Pioneer 2-DX robot (urdf/pioneer.urdf)",
    "measured": "measured by this project (scenarios.calibrate, the drive and vision tests, benchmarks)",
    "ours": "a documented choice of this project; the papers give none",
}


@dataclass(frozen=True)
class Spec:
    """One declared value (see :func:`param`)."""

    kind: Any  # float, int, bool, str, a Params subclass (a nested group), or tuple (per channel)
    default: Any
    source: str
    doc: str = ""
    ge: float | None = None
    gt: float | None = None
    le: float | None = None
    lt: float | None = None
    choices: tuple[str, ...] | None = None
    channels: tuple[str, ...] | None = None
    table: str | None = None  # the context field whose ``.names`` the channels follow (else ``channels``)

    def names(self, owner: Any = None) -> tuple[str, ...] | None:
        """The channel names of a per-channel value: those of ``owner``'s channel table when
        the value follows one, else the declared ``channels``."""
        if self.table is not None and owner is not None:
            return tuple(getattr(owner, self.table).names)
        return self.channels

    @property
    def nested(self) -> bool:
        return isinstance(self.kind, type) and issubclass(self.kind, Params)

    def allowed(self) -> str:
        """What the value may be, in words ("a number in (0, 1]", "one of ['a', 'b']")."""
        if self.nested:
            return f"a mapping of {self.kind.__name__} keys"
        if self.kind is bool:
            return "true or false"
        if self.kind is str:
            return f"one of {list(self.choices or ())}"
        noun = "an integer" if self.kind is int else "a number"
        lo = (self.gt, "(") if self.gt is not None else (self.ge, "[")
        hi = (self.lt, ")") if self.lt is not None else (self.le, "]")
        if lo[0] is not None and hi[0] is not None:
            if self.kind is int:
                return f"{noun} >= {number_text(lo[0])} and <= {number_text(hi[0])}"
            return f"{noun} in {lo[1]}{number_text(lo[0])}, {number_text(hi[0])}{hi[1]}"
        if lo[0] is not None:
            return f"{noun} {'>' if self.gt is not None else '>='} {number_text(lo[0])}"
        if hi[0] is not None:
            return f"{noun} {'<' if self.lt is not None else '<='} {number_text(hi[0])}"
        return "an integer" if self.kind is int else "a finite number"

    def _within(self, x: float) -> bool:
        return (
            (self.ge is None or x >= self.ge)
            and (self.gt is None or x > self.gt)
            and (self.le is None or x <= self.le)
            and (self.lt is None or x < self.lt)
        )

    def check(self, value: Any, key: str, names: Sequence[str] | None = None) -> Any:
        """``value`` normalised (ints to float for a float field, lists to tuples), or ParameterError.
        ``names``: the channel names of a per-channel value (default: the declared ones)."""
        if self.channels is not None:
            names = self.channels if names is None else tuple(names)
            if isinstance(value, (str, bytes, Mapping)) or not hasattr(value, "__len__") or len(value) != len(names):
                raise ParameterError(
                    f"must hold {len(names)} numbers, one per channel ({', '.join(names)}), got {quote(value)}", key
                )
            scalar = dataclasses.replace(self, kind=float, channels=None, table=None)
            return tuple(
                scalar.check(v.item() if hasattr(v, "item") else v, f"{key}.{name}") for name, v in zip(names, value)
            )
        if self.nested:
            if not isinstance(value, self.kind):
                raise ParameterError(f"must be a {self.kind.__name__}, got {quote(value)}", key)
            return value
        ok = {
            bool: lambda v: isinstance(v, bool),
            str: lambda v: isinstance(v, str) and v in (self.choices or ()),
            int: lambda v: isinstance(v, numbers.Integral) and is_real(v) and self._within(v),
            float: lambda v: is_real(v) and math.isfinite(v) and self._within(v),
        }[self.kind]
        if not ok(value):
            raise ParameterError(f"must be {self.allowed()}, got {quote(value)}", key)
        return self.kind(value)


def param(
    default: Any = dataclasses.MISSING,
    *,
    source: str,
    doc: str = "",
    kind: Any = None,
    ge=None,
    gt=None,
    le=None,
    lt=None,
    choices=None,
    channels=None,
    table: str | None = None,
    init: bool = True,
):
    """Declare one value of a :class:`Params` dataclass (a ``dataclasses.field``).

    default: the value (omitted when a data file gives it; a Params subclass for a nested
    group, built by default). source: a :data:`SOURCES` tag. kind: float, int, bool or str,
    taken from the default when omitted (float without a default). ge/gt/le/lt: closed and open bounds of a number;
    choices: the allowed strings; channels: the channel names of a per-channel tuple of
    numbers (each within the bounds); table: the name of the group's :func:`context` field
    holding a channel table whose ``.names`` the per-channel value follows instead (the
    declared ``channels`` are then the default table's). init=False: a constant recorded with
    the group but not settable.
    """
    if source not in SOURCES:
        raise ValueError(f"unknown provenance tag {source!r}; allowed: {', '.join(SOURCES)}")
    if isinstance(default, type) and issubclass(default, Params):
        kind, factory, default = default, default, dataclasses.MISSING
    else:
        factory = dataclasses.MISSING
        if kind is None:
            kind = (
                str
                if choices is not None
                else tuple
                if channels is not None
                else float
                if default is dataclasses.MISSING
                else type(default)
            )
    if channels is not None:
        kind = tuple
    if kind not in (float, int, bool, str, tuple) and not (isinstance(kind, type) and issubclass(kind, Params)):
        raise TypeError(f"cannot declare a parameter of kind {kind!r}")
    spec = Spec(
        kind,
        default if factory is dataclasses.MISSING else factory,
        source,
        doc,
        ge,
        gt,
        le,
        lt,
        None if choices is None else tuple(choices),
        None if channels is None else tuple(channels),
        table,
    )
    return dataclasses.field(default=default, default_factory=factory, init=init, metadata={SPEC_KEY: spec})


def context(default: Any, doc: str = ""):
    """Declare what a group's values are read against, not a value itself (e.g. the channel
    table per-channel values follow): not settable from a mapping, not in ``to_dict``, not
    checked; given to `Params.from_mapping` by ``context=``."""
    return dataclasses.field(default=default, repr=False, metadata={CONTEXT_KEY: doc})

"""The one parameter mechanism of the project: declared values, checked on construction.

Every tunable value (body, drive, camera, vision, rangefinder, clocks, behaviours,
metabolism, the selection's saliences / motivation / arbitration and the CBG/GPR kernels)
is a field of a frozen dataclass that derives from :class:`Params`, declared once with
:func:`param`: its default (or none, when the default lives in a data file such as
``selection/parameters.yaml``), its bounds or allowed values, its provenance tag (a key of
:data:`SOURCES`) and a line of documentation::

    @dataclass(frozen=True)
    class DriveParams(Params):
        group = "drive"
        max_speed: float = param(1.0, gt=0, le=5, source="pioneer", doc="m/s at the tyre")

Construction checks every field against its declaration (a float field takes a finite
real number, never a bool or a string, and becomes a ``float``; an int field an integral
number; a bool field true or false; a choice one of its allowed strings; a per-channel
field one number per channel) and then the class's own cross-field rules (``_check``).
:meth:`Params.from_mapping` is the one YAML reader: a partial mapping over the defaults
(or over ``base``), nested groups by their field names, unknown keys refused. Every
refusal is a :class:`ParameterError` whose text is one line ``KEY.PATH: must be ALLOWED,
got VALUE``; a reader that knows the file prefixes it (``FILE: KEY.PATH: ...``).

This module imports nothing but the standard library and `robot.errors`, so that
``robot``, ``behaviours`` and ``selection`` share it without loading PyBullet.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass, fields
from typing import Any, ClassVar

from .errors import quote

#: The provenance tags a declaration may name, and what each stands for.
SOURCES = {
    "seed": "Coninx, Guillot & Girard, the paper this project reproduces",
    "2008": "Girard et al. 2008, Neural Networks 21(4):628-641 (text, Table 1, Appendix B)",
    "modeldb": "the reference code of Girard et al. 2008 (ModelDB 124111), not in the paper",
    "pioneer": "the Pioneer 2-DX robot (urdf/pioneer.urdf)",
    "measured": "measured by this project (scenarios.calibrate, the drive and vision tests, benchmarks)",
    "ours": "a documented choice of this project; the papers give none",
}

_SPEC = "param"
_CONTEXT = "context"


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


def described(value: Any) -> str:
    """What a YAML value is, in words, with the (cut) value: "a mapping {...}", "nothing (null)"."""
    kind = {
        dict: "a mapping",
        list: "a list",
        str: "a string",
        type(None): "nothing (null)",
        bool: "a bool",
        int: "a number",
        float: "a number",
    }.get(type(value), type(value).__name__)
    return kind if value is None else f"{kind} {quote(value)}"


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
    return dataclasses.field(default=default, default_factory=factory, init=init, metadata={_SPEC: spec})


def context(default: Any, doc: str = ""):
    """Declare what a group's values are read against, not a value itself (e.g. the channel
    table per-channel values follow): not settable from a mapping, not in ``to_dict``, not
    checked; given to `Params.from_mapping` by ``context=``."""
    return dataclasses.field(default=default, repr=False, metadata={_CONTEXT: doc})


def spec_of(field: dataclasses.Field) -> Spec | None:
    return field.metadata.get(_SPEC)


def is_context(field: dataclasses.Field) -> bool:
    return _CONTEXT in field.metadata


class Params:
    """Base of every parameter dataclass (frozen): checks on construction, reads mappings.

    A subclass sets ``group``, the dotted key its values are reported under when it is
    built directly ("drive", "motivation"), declares every field with :func:`param`, and may
    add cross-field rules in ``_check`` (raise ``ParameterError(detail, key)``).
    """

    group: ClassVar[str] = ""

    def __post_init__(self) -> None:
        try:
            for f in fields(self):
                if is_context(f):
                    continue
                spec = spec_of(f)
                if spec is None:
                    raise TypeError(f"{type(self).__name__}.{f.name} is not declared with robot.params.param")
                object.__setattr__(self, f.name, spec.check(getattr(self, f.name), f.name, spec.names(self)))
            self._check()
        except ParameterError as err:
            raise err.with_root(self.group) from None

    def _check(self) -> None:
        """Cross-field rules of the subclass (none by default)."""

    def plain_omitted(self) -> frozenset[str]:
        """Fields left out of this group's plain data (`scenarios.store.fingerprint.plain`: the
        fingerprints and the records) because they cannot change a result as set. A value
        added after results were committed is left out while it is inert, so that those
        results keep their fingerprints (`robot.body_params.DriveParams`). None by default."""
        return frozenset()

    @classmethod
    def settable(cls) -> list[str]:
        """The keys a mapping may give, in declaration order."""
        return [f.name for f in fields(cls) if f.init and not is_context(f)]

    @classmethod
    def from_mapping(
        cls,
        data: Any,
        *,
        base: Any = None,
        root: str | None = None,
        complete: bool = False,
        context: Mapping[str, Any] | None = None,
    ):
        """The group from a (partial) mapping: the keys of ``data`` over ``base`` (else the defaults).

        Nested groups take mappings of their own keys; a per-channel value takes a mapping
        {channel: number} (a partial one changes only those channels) or a list of one
        number per channel. ``complete``: every key (and every channel) must be given.
        None is no change. Errors name ``root`` (default: ``group``) and the key. ``context``:
        values of the group's :func:`context` fields (default: ``base``'s, else the declared).
        """
        root = cls.group if root is None else root
        keys = cls.settable()
        if data is None:
            data = {}
        if not isinstance(data, Mapping):
            raise ParameterError(f"must be a mapping with keys {', '.join(keys)}, got {described(data)}", "", root)
        for key in data:
            if key not in keys:
                raise ParameterError(f"unknown key; allowed: {', '.join(keys)}", quote(key, 40, plain=True), root)
        if complete:
            missing = [key for key in keys if key not in data]
            if missing:
                raise ParameterError(f"missing keys {missing}; required: {keys}", "", root)
        specs = {f.name: spec_of(f) for f in fields(cls) if f.init and not is_context(f)}
        contexts = {
            f.name: (
                context[f.name]
                if context and f.name in context
                else getattr(base, f.name)
                if base is not None
                else f.default
            )
            for f in fields(cls)
            if is_context(f)
        }
        values = {}
        for key, spec in specs.items():
            if base is not None:
                values[key] = getattr(base, key)
            elif spec.nested:
                values[key] = spec.kind()
            elif spec.default is not dataclasses.MISSING:
                values[key] = spec.default
        for key, value in data.items():
            spec = specs[key]
            if spec.nested:
                value = spec.kind.from_mapping(value, base=values[key], root=join(root, key), complete=complete)
            elif spec.channels is not None:
                names = spec.channels if spec.table is None else tuple(contexts[spec.table].names)
                value = _channels(names, values.get(key), value, key, root, complete)
            values[key] = value
        absent = [key for key in keys if key not in values]
        if absent:
            raise ParameterError(f"missing keys {absent}; required: {keys}", "", root)
        try:
            return cls(**values, **contexts)
        except ParameterError as err:
            raise err.with_root(root) from None

    def to_dict(self) -> dict:
        """Plain data as a mapping would give it (nested groups as mappings, channels by name)."""
        out = {}
        for f in fields(self):
            if is_context(f):
                continue
            spec, value = spec_of(f), getattr(self, f.name)
            if spec.nested:
                value = value.to_dict()
            elif spec.channels is not None:
                value = dict(zip(spec.names(self), value))
            out[f.name] = value
        return out

    @classmethod
    def declarations(cls, root: str | None = None, instance: Any = None) -> Iterator[tuple[str, Spec, Any]]:
        """(dotted key, declaration, value) of every settable leaf value, nested groups walked.

        The value is ``instance``'s (default: the declared default), for tables and tests.
        """
        root = cls.group if root is None else root
        for f in fields(cls):
            if not f.init or is_context(f):
                continue
            spec = spec_of(f)
            value = getattr(instance, f.name) if instance is not None else spec.default
            if spec.nested:
                yield from spec.kind.declarations(join(root, f.name), value if instance is not None else None)
            else:
                yield join(root, f.name), spec, value


def _channels(names: tuple[str, ...], current: Any, value: Any, key: str, root: str, complete: bool) -> tuple:
    """A per-channel value from a mapping {channel: number} over ``current``, or from a full list."""
    if isinstance(value, Mapping):
        if complete and set(value) != set(names):
            raise ParameterError(f"must map every channel to a number; allowed and required: {list(names)}", key, root)
        merged = list(current) if current is not None else [None] * len(names)
        for name, number in value.items():
            if not isinstance(name, str) or name not in names:
                raise ParameterError(
                    f"unknown channel; allowed: {', '.join(names)}", f"{key}.{quote(name, 40, plain=True)}", root
                )
            merged[names.index(name)] = number
        return tuple(merged)
    if not isinstance(value, (list, tuple)) or len(value) != len(names):
        raise ParameterError(
            f"must be a mapping {{channel: number}} (channels {', '.join(names)}) or a list of "
            f"{len(names)} numbers in that order, got {described(value)}",
            key,
            root,
        )
    return tuple(value)

"""The one parameter mechanism of the project: declared values, checked on construction.

Every tunable value (body, drive, camera, vision, rangefinder, clocks, behaviours,
metabolism, the selection's saliences / motivation / arbitration and the CBG/GPR kernels)
is a field of a frozen dataclass that derives from :class:`Params`, declared once with
`robot.param_spec.param`: its default (or none, when the default lives in a data file such as
``selection/parameters.yaml``), its bounds or allowed values, its provenance tag (a key of
`robot.param_spec.SOURCES`) and a line of documentation::

    @dataclass(frozen=True)
    class DriveParams(Params):
        group = "drive"
        max_speed: float = param(1.0, gt=0, le=5, source="pioneer", doc="m/s at the tyre")

Construction checks every field against its declaration (`robot.param_spec.Spec.check`)
and then the class's own cross-field rules (``_check``). :meth:`Params.from_mapping` is the
one YAML reader: a partial mapping over the defaults (or over ``base``), nested groups by
their field names, unknown keys refused. Every refusal is a
`robot.param_values.ParameterError` whose text is one line ``KEY.PATH: must be ALLOWED,
got VALUE``; a reader that knows the file prefixes it (``FILE: KEY.PATH: ...``).

This module, `robot.param_spec` and `robot.param_values` import nothing but the standard
library and `robot.errors`, so that ``robot``, ``behaviours`` and ``selection`` share them
without loading PyBullet.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Iterator, Mapping
from dataclasses import fields
from typing import TYPE_CHECKING, Any, ClassVar

from .errors import quote
from .param_values import ParameterError, described, join

if TYPE_CHECKING:  # the declarations import this module (Spec.nested asks for Params)
    from .param_spec import Spec

#: The metadata keys of a declared field: its `Spec` (`robot.param_spec.param`), or the
#: documentation of a context field (`robot.param_spec.context`).
SPEC_KEY = "param"
CONTEXT_KEY = "context"


def spec_of(field: dataclasses.Field) -> Spec | None:
    return field.metadata.get(SPEC_KEY)


def is_context(field: dataclasses.Field) -> bool:
    return CONTEXT_KEY in field.metadata


class Params:
    """Base of every parameter dataclass (frozen): checks on construction, reads mappings.

    A subclass sets ``group``, the dotted key its values are reported under when it is
    built directly ("drive", "motivation"), declares every field with
    `robot.param_spec.param`, and may add cross-field rules in ``_check`` (raise
    ``ParameterError(detail, key)``).
    """

    group: ClassVar[str] = ""

    def __post_init__(self) -> None:
        try:
            for f in fields(self):
                if is_context(f):
                    continue
                spec = spec_of(f)
                if spec is None:
                    raise TypeError(f"{type(self).__name__}.{f.name} is not declared with robot.param_spec.param")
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
        values of the group's `robot.param_spec.context` fields (default: ``base``'s, else the declared).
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

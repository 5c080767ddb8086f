"""Strict, bounded YAML loading for scenario and selection-parameter files.

``yaml.safe_load`` already refuses to construct objects, but it still accepts input that is
hostile or silently wrong:

- anchors and aliases (``&a`` / ``*a``): a few hundred bytes of nested aliases ("billion
  laughs") expand into gigabytes once anything walks the data;
- arbitrarily deep nesting, which ends in a ``RecursionError`` deep inside PyYAML;
- duplicate keys in a mapping, where the last one silently wins;
- merge keys (``<<``), which only make sense with aliases.

:class:`StrictLoader` (a ``yaml.SafeLoader``) refuses all of them while the document is
being *composed*, i.e. before any alias is expanded or any Python object is built. Every
refusal is a :class:`StrictYAMLError`, a ``yaml.MarkedYAMLError`` whose mark gives the line,
so callers that already report YAML errors by line keep working; :func:`one_line` formats
any YAML error on one line. Files are also refused above :data:`MAX_FILE_BYTES` before they
are read. This module imports only PyYAML (``import selection`` must never import
PyBullet).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml
from yaml.nodes import MappingNode, ScalarNode, SequenceNode

from .errors import quote

#: Deepest nesting of mappings and lists accepted (the deepest shipped key,
#: ``selection.saliences.weights.Sleep``, is 4 levels).
MAX_DEPTH = 20
#: Largest file read, in bytes (the shipped scenarios are under 1 kB).
MAX_FILE_BYTES = 1_000_000

_MERGE_TAG = "tag:yaml.org,2002:merge"


class StrictYAMLError(yaml.MarkedYAMLError):
    """A construct refused by :class:`StrictLoader`; ``problem_mark`` is where it is."""


class FileTooLarge(OSError):
    """A file above :data:`MAX_FILE_BYTES`, refused before it is read."""


class StrictLoader(yaml.SafeLoader):
    """``yaml.SafeLoader`` without anchors, aliases, merge keys, duplicate keys or deep nesting.

    The checks run in :meth:`compose_node`, before construction: an alias bomb is refused at
    its first anchor and never expanded. Messages name the dotted key (``resources.random``,
    ``obstacles[2]``) where that is known.
    """

    def __init__(self, stream: Any):
        super().__init__(stream)
        self._path: list[str] = []

    def _where(self) -> str:
        """The dotted path of the node being composed, for messages ("(top level)" at the root)."""
        text = ""
        for part in self._path:
            text += part if part.startswith("[") or not text else f".{part}"
        return quote(text, 80, plain=True) if text else "(top level)"

    def compose_node(self, parent, index):
        label = None
        if isinstance(parent, MappingNode) and isinstance(index, ScalarNode):
            label = quote(index.value, 40, plain=True)
        elif isinstance(parent, SequenceNode) and isinstance(index, int):
            label = f"[{index}]"
        if label is not None:
            self._path.append(label)
        try:
            event = self.peek_event()
            if isinstance(event, yaml.AliasEvent) or getattr(event, "anchor", None) is not None:
                what = "alias *" if isinstance(event, yaml.AliasEvent) else "anchor &"
                raise StrictYAMLError(
                    None,
                    None,
                    f"{what}{quote(event.anchor, 30, plain=True)} in {self._where()}: "
                    "anchors and aliases (&name, *name) are not allowed; write the value out",
                    event.start_mark,
                )
            if isinstance(event, (yaml.MappingStartEvent, yaml.SequenceStartEvent)):
                if len(self._path) >= MAX_DEPTH:  # this collection would be level len + 1
                    raise StrictYAMLError(
                        None,
                        None,
                        f"{self._where()} is nested deeper than {MAX_DEPTH} levels; at most {MAX_DEPTH} are allowed",
                        event.start_mark,
                    )
            node = super().compose_node(parent, index)
            if isinstance(node, MappingNode):
                self._check_keys(node)
            return node
        finally:
            if label is not None:
                self._path.pop()

    def _check_keys(self, node: MappingNode) -> None:
        """Refuse merge keys and a key given twice in one mapping (values compared as constructed)."""
        seen: dict[Any, Any] = {}
        for key_node, _value in node.value:
            if key_node.tag == _MERGE_TAG:
                raise StrictYAMLError(
                    None,
                    None,
                    f"merge key << in {self._where()} is not allowed; write the keys out",
                    key_node.start_mark,
                )
            if not isinstance(key_node, ScalarNode):
                continue  # a list or mapping as a key: the constructor refuses it as unhashable
            key = self.construct_object(key_node)
            try:
                first = seen.get(key)
            except TypeError:
                continue
            if first is not None:
                raise StrictYAMLError(
                    None,
                    None,
                    f"duplicate key {quote(key)} in {self._where()} "
                    f"(first given at line {first.line + 1}); a key may be given only once",
                    key_node.start_mark,
                )
            seen[key] = key_node.start_mark


def one_line(err: yaml.YAMLError) -> str:
    """A YAML error as the one-line suffix ``" at line L, column C: problem"`` (or ``": problem"``).

    Made to follow "is not valid YAML" or "cannot read parameters"; no source excerpt, no line
    break, the problem cut to 120 characters.
    """
    mark = getattr(err, "problem_mark", None)
    where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark is not None else ""
    problem = getattr(err, "problem", None) or err.__class__.__name__
    problem = quote(" ".join(str(problem).split()), 120, plain=True)
    return f"{where}: {problem}" if where else f": {problem}"


def read_text(path: str | Path) -> str:
    """The UTF-8 text of ``path``; :class:`FileTooLarge` above :data:`MAX_FILE_BYTES`, before reading."""
    path = Path(path)
    with open(path, "rb") as fh:
        data = fh.read(MAX_FILE_BYTES + 1)
    if len(data) > MAX_FILE_BYTES:
        raise FileTooLarge(f"is larger than {MAX_FILE_BYTES} bytes")
    return data.decode("utf-8")


def load(text: str) -> Any:
    """Parse one YAML document with :class:`StrictLoader` (``yaml.YAMLError`` on any problem)."""
    loader = StrictLoader(text)
    try:
        return loader.get_single_data()
    finally:
        loader.dispose()

"""Selectors of your own: ``--selector package.module:ClassName`` (or ``selector:`` in a scenario).

The protocol (`selection.decision.Selector`), which every built-in selector follows too:

- ``Cls(n_channels)`` builds it for ``n_channels`` action channels (the channel table's rows,
  in channel order; `selection.ACTIONS` for the packaged table);
- ``reset()`` returns it to its initial state;
- ``feedback``: an array of ``n_channels`` finite numbers, the FC_i of the persistence term
  c_i · FC_i of the next cycle's saliences (zeros if the selector has no such feedback);
- ``decide(saliences, percept, fc_input=None)`` is called once per 100 ms decision cycle with
  the ``n_channels`` saliences (float64), the `robot.percept.Percept` and the frontal-cortex
  input, and returns a `selection.Decision(gpi, efficiencies, active)`: ``gpi`` an array of
  ``n_channels`` or None, ``efficiencies`` in [0, 1], ``active`` booleans (several channels
  may be active; the arbitration decides what the body does, `scenarios.cycle.arbitration`).

A plug-in is imported by its path and checked on every call (`CheckedSelector`): a wrong
shape, a NaN, a value out of range or an exception inside it is a `SelectorError` naming the
selector and what it broke (one line), instead of a trial that quietly goes wrong. The
`Decision` it returns is rebuilt and checked whole, however it was made. It gets its own copy
of everything it is handed (saliences, percept, frontal-cortex input, constructor keywords),
so that writing into them changes neither the recorded saliences nor what the arbitration sees;
and the trial gets a copy of its feedback.

Its identity (`plugin_identity`) is recorded with every trial and enters the sweep's
fingerprints, so two versions of a model never share results: its import path, its module's
``__version__`` (or its distribution's version) and the SHA-256 of its source
(`source_digest`), so that a plug-in edited between two runs is a new plug-in even when its
version string did not change (or it has none).
"""

from __future__ import annotations

import copy
import hashlib
import importlib
import importlib.metadata
import json
import sys
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from robot.param_values import ParameterError

from .decision import Decision


class SelectorError(ParameterError):
    """A plug-in selector could not be loaded, or broke the protocol (one line, naming it)."""

    def __init__(self, message: str):
        super().__init__(one_line(message))


def one_line(text: str, limit: int = 300) -> str:
    """``text`` with its whitespace runs (an array's repr, a traceback-like message) as single
    spaces, cut to ``limit`` characters: a SelectorError is one line of a command's stderr."""
    flat = " ".join(str(text).split())
    return flat if len(flat) <= limit else flat[: limit - 1] + "…"


def is_plugin(name: str) -> bool:
    """``package.module:ClassName`` rather than a built-in name."""
    return isinstance(name, str) and ":" in name


def load_plugin(path: str) -> type:
    """The class at ``package.module:ClassName``; SelectorError naming the path otherwise."""
    module_name, _, class_name = path.partition(":")
    if not module_name or not class_name.isidentifier():
        raise SelectorError(f"selector {path!r}: expected package.module:ClassName")
    try:
        module = importlib.import_module(module_name)
    except Exception as err:  # an ImportError, or the module's own error while importing
        raise SelectorError(f"selector {path!r}: cannot import {module_name} ({type(err).__name__}: {err})") from None
    cls = getattr(module, class_name, None)
    if not isinstance(cls, type):
        raise SelectorError(f"selector {path!r}: {module_name} has no class {class_name}")
    missing = [m for m in ("decide", "reset", "feedback") if not hasattr(cls, m)]
    if missing:
        raise SelectorError(
            f"selector {path!r}: {class_name} lacks {', '.join(missing)} (the protocol: "
            "Cls(n_channels), reset(), feedback, decide(saliences, percept, fc_input=None))"
        )
    return cls


def _module_file(name: str) -> Path | None:
    module = sys.modules.get(name)
    file = getattr(module, "__file__", None)
    return Path(file) if file else None


def source_files(path: str) -> dict[str, Path]:
    """The files whose content decides what the plug-in ``path`` computes, by a name that does
    not depend on where the checkout lies: the file of the module named in the path, that of the
    module defining the class (if it is another), and, when the named module belongs to a regular
    package (one with an ``__init__.py``), every Python file of its top-level package (its helper
    modules). Code outside these (another package it imports) is seen only through ``__version__``."""
    module_name, _, class_name = path.partition(":")
    module = importlib.import_module(module_name)
    files: dict[str, Path] = {}
    cls = getattr(module, class_name, None)
    for name in (module_name, getattr(cls, "__module__", None)):
        file = _module_file(name) if isinstance(name, str) else None
        if file is not None:
            files[name] = file
    top = module_name.split(".")[0]
    init = _module_file(top)
    if init is not None and init.name == "__init__.py":
        root = init.parent
        for file in sorted(root.rglob("*.py")):
            if "__pycache__" not in file.parts:
                files[f"{top}/{file.relative_to(root).as_posix()}"] = file
    return files


def source_digest(path: str) -> str | None:
    """SHA-256 (hex) of the plug-in's source files (`source_files`), names and contents; None
    if it has no file (a module made in memory). SelectorError if a file cannot be read."""
    files = source_files(path)
    if not files:
        return None
    contents = {}
    for name, file in sorted(files.items()):
        try:
            contents[name] = hashlib.sha256(file.read_bytes()).hexdigest()
        except OSError as err:
            raise SelectorError(f"selector {path!r}: cannot read its source {file} ({err.strerror or err})") from None
    return hashlib.sha256(json.dumps(contents, sort_keys=True).encode()).hexdigest()


def plugin_identity(path: str) -> dict[str, str | None]:
    """What names a plug-in's code: its import path, version (the module's ``__version__``,
    else its top-level distribution's version, else None) and the hash of its source
    (`source_digest`). A plug-in with neither a version nor a source file cannot be told
    from an edited copy of itself: SelectorError."""
    module_name = path.partition(":")[0]
    module = importlib.import_module(module_name)
    version = getattr(module, "__version__", None)
    if version is None:
        try:
            version = importlib.metadata.version(module_name.split(".")[0])
        except importlib.metadata.PackageNotFoundError:
            version = None
    source = source_digest(path)
    if source is None and version is None:
        raise SelectorError(
            f"selector {path!r}: {module_name} has no source file and no __version__, so its "
            "results cannot be told from those of an edited copy; give the module a __version__"
        )
    return {"path": path, "version": None if version is None else str(version), "source": source}


def own_percept(percept):
    """A copy of ``percept`` for a plug-in: a frozen `robot.percept.Percept` of immutable numbers
    and tuples but for its ``views`` mapping, which is copied."""
    try:
        return replace(percept, views=dict(percept.views))
    except (TypeError, AttributeError):  # not a Percept (a hand-made stand-in): a deep copy
        return copy.deepcopy(percept)


class CheckedSelector:
    """A plug-in selector with every call checked against the protocol, handed its own copy of
    every input (module docstring)."""

    def __init__(self, path: str, n_channels: int, **settings: Any):
        self.path, self.n_channels = path, int(n_channels)
        cls = load_plugin(path)
        try:
            self.inner = cls(self.n_channels, **copy.deepcopy(settings))
        except Exception as err:
            raise SelectorError(
                f"selector {path!r}: {cls.__name__}({self.n_channels}) raised {type(err).__name__}: {err}"
            ) from None
        self.name = path
        self.feedback  # noqa: B018  (checked once at construction)

    def _fail(self, what: str) -> SelectorError:
        return SelectorError(f"selector {self.path!r} broke the protocol: {what}")

    def reset(self) -> None:
        try:
            self.inner.reset()
        except Exception as err:
            raise self._fail(f"reset() raised {type(err).__name__}: {err}") from None

    @property
    def feedback(self) -> np.ndarray:
        """A copy of the plug-in's FC_i (what it keeps changing stays its own)."""
        try:
            value = np.array(self.inner.feedback, dtype=np.float64)
        except Exception as err:
            raise self._fail(f"feedback raised or is not numbers ({type(err).__name__}: {err})") from None
        if value.shape != (self.n_channels,) or not np.isfinite(value).all():
            raise self._fail(f"feedback must be {self.n_channels} finite numbers, got {value!r}")
        return value

    def decide(self, saliences, percept, fc_input=None) -> Decision:
        """The plug-in's decision on copies of the inputs, rebuilt as a fresh checked `Decision`."""
        mine = np.array(saliences, dtype=np.float64)
        fc = None if fc_input is None else np.array(fc_input, dtype=np.float64)
        try:
            decision = self.inner.decide(mine, own_percept(percept), fc_input=fc)
        except Exception as err:
            raise self._fail(f"decide raised {type(err).__name__}: {err}") from None
        return self._checked(decision)

    def _checked(self, decision) -> Decision:
        """``decision`` rebuilt through `Decision`'s own checks (a Decision altered after it was made,
        or made without them, e.g. by `selection.decision.trusted_decision`) and checked against
        the channel count: fresh read-only arrays that the plug-in does not hold."""
        if not isinstance(decision, Decision):
            raise self._fail(f"decide must return a selection.Decision, got {type(decision).__name__}")
        n = self.n_channels
        try:
            fresh = Decision(decision.gpi, decision.efficiencies, decision.active)
        except Exception as err:
            raise self._fail(f"decide returned a bad Decision ({str(err).removeprefix('Decision: ')})") from None
        if fresh.efficiencies.shape != (n,):
            raise self._fail(f"decide returned {fresh.efficiencies.shape[0]} efficiencies for {n} channels")
        if fresh.gpi is not None and not np.isfinite(fresh.gpi).all():
            raise self._fail(f"decide returned a GPi that is not finite: {fresh.gpi!r}")
        return fresh

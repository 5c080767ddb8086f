"""`load_parameters`: the saliences and motivation parameters, from parameters.yaml plus overrides."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional

from .motivation import MotivationParams
from .params_io import DEFAULT_PARAMETER_FILE, ParameterError, kind, quote, read_yaml
from .saliences import SalienceParams

SECTIONS = {"saliences": SalienceParams, "motivation": MotivationParams}


@dataclass(frozen=True)
class SelectionParameters:
    """Both sections, as loaded; `to_dict` gives the data to write next to every result."""

    saliences: SalienceParams
    motivation: MotivationParams

    def to_dict(self) -> dict:
        return {name: getattr(self, name).to_dict() for name in SECTIONS}


def load_parameters(
    path: Optional[str | Path] = None, overrides: Optional[Mapping[str, Mapping[str, Any]]] = None
) -> SelectionParameters:
    """The packaged defaults, then the keys of the YAML file at `path`, then `overrides`.

    Both `path` and `overrides` may be partial ({section: {key: value}}; a section given as
    null changes nothing). An unknown section or key, or a value of the wrong type or out of
    range anywhere, raises ParameterError naming it (and the file) and the allowed ones, on
    one line.
    """
    layers = []
    if path is not None:
        layers.append((str(path), read_yaml(Path(path))))
    if overrides is not None:
        layers.append(("overrides", overrides))
    result = {name: cls.default() for name, cls in SECTIONS.items()}
    for origin, data in layers:
        if not isinstance(data, Mapping):
            raise ParameterError(f"{origin}: parameters must be a mapping of sections {list(SECTIONS)}, "
                                 f"got {kind(data)}")
        for section, changes in data.items():
            if section not in SECTIONS:
                raise ParameterError(f"{origin}: unknown section {quote(section, 40)}; allowed: {list(SECTIONS)}")
            try:
                result[section] = result[section].override(changes)
            except ParameterError as exc:
                raise ParameterError(f"{origin}: {exc}") from None
    return SelectionParameters(**result)


__all__ = ["DEFAULT_PARAMETER_FILE", "ParameterError", "SelectionParameters", "load_parameters"]

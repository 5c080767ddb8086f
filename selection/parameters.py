"""`load_parameters`: the saliences, motivation and arbitration parameters, from parameters.yaml,
an optional parameter set (a named preset or a YAML file) and overrides.

Presets are partial parameter files in ``selection/presets/``, named by their file stem
(``resolve_parameter_set("v0.2-table1")``); each says in its header what it is for.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any, Mapping, Optional

from .arbitration_params import ArbitrationParams
from .motivation import MotivationParams
from .params_io import DEFAULT_PARAMETER_FILE, ParameterError, kind, quote, read_yaml
from .saliences import SalienceParams

SECTIONS = {"saliences": SalienceParams, "motivation": MotivationParams, "arbitration": ArbitrationParams}
#: The folder of the named parameter sets.
PRESETS = Path(__file__).with_name("presets")


def preset_names() -> list[str]:
    """The names of the shipped presets (file stems in `PRESETS`)."""
    return sorted(p.stem for p in PRESETS.glob("*.yaml"))


def resolve_parameter_set(value: str | Path) -> Path:
    """The file of a parameter set: a shipped preset's name, or the path of a YAML file."""
    text = str(value)
    if text in preset_names():
        return PRESETS / f"{text}.yaml"
    path = Path(text)
    if path.suffix in (".yaml", ".yml") and path.is_file():
        return path
    raise ParameterError(f"parameters {quote(text, 80)}: neither a preset ({', '.join(preset_names())}) "
                         "nor an existing .yaml file")


@dataclass(frozen=True)
class SelectionParameters:
    """Both sections, as loaded; `to_dict` gives the data to write next to every result."""

    saliences: SalienceParams
    motivation: MotivationParams
    arbitration: ArbitrationParams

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

"""A study: several parameter sets (variants) run through the same experiment, side by side.

The plan (a YAML file; its format is in `scenarios.study`, the command line) names a base
parameter set, the variants as changes to it, and the experiment every variant runs. For
each variant, in ``OUT/<variant>/``: its complete ``parameters.yaml``; with
``calibrate_seeds``, the reference availabilities of that variant's own reference robot
written into it (`scenarios.protocols.calibration`); the fingerprinted, resumable sweep and
its report with the claims scorecard; the choice maps if asked. `render_summary` puts every
variant's verdicts and main figures side by side.
"""

from __future__ import annotations

import copy
import json
from pathlib import Path
from typing import Any, Mapping, Sequence

import yaml

from robot.strict_yaml import load as strict_load
from robot.strict_yaml import read_text
from selection import ParameterError, load_parameters
from selection.parameters import resolve_parameter_set

from .. import CONDITIONS
from . import calibration as calibration_protocol
from ..claims import groups, mean_share
from ..checks import check_conditions, check_duration
from ..errors import InputError
from ..seeding import parse_seeds
from .choice import choice_grid
from .exposure import rho_for
from ..files import write_text
from ..report import build_report, planned_records
from ..results import read_json_object
from ..sweep import make_plan, run_sweep

PLAN_KEYS = ("base", "conditions", "seeds", "duration_s", "calibrate_seeds", "choice", "variants", "note")
CHOICE_LABELS = ("rho0", *CONDITIONS)


def deep_merge(base: Mapping, changes: Mapping) -> dict:
    """``base`` with ``changes`` applied key by key (mappings merged, anything else replaced)."""
    out = copy.deepcopy(dict(base))
    for key, value in (changes or {}).items():
        if isinstance(value, Mapping) and isinstance(out.get(key), Mapping):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def read_plan(path: Path) -> dict:
    """The plan file, checked: one-line InputError naming the file and the key otherwise."""
    try:
        data = strict_load(read_text(path))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read the plan ({err.__class__.__name__})") from None
    if not isinstance(data, dict):
        raise InputError(f"{path}: the plan must be a mapping with keys {', '.join(PLAN_KEYS)}")
    unknown = [k for k in data if k not in PLAN_KEYS]
    if unknown:
        raise InputError(f"{path}: unknown key {unknown[0]!r}; allowed: {', '.join(PLAN_KEYS)}")
    for key in ("base", "seeds", "variants"):
        if key not in data:
            raise InputError(f"{path}: missing key {key!r}")
    variants = data["variants"]
    if not isinstance(variants, dict) or not variants:
        raise InputError(f"{path}: variants: must map variant names to parameter changes")
    for name, changes in variants.items():
        if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
            raise InputError(f"{path}: variants: {name!r} is not a name (letters, digits, - and _)")
        if changes is not None and not isinstance(changes, dict):
            raise InputError(f"{path}: variants.{name}: must be a mapping of parameter changes")
    conditions = data.get("conditions", list(CONDITIONS))
    check_conditions(conditions, f"{path}: conditions")
    seeds = parse_seeds([str(data["seeds"])], f"{path}: seeds")
    duration = check_duration(data.get("duration_s", 1800.0), f"{path}: duration_s")
    calibrate = data.get("calibrate_seeds", 0)
    if isinstance(calibrate, bool) or not isinstance(calibrate, int) or not 0 <= calibrate <= 1000:
        raise InputError(f"{path}: calibrate_seeds: must be an integer in [0, 1000]")
    choice = data.get("choice", []) or []
    if not isinstance(choice, list) or any(c not in variants for c in choice):
        raise InputError(f"{path}: choice: must list variant names (of {', '.join(variants)})")
    try:
        base = resolve_parameter_set(data["base"])
    except ParameterError as err:
        raise InputError(f"{path}: base: {err}") from None
    return {"base": base, "conditions": list(conditions), "seeds": seeds, "duration_s": duration,
            "calibrate_seeds": calibrate, "choice": list(choice), "note": data.get("note", ""),
            "variants": {name: changes or {} for name, changes in variants.items()}}


def variant_parameters(base: Path, changes: Mapping) -> dict:
    """The complete parameters of a variant: the packaged defaults, the base, the changes."""
    layered = deep_merge(read_yaml_mapping(base), changes)
    try:
        return load_parameters(overrides=layered).to_dict()
    except ParameterError as err:
        raise InputError(str(err).removeprefix("overrides: ")) from None


def read_yaml_mapping(path: Path) -> dict:
    data = strict_load(read_text(path)) or {}
    return data if isinstance(data, dict) else {}


def write_parameters(path: Path, params: dict, header: str) -> None:
    body = yaml.safe_dump(params, sort_keys=False, default_flow_style=None, width=110)
    write_text(path, header + body)


def run_variant(out: Path, name: str, plan: dict, workers: int | None, progress: bool, log=print) -> dict:
    """Parameters, calibration, sweep, report (and choice maps) of one variant; its summary."""
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    params_path = folder / "parameters.yaml"
    changes = plan["variants"][name]
    params = variant_parameters(plan["base"], changes)
    header = (f"# Variant {name!r} of the study in {out}: the base {plan['base'].name} with the changes\n"
              f"#   {json.dumps(changes, sort_keys=True)}\n")
    calibration = None
    if plan["calibrate_seeds"]:
        # measure the reference robot of these parameters (its a_ref are outputs, not inputs)
        write_parameters(params_path, params, header)
        calibration = calibration_protocol.measure(plan["calibrate_seeds"], plan["duration_s"], workers,
                                        parameters=str(params_path))
        params["motivation"]["a_ref_E"] = round(calibration["a_ref_E"], 4)
        params["motivation"]["a_ref_Ep"] = round(calibration["a_ref_Ep"], 4)
        header += (f"# a_ref_E, a_ref_Ep measured by scenarios.calibrate on this variant's reference robot "
                   f"({plan['calibrate_seeds']} seeds from {calibration_protocol.SEED_OFFSET}, {plan['duration_s']:g} s)\n")
    write_parameters(params_path, params, header)
    the_plan = make_plan(plan["conditions"], plan["seeds"], "cbg", plan["duration_s"], str(params_path))
    log(f"[{name}] {len(the_plan.keys)} trials")
    counts = run_sweep(folder, the_plan, workers, progress=progress, command=["study", name])
    choice = []
    if name in plan["choice"]:
        for label in CHOICE_LABELS:
            choice.append(choice_grid(folder / "choice", label, rho_for(label, str(params_path)), workers=workers,
                                      parameters=str(params_path)))
    build_report(folder, echo=lambda *_: None)
    return summarise_folder(folder, name, changes, calibration, counts)


def summarise_folder(folder: Path, name: str, changes: Mapping, calibration=None, counts=None) -> dict:
    """`summarise_variant` of a variant folder's scorecard and planned records."""
    card = read_json_object(folder / "claims.json", "a claims scorecard", {"claims": list, "effect_sizes": dict},
                            f"rebuild it: python -m scenarios.report {folder}")
    return summarise_variant(name, changes, card, planned_records(folder)[1], calibration, counts or {})


def summarise_variant(name: str, changes: Mapping, card: dict, records: Sequence[dict], calibration, counts) -> dict:
    """One row of the study's summary: verdicts, survival, Sleep and idle shares, C_Ep."""
    g = groups(records)
    row: dict[str, Any] = {"variant": name, "changes": changes,
                           "verdicts": {c["id"]: c["pass"] for c in card["claims"]},
                           "effect_sizes": {k: v["ours"] for k, v in card["effect_sizes"].items()},
                           "calibration": None if calibration is None else
                           {k: calibration[k] for k in ("a_ref_E", "a_ref_Ep", "periods")},
                           "trials_run": counts.get("ran"), "wall_s": counts.get("wall_s")}
    for (condition, model), rs in sorted(g.items()):
        survivors = [r for r in rs if r["survived"]]
        row[f"{condition}_{model}"] = {
            "n": len(rs), "survived": len(survivors),
            "sleep": mean_share(rs, "Sleep"), "idle": mean_share(rs, "none"),
            "c_ep": sum(r["ep_consumption_rate"] for r in rs) / len(rs),
            "c_ep_survivors": (sum(r["ep_consumption_rate"] for r in survivors) / len(survivors)
                               if survivors else None)}
    return row


def _v(passed) -> str:
    return "–" if passed is None else "PASS" if passed else "fail"


def _f(x, fmt="{:.1%}") -> str:
    return "–" if x is None else fmt.format(x)


def render_summary(plan: dict, rows: Sequence[dict]) -> str:
    seeds = plan["seeds"]
    lines = [f"# Study summary ({len(rows)} variants)", "",
             f"Base {plan['base'].name}; conditions {', '.join(plan['conditions'])}; seeds {seeds[0]}..{seeds[-1]} "
             f"({len(seeds)}); {plan['duration_s']:g} s per trial; a_ref re-measured per variant: "
             f"{'yes, ' + str(plan['calibrate_seeds']) + ' seeds' if plan['calibrate_seeds'] else 'no'}.",
             "", plan.get("note", "").strip(), "",
             "| variant | (a) | (b) | (c) | (d) | (e) | 4E1Ep survived NA→A | Sleep 4E1Ep NA→A | idle 4E1Ep A | "
             "C_Ep survivors 4E1Ep NA→A | 1E1Ep survived NA→A | 1E4Ep survived NA→A | Sleep ratio | C_Ep fall |",
             "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        v = r["verdicts"]
        na, a = r.get("4E1Ep_NA", {}), r.get("4E1Ep_A", {})

        def surv(c):
            x, y = r.get(f"{c}_NA"), r.get(f"{c}_A")
            return "–" if not x or not y else f"{x['survived']}/{x['n']} → {y['survived']}/{y['n']}"

        lines.append(
            f"| {r['variant']} | {_v(v.get('a'))} | {_v(v.get('b'))} | {_v(v.get('c'))} | {_v(v.get('d'))} | "
            f"{_v(v.get('e'))} | {surv('4E1Ep')} | {_f(na.get('sleep'))} → {_f(a.get('sleep'))} | "
            f"{_f(a.get('idle'))} | {_f(na.get('c_ep_survivors'), '{:.5f}')} → {_f(a.get('c_ep_survivors'), '{:.5f}')} | "
            f"{surv('1E1Ep')} | {surv('1E4Ep')} | {_f(r['effect_sizes'].get('sleep_ratio_4E1Ep'), '{:.2f}')} | "
            f"{_f(r['effect_sizes'].get('c_ep_relative_fall_4E1Ep'))} |")
    lines += ["", "Each variant's parameters, scorecard (claims.md) and records are in its folder. "
              "(e) is scored only for the variants with choice maps.", ""]
    lines += ["| variant | changes from the base |", "|---|---|"]
    lines += [f"| {r['variant']} | `{json.dumps(r['changes'], sort_keys=True)}` |" for r in rows]
    return "\n".join(lines) + "\n"

"""A study: several parameter sets (variants) run through the same experiment, side by side.

The plan (a YAML file; its format is in `scenarios.study`, the command line) names a base
parameter set, the variants as changes to it, and the experiment every variant runs. For
each variant, in ``OUT/<variant>/``: its complete ``parameters.yaml``; with
``calibrate_seeds``, the reference availabilities of that variant's own reference robot
written into it (`scenarios.procedures.calibration`); the fingerprinted, resumable sweep and
its report with the claims scorecard; the choice maps if asked. `render_summary` puts every
variant's verdicts and main figures side by side.
"""

from __future__ import annotations

import copy
import json
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

import yaml

from robot.scenario_files import load_scenario
from robot.strict_yaml import load as strict_load
from robot.strict_yaml import read_text
from selection import ParameterError, load_parameters
from selection.parameters import preset_names, resolve_parameter_set

from .. import CONDITIONS, MAX_SEEDS
from ..analysis import choice_maps, claim_stats, report
from ..analysis.records import planned_records
from ..core.checks import check_conditions, check_duration, check_integer, shorten
from ..core.errors import ConditionsError, InputError
from ..core.seeding import parse_seeds
from ..cycle.settings import resolve
from ..store.cache import read_cached
from ..store.files import write_text
from ..store.fingerprint import digest
from ..store.results import read_json_object, read_manifest
from . import calibration as calibration_protocol
from .choice import choice_grid
from .exposure import rho_for
from .sweep import condition_path, make_plan, run_settings, run_sweep

#: In each variant's folder: its row of the summary, and the fingerprint of what made it.
ROW = "row.json"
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
    """The plan file, checked whole (`check_plan`): one-line InputError naming the file and the key otherwise."""
    path = Path(path)
    try:
        data = strict_load(read_text(path))
    except FileNotFoundError:
        raise InputError(f"{path}: no such file") from None
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read the plan ({err.__class__.__name__})") from None
    return check_plan(data, lambda key: f"{path}: {key}" if key else str(path), path.parent)


def check_plan(data: Any, where: Callable[[str | None], str], folder: Path | None = None) -> dict:
    """A plan's data, every key checked (so that nothing fails once variants have run), with
    its defaults filled in: the conditions' own duration and selector, the base's file. A
    relative ``base:`` file is ``folder``'s (the plan's own folder; None: as given).

    ``where(key)`` is what a message about ``key`` begins with (``where(None)``: about the
    whole plan): the plan file and the key, or the flag a command line made the key from."""
    if not isinstance(data, dict):
        raise InputError(f"{where(None)}: the plan must be a mapping with keys {', '.join(PLAN_KEYS)}")
    unknown = [k for k in data if k not in PLAN_KEYS]
    if unknown:
        raise InputError(f"{where(None)}: unknown key {unknown[0]!r}; allowed: {', '.join(PLAN_KEYS)}")
    for key in ("base", "seeds", "variants"):
        if key not in data:
            raise InputError(f"{where(None)}: missing key {key!r}")
    variants = data["variants"]
    if not isinstance(variants, dict) or not variants:
        raise InputError(f"{where('variants')}: must map variant names to parameter changes")
    for name, changes in variants.items():
        if not isinstance(name, str) or not name.replace("-", "").replace("_", "").isalnum():
            raise InputError(f"{where('variants')}: {name!r} is not a name (letters, digits, - and _)")
        if changes is not None and not isinstance(changes, dict):
            raise InputError(f"{where(f'variants.{name}')}: must be a mapping of parameter changes")
    conditions = data.get("conditions", list(CONDITIONS))
    if not isinstance(conditions, list) or not conditions:
        raise InputError(f"{where('conditions')}: must be a list of conditions ({', '.join(CONDITIONS)})")
    check_conditions(conditions, where("conditions"))
    twice = next((c for i, c in enumerate(conditions) if c in conditions[:i]), None)
    if twice is not None:
        raise InputError(f"{where('conditions')}: {twice!r} is named twice; give each condition once")
    seeds = parse_seeds(seed_texts(data["seeds"], where("seeds")), where("seeds"))
    duration = check_duration(data.get("duration_s"), where("duration_s"))
    try:  # the conditions' own selector: and duration_s: unless the plan sets the duration
        selector, duration = run_settings({c: load_scenario(condition_path(c)) for c in conditions}, None, duration)
    except ConditionsError as err:
        hint = "; duration_s sets one for all" if err.setting == "duration_s" else ""
        raise InputError(f"{where('conditions')}: {err.detail}{hint}") from None
    calibrate = check_integer(data.get("calibrate_seeds", 0), where("calibrate_seeds"), 0, MAX_SEEDS)
    choice = data.get("choice", []) or []
    if not isinstance(choice, list) or any(not isinstance(c, str) or c not in variants for c in choice):
        raise InputError(f"{where('choice')}: must list variant names (of {', '.join(variants)})")
    note = data.get("note", "")
    if note is None:
        note = ""
    if not isinstance(note, str):
        raise InputError(f"{where('note')}: must be text (got {shorten(note)})")
    base = data["base"]
    if not isinstance(base, str) or not base:
        raise InputError(f"{where('base')}: must be a preset name or a parameter file (got {shorten(base)})")
    given = base
    if folder is not None and base not in preset_names() and not Path(base).is_absolute():
        base = str(Path(folder) / base)  # a file beside the plan, wherever the command is run from
    try:
        base = resolve_parameter_set(base)
    except ParameterError:
        looked = f" (looked for {shorten(base, 200)})" if base != given else ""
        raise InputError(
            f"{where('base')}: parameters {shorten(repr(given))}: neither a preset "
            f"({', '.join(preset_names())}) nor an existing .yaml file{looked}"
        ) from None
    variants = {name: changes or {} for name, changes in variants.items()}
    for name, changes in variants.items():  # every variant's parameters, before any runs
        try:
            variant_parameters(base, changes)
        except InputError as err:
            raise InputError(f"{where(f'variants.{name}')}: {err}") from None
    return {
        "base": base,
        "conditions": list(conditions),
        "seeds": seeds,
        "duration_s": duration,
        "selector": selector,
        "calibrate_seeds": calibrate,
        "choice": list(choice),
        "note": note,
        "variants": variants,
    }


def seed_texts(value: Any, flag: str) -> list[str]:
    """A plan's ``seeds:`` as `parse_seeds` takes them: a text (``1000-1009``, ``3,5,7``), one
    seed, or a YAML list of those (``[0, 1]``, ``[1000, 1003-1004]``)."""
    items = value if isinstance(value, list) else [value]
    for v in items:
        if isinstance(v, bool) or not isinstance(v, (int, str)):
            raise InputError(f"{flag}: {shorten(v)} is not a seed (a number >= 0) or a range FIRST-LAST")
    return [str(v) for v in items]


def variant_parameters(base: Path, changes: Mapping) -> dict:
    """The complete parameters of a variant: the packaged defaults, the base, the changes."""
    layered = deep_merge(read_yaml_mapping(base), changes)
    try:
        return load_parameters(overrides=layered).to_dict()
    except ParameterError as err:
        raise InputError(str(err).removeprefix("overrides: ")) from None


def read_yaml_mapping(path: Path) -> dict:
    try:
        data = strict_load(read_text(path)) or {}
    except (OSError, yaml.YAMLError, UnicodeDecodeError) as err:
        raise InputError(f"{path}: cannot read the parameters ({err.__class__.__name__})") from None
    return data if isinstance(data, dict) else {}


def write_parameters(path: Path, params: dict, header: str) -> None:
    """A variant's complete parameter file, replacing the old one only once it loads back
    (`scenarios.procedures.calibration.write_parameter_file`)."""
    body = yaml.safe_dump(params, sort_keys=False, default_flow_style=None, width=110)
    calibration_protocol.write_parameter_file(path, header + body, "the variant's parameters")


def variant_fingerprint(plan: dict, name: str) -> str:
    """Digest of everything that makes variant ``name``'s row of ``plan``: its complete
    parameters (not the base's name), every condition's settings (`scenarios.cycle.settings.Settings.content`, the
    project version included), the seeds, duration and selector, the calibration's seeds (and
    reference world) and whether it gets choice maps. A row is reused only under it."""

    def settings(condition: str) -> dict:
        cond = resolve(load_scenario(condition_path(condition)), None, plan["selector"], plan["duration_s"]).content()
        cond.pop("selection")  # the variant's own parameters enter below, complete
        return cond

    return digest(
        {
            "kind": "study row",
            "parameters": variant_parameters(plan["base"], plan["variants"][name]),
            "conditions": {c: settings(c) for c in plan["conditions"]},
            "seeds": plan["seeds"],
            "duration_s": plan["duration_s"],
            "selector": plan["selector"],
            "calibrate_seeds": plan["calibrate_seeds"],
            "reference": settings(calibration_protocol.REFERENCE) if plan["calibrate_seeds"] else None,
            "choice": name in plan["choice"],
        }
    )


def reused_row(folder: Path, fingerprint: str) -> dict | None:
    """The row a variant folder's ``row.json`` keeps, if it was made under ``fingerprint``
    (None otherwise: another plan's, or a folder from before rows were fingerprinted)."""
    data = read_cached(
        Path(folder) / ROW, fingerprint, lambda d: None if isinstance(d.get("row"), dict) else "not a study row"
    )
    return None if data is None else data["row"]


def check_variant_folder(folder: Path, plan: dict) -> None:
    """Refuse (InputError, one line) a variant folder whose sweep another plan made: other
    seeds, duration, selector or conditions than ``plan``'s. Checked for every variant to run
    before any runs (the sweep would refuse it only when its turn came; its parameters, which
    a calibration may yet change, are the sweep's to check)."""
    try:
        manifest = read_manifest(folder)
    except ValueError as err:
        raise InputError(str(err).split("; use --fresh")[0] + "; move the folder aside or use another --out") from None
    if manifest is None:
        return
    settings = manifest["settings"]
    theirs = {
        "seeds": settings.get("seeds"),
        "duration_s": settings.get("duration_s"),
        "selector": settings.get("selector"),
        "conditions": sorted(settings.get("conditions") or ()),
    }
    ours = {
        "seeds": plan["seeds"],
        "duration_s": plan["duration_s"],
        "selector": plan["selector"],
        "conditions": sorted(plan["conditions"]),
    }
    differ = [f"{key} {shorten(theirs[key])} -> {shorten(ours[key])}" for key in ours if theirs[key] != ours[key]]
    if differ:
        raise InputError(
            f"{folder}: holds the sweep of another plan ({'; '.join(differ)}); move the folder "
            "aside or use another --out"
        )


def run_variant(out: Path, name: str, plan: dict, workers: int | None, progress: bool, log=print) -> dict:
    """Parameters, calibration, sweep, report (and choice maps) of one variant; its summary,
    also kept in ``row.json`` under its `variant_fingerprint` for later summaries to reuse."""
    folder = out / name
    folder.mkdir(parents=True, exist_ok=True)
    params_path = folder / "parameters.yaml"
    changes = plan["variants"][name]
    params = variant_parameters(plan["base"], changes)
    header = (
        f"# Variant {name!r} of the study in {out}: the base {plan['base'].name} with the changes\n"
        f"#   {json.dumps(changes, sort_keys=True)}\n"
    )
    calibration = None
    if plan["calibrate_seeds"]:
        # measure the reference robot of these parameters (its a_ref are outputs, not inputs)
        write_parameters(params_path, params, header)
        calibration = calibration_protocol.measure(
            plan["calibrate_seeds"], plan["duration_s"], workers, parameters=str(params_path), selector=plan["selector"]
        )
        for key in calibration_protocol.REFERENCE_KEYS:  # as scenarios.calibrate --write writes them
            params["motivation"][key] = float(calibration_protocol.reference_text(calibration[key]))
        header += (
            f"# a_ref_E, a_ref_Ep measured by scenarios.calibrate on this variant's reference robot "
            f"({plan['calibrate_seeds']} seeds from {calibration_protocol.SEED_OFFSET}, {plan['duration_s']:g} s)\n"
        )
    write_parameters(params_path, params, header)
    the_plan = make_plan(plan["conditions"], plan["seeds"], plan["selector"], plan["duration_s"], str(params_path))
    log(f"[{name}] {len(the_plan.keys)} trials")
    counts = run_sweep(folder, the_plan, workers, progress=progress, command=["study", name])
    choice = []
    if name in plan["choice"]:
        for label in CHOICE_LABELS:
            choice.append(
                choice_grid(
                    folder / "choice",
                    label,
                    rho_for(label, str(params_path)),
                    choice_maps.EXPERIMENT_GRID["step"],
                    choice_maps.EXPERIMENT_GRID["seed"],
                    None,
                    choice_maps.EXPERIMENT_GRID["time_limit_s"],
                    workers=workers,
                    parameters=str(params_path),
                    experiment=choice_maps.choice_key(the_plan.settings),
                )
            )
    report.build_report(folder, echo=lambda *_: None)
    row = summarise_folder(folder, name, changes, calibration, counts)
    write_text(
        folder / ROW,
        json.dumps({"fingerprint": variant_fingerprint(plan, name), "row": row}, indent=1, default=str) + "\n",
    )
    return row


def summarise_folder(folder: Path, name: str, changes: Mapping, calibration=None, counts=None) -> dict:
    """`summarise_variant` of a variant folder's scorecard and planned records."""
    card = read_json_object(
        folder / "claims.json",
        "a claims scorecard",
        {"claims": list, "effect_sizes": dict},
        f"rebuild it: python -m scenarios.report {folder}",
    )
    return summarise_variant(name, changes, card, planned_records(folder)[1], calibration, counts or {})


def records_version(records: Sequence[Mapping]) -> str:
    """The project version(s) that made ``records`` ("0.3.0", or "0.2.0, 0.3.0" for a mixed folder)."""
    return ", ".join(sorted({str(r.get("version", "?")) for r in records})) or "?"


def with_versions(rows: Sequence[dict], out: Path) -> list[dict]:
    """``rows`` of a summary made before rows carried the version, each given its folder's."""
    return [
        row if row.get("version") else {**row, "version": records_version(planned_records(out / row["variant"])[1])}
        for row in rows
    ]


def summarise_variant(name: str, changes: Mapping, card: dict, records: Sequence[dict], calibration, counts) -> dict:
    """One row of the study's summary: verdicts, survival, Sleep and idle shares, C_Ep."""
    g = claim_stats.groups(records)
    row: dict[str, Any] = {
        "variant": name,
        "changes": changes,
        "verdicts": {c["id"]: c["pass"] for c in card["claims"]},
        "effect_sizes": {k: v["ours"] for k, v in card["effect_sizes"].items()},
        "calibration": None if calibration is None else {k: calibration[k] for k in ("a_ref_E", "a_ref_Ep", "periods")},
        "trials_run": counts.get("ran"),
        "wall_s": counts.get("wall_s"),
        "version": records_version(records),
    }
    for (condition, model), rs in sorted(g.items()):
        survivors = [r for r in rs if r["survived"]]
        row[f"{condition}_{model}"] = {
            "n": len(rs),
            "survived": len(survivors),
            "sleep": claim_stats.mean_share(rs, "Sleep"),
            "idle": claim_stats.mean_share(rs, "none"),
            "c_ep": sum(r["ep_consumption_rate"] for r in rs) / len(rs),
            "c_ep_survivors": (
                sum(r["ep_consumption_rate"] for r in survivors) / len(survivors) if survivors else None
            ),
        }
    return row


def _v(passed) -> str:
    return "–" if passed is None else "PASS" if passed else "fail"


def _f(x, fmt="{:.1%}") -> str:
    return "–" if x is None else fmt.format(x)


def render_summary(plan: dict, rows: Sequence[dict], left_out: Sequence[str] = ()) -> str:
    """The summary's Markdown; ``left_out``: variants whose folders hold rows this plan did not make."""
    seeds = plan["seeds"]
    made = records_version([{"version": v} for r in rows for v in str(r.get("version", "?")).split(", ")])
    lines = [
        f"# Study summary ({len(rows)} variants)",
        "",
        f"Made by project version {made} (the variants' records).",
        "",
        f"Base {plan['base'].name}; conditions {', '.join(plan['conditions'])}; seeds {seeds[0]}..{seeds[-1]} "
        f"({len(seeds)}); {plan['duration_s']:g} s per trial; a_ref re-measured per variant: "
        f"{'yes, ' + str(plan['calibrate_seeds']) + ' seeds' if plan['calibrate_seeds'] else 'no'}.",
        "",
        plan.get("note", "").strip(),
        "",
        "| variant | (a) | (b) | (c) | (d) | (e) | 4E1Ep survived NA→A | Sleep 4E1Ep NA→A | idle 4E1Ep A | "
        "C_Ep survivors 4E1Ep NA→A | 1E1Ep survived NA→A | 1E4Ep survived NA→A | Sleep ratio | C_Ep fall |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|",
    ]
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
            f"{_f(r['effect_sizes'].get('c_ep_relative_fall_4E1Ep'))} |"
        )
    lines += [
        "",
        "Each variant's parameters, scorecard (claims.md) and records are in its folder. "
        "(e) is scored only for the variants with choice maps.",
        "",
    ]
    if left_out:
        lines += [
            f"Not in this summary: {', '.join(left_out)}: their folders hold results of another plan (or "
            "of a run before study rows were fingerprinted); run them with --only to add them.",
            "",
        ]
    lines += ["| variant | changes from the base |", "|---|---|"]
    lines += [f"| {r['variant']} | `{json.dumps(r['changes'], sort_keys=True)}` |" for r in rows]
    return "\n".join(lines) + "\n"

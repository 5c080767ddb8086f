"""A study: several parameter sets (variants) run through the same experiment, side by side.

The plan (`scenarios.procedures.study_plan`) names a base parameter set, the variants as
changes to it, and the experiment every variant runs. For each variant, `run_variant` writes in
``OUT/<variant>/``: its complete ``parameters.yaml``; with ``calibrate_seeds``, the reference
availabilities of that variant's own reference robot written into it
(`scenarios.procedures.calibration`); the fingerprinted, resumable sweep and its report with
the claims scorecard; the choice maps if asked; its row of the summary (``row.json``, reused
under its `variant_fingerprint`). `scenarios.procedures.study_summary` puts every variant's
verdicts and main figures side by side.
"""

from __future__ import annotations

import json
from pathlib import Path

import yaml

from robot.scenario_files import load_scenario

from .. import CONDITIONS
from ..analysis import choice_maps, report
from ..core.checks import shorten
from ..core.errors import InputError
from ..cycle.settings import resolve
from ..store.cache import read_cached
from ..store.files import write_text
from ..store.fingerprint import digest
from ..store.result_files import read_manifest
from . import calibration as calibration_protocol
from .choice_grid import choice_grid
from .exposure import rho_for
from .study_plan import variant_parameters
from .study_summary import summarise_folder
from .sweep import run_sweep
from .sweep_plan import condition_path, make_plan

#: In each variant's folder: its row of the summary, and the fingerprint of what made it.
ROW = "row.json"
CHOICE_LABELS = ("rho0", *CONDITIONS)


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

"""What a finished trial leaves: its typed `scenarios.store.results.TrialResult`, made from the
trial's settings, its body, its agent and its recorder (`trial_result`), and the recording saved
beside it (`save_recording`; `RecordWriteError` when it cannot be written).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict
from typing import Any

import numpy as np

from robot.errors import quote
from selection.plugins import is_plugin, plugin_identity

from ..core.portable import numerics
from ..store.files import repository_name
from ..store.fingerprint import plain
from ..store.metrics import selection_stats
from ..store.recorder import Recorder
from ..store.results import TrialResult, effect_names, without_wall_fields
from ..store.trace import trace_of
from .arbitration import NONE


class RecordWriteError(OSError):
    """The trial ran but its recording could not be saved: ``result`` holds the summary
    and ``recording`` the arrays (as `scenarios.store.recorder.load_recording` returns them)."""

    def __init__(self, path, err: OSError, result: TrialResult, recording: dict[str, Any]):
        super().__init__(
            err.errno,
            f"cannot write the recording {quote(path, 200, plain=True)} ({quote(err.strerror or err, 80, plain=True)})",
        )
        self.path, self.result, self.recording = path, result, recording

    def __str__(self) -> str:
        return self.strerror


def trial_result(cfg, parts, final_pose, wall: float) -> TrialResult:
    """The result of the trial ``cfg`` (a `TrialConfig`) run with ``parts`` (its `TrialParts`),
    ending at ``final_pose`` after ``wall`` seconds of wall time."""
    params, selector, layout, duration, recorder = (
        parts.params,
        parts.selector,
        parts.layout,
        parts.duration,
        parts.recorder,
    )
    metabolism, motivation = parts.body.metabolism, parts.agent.motivation
    died = not metabolism.alive
    survival = metabolism.death_time if died else min(metabolism.time_s, duration)
    names = params.channels.names
    effect_keys = effect_names(names)
    n = recorder.n
    effects = recorder.effect[:n]
    counts = np.bincount(np.where(effects == NONE, len(names), effects), minlength=len(effect_keys))
    share = counts / max(1, n)
    a_E, a_Ep = motivation.availability
    settings = cfg.settings
    dt = settings.body.clocks.decision_dt
    parameters = {
        "selection": params.to_dict(),
        "behaviour": asdict(settings.behaviour),
        "body": plain(settings.body),
        "fixed_rho": (
            {n: float(v) for n, v in zip(names, params.channels.by_name(cfg.rho))} if cfg.rho is not None else None
        ),
    }
    if is_plugin(selector):  # which code made the decisions (only for plug-ins: built-in records keep their form)
        parameters["selector_identity"] = plugin_identity(selector)
    if settings.scenario.selectors:  # only when given, so that records without them keep their form
        parameters["selectors"] = _jsonable(dict(settings.scenario.selectors))
    stats = selection_stats(
        effects, recorder.efficiencies[:n], recorder.gpi[:n], params.channels.of_kind("consumptive"), dt
    )
    return TrialResult(
        scenario=settings.scenario.name,
        scenario_file=repository_name(settings.scenario.source),
        seed=cfg.seed,
        adaptive=cfg.adaptive,
        selector=selector,
        parameter_set=cfg.parameters,
        duration_s=duration,
        survived=not died,
        survival_time_s=survival,
        ep_consumed=metabolism.ep_consumed,
        ep_consumption_rate=metabolism.ep_consumed / survival if survival > 0 else 0.0,
        action_share={name: float(v) for name, v in zip(effect_keys, share)},
        cycles=n,
        period_counts=[list(c) for c in motivation.period_counts],  # sightings (E, Ep) per period
        period_awake_s=[round(t, 6) for t in motivation.period_awake_s],  # time not asleep per period
        final={
            "E": metabolism.E,
            "Ep": metabolism.Ep,
            "a_E": a_E,
            "a_Ep": a_Ep,
            "rho": dict(zip(names, map(float, motivation.rho))),
            "pose": list(final_pose),
        },
        layout={
            "resources": [{"type": r.type, "position": list(r.position)} for r in layout.resources],
            "robot": {"position": list(layout.robot_position), "yaw": layout.robot_yaw},
        },
        start=parts.start,
        disabled=list(cfg.disabled),
        parameters=parameters,
        selection_stats=stats,
        numerics=numerics(),
        trace=trace_of(recorder.arrays()),
        stall_share=(
            float(np.count_nonzero(recorder.stalled[:n])) / max(1, n) if "stalled" in recorder.names else None
        ),
        wall_time_s=wall,
        wall_rtf=(n * dt) / wall if wall > 0 else float("inf"),
    )


def save_recording(path, recorder: Recorder, result: TrialResult) -> None:
    """The recording of every cycle (``.npz``), with the result as its metadata; RecordWriteError
    (holding the result and the arrays) if it cannot be written."""
    meta = without_wall_fields(result.to_record())
    try:
        recorder.save(path, meta)
    except OSError as err:
        recording = {**recorder.arrays(), "actions": list(recorder.actions), "meta": json.loads(json.dumps(meta))}
        raise RecordWriteError(path, err, result, recording) from err


def _jsonable(value):
    if isinstance(value, Mapping):
        return {k: _jsonable(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [_jsonable(v) for v in value]
    return value

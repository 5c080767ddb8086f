"""The salience input forms s_i in [0, 1], by the name a channel table's ``input`` column gives.

Coninx, Guillot & Girard, Eq. 1 with g (their §2.1), and Girard et al. 2008, Appendix B:
salience_i = w_i · g(s_i, ρ_i) + c_i · FC_i. Each channel's s_i is one of these forms of the
percept, the channel's resource X and the salience parameters; the channel table
(`selection.channels`) says which. With seeX, onX in {0, 1} and the need of X:

    need_Ep = 1 − Ep                 (Ep is needed when it is low)
    need_E  = Ep · (1 − E)           (E is worth getting only when E is low and there is Ep to convert)

- ``need_wander``  need_X · (1 − seeX)                                  [ours]
- ``approach``     seeX · need_X · (1 − onX)                            [2008]
- ``reload``       onX · need_X                                         [2008]
- ``avoid``        (max(d − SFL, 0) + max(d − SFR, 0)) / (2d), d = avoid_distance_m   [2008 form]
- ``sleep``        ``sleep_input: thresholded``: max(E · Ep − θ, 0) / (1 − θ), θ = sleep_threshold  [2008 form]
                   ``sleep_input: product``: E · Ep                                               [option]
- ``constant``     the channel's ``value`` (2008's Wander: 0.38 at weight 1)                   [2008]

So in the paper's table: WanderEp = (1 − Ep)(1 − seeEp), ApproachEp = seeEp (1 − Ep)(1 − onEp),
ReloadEp = onEp (1 − Ep), WanderE = Ep (1 − E)(1 − seeE), ApproachE = seeE Ep (1 − E)(1 − onE),
ReloadE = onE Ep (1 − E).

Why the Wander split by need: 2008 had one Wander channel at a constant 380/1000. Here WanderX
is the search for resource X, so it carries the same need as ApproachX and ReloadX, and it
hands over to ApproachX as soon as X is in sight (1 − seeX). At full need each Wander channel
has 2008's constant weight; when both needs are met both Wander saliences vanish, which lets
Sleep (not Wander) win in a sated robot.

Floating point and speed: each form is an expression template; `compile_inputs` writes the
table's expressions into one function, once per parameter set, so that a cycle costs what the
hand-written tuple of the eight s_i cost, and each s_i is computed with the same operations in
the same order (a need is a product of parenthesised factors inlined as written, so
seeE · need_E · (1 − onE) is seeE * Ep * (1.0 - E) * (1.0 - onE), left to right, as before the
table; tests/test_golden.py checks every salience of every cycle). The generated code holds
only the templates below, resource types checked against `NEEDS` and float literals.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from robot.percept import NOT_SEEN

#: need_X per resource type, as a product of parenthesised factors of E and Ep (module
#: docstring); its order (E, Ep) is the order of every per-resource record
#: (`selection.channels.ChannelTable.resources`).
NEEDS: dict[str, str] = {
    "E": "Ep * (1.0 - E)",
    "Ep": "(1.0 - Ep)",
}


def _sleep(channel, params) -> str:
    return "E * Ep" if params.sleep_input == "product" else "max(E * Ep - theta, 0.0) / (1.0 - theta)"


#: Every input form by name: (template, needs a resource, takes a value). A template is a str
#: with {need}, {see}, {on} of the channel's resource, or a function (channel, params) -> str;
#: it may read E, Ep, sfl, sfr, d (avoid_distance_m) and theta (sleep_threshold).
INPUTS: dict[str, tuple] = {
    "need_wander": ("{need} * (1.0 - {see})", True, False),
    "approach": ("{see} * {need} * (1.0 - {on})", True, False),
    "reload": ("{on} * {need}", True, False),
    "avoid": ("(max(d - sfl, 0.0) + max(d - sfr, 0.0)) / (2.0 * d)", False, False),
    "sleep": (_sleep, False, False),
    "constant": (lambda channel, params: repr(float(channel.value)), False, True),
}


def expression(channel, params) -> str:
    """The Python expression of one channel's s_i for these salience parameters."""
    template, needs_resource, _ = INPUTS[channel.input]
    if callable(template):
        return template(channel, params)
    if not needs_resource:
        return template
    r = channel.resource
    return template.format(need=NEEDS[r], see=f"see_{r}", on=f"on_{r}")


def compile_inputs(channels, params) -> Callable:
    """``inputs(percept) -> np.ndarray``: the s_i of every channel of ``channels`` in channel order."""
    lines = [
        "def inputs(percept):",
        "    E = percept.E",
        "    Ep = percept.Ep",
        "    sfl = percept.sfl",
        "    sfr = percept.sfr",
        "    views = percept.views",
    ]
    for r in channels.resources:
        assert r in NEEDS and r.isidentifier()  # checked by the table's loader
        lines += [
            f"    view_{r} = views.get({r!r}, NOT_SEEN)",
            f"    see_{r} = float(view_{r}.seen)",
            f"    on_{r} = float(view_{r}.on)",
        ]
    lines.append("    return np.array((")
    lines += [f"        {expression(c, params)},  # {c.input}" for c in channels]
    lines.append("    ))")
    namespace = {"np": np, "NOT_SEEN": NOT_SEEN, "d": params.avoid_distance_m, "theta": params.sleep_threshold}
    exec("\n".join(lines), namespace)  # noqa: S102 - templates and checked names only (module docstring)
    inputs = namespace["inputs"]
    inputs.source = "\n".join(lines)
    return inputs

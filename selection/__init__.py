"""Action selection for the survival task; imports nothing from PyBullet.

The contracting basal ganglia model (CBG, Girard et al. 2008) and its baselines (GPR,
winner-take-all, the 2008 if-then-else rule), the transfer functions f and g(s, ρ), the
saliences and the adaptive motivation of Coninx, Guillot & Girard. Every per-channel array
follows the channel table (`selection.channels`: `DEFAULT_CHANNELS`, whose names are
`ACTIONS`, or a scenario's own, as ``params.channels`` says). One decision cycle of the robot loop::

    full, to_fc = compute_saliences(percept, motivation.rho, selector.feedback, params.saliences)
    decision = selector.decide(full, percept, fc_input=to_fc)
    motivation.observe(percept, dt=0.1)
"""

from importlib import import_module

#: Where each public name lives. Names are loaded on first use (PEP 562), so that importing
#: one light module (``selection.actions``, ``selection.parameters``) or ``selection`` itself
#: does not compile or load the numba kernels of the models.
_WHERE = {
    "ACTIONS": "actions",
    "Action": "actions",
    "DEFAULT_CHANNELS": "channels",
    "Channel": "channel_table",
    "ChannelTable": "channel_table",
    "channels_from_data": "channels",
    "load_channels": "channels",
    "CBG": "cbg",
    "CBG_CONFIGURATIONS": "cbg",
    "CBGParams": "cbg",
    "Decision": "decision",
    "Selector": "decision",
    "GPR": "gpr",
    "GPRParams": "gpr",
    "IfThenElse": "if_then_else",
    "IfThenElseParams": "if_then_else",
    "AdaptiveMotivation": "motivation",
    "MotivationParams": "motivation_params",
    "SelectionParameters": "parameters",
    "load_parameters": "parameters",
    "ParameterError": "params_io",
    "SELECTORS": "registry",
    "make_selector": "registry",
    "SalienceParams": "saliences",
    "compute_saliences": "saliences",
    "f": "transfer",
    "g": "transfer",
    "WTA": "winner_take_all",
}

__all__ = sorted(_WHERE)


def __getattr__(name: str):
    try:
        module = _WHERE[name]
    except KeyError:
        raise AttributeError(f"module 'selection' has no attribute {name!r}") from None
    value = getattr(import_module(f".{module}", __name__), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_WHERE))

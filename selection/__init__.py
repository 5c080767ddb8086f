"""Action selection for the survival task; imports nothing from PyBullet.

The contracting basal ganglia model (CBG, Girard et al. 2008) and its baselines (GPR,
winner-take-all, the 2008 if-then-else rule), the transfer functions f and g(s, ρ), the
saliences and the adaptive motivation of Coninx, Guillot & Girard. Every per-channel array
follows `ACTIONS`.
"""

from .actions import ACTIONS, Action
from .cbg import CBG, CBGParams
from .decision import Decision
from .gpr import GPR, GPRParams

__all__ = ["ACTIONS", "Action", "CBG", "CBGParams", "Decision", "GPR", "GPRParams"]

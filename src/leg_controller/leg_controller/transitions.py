"""Phase transition conditions (thesis Sec 4.4.3, and the Sec 5.2.3 variant).

The stance-exit rule is a strategy: ``load`` (f_n < chi^ + chi_mod, the thesis's
controller) or ``phase`` (phi > phi_cnd, the ablation of Sec 5.2.3).
"""
from __future__ import annotations

import math


def touchdown(f_n: float, phi: float, phi_aep: float) -> bool:
    """Swing -> stance: f_n > 0 and phi > phi^_AEP / 2."""
    return f_n > 0.0 and phi > 0.5 * phi_aep


def load_exit(f_n: float, phi: float, phi_aep: float, chi: float) -> bool:
    """Stance -> swing (load): f_n < chi and phi > phi^_AEP + pi/2."""
    return f_n < chi and phi > phi_aep + 0.5 * math.pi


def phase_exit(phi: float, phi_cnd: float) -> bool:
    """Stance -> swing (phase, Sec 5.2.3): phi > phi_cnd."""
    return phi > phi_cnd


STANCE_EXITS = ("load", "phase")

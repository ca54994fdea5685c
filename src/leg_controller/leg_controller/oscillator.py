"""Phase oscillator of a leg controller (thesis Sec 4.4.1-4.4.2, Eq 4.1-4.3, 4.7, Sec 4.4.5).

The phase runs in [0, phi_AEP) during swing and [phi_AEP, 2 pi) during stance; it is
*held* at the end of its phase (phi_dot = 0) until the sensory transition condition is
met, and reset at each transition, which makes the oscillator sensor-dependent.
"""
from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


def nominal_omega(T_sw: float, beta: float) -> float:
    """omega^ = 2 pi (1 - beta^) / T^_sw (Eq 4.1)."""
    return TWO_PI * (1.0 - beta) / T_sw


def phi_aep(beta: float) -> float:
    """phi^_AEP = 2 pi (1 - beta^); phi^_PEP = 0 (Eq 4.2)."""
    return TWO_PI * (1.0 - beta)


def remap_phase(stance: bool, phi: float, phi_aep_from: float, phi_aep_to: float) -> float:
    """A phase of an oscillator whose swing ends at ``phi_aep_from`` as the same phase (swing or stance) and the
    same fraction of it done for one whose swing ends at ``phi_aep_to`` (a swap between controllers with
    another split, e.g. a Tegotae controller's pi). Unchanged when the splits agree."""
    if phi_aep_from == phi_aep_to:
        return phi
    if stance:
        frac = (phi - phi_aep_from) / max(TWO_PI - phi_aep_from, 1e-9)
        return phi_aep_to + (TWO_PI - phi_aep_to) * min(max(frac, 0.0), 1.0 - 1e-9)
    return phi_aep_to * min(max(phi / max(phi_aep_from, 1e-9), 0.0), 1.0 - 1e-9)


class Oscillator:
    def __init__(self, T_sw: float, beta: float, stance: bool, phi: float):
        self.omega_hat = nominal_omega(T_sw, beta)
        self.phi_aep = phi_aep(beta)
        self.stance = stance
        self.phi = phi
        self.omega = self.omega_hat
        self.phi_dot = 0.0

    def retime(self, T_sw: float, beta: float):
        """New nominal timing (applied by the controller at a transition)."""
        self.omega_hat = nominal_omega(T_sw, beta)
        self.phi_aep = phi_aep(beta)

    def start_swing(self):
        """Stance -> swing: phi reset to phi^_PEP = 0 (Sec 4.4.2.1)."""
        self.stance = False
        self.phi = 0.0

    def start_stance(self):
        """Swing -> stance: phi reset to phi^_AEP (Sec 4.4.2.2)."""
        self.stance = True
        self.phi = self.phi_aep

    def advance(self, dt: float, omega_mod: float = 0.0) -> float:
        """Integrate phi over dt; returns phi_dot.

        Swing: omega = omega^ + omega_mod, held at phi^_AEP (Eq 4.3).
        Stance: omega = omega^, held at 2 pi (Eq 4.7).
        """
        if self.stance:
            self.omega, end = self.omega_hat, TWO_PI
        else:
            self.omega, end = self.omega_hat + omega_mod, self.phi_aep
        self.phi_dot = self.omega if self.phi < end else 0.0
        self.phi = min(self.phi + self.phi_dot * dt, end)
        return self.phi_dot

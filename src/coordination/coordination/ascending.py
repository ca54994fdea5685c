"""Ascending coordination of thesis Sec 5.3 (Eq 5.2-5.4, Table 5.1); no rclpy.

From each hind leg's phase it raises its ipsilateral foreleg's stance-exit threshold
(chi_mod, Eq 5.2-5.3), and at that foreleg's lift-off it sets the omega_mod of the swing
that follows from the load it lifted off with (Eq 5.4). omega_mod returns to zero at the
foreleg's touchdown.
"""
from __future__ import annotations

import math

PAIRS = (("HL", "FL"), ("HR", "FR"))   # hind leg -> ipsilateral foreleg


class AscendingCoordination:
    def __init__(self, T_sw: float = 0.15, beta: float = 0.75, chi_hat: float = 10.0, chi_ampl: float = 15.0,
                 lam: float = 1.0, phi_s_fraction: float = 0.55):
        self.phi_aep = 2.0 * math.pi * (1.0 - beta)             # Eq 4.2
        self.omega_hat = self.phi_aep / T_sw                     # Eq 4.1
        self.phi_s = phi_s_fraction * self.phi_aep               # Table 5.1: Phi_s = 0.55 phi^_AEP
        self.phi_e = self.phi_aep                                # Phi_e = phi^_AEP
        self.chi_hat, self.chi_ampl, self.lam = chi_hat, chi_ampl, lam
        self.omega_mod = {fore: 0.0 for _, fore in PAIRS}

    def chi_mod(self, phi_hind: float) -> float:
        """Eq 5.2-5.3: chi^Fx - chi^ as a function of phi^Hx."""
        if self.phi_s <= phi_hind <= self.phi_e:
            return (phi_hind - self.phi_s) / (self.phi_e - self.phi_s) * self.chi_ampl
        return 0.0

    def on_foreleg_liftoff(self, fore: str, f_n_lo: float) -> float:
        """Eq 5.4: omega_mod^Fx = lambda (f_n,LO - chi^) / chi_ampl * omega^."""
        self.omega_mod[fore] = self.lam * (f_n_lo - self.chi_hat) / self.chi_ampl * self.omega_hat
        return self.omega_mod[fore]

    def update(self, states: dict) -> dict:
        """states: leg -> object with stance, phi, liftoff, touchdown, f_n_lo (a phase state).

        Returns {leg: (omega_mod, chi_mod)} for the next control period; hind legs get (0, 0).
        """
        out = {hind: (0.0, 0.0) for hind, _ in PAIRS}
        for hind, fore in PAIRS:
            f = states[fore]
            if f.liftoff:
                self.on_foreleg_liftoff(fore, f.f_n_lo)
            elif f.touchdown:
                self.omega_mod[fore] = 0.0
            out[fore] = (self.omega_mod[fore], self.chi_mod(states[hind].phi))
        return out

"""Ascending coordination of thesis Sec 5.3 (Eq 5.2-5.4, Table 5.1); no rclpy.

From each hind leg's phase it raises its ipsilateral foreleg's stance-exit threshold
(chi_mod, Eq 5.2-5.3), and at that foreleg's lift-off it sets the omega_mod of the swing
that follows from the load it lifted off with (Eq 5.4). omega_mod returns to zero at the
foreleg's touchdown.

The legs' nominal values (phi^_AEP of the hind leg, chi^ and omega^ of the foreleg) are
read from their phase states at every period, not copied at start-up: a live parameter
change of a leg controller reaches Eq 5.2-5.4 in the period it takes effect.
"""
from __future__ import annotations

PAIRS = (("HL", "FL"), ("HR", "FR"))   # hind leg -> ipsilateral foreleg
FORELEGS = tuple(fore for _, fore in PAIRS)


class AscendingCoordination:
    def __init__(self, chi_ampl: float = 15.0, lam: float = 1.0, phi_s_fraction: float = 0.55):
        self.chi_ampl, self.lam, self.phi_s_fraction = chi_ampl, lam, phi_s_fraction   # Table 5.1
        self.omega_mod = {fore: 0.0 for fore in FORELEGS}

    def chi_mod(self, phi_hind: float, phi_aep_hind: float) -> float:
        """Eq 5.2-5.3: chi^Fx - chi^ as a function of phi^Hx; Phi_s = 0.55 phi^_AEP, Phi_e = phi^_AEP."""
        phi_s, phi_e = self.phi_s_fraction * phi_aep_hind, phi_aep_hind
        if phi_s <= phi_hind <= phi_e:
            return (phi_hind - phi_s) / (phi_e - phi_s) * self.chi_ampl
        return 0.0

    def on_foreleg_liftoff(self, fore: str, f_n_lo: float, chi_hat: float, omega_hat: float) -> float:
        """Eq 5.4: omega_mod^Fx = lambda (f_n,LO - chi^) / chi_ampl * omega^."""
        self.omega_mod[fore] = self.lam * (f_n_lo - chi_hat) / self.chi_ampl * omega_hat
        return self.omega_mod[fore]

    def update(self, states: dict) -> dict:
        """states: leg -> a phase state (attributes as interface.PHASE_STATE_FIELDS: stance, phi,
        liftoff, touchdown, f_n_lo, chi_hat, omega_hat, phi_aep).

        Returns {leg: (omega_mod, chi_mod)} for the next control period; hind legs get (0, 0).
        """
        out = {hind: (0.0, 0.0) for hind, _ in PAIRS}
        for hind, fore in PAIRS:
            f, h = states[fore], states[hind]
            if f.liftoff:
                self.on_foreleg_liftoff(fore, f.f_n_lo, f.chi_hat, f.omega_hat)
            elif f.touchdown:
                self.omega_mod[fore] = 0.0
            out[fore] = (self.omega_mod[fore], self.chi_mod(h.phi, h.phi_aep))
        return out

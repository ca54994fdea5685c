"""Stance foot trajectory (thesis App. C.2, Eq C.19-C.34; errata of docs/thesis.md applied).

The foot is moved by integrating nu(phi~) * omega from the touchdown position r_TD:
nu_x ramps up to -b_x (so v_x reaches Eq 4.11), nu_y recovers the height difference
to H^ with a fast-then-decaying profile. Coordinates: hip frame, x forward, y down.
"""
from __future__ import annotations

import math

AFTER_PEP = ("continue", "hold")


class StanceTrajectory:
    def __init__(self, r_td, phi_aep: float, L_str: float, H: float,
                 a_td: float = 0.1, a_m: float = 0.2, a_d: float = 0.7, kappa: float = 0.01, phi_t0: float = 0.0,
                 after_pep: str = "continue"):
        """phi_t0 > 0 starts the profile part-way (a controller taking over mid-stance): r_td is
        then the position at phi~ = phi_t0 and the rest of the nu_y profile recovers H^ from it.
        after_pep: what the foot does once phi is held at 2 pi (Eq 4.7) and the leg still bears its load:
        'continue' integrates nu * omega as C.30/C.34 are written (it keeps v^_PEP backward), 'hold' reads
        Eq 4.8's r_st(phi) literally (r_st(2 pi) = r^_PEP: it stops there). The thesis has both."""
        if after_pep not in AFTER_PEP:
            raise ValueError(f"after_pep {after_pep!r} is not one of {', '.join(AFTER_PEP)}")
        self.hold = after_pep == "hold"
        self.r = [float(r_td[0]), float(r_td[1])]
        self.phi_aep = phi_aep
        st = 2.0 * math.pi - phi_aep                                      # C.20
        self.phi_st = st
        self.b_x = L_str / st
        self.phi_td = a_td * st                                           # C.24
        # C.28: phase where r_st,x = 0 (the foot passes under the hip); 0 if it landed behind
        rx = max(self.r[0], 0.0)
        if 2.0 * rx > self.b_x * self.phi_td:
            phi_n = (2.0 * rx + self.b_x * self.phi_td) / (2.0 * self.b_x)
        else:
            phi_n = math.sqrt(2.0 * self.phi_td * rx / self.b_x)
        self.phi_m = min(a_m * phi_n, st)                                 # C.25
        self.phi_d = min(max(a_d * phi_n, self.phi_m), st)                # C.26
        self.log_kappa = math.log(kappa)                                  # natural log (docs/thesis.md, errata)
        dy = H - self.r[1]                                                # C.31
        # C.32 is dy / integral of the nu_y shape; computed from the (clipped) breakpoints so the
        # profile integrates exactly to dy even when phi_n is outside its nominal range.
        k = (kappa - 1.0) / self.log_kappa                                # 0.215 for kappa = 0.01
        area = 0.5 * self.phi_m + (self.phi_d - self.phi_m) + k * (st - self.phi_d)
        if phi_t0 > 0.0:   # what is left of the profile after phi_t0 (numerically; take-over only)
            self.b_y = 1.0
            grid = [phi_t0 + (st - phi_t0) * (i + 0.5) / 2000 for i in range(2000)]
            area = sum(self.nu(p)[1] for p in grid) * (st - phi_t0) / 2000 if phi_t0 < st else 0.0
        self.b_y = dy / area if area > 0 else 0.0

    def nu(self, phi_t: float):
        """d r_st / d phi at phi~ = phi - phi^_AEP (C.29, C.33)."""
        if phi_t < self.phi_td:
            nx = -phi_t * self.b_x / self.phi_td
        else:
            nx = -self.b_x
        if phi_t < self.phi_m:
            ny = phi_t * self.b_y / self.phi_m
        elif phi_t < self.phi_d:
            ny = self.b_y
        elif phi_t < self.phi_st:
            ny = self.b_y * math.exp(self.log_kappa * (phi_t - self.phi_d) / (self.phi_st - self.phi_d))
        else:
            ny = 0.0
        return nx, ny

    def sample(self, phi: float, omega: float, dt: float):
        """Position and velocity at phase phi; then integrates nu * omega over dt (C.30, C.34).

        omega, not phi_dot: once phi is held at 2 pi the foot keeps its backward speed
        (Eq 4.11) while the leg waits to unload (docs/thesis.md, errata), unless after_pep is 'hold'.
        """
        if self.hold and phi - self.phi_aep >= self.phi_st:
            omega = 0.0                                                   # Eq 4.8: r_st(2 pi) = r^_PEP
        nx, ny = self.nu(phi - self.phi_aep)
        r = (self.r[0], self.r[1])
        v = (nx * omega, ny * omega)
        self.r[0] += v[0] * dt
        self.r[1] += v[1] * dt
        return r, v

"""Swing foot trajectory (thesis App. C.1, Eq C.1-C.18; errata of docs/thesis.md applied).

A cycloid from the lift-off position r_LO to the AEP, plus a term that carries the
lift-off velocity v_LO and vanishes by phi_1 = a_1 phi^_AEP, plus a toe-clearance
bump of height h_tc. Coordinates: hip frame, x forward, y down.
"""
from __future__ import annotations

import math


def c_x(xi: float) -> float:
    """C.7"""
    return xi - math.sin(2.0 * math.pi * xi) / (2.0 * math.pi)


def c_y(xi: float) -> float:
    """C.8"""
    return 1.0 - math.cos(2.0 * math.pi * xi)


class SwingTrajectory:
    def __init__(self, r_lo, v_lo, r_aep, phi_aep: float, a1: float = 0.25, h_tc: float = 0.02):
        self.r_lo = (float(r_lo[0]), float(r_lo[1]))
        self.v_lo = (float(v_lo[0]), float(v_lo[1]))
        self.delta = (r_aep[0] - self.r_lo[0], r_aep[1] - self.r_lo[1])   # C.4, C.5
        self.phi_aep = phi_aep
        self.phi_1 = a1 * phi_aep                                          # C.6 (errata)
        self.h_tc = h_tc
        self.p = [0.0, 0.0]                                                # C.10, C.15

    def sample(self, phi: float, phi_dot: float, dt: float):
        """Position and velocity at phase phi; then integrates p over the next dt."""
        decay = max((self.phi_1 - phi) / self.phi_1, 0.0)                  # C.9, C.14 (errata)
        pdx, pdy = decay * self.v_lo[0], decay * self.v_lo[1]
        tau = phi / self.phi_aep                                           # C.2
        tau_dot = phi_dot / self.phi_aep                                   # C.3
        qx = self.delta[0] - self.p[0]                                     # C.11
        qy = self.delta[1] - self.p[1]                                     # C.16
        cx, cy = c_x(tau), c_y(tau)
        r = (self.r_lo[0] + qx * cx + self.p[0],                           # C.12
             self.r_lo[1] - 0.5 * self.h_tc * cy + qy * cx + self.p[1])    # C.17 (errata)
        v = (qx * tau_dot * cy + pdx * (1.0 - cx),                         # C.13
             -math.pi * self.h_tc * tau_dot * math.sin(2.0 * math.pi * tau)
             + qy * tau_dot * cy + pdy * (1.0 - cx))                       # C.18
        self.p[0] += pdx * dt
        self.p[1] += pdy * dt
        return r, v

"""The Tegotae phase rule (Owaki et al., J R Soc Interface 10: 20120669, 2013, Eq. 2.1; Owaki & Ishiguro,
Sci Rep 7: 277, 2017, Eq. 1):

    d phi_i / dt = omega - sigma N_i cos(phi_i)

phi_i in [0, 2 pi): swing for sin(phi_i) > 0 (0 < phi < pi), stance for sin(phi_i) < 0 (pi < phi < 2 pi);
N_i the ground reaction force on foot i (N), sigma (rad / (N s)) the strength of the local feedback. While a
foot is loaded late in stance and early in swing (cos phi > 0) its phase slows, so a leg keeps supporting the
body until the load has moved to the others; early in stance (cos phi < 0) the load speeds it on. No
term couples the legs: coordination can only come through the body (the papers' "physical communication").
"""
from __future__ import annotations

import math

TWO_PI = 2.0 * math.pi


def phase_rate(omega: float, sigma: float, N: float, phi: float) -> float:
    """d phi / dt of Eq. 1 (rad/s)."""
    return omega - sigma * N * math.cos(phi)


def is_stance(phi: float) -> bool:
    """The papers' stance half of the cycle: sin(phi) < 0, i.e. pi <= phi < 2 pi."""
    return phi >= math.pi


def advance(phi: float, rate: float, dt: float) -> float:
    """phi after dt at ``rate`` (explicit Euler, the control period; wrapped into [0, 2 pi))."""
    return (phi + rate * dt) % TWO_PI

"""The foot's target from the phase (Owaki et al. 2013 Eq. 2.2-2.3; Owaki & Ishiguro 2017 Eq. 2-3).

The papers drive a leg's angle and length: theta_i = -C_1 cos(phi_i) (protraction to the front in swing,
retraction in stance), and a length shortened by C_2 sin(phi_i) in swing and lengthened by C_3 |sin(phi_i)| in
stance. Our legs have three segments, so the same motion is written as a foot point r = (x, y) in the leg's
sagittal plane (x forward, y down from the hip, as App. C) and handed to the thesis's App. C.3 inverse
kinematics:

    x = -(L_str / 2) cos(phi)
    y = H - h_sw sin(phi)            swing  (0 <= phi < pi):  lifted by up to h_sw      (C_2)
    y = H + h_st |sin(phi)|          stance (pi <= phi < 2 pi): pressed down by up to h_st (C_3)

L_str / 2 plays C_1 (the foot's fore-aft amplitude). The velocity is dr/dphi times the phase rate.
"""
from __future__ import annotations

import math


def foot_target(phi: float, phi_dot: float, L_str: float, H: float, h_sw: float, h_st: float):
    """(r, v): the foot's target point (m) and velocity (m/s) at phase phi moving at phi_dot."""
    c, s = math.cos(phi), math.sin(phi)
    x, dx = -0.5 * L_str * c, 0.5 * L_str * s
    if s >= 0.0 and phi < math.pi:
        y, dy = H - h_sw * s, -h_sw * c
    else:
        y, dy = H - h_st * s, -h_st * c         # s < 0: H + h_st |sin|
    return (x, y), (dx * phi_dot, dy * phi_dot)

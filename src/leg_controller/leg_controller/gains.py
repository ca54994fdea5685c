"""PD gains per phase and joint (thesis Table 4.3), scaled by c (Eq 4.17-4.18)."""
from __future__ import annotations

import math


def stance_gains(kp_ref, kd_ref, c: float):
    """K_P,j = c K_P,j^ref and K_D,j = sqrt(c) K_D,j^ref for the knee and ankle (Eq 4.17, 4.18).

    The hip keeps its reference gains. kp_ref / kd_ref: (hip, knee, ankle).
    """
    s = math.sqrt(c)
    return (kp_ref[0], c * kp_ref[1], c * kp_ref[2]), (kd_ref[0], s * kd_ref[1], s * kd_ref[2])

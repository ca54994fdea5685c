"""Inverse and forward kinematics of the tri-segmented leg (thesis App. C.3, Fig C.2).

Coordinates are in the trunk-fixed frame centred at the hip (Sec 4.4.2): x forward,
y pointing *down*. The IK uses the constraint theta_2 = theta_3 (knee = ankle), which
keeps the foot parallel to the thigh. Angle convention (see quadruped_description.model):
theta_1 is the thigh's direction from straight down (forward positive), theta_2 and
theta_3 the interior knee and ankle angles (pi = straight).

The knee's bend direction is not in the text (Fig C.2 draws it): C.39 as implemented puts the knee
in front of the hip-foot line (``knee="forward"``, theta_2 < pi), as a cat's hind leg. Its mirror image
(``"backward"``, theta_2 > pi, as an elbow) reaches the same foot point; the model's ``knee`` choice
(quadruped_description.model) gives the joint limits that allow it.
"""
from __future__ import annotations

import math

from .model import KNEES, LEG_LENGTHS  # LEG_LENGTHS: l1, l2, l3, thigh, shank, foot (Table 4.2)

_REACH = (LEG_LENGTHS[0] + LEG_LENGTHS[2] - LEG_LENGTHS[1] + 1e-4, sum(LEG_LENGTHS) - 1e-4)


def reachable(r):
    """Project a foot target onto the leg's workspace (the IK is undefined outside it)."""
    L = math.hypot(r[0], r[1])
    if _REACH[0] <= L <= _REACH[1]:
        return r
    s = min(max(L, _REACH[0]), _REACH[1]) / max(L, 1e-9)
    return (r[0] * s, r[1] * s)


def inverse(r, v, lengths=LEG_LENGTHS, knee="forward"):
    """Joint angles and speeds (theta, theta_dot) for foot position r and velocity v.

    Eq C.35-C.44 (C.41 with the sign corrected: L_dot = (r_x v_x + r_y v_y) / L); ``knee="backward"``
    is their mirror image about the hip's vertical: the forward solution for (-r_x, r_y), (-v_x, v_y),
    with every segment's direction negated (theta_1 -> -theta_1, theta_2,3 -> 2 pi - theta_2,3).
    Raises ValueError when the point is out of reach.
    """
    if knee == "backward":
        (t1, t2, _), (d1, d2, _) = inverse((-r[0], r[1]), (-v[0], v[1]), lengths)
        return (-t1, 2 * math.pi - t2, 2 * math.pi - t2), (-d1, -d2, -d2)
    if knee != "forward":
        raise ValueError(f"knee {knee!r}: expected one of {', '.join(KNEES)}")
    l1, l2, l3 = lengths
    a = l1 + l3
    rx, ry = float(r[0]), float(r[1])
    vx, vy = float(v[0]), float(v[1])
    alpha = math.atan2(rx, ry)                                   # C.35
    L2sum = rx * rx + ry * ry
    L = math.sqrt(L2sum)                                         # C.36
    cos_t2 = (a * a + l2 * l2 - L2sum) / (2.0 * l2 * a)          # C.37
    if not -1.0 <= cos_t2 <= 1.0:
        raise ValueError(f"foot position ({rx:.4f}, {ry:.4f}) m is out of the leg's reach")
    t2 = math.acos(cos_t2)
    s2 = math.sin(t2)
    rho = math.atan2(a * s2, l2 - a * cos_t2)                    # C.38
    t1 = math.pi + alpha - t2 - rho                              # C.39
    alpha_dot = (vx * ry - vy * rx) / L2sum                      # C.40
    L_dot = (rx * vx + ry * vy) / L                              # C.41 (errata)
    t2_dot = L * L_dot / (l2 * a * s2) if s2 > 1e-9 else 0.0     # C.42
    rho_dot = a * (l2 * cos_t2 - a) * t2_dot / (l2 * l2 + a * a - 2 * l2 * a * cos_t2)  # C.43
    t1_dot = alpha_dot - t2_dot - rho_dot                        # C.44
    return (t1, t2, t2), (t1_dot, t2_dot, t2_dot)


def forward(theta, lengths=LEG_LENGTHS):
    """Foot tip position (x forward, y down) from the joint angles (any theta_2, theta_3)."""
    l1, l2, l3 = lengths
    t1, t2, t3 = theta
    psi1 = t1                    # thigh direction from straight down
    psi2 = t1 + t2 - math.pi     # shank
    psi3 = t1 + t2 - t3          # foot (parallel to the thigh when t2 == t3)
    x = l1 * math.sin(psi1) + l2 * math.sin(psi2) + l3 * math.sin(psi3)
    y = l1 * math.cos(psi1) + l2 * math.cos(psi2) + l3 * math.cos(psi3)
    return (x, y)

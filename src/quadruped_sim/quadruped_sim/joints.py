"""App. E.2's soft joints: Webots' world ERP and CFM soften every joint's constraint rows, not only the
contacts (no rclpy).

App. E.2: "the computation of the constraining forces associated to predefined constraints or collisions
involves two parameters: the Error Reduction Parameter (ERP) and the Constraint Force Mixing (CFM) ... ERP and
CFM were set to achieve k_p = 3.0e4 N/m and k_d = 2.0e3 N s/m". In the Webots of 2009 ERP and CFM were world
settings, and ODE applies the world's values to the rows of every joint: each hinge's three translational rows
(its anchor) were a spring-damper of that k_p and k_d, in series with the foot's contact.

What PyBullet can solve here, and why this module does what it does (measured, docs/deviations.md "Soft
joints"): its multibody joints are exact and their solver rows take no CFM; an explicit spring-damper at each
joint diverges at h_p = 0.5 ms (a hinge whose rotation is free to the explicit PD law of Eq 4.12 leaves only a
few grams of effective mass to a translational row: k_d h_p / m >> 2), and still at h_p = 2e-5 s. What the
solver does treat as ODE does, implicitly through ERP and CFM, is the contact. So ``erp_cfm`` puts the joints'
translational rows in series with the contact along its normal, where a foot's load goes:

* n Kelvin-Voigt elements (k_j, d_j) in series with the contact (k_c, d_c), massless between them, are exactly
  one Kelvin-Voigt element when every element has the same time constant d/k (App. E.2's do: 2e3 / 3e4 s):
  1/k = 1/k_c + n/k_j and 1/d = 1/d_c + n/d_j (:func:`series`);
* a translation at any joint moves every link below it by the same amount, so n rows add up wherever they sit
  on the leg; what this leaves out is measured in docs/deviations.md: each joint carries the foot's force less
  the weight of the links below it (with the hinges in series, a stance foot sags 7.2 N / k_j = 0.24 mm more
  than ODE's joints would), the rows across the normal (tangential), and the angular rows (3e4 N m/rad).
"""
from __future__ import annotations

JOINT_MODELS = {
    "rigid": "PyBullet's exact joints; only the foot contact is soft (k_c, d_c)",
    "erp_cfm": "App. E.2's world ERP/CFM on the joints too: joints_in_series translational rows (k_j, d_j) in "
               "series with each foot's contact along its normal",
}


def series(*elements) -> tuple[float, float]:
    """(k, d) of Kelvin-Voigt elements (k_i, d_i) in series: 1/k = sum 1/k_i, 1/d = sum 1/d_i (exact where every
    d_i / k_i is the same; App. E.2's values are)."""
    return 1.0 / sum(1.0 / k for k, _ in elements), 1.0 / sum(1.0 / d for _, d in elements)


def foot_contact(cfg) -> tuple[float, float]:
    """The (stiffness N/m, damping N s/m) of each foot's contact for a WorldConfig ``cfg``."""
    contact = (cfg.contact_stiffness, cfg.contact_damping)
    if cfg.joints == "rigid":
        return contact
    return series(contact, *[(cfg.joint_stiffness, cfg.joint_damping)] * cfg.joints_in_series)


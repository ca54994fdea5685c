"""The leg controller's parameters: declared once here, with ranges and descriptions.

Defaults are Table 4.3 of the thesis for a hind leg; ``config/ref.yaml`` sets the four
legs (the forelegs differ only by dy_aep = 0.01 m). The node declares exactly these as
ROS parameters; the in-process runner and the config loader validate against them.
"""
from __future__ import annotations

import math

from quadruped_description.model import KNEES, STANCE_KD, STANCE_KP
from quadruped_runtime.controllers import NODE_PARAMETERS
from quadruped_runtime.parameters import Param, parameter_set, validate_values

from .stance import AFTER_PEP
from .transitions import STANCE_EXITS


# Table 4.3's PD gains per phase (Eq 4.12; the thesis controller scales the stance knee/ankle ones by c, Eq 4.17-4.18)
GAIN_PARAMETERS = (
    Param("kp_stance", list(STANCE_KP), "stance K_P hip, knee, ankle (N m/rad), Table 4.3", 0.0, 1000.0, length=3),
    Param("kd_stance", list(STANCE_KD), "stance K_D hip, knee, ankle (N m s/rad), Table 4.3", 0.0, 20.0, length=3),
    Param("kp_swing", [20.0, 10.0, 5.0], "swing K_P hip, knee, ankle (N m/rad), Table 4.3", 0.0, 1000.0, length=3),
    Param("kd_swing", [0.40, 0.28, 0.20], "swing K_D hip, knee, ankle (N m s/rad), Table 4.3", 0.0, 20.0, length=3),
)

PARAMETERS = NODE_PARAMETERS + (
    Param("T_sw", 0.15, "nominal swing duration T^_sw (s), Eq 4.1", 0.0, 2.0, open_lo=True),
    Param("beta", 0.75, "nominal duty ratio beta^, Eq 4.1-4.2, 4.11; strictly inside (0, 1)", 0.0, 0.99, open_lo=True),
    Param("H", 0.18, "nominal body height H^ (m): hip to foot-sensor centre, Eq 4.6, 4.10", 0.10, 0.24),
    Param("L_str", 0.10, "nominal stride length L^_str (m), Eq 4.5, 4.9, 4.11", 0.0, 0.20),
    Param("dy_aep", 0.0, "AEP vertical offset Delta y_AEP (m), Eq 4.6 (Table 4.3: 0 hind, 0.01 fore)", -0.05, 0.05),
    Param("chi", 10.0, "stance-exit force threshold chi^ (N), Sec 4.4.3", 0.0, 100.0),
    *GAIN_PARAMETERS,
    Param("c", 1.0, "knee/ankle stance stiffness coefficient c, Eq 4.17-4.18", 0.05, 10.0),
    Param("a1", 0.25, "vanishing rate a_1 of the lift-off speed in swing, App. C.1", 0.01, 1.0),
    Param("h_tc", 0.02, "toe clearance h_tc (m), App. C.1", 0.0, 0.08),
    Param("a_td", 0.1, "stance profile a_td, App. C.2", 0.01, 1.0),
    Param("a_m", 0.2, "stance profile a_m, App. C.2", 0.01, 1.0),
    Param("a_d", 0.7, "stance profile a_d, App. C.2", 0.01, 1.0),
    Param("kappa", 0.01, "stance profile decay kappa, App. C.2", 1e-4, 0.99),
    Param("after_pep", "continue", "the stance foot once phi is held at 2 pi (Eq 4.7): 'continue' at v^_PEP as C.30 "
          "integrates nu * omega, or 'hold' at r^_PEP as Eq 4.8's r_st(2 pi) reads", choices=AFTER_PEP),
    Param("knee", "forward", "the knee's bend direction, App. C.3's IK branch: 'forward' (C.39 as implemented) or "
          "'backward' (its mirror image); must be the model's (model.knee)", choices=KNEES, read_only=True),
    Param("stance_exit", "load", "stance-exit rule: 'load' (f_n < chi, Sec 4.4.3) or 'phase' (phi > phi_cnd, Sec 5.2.3)",
          choices=STANCE_EXITS),
    Param("phi_cnd", 4.40, "phase of the 'phase' stance exit (rad); default: the transition phase measured "
          "in the unperturbed reference walk", 0.0, 2 * math.pi),
)
DEFAULTS = {p.name: p.default for p in PARAMETERS}
LegParams = parameter_set("LegParams", PARAMETERS, "leg controller parameters")   # what the core reads: p.T_sw


def validate(values: dict, source: str = "leg controller parameters") -> dict:
    """Defaults completed by ``values``; ValueError naming ``source`` and the bad key."""
    return validate_values(PARAMETERS, values, source)

"""The Tegotae leg controller's parameters: declared once here, with ranges and descriptions.

config/tegotae.yaml sets them for the four legs. Values the papers do not give for this model (it is
the thesis's, not their robot) were chosen once and kept fixed; docs/tegotae.md says how.
"""
from __future__ import annotations

from quadruped_description.model import LEGS, STANCE_KD, STANCE_KP
from quadruped_runtime.parameters import Param, validate_values

PARAMETERS = (
    Param("leg", "HL", "which leg this controller drives (fixed for the node's life)", choices=LEGS,
          read_only=True),
    Param("autostart", True, "activate at start-up (lifecycle); false: configure only and wait, inactive but "
          "following the leg's state, for a swap (quadruped swap) to bring it in", read_only=True),
    Param("wait_for_modulation", False, "lock-step with a node publishing /<LEG>/modulation (as the thesis "
          "controller); its omega_mod adds to d phi/dt, chi_mod is unused", read_only=True),
    Param("omega", 30.0, "intrinsic angular frequency omega of the phase (rad/s), the Tegotae rule", 0.0, 100.0,
          open_lo=True),
    Param("sigma", 0.5, "strength sigma of the local load feedback (rad / (N s)), the Tegotae rule", 0.0, 10.0),
    Param("L_str", 0.04, "fore-aft amplitude of the foot: x = -(L_str/2) cos phi (m); the papers' C_1", 0.0, 0.20),
    Param("H", 0.18, "nominal height of the foot below the hip, y (m) (App. D's H^)", 0.10, 0.24),
    Param("h_sw", 0.02, "swing lift: y = H - h_sw sin phi (m); the papers' C_2", 0.0, 0.08),
    Param("h_st", 0.0, "stance push: y = H + h_st |sin phi| (m); the papers' C_3", 0.0, 0.04),
    Param("kp_stance", list(STANCE_KP), "stance-half K_P hip, knee, ankle (N m/rad), Table 4.3's", 0.0, 1000.0,
          length=3),
    Param("kd_stance", list(STANCE_KD), "stance-half K_D hip, knee, ankle (N m s/rad), Table 4.3's", 0.0, 20.0,
          length=3),
    Param("kp_swing", [20.0, 10.0, 5.0], "swing-half K_P hip, knee, ankle (N m/rad), Table 4.3's", 0.0, 1000.0,
          length=3),
    Param("kd_swing", [0.40, 0.28, 0.20], "swing-half K_D hip, knee, ankle (N m s/rad), Table 4.3's", 0.0, 20.0,
          length=3),
    Param("take_over_blend", 0.1, "on a take-over, the seconds over which the foot target moves from the last "
          "command to the Tegotae target (bumpless)", 0.0, 2.0),
)
BY_NAME = {p.name: p for p in PARAMETERS}
DEFAULTS = {p.name: p.default for p in PARAMETERS}


def validate(values: dict, source: str = "tegotae controller parameters") -> dict:
    """Defaults completed by ``values``; ValueError naming ``source`` and the bad key."""
    return validate_values(PARAMETERS, values, source)

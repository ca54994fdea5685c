"""The Tegotae leg controller's parameters: declared once here, with ranges and descriptions.

config/tegotae.yaml sets them for the four legs. Values the papers do not give for this model (it is
the thesis's, not their robot) were chosen once and kept fixed; docs/tegotae.md says how.
"""
from __future__ import annotations

from leg_controller.params import GAIN_PARAMETERS
from quadruped_runtime.controllers import NODE_PARAMETERS
from quadruped_runtime.parameters import Param, parameter_set, validate_values

# the leg-controller node's own parameters (leg, autostart, wait_for_modulation: an omega_mod adds to d phi/dt,
# a chi_mod is unused) and Table 4.3's gains, applied per half-cycle; then the Tegotae rule and the foot's path
PARAMETERS = NODE_PARAMETERS + (
    Param("omega", 30.0, "intrinsic angular frequency omega of the phase (rad/s), the Tegotae rule", 0.0, 100.0,
          open_lo=True),
    Param("sigma", 0.5, "strength sigma of the local load feedback (rad / (N s)), the Tegotae rule", 0.0, 10.0),
    Param("L_str", 0.04, "fore-aft amplitude of the foot: x = -(L_str/2) cos phi (m); the papers' C_1", 0.0, 0.20),
    Param("H", 0.18, "nominal height of the foot below the hip, y (m) (App. D's H^)", 0.10, 0.24),
    Param("h_sw", 0.02, "swing lift: y = H - h_sw sin phi (m); the papers' C_2", 0.0, 0.08),
    Param("h_st", 0.0, "stance push: y = H + h_st |sin phi| (m); the papers' C_3", 0.0, 0.04),
    *GAIN_PARAMETERS,
    Param("take_over_blend", 0.1, "on a take-over, the seconds over which the foot target moves from the last "
          "command to the Tegotae target (bumpless)", 0.0, 2.0),
)

TegotaeParams = parameter_set("TegotaeParams", PARAMETERS, "tegotae controller parameters")   # p.omega, ...


def validate(values: dict, source: str = "tegotae controller parameters") -> dict:
    """Defaults completed by ``values``; ValueError naming ``source`` and the bad key."""
    return validate_values(PARAMETERS, values, source)

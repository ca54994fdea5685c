"""The ascending coordination's parameters (Table 5.1), declared once (no rclpy): the node declares them, a
trial specification sets them (``--set coordination.lambda=0``: Fig 5.10's "mod. chi only")."""
from __future__ import annotations

from quadruped_runtime.parameters import Param, validate_values

PARAMETERS = (
    Param("chi_ampl", 15.0, "maximum chi modulation chi_ampl (N), Table 5.1", 0.0, 100.0),
    Param("lambda", 1.0, "gain lambda of the omega modulation, Eq 5.4, Table 5.1 (0: chi modulated only, "
          "Fig 5.10's 'mod. chi only')", 0.0, 10.0),
    Param("phi_s_fraction", 0.55, "Phi_s / phi^_AEP, Table 5.1", 0.0, 1.0),
)


def validate(values: dict, source: str = "coordination parameters") -> dict:
    return validate_values(PARAMETERS, values, source)


def core_arguments(values: dict) -> dict:
    """AscendingCoordination's keyword arguments from validated values."""
    return {"chi_ampl": values["chi_ampl"], "lam": values["lambda"], "phi_s_fraction": values["phi_s_fraction"]}

"""The lateral push's parameters (Sec 5.2.1), declared once: the node declares them, a trial's
specification validates its ``push.*`` keys against them; the defaults are the core's (push.LateralPush)."""
from __future__ import annotations

from quadruped_description.model import LEGS
from quadruped_runtime.parameters import Param, validate_values

from .push import LateralPush

_D = LateralPush()
PARAMETERS = (
    Param("leg", _D.leg, "timing: the onset of the swing phase of this leg", choices=LEGS),
    Param("force", _D.force, "force toward the left (N)", -200.0, 200.0),
    Param("duration", _D.duration, "how long the force acts (s of sim time)", 0.0, 10.0, open_lo=True),
    Param("after", _D.after, "count swing onsets only from this sim time (s): steady state", 0.0, 1e6),
    Param("cycle", _D.cycle, "push at the cycle-th swing onset after 'after'", 1, 1000000),
)


def validate(values: dict, source: str = "lateral push parameters") -> dict:
    """Defaults completed by ``values``; ValueError naming ``source`` and the bad key."""
    return validate_values(PARAMETERS, values, source)

"""Whether a walk survived a perturbation, as Sec 5.2.3 judges it, and the transition phases it measures
(no rclpy)."""
from __future__ import annotations

import math

import numpy as np

from quadruped_description.model import LEGS

from . import gait_metrics as gm

SETTLE = 2.0         # s after the push before the gait is judged
JUDGE = 4.0          # s of walking judged


def walk_persists(series, t0: float) -> bool:
    """The thesis's survival (Sec 5.2.3): no fall, and the walk gait persists after the push:
    gamma in the walk band (gait_metrics.WALK_BAND) and no permanent roll asymmetry (the mean extrema to
    either side within a factor 1.5 of each other)."""
    a = series.arrays()
    m = a["t"] >= t0
    if m.sum() < 100:
        return False
    g = gm.phase_difference(a["t"][m], a["stance"][m, 0], a["stance"][m, 1])
    if len(g) < 3 or not gm.is_walk(float(np.mean(g))):
        return False
    roll = a["base"][m, 3]
    lobes = gm.roll_lobes(roll)
    left = [roll[i].max() for i, positive in lobes if positive]
    right = [-roll[i].min() for i, positive in lobes if not positive]
    if len(left) < 2 or len(right) < 2:
        return False
    ratio = np.mean(left) / max(np.mean(right), 1e-9)
    return 1 / 1.5 <= ratio <= 1.5


def phase_at_liftoff(series, t_start: float) -> dict:
    """phi_tr per leg: the mean phase at which stance ends in an unperturbed walk (Sec 5.2.3)."""
    a = series.arrays()
    out = {}
    for i, leg in enumerate(LEGS):
        st = a["stance"][:, i]
        k = np.flatnonzero(st[:-1] & ~st[1:])          # last stance sample before lift-off
        k = k[a["t"][k] >= t_start]
        out[leg] = float(np.mean(a["phi"][k, i])) if len(k) else math.nan
    return out

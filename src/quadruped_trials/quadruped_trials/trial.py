"""One in-process trial of the experiments and sweeps (picklable, for process pools and Dask workers):
its gait metrics, the push's outcome judged as Sec 5.2.3 does, and the transition phases of Sec 5.2.3."""
from __future__ import annotations

import math

import numpy as np

from leg_controller.gait_metrics import is_walk
from quadruped_description.model import LEGS

PUSH_AFTER = 5.0     # s: push at the first swing onset of the timing leg after this (steady state)
SETTLE = 2.0         # s after the push before the gait is judged
JUDGE = 4.0          # s of walking judged


def run_trial(job: dict) -> dict:
    """job: legs (leg -> params), duration, push (dict or None), coordination (bool), terrain (dict),
    world (WorldConfig overrides: friction, torque_limit, contact_stiffness, contact_damping, body_height)."""
    from coordination.ascending import AscendingCoordination
    from perturbation.push import LateralPush
    from quadruped_sim.world import WorldConfig

    from . import inprocess

    legs = job["legs"]
    push = LateralPush(**job["push"]) if job.get("push") else None
    coord = AscendingCoordination() if job.get("coordination") else None
    cfg = WorldConfig(terrain=job.get("terrain") or {"type": "flat"}, **(job.get("world") or {}))
    series = inprocess.run(legs, cfg, job["duration"], push=push, coordination=coord)
    a = series.arrays()
    out = {"fell": bool(len(a["t"]) == 0 or a["t"][-1] < job["duration"] - 1e-6)}
    t0 = (push.applied_at + SETTLE) if push and push.applied_at is not None else job.get("judge_from", 3.0)
    s = series.summary(t_start=t0)
    out.update({k: s[k] for k in ("T_tot_s", "gamma", "beta", "roll_amplitude_rad", "regularity_index",
                                  "speed_mps", "roll_mean_rad", "gait", "relative_phases", "cost_of_transport")})
    out["fell"] = out["fell"] or s["fell"]
    out["pushed_at"] = push.applied_at if push else None
    out["walk"] = walk_persists(series, t0) and not out["fell"]
    if job.get("phase_at_liftoff"):
        out["phi_tr"] = phase_at_liftoff(series, 3.0)
    return out


def walk_persists(series, t0: float) -> bool:
    """The thesis's survival (Sec 5.2.3): no fall, and the walk gait persists after the push:
    gamma in the walk band (gait_metrics.WALK_BAND) and no permanent roll asymmetry (the mean extrema to
    either side within a factor 1.5 of each other)."""
    from leg_controller import gait_metrics as gm

    a = series.arrays()
    m = a["t"] >= t0
    if m.sum() < 100:
        return False
    g = gm.phase_difference(a["t"][m], a["stance"][m, 0], a["stance"][m, 1])
    if len(g) < 3 or not is_walk(float(np.mean(g))):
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

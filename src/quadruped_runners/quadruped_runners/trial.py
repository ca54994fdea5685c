"""One in-process trial of the experiments and sweeps (picklable, for process pools and Dask workers):
its gait metrics, the push's outcome judged as Sec 5.2.3 does, and the transition phases of Sec 5.2.3."""
from __future__ import annotations

from quadruped_analysis.gait_metrics import STEADY_FROM
from quadruped_runners.spec import TrialSpec
from quadruped_analysis.survival import SETTLE, phase_at_liftoff, walk_persists

ROW_KEYS = ("T_tot_s", "gamma", "beta", "roll_amplitude_rad", "regularity_index", "speed_mps", "roll_mean_rad",
            "gait", "relative_phases", "cost_of_transport")


def trial_row(spec: TrialSpec, judge_from: float = STEADY_FROM, with_phase_at_liftoff: bool = False) -> dict:
    """Run ``spec`` in-process; its metrics from ``judge_from`` (or SETTLE s after its push), whether it fell,
    whether the walk persisted (Sec 5.2.3) and, asked, phi_tr per leg."""
    from . import inprocess

    series = inprocess.simulate(spec)
    a = series.arrays()
    out = {"fell": bool(len(a["t"]) == 0 or a["t"][-1] < spec.duration - 1e-6)}
    pushed = series.push_applied_at
    t0 = pushed + SETTLE if pushed is not None else judge_from
    s = series.summary(t_start=t0)
    out.update({k: s[k] for k in ROW_KEYS})
    out["fell"] = out["fell"] or s["fell"]
    out["fall_direction"] = s["fall_direction"]
    out["pushed_at"] = pushed
    out["walk"] = walk_persists(series, t0) and not out["fell"]
    if with_phase_at_liftoff:
        out["phi_tr"] = phase_at_liftoff(series, STEADY_FROM)
    return out

"""summary.json: what a trial measured, with its schema (no rclpy).

``quadruped trial`` and ``quadruped report`` write it; :data:`SCHEMA` names every top-level key, its unit
and what it measures (docs/summary.md is generated from it: `python -m quadruped_trials.docgen`).
Per-leg values are mappings {HL, FL, HR, FR: value}; null is "undefined here" (no cycle, a fall, no push).
Measured values are at the top; the values the trial was given are under ``configuration``.
"""
from __future__ import annotations

import json
import math
from pathlib import Path

SCHEMA = {
    # ---- the gait (gait_metrics.summarize), over the steady state t >= steady_start_s, up to a fall
    "fell": ("bool", "the trunk fell (too low or tilted: gait_metrics.fallen)"),
    "fall_time_s": ("s", "sim time of the fall, null without one"),
    "fall_direction": ("", "where the trunk went at the fall (forward, backward, left, right, or down: the larger tilt, "
                           "gait_metrics.fall_direction), null without one"),
    "steady_start_s": ("s", "start of the steady state the metrics are computed over"),
    "sim_duration_s": ("s", "sim time from the first to the last sample"),
    "cycles": ("per leg, count", "complete step cycles (touchdown to touchdown) measured"),
    "T_tot_s": ("s", "mean cycle duration T_tot over every leg's cycles (Sec 4.5)"),
    "beta": ("per leg, 1", "measured duty factor: stance time / cycle time (the nominal beta^ a leg was given "
                           "is configuration.legs.LEG.beta)"),
    "T_sw_s": ("per leg, s", "mean swing duration"),
    "T_st_s": ("per leg, s", "mean stance duration"),
    "gamma": ("1 (cycles)", "phase difference of the left legs: FL's touchdown after HL's as a fraction of the "
                            "cycle, in (-0.5, 0.5] (Sec 4.5.1, Eq 4.13: 0.25 is the walk, 0.5 a trot, 0 a pace)"),
    "gamma_std": ("1", "standard deviation of gamma over the cycles"),
    "gamma_right": ("1", "the same for HR -> FR"),
    "roll_amplitude_rad": ("rad", "Theta: mean amplitude of the trunk's roll oscillation (Sec 4.5.2)"),
    "roll_sigma": ("rad", "sigma: standard deviation of the roll extrema"),
    "regularity_index": ("1", "I_r = Theta / sigma (Sec 4.5.2): higher is more regular"),
    "roll_mean_rad": ("rad", "mean roll (a permanent lean after a push shows here)"),
    "speed_mps": ("m/s", "mean forward speed of base_link"),
    "stride_length_m": ("m", "speed x T_tot"),
    "walk": ("bool", "no fall and gamma in the walk band gait_metrics.WALK_BAND"),
    "relative_phases": ("per leg (FL, HR, FR), 1", "touchdown of each leg after HL's, as a fraction of the cycle"),
    "gait": ("name", "nearest of Hildebrand's templates (walk, trot, pace, bound, ...), 'fell' or 'no stepping'"),
    "cost_of_transport": ("1", "mechanical cost of transport: mean sum over the joints of |torque x joint speed| / "
                               "(m g v), the torques and speeds of /<LEG>/leg_state; null after a fall"),
    "samples_missing": ("count", "control periods between the first and last sample without a sample"),
    # ---- the run
    "layout": ("name", "how the graph ran: composed, roles or nodes (quadruped_runners.spec.LAYOUTS)"),
    "wall_duration_s": ("s", "wall time of the walk, from resume to the last state"),
    "real_time_factor": ("1", "sim_duration_s / wall_duration_s"),
    "timing": ("mapping", "the simulator's own timing figures from /diagnostics: realtime_factor_achieved, "
                          "realtime_factor_steady (free-running: since the pace left its slow start), answer_latency_p50_ms / p99_ms, leg_periods, on_time_pct / late_pct / missing_pct "
                          "(free-running: commands on time, late or missing, %), realtime_factor_pace, pace "
                          "(why), pace_lowerings"),
    "push": ("mapping", "with a push: leg, force (N), cycle, applied_at_s, fell, survived (Sec 5.2.3: no fall and "
                        "the walk persists from survival.SETTLE s after it)"),
    "cpu_ms_per_period": ("per process, ms", "CPU time each process spent per 2 ms control period (layouts nodes "
                                             "and roles)"),
    "configuration": ("mapping", "the trial's specification (quadruped_runners.spec.TrialSpec.record): pattern, "
                                 "files, set, legs (every leg's parameters), sim, model, push, coordination, "
                                 "duration, layout, controllers"),
}


def _clean(o):
    """JSON-safe: NaN and infinities as null, numpy values as Python's."""
    if hasattr(o, "tolist"):
        o = o.tolist()
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {k: _clean(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_clean(v) for v in o]
    return o


def write(path: Path, summary: dict) -> None:
    unknown = sorted(set(summary) - set(SCHEMA))
    if unknown:
        raise ValueError(f"summary.json: {', '.join(unknown)} not in quadruped_analysis.summary.SCHEMA")
    Path(path).write_text(json.dumps(_clean(summary), indent=2, default=str) + "\n")

"""Gait metrics from time series (thesis Sec 4.5.1, Eq 4.13-4.16; no rclpy).

Inputs are sampled at the control period: ``t`` (s), ``stance`` (N x 4 booleans in
the order HL, FL, HR, FR), ``roll`` (rad), trunk ``x`` and ``z`` (m). Everything is
computed over ``t >= t_start`` (steady state).
"""
from __future__ import annotations

import math

import numpy as np

from quadruped_description.model import LEGS

STEADY_FROM = 3.0    # s: the steady state's start (App. D's transient is over by ~1.6 s)

# Sec 4.5.1: the interval of gamma regarded as a walk (a pace has gamma = 0, a trot 0.5)
WALK_BAND = (0.125, 0.375)


def is_walk(gamma: float) -> bool:
    """gamma inside the walk band (NaN is not a walk)."""
    return bool(WALK_BAND[0] <= gamma <= WALK_BAND[1])


def events(t, flag):
    """Times where a boolean series rises (touchdowns for stance) and falls (lift-offs)."""
    f = np.asarray(flag, dtype=bool)
    d = np.diff(f.astype(np.int8))
    t = np.asarray(t)
    return t[1:][d == 1], t[1:][d == -1]


def cycles(t, stance):
    """Per-cycle (touchdown to next touchdown) T_tot, T_st, T_sw and duty ratio for one leg."""
    td, lo = events(t, stance)
    rows = []
    for a, b in zip(td[:-1], td[1:]):
        l = lo[(lo > a) & (lo < b)]
        if len(l) != 1:
            continue
        T = b - a
        rows.append((a, T, l[0] - a, b - l[0]))
    return np.array(rows).reshape(-1, 4)  # start, T_tot, T_st, T_sw


def phase_difference(t, stance_ref, stance_other):
    """gamma per cycle of the reference leg: touchdown delay of the other leg / T_tot, in (-0.5, 0.5]."""
    return phase_differences_at(t, stance_ref, stance_other)[1]


def phase_differences_at(t, stance_ref, stance_other):
    """(the reference leg's touchdown times, gamma of the cycle each starts): phase_difference with its times."""
    td_ref, _ = events(t, stance_ref)
    td_o, _ = events(t, stance_other)
    times, out = [], []
    for a, b in zip(td_ref[:-1], td_ref[1:]):
        inside = td_o[(td_o >= a) & (td_o < b)]
        if len(inside) != 1:
            continue
        g = (inside[0] - a) / (b - a)
        times.append(a)
        out.append(g - 1.0 if g > 0.5 else g)
    return np.array(times), np.array(out)


# Gaits by the touchdowns of FL, HR, FR after HL's, as fractions of HL's cycle (Hildebrand's footfall
# phases; the thesis's gamma is the first). A gait is the nearest template when each of the three mean
# relative phases lies within GAIT_TOLERANCE of it (circular distance, in cycles) and each is consistent
# over the cycles (mean resultant length >= GAIT_CONSISTENCY); otherwise "irregular".
GAITS = {
    "walk": ((0.25, 0.5, 0.75), (0.75, 0.5, 0.25)),          # lateral / diagonal sequence
    "trot": ((0.5, 0.5, 0.0),),
    "pace": ((0.0, 0.5, 0.5),),
    "bound": ((0.5, 0.0, 0.5),),
    "pronk": ((0.0, 0.0, 0.0),),
    "gallop": ((0.6, 0.1, 0.7), (0.7, 0.1, 0.6), (0.6, 0.9, 0.5), (0.5, 0.9, 0.6)),   # transverse / rotary, either lead
}
GAIT_TOLERANCE = 0.1
GAIT_CONSISTENCY = 0.8


def relative_phases(t, stance):
    """Per other leg (FL, HR, FR): (mean touchdown phase after HL's in [0, 1), mean resultant length)."""
    td_ref, _ = events(t, stance[:, 0])
    out = []
    for j in (1, 2, 3):
        td, _ = events(t, stance[:, j])
        ph = []
        for a, b in zip(td_ref[:-1], td_ref[1:]):
            inside = td[(td >= a) & (td < b)]
            if len(inside) == 1:
                ph.append((inside[0] - a) / (b - a))
        if not ph:
            out.append((math.nan, 0.0))
            continue
        z = np.mean(np.exp(2j * np.pi * np.asarray(ph)))
        out.append((float(np.angle(z) / (2 * np.pi) % 1.0), float(abs(z))))
    return out


def classify_gait(phases) -> str:
    """The gait (GAITS) of relative_phases' output, or 'irregular'."""
    if any(not math.isfinite(p) or r < GAIT_CONSISTENCY for p, r in phases):
        return "irregular"
    best, dist = "irregular", GAIT_TOLERANCE
    for name, templates in GAITS.items():
        for tpl in templates:
            d = max(abs((p - q + 0.5) % 1.0 - 0.5) for (p, _), q in zip(phases, tpl))
            if d <= dist:
                best, dist = name, d
    return best


def roll_lobes(roll):
    """Half-cycles of the roll: (sample indices, True if above the mean), split at crossings of
    the mean roll so that small ripples inside one half-cycle do not count; the partial first
    and last lobes are dropped."""
    roll = np.asarray(roll)
    if len(roll) < 3:
        return []
    sign = roll - roll.mean() > 0
    cuts = np.flatnonzero(np.diff(sign.astype(np.int8))) + 1
    return [(idx, bool(sign[idx[0]])) for idx in np.split(np.arange(len(roll)), cuts)[1:-1]]


def roll_extrema(t, roll):
    """Theta_n of Eq 4.13: max of each positive lobe, minus the min of each negative lobe."""
    roll = np.asarray(roll)
    times, values = [], []
    for idx, positive in roll_lobes(roll):
        k = idx[np.argmax(roll[idx])] if positive else idx[np.argmin(roll[idx])]
        values.append(roll[k] if positive else -roll[k])
        times.append(t[k])
    return np.array(times), np.array(values)


def regularity(theta_n):
    """Theta (Eq 4.14), sigma_Theta (Eq 4.15), I_r = -ln sigma_Theta (Eq 4.16)."""
    theta_n = np.asarray(theta_n)
    if len(theta_n) < 2:
        return math.nan, math.nan, math.nan
    Theta = float(theta_n.mean())
    sigma = float(np.sqrt(np.mean((theta_n - Theta) ** 2)) / Theta) if Theta != 0 else math.inf
    I_r = -math.log(sigma) if sigma > 0 else math.inf
    return Theta, sigma, I_r


MIN_HEIGHT = 0.08   # m: trunk centre of mass above the ground below which the robot has fallen
MAX_TILT = 0.8      # rad: |roll| or |pitch| beyond which it has fallen


def fallen(z, roll, pitch):
    """Fall detector for one sample (height above the ground, roll, pitch); works on arrays too."""
    return (z < MIN_HEIGHT) | (np.abs(roll) > MAX_TILT) | (np.abs(pitch) > MAX_TILT)


def fell(z, roll, pitch):
    """(fell, index of the first fallen sample) of a time series."""
    z, roll, pitch = map(np.asarray, (z, roll, pitch))
    bad = fallen(z, roll, pitch)
    idx = np.flatnonzero(bad)
    return (True, int(idx[0])) if len(idx) else (False, -1)


def fall_direction(roll: float, pitch: float) -> str:
    """Where a fallen trunk went, from its tilt at the fall (REP-103: x forward, y left): the larger of |pitch|
    (positive: nose down, 'forward') and |roll| (positive: the left side up, 'right'); 'down' when it sank with
    both under 0.1 rad."""
    if max(abs(roll), abs(pitch)) < 0.1:
        return "down"
    if abs(pitch) >= abs(roll):
        return "forward" if pitch > 0 else "backward"
    return "right" if roll > 0 else "left"


def summarize(t, stance, roll, x, z, pitch=None, t_start=STEADY_FROM, ground_z=None):
    """The gait summary used everywhere (trials, reports, experiments). NaN where undefined."""
    t = np.asarray(t)
    stance = np.asarray(stance, dtype=bool)
    roll, x, z = map(np.asarray, (roll, x, z))
    pitch = np.zeros_like(roll) if pitch is None else np.asarray(pitch)
    down, k_fall = fell(z if ground_z is None else z - ground_z, roll, pitch)
    end = k_fall if down else len(t)
    m = (t >= t_start) & (np.arange(len(t)) < end)
    ts = t[m]
    out = {"fell": bool(down), "fall_time_s": float(t[k_fall]) if down else None,
           "fall_direction": fall_direction(float(roll[k_fall]), float(pitch[k_fall])) if down else None,
           "steady_start_s": t_start, "sim_duration_s": float(t[-1] - t[0]) if len(t) else 0.0}
    per_leg = {}
    for i, leg in enumerate(LEGS):
        c = cycles(ts, stance[m, i])
        per_leg[leg] = c
    all_T = np.concatenate([c[:, 1] for c in per_leg.values()]) if per_leg else np.array([])
    out["cycles"] = {leg: int(len(c)) for leg, c in per_leg.items()}
    out["T_tot_s"] = float(np.mean(all_T)) if len(all_T) else math.nan
    out["beta"] = {leg: (float(np.mean(c[:, 2] / c[:, 1])) if len(c) else math.nan) for leg, c in per_leg.items()}
    out["T_sw_s"] = {leg: (float(np.mean(c[:, 3])) if len(c) else math.nan) for leg, c in per_leg.items()}
    out["T_st_s"] = {leg: (float(np.mean(c[:, 2])) if len(c) else math.nan) for leg, c in per_leg.items()}
    g = phase_difference(ts, stance[m, 0], stance[m, 1])
    out["gamma"] = float(np.mean(g)) if len(g) else math.nan
    out["gamma_std"] = float(np.std(g)) if len(g) else math.nan
    g_r = phase_difference(ts, stance[m, 2], stance[m, 3])
    out["gamma_right"] = float(np.mean(g_r)) if len(g_r) else math.nan
    _, theta_n = roll_extrema(ts, roll[m])
    Theta, sigma, I_r = regularity(theta_n)
    out["roll_amplitude_rad"] = Theta
    out["roll_sigma"] = sigma
    out["regularity_index"] = I_r
    out["roll_mean_rad"] = float(np.mean(roll[m])) if m.any() else math.nan
    if m.sum() > 1:
        out["speed_mps"] = float((x[m][-1] - x[m][0]) / (ts[-1] - ts[0]))
    else:
        out["speed_mps"] = math.nan
    out["stride_length_m"] = out["speed_mps"] * out["T_tot_s"]
    out["walk"] = not down and is_walk(out["gamma"])
    rel = relative_phases(ts, stance[m])
    out["relative_phases"] = {leg: p for leg, (p, _) in zip(LEGS[1:], rel)}
    stepping = any(len(c) for c in per_leg.values())
    out["gait"] = "fell" if down else (classify_gait(rel) if stepping else "no stepping")
    return out

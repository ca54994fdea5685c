"""Issue 23's first question: why do our legs act stiffer than the thesis's (beta 0.638 against 0.686)?

`quadruped experiment leg_stiffness`: the REF walk (Table 4.3, 20 s, steady state from 3 s) at several c
(Eq 4.17-4.18), measuring what the thesis's explanation of Fig 4.8 (Sec 4.5.4.2) and its touchdown imply:
when the swinging feet meet the ground (the fraction tau_TD of the nominal swing T^_sw, and how far above its
end point the swing path still is then, from C.12/C.17), how high the trunk stands at touchdown, and the body
roll at lift-off (Sec 4.5.4.2: stiffer legs start the inverted pendulum "with theta_roll closer from 0").
"""
from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from quadruped_runners.spec import build
from quadruped_description.model import LEGS

from quadruped_experiments.common import _fmt, _write
from quadruped_analysis.figures import save

CS = (0.5, 0.75, 1.0, 1.25, 1.5)
# derived from the thesis's text (not stated as such): T_tot ~ 0.4 s and beta 0.686 (Table 4.3 walk) give a
# stance of ~0.274 s, hence a swing of ~0.126 s, i.e. tau_TD ~ 0.84 of T^_sw = 0.15 s
THESIS_TAU_TD = 0.126 / 0.15


def swing_height_left(tau: float, h_tc: float = 0.02) -> float:
    """How far above its end point (m) the swing path of C.12/C.17 still is at tau = phi / phi^_AEP, for a
    lift-off at the end point's height: the toe-clearance bump, 0.5 h_tc (1 - cos 2 pi tau) (C.8, C.17)."""
    return 0.5 * h_tc * (1.0 - math.cos(2.0 * math.pi * tau))


def vertical_stiffness(theta, kp) -> float:
    """The foot's vertical stiffness (N/m) that joint stiffnesses kp (hip, knee, ankle; N m/rad, Eq 4.12) give at
    joint angles theta, each joint servoed on its own: K = (J diag(kp)^-1 J^T)^-1, J the foot's Jacobian (FK)."""
    from quadruped_description.kinematics import forward
    eps = 1e-6
    J = np.array([[(forward([*theta[:j], theta[j] + eps, *theta[j + 1:]])[k] - forward(theta)[k]) / eps
                   for j in range(3)] for k in range(2)])
    return float(np.linalg.inv(J @ np.diag(1.0 / np.asarray(kp)) @ J.T)[1, 1])


def measure(c: float) -> dict:
    from quadruped_runners import inprocess

    spec = build("ref", [f"c={c}"], duration=20.0)
    s = inprocess.simulate(spec)
    a, summary = s.arrays(), s.summary()
    t, stance, roll, z = a["t"], a["stance"].astype(bool), a["base"][:, 3], a["base"][:, 2]
    t_sw = spec.legs["HL"]["T_sw"]
    row = {"c": c, "fell": summary["fell"], "beta_hind": np.mean([summary["beta"][k] for k in ("HL", "HR")]),
           "beta_fore": np.mean([summary["beta"][k] for k in ("FL", "FR")]), "gamma": summary["gamma"],
           "Theta_rad": summary["roll_amplitude_rad"]}
    from leg_controller.gains import stance_gains
    from quadruped_description.kinematics import forward, inverse
    for group, legs in (("hind", ("HL", "HR")), ("fore", ("FL", "FR"))):
        swings, z_td, roll_lo, sag, f_mid = [], [], [], [], []
        for leg in legs:
            i = LEGS.index(leg)
            p = spec.legs[leg]
            x = stance[:, i]
            lo = np.where(x[:-1] & ~x[1:])[0] + 1
            td = np.where(~x[:-1] & x[1:])[0] + 1
            for k in td[t[td] >= 3.0]:                                # mid-stance: 40-60 % of each stance
                end = lo[lo > k]
                if len(end):
                    n = end[0] - k
                    for j in range(k + int(0.4 * n), k + int(0.6 * n) + 1):
                        sag.append(p["H"] - forward(a["joints"][j, 3 * i:3 * i + 3])[1])   # y down: above H
                        f_mid.append(a["f_n"][j, i])
            side = 1.0 if leg[1] == "L" else -1.0      # roll > 0: right side down, toward which a left leg unloads
            for k in lo[t[lo] >= 3.0]:
                later = td[td > k]
                if len(later):
                    swings.append(t[later[0]] - t[k])
                    z_td.append(z[later[0]])
                roll_lo.append(side * roll[k])
        kp = stance_gains(spec.legs[legs[0]]["kp_stance"], spec.legs[legs[0]]["kd_stance"], c)[0]
        k_model = vertical_stiffness(inverse((0.0, spec.legs[legs[0]]["H"]), (0.0, 0.0))[0], kp)
        row.update({f"sag_mm_{group}": 1e3 * float(np.mean(sag)), f"f_mid_N_{group}": float(np.mean(f_mid)),
                    f"k_measured_N_per_m_{group}": float(np.mean(f_mid) / np.mean(sag)),
                    f"k_gains_N_per_m_{group}": k_model})
        tau = float(np.mean(swings)) / t_sw
        row.update({f"tau_td_{group}": tau, f"swing_left_mm_{group}": 1e3 * swing_height_left(tau),
                    f"z_td_mm_{group}": 1e3 * float(np.mean(z_td)), f"roll_lo_rad_{group}": float(np.mean(roll_lo))})
    return row


def leg_stiffness(out: Path, quick: bool, workers: int):

    cs = (0.5, 1.0, 1.5) if quick else CS
    with ProcessPoolExecutor(max_workers=workers) as pool:
        rows = list(pool.map(measure, cs))
    keys = ["c", "fell", "beta_hind", "beta_fore", "gamma", "Theta_rad"] + [
        f"{k}_{g}" for g in ("hind", "fore") for k in ("tau_td", "swing_left_mm", "z_td_mm", "roll_lo_rad", "sag_mm",
                                                       "f_mid_N", "k_measured_N_per_m", "k_gains_N_per_m")]
    md = ["# Leg stiffness (c, Eq 4.17-4.18) and when the feet meet the ground (REF, Table 4.3 otherwise, 20 s)\n",
          "`quadruped experiment leg_stiffness`. tau_TD: the mean swing duration over T^_sw (touchdown as a fraction of "
          "the nominal swing); 'left': how far above its end point the swing path of C.12/C.17 still is then; z_TD: "
          "the trunk (base_link) height at touchdown; roll at lift-off: theta_roll toward the side the leg unloads to. "
          f"Thesis (derived from T_tot ~ 0.4 s and beta 0.686 at c = 1, not stated as such): tau_TD ~ {THESIS_TAU_TD:.2f}, "
          f"the path still {1e3 * swing_height_left(THESIS_TAU_TD):.1f} mm above its end. Sag: H - the foot's height "
          "(FK of the measured angles) over 40-60 % of each stance; from the gains: the foot's vertical stiffness that "
          "Eq 4.12's stance gains give through the leg's Jacobian at (0, H), each joint servoed alone (the forelegs' sag "
          "also holds what is left of recovering H from their higher AEP, dy_AEP). Raw rows: leg_stiffness.csv.\n",
          "| c | beta hind / fore | gamma | Theta (rad) | tau_TD hind / fore | left (mm) hind / fore | z_TD (mm) hind / fore "
          "| roll at lift-off (rad) hind / fore | sag at mid-stance (mm) hind / fore | f_n there (N) hind / fore "
          "| stiffness f_n / sag (N/m) hind / fore | from the gains (N/m) |", "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        pair = lambda k, f=".3f": f"{_fmt(r[k + '_hind'], f)} / {_fmt(r[k + '_fore'], f)}"  # noqa: E731
        md.append(f"| {r['c']:g} | {_fmt(r['beta_hind'])} / {_fmt(r['beta_fore'])} | {_fmt(r['gamma'])} | "
                  f"{_fmt(r['Theta_rad'], '.4f')} | {pair('tau_td')} | {pair('swing_left_mm', '.1f')} | "
                  f"{pair('z_td_mm', '.1f')} | {pair('roll_lo_rad', '.4f')} | {pair('sag_mm', '.1f')} | "
                  f"{pair('f_mid_N', '.1f')} | {pair('k_measured_N_per_m', '.0f')} | {_fmt(r['k_gains_N_per_m_hind'], '.0f')} |")
    _write(out, "leg_stiffness", keys, [[r[k] for k in keys] for r in rows], "\n".join(md) + "\n")
    _plot(out / "leg_stiffness.png", rows)
    return rows


def _plot(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    c = [r["c"] for r in rows]
    fig, ax = plt.subplots(1, 3, figsize=(12, 3.6))
    for g, style in (("hind", "o-"), ("fore", "s--")):
        ax[0].plot(c, [r[f"beta_{g}"] for r in rows], style, label=f"beta {g}")
        ax[1].plot(c, [r[f"tau_td_{g}"] for r in rows], style, label=f"tau_TD {g}")
        ax[2].plot(c, [r[f"roll_lo_rad_{g}"] for r in rows], style, label=f"roll at lift-off {g}")
    ax[0].axhline(0.686, color="grey", lw=0.8, label="thesis beta (c = 1)")
    ax[1].axhline(THESIS_TAU_TD, color="grey", lw=0.8, label="thesis (derived)")
    ax[2].plot(c, [r["Theta_rad"] for r in rows], "k^-", label="Theta")
    for a, title in zip(ax, ("duty ratio", "touchdown / nominal swing", "roll (rad)")):
        a.set_xlabel("c (Eq 4.17-4.18)")
        a.set_title(title)
        a.legend(fontsize=7)
    save(fig, path, dpi=110)

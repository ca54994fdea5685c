"""App. E.2's soft joints and the other load-path choices the thesis leaves open, each measured both ways.

`quadruped experiment joint_models`: one row per choice (rigid joints, the joints' rows in series with the contact as
Webots' world ERP/CFM made them, the sensor mount among them; Ĥ to the ground; Webots' contact bounce; f_n as the
total contact force, or that force along the sensor's axis; the knee bent backward), each with rigid and with soft joints, and for each: the REF walk (β̄,
stance, swing, the touchdown's share of T̂_sw, γ, T_tot), Θ at c 0.75 / 1 / 1.25 (Fig 4.8: Θ rises with c), Fig 4.8's corner (c_F <= 0.8,
c_H >= 1.2: "the model falls forward"), FL after 3 N at HL's swing onset (Fig 5.9: "f_n^FL never becomes smaller than
the threshold"), HL's push limit without and with the coordination (Fig 5.4, Sec 5.3), Fig 5.10's order at 7 N
("mod. χ and ω" rolls less than "mod. χ only") and, for the joint models, Fig 4.11's search at T̂_sw 0.15 s (c, found
as the thesis found it). `joint_models_push.png` instruments the stuck foreleg: per-leg f_n and χ, the roll rate and
the centre of mass's margin to the support polygon after 3 N at HL.
"""
from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from quadruped_runners.spec import build, parse_sets
from quadruped_runners.sweep import inclusive_range
from quadruped_description import model
from quadruped_description.kinematics import forward
from quadruped_description.model import LEGS
from quadruped_description.orientation import quaternion, rotate

from quadruped_experiments.common import _fmt, _trials, _write, largest_below_first_failure
from quadruped_experiments.traces import first_stance_after
from quadruped_analysis.figures import save

SOFT = ("sim.joints=erp_cfm",)         # the default (App. E.2); every row names its joints, so a default never decides
RIGID = ("sim.joints=rigid",)
GROUND_H = ("H=0.165", "sim.body_height=0.165")      # Ĥ = 0.18 m from the hip to the ground: 0.165 m to the sphere
BOUNCE = ("sim.contact_restitution=0.5",)
TOTAL = ("sim.foot_force=total",)
AXIS = ("sim.foot_force=axis",)          # the total force along the sensor's axis: Webots' "force" TouchSensor
BACKWARD = ("model.knee=backward", "knee=backward")  # Fig C.2's knee mirrored: an elbow (the four legs identical, Sec 4.3)
CHOICES = (("rigid joints (PyBullet's exact joints)", RIGID),
           ("soft joints: hip, knee, ankle (joints=erp_cfm)", SOFT),
           ("soft joints and the sensor mount", SOFT + ("sim.joints_in_series=4",)),
           ("Ĥ to the ground, rigid", GROUND_H + RIGID), ("Ĥ to the ground, soft", GROUND_H + SOFT),
           ("Webots' bounce 0.5, rigid", BOUNCE + RIGID), ("Webots' bounce 0.5, soft", BOUNCE + SOFT),
           ("f_n the total contact force, rigid", TOTAL + RIGID), ("f_n the total contact force, soft", TOTAL + SOFT),
           ("f_n along the sensor's axis, rigid", AXIS + RIGID), ("f_n along the sensor's axis, soft", AXIS + SOFT),
           ("the knee bent backward, rigid", BACKWARD + RIGID), ("the knee bent backward, soft", BACKWARD + SOFT))
SEARCHED = (0, 1)                       # the rows whose Fig 4.11 search runs (about 150 trials each)
CS = (0.75, 1.0, 1.25)
CORNER = ((0.6, 1.2), (0.6, 1.6), (0.8, 1.2), (0.8, 1.6))     # (c fore, c hind)
HL_FORCES = inclusive_range(2.0, 40.0, 2.0)
THESIS = {"beta": "0.686", "stance_s": "0.272 / 0.268 (derived)", "swing_s": "~0.128 (derived)", "tau_td": "~0.84",
          "gamma": "0.216", "T_tot_s": "0.40", "theta": "rises", "corner": "falls forward", "fl_3n": "stays loaded",
          "hl_limit_N": "~2-3 (derived)", "hl_limit_acm_N": ">= 20", "fig5_10": "rolls less", "c_fig4_11": "~1.02"}


def _fixed(sets) -> list:
    return [(k, [v]) for k, v in parse_sets(list(sets)).items()]


def walk(sets) -> dict:
    """The REF walk (20 s, c = 1) with ``sets``: duty ratios, stance and swing times, the touchdown's share."""
    from quadruped_runners import inprocess
    spec = build("ref", list(sets), duration=20.0)
    summary = inprocess.simulate(spec).summary()
    row = {"fell": summary["fell"], "gamma": summary["gamma"], "T_tot_s": summary["T_tot_s"]}
    for group in ("hind", "fore"):
        legs = [leg for leg in LEGS if leg[0] == group[0].upper()]
        for key, name in (("beta", "beta"), ("T_st_s", "stance_s"), ("T_sw_s", "swing_s")):
            row[f"{name}_{group}"] = float(np.mean([summary[key][leg] for leg in legs]))
        row[f"tau_td_{group}"] = row[f"swing_s_{group}"] / spec.legs[legs[0]]["T_sw"]
    return row


# ------------------------------------------------------------------ the support polygon after a push
def foot_positions(a) -> np.ndarray:
    """(samples, 4, 2) horizontal world positions of the foot sphere centres, from the trunk pose and the joint
    angles (App. C.3's forward kinematics in each hip's sagittal plane)."""
    out = np.zeros((len(a["t"]), 4, 2))
    for k, (b, q) in enumerate(zip(a["base"], a["joints"])):
        quat = quaternion(*b[3:6])
        for i, leg in enumerate(LEGS):
            x, y_down = forward(q[3 * i:3 * i + 3])
            hip = model.hip_position(leg)
            local = (hip[0] + x - model.COM_X, hip[1], hip[2] - y_down)      # from the centre of mass
            w = rotate(quat, local)
            out[k, i] = (b[0] + w[0], b[1] + w[1])
    return out


def support_margin(point, feet) -> float:
    """Signed distance (m) of ``point`` to the convex hull of ``feet`` (x, y): positive inside, negative outside
    (one or two feet: minus the distance to the point or segment)."""
    p, f = np.asarray(point, float), np.asarray(feet, float)
    if len(f) == 0:
        return math.nan
    if len(f) == 1:
        return -float(np.linalg.norm(p - f[0]))
    hull = _hull(f)
    edges = list(zip(hull, np.roll(hull, -1, axis=0)))
    def seg(a, b):
        d = b - a
        s = 0.0 if not d.any() else float(np.clip(np.dot(p - a, d) / np.dot(d, d), 0, 1))
        return float(np.linalg.norm(p - (a + s * d)))
    dist = min(seg(a, b) for a, b in edges)
    inside = len(hull) >= 3 and all((b[0] - a[0]) * (p[1] - a[1]) - (b[1] - a[1]) * (p[0] - a[0]) >= 0
                                    for a, b in edges)
    return dist if inside else -dist


def _hull(points):
    """Counter-clockwise convex hull (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))
    if len(pts) <= 2:
        return np.array(pts)
    def half(seq):
        h = []
        for q in seq:
            while len(h) >= 2 and (h[-1][0] - h[-2][0]) * (q[1] - h[-2][1]) - (h[-1][1] - h[-2][1]) * (q[0] - h[-2][0]) <= 0:
                h.pop()
            h.append(q)
        return h
    lower, upper = half(pts), half(reversed(pts))
    return np.array(lower[:-1] + upper[:-1])


def push_trace(sets):
    """3 N at HL's swing onset (Fig 5.9's case) with ``sets``: the series, the push time, FL's stance after it."""
    from quadruped_experiments.traces import SCENARIOS, measure
    r = measure(SCENARIOS[2], sets)
    a, t0 = r["_a"], r["push_at_s"]
    start, end = first_stance_after(a, "FL", t0)
    i = LEGS.index("FL")
    sel = (a["t"] >= start + 0.05) & (a["t"] < (end if end is not None else t0 + 1.0))
    r["fl_load_over_chi_min_N"] = float(np.min(a["f_n"][sel, i] - a["chi"][sel, i])) if sel.any() else None
    return r


# ------------------------------------------------------------------ the table
def _row(out: Path, name: str, sets, workers: int, pushed) -> dict:
    from perturbation.push import LateralPush
    from quadruped_analysis.survival import JUDGE, SETTLE
    from quadruped_experiments.traces import FIG5_10_VARIANTS, _fig5_10_run
    slug = "_".join(s.replace("=", "_").replace(".", "_") for s in sets) or "rigid"
    fixed = _fixed(sets)
    row = {"choice": name, "sets": " ".join(sets) or "-", **walk(sets)}
    thetas = _trials(out, f"joint_models_theta_{slug}", fixed + [("c", list(CS))], 20.0, workers)
    row.update({f"Theta_c{c:g}": r["roll_amplitude_rad"] for c, r in zip(CS, thetas)})
    corner = _trials(out, f"joint_models_corner_{slug}", [(k, v * len(CORNER)) for k, v in fixed] + [
        (key, [p[j] for p in CORNER]) for j, keys in ((0, ("FL.c", "FR.c")), (1, ("HL.c", "HR.c"))) for key in keys],
        20.0, workers, zipped=True)
    row["corner_falls"] = sum(bool(r["fell"]) for r in corner)
    row["corner_forward"] = sum(r["fall_direction"] == "forward" for r in corner)
    row["fl_3n_liftoff_after_push_s"] = pushed["liftoff_after_push_s"]
    row["fl_3n_load_over_chi_min_N"] = pushed["fl_load_over_chi_min_N"]
    duration = LateralPush.after + 1.0 + SETTLE + JUDGE
    for tag, acm in (("", False), ("_acm", True)):
        grid = _trials(out, f"joint_models_hl{tag}_{slug}", fixed + [("push.leg", ["HL"]), ("push.force", HL_FORCES)],
                       duration, workers, coordination=acm)
        row[f"hl_limit{tag}_N"] = largest_below_first_failure([(g["push.force"], bool(g["walk"])) for g in grid])
    rolls = {v: _fig5_10_run(((v, list(sets) + s), 7.0))["roll_peak_rad"] for v, s in FIG5_10_VARIANTS[1:]}
    row["roll_7n_chi_only_rad"], row["roll_7n_chi_omega_rad"] = rolls["mod. chi only"], rolls["mod. chi and omega"]
    return row


def _fig4_11(out, sets, workers):
    """Fig 4.11's search at T̂_sw 0.15 s, β̂ 0.75 with ``sets`` kept: (fore c, hind c, Δy_AEP^F, miss)."""
    from quadruped_experiments.adjustments import coarse, search
    fixed = parse_sets(list(sets))
    slug = "_".join(s.replace("=", "_").replace(".", "_") for s in sets) or "rigid"
    (s, r, miss, n), = search(out, f"joint_models_fig4_11_{slug}", {(0.15, 0.75): coarse(0.15, 0.75, fixed)},
                              workers).values()
    return {"c_fore_fig4_11": s["FL.c"], "c_hind_fig4_11": s["HL.c"], "dy_fig4_11": s["FL.dy_aep"],
            "miss_fig4_11": miss if math.isfinite(miss) else None}


HEADER = ["choice", "sets", "fell", "beta_hind", "beta_fore", "stance_s_hind", "stance_s_fore", "swing_s_hind",
          "swing_s_fore", "tau_td_hind", "tau_td_fore", "gamma", "T_tot_s", "Theta_c0.75", "Theta_c1", "Theta_c1.25",
          "corner_falls", "corner_forward", "fl_3n_liftoff_after_push_s", "fl_3n_load_over_chi_min_N", "hl_limit_N",
          "hl_limit_acm_N", "roll_7n_chi_only_rad", "roll_7n_chi_omega_rad", "c_fore_fig4_11", "c_hind_fig4_11",
          "dy_fig4_11", "miss_fig4_11"]


def joint_models(out: Path, quick: bool, workers: int):
    choices = CHOICES[:2] if quick else CHOICES
    with ProcessPoolExecutor(max_workers=workers) as pool:
        pushed = list(pool.map(push_trace, [sets for _, sets in choices]))
    rows = [_row(out, name, sets, workers, p) for (name, sets), p in zip(choices, pushed)]
    for i in SEARCHED:
        if i < len(rows):
            rows[i].update(_fig4_11(out, choices[i][1], workers))
    md = ["# App. E.2's soft joints and the other load-path choices (REF; both ways)\n",
          (__doc__ or "").split("\n\n")[1].replace("\n", " ").strip() + "\n",
          "| choice | β hind / fore | stance hind / fore (s) | swing (s) | touchdown / T̂_sw | γ | T_tot (s) | "
          "Θ at c 0.75 / 1 / 1.25 (rad) | corner: falls (forward) of 4 | FL after 3 N at HL: lift-off (s), min f_n − χ (N) "
          "| HL limit, acm (N) | roll at 7 N: χ only / χ and ω (rad) | Fig 4.11 c fore / hind |",
          "|---" * 13 + "|"]
    for r in rows:
        fl = "stays loaded" if r["fl_3n_liftoff_after_push_s"] is None else _fmt(r["fl_3n_liftoff_after_push_s"])
        c411 = "-" if r.get("c_fore_fig4_11") is None else f"{r['c_fore_fig4_11']:g} / {r['c_hind_fig4_11']:g}"
        md.append(f"| {r['choice']} | {_fmt(r['beta_hind'])} / {_fmt(r['beta_fore'])} | {_fmt(r['stance_s_hind'])} / "
                  f"{_fmt(r['stance_s_fore'])} | {_fmt(r['swing_s_hind'])} / {_fmt(r['swing_s_fore'])} | "
                  f"{_fmt(r['tau_td_hind'], '.2f')} / {_fmt(r['tau_td_fore'], '.2f')} | {_fmt(r['gamma'])} | "
                  f"{_fmt(r['T_tot_s'])} | {_fmt(r['Theta_c0.75'])} / {_fmt(r['Theta_c1'])} / {_fmt(r['Theta_c1.25'])} | "
                  f"{r['corner_falls']} ({r['corner_forward']}) | {fl}, {_fmt(r['fl_3n_load_over_chi_min_N'], '.2f')} | "
                  f"{r['hl_limit_N']:g}, {r['hl_limit_acm_N']:g} | {_fmt(r['roll_7n_chi_only_rad'])} / "
                  f"{_fmt(r['roll_7n_chi_omega_rad'])} | {c411} |")
    t = THESIS
    md.append(f"| thesis | {t['beta']} | {t['stance_s']} | {t['swing_s']} | {t['tau_td']} | {t['gamma']} | "
              f"{t['T_tot_s']} | {t['theta']} | {t['corner']} | {t['fl_3n']} | {t['hl_limit_N']}, {t['hl_limit_acm_N']} | "
              f"{t['fig5_10']} | {t['c_fig4_11']} |")
    _write(out, "joint_models", HEADER, [[r.get(k) for k in HEADER] for r in rows], "\n".join(md) + "\n")
    _plot(out / "joint_models_push.png", [(name, p) for (name, _), p in zip(choices, pushed)][:2])
    return rows


def _plot(path, traces):
    """Per-leg f_n and χ, the roll rate and the support margin after 3 N at HL: a column per joint model."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(3, len(traces), figsize=(6 * len(traces), 8), sharex=True, squeeze=False)
    for col, (name, r) in enumerate(traces):
        a, t0 = r["_a"], r["push_at_s"]
        sel = (a["t"] > t0 - 0.3) & (a["t"] < t0 + 1.2)
        x = a["t"][sel] - t0
        for k, leg in enumerate(LEGS):
            line, = axs[0, col].plot(x, a["f_n"][sel, k], lw=1, label=f"f_n {leg}")
            axs[0, col].plot(x, a["chi"][sel, k], "--", lw=0.7, color=line.get_color())
        roll_rate = np.gradient(a["base"][:, 3], a["t"])
        axs[1, col].plot(x, roll_rate[sel], lw=1)
        feet = foot_positions({k: a[k][sel] for k in ("t", "base", "joints")})
        stance = a["stance"][sel].astype(bool)
        margin = [support_margin(b[:2], f[s]) for b, f, s in zip(a["base"][sel], feet, stance)]
        axs[2, col].plot(x, 1e3 * np.asarray(margin), lw=1)
        axs[2, col].axhline(0, color="k", lw=0.6)
        axs[0, col].set(title=f"3 N at HL's swing onset\n{name}", ylabel="f_n (—), χ (--) (N)", ylim=(0, 40))
        axs[1, col].set(ylabel="roll rate (rad/s)")
        axs[2, col].set(xlabel="t − push (s)", ylabel="CoM to support polygon (mm, + inside)")
        for ax in axs[:, col]:
            ax.axvspan(0, 0.1, color="r", alpha=0.1)
            ax.grid(alpha=0.3)
        start, end = first_stance_after(a, "FL", t0)
        axs[0, col].axvspan(start - t0, (end if end is not None else t0 + 1.2) - t0, color="tab:orange", alpha=0.08,
                            label="FL's stance after the push")
        axs[0, col].legend(fontsize=7, ncol=3, loc="upper right")
    save(fig, path, dpi=110)

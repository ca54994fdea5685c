"""`quadruped experiment NAME`: the thesis's Chapter 4-5 experiments, ours beside the thesis's.

Trials run in the in-process runner (same cores as the nodes, no DDS; bit-identical to
the lock-step graph, test_graph.py), in parallel on the available cores. Each experiment
writes NAME.csv, NAME.png and NAME.md into --out.
"""
from __future__ import annotations

import csv
import math
import os
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from leg_controller.gait_metrics import WALK_BAND, is_walk
from quadruped_description.model import LEGS

from .configuration import legs_for

PUSH_AFTER = 5.0     # s: push at the first swing onset of the timing leg after this (steady state)
SETTLE = 2.0         # s after the push before the gait is judged
JUDGE = 4.0          # s of walking judged


# ------------------------------------------------------------------ one trial (picklable)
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


# ------------------------------------------------------------------ helpers
def _trials(out: Path, name: str, axes, duration: float, workers: int, pattern: str = "ref",
            coordination: bool = False, zipped: bool = False) -> list[dict]:
    """The experiments' one code path: a `quadruped sweep` of the axes, cached in OUT/.cache/NAME.cache
    (an experiment stopped half-way resumes; re-running one costs nothing)."""
    from .sweep import run_sweep
    return run_sweep(axes, out / ".cache" / name, pattern=pattern, duration=duration, coordination=coordination,
                     zipped=zipped, workers=workers, plot=False)


def largest_below_first_failure(pairs) -> float:
    """The thesis's "maximum supported": the largest value every value up to which succeeded (0 if the
    smallest failed). Survival is not always monotonic in the perturbation, so the whole grid is run
    rather than bisected, and push_survival / terrain_survival give the fuller picture."""
    last = 0.0
    for v, good in sorted(pairs):
        if not good:
            break
        last = v
    return last


def _fmt(x, spec=".3f"):
    return "-" if x is None else format(x, spec)


def _write(out: Path, name: str, header, rows, md: str):
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    (out / f"{name}.md").write_text(md)
    print(md)


def _slug(name: str) -> str:
    return name.replace(" + ", "_").replace(" ", "_")


# ------------------------------------------------------------------ Fig 5.4
PUSH_CONTROLLERS = ("phase exit", "load exit", "load exit + coordination")


def push_controllers(phi_tr: dict) -> dict:
    """Fig 5.4's three controllers as sweep axes (+ coordination): the phase-based stance exit with
    phi_cnd = the phi_tr measured in the unperturbed walk (Sec 5.2.3), the load exit, the load exit with
    the ascending coordination."""
    phase = [("stance_exit", ["phase"])] + [(f"{leg}.phi_cnd", [float(phi_tr[leg])]) for leg in LEGS]
    return {"phase exit": (phase, False), "load exit": ([], False), "load exit + coordination": ([], True)}


def fig5_4(out: Path, quick: bool, workers: int):
    phi_tr = run_trial({"legs": legs_for(), "duration": 12.0, "phase_at_liftoff": True})["phi_tr"]
    res = 4.0 if quick else 2.0
    forces = [float(f) for f in np.arange(res, 40.0 + 1e-9, res)]
    table = {}
    for cname, (extra, coord) in push_controllers(phi_tr).items():
        trials = _trials(out, f"fig5_4_{_slug(cname)}", [("push.leg", list(LEGS)), ("push.force", forces)] + extra,
                         PUSH_AFTER + 1.0 + SETTLE + JUDGE, workers, coordination=coord)
        for leg in LEGS:
            table[(cname, leg)] = largest_below_first_failure(
                [(r["push.force"], bool(r["walk"])) for r in trials if r["push.leg"] == leg])
    thesis = {"phase exit": "3-6 N at every timing", "load exit": "HL ~2 N (Fig 5.8-5.9); FL, HR, FR high "
              "(> 3x the phase exit; 15 N at FR rejected, Fig 5.6)", "load exit + coordination": "HL up to 25 N; others unchanged"}
    md = ["# Fig 5.4: maximum lateral push supported (N, 0.1 s toward the left at the swing onset of each leg)\n",
          f"Survived = no fall and the walk gait persists {SETTLE:.0f}-{SETTLE + JUDGE:.0f} s after the push "
          f"(gamma in [{WALK_BAND[0]}, {WALK_BAND[1]}], left/right roll extrema within 1.5x). Forces {res:g} to 40 N in steps of "
          f"{res:g} N; the value is the largest force below the first failure (0 = failed at {res:g} N). "
          f"phi_cnd = measured phi_tr: " + ", ".join(f"{k} {v:.2f}" for k, v in phi_tr.items())
          + " rad (thesis: 4.42 hind, 4.38 fore). The value depends on the grid where survival is not monotonic "
          "in the force: `quadruped experiment push_survival` gives survival over 5 onsets.\n",
          "| controller | HL | FL | HR | FR | thesis |", "|---|---|---|---|---|---|"]
    rows = []
    for cname in PUSH_CONTROLLERS:
        vals = [table[(cname, t)] for t in LEGS]
        rows.append([cname] + vals)
        md.append(f"| {cname} | " + " | ".join(f"{v:.1f}" for v in vals) + f" | {thesis[cname]} |")
    _write(out, "fig5_4", ["controller"] + list(LEGS), rows, "\n".join(md) + "\n")
    _bar_plot(out / "fig5_4.png", rows, LEGS, "maximum lateral force supported (N)",
              "Fig 5.4: resistance to lateral pushes by timing")
    return table


def _bar_plot(path, rows, cats, ylabel, title):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 4))
    w = 0.8 / len(rows)
    for i, r in enumerate(rows):
        ax.bar(np.arange(len(cats)) + i * w - 0.4 + w / 2, r[1:], w, label=r[0])
    ax.set_xticks(range(len(cats)), cats)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.legend(fontsize=8)
    ax.grid(axis="y", alpha=0.3)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


# ------------------------------------------------------------------ Table 5.2
TERRAINS = {  # name: (terrain type, key, upper bound, unit, trial duration, thesis REF w/o, REF with, LNG w/o, LNG with)
    "Foreleg": ("fore_step", "height", 0.04, "mm", 6.5, 16, 16, 9, 10),
    "Hind leg": ("hind_step", "height", 0.04, "mm", 9.0, 5, 20, 12, 20),
    "Lateral step": ("lateral_step", "height", 0.04, "mm", 12.0, 4, 14, 6, 10),
    "Up slope": ("slope", "angle_deg", 20.0, "deg", 12.0, 10, 10, 8, 8),
    "Down slope": ("slope", "angle_deg", -20.0, "deg", 12.0, -6, -12, -9, -10),
}
CONDITIONS = (("REF", False), ("REF", True), ("LNG", False), ("LNG", True))    # pattern, coordination


def _terrain_axes(name: str, n: int, onsets=None):
    """Sweep axes of one Table 5.2 terrain: its type, n magnitudes up to its bound, and optionally where
    it is met (``at_time`` of the single-leg steps, ``start_x`` of the lateral step and the slopes)."""
    ttype, key, top, *_ = TERRAINS[name]
    magnitudes = [float(v) for v in np.linspace(top / n, top, n)]
    axes = [("terrain.type", [ttype]), (f"terrain.{key}", magnitudes)]
    if onsets is not None:
        single = ttype in ("fore_step", "hind_step")
        axes.append((f"terrain.{'at_time' if single else 'start_x'}", onsets[single]))
    return axes


def table5_2(out: Path, quick: bool, workers: int):
    n = 8 if quick else 20
    table = {}
    for name, (ttype, key, top, unit, dur, *_t) in TERRAINS.items():
        for pname, coord in CONDITIONS:
            trials = _trials(out, f"table5_2_{_slug(name)}_{pname}_{int(coord)}", _terrain_axes(name, n), dur, workers,
                             pattern=pname.lower(), coordination=coord)
            table[(name, pname, coord)] = largest_below_first_failure(
                [(abs(r[f"terrain.{key}"]), not r["fell"]) for r in trials])
    md = ["# Table 5.2: maximum step height / slope handled without falling (ours / thesis)\n",
          "Largest value of an even grid (8 values up to 40 mm / 20 deg with --quick, 20 without) below the first "
          "fall. Steps met once appear at t = 5 s just ahead of the right hind / fore foot; the lateral step and "
          "slopes start 0.6 m ahead. `quadruped experiment terrain_survival` meets each at 5 places in the cycle.\n",
          "| terrain | REF without | REF with | LNG without | LNG with |", "|---|---|---|---|---|"]
    rows = []
    for name, (ttype, key, top, unit, dur, *thesis) in TERRAINS.items():
        sign = -1.0 if top < 0 else 1.0
        scale = 1000.0 if unit == "mm" else 1.0
        vals = [sign * table[(name, p, c)] * scale for p, c in CONDITIONS]
        rows.append([name, unit] + vals + thesis)
        md.append(f"| {name} ({unit}) | " + " | ".join(f"{v:.1f} / {t}" for v, t in zip(vals, thesis)) + " |")
    _write(out, "table5_2", ["terrain", "unit", "REF_without", "REF_with", "LNG_without", "LNG_with",
                             "thesis_REF_without", "thesis_REF_with", "thesis_LNG_without", "thesis_LNG_with"],
           rows, "\n".join(md) + "\n")
    conditions = ("REF without", "REF with", "LNG without", "LNG with")
    _bar_plot(out / "table5_2.png", [[c] + [abs(r[2 + i]) for r in rows] for i, c in enumerate(conditions)],
              [r[0] for r in rows], "max height (mm) / |slope| (deg)", "Table 5.2: uneven terrain")
    return table


def terrain_survival(out: Path, quick: bool, workers: int):
    """Table 5.2 without the luck of where the obstacle is met: each step / slope at 5 places spread over
    one cycle (the single-leg steps appear at 5.00, 5.08, ... 5.32 s, i.e. at 5 phases of the 0.39 s REF
    cycle; the lateral step and the slopes start at 0.600, 0.615, ... 0.660 m, over one 0.073 m REF stride),
    and the fraction that did not fall."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    n = 5 if quick else 10
    onsets = {True: [round(5.0 + 0.08 * k, 2) for k in range(5)], False: [round(0.6 + 0.015 * k, 3) for k in range(5)]}
    rows, curves = [], {}
    for name, (ttype, key, top, unit, dur, *thesis) in TERRAINS.items():
        scale = 1000.0 if unit == "mm" else 1.0
        axes = _terrain_axes(name, n, onsets)
        for (pname, coord), th in zip(CONDITIONS, thesis):
            trials = _trials(out, f"terrain_{_slug(name)}_{pname}_{int(coord)}", axes, dur + 0.4, workers,
                             pattern=pname.lower(), coordination=coord)
            pts = []
            for m in axes[1][1]:
                ok = [not r["fell"] for r in trials if r[f"terrain.{key}"] == m]
                pts.append((abs(m) * scale, sum(ok) / len(ok)))
            curves[(name, pname, coord)] = (pts, th)
            every = largest_below_first_failure([(m, frac == 1.0) for m, frac in pts])
            half = next((m for m, frac in pts if frac < 0.5), None)
            rows.append([name, unit, f"{pname} {'with' if coord else 'without'}", every, half, th])
    fig, axs = plt.subplots(1, len(TERRAINS), figsize=(16, 3.4))
    for ax, name in zip(axs, TERRAINS):
        for pname, coord in CONDITIONS:
            pts, th = curves[(name, pname, coord)]
            m, frac = zip(*pts)
            ax.plot(m, frac, "o-", ms=3, label=f"{pname} {'with' if coord else 'without'}")
            ax.axvline(abs(th), ls=":", color=ax.lines[-1].get_color(), lw=1)
        ax.set_title(name, fontsize=9)
        ax.set_xlabel(TERRAINS[name][3])
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("did not fall (of 5 places)")
    axs[0].legend(fontsize=7)
    fig.suptitle("Uneven terrain (Table 5.2) met at 5 places in the cycle (dotted: the thesis's values)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "terrain_survival.png", dpi=110)
    plt.close(fig)
    md = ["# Table 5.2 as survival over 5 places in the cycle\n", (terrain_survival.__doc__ or "").split("\n\n")[0]
          .replace("\n    ", " ").strip() + f" {n} magnitudes per terrain.\n",
          "| terrain | condition | largest survived at all 5 places, and all below (ours) | first survived at fewer than "
          "half | thesis |", "|---|---|---|---|---|"]
    md += [f"| {r[0]} ({r[1]}) | {r[2]} | {r[3]:g} | {'-' if r[4] is None else format(r[4], 'g')} | {r[5]} |" for r in rows]
    _write(out, "terrain_survival", ["terrain", "unit", "condition", "max_all_places", "below_half", "thesis"],
           rows, "\n".join(md) + "\n")
    return rows


# ------------------------------------------------------------------ Chapter 4 sweeps
def _sweep(name, values, make_sets, xlabel, out, workers, thesis_note, duration=20.0, thesis=None):
    """A Chapter 4 curve: one trial per value, the leg settings ``make_sets(value)`` (zipped axes)."""
    sets = [make_sets(v) for v in values]
    axes = [(k, [s[k] for s in sets]) for k in sets[0]]
    table = _trials(out, name, axes, duration, workers, zipped=True)
    head = f"| {xlabel} | fell | T_tot (s) | gamma | beta HL | beta FL | Theta (rad) | I_r | speed (m/s) |"
    if thesis:
        head += " thesis |"
    md = [f"# {name}\n", thesis_note + "\n", head, "|---" * (head.count("|") - 1) + "|"]
    rows = []
    for v, r in zip(values, table):
        rows.append([v, r["fell"], r["T_tot_s"], r["gamma"], r["beta_HL"], r["beta_FL"],
                     r["roll_amplitude_rad"], r["regularity_index"], r["speed_mps"]])
        md.append(f"| {v} | {r['fell']} | " + " | ".join(_fmt(x) for x in rows[-1][2:]) + " |"
                  + (f" {thesis(v)} |" if thesis else ""))
    _write(out, name, [xlabel, "fell", "T_tot_s", "gamma", "beta_HL", "beta_FL", "Theta_rad", "I_r", "speed_mps"],
           rows, "\n".join(md) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.2))
    arr = np.array([[r[0]] + [math.nan if x is None else float(x) for x in r[2:]] for r in rows])
    for ax, col, lab in zip(axes, (2, 3, 5, 7), ("gamma", "duty ratio beta (HL, FL)", "roll amplitude Theta (rad)",
                                                   "speed (m/s)")):
        ax.plot(arr[:, 0], arr[:, col], "o-", label="HL" if col == 3 else None)
        if col == 3:
            ax.plot(arr[:, 0], arr[:, 4], "s--", label="FL")
            ax.legend(fontsize=8)
        ax.set_xlabel(xlabel)
        ax.set_ylabel(lab)
        ax.grid(alpha=0.3)
    fig.suptitle(name)
    fig.tight_layout()
    fig.savefig(out / f"{name}.png", dpi=110)
    plt.close(fig)
    return rows


def fig4_7(out, quick, workers):
    vals = [0.0, 0.005, 0.01, 0.015, 0.02] if quick else [0.0, 0.0025, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025]
    return _sweep("fig4_7", vals, lambda v: {"FL.dy_aep": v, "FR.dy_aep": v}, "dy_AEP fore (m)", out,
                  workers, "Thesis (Fig 4.7, dy_AEP hind = 0): gamma rises with dy_AEP fore while Theta is small, "
                  "then falls; Theta grows; Table 4.3 point (0.01 m): gamma = 0.216.")


def fig4_8(out, quick, workers):
    vals = [0.5, 1.0, 1.5, 2.0] if quick else [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
    return _sweep("fig4_8", vals, lambda v: {"c": v}, "c (knee/ankle stance)", out, workers,
                  "Thesis (Fig 4.8): beta falls as c rises; Theta rises; gamma falls toward a pace.")


def fig4_10(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10", vals, lambda v: {"T_sw": v}, "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35) with dy_AEP and gain "
                  "adjustments (Fig 4.11), Theta ~ T_tot^2. Here without the adjustments (fig4_10_adjusted has them).")


# Fig 4.11's adjustments, derived from the text the way config/lng.yaml is: the cyclic period the thesis
# reached at each T_sw from the points its text gives (0.30 s at T_sw 0.10 and 0.88 s at 0.35, Sec 4.6.1;
# 0.408 s at 0.15, Fig 4.11's T_ref; 0.63 s at 0.25, LNG in Sec 5.2.3), linear between them; then the
# knee/ankle stance gains c = c_ref (T_ref / T_tot)^2 with c_ref 1.1, T_ref 0.408 s (Fig 4.11(b): "roughly
# proportional to the inverse of the square of the cyclic period") and the forelegs' dy_AEP linear in the
# period through Table 4.3's point, 0.01 m x T_tot / 0.40 s (Fig 4.11(a)). The text says c_per of the
# forelegs "decreases slightly less" than the hind legs' without a number: one c for all four here.
THESIS_PERIOD = ((0.10, 0.30), (0.15, 0.408), (0.25, 0.63), (0.35, 0.88))


def thesis_period(T_sw: float) -> float:
    return float(np.interp(T_sw, [a for a, _ in THESIS_PERIOD], [b for _, b in THESIS_PERIOD]))


def period_adjustments(T: float) -> dict:
    """Fig 4.11: the settings that keep a walk of cyclic period T (s): c = 1.1 (0.408/T)^2, dy_AEP fore 0.01 T/0.40."""
    dy = 0.01 * T / 0.40
    return {"c": 1.1 * (0.408 / T) ** 2, "FL.dy_aep": dy, "FR.dy_aep": dy}


def fig4_11_adjustments(T_sw: float) -> dict:
    return period_adjustments(thesis_period(T_sw))


def fig4_10_adjusted(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10_adjusted", vals, lambda v: {"T_sw": v, **fig4_11_adjustments(v)},
                  "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35), a walk with gamma ~ 0.20 "
                  "and beta 0.65-0.70, with the Fig 4.11 adjustments. Here with those adjustments derived from "
                  "the text (c = 1.1 (0.408/T_tot)^2, dy_AEP fore = 0.01 m T_tot/0.40 s, T_tot the thesis's).",
                  thesis=lambda v: f"T_tot {thesis_period(v):.3f} s, a walk")


def fig4_15(out, quick, workers):
    vals = [0.55, 0.65, 0.75] if quick else [0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
    return _sweep("fig4_15", vals, lambda v: {"beta": v}, "beta^", out, workers,
                  "Thesis (Fig 4.15, T_sw 0.15 s): speed rises as beta^ falls, up to ~0.5 m/s at beta^ 0.50 with "
                  "adjustments (0.08-0.72 m/s over all T_sw). Here without the adjustments (fig4_15_adjusted has them).")


# Fig 4.14's adjustments, derived from the text: "Decreasing dy_AEP^F and increasing the gains, as beta^ is
# reduced" (Sec 4.6.2), with c_spd multiplying Fig 4.11's c_per. The text gives no numbers; lowering beta^
# shortens the cyclic period (Fig 4.12(a)), so we apply Fig 4.11's own rules (gains ~ 1/T^2, dy_AEP^F ~ T)
# to that shortening: with r(beta^) = T_tot(beta^) / T_tot(0.75) measured on the Table 4.3 walk (T_sw 0.15 s,
# no adjustment), c_spd = 1 / r^2 and dy_AEP^F x r. Both go the way the text says; at beta^ 0.75 nothing moves.
def fig4_15_adjusted(out, quick, workers):
    betas = [0.50, 0.60, 0.70, 0.75] if quick else [0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
    swings = [0.15, 0.25, 0.35]
    base = _trials(out, "fig4_15_periods", [("beta", betas)], 20.0, workers)
    period = {b: r["T_tot_s"] for b, r in zip(betas, base)}
    ratio = {b: period[b] / period[0.75] for b in betas}
    points = [(s, b) for s in swings for b in betas]

    def settings(s, b):
        adj = period_adjustments(thesis_period(s) * ratio[b])
        return {"T_sw": s, "beta": b, **adj}

    sets = [settings(s, b) for s, b in points]
    table = _trials(out, "fig4_15_adjusted", [(k, [x[k] for x in sets]) for k in sets[0]], 20.0, workers, zipped=True)
    md = ["# fig4_15_adjusted\n",
          "Thesis (Sec 4.6.2, Fig 4.14-4.15): with the adjustments, stable walking for beta^ in [0.50, 0.75] at every "
          "T_sw of Sec 4.6.1, speeds 0.08-0.72 m/s. Here: Fig 4.11's adjustments for the thesis's period at T_sw "
          "(as fig4_10_adjusted), times Fig 4.14's, derived from the text: r = T_tot(beta^)/T_tot(0.75) measured on the "
          "Table 4.3 walk (" + ", ".join(f"{b:g}: {ratio[b]:.3f}" for b in betas) + "), c_spd = 1/r^2, dy_AEP^F x r.\n",
          "| T_sw (s) | beta^ | c | dy_AEP fore (m) | fell | walk | T_tot (s) | gamma | beta HL | beta FL | I_r | speed (m/s) |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows = []
    for (s, b), x, r in zip(points, sets, table):
        rows.append([s, b, x["c"], x["FL.dy_aep"], r["fell"], r["walk"], r["T_tot_s"], r["gamma"], r["beta_HL"],
                     r["beta_FL"], r["regularity_index"], r["speed_mps"]])
        md.append(f"| {s:g} | {b:g} | {x['c']:.3f} | {x['FL.dy_aep']:.4f} | {r['fell']} | {r['walk']} | "
                  + " | ".join(_fmt(v) for v in rows[-1][6:]) + " |")
    walks = [r for r in rows if r[5]]
    if walks:
        md.append(f"\nWalks: {len(walks)} of {len(rows)}; speed {min(r[11] for r in walks):.3f}-"
                  f"{max(r[11] for r in walks):.3f} m/s (thesis 0.08-0.72).")
    _write(out, "fig4_15_adjusted", ["T_sw", "beta", "c", "dy_aep_fore", "fell", "walk", "T_tot_s", "gamma", "beta_HL",
                                     "beta_FL", "I_r", "speed_mps"], rows, "\n".join(md) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 3, figsize=(12, 3.3))
    for s in swings:
        sel = [r for r in rows if r[0] == s]
        for ax, col, lab in zip(axs, (11, 7, 10), ("speed (m/s)", "gamma", "I_r")):
            line, = ax.plot([r[1] for r in sel], [math.nan if r[col] is None else r[col] for r in sel], "o-",
                            label=f"T_sw {s:g} s")
            ax.plot([r[1] for r in sel if not r[5]], [0.03 + 0.04 * swings.index(s)] * sum(not r[5] for r in sel), "x",
                    color=line.get_color(), ms=8, transform=ax.get_xaxis_transform())     # along the bottom
            ax.set_xlabel("beta^")
            ax.set_ylabel(lab)
            ax.grid(alpha=0.3)
    axs[0].legend(fontsize=8)
    axs[1].axhspan(*WALK_BAND, color="g", alpha=0.08)
    fig.suptitle("Fig 4.15 with the Fig 4.14 adjustments (x along the bottom: not a walk at that beta^)")
    fig.tight_layout()
    fig.savefig(out / "fig4_15_adjusted.png", dpi=110)
    plt.close(fig)
    return rows


# ------------------------------------------------------------------ ablation of the model's open choices
ABLATION = {   # choice: (sweep key, values (ours marked in OURS), unit)
    "friction": ("sim.friction", (0.6, 1.0, 1.4), ""),
    "contact damping": ("sim.contact_damping", (1000.0, 2000.0, 4000.0), "N s/m"),
    "contact stiffness": ("sim.contact_stiffness", (15000.0, 30000.0, 60000.0), "N/m"),
    "torque limit": ("sim.torque_limit", (10.0, 20.0, 40.0), "N m"),
    "hip placement from the trunk's centre": ("model.hip_x", (0.085, 0.10, 0.115), "m"),
    "trunk inertia (factor)": ("model.trunk_inertia_scale", (0.5, 1.0, 2.0, 4.0), ""),
    "foot sphere radius": ("model.sensor_radius", (0.010, 0.015, 0.020), "m"),
    "foot sphere mass": ("model.sensor_mass", (0.025, 0.05, 0.10), "kg"),
}
OURS = {"sim.friction": 1.0, "sim.contact_damping": 2000.0, "sim.contact_stiffness": 30000.0, "sim.torque_limit": 20.0,
        "model.hip_x": 0.115, "model.trunk_inertia_scale": 1.0, "model.sensor_radius": 0.015, "model.sensor_mass": 0.05}


def ablation(out: Path, quick: bool, workers: int):
    """Sec 4.5's REF walk (Table 4.3 unchanged, 20 s) under each model choice the thesis does not fix, each
    at c = 0.75, 1.0, 1.25: beta, gamma, Theta at c = 1 and the sign of dTheta/dc (thesis: beta 0.686, Theta
    rises with c, Fig 4.8)."""
    cs = [0.75, 1.0, 1.25]
    md = ["# Ablation over the model choices the thesis does not fix (REF, Table 4.3 unchanged, 20 s)\n",
          "`quadruped experiment ablation`: for each choice, `quadruped sweep --set KEY=... --set c=0.75,1.0,1.25`; "
          "beta, gamma, Theta at c = 1 (steady state from 3 s), Theta at c = 0.75 -> 1.25 for the sign of dTheta/dc. "
          "Thesis: beta 0.686, gamma 0.216; Theta rises with c (Fig 4.8). Raw rows: results/ablation.csv.\n",
          "| choice | value | beta hind / fore | gamma | Theta (rad) | Theta, c 0.75 -> 1.25 | dTheta/dc |",
          "|---|---|---|---|---|---|---|"]
    rows = []
    for name, (key, values, unit) in ABLATION.items():
        trials = _trials(out, f"ablation_{key}", [(key, list(values)), ("c", cs)], 20.0, workers)
        for v in values:
            at = {r["c"]: r for r in trials if r[key] == v}
            r, lo, hi = at[1.0], at[0.75], at[1.25]
            th = [x["roll_amplitude_rad"] for x in (lo, hi)]
            sign = "-" if None in th else ("+" if th[1] > th[0] else "−")
            label = f"{v:g}{' ' + unit if unit else ''}" + (" (ours)" if OURS[key] == v else "")
            rows.append([name, key, v, r["fell"], r["beta_hind"], r["beta_fore"], r["gamma"], r["roll_amplitude_rad"],
                         th[0], th[1], sign])
            md.append(f"| {name} | {label} | {_fmt(r['beta_hind'])} / {_fmt(r['beta_fore'])} | {_fmt(r['gamma'])} | "
                      f"{_fmt(r['roll_amplitude_rad'], '.4f')} | {_fmt(th[0], '.4f')} -> {_fmt(th[1], '.4f')} | {sign} |")
    _write(out, "ablation", ["choice", "key", "value", "fell", "beta_hind", "beta_fore", "gamma", "Theta_rad",
                             "Theta_c0.75", "Theta_c1.25", "dTheta_dc"], rows, "\n".join(md) + "\n")
    return rows


# ------------------------------------------------------------------ frozen controllers (not in the thesis)
FREEZE_VARIANTS = {   # name: (what the simulator gives the lost leg, the controller's step limit)
    "hold, no step limit (first round)": ("hold", None),
    "hold, step limit": ("hold", -1),
    "App. D posture, no step limit": ("stand", None),
    "App. D posture, step limit (now)": ("stand", -1),
}


def freeze_trial(job) -> bool:
    """One leg's controller frozen for a while in the REF walk (8 s): did the robot fall?"""
    from . import inprocess
    leg, start, duration, lost_leg, max_step = job
    series = inprocess.run(legs_for(), duration=8.0, freeze=(leg, start, duration), lost_leg=lost_leg,
                           max_step_ns=max_step)
    return bool(series.summary()["fell"] or series.t[-1] < 8.0 - 1e-6)


def freeze(out: Path, quick: bool, workers: int):
    """A leg controller that stops answering (SIGSTOP) for 0.5 or 1 s, at 8 onsets a cycle apart per leg:
    fall rate for what the simulator does with the lost leg and whether the controller limits its step
    when it resumes."""
    from tqdm import tqdm
    onsets = [4.0 + 0.049 * m for m in range(4 if quick else 8)]
    durations = (0.5, 1.0)
    jobs = [(leg, t, d, *v) for v in FREEZE_VARIANTS.values() for d in durations for leg in LEGS for t in onsets]
    with ProcessPoolExecutor(max_workers=workers) as ex:
        fell = list(tqdm(ex.map(freeze_trial, jobs), total=len(jobs), desc="freeze trials", unit="trial"))
    per = len(LEGS) * len(onsets)
    rows, k = [], 0
    for name in FREEZE_VARIANTS:
        counts = []
        for _ in durations:
            counts.append(sum(fell[k:k + per]))
            k += per
        rows.append([name] + counts + [sum(counts)])
    md = ["# Frozen leg controller: falls of the REF walk (in-process, lock-step)\n",
          f"One leg's controller answers nothing for 0.5 s or 1 s of sim time from one of {len(onsets)} onsets "
          f"({onsets[0]:g} s on, 49 ms apart, i.e. spread over a cycle) on each of the 4 legs: {per} freezes per "
          "duration. The simulator gives the lost leg its last command ('hold') or the App. D posture with Table 4.3's "
          "stance gains; when the controller answers again it steps either the whole gap at once (no step limit, the "
          "first round) or at most 5 control periods (lockstep.MAX_STEP_PERIODS).\n",
          "| simulator / controller | falls, 0.5 s | falls, 1 s | all |", "|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} / {per} | {r[2]} / {per} | {r[3]} / {2 * per} |" for r in rows]
    _write(out, "freeze", ["variant", "falls_0.5s", "falls_1s", "falls"], rows, "\n".join(md) + "\n")
    _bar_plot(out / "freeze.png", [[r[0]] + r[1:3] for r in rows], [f"{d:g} s freeze" for d in durations],
              f"falls (of {per})", "Frozen leg controller: falls of the REF walk")


# ------------------------------------------------------------------ push survival (Fig 5.4 without the grid's luck)
PUSH_THESIS = {"phase exit": {leg: 4.5 for leg in LEGS},                   # "3-6 N at every timing"
               "load exit": {"HL": 2.0}, "load exit + coordination": {"HL": 25.0}}


def push_survival(out: Path, quick: bool, workers: int):
    """Fig 5.4 as survival curves: for each force, pushes at the 1st to 5th swing onset of the timing leg
    after 5 s (each starts from another state of the cycle), and the fraction that survived (Sec 5.2.3:
    no fall, the walk persists); runs on quadruped sweep (cached in OUT/.cache)."""
    from .sweep import parse_axis
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    forces = parse_axis("push.force=4:24:4" if quick else "push.force=2:30:2")
    cycles = ("push.cycle", [1, 2, 3, 4, 5])
    phi_tr = run_trial({"legs": legs_for(), "duration": 20.0, "phase_at_liftoff": True})["phi_tr"]   # as fig5_4
    rows, curves = [], {}
    for name, (extra, coord) in push_controllers(phi_tr).items():
        table = _trials(out, f"push_{_slug(name)}", [("push.leg", list(LEGS)), forces, cycles] + extra, 14.0, workers,
                        coordination=coord)
        for leg in LEGS:
            pts = []
            for f in forces[1]:
                ok = [bool(r["walk"]) for r in table if r["push.leg"] == leg and r["push.force"] == f]
                pts.append((f, sum(ok) / len(ok)))
            curves[(name, leg)] = pts
            every = [f for f, frac in pts if frac == 1.0]
            last_all = largest_below_first_failure([(f, frac == 1.0) for f, frac in pts])
            half = next((f for f, frac in pts if frac < 0.5), None)
            rows.append([name, leg, last_all, max(every) if every else 0.0, half])
    fig, axs = plt.subplots(1, 4, figsize=(14, 3.4), sharey=True)
    for ax, leg in zip(axs, LEGS):
        for name in PUSH_CONTROLLERS:
            f, frac = zip(*curves[(name, leg)])
            ax.plot(f, frac, "o-", ms=3, label=name)
            if leg in PUSH_THESIS[name]:
                ax.axvline(PUSH_THESIS[name][leg], ls=":", color=ax.lines[-1].get_color(), lw=1)
        ax.set_title(f"push at {leg} swing onset", fontsize=9)
        ax.set_xlabel("force toward the left (N), 0.1 s")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("survived (of 5 onsets)")
    axs[0].legend(fontsize=7)
    fig.suptitle("Lateral pushes: survival over 5 swing onsets (dotted: the thesis's single values)", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "push_survival.png", dpi=110)
    plt.close(fig)
    md = ["# Lateral pushes (Fig 5.4) as survival over 5 swing onsets\n",
          "Each force is applied for 0.1 s toward the left at the 1st, 2nd, ... 5th swing onset of the timing leg "
          "after 5 s (14 s trials); survived = no fall and the walk persists 2-6 s after the push (Sec 5.2.3). "
          f"Forces {forces[1][0]:g} to {forces[1][-1]:g} N. Phase exit: phi_cnd = the measured phi_tr, "
          + ", ".join(f"{k} {v:.4f}" for k, v in phi_tr.items()) + " rad (as fig5_4).\n",
          "| controller | leg | largest force survived at every onset, every force below too (N) | largest force survived "
          "at every onset (N) | first force survived at fewer than half the onsets (N) |", "|---|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]:g} | {r[3]:g} | {'-' if r[4] is None else format(r[4], 'g')} |" for r in rows]
    _write(out, "push_survival", ["controller", "leg", "max_all_onsets_monotone", "max_all_onsets", "below_half"],
           rows, "\n".join(md) + "\n")
    return rows


# ------------------------------------------------------------------ the Tegotae controller (issue: beyond the thesis)
GAIT_COLOURS = {"walk": "tab:green", "trot": "tab:blue", "pace": "tab:orange", "bound": "tab:purple",
                "pronk": "tab:pink", "gallop": "tab:red", "irregular": "tab:gray", "fell": "black"}


def tegotae_gaits(out: Path, quick: bool, workers: int):
    """The gaits the Tegotae controller finds on the thesis's model over omega and sigma (20 s, in-process, the
    gait judged from 5 s), classified from the touchdown phases (gait_metrics.GAITS: each of FL, HR, FR within
    0.1 cycle of a template and consistent over the cycles, else irregular); a gait diagram per regime; speed and
    mechanical cost of transport beside the thesis controller's at matched speeds."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from . import figures, inprocess
    from .configuration import legs_for as legs

    omegas = [8.0, 12.5, 15.7, 20.0, 30.0] if quick else [6.0, 8.0, 10.0, 12.5, 15.7, 20.0, 25.0, 30.0, 40.0]
    sigmas = [1.0, 3.0] if quick else [0.5, 1.0, 2.0, 3.0, 4.0, 6.0]
    judge = 5.0
    run = _trials(out, "tegotae_gaits", [("omega", omegas), ("sigma", sigmas), ("controller", ["tegotae"])], 20.0,
                  workers)
    # the thesis controller over its own speed range: Fig 4.15's beta^ at T_sw 0.15 and Fig 4.10's T_sw with
    # the Fig 4.11 adjustments (as fig4_15 and fig4_10_adjusted)
    betas = [0.5, 0.55, 0.6, 0.65, 0.7, 0.75]
    swings = [0.10, 0.125, 0.20, 0.25]
    sets = [{"beta": b} for b in betas] + [{"T_sw": t, **fig4_11_adjustments(t)} for t in swings]
    keys = sorted({k for x in sets for k in x})
    base = legs_for()
    full = [{k: x.get(k, base["FL" if k.startswith("FL") else "FR" if k.startswith("FR") else "HL"][k.split(".")[-1]])
             for k in keys} for x in sets]
    thesis = _trials(out, "tegotae_gaits_thesis", [(k, [x[k] for x in full]) for k in keys], 20.0, workers, zipped=True)
    rows = []
    for r in run:
        rows.append(["tegotae", r["omega"], r["sigma"], r["gait"], r["fell"], r["T_tot_s"],
                     _mean_of(r, ("beta_HL", "beta_FL", "beta_HR", "beta_FR")), r["phase_FL"], r["phase_HR"], r["phase_FR"],
                     r["speed_mps"], r["cost_of_transport"]])
    for x, r in zip(sets, thesis):
        rows.append(["thesis " + ", ".join(f"{k}={v:.4g}" for k, v in x.items() if "." not in k and k != "c"), None, None,
                     r["gait"], r["fell"], r["T_tot_s"], _mean_of(r, ("beta_HL", "beta_FL", "beta_HR", "beta_FR")),
                     r["phase_FL"], r["phase_HR"], r["phase_FR"], r["speed_mps"], r["cost_of_transport"]])
    header = ["controller", "omega", "sigma", "gait", "fell", "T_tot_s", "beta_mean", "phase_FL", "phase_HR",
              "phase_FR", "speed_mps", "cost_of_transport"]
    found = {}
    for r in run:
        found.setdefault(r["gait"], []).append((r["omega"], r["sigma"]))
    md = ["# Tegotae controller: the gaits over omega and sigma (ours, the thesis's model)\n",
          (tegotae_gaits.__doc__ or "").split("\n\n")[0].replace("\n    ", " ").strip()
          + " Touchdown here is the start of the stance half of the Tegotae phase (phi = pi). Relative phases: touchdown "
          "of FL, HR, FR after HL, in cycles (walk 0.25/0.5/0.75, trot 0.5/0.5/0, pace 0/0.5/0.5, bound 0.5/0/0.5).\n",
          "Gaits found: " + "; ".join(f"{g} at {len(v)} of {len(run)} (omega, sigma) points" + (
              f" (omega {min(o for o, _ in v):g}-{max(o for o, _ in v):g} rad/s)" if v else "")
              for g, v in sorted(found.items())) + ".\n",
          "| controller | omega (rad/s) | sigma (rad/(N s)) | gait | fell | T_tot (s) | beta | FL | HR | FR | speed (m/s) | CoT |",
          "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append("| " + " | ".join("-" if v is None else (f"{v:.3f}" if isinstance(v, float) else str(v)) for v in r)
                  + " |")
    # matched speeds: each Tegotae run that did not fall beside the thesis run of the nearest speed
    md += ["\n## Matched speeds (cost of transport = joint work / (m g distance))\n",
           "| speed Tegotae (m/s) | CoT Tegotae | gait | speed thesis (m/s) | CoT thesis | gait | thesis setting |",
           "|---|---|---|---|---|---|---|"]
    ok_thesis = [(x, r) for x, r in zip(sets, thesis) if not r["fell"] and r["speed_mps"] and r["cost_of_transport"]]
    matched = []
    for r in run:
        if r["fell"] or not r["speed_mps"] or r["cost_of_transport"] is None or not ok_thesis:
            continue
        x, t = min(ok_thesis, key=lambda p: abs(p[1]["speed_mps"] - r["speed_mps"]))
        if abs(t["speed_mps"] - r["speed_mps"]) <= 0.15 * r["speed_mps"]:
            matched.append((r, t, x))
    for r, t, x in sorted(matched, key=lambda m: m[0]["speed_mps"]):
        md.append(f"| {r['speed_mps']:.3f} (omega {r['omega']:g}, sigma {r['sigma']:g}) | {r['cost_of_transport']:.2f} | "
                  f"{r['gait']} | {t['speed_mps']:.3f} | {t['cost_of_transport']:.2f} | {t['gait']} | "
                  + ", ".join(f"{k}={v:.3g}" for k, v in x.items() if "." not in k) + " |")
    if not matched:
        md.append("| - | - | - | - | - | - | no Tegotae run within 15 % of a thesis speed |")
    _write(out, "tegotae_gaits", header, rows, "\n".join(md) + "\n")
    # the gait map
    fig, axs = plt.subplots(1, 2, figsize=(12, 4))
    for r in run:
        axs[0].scatter(r["omega"], r["sigma"], s=140, color=GAIT_COLOURS.get(r["gait"], "k"), marker="s")
    for g, c in GAIT_COLOURS.items():
        if g in found:
            axs[0].scatter([], [], color=c, marker="s", label=g)
    axs[0].set_xlabel("omega (rad/s)")
    axs[0].set_ylabel("sigma (rad/(N s))")
    axs[0].set_title("Tegotae: gait by (omega, sigma), 20 s trials")
    axs[0].legend(fontsize=8)
    for label, data, mk in (("Tegotae", run, "o"), ("thesis", thesis, "s")):
        pts = [(r["speed_mps"], r["cost_of_transport"]) for r in data if not r["fell"] and r["cost_of_transport"]]
        if pts:
            axs[1].plot(*zip(*sorted(pts)), mk, label=label)
    axs[1].set_xlabel("speed (m/s)")
    axs[1].set_ylabel("cost of transport")
    axs[1].set_title("mechanical cost of transport")
    axs[1].grid(alpha=0.3)
    axs[1].legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(out / "tegotae_gaits.png", dpi=110)
    plt.close(fig)
    # a gait diagram per regime (the first point of each)
    for g, points in found.items():
        if g == "fell":
            continue
        o, sg = points[len(points) // 2]
        series = inprocess.run(legs(sets={"omega": o, "sigma": sg}, controllers=["tegotae"]), duration=20.0)
        summ = series.summary(t_start=judge)
        figures.gait_diagram(series, summ, out / f"tegotae_gait_{g}.png")
    return rows


def _mean_of(r, keys):
    xs = [r[k] for k in keys if r.get(k) is not None]
    return sum(xs) / len(xs) if xs else None


def tegotae_push(out: Path, quick: bool, workers: int):
    """Fig 5.4's protocol for the Tegotae controller beside the thesis's load exit: a 0.1 s push toward the left
    at the 1st-5th swing onset of each leg after 5 s, 14 s trials; survived = no fall, and (second table) the gait
    after the push is the one each controller walks without it (walk for the thesis's, the Tegotae's own class)."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .sweep import parse_axis
    forces = parse_axis("push.force=4:24:4" if quick else "push.force=2:30:2")
    cycles = ("push.cycle", [1, 2, 3, 4, 5])
    unpushed = {name: run_trial({"legs": legs_for(controllers=c), "duration": 14.0, "judge_from": 7.0})["gait"]
                for name, c in (("thesis (load exit)", []), ("tegotae", ["tegotae"]))}
    rows, curves = [], {}
    for name, c in (("thesis (load exit)", []), ("tegotae", ["tegotae"])):
        table = _trials(out, f"tegotae_push_{'thesis' if c == [] else 'tegotae'}",
                        [("push.leg", list(LEGS)), forces, cycles] + ([("controller", ["tegotae"])] if c else []), 14.0,
                        workers)
        for leg in LEGS:
            pts = []
            for f in forces[1]:
                sel = [r for r in table if r["push.leg"] == leg and r["push.force"] == f]
                pts.append((f, sum(not r["fell"] for r in sel) / len(sel),
                            sum((not r["fell"]) and r["gait"] == unpushed[name] for r in sel) / len(sel)))
            curves[(name, leg)] = pts
            rows.append([name, leg, largest_below_first_failure([(f, up == 1.0) for f, up, _ in pts]),
                         largest_below_first_failure([(f, same == 1.0) for f, _, same in pts])])
    fig, axs = plt.subplots(1, 4, figsize=(14, 3.4), sharey=True)
    for ax, leg in zip(axs, LEGS):
        for name in unpushed:
            f, up, same = zip(*curves[(name, leg)])
            line, = ax.plot(f, up, "o-", ms=3, label=f"{name}: no fall")
            ax.plot(f, same, "x--", ms=4, color=line.get_color(), label=f"{name}: its gait kept")
        ax.set_title(f"push at {leg} swing onset", fontsize=9)
        ax.set_xlabel("force toward the left (N), 0.1 s")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("fraction of 5 onsets")
    axs[0].legend(fontsize=6)
    fig.suptitle("Lateral pushes (Fig 5.4's protocol): thesis controller and Tegotae controller", fontsize=10)
    fig.tight_layout()
    fig.savefig(out / "tegotae_push.png", dpi=110)
    plt.close(fig)
    md = ["# Lateral pushes (Fig 5.4's protocol): the thesis's load exit and the Tegotae controller\n",
          (tegotae_push.__doc__ or "").split("\n\n")[0].replace("\n    ", " ").strip()
          + f" Forces {forces[1][0]:g}-{forces[1][-1]:g} N. Unpushed gaits (7-14 s): "
          + ", ".join(f"{k} {v}" for k, v in unpushed.items()) + ".\n",
          "| controller | push timing leg | largest force with no fall at every onset, and below (N) | largest force "
          "keeping its gait at every onset, and below (N) |", "|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]:g} | {r[3]:g} |" for r in rows]
    _write(out, "tegotae_push", ["controller", "leg", "max_no_fall", "max_gait_kept"], rows, "\n".join(md) + "\n")
    return rows


EXPERIMENTS = {"fig4_7": fig4_7, "fig4_8": fig4_8, "fig4_10": fig4_10, "fig4_10_adjusted": fig4_10_adjusted,
               "fig4_15": fig4_15, "fig4_15_adjusted": fig4_15_adjusted, "fig5_4": fig5_4, "push_survival": push_survival,
               "table5_2": table5_2, "terrain_survival": terrain_survival, "ablation": ablation, "freeze": freeze,
               "tegotae_gaits": tegotae_gaits, "tegotae_push": tegotae_push}


def run(name: str, out: Path, quick: bool = False, workers: int | None = None):
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}: choose from {', '.join(EXPERIMENTS)}")
    return EXPERIMENTS[name](Path(out), quick, workers or os.cpu_count() or 1)

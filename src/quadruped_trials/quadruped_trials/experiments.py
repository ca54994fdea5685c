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
                                  "speed_mps", "roll_mean_rad")})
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
def _pool(jobs, fn, desc, workers):
    from tqdm import tqdm
    with ProcessPoolExecutor(max_workers=workers) as ex:
        return list(tqdm(ex.map(fn, jobs), total=len(jobs), desc=desc, unit="trial"))


def _scan(make_job, grid, judge, desc, workers):
    """For each key, the largest grid value below the first failure (the thesis's "maximum
    supported"): every value up to it survived. Survival is not always monotonic in the
    perturbation, so the whole grid is run (in parallel) rather than bisected."""
    jobs = [(key, v) for key in make_job for v in grid]
    results = _pool([make_job[k](v) for k, v in jobs], run_trial, desc, workers)
    ok = {}
    for (key, v), r in zip(jobs, results):
        ok.setdefault(key, []).append((v, judge(r)))
    best = {}
    for key, pairs in ok.items():
        last = 0.0
        for v, good in sorted(pairs):
            if not good:
                break
            last = v
        best[key] = last
        best[(key, "failed")] = [v for v, good in sorted(pairs) if not good]
    return best


def _write(out: Path, name: str, header, rows, md: str):
    out.mkdir(parents=True, exist_ok=True)
    with open(out / f"{name}.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(header)
        w.writerows(rows)
    (out / f"{name}.md").write_text(md)
    print(md)


# ------------------------------------------------------------------ Fig 5.4
class _PushJob:
    def __init__(self, legs, timing, coordination):
        self.legs, self.timing, self.coordination = legs, timing, coordination

    def __call__(self, force):
        return {"legs": self.legs, "duration": PUSH_AFTER + 1.0 + SETTLE + JUDGE, "coordination": self.coordination,
                "push": {"leg": self.timing, "force": force, "after": PUSH_AFTER}}


def _walked(r):
    return r["walk"]


def fig5_4(out: Path, quick: bool, workers: int):
    # phi_cnd of the phase-based stance exit: the transition phase measured in the unperturbed walk
    ref = legs_for()
    base = run_trial({"legs": ref, "duration": 12.0, "phase_at_liftoff": True})
    phi_tr = base["phi_tr"]
    phase_legs = {leg: {**p, "stance_exit": "phase", "phi_cnd": phi_tr[leg]} for leg, p in ref.items()}
    controllers = {"phase exit": (phase_legs, False), "load exit": (ref, False), "load exit + coordination": (ref, True)}
    res = 4.0 if quick else 2.0
    grid = list(np.arange(res, 40.0 + 1e-9, res))
    makers = {(cname, timing): _PushJob(legs, timing, coord)
              for cname, (legs, coord) in controllers.items() for timing in LEGS}
    table = _scan(makers, grid, _walked, "fig5_4 trials", workers)
    thesis = {"phase exit": "3-6 N at every timing", "load exit": "HL ~2 N (Fig 5.8-5.9); FL, HR, FR high "
              "(> 3x the phase exit; 15 N at FR rejected, Fig 5.6)", "load exit + coordination": "HL up to 25 N; others unchanged"}
    md = ["# Fig 5.4: maximum lateral push supported (N, 0.1 s toward the left at the swing onset of each leg)\n",
          f"Survived = no fall and the walk gait persists {SETTLE:.0f}-{SETTLE + JUDGE:.0f} s after the push "
          f"(gamma in [{WALK_BAND[0]}, {WALK_BAND[1]}], left/right roll extrema within 1.5x). Forces {res:g} to 40 N in steps of "
          f"{res:g} N; the value is the largest force below the first failure (0 = failed at {res:g} N). "
          f"phi_cnd = measured phi_tr: " + ", ".join(f"{k} {v:.2f}" for k, v in phi_tr.items())
          + " rad (thesis: 4.42 hind, 4.38 fore).\n",
          "| controller | HL | FL | HR | FR | thesis |", "|---|---|---|---|---|---|"]
    rows = []
    for cname in controllers:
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


class _TerrainJob:
    def __init__(self, legs, ttype, key, duration, coordination, sign):
        self.legs, self.ttype, self.key, self.duration, self.coordination, self.sign = \
            legs, ttype, key, duration, coordination, sign

    def __call__(self, magnitude):
        return {"legs": self.legs, "duration": self.duration, "coordination": self.coordination,
                "terrain": {"type": self.ttype, self.key: self.sign * magnitude}}


def _upright(r):
    return not r["fell"]


def table5_2(out: Path, quick: bool, workers: int):
    patterns = {"REF": legs_for("ref"), "LNG": legs_for("lng")}
    table = {}
    for name, (ttype, key, top, unit, dur, *_t) in TERRAINS.items():
        sign = -1.0 if top < 0 else 1.0
        n = 8 if quick else 20
        grid = list(np.linspace(abs(top) / n, abs(top), n))
        makers = {(name, pname, coord): _TerrainJob(legs, ttype, key, dur, coord, sign)
                  for pname, legs in patterns.items() for coord in (False, True)}
        table.update(_scan(makers, grid, _upright, f"table5_2 {name}", workers))
    md = ["# Table 5.2: maximum step height / slope handled without falling (ours / thesis)\n",
          "Largest value of an even grid (8 values up to 40 mm / 20 deg with --quick, 20 without) below the first "
          "fall. Steps met once appear at t = 5 s just ahead of the right hind / fore foot; the lateral step and "
          "slopes start 0.6 m ahead.\n",
          "| terrain | REF without | REF with | LNG without | LNG with |", "|---|---|---|---|---|"]
    rows = []
    for name, (ttype, key, top, unit, dur, *thesis) in TERRAINS.items():
        sign = -1.0 if top < 0 else 1.0
        scale = 1000.0 if unit == "mm" else 1.0
        vals = [sign * table[(name, p, c)] * scale for p in ("REF", "LNG") for c in (False, True)]
        rows.append([name, unit] + vals + thesis)
        md.append(f"| {name} ({unit}) | " + " | ".join(f"{v:.1f} / {t}" for v, t in zip(vals, thesis)) + " |")
    _write(out, "table5_2", ["terrain", "unit", "REF_without", "REF_with", "LNG_without", "LNG_with",
                             "thesis_REF_without", "thesis_REF_with", "thesis_LNG_without", "thesis_LNG_with"],
           rows, "\n".join(md) + "\n")
    conditions = ("REF without", "REF with", "LNG without", "LNG with")
    _bar_plot(out / "table5_2.png", [[c] + [abs(r[2 + i]) for r in rows] for i, c in enumerate(conditions)],
              [r[0] for r in rows], "max height (mm) / |slope| (deg)", "Table 5.2: uneven terrain")
    return table


# ------------------------------------------------------------------ Chapter 4 sweeps
def _sweep(name, values, make_legs, xlabel, out, workers, thesis_note, duration=20.0):
    jobs = [{"legs": make_legs(v), "duration": duration} for v in values]
    res = _pool(jobs, run_trial, name, workers)
    md = [f"# {name}\n", thesis_note + "\n", f"| {xlabel} | fell | T_tot (s) | gamma | beta HL | beta FL | "
          "Theta (rad) | I_r | speed (m/s) |", "|---|---|---|---|---|---|---|---|---|"]
    rows = []
    for v, r in zip(values, res):
        rows.append([v, r["fell"], r["T_tot_s"], r["gamma"], r["beta"]["HL"], r["beta"]["FL"],
                     r["roll_amplitude_rad"], r["regularity_index"], r["speed_mps"]])
        md.append(f"| {v} | {r['fell']} | " + " | ".join(f"{x:.3f}" for x in rows[-1][2:]) + " |")
    _write(out, name, [xlabel, "fell", "T_tot_s", "gamma", "beta_HL", "beta_FL", "Theta_rad", "I_r", "speed_mps"],
           rows, "\n".join(md) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, 4, figsize=(13, 3.2))
    arr = np.array([[r[0]] + [float(x) for x in r[2:]] for r in rows])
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
    return _sweep("fig4_7", vals, lambda v: legs_for(sets={"FL.dy_aep": v, "FR.dy_aep": v}), "dy_AEP fore (m)", out,
                  workers, "Thesis (Fig 4.7, dy_AEP hind = 0): gamma rises with dy_AEP fore while Theta is small, "
                  "then falls; Theta grows; Table 4.3 point (0.01 m): gamma = 0.216.")


def fig4_8(out, quick, workers):
    vals = [0.5, 1.0, 1.5, 2.0] if quick else [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
    return _sweep("fig4_8", vals, lambda v: legs_for(sets={"c": v}), "c (knee/ankle stance)", out, workers,
                  "Thesis (Fig 4.8): beta falls as c rises; Theta rises; gamma falls toward a pace.")


def fig4_10(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10", vals, lambda v: legs_for(sets={"T_sw": v}), "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35) with dy_AEP and gain "
                  "adjustments (Fig 4.11), Theta ~ T_tot^2. Here without the adjustments.")


# Fig 4.11's adjustments, derived from the text the way config/lng.yaml is: the cyclic period the thesis
# reached at each T_sw from the points its text gives (0.30 s at T_sw 0.10 and 0.88 s at 0.35, Sec 4.6.1;
# 0.408 s at 0.15, Fig 4.11's T_ref; 0.63 s at 0.25, LNG in Sec 5.2.3), linear between them; then the
# knee/ankle stance gains c = c_ref (T_ref / T_tot)^2 with c_ref 1.1, T_ref 0.408 s (Fig 4.11(b): "roughly
# proportional to the inverse of the square of the cyclic period") and the forelegs' dy_AEP linear in the
# period through Table 4.3's point, 0.01 m x T_tot / 0.40 s (Fig 4.11(a)). The text says c_per of the
# forelegs "decreases slightly less" than the hind legs' without a number: one c for all four here.
THESIS_PERIOD = ((0.10, 0.30), (0.15, 0.408), (0.25, 0.63), (0.35, 0.88))


def fig4_11_adjustments(T_sw: float) -> dict:
    T = float(np.interp(T_sw, [a for a, _ in THESIS_PERIOD], [b for _, b in THESIS_PERIOD]))
    dy = 0.01 * T / 0.40
    return {"c": 1.1 * (0.408 / T) ** 2, "FL.dy_aep": dy, "FR.dy_aep": dy}


def fig4_10_adjusted(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10_adjusted", vals, lambda v: legs_for(sets={"T_sw": v, **fig4_11_adjustments(v)}),
                  "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35), a walk with gamma ~ 0.20 "
                  "and beta 0.65-0.70, with the Fig 4.11 adjustments. Here with those adjustments derived from "
                  "the text (c = 1.1 (0.408/T_tot)^2, dy_AEP fore = 0.01 m T_tot/0.40 s, T_tot the thesis's).")


def fig4_15(out, quick, workers):
    vals = [0.55, 0.65, 0.75] if quick else [0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
    return _sweep("fig4_15", vals, lambda v: legs_for(sets={"beta": v}), "beta^", out, workers,
                  "Thesis (Fig 4.15, T_sw 0.15 s): speed rises as beta^ falls, up to ~0.5 m/s at beta^ 0.50 with "
                  "adjustments (0.08-0.72 m/s over all T_sw). Here without the adjustments.")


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
PUSH_CONTROLLERS = ("phase exit", "load exit", "load exit + coordination")
PUSH_THESIS = {"phase exit": {leg: 4.5 for leg in LEGS},                   # "3-6 N at every timing"
               "load exit": {"HL": 2.0}, "load exit + coordination": {"HL": 25.0}}


def push_survival(out: Path, quick: bool, workers: int):
    """Fig 5.4 as survival curves: for each force, pushes at the 1st to 5th swing onset of the timing leg
    after 5 s (each starts from another state of the cycle), and the fraction that survived (Sec 5.2.3:
    no fall, the walk persists); runs on quadruped sweep (cached in OUT/.cache)."""
    from .sweep import parse_axis, run_sweep
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    forces = parse_axis("push.force=4:24:4" if quick else "push.force=2:30:2")
    cycles = ("push.cycle", [1, 2, 3, 4, 5])
    phi_tr = run_trial({"legs": legs_for(), "duration": 20.0, "phase_at_liftoff": True})["phi_tr"]   # as fig5_4
    controllers = {"phase exit": ([("stance_exit", ["phase"])] + [(f"{leg}.phi_cnd", [phi_tr[leg]]) for leg in LEGS],
                                  False),
                   "load exit": ([], False), "load exit + coordination": ([], True)}
    rows, curves = [], {}
    for name, (extra, coord) in controllers.items():
        slug = name.replace(" + ", "_").replace(" ", "_")
        table = run_sweep([("push.leg", list(LEGS)), forces, cycles] + extra, out / ".cache" / f"push_{slug}",
                          duration=14.0, coordination=coord, workers=workers, plot=False,
                          cache_dir=out / ".cache" / f"push_{slug}.cache")
        for leg in LEGS:
            pts = []
            for f in forces[1]:
                ok = [bool(r["walk"]) for r in table if r["push.leg"] == leg and r["push.force"] == f]
                pts.append((f, sum(ok) / len(ok)))
            curves[(name, leg)] = pts
            every = [f for f, frac in pts if frac == 1.0]
            last_all = 0.0
            for f, frac in pts:                       # the largest force survived at every onset, and below it
                if frac < 1.0:
                    break
                last_all = f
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


EXPERIMENTS = {"fig4_10_adjusted": fig4_10_adjusted, "push_survival": push_survival, "freeze": freeze, "fig5_4": fig5_4, "table5_2": table5_2, "fig4_7": fig4_7, "fig4_8": fig4_8, "fig4_10": fig4_10,
               "fig4_15": fig4_15}


def run(name: str, out: Path, quick: bool = False, workers: int | None = None):
    if name not in EXPERIMENTS:
        raise ValueError(f"unknown experiment {name!r}: choose from {', '.join(EXPERIMENTS)}")
    return EXPERIMENTS[name](Path(out), quick, workers or os.cpu_count() or 1)

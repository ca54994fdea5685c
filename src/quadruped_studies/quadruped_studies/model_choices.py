"""Not in the thesis's experiments: the model's open choices (ablation) and frozen leg controllers."""
from __future__ import annotations

from pathlib import Path

from quadruped_description.model import LEGS

from quadruped_runners.spec import build

from quadruped_experiments.common import _bar_plot, _fmt, _trials, _write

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
FREEZE_VARIANTS = {   # name: (what the simulator gives the lost leg, whether the controller limits its step)
    "hold, no step limit": ("hold", False),
    "hold, step limit": ("hold", True),
    "App. D posture, no step limit": ("stand", False),
    "App. D posture, step limit (the default)": ("stand", True),
}


def freeze_trial(job) -> bool:
    """One leg's controller frozen for a while in the REF walk (8 s): did the robot fall?"""
    from quadruped_runners import inprocess
    leg, start, duration, lost_leg, step_limit = job
    series = inprocess.simulate(build("ref", {"freeze.leg": leg, "freeze.start": start, "freeze.duration": duration,
                                              "freeze.step_limit": step_limit, "sim.lost_leg": lost_leg}, duration=8.0))
    return bool(series.summary()["fell"] or series.t[-1] < 8.0 - 1e-6)


def freeze(out: Path, quick: bool, workers: int):
    """A leg controller that stops answering (SIGSTOP) for 0.5 or 1 s, at 8 onsets a cycle apart per leg:
    fall rate for what the simulator does with the lost leg and whether the controller limits its step
    when it resumes."""
    from tqdm import tqdm
    onsets = [4.0 + 0.049 * m for m in range(4 if quick else 8)]
    durations = (0.5, 1.0)
    jobs = [(leg, t, d, *v) for v in FREEZE_VARIANTS.values() for d in durations for leg in LEGS for t in onsets]
    from quadruped_runners.sweep import process_pool
    with process_pool(workers) as ex:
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
          "stance gains; when the controller answers again it steps either the whole gap at once (no step limit) "
          "or at most 5 control periods (lockstep.MAX_STEP_PERIODS).\n",
          "| simulator / controller | falls, 0.5 s | falls, 1 s | all |", "|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} / {per} | {r[2]} / {per} | {r[3]} / {2 * per} |" for r in rows]
    _write(out, "freeze", ["variant", "falls_0.5s", "falls_1s", "falls"], rows, "\n".join(md) + "\n")
    _bar_plot(out / "freeze.png", [[r[0]] + r[1:3] for r in rows], [f"{d:g} s freeze" for d in durations],
              f"falls (of {per})", "Frozen leg controller: falls of the REF walk")

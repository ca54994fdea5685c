"""Figs 5.6-5.9: what the supporting legs' load does after a lateral push (load exit, no coordination).

The thesis's explanation of its weak timing (Sec 5.2.4.2): a push at HL's swing onset slows the lateral transfer of
leg loading, "f_n^FL never becomes smaller than the threshold and the transition from stance to swing is prevented"
(Fig 5.9, 3 N); a push at FR's swing onset (Fig 5.6-5.7, 15 N) extends the loaded legs' stance "as long as f_n is
bigger than chi". `quadruped experiment unloading` pushes the REF walk as those figures do and measures, for the
foreleg the thesis watches, its first stance after the push: how long it lasted against the same stance of the
unpushed walk, and when it lifted off (its load below chi) after the push.
"""
from __future__ import annotations

import math
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from quadruped_analysis.gait_metrics import WALK_BAND, is_walk
from quadruped_runners.spec import build, parse_sets
from quadruped_runners.sweep import inclusive_range
from quadruped_description.model import LEGS

from .common import _fmt, _trials, _write, largest_below_first_failure
from quadruped_analysis.figures import save

SCENARIOS = (("FR", 15.0, "FL", "Figs 5.6-5.7: the stance is extended, then the posture recovers"),
             ("HL", 2.0, "FL", "Fig 5.8: the duty ratios adjust, the walk recovers"),
             ("HL", 3.0, "FL", "Fig 5.9: f_n^FL never falls below chi, FL cannot swing"),
             ("HL", 8.0, "FL", "above the thesis's HL limit (~2 N, derived from Figs 5.8-5.9)"))
DURATION = 9.0


def _run(push, sets=()):
    """(arrays, summary, push time) of the REF walk (with --set items ``sets``), pushed = (leg, force) as
    trial_row pushes, or not."""
    from quadruped_runners import inprocess
    pushed = [] if push is None else [f"push.leg={push[0]}", f"push.force={push[1]}"]
    s = inprocess.simulate(build("ref", [*sets, *pushed], duration=DURATION), stop_on_fall=False)
    return s.arrays(), s.summary(), s.push_applied_at


def first_stance_after(a, leg: str, t0: float):
    """(start, end) of the leg's stance under way at t0 or the next one (end None: it never lifted off)."""
    i = LEGS.index(leg)
    t, stance = a["t"], a["stance"][:, i].astype(bool)
    k = int(np.searchsorted(t, t0))
    if not stance[k]:
        k += int(np.argmax(stance[k:]))
    start = k
    while start > 0 and stance[start - 1]:
        start -= 1
    ends = np.where(~stance[k:])[0]
    return t[start], (None if not len(ends) else t[k + int(ends[0])])


def measure(scenario, sets=()) -> dict:
    push_leg, force, watch, _ = scenario
    a, summary, t_push = _run((push_leg, force), sets)
    ref, _, _ = _run(None, sets)
    t0, t1 = first_stance_after(a, watch, t_push)
    r0, r1 = first_stance_after(ref, watch, t_push)
    return {"push_leg": push_leg, "force_N": force, "watch": watch, "push_at_s": t_push, "fell": summary["fell"],
            "stance_s": None if t1 is None else t1 - t0, "stance_unpushed_s": r1 - r0,
            "liftoff_after_push_s": None if t1 is None else t1 - t_push, "liftoff_unpushed_s": r1 - t_push,
            "_a": a, "_ref": ref}


def unloading(out: Path, quick: bool, workers: int):

    with ProcessPoolExecutor(max_workers=workers) as pool:
        rows = list(pool.map(measure, SCENARIOS))
    keys = ["push_leg", "force_N", "watch", "push_at_s", "fell", "stance_s", "stance_unpushed_s",
            "liftoff_after_push_s", "liftoff_unpushed_s"]
    md = ["# Figs 5.6-5.9: the watched foreleg's first stance after a push (REF, load exit, no coordination)\n",
          (__doc__ or "").split("\n\n")[1].replace("\n", " ").strip() + " Its lift-off ends that stance: f_n fell "
          "below chi (Sec 4.4.3).\n",
          "| push | watched leg | fell | its stance (s) | unpushed (s) | lift-off after the push (s) | unpushed (s) | thesis |",
          "|---|---|---|---|---|---|---|---|"]
    for r, sc in zip(rows, SCENARIOS):
        md.append(f"| {r['force_N']:g} N at {r['push_leg']} | {r['watch']} | {r['fell']} | "
                  f"{_fmt(r['stance_s']) if r['stance_s'] is not None else 'never lifted'} | "
                  f"{_fmt(r['stance_unpushed_s'])} | {_fmt(r['liftoff_after_push_s'])} | {_fmt(r['liftoff_unpushed_s'])} "
                  f"| {sc[3]} |")
    _write(out, "unloading", keys, [[r[k] for k in keys] for r in rows], "\n".join(md) + "\n")
    _plot(out / "unloading.png", rows)
    return rows


# ------------------------------------------------------------------ why our FL unloads: candidates
CANDIDATES = (("as implemented (Table 4.3, c = 1)", ()),
              ("legs half as stiff (c = 0.5: the thesis's duty ratios with rigid joints)", ("c=0.5",)),
              ("the stance foot held at r^_PEP once phi = 2 pi (Eq 4.8)", ("after_pep=hold",)))
HL_FORCES = inclusive_range(2.0, 40.0, 2.0)


def _candidate(item):
    return measure(SCENARIOS[2], item[1])                                   # 3 N at HL's swing onset, FL watched


def _four_legs_loaded(r) -> float:
    """Time (s) between the push and the watched leg's lift-off with all four feet in stance."""
    a = r["_a"]
    end = r["push_at_s"] + (r["liftoff_after_push_s"] if r["liftoff_after_push_s"] is not None else math.inf)
    sel = (a["t"] >= r["push_at_s"]) & (a["t"] < end)
    return float(np.sum(np.all(a["stance"][sel].astype(bool), axis=1)) * np.median(np.diff(a["t"])))


def _walked(x) -> str:
    """A duty ratio or gamma of the unpushed 20 s walk; none where it fell."""
    return "fell" if x is None else f"{x:.3f}"


def unloading_candidates(out: Path, quick: bool, workers: int):
    """Why our FL unloads after a push at HL's swing onset where the thesis's does not (Fig 5.9: 3 N, "f_n^FL never
    becomes smaller than the threshold"; HL's limit ~2 N derived from Figs 5.8-5.9, ours 8 N): each candidate's unpushed duty
    ratios (20 s), FL's first stance after 3 N at HL, how long all four feet stood loaded before FL lifted off,
    and HL's limit (the load exit's push grid of fig5_4, 2 N steps to 40 N: the largest force below the first
    that ends the walk)."""

    from perturbation.push import LateralPush
    from quadruped_analysis.survival import JUDGE, SETTLE
    with ProcessPoolExecutor(max_workers=workers) as pool:
        pushed = list(pool.map(_candidate, CANDIDATES))
    rows = []
    for (name, sets), r in zip(CANDIDATES, pushed):
        fixed = [(k, [v]) for k, v in parse_sets(list(sets) or ["c=1.0"]).items()]
        slug = "_".join(f"{k}_{v[0]}" for k, v in fixed)
        walk = _trials(out, f"unloading_candidates_walk_{slug}", fixed, 20.0, workers)[0]
        grid = _trials(out, f"unloading_candidates_hl_{slug}", fixed + [("push.leg", ["HL"]), ("push.force", HL_FORCES)],
                       LateralPush.after + 1.0 + SETTLE + JUDGE, workers)
        limit = largest_below_first_failure([(g["push.force"], bool(g["walk"])) for g in grid])
        rows.append([name, " ".join(sets) or "-", walk["beta_hind"], walk["beta_fore"], walk["gamma"], r["stance_s"],
                     r["liftoff_after_push_s"], _four_legs_loaded(r), limit])
    md = ["# Why our FL unloads after a push at HL: candidates (REF, load exit, no coordination)\n",
          (unloading_candidates.__doc__ or "").replace("\n    ", " ").strip() + "\n",
          "| candidate | --set | beta hind / fore | gamma | FL stance after 3 N at HL (s) | its lift-off after the push (s) "
          "| four feet loaded before it (s) | HL limit (N) |", "|---|---|---|---|---|---|---|---|",
          *[f"| {r[0]} | {r[1]} | {_walked(r[2])} / {_walked(r[3])} | {_walked(r[4])} | {_fmt(r[5])} | {_fmt(r[6])} | {r[7]:.3f} | "
            f"{r[8]:g} |" for r in rows],
          "| thesis | - | 0.686 | 0.216 | never lifts off (Fig 5.9) | never | - | ~2 (derived from Figs 5.8-5.9) |"]
    _write(out, "unloading_candidates", ["candidate", "sets", "beta_hind", "beta_fore", "gamma", "fl_stance_s",
                                         "fl_liftoff_after_push_s", "four_legs_loaded_s", "hl_limit_N"], rows,
           "\n".join(md) + "\n")
    return rows


def _plot(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, len(rows), figsize=(4 * len(rows), 3.3), sharey=True)
    for ax, r in zip(axs, rows):
        i = LEGS.index(r["watch"])
        for a, style, lab in ((r["_ref"], ":", "unpushed"), (r["_a"], "-", "pushed")):
            sel = (a["t"] > r["push_at_s"] - 0.3) & (a["t"] < r["push_at_s"] + 1.2)
            ax.plot(a["t"][sel] - r["push_at_s"], a["f_n"][sel, i], style, lw=1, label=f"f_n {r['watch']} {lab}")
        a = r["_a"]
        sel = (a["t"] > r["push_at_s"] - 0.3) & (a["t"] < r["push_at_s"] + 1.2)
        ax.plot(a["t"][sel] - r["push_at_s"], a["chi"][sel, i], "k--", lw=0.8, label="chi")
        ax.axvspan(0, 0.1, color="r", alpha=0.1)
        ax.set(title=f"{r['force_N']:g} N at {r['push_leg']}'s swing onset", xlabel="t - push (s)")
        ax.grid(alpha=0.3)
    axs[0].set_ylabel("foot force (N)")
    axs[0].legend(fontsize=7)
    save(fig, path, dpi=110)


# ------------------------------------------------------------------ App. D: the transient from rest
SETTLED = 0.10          # within 10 % of the steady value (ours: the thesis says "stabilize")


def settled_from(times, values, steady_from: float) -> float | None:
    """The first time from which every value stays within SETTLED of the mean of those after steady_from."""
    times, values = np.asarray(times), np.asarray(values)
    ref = float(np.mean(values[times >= steady_from]))
    bad = np.flatnonzero(np.abs(values - ref) > SETTLED * abs(ref))
    if not len(bad):
        return float(times[0])
    return None if bad[-1] + 1 >= len(times) else float(times[bad[-1] + 1])


def transient(out: Path, quick: bool, workers: int):
    """App. D: the REF walk from rest (D.1-D.2, the first right swing halved) until "the body rolling motion
    amplitude as well as the cyclic periods stabilize" (thesis: after around 1.6 s): the time from which each
    roll extremum (Eq 4.13) and each cycle of every leg stays within 10 % of its steady value (from 5 s)."""
    from quadruped_analysis.gait_metrics import roll_extrema
    from quadruped_runners import inprocess

    a = inprocess.simulate(build("ref", duration=20.0)).arrays()
    t, stance = a["t"], a["stance"].astype(bool)
    t_roll, theta = roll_extrema(t, a["base"][:, 3])
    row = {"roll_settled_s": settled_from(t_roll, theta, 5.0)}
    for i, leg in enumerate(LEGS):
        td = t[np.flatnonzero(~stance[:-1, i] & stance[1:, i]) + 1]
        row[f"period_settled_{leg}_s"] = settled_from(td[1:], np.diff(td), 5.0)
    times = [v for v in row.values() if v is not None]
    row["settled_s"] = max(times) if len(times) == len(row) else None
    keys = list(row)
    md = ["# App. D: the transient from rest (REF)\n", (transient.__doc__ or "").replace("\n    ", " ").strip() + "\n",
          "| what | settled from (s) | thesis |", "|---|---|---|"]
    md += [f"| {k} | {_fmt(v)} | {'~1.6 (roll amplitude and cycles)' if k == 'settled_s' else '-'} |" for k, v in row.items()]
    _write(out, "transient", keys, [[row[k] for k in keys]], "\n".join(md) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3))
    ax.plot(t_roll, theta, "o-", ms=3, label="roll extremum theta_n (rad)")
    if row["settled_s"] is not None:
        ax.axvline(row["settled_s"], color="g", label=f"settled ({row['settled_s']:.2f} s)")
    ax.axvline(1.6, color="grey", ls=":", label="thesis ~1.6 s")
    ax.set(xlim=(0, 6), xlabel="t (s)", title="App. D: transient from rest")
    ax.legend(fontsize=7)
    ax.grid(alpha=0.3)
    save(fig, out / "transient.png", dpi=110)
    return row


# ------------------------------------------------------------------ Fig 4.13: gamma over time as beta^ falls
FIG4_13_BETAS = (0.60, 0.55, 0.50)


def _gamma_trace(beta):
    from quadruped_analysis.gait_metrics import phase_differences_at
    from quadruped_runners import inprocess
    run = inprocess.simulate(build("ref", [f"beta={beta}", "T_sw=0.25"], duration=20.0))
    a, summary = run.arrays(), run.summary(t_start=0.0)
    times, gammas = phase_differences_at(a["t"], a["stance"][:, 0], a["stance"][:, 1])    # HL -> FL, Eq 4.3
    return beta, times, gammas, summary["fell"], float(a["t"][-1])


def fig4_13(out: Path, quick: bool, workers: int):
    """Fig 4.13 (T_sw 0.25 s, Table 4.3 otherwise, no adjustment): gamma per cycle (FL's touchdown after HL's, Eq
    4.3's phase difference) over 20 s as beta^ falls. Thesis: "gamma progressively increases ... instead of
    stabilizing, gamma continues to grow and the gait switches briefly to a trot (gamma = 0.5) then becomes
    unstable ... when beta^ is smaller than 0.55"."""
    with ProcessPoolExecutor(max_workers=workers) as pool:
        traces = list(pool.map(_gamma_trace, FIG4_13_BETAS))
    rows = []
    for beta, times, g, fell, t_end in traces:
        late = g[times >= max(t_end - 5.0, 3.0)]
        early = g[(times >= 3.0) & (times < 8.0)]
        rows.append([beta, fell, t_end, float(np.mean(early)) if len(early) else None,
                     float(np.mean(late)) if len(late) else None, float(np.max(np.abs(g))) if len(g) else None])
    md = ["# Fig 4.13: gamma over time as beta^ falls (T_sw 0.25 s, no adjustment)\n",
          (fig4_13.__doc__ or "").replace("\n    ", " ").strip() + "\n",
          "| beta^ | fell | walked until (s) | gamma, 3-8 s | gamma, last 5 s | largest abs(gamma) | ours | thesis |",
          "|---|---|---|---|---|---|---|---|"]
    md += [f"| {r[0]:g} | {r[1]} | {r[2]:.2f} | {_fmt(r[3])} | {_fmt(r[4])} | {_fmt(r[5])} | "
           + ("fell" if r[1] else "a walk" if r[4] is not None and is_walk(r[4]) else "not a walk (γ outside "
              f"{WALK_BAND[0]}-{WALK_BAND[1]})") + " | "
           + ("unstable (below 0.55)" if r[0] < 0.55 else "stable") + " |" for r in rows]
    _write(out, "fig4_13", ["beta", "fell", "t_end_s", "gamma_3_8s", "gamma_last_5s", "gamma_abs_max"], rows,
           "\n".join(md) + "\n")
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(8, 3.2))
    for beta, times, g, fell, _ in traces:
        ax.plot(times, g, ".-", ms=3, label=f"beta^ {beta:g}" + (" (fell)" if fell else ""))
    ax.axhline(0.5, color="grey", ls=":", lw=0.8)
    ax.set(xlabel="t (s)", ylabel="gamma per cycle", title="Fig 4.13: T_sw 0.25 s, Table 4.3 otherwise")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    save(fig, out / "fig4_13.png", dpi=110)
    return rows


# ------------------------------------------------------------------ Fig 5.10: the coordination in action
FIG5_10_VARIANTS = (("no acm", []), ("mod. chi only", ["coordination.lambda=0"]),   # Eq 5.4 with lambda = 0
                    ("mod. chi and omega", ["coordination=true"]))                  # Table 5.1
FIG5_10_FORCES = (7.0, 10.0)   # the thesis's 7 N, and one above our HL limit without coordination (8 N)


def _fig5_10_run(job):
    """One variant pushed at HL's swing onset: the foreleg FL's first stance after the push, its χ, the roll."""
    from quadruped_runners import inprocess
    (name, sets), force = job
    s = inprocess.simulate(build("ref", sets + ["push.leg=HL", f"push.force={force}"], duration=DURATION),
                           stop_on_fall=False)
    a, t0 = s.arrays(), s.push_applied_at
    if t0 is None:                # it fell (or HL never swung) before the push was due
        return {"variant": name, "force_N": force, "fell": s.summary()["fell"], "push_at_s": None,
                "fl_liftoff_after_push_s": None, "fl_next_swing_s": None, "chi_fl_max_N": None, "roll_peak_rad": None,
                "_a": a}
    start, lift = first_stance_after(a, "FL", t0)
    i, t = LEGS.index("FL"), a["t"]
    after = (t >= t0) & (t <= t0 + 1.5)
    swing = None
    if lift is not None:          # the swing that follows: until FL's next touchdown
        k = int(np.searchsorted(t, lift))
        down = np.where(a["stance"][k:, i] > 0.5)[0]
        swing = None if not len(down) else float(t[k + int(down[0])] - lift)
    return {"variant": name, "force_N": force, "fell": s.summary()["fell"], "push_at_s": t0,
            "fl_liftoff_after_push_s": None if lift is None else lift - t0, "fl_next_swing_s": swing,
            "chi_fl_max_N": float(a["chi"][after, i].max()), "roll_peak_rad": float(np.abs(a["base"][after, 3]).max()),
            "_a": a}


def fig5_10(out: Path, quick: bool, workers: int):
    """Fig 5.10: the REF walk pushed at HL's swing onset without the ascending coordination ("no acm"), with χ
    modulated only (Eq 5.2-5.3, λ = 0 in Eq 5.4) and with χ and ω (Table 5.1)."""

    jobs = [(v, f) for f in FIG5_10_FORCES for v in FIG5_10_VARIANTS]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        rows = list(pool.map(_fig5_10_run, jobs))
    keys = ["variant", "force_N", "fell", "push_at_s", "fl_liftoff_after_push_s", "fl_next_swing_s",
            "chi_fl_max_N", "roll_peak_rad"]
    md = ["# Fig 5.10: the ascending coordination in action (REF, pushed at HL's swing onset)\n",
          "Thesis (7 N): χ^FL rises once φ^HL passes Φ_s and triggers FL's swing when it reaches FL's load; that "
          "restarts the rolling motion (\"mod. χ only\" against \"no acm\"); the shortened swing (Eq 5.4) then "
          "keeps the roll from growing too much (\"mod. χ and ω\" against \"mod. χ only\"). It gives no numbers.\n",
          "| push | variant | fell | FL lift-off after the push (s) | FL's next swing (s) | χ^FL max (N) | "
          "peak abs(roll), 1.5 s after (rad) |", "|---|---|---|---|---|---|---|"]
    md += [f"| {r['force_N']:g} N | {r['variant']} | {r['fell']} | {_fmt(r['fl_liftoff_after_push_s'])} | "
           f"{_fmt(r['fl_next_swing_s'])} | {_fmt(r['chi_fl_max_N'])} | {_fmt(r['roll_peak_rad'])} |" for r in rows]
    _write(out, "fig5_10", keys, [[r[k] for k in keys] for r in rows], "\n".join(md) + "\n")
    _plot_fig5_10(out / "fig5_10.png", rows)
    return rows


def _plot_fig5_10(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(2, len(FIG5_10_FORCES), figsize=(5.5 * len(FIG5_10_FORCES), 6), sharex=True)
    i = LEGS.index("FL")
    for col, force in enumerate(FIG5_10_FORCES):
        for r in (r for r in rows if r["force_N"] == force):
            a, t0 = r["_a"], r["push_at_s"]
            if t0 is None:
                continue
            sel = (a["t"] > t0 - 0.3) & (a["t"] < t0 + 1.5)
            x = a["t"][sel] - t0
            axs[0, col].plot(x, a["base"][sel, 3], lw=1, label=r["variant"])
            if r["variant"] != "no acm":
                axs[1, col].plot(x, a["chi"][sel, i], "--", lw=1, label=f"χ^FL, {r['variant']}")
            axs[1, col].plot(x, a["f_n"][sel, i], lw=0.8, alpha=0.7, label=f"f_n^FL, {r['variant']}")
        axs[0, col].set(title=f"{force:g} N at HL's swing onset", ylabel="roll (rad)")
        axs[1, col].set(xlabel="t - push (s)", ylabel="FL: force, threshold (N)")
        for ax in axs[:, col]:
            ax.axvspan(0, 0.1, color="r", alpha=0.1)
            ax.grid(alpha=0.3)
            ax.legend(fontsize=7)
    save(fig, path, dpi=110)

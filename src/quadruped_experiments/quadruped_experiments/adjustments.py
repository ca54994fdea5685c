"""Figs 4.10 / 4.11 and 4.14 / 4.15 with the adjustments found the way the thesis found them.

Sec 4.6.1: Delta y_AEP^F* and the PD gains (c_per, Eq 4.17-4.18, fore and hind apart) "were experimentally found
suitable to realize stable walk with gamma ~ 0.20 and beta_bar in [0.65, 0.70]" at each swing duration; Sec 4.6.2:
the same for each beta^ (c_spd). So at every point we search fore c, hind c and Delta y_AEP^F for that target
(``miss``), with no rule keyed to the thesis's periods, and report what the search found beside what the thesis
says of it (Delta y_AEP^F linear in T_tot, c_per ~ 1/T_tot^2, c_per^F falling slightly less than c_per^H).

The search: a coarse grid over one c for all legs x Delta y_AEP^F, then up to REFINE_ROUNDS rounds of fore c x hind c x
Delta y_AEP^F around the best point, in finer steps once the coarser ones stop improving (each trial cached: a
stopped search resumes). Fig 4.15's points start from the
point found at the next larger beta^ at the same swing ("decreasing Delta y_AEP^F* and increasing the gains, as beta^
is reduced"), so they are searched in order of decreasing beta^, with SPEED_ROUNDS refinements.
"""
from __future__ import annotations

import math

import numpy as np

from .common import _fmt, _trials, _write
from quadruped_analysis.figures import save

GAMMA_TARGET = 0.20                 # Sec 4.6.1: gamma ~ 0.20
BETA_BAND = (0.65, 0.70)            # Sec 4.6.1: beta_bar in [0.65, 0.70]
MIN_REGULARITY = 1.8                # Fig 4.7: under I_r 1.8 "the pattern was either unstable, irregular or ..."
C_GRID = (0.18, 0.25, 0.4, 0.6, 0.9, 1.35, 2.0)
DY_GRID = (0.0, 0.01, 0.02, 0.03)
REACHED = 2.0                       # a point reaches the target when it misses it by at most 0.02 in all
# the refinement's steps: fore c and hind c times these, Delta y_AEP^F plus these (m); the finer ones once the
# coarser ones no longer improve on the best so far
STEPS = (((0.8, 1.0, 1.25), (-0.005, 0.0, 0.005)), ((0.9, 1.0, 1.1), (-0.0025, 0.0, 0.0025)))
REFINE_ROUNDS = 5
SPEED_ROUNDS = 2                    # Fig 4.15's points start from the neighbouring point's best: fewer rounds
SWINGS = (0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35)     # Fig 4.10's T_sw points (ours; the thesis plots a curve)
BETAS = (0.75, 0.70, 0.65, 0.60, 0.55, 0.50)             # Fig 4.15's beta^ range, searched from 0.75 down
SPEED_SWINGS = (0.15, 0.25, 0.35)   # "for three of them": which three the thesis does not say


def beta_bar(r) -> float | None:
    return None if r["beta_hind"] is None or r["beta_fore"] is None else (r["beta_hind"] + r["beta_fore"]) / 2


def miss(r) -> float:
    """How far a trial is from "stable walk with gamma ~ 0.20 and beta_bar in [0.65, 0.70]" (beta_bar: the
    effective duty ratios of the fore and of the hind legs, each), in hundredths: |gamma - 0.20| plus how far each
    beta_bar lies outside the band; inf when it fell or its pattern is not regular (I_r < 1.8)."""
    betas = (r["beta_hind"], r["beta_fore"])
    if r["fell"] or r["gamma"] is None or None in betas or (r["regularity_index"] or 0.0) < MIN_REGULARITY:
        return math.inf
    return (abs(r["gamma"] - GAMMA_TARGET) + sum(max(BETA_BAND[0] - b, 0.0, b - BETA_BAND[1]) for b in betas)) / 0.01


SEARCHED = ("T_sw", "beta", "FL.c", "FR.c", "HL.c", "HR.c", "FL.dy_aep", "FR.dy_aep")


def settings(T_sw, beta, c_fore, c_hind, dy_fore, fixed=None) -> dict:
    """A point of the search; ``fixed``: --set items every trial of it keeps (a model choice: joint_models)."""
    c_fore, c_hind, dy_fore = round(c_fore, 4), round(c_hind, 4), round(dy_fore, 4)
    return {"T_sw": T_sw, "beta": beta, "FL.c": c_fore, "FR.c": c_fore, "HL.c": c_hind, "HR.c": c_hind,
            "FL.dy_aep": dy_fore, "FR.dy_aep": dy_fore, **(fixed or {})}


def _fixed(s) -> dict:
    return {k: v for k, v in s.items() if k not in SEARCHED}


def _run(out, name, sets, workers):
    if not sets:
        return []
    return _trials(out, name, [(k, [s[k] for s in sets]) for k in sets[0]], 20.0, workers, zipped=True)


def _in_range(key, v) -> bool:
    """Within the leg controller's declared range of that parameter (leg_controller.params)."""
    from leg_controller.params import PARAMETERS
    p = next(p for p in PARAMETERS if p.name == key)
    return p.lo <= v <= p.hi


def _around(s, step=STEPS[0]) -> list[dict]:
    factors, dys = step
    return [settings(s["T_sw"], s["beta"], s["FL.c"] * f, s["HL.c"] * h, s["FL.dy_aep"] + d, _fixed(s))
            for f in factors for h in factors for d in dys
            if _in_range("c", round(s["FL.c"] * f, 4)) and _in_range("c", round(s["HL.c"] * h, 4))
            and _in_range("dy_aep", round(s["FL.dy_aep"] + d, 4))]


def search(out, name, starts: dict, workers, rounds: int = REFINE_ROUNDS) -> dict:
    """{point: (best settings, its row, miss, trials tried)} for points (T_sw, beta^) -> their first candidates;
    all points' trials of a round run as one parallel sweep."""
    tried = {p: {} for p in starts}                   # point -> {settings tuple: (settings, row)}
    todo = {p: list(c) for p, c in starts.items()}
    for _ in range(rounds + 1):
        batch = [(p, s) for p, cands in todo.items() for s in cands if tuple(s.values()) not in tried[p]]
        for (p, s), r in zip(batch, _run(out, name, [s for _, s in batch], workers)):
            tried[p][tuple(s.values())] = (s, r)
        todo = {}
        for p in starts:
            s, r = min(tried[p].values(), key=lambda sr: miss(sr[1]))
            if not math.isfinite(miss(r)) or miss(r) == 0:
                continue
            for step in STEPS:
                if any(tuple(x.values()) not in tried[p] for x in _around(s, step)):
                    todo[p] = _around(s, step)
                    break
        if not todo:
            break
    best = {}
    for p in starts:
        s, r = min(tried[p].values(), key=lambda sr: miss(sr[1]))
        best[p] = (s, r, miss(r), len(tried[p]))
    return best


def coarse(T_sw, beta, fixed=None) -> list[dict]:
    return [settings(T_sw, beta, c, c, dy, fixed) for c in C_GRID for dy in DY_GRID]


def period_search(out, workers, swings=SWINGS) -> dict:
    """Fig 4.11: the search at beta^ 0.75 for each T_sw (shared by fig4_10_adjusted, fig4_15_adjusted, Tegotae's)."""
    return search(out, "adjustments", {(s, 0.75): coarse(s, 0.75) for s in swings}, workers)


def speed_search(out, workers, swings=SPEED_SWINGS, betas=BETAS) -> dict:
    """Fig 4.14: from each swing's beta^ 0.75 point down the beta^ range, each start the previous point's best."""
    best = period_search(out, workers, swings)
    for prev, b in zip(betas, betas[1:]):
        starts = {}
        for s in swings:
            x = best[(s, prev)][0]
            starts[(s, b)] = coarse(s, b) if not math.isfinite(best[(s, prev)][2]) else \
                [settings(s, b, x["FL.c"], x["HL.c"], x["FL.dy_aep"])] + _around({**x, "beta": b})
        best.update(search(out, "adjustments", starts, workers, SPEED_ROUNDS))
    return best


HEADER = ["T_sw", "beta", "c_fore", "c_hind", "dy_aep_fore", "tried", "miss", "reached", "fell", "walk", "T_tot_s", "gamma",
          "beta_HL", "beta_FL", "beta_bar", "Theta_rad", "I_r", "speed_mps"]


def _rows(best):
    rows = []
    for (s, b), (x, r, m, n) in sorted(best.items()):
        rows.append([s, b, x["FL.c"], x["HL.c"], x["FL.dy_aep"], n, None if not math.isfinite(m) else round(m, 3),
                     m <= REACHED, r["fell"], r["walk"], r["T_tot_s"], r["gamma"], r["beta_HL"], r["beta_FL"], beta_bar(r),
                     r["roll_amplitude_rad"], r["regularity_index"], r["speed_mps"]])
    return rows


def _table(rows) -> list[str]:
    md = ["| T_sw (s) | beta^ | c fore | c hind | dy_AEP fore (m) | trials | miss | reached | T_tot (s) | gamma | beta HL "
          "| beta FL | Theta (rad) | I_r | speed (m/s) |", "|---" * 15 + "|"]
    for r in rows:
        found = r[6] is not None
        md.append(f"| {r[0]:g} | {r[1]:g} | " + (f"{r[2]:.3f} | {r[3]:.3f} | {r[4]:.4f}" if found else "- | - | -")
                  + f" | {r[5]} | " + (_fmt(r[6], '.2f') if found else "no stable walk") + f" | {r[7]} | "
                  + " | ".join(_fmt(v) for v in (r[10], r[11], r[12], r[13], r[15], r[16], r[17])) + " |")
    return md


def _fit_summary(rows) -> str:
    """What the thesis says of Fig 4.11, tested on what the search found: dy ~ T_tot (linear), c ~ 1/T_tot^2."""
    ok = [r for r in rows if r[7] and r[10]]
    if len(ok) < 3:
        return f"Only {len(ok)} points reached the target: no trend to compare with Fig 4.11."
    T = np.array([r[10] for r in ok])
    dy, cf, ch = (np.array([r[i] for r in ok]) for i in (4, 2, 3))
    slope_f = np.polyfit(np.log(T), np.log(cf), 1)[0]
    slope_h = np.polyfit(np.log(T), np.log(ch), 1)[0]
    r_dy = float(np.corrcoef(T, dy)[0, 1]) if np.std(dy) > 0 else float("nan")
    return (f"Where the target was reached, T_tot {T.min():.3f}-{T.max():.3f} s ({len(ok)} points): c ~ T_tot^{slope_f:.2f} (fore), "
            f"T_tot^{slope_h:.2f} (hind) (thesis: ~ T_tot^-2, the fore falling slightly less); dy_AEP^F against T_tot: "
            f"correlation {r_dy:.2f}, {dy.min():.4f}-{dy.max():.4f} m (thesis: linear, rising; 0.01 m at 0.40 s).")


def fig4_10_adjusted(out, quick, workers):
    """Fig 4.10 with Fig 4.11's adjustments as searched (results/fig4_10_adjusted.*)."""
    swings = (0.10, 0.15, 0.25, 0.35) if quick else SWINGS
    rows = _rows(period_search(out, workers, swings))
    ok = [r for r in rows if r[7]]
    md = ["# fig4_10_adjusted: Fig 4.10 with Fig 4.11's adjustments, searched as the thesis did\n",
          "Thesis (Sec 4.6.1): with Delta y_AEP^F* and c_per (fore, hind) adjusted at each T_sw for stable walk with "
          "gamma ~ 0.20 and beta_bar in [0.65, 0.70], cyclic periods from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35), "
          "beta^ 0.75. Here the same target searched at each T_sw (experiments/adjustments.py: coarse grid, then fore c x "
          f"hind c x dy_AEP^F refined up to {REFINE_ROUNDS} times; miss = |gamma - 0.20| + distance of beta_bar outside "
          "[0.65, 0.70], in hundredths; I_r >= 1.8 required).\n", *_table(rows), "",
          f"The target reached (miss <= {REACHED:g}) at {len(ok)} of {len(rows)} T_sw"
          + (f"; T_tot {min(r[10] for r in ok):.3f}-{max(r[10] for r in ok):.3f} s (thesis 0.30-0.88 s)." if ok else "."),
          "", _fit_summary(rows)]
    _write(out, "fig4_10_adjusted", HEADER, rows, "\n".join(md) + "\n")
    _plot_periods(out / "fig4_10_adjusted.png", rows)
    return rows


def fig4_15_adjusted(out, quick, workers):
    """Fig 4.14 / 4.15: the searched adjustments down the beta^ range at three swings, beside no adjustment."""
    swings, betas = ((0.15, 0.25), (0.75, 0.65, 0.55)) if quick else (SPEED_SWINGS, BETAS)
    rows = _rows(speed_search(out, workers, swings, betas))
    plain = _run(out, "adjustments", [{"T_sw": s, "beta": b} for s in swings for b in betas], workers)
    ok = [r for r in rows if r[7]]
    md = ["# fig4_15_adjusted: Figs 4.14-4.15, the adjustments searched down the beta^ range\n",
          "Thesis (Sec 4.6.2): with the adjustments (Delta y_AEP^F* decreasing and the gains increasing as beta^ is "
          "reduced), stable walking for beta^ in [0.50, 0.75] at every T_sw, speeds 0.08-0.72 m/s; without them, "
          "unstable at beta^ 0.50 (T_sw 0.25 s, Fig 4.14) and below 0.55 (Fig 4.13). Here the target of Sec 4.6.1 "
          "searched at each point, starting from the point found at the next larger beta^ and refined up to "
          f"{SPEED_ROUNDS} times.\n", *_table(rows), "",
          f"The target reached (miss <= {REACHED:g}) at {len(ok)} of {len(rows)} points"
          + (f"; speed {min(r[17] for r in ok):.3f}-{max(r[17] for r in ok):.3f} m/s (thesis 0.08-0.72)." if ok else "."),
          "", "## Without adjustments (Fig 4.14's other curve; Table 4.3's gains and dy_AEP)\n",
          "| T_sw (s) | beta^ | fell | walk | T_tot (s) | gamma | beta_bar | I_r | speed (m/s) |",
          "|---|---|---|---|---|---|---|---|---|"]
    for x, r in zip([(s, b) for s in swings for b in betas], plain):
        md.append(f"| {x[0]:g} | {x[1]:g} | {r['fell']} | {r['walk']} | "
                  + " | ".join(_fmt(v) for v in (r["T_tot_s"], r["gamma"], beta_bar(r), r["regularity_index"],
                                                 r["speed_mps"])) + " |")
    _write(out, "fig4_15_adjusted", HEADER, rows, "\n".join(md) + "\n")
    _plot_speeds(out / "fig4_15_adjusted.png", rows, plain, swings, betas)
    return rows


def _plot_periods(path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [dict(zip(HEADER, r)) for r in rows if r[7]]                 # the points that reached the target
    fig, axs = plt.subplots(1, 4, figsize=(15, 3.3))
    axs[0].plot([r["T_sw"] for r in ok], [r["T_tot_s"] for r in ok], "o-", label="ours, target reached")
    missed = [dict(zip(HEADER, r)) for r in rows if r[6] is not None and not r[7]]
    axs[0].plot([r["T_sw"] for r in missed], [r["T_tot_s"] for r in missed], "o", mfc="none", color="tab:blue",
                label="ours, stable, target missed")
    axs[0].plot([0.10, 0.35], [0.30, 0.88], "k*", ms=10, label="thesis (Sec 4.6.1)")
    axs[0].set(xlabel="T_sw^ (s)", ylabel="T_tot (s)", title="Fig 4.10(a)")
    T = np.array([r["T_tot_s"] for r in ok])
    axs[1].plot(T, [r["dy_aep_fore"] for r in ok], "o-", label="dy_AEP^F found")
    axs[1].plot([0.408], [0.01], "k*", ms=10, label="Table 4.3")
    axs[1].set(xlabel="T_tot (s)", ylabel="dy_AEP^F (m)", title="Fig 4.11(a)")
    axs[2].plot(T, [r["c_fore"] for r in ok], "o-", label="c fore")
    axs[2].plot(T, [r["c_hind"] for r in ok], "s--", label="c hind")
    tt = np.linspace(0.3, 0.9, 50)
    axs[2].plot(tt, 1.1 * (0.408 / tt) ** 2, "k:", label="thesis 1.1 (0.408/T)^2")
    axs[2].set(xlabel="T_tot (s)", ylabel="c_per", title="Fig 4.11(b)")
    axs[3].plot(T, [r["I_r"] for r in ok], "o-")
    axs[3].set(xlabel="T_tot (s)", ylabel="I_r", title="regularity")
    axs[0].legend(fontsize=7, loc="lower right")      # the corner no point is in
    for ax in axs[1:3]:
        ax.legend(fontsize=7)
    for ax in axs:
        ax.grid(alpha=0.3)
    save(fig, path, dpi=110)


def _plot_speeds(path, rows, plain, swings, betas):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 4, figsize=(15, 3.3))
    nan = lambda v: math.nan if v is None else v                     # noqa: E731
    found = [dict(zip(HEADER, r)) for r in rows if r[7]]
    for s in swings:
        sel = [r for r in found if r["T_sw"] == s]
        un = [(b, r) for (x, b), r in zip([(x, b) for x in swings for b in betas], plain) if x == s and not r["fell"]]
        line, = axs[0].plot([r["beta"] for r in sel], [r["speed_mps"] for r in sel], "o-", label=f"T_sw {s:g} s adjusted")
        colour = line.get_color()
        axs[0].plot([b for b, _ in un], [nan(r["speed_mps"]) for _, r in un], "x:", color=colour,
                    label=f"T_sw {s:g} s without")
        for ax, key, plain_key in ((axs[1], "gamma", "gamma"), (axs[2], "I_r", "regularity_index")):
            ax.plot([r["beta"] for r in sel], [r[key] for r in sel], "o-", color=colour)
            ax.plot([b for b, _ in un], [nan(r[plain_key]) for _, r in un], "x:", color=colour)
        axs[3].plot([r["beta"] for r in sel], [r["c_fore"] for r in sel], "o-", color=colour)
        axs[3].plot([r["beta"] for r in sel], [r["c_hind"] for r in sel], "s--", color=colour)
    axs[0].axhspan(0.08, 0.72, color="k", alpha=0.05)
    for ax, lab, t in zip(axs, ("speed (m/s)", "gamma", "I_r", "c fore (o) / hind (s)"),
                          ("Fig 4.15 (grey: thesis range)", "Fig 4.14: gamma", "Fig 4.14: I_r", "c found")):
        ax.set(xlabel="beta^", ylabel=lab, title=t)
        ax.grid(alpha=0.3)
    axs[0].legend(fontsize=6)
    save(fig, path, dpi=110)

"""Chapter 4's curves (Fig 4.7, 4.8, 4.10, 4.15), with and without the Fig 4.11 / 4.14 adjustments."""
from __future__ import annotations

import math

import numpy as np

from quadruped_analysis.gait_metrics import WALK_BAND

from .common import _fmt, _trials, _write

def curve(out, name, values, make_sets, workers, duration=20.0) -> list[dict]:
    """The trials of a Chapter 4 curve, one per value with the leg settings ``make_sets(value)`` (zipped axes),
    cached under NAME: another experiment asking for the same curve gets the same trials."""
    sets = [make_sets(v) for v in values]
    return _trials(out, name, [(k, [s[k] for s in sets]) for k in sets[0]], duration, workers, zipped=True)


def _sweep(name, values, make_sets, xlabel, out, workers, thesis_note, duration=20.0, thesis=None):
    """A Chapter 4 curve: its trials (``curve``), table and plot."""
    table = curve(out, name, values, make_sets, workers, duration)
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


def fig4_10_adjusted_sets(T_sw: float) -> dict:
    return {"T_sw": T_sw, **fig4_11_adjustments(T_sw)}


def fig4_15_sets(beta: float) -> dict:
    return {"beta": beta}


def fig4_10_adjusted(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10_adjusted", vals, fig4_10_adjusted_sets,
                  "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35), a walk with gamma ~ 0.20 "
                  "and beta 0.65-0.70, with the Fig 4.11 adjustments. Here with those adjustments derived from "
                  "the text (c = 1.1 (0.408/T_tot)^2, dy_AEP fore = 0.01 m T_tot/0.40 s, T_tot the thesis's).",
                  thesis=lambda v: f"T_tot {thesis_period(v):.3f} s, a walk")


def fig4_15(out, quick, workers):
    vals = [0.55, 0.65, 0.75] if quick else [0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
    return _sweep("fig4_15", vals, fig4_15_sets, "beta^", out, workers,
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
    base = curve(out, "fig4_15", betas, fig4_15_sets, workers)         # Fig 4.15's own trials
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
          "| T_sw (s) | beta^ | c | dy_AEP fore (m) | fell | walk | T_tot (s) | gamma | beta HL | beta FL | I_r | speed (m/s) "
          "| thesis |", "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    rows = []
    for (s, b), x, r in zip(points, sets, table):
        rows.append([s, b, x["c"], x["FL.dy_aep"], r["fell"], r["walk"], r["T_tot_s"], r["gamma"], r["beta_HL"],
                     r["beta_FL"], r["regularity_index"], r["speed_mps"]])
        md.append(f"| {s:g} | {b:g} | {x['c']:.3f} | {x['FL.dy_aep']:.4f} | {r['fell']} | {r['walk']} | "
                  + " | ".join(_fmt(v) for v in rows[-1][6:]) + " | a walk (0.08-0.72 m/s over all) |")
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

"""Chapter 4's curves (Fig 4.7, 4.8, 4.10, 4.15) without adjustments; with them: adjustments.py."""
from __future__ import annotations

import math

import numpy as np

from .common import _fmt, _trials, _write
from quadruped_analysis.figures import save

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
    save(fig, out / f"{name}.png", dpi=110)
    return rows


MAP_HEADER = ["fell", "T_tot_s", "gamma", "beta_HL", "beta_FL", "Theta_rad", "I_r", "speed_mps", "fall_direction"]
MAP_METRICS = (("gamma", "gamma"), ("Theta_rad", "Theta (rad)"), ("beta_HL", "beta HL"), ("beta_FL", "beta FL"))


def _map(name, xs, ys, make_sets, labels, out, workers, thesis_note, min_regularity=1.8):
    """A Chapter 4 map over two settings (Fig 4.7: dy_AEP fore x hind; Fig 4.8: c fore x hind): its crossed
    trials, a matrix per metric (as the thesis, only patterns with I_r >= 1.8; F = fell, ~ = irregular) and
    heat maps. CSV: one row per point."""
    points = [(x, y) for y in ys for x in xs]
    table = curve(out, name, points, lambda p: make_sets(*p), workers)
    rows = [[x, y, r["fell"], r["T_tot_s"], r["gamma"], r["beta_HL"], r["beta_FL"], r["roll_amplitude_rad"],
             r["regularity_index"], r["speed_mps"], r["fall_direction"]] for (x, y), r in zip(points, table)]
    at = {(r[0], r[1]): dict(zip(MAP_HEADER, r[2:])) for r in rows}

    def cell(m, key):
        if m["fell"]:
            return f"F ({m['fall_direction']})" if m["fall_direction"] else "F"
        if m[key] is None:
            return "-"
        v = _fmt(m[key])
        return v if (m["I_r"] or -1) >= min_regularity else f"~{v}"

    md = [f"# {name}\n", thesis_note + "\n", f"Rows: {labels[1]}; columns: {labels[0]}. F: fell (where the trunk "
          "went: the larger tilt at the fall, gait_metrics.fall_direction); ~: I_r < "
          f"{min_regularity} (the thesis leaves those out).\n"]
    for key, lab in MAP_METRICS:
        md += [f"## {lab}\n", f"| {labels[1]} \\ {labels[0]} | " + " | ".join(f"{x:g}" for x in xs) + " |",
               "|---" * (len(xs) + 1) + "|"]
        md += [f"| {y:g} | " + " | ".join(cell(at[(x, y)], key) for x in xs) + " |" for y in ys]
        md.append("")
    _write(out, name, [labels[0], labels[1]] + MAP_HEADER, rows, "\n".join(md))
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axs = plt.subplots(1, 4, figsize=(15, 3.4))
    for ax, (key, lab) in zip(axs, MAP_METRICS):
        grid = np.array([[math.nan if at[(x, y)]["fell"] or at[(x, y)][key] is None
                          or (at[(x, y)]["I_r"] or -1) < min_regularity else at[(x, y)][key] for x in xs] for y in ys])
        im = ax.imshow(grid, origin="lower", aspect="auto", cmap="viridis")      # a cell per trial (uneven grids)
        fig.colorbar(im, ax=ax)
        ax.set_xticks(range(len(xs)), [f"{x:g}" for x in xs], rotation=60, fontsize=7)
        ax.set_yticks(range(len(ys)), [f"{y:g}" for y in ys], fontsize=7)
        ax.set(xlabel=labels[0], ylabel=labels[1], title=lab)
    fig.suptitle(f"{name} (blank: fell or I_r < {min_regularity})")
    save(fig, out / f"{name}.png", dpi=110)
    return rows


def fig4_7(out, quick, workers):
    fore = [0.0, 0.005, 0.01, 0.015, 0.02] if quick else [0.0, 0.0025, 0.005, 0.0075, 0.01, 0.0125, 0.015, 0.02, 0.025]
    hind = [0.0, 0.01] if quick else [0.0, 0.005, 0.01, 0.015, 0.02]
    return _map("fig4_7", fore, hind, lambda f, h: {"FL.dy_aep": f, "FR.dy_aep": f, "HL.dy_aep": h, "HR.dy_aep": h},
                ("dy_AEP fore (m)", "dy_AEP hind (m)"), out, workers,
                "Thesis (Fig 4.7, Sec 4.5.4.1): gamma < 0 when dy_AEP^F < dy_AEP^H, > 0 (a walk above 0.125) when "
                "dy_AEP^F is sufficiently larger; with dy_AEP^H fixed, gamma rises with dy_AEP^F while Theta is small, "
                "then falls (clearest at dy_AEP^H = 0); Theta grows with dy_AEP; Table 4.3 (0.01, 0): gamma 0.216.")


def fig4_8(out, quick, workers):
    vals = [0.5, 1.0, 1.5, 2.0] if quick else [0.4, 0.6, 0.8, 1.0, 1.2, 1.4, 1.6, 1.8, 2.0]
    return _map("fig4_8", vals, vals, lambda f, h: {"FL.c": f, "FR.c": f, "HL.c": h, "HR.c": h},
                ("c fore", "c hind"), out, workers,
                "Thesis (Fig 4.8, Sec 4.5.4.2): beta falls as c rises; Theta rises; gamma falls and the gait switches "
                "to a pace for high c of both legs; with c fore <= 0.8 and c hind above some value the model falls "
                "forward (a foreleg cannot unload below chi).")


def fig4_10(out, quick, workers):
    vals = [0.10, 0.15, 0.25, 0.35] if quick else [0.10, 0.125, 0.15, 0.20, 0.25, 0.30, 0.35]
    return _sweep("fig4_10", vals, lambda v: {"T_sw": v}, "T_sw (s)", out, workers,
                  "Thesis (Fig 4.10): T_tot from 0.30 s (T_sw 0.10) to 0.88 s (T_sw 0.35) with dy_AEP and gain "
                  "adjustments (Fig 4.11), Theta ~ T_tot^2. Here without the adjustments (fig4_10_adjusted has them, "
                  "searched: experiments/adjustments.py).")


def fig4_15_sets(beta: float) -> dict:
    return {"beta": beta}


def fig4_15(out, quick, workers):
    vals = [0.55, 0.65, 0.75] if quick else [0.50, 0.55, 0.60, 0.65, 0.70, 0.75]
    return _sweep("fig4_15", vals, fig4_15_sets, "beta^", out, workers,
                  "Thesis (Sec 4.6.2, Fig 4.12, 4.15): speed rises as beta^ falls (T_sw fixed); 0.08-0.72 m/s over "
                  "its three swings with the adjustments. Here T_sw 0.15 s without the adjustments (fig4_15_adjusted "
                  "has them, searched: experiments/adjustments.py).")


# The walking patterns of Table 4.3 / Fig 4.9 (REF) and Sec 5.4 (LNG, FST), with the thesis's values where its
# text gives them (Sec 4.5.4.3: T_tot ~ 0.4 s, gamma 0.216, beta 0.686 fore and hind; Sec 5.2.3: LNG's T_tot 0.63 s)
PATTERN_THESIS = {"ref": {"T_tot_s": 0.40, "gamma": 0.216, "beta_hind": 0.686, "beta_fore": 0.686},
                  "lng": {"T_tot_s": 0.63}, "fst": {}}
PATTERN_METRICS = ("T_tot_s", "gamma", "beta_hind", "beta_fore", "roll_amplitude_rad", "regularity_index", "speed_mps")


def patterns(out, quick, workers):
    """REF, LNG and FST walking alone (20 s; the in-process runner, bit-identical to the lock-step graph)."""
    rows = []
    for p in PATTERN_THESIS:
        r = _trials(out, f"pattern_{p}", [("controller", ["thesis"])], 20.0, workers, pattern=p)[0]
        rows.append([p.upper(), r["fell"], r["gait"]] + [r[k] for k in PATTERN_METRICS]
                    + [PATTERN_THESIS[p].get(k) for k in PATTERN_METRICS[:4]])
    md = ["# The walking patterns: REF (Table 4.3, Fig 4.9), LNG and FST (Sec 5.4)\n",
          "Thesis values where the text gives them: REF T_tot ~ 0.4 s, gamma 0.216, beta 0.686 (Sec 4.5.4.3); "
          "LNG T_tot 0.63 s (Sec 5.2.3).\n",
          "| pattern | fell | gait | T_tot (s) | gamma | beta hind | beta fore | Theta (rad) | I_r | speed (m/s) |",
          "|---|---|---|---|---|---|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]} | " + " | ".join(_fmt(v) for v in r[3:10]) + " |" for r in rows]
    _write(out, "patterns", ["pattern", "fell", "gait", *PATTERN_METRICS, "thesis_T_tot_s", "thesis_gamma",
                             "thesis_beta_hind", "thesis_beta_fore"], rows, "\n".join(md) + "\n")
    return rows

"""The README's results tables, generated from the committed results/*.csv.

Every number in a results table of the README comes from here: each block names the CSV it was read from and
sets the thesis's value beside ours (its words where it gives no number; "derived" where a value is ours,
computed from the text). ``python -m quadruped_trials.results_doc README.md`` rewrites every block between its
markers; test_docs fails when a block differs from what the CSVs give.
"""
from __future__ import annotations

import csv
import math
import re
import sys
from pathlib import Path

from quadruped_analysis.gait_metrics import WALK_BAND, is_walk
from quadruped_description.model import LEGS

BEGIN = "<!-- results:{} (generated from results/ by python -m quadruped_trials.results_doc README.md) -->"
END = "<!-- end of results:{} -->"


def read(results: Path, name: str) -> list[dict]:
    with open(results / f"{name}.csv", newline="") as f:
        return [{k: _value(v) for k, v in r.items()} for r in csv.DictReader(f)]


def _value(v: str):
    if v in ("True", "False"):
        return v == "True"
    try:
        return float(v)
    except ValueError:
        return None if v == "" else v


def f3(v, spec=".3f") -> str:
    return "–" if v is None else format(v, spec)


def _src(*names) -> str:
    return "From " + ", ".join(f"results/{n}.csv" for n in names) + "."


def _table(head, rows) -> list[str]:
    return ["| " + " | ".join(head) + " |", "|---" * len(head) + "|"] + ["| " + " | ".join(r) + " |" for r in rows]


def patterns(res: Path) -> list[str]:
    rows = []
    for r in read(res, "patterns"):
        def both(k):
            t = r[f"thesis_{k}"]
            return f"{f3(r[k])} / {f3(t)}" if t is not None else f"{f3(r[k])} / –"
        rows.append([r["pattern"], both("T_tot_s"), both("gamma"), both("beta_hind"), both("beta_fore"),
                     f3(r["roll_amplitude_rad"]), f3(r["regularity_index"], ".1f"), f3(r["speed_mps"])])
    return _table(["pattern (ours / thesis)", "T_tot (s)", "γ", "β hind", "β fore", "Θ (rad)", "I_r", "speed (m/s)"],
                  rows) + ["", _src("patterns") + " Thesis: Sec 4.5.4.3 (REF), Sec 5.2.3 (LNG's period); I_r > 1.8 is "
                           "Fig 4.7's threshold of a regular pattern."]


def _curve(rows, key, xs, lines, thesis) -> list[str]:
    """A curve as a table: a column per x, a row per (label, column or function), the thesis's trend at the end."""
    at = {r[key]: r for r in rows}
    out = []
    for (label, get), t in zip(lines, thesis):
        out.append([label] + [get(at[x]) for x in xs] + [t])
    return _table([key] + [f"{x:g}" for x in xs] + ["thesis"], out)


def _col(name, spec=".3f"):
    return lambda r: "fell" if r.get("fell") else f3(r[name], spec)


def fig4_7(res: Path) -> list[str]:
    rows = read(res, "fig4_7")
    key_f, key_h = "dy_AEP fore (m)", "dy_AEP hind (m)"
    cut = [r for r in rows if r[key_h] == 0.0]
    xs = sorted(r[key_f] for r in cut)
    neg = [r for r in rows if r[key_f] < r[key_h] and not r["fell"]]
    walk = [r for r in rows if r[key_f] > r[key_h] and not r["fell"] and (r["gamma"] or 0) > 0.125]
    above = [r for r in rows if r[key_f] > r[key_h] and not r["fell"]]
    tab = _curve(cut, key_f, xs, [("γ", _col("gamma")), ("Θ (rad)", _col("Theta_rad"))],
                 ["rises while Θ is small, then falls; 0.216 at 0.01 (Table 4.3)", "grows with dy_AEP"])
    return ["Δy_AEP^H = 0 (a row of the map):", ""] + tab + [
        "", f"Over the whole map ({len(rows)} points): γ < 0 at {sum((r['gamma'] or 0) < 0 for r in neg)} of the "
        f"{len(neg)} standing points with Δy_AEP^F < Δy_AEP^H (thesis: negative); γ > 0.125 (a walk) at {len(walk)} of "
        f"the {len(above)} with Δy_AEP^F > Δy_AEP^H (thesis: \"in some cases\"). " + _src("fig4_7")]


def fig4_8(res: Path) -> list[str]:
    rows = read(res, "fig4_8")
    diag = [r for r in rows if r["c fore"] == r["c hind"]]
    xs = sorted(r["c fore"] for r in diag)
    tab = _curve(diag, "c fore", xs, [("β hind", _col("beta_HL")), ("β fore", _col("beta_FL")),
                                      ("Θ (rad)", _col("Theta_rad")), ("γ", _col("gamma")), ("I_r", _col("I_r", ".1f"))],
                 ["falls", "falls", "rises", "falls to a pace", "–"])
    tab[0] = tab[0].replace("| c fore |", "| c (fore = hind) |", 1)
    fell = [r for r in rows if r["fell"]]
    soft_fore = [r for r in rows if r["c fore"] <= 0.8]
    return tab + ["", f"Over the map ({len(rows)} points of c fore × c hind): fell at {len(fell)}"
                  + (" (" + ", ".join(f"{r['c fore']:g}/{r['c hind']:g} {r.get('fall_direction') or ''}".rstrip()
                                      for r in fell) + ", fore/hind)" if fell else "")
                  + f"; of the {len(soft_fore)} with c fore ≤ 0.8, {sum(r['fell'] for r in soft_fore)} fell (thesis: with "
                  "c fore ≤ 0.8 the model falls forward once c hind is high enough). " + _src("fig4_8")]


def fig4_10(res: Path) -> list[str]:
    rows = read(res, "fig4_10")
    xs = sorted(r["T_sw (s)"] for r in rows)
    return _curve(rows, "T_sw (s)", xs, [("T_tot (s)", _col("T_tot_s")), ("γ", _col("gamma")),
                                         ("Θ (rad)", _col("Theta_rad"))],
                  ["longer", "falls: drifts to a pace", "∝ T_tot²"]) + ["", _src("fig4_10") + " Table 4.3 otherwise."]


def fig4_10_adjusted(res: Path) -> list[str]:
    rows = sorted(read(res, "fig4_10_adjusted"), key=lambda r: r["T_sw"])
    thesis_T = {0.1: "0.30", 0.35: "0.88"}
    lines = [("c fore", "c_fore", ".2f"), ("c hind", "c_hind", ".2f"), ("Δy_AEP^F (m)", "dy_aep_fore", ".4f"),
             ("T_tot (s)", "T_tot_s", ".3f"), ("γ", "gamma", ".3f"), ("β hind", "beta_HL", ".3f"),
             ("β fore", "beta_FL", ".3f"), ("I_r", "I_r", ".1f")]
    out = [[label] + ["no stable walk" if r["miss"] is None else f3(r[k], spec) for r in rows]
           for label, k, spec in lines]
    out.append(["target reached"] + ["yes" if r["reached"] else "no" for r in rows])
    out.append(["thesis T_tot (s)"] + [thesis_T.get(round(r["T_sw"], 3), "–") for r in rows])
    return _table(["T̂_sw (s)"] + [f"{r['T_sw']:g}" for r in rows], out) + [
        "", "Searched at each T̂_sw for the thesis's target (γ ≃ 0.20, β̄ fore and hind in [0.65, 0.70], I_r ≥ 1.8; "
        "reached: within 0.02 of it; experiments/adjustments.py); the thesis gives T_tot only at the two ends "
        "(Sec 4.6.1). " + _src("fig4_10_adjusted")]


def fig4_15(res: Path) -> list[str]:
    rows = read(res, "fig4_15")
    xs = sorted(r["beta^"] for r in rows)
    return _curve(rows, "beta^", xs, [("speed (m/s)", _col("speed_mps")), ("β hind", _col("beta_HL")),
                                      ("β fore", _col("beta_FL")), ("γ", _col("gamma")), ("I_r", _col("I_r", ".1f"))],
                  ["rises as β̂ falls", "falls", "falls", "rises (toward a trot)", "falls"]) + [
        "", _src("fig4_15") + " T̂_sw 0.15 s, Table 4.3 otherwise; thesis: Fig 4.12 (the trends), no adjustment."]


def fig4_15_adjusted(res: Path) -> list[str]:
    rows = read(res, "fig4_15_adjusted")
    swings = sorted({r["T_sw"] for r in rows})
    betas = sorted({r["beta"] for r in rows})
    at = {(r["T_sw"], r["beta"]): r for r in rows}
    def cell(r):
        if r["miss"] is None:
            return "no stable walk"
        v = f"{r['speed_mps']:.3f} / {r['gamma']:.3f}"
        if not r["walk"]:
            return f"not a walk: {v}"
        return v if r["reached"] else f"({v})"
    out = [[f"T̂_sw {s:g} s"] + [cell(at[(s, b)]) for b in betas] + ["stable walk"] for s in swings]
    ok = [r for r in rows if r["reached"]]
    stable = [r for r in rows if r["miss"] is not None and r["walk"]]
    regular = [r for r in rows if r["miss"] is not None and not r["walk"]]

    def speeds(sel):
        return f"{min(r['speed_mps'] for r in sel):.3f}–{max(r['speed_mps'] for r in sel):.3f} m/s" if sel else "none"
    return _table(["speed (m/s) / γ at β̂"] + [f"{b:g}" for b in betas] + ["thesis"], out) + [
        "", f"Stable walks at {len(stable)} of {len(rows)} points, {speeds(stable)}; the target reached at {len(ok)}, "
        f"{speeds(ok)} (in parentheses: a stable walk that missed it; \"not a walk\": {len(regular)} regular, unfallen "
        f"pattern{'' if len(regular) == 1 else 's'} whose γ is outside the walk band {WALK_BAND[0]}–{WALK_BAND[1]}; "
        "thesis: a stable walk at every β̂ in [0.50, 0.75] and every T̂_sw, 0.08–0.72 m/s, Sec 4.6.2). "
        + _src("fig4_15_adjusted")]


def fig4_13(res: Path) -> list[str]:
    rows = [[f"{r['beta']:g}", str(r["fell"]), f3(r["t_end_s"], ".2f"), f3(r["gamma_3_8s"]), f3(r["gamma_last_5s"]),
             "fell" if r["fell"] else ("a walk" if is_walk(r["gamma_last_5s"]) else "not a walk (γ outside "
                                       f"{WALK_BAND[0]}–{WALK_BAND[1]})"),
             "unstable (below 0.55): γ grows to a trot, then falls" if r["beta"] < 0.55 else "stable"]
            for r in read(res, "fig4_13")]
    return _table(["β̂", "fell", "walked until (s)", "γ, 3–8 s", "γ, last 5 s", "ours", "thesis"], rows) + [
        "", _src("fig4_13") + " T̂_sw 0.25 s, Table 4.3 otherwise."]


def fig5_4(res: Path) -> list[str]:
    from quadruped_experiments.chapter5 import FIG5_4_THESIS
    rows = [[r["controller"]] + [f"{r[leg]:g}" for leg in LEGS] + [FIG5_4_THESIS[r["controller"]]]
            for r in read(res, "fig5_4")]
    return _table(["stance exit", *LEGS, "thesis"], rows) + ["", _src("fig5_4")]


def push_survival(res: Path) -> list[str]:
    from quadruped_experiments.chapter5 import FIG5_4_THESIS
    rows = read(res, "push_survival")
    names = list(dict.fromkeys(r["controller"] for r in rows))
    at = {(r["controller"], r["leg"]): r for r in rows}
    return _table(["stance exit", *LEGS, "thesis"], [[n] + [f"{at[(n, leg)]['max_all_onsets_monotone']:g}" for leg in LEGS]
                                                      + [FIG5_4_THESIS[n]] for n in names]) + ["", _src("push_survival")]


def fig5_11(res: Path) -> list[str]:
    rows = [[r["pattern"]] + [f"{r[leg]:g}" for leg in LEGS]
            + ["the reference" if r["pattern"].startswith("REF") else "lower than REF (Fig 5.11; no number in the text)"]
            for r in read(res, "fig5_11")]
    return _table(["pattern", *LEGS, "thesis"], rows) + ["", _src("fig5_11") + " Load exit + ascending coordination."]


def sec5_2_3(res: Path) -> list[str]:
    rows = []
    for r in read(res, "sec5_2_3"):
        thesis = ("walks, quite unstable" if r["pattern"] == "REF" and r["offset_rad"] == 0 else
                  "fell" if r["pattern"] == "LNG" else "a pace")
        rows.append([r["pattern"], r["raised_for"], f"{r['offset_rad']:g}", r["gait"], f3(r["gamma"]), thesis])
    lost = read(res, "sec5_2_3_pushed")
    return _table(["pattern", "φ_cnd raised for", "φ_cnd − φ_tr (rad)", "gait", "γ", "thesis"], rows) + [
        "", f"After a push with the phase exit (Fig 5.4's {int(lost[0]['of']) if lost else 0} trials), the walk was lost "
        f"in {sum(int(r['trials']) for r in lost)}: " + ", ".join(f"{r['gait']} {int(r['trials'])}" for r in lost)
        + " (thesis: \"the model subsequently fell or the gait switched to a bound-like gait\", Fig 5.3). "
        + _src("sec5_2_3", "sec5_2_3_pushed")]


def _terrain(rows, get) -> list[str]:
    conds = ("REF without", "REF with", "LNG without", "LNG with")
    return _table(["terrain (ours / thesis)", *conds], [[f"{name} ({unit})"] + [get(name, c) for c in conds]
                                                        for name, unit in dict.fromkeys((r["terrain"], r["unit"]) for r in rows)])


THESIS_LATERAL_ANGLE = {"REF without": 1.9, "REF with": 6.7, "LNG without": 2.9, "LNG with": 4.8}   # Table 5.2


def table5_2(res: Path) -> list[str]:

    from quadruped_description.model import HIP_WIDTH
    rows = read(res, "table5_2")
    at = {r["terrain"]: r for r in rows}

    def get(name, cond):
        k = cond.replace(" ", "_")
        return f"{at[name][k]:g} / {at[name]['thesis_' + k]:g}"
    tab = _terrain(rows, get)
    angle = ["lateral step as a slope (°)"] + [
        f"{math.degrees(math.atan(at['Lateral step'][c.replace(' ', '_')] / 1e3 / HIP_WIDTH)):.1f} / "
        f"{THESIS_LATERAL_ANGLE[c]:g}" for c in THESIS_LATERAL_ANGLE]
    at_row = next(i for i, line in enumerate(tab) if line.startswith("| Lateral step"))
    tab.insert(at_row + 1, "| " + " | ".join(angle) + " |")
    return tab + ["", _src("table5_2") + " Thesis: Table 5.2. The lateral step as a slope: atan(height / "
                  f"{HIP_WIDTH:g} m, the hip width of Table 4.2), which gives the thesis's own angles from its heights."]


def unloading(res: Path) -> list[str]:
    from quadruped_experiments.traces import SCENARIOS
    thesis = {(p, f): t for p, f, _, t in SCENARIOS}
    rows = [[f"{r['force_N']:g} N at {r['push_leg']}", r["watch"], str(r["fell"]),
             "never" if r["stance_s"] is None else f3(r["stance_s"]), f3(r["stance_unpushed_s"]),
             "never" if r["liftoff_after_push_s"] is None else f3(r["liftoff_after_push_s"]), f3(r["liftoff_unpushed_s"]),
             thesis[(r["push_leg"], r["force_N"])]] for r in read(res, "unloading")]
    return _table(["push (0.1 s, toward the left)", "leg watched", "fell", "its stance (s)", "unpushed (s)",
                   "its lift-off after the push (s)", "unpushed (s)", "thesis"], rows) + ["", _src("unloading")]


def fig5_10(res: Path) -> list[str]:
    rows = [[f"{r['force_N']:g} N", r["variant"], str(r["fell"]), f3(r["fl_liftoff_after_push_s"]),
             f3(r["fl_next_swing_s"]), f3(r["chi_fl_max_N"], ".1f"), f3(r["roll_peak_rad"])] for r in read(res, "fig5_10")]
    return _table(["push at HL's swing onset", "variant", "fell", "FL lift-off after the push (s)", "FL's next swing (s)",
                   "χ^FL max (N)", "peak abs(roll) in 1.5 s (rad)"], rows) + [
        "", _src("fig5_10") + " Thesis (7 N, no numbers): \"mod. χ only\" restarts the rolling that \"no acm\" "
        "lost (FL cannot swing), \"mod. χ and ω\" then keeps the roll smaller than \"mod. χ only\"."]


def transient(res: Path) -> list[str]:
    r = read(res, "transient")[0]
    return [f"Roll amplitude settled from {f3(r['roll_settled_s'], '.2f')} s, every leg's cycle from "
            f"{f3(max(v for k, v in r.items() if k.startswith('period_settled')), '.2f')} s: steady from "
            f"{f3(r['settled_s'], '.2f')} s (thesis, App. D: \"after around 1.6 s\"; settled: within 10 % of the "
            "steady value from then on). " + _src("transient")]


def terrain_survival(res: Path) -> list[str]:
    rows = read(res, "terrain_survival")
    at = {(r["terrain"], r["condition"]): r for r in rows}
    return _terrain(rows, lambda n, c: f"{at[(n, c)]['max_all_places']:g} / {at[(n, c)]['thesis']:g}") + [
        "", _src("terrain_survival") + " Thesis: Table 5.2 (one place in the cycle)."]


def joint_models(res: Path) -> list[str]:
    from quadruped_studies.joint_models import THESIS
    rows = []
    for r in read(res, "joint_models"):
        fl = "stays loaded" if r["fl_3n_liftoff_after_push_s"] is None else \
            f"lifts off {r['fl_3n_liftoff_after_push_s']:.3f} s after"
        rows.append([r["choice"], f"{f3(r['beta_hind'])} / {f3(r['beta_fore'])}",
                     f"{f3(r['stance_s_hind'])} / {f3(r['stance_s_fore'])}", f"{f3(r['swing_s_hind'])} / {f3(r['swing_s_fore'])}",
                     f3(r["gamma"]), f3(r["T_tot_s"]),
                     " / ".join(f3(r[f"Theta_c{c}"]) for c in ("0.75", "1", "1.25")),
                     f"{r['corner_falls']:g} ({r['corner_forward']:g})", fl,
                     f"{r['hl_limit_N']:g} / {r['hl_limit_acm_N']:g}",
                     f"{f3(r['roll_7n_chi_only_rad'])} / {f3(r['roll_7n_chi_omega_rad'])}",
                     "–" if r["c_fore_fig4_11"] is None else f"{r['c_fore_fig4_11']:g} / {r['c_hind_fig4_11']:g}"])
    t = THESIS
    rows.append(["thesis", t["beta"], t["stance_s"], t["swing_s"], t["gamma"], t["T_tot_s"], t["theta"], t["corner"],
                 t["fl_3n"], f"{t['hl_limit_N']} / {t['hl_limit_acm_N']}", t["fig5_10"], t["c_fig4_11"]])
    return _table(["choice", "β hind / fore", "stance hind / fore (s)", "swing hind / fore (s)", "γ", "T_tot (s)",
                   "Θ at c 0.75 / 1 / 1.25 (rad)", "Fig 4.8 corner: falls (forward) of 4", "FL after 3 N at HL",
                   "HL limit / with coordination (N)", "roll at 7 N: χ only / χ and ω (rad)",
                   "Fig 4.11 c fore / hind at T̂_sw 0.15"], rows) + ["", _src("joint_models")]


def ablation(res: Path) -> list[str]:
    rows = [r for r in read(res, "ablation") if not r["fell"]]
    b = [r["beta_hind"] for r in rows]
    neg = sum(r["Theta_c1.25"] < r["Theta_c0.75"] for r in rows)
    return [f"Over {len(rows)} settings that stand: β hind {min(b):.3f}–{max(b):.3f} (thesis 0.686), Θ falls from "
            f"c 0.75 to 1.25 in {neg} of {len(rows)} (thesis: rises, Fig 4.8). " + _src("ablation")]


BLOCKS = {f.__name__: f for f in (patterns, fig4_7, fig4_8, fig4_10, fig4_10_adjusted, fig4_15, fig4_13, fig4_15_adjusted,
                                   fig5_4, push_survival, fig5_11, sec5_2_3, unloading, fig5_10, table5_2, terrain_survival,
                                   ablation, transient, joint_models)}


def block(name: str, results: Path) -> str:
    return "\n".join([BEGIN.format(name), "", *BLOCKS[name](Path(results)), "", END.format(name)])


def blocks_in(text: str) -> list[str]:
    return re.findall(r"<!-- results:(\w+) \(generated", text)


def render(text: str, results: Path) -> str:
    """TEXT with every generated block rewritten from RESULTS."""
    for name in blocks_in(text):
        a = text.index(BEGIN.format(name))
        b = text.index(END.format(name), a) + len(END.format(name))
        text = text[:a] + block(name, results) + text[b:]
    return text


def main(argv=None):
    readme = Path((argv or sys.argv[1:] or ["README.md"])[0])
    readme.write_text(render(readme.read_text(), readme.parent / "results"))


if __name__ == "__main__":
    main()

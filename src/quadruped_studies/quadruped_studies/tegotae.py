"""Not in the thesis: the Tegotae controller's gaits, cost of transport and push resistance beside the
thesis controller's."""
from __future__ import annotations

from pathlib import Path

from quadruped_description.model import LEGS

from quadruped_runners.spec import build
from quadruped_runners.trial import trial_row
from quadruped_experiments.adjustments import period_search
from quadruped_experiments.chapter4 import curve, fig4_15_sets
from quadruped_experiments.chapter5 import PUSH_TRIAL, push_trials, survival
from quadruped_experiments.common import _mean_of, _push_panels, _trials, _write, largest_below_first_failure
from quadruped_analysis.figures import save

# ------------------------------------------------------------------ the Tegotae controller (issue: beyond the thesis)
GAIT_COLOURS = {"walk": "tab:green", "trot": "tab:blue", "pace": "tab:orange", "bound": "tab:purple",
                "pronk": "tab:pink", "gallop": "tab:red", "irregular": "tab:gray", "no stepping": "tab:olive",
                "fell": "black"}


def tegotae_gaits(out: Path, quick: bool, workers: int):
    """The gaits the Tegotae controller finds on the thesis's model over omega and sigma (20 s, in-process, the
    gait judged from 5 s), classified from the touchdown phases (gait_metrics.GAITS: each of FL, HR, FR within
    0.1 cycle of a template and consistent over the cycles, else irregular); a gait diagram per regime; speed and
    mechanical cost of transport beside the thesis controller's at matched speeds."""
    omegas = [8.0, 12.5, 15.7, 20.0, 30.0] if quick else [6.0, 8.0, 10.0, 12.5, 15.7, 20.0, 25.0, 30.0, 35.0, 40.0, 50.0,
                                                           60.0]
    sigmas = [1.0, 3.0] if quick else [0.25, 0.5, 1.0, 1.5, 2.0, 3.0, 4.0, 6.0]
    judge = 5.0
    run = _trials(out, "tegotae_gaits", [("omega", omegas), ("sigma", sigmas), ("controller", ["tegotae"])], 20.0,
                  workers)
    # the thesis controller over its own speed range: Fig 4.15's beta^ at T_sw 0.15 and Fig 4.10's T_sw with
    # the Fig 4.11 adjustments as searched (fig4_15's and fig4_10_adjusted's own trials)
    betas = [0.5, 0.55, 0.6, 0.65, 0.7, 0.75]
    swings = (0.10, 0.125, 0.20, 0.25)
    searched = period_search(out, workers, swings)
    sets = [fig4_15_sets(b) for b in betas] + [searched[(t, 0.75)][0] for t in swings]
    thesis = curve(out, "fig4_15", betas, fig4_15_sets, workers) + [searched[(t, 0.75)][1] for t in swings]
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
    _write(out, "tegotae_gaits", header, rows, _gaits_markdown(run, rows, found, sets, thesis))
    _gaits_figure(run, thesis, found, out / "tegotae_gaits.png")
    _gait_diagrams(found, out, judge)
    return rows


def _gaits_markdown(run, rows, found, sets, thesis) -> str:
    """tegotae_gaits.md: the gaits found, every row, and the runs at matched speeds."""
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
    return "\n".join(md) + "\n"


def _gaits_figure(run, thesis, found, path: Path):
    """The gait map over (omega, sigma) beside the cost of transport against speed."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axs = plt.subplots(1, 2, figsize=(13, 4), gridspec_kw={"wspace": 0.45})
    for r in run:
        axs[0].scatter(r["omega"], r["sigma"], s=70, color=GAIT_COLOURS.get(r["gait"], "k"), marker="s")
    for g, c in GAIT_COLOURS.items():
        if g in found:
            axs[0].scatter([], [], color=c, marker="s", label=g)
    axs[0].set_xlabel("omega (rad/s)")
    axs[0].set_ylabel("sigma (rad/(N s))")
    axs[0].set_title("Tegotae: gait by (omega, sigma), 20 s trials")
    axs[0].legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    for label, data, mk in (("Tegotae", run, "o"), ("thesis", thesis, "s")):
        pts = [(r["speed_mps"], r["cost_of_transport"]) for r in data if not r["fell"] and r["cost_of_transport"]]
        if pts:
            axs[1].plot(*zip(*sorted(pts)), mk, label=label)
    axs[1].set_xlabel("speed (m/s)")
    axs[1].set_ylabel("cost of transport (log)")
    axs[1].set_yscale("log")
    axs[1].set_title("mechanical cost of transport")
    axs[1].grid(alpha=0.3)
    axs[1].legend(fontsize=8)
    save(fig, path, dpi=110)


def _gait_diagrams(found, out: Path, judge: float):
    """A gait diagram per regime found (the middle point of each)."""
    from quadruped_analysis import figures
    from quadruped_runners import inprocess

    for g, points in found.items():
        if g in ("fell", "no stepping"):
            continue
        o, sg = points[len(points) // 2]
        series = inprocess.simulate(build("ref", {"omega": o, "sigma": sg}, ["tegotae"], duration=20.0))
        summ = {**series.summary(t_start=judge), "label": f"Tegotae, omega {o:g} rad/s, sigma {sg:g} rad/(N s)"}
        figures.gait_diagram(series, summ, out / f"tegotae_gait_{g}.png")


def tegotae_push(out: Path, quick: bool, workers: int):
    """Fig 5.4's protocol for the Tegotae controller beside the thesis's load exit: a 0.1 s push toward the left
    at the 1st-5th swing onset of each leg after 5 s, 14 s trials; survived = no fall, and (second table) the gait
    after the push is the one each controller walks without it (walk for the thesis's, the Tegotae's own class)."""

    controllers = {"thesis (load exit)": ("load_exit", []), "tegotae": ("tegotae", ["tegotae"])}
    unpushed = {name: trial_row(build("ref", controllers=c, duration=PUSH_TRIAL), judge_from=7.0)["gait"]
                for name, (_, c) in controllers.items()}
    rows, curves = [], {}
    for name, (slug, c) in controllers.items():     # the thesis's trials are push_survival's load-exit ones
        forces, table = push_trials(out, slug, quick, workers, [("controller", c)] if c else [])
        for leg in LEGS:
            up = survival(table, leg, forces, lambda r: not r["fell"])
            same = survival(table, leg, forces, lambda r: not r["fell"] and r["gait"] == unpushed[name])
            pts = [(f, a, b) for (f, a), (_, b) in zip(up, same)]
            curves[(name, leg)] = pts
            rows.append([name, leg, largest_below_first_failure([(f, a == 1.0) for f, a, _ in pts]),
                         largest_below_first_failure([(f, b == 1.0) for f, _, b in pts])])
    def plot_leg(ax, leg):
        for name in unpushed:
            f, up, same = zip(*curves[(name, leg)])
            line, = ax.plot(f, up, "o-", ms=3, label=f"{name}: no fall")
            ax.plot(f, same, "x--", ms=4, color=line.get_color(), label=f"{name}: its gait kept")
    _push_panels(out / "tegotae_push.png", plot_leg, "fraction of 5 onsets",
                 "Lateral pushes (Fig 5.4's protocol): thesis controller and Tegotae controller")
    md = ["# Lateral pushes (Fig 5.4's protocol): the thesis's load exit and the Tegotae controller\n",
          (tegotae_push.__doc__ or "").split("\n\n")[0].replace("\n    ", " ").strip()
          + f" Forces {forces[0]:g}-{forces[-1]:g} N. Unpushed gaits (7-14 s): "
          + ", ".join(f"{k} {v}" for k, v in unpushed.items()) + ".\n",
          "| controller | push timing leg | largest force with no fall at every onset, and below (N) | largest force "
          "keeping its gait at every onset, and below (N) |", "|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]:g} | {r[3]:g} |" for r in rows]
    _write(out, "tegotae_push", ["controller", "leg", "max_no_fall", "max_gait_kept"], rows, "\n".join(md) + "\n")
    return rows

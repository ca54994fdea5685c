"""Chapter 5: lateral pushes (Fig 5.4, and as survival over swing onsets) and uneven terrain (Table 5.2,
and as survival over places in the cycle)."""
from __future__ import annotations

from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from perturbation.push import LateralPush
from quadruped_analysis.figures import save
from quadruped_analysis.gait_metrics import WALK_BAND
from quadruped_analysis.survival import JUDGE, SETTLE
from quadruped_description.model import LEGS
from quadruped_runners.spec import build
from quadruped_runners.sweep import inclusive_range
from quadruped_runners.trial import trial_row

from .common import _bar_plot, _fmt, _push_panels, _slug, _trials, _write, largest_below_first_failure

# ------------------------------------------------------------------ Fig 5.4
PUSH_CONTROLLERS = ("phase exit", "load exit", "load exit + coordination")
FIG5_4_THESIS = {"phase exit": "3-6 N at every timing (Sec 5.2.3)",
                 "load exit": "HL ~2 N (derived: Fig 5.8 recovers from 2 N, Fig 5.9 not from 3 N); FL, HR, FR > 3x the phase exit (15 N at FR rejected, Fig 5.6)",
                 "load exit + coordination": "HL up to 25 N; others unchanged (Sec 5.3)"}


def push_controllers(phi_tr: dict) -> dict:
    """Fig 5.4's three controllers as sweep axes (+ coordination): the phase-based stance exit with
    phi_cnd = the phi_tr measured in the unperturbed walk (Sec 5.2.3), the load exit, the load exit with
    the ascending coordination."""
    phase = [("stance_exit", ["phase"])] + [(f"{leg}.phi_cnd", [float(phi_tr[leg])]) for leg in LEGS]
    return {"phase exit": (phase, False), "load exit": ([], False), "load exit + coordination": ([], True)}


def fig5_4(out: Path, quick: bool, workers: int):
    phi_tr = trial_row(build("ref", duration=12.0), with_phase_at_liftoff=True)["phi_tr"]
    res = 4.0 if quick else 2.0
    forces = inclusive_range(res, 40.0, res)
    table = {}
    for cname, (extra, coord) in push_controllers(phi_tr).items():
        trials = _trials(out, f"fig5_4_{_slug(cname)}", [("push.leg", list(LEGS)), ("push.force", forces)] + extra,
                         LateralPush.after + 1.0 + SETTLE + JUDGE, workers, coordination=coord)
        for leg in LEGS:
            table[(cname, leg)] = largest_below_first_failure(
                [(r["push.force"], bool(r["walk"])) for r in trials if r["push.leg"] == leg])
    thesis = FIG5_4_THESIS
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
            sign = -1.0 if top < 0 else 1.0          # signed as Table 5.2 (down slopes negative)
            rows.append([name, unit, f"{pname} {'with' if coord else 'without'}", sign * every,
                         None if half is None else sign * half, th])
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
    save(fig, out / "terrain_survival.png", dpi=110)
    md = ["# Table 5.2 as survival over 5 places in the cycle\n", (terrain_survival.__doc__ or "").split("\n\n")[0]
          .replace("\n    ", " ").strip() + f" {n} magnitudes per terrain.\n",
          "| terrain | condition | largest survived at all 5 places, and all below (ours) | first survived at fewer than "
          "half | thesis |", "|---|---|---|---|---|"]
    md += [f"| {r[0]} ({r[1]}) | {r[2]} | {r[3]:g} | {'-' if r[4] is None else format(r[4], 'g')} | {r[5]} |" for r in rows]
    _write(out, "terrain_survival", ["terrain", "unit", "condition", "max_all_places", "below_half", "thesis"],
           rows, "\n".join(md) + "\n")
    return rows


# ------------------------------------------------------------------ push survival (Fig 5.4 without the grid's luck)
PUSH_THESIS = {"phase exit": {leg: 4.5 for leg in LEGS},                   # "3-6 N at every timing"
               "load exit": {"HL": 2.0}, "load exit + coordination": {"HL": 25.0}}

PUSH_ONSETS = ("push.cycle", [1, 2, 3, 4, 5])   # the 1st-5th swing onset of the timing leg after 5 s
PUSH_TRIAL = 14.0                                # s


def push_trials(out: Path, name: str, quick: bool, workers: int, extra=(), coordination: bool = False):
    """The 5-onset push protocol: every timing leg, force and onset, 0.1 s toward the left, 14 s trials, cached
    under push_NAME (push_survival and tegotae_push share the thesis controller's). Returns (forces, rows)."""
    from quadruped_runners.sweep import parse_axis
    forces = parse_axis("push.force=4:24:4" if quick else "push.force=2:30:2")
    return forces[1], _trials(out, f"push_{name}", [("push.leg", list(LEGS)), forces, PUSH_ONSETS, *extra],
                              PUSH_TRIAL, workers, coordination=coordination)


def survival(rows, leg: str, forces, ok) -> list:
    """[(force, fraction of the onsets where ok(row))] for pushes timed by ``leg``."""
    out = []
    for f in forces:
        sel = [r for r in rows if r["push.leg"] == leg and r["push.force"] == f]
        out.append((f, sum(bool(ok(r)) for r in sel) / len(sel)))
    return out


def push_survival(out: Path, quick: bool, workers: int):
    """Fig 5.4 as survival curves: for each force, pushes at the 1st to 5th swing onset of the timing leg
    after 5 s (each starts from another state of the cycle), and the fraction that survived (Sec 5.2.3:
    no fall, the walk persists); runs on quadruped sweep (cached in OUT/.cache)."""
    phi_tr = trial_row(build("ref", duration=20.0), with_phase_at_liftoff=True)["phi_tr"]   # as fig5_4
    rows, curves = [], {}
    for name, (extra, coord) in push_controllers(phi_tr).items():
        forces, table = push_trials(out, _slug(name), quick, workers, extra, coord)
        for leg in LEGS:
            pts = survival(table, leg, forces, lambda r: r["walk"])
            curves[(name, leg)] = pts
            every = [f for f, frac in pts if frac == 1.0]
            last_all = largest_below_first_failure([(f, frac == 1.0) for f, frac in pts])
            half = next((f for f, frac in pts if frac < 0.5), None)
            rows.append([name, leg, last_all, max(every) if every else 0.0, half])
    def plot_leg(ax, leg):
        for name in PUSH_CONTROLLERS:
            f, frac = zip(*curves[(name, leg)])
            ax.plot(f, frac, "o-", ms=3, label=name)
            if leg in PUSH_THESIS[name]:
                ax.axvline(PUSH_THESIS[name][leg], ls=":", color=ax.lines[-1].get_color(), lw=1)
    _push_panels(out / "push_survival.png", plot_leg, "survived (of 5 onsets)",
                 "Lateral pushes: survival over 5 swing onsets (dotted: the thesis's single values)")
    md = ["# Lateral pushes (Fig 5.4) as survival over 5 swing onsets\n",
          "Each force is applied for 0.1 s toward the left at the 1st, 2nd, ... 5th swing onset of the timing leg "
          "after 5 s (14 s trials); survived = no fall and the walk persists 2-6 s after the push (Sec 5.2.3). "
          f"Forces {forces[0]:g} to {forces[-1]:g} N. Phase exit: phi_cnd = the measured phi_tr, "
          + ", ".join(f"{k} {v:.4f}" for k, v in phi_tr.items()) + " rad (as fig5_4).\n",
          "| controller | leg | largest force survived at every onset, every force below too (N) | largest force survived "
          "at every onset (N) | first force survived at fewer than half the onsets (N) |", "|---|---|---|---|---|"]
    md += [f"| {r[0]} | {r[1]} | {r[2]:g} | {r[3]:g} | {'-' if r[4] is None else format(r[4], 'g')} |" for r in rows]
    _write(out, "push_survival", ["controller", "leg", "max_all_onsets_monotone", "max_all_onsets", "below_half"],
           rows, "\n".join(md) + "\n")
    return rows


# ------------------------------------------------------------------ Sec 5.4 / Fig 5.11: REF, LNG, FST under pushes
PATTERNS = {"ref": "REF (Table 4.3)", "lng": "LNG (T_sw 0.25 s, config/lng.yaml)", "fst": "FST (beta^ 0.60)"}


def fig5_11(out: Path, quick: bool, workers: int):
    """Fig 5.11 (Sec 5.4): Fig 5.4's pushes (0.1 s toward the left at each leg's swing onset, forces up to 40 N)
    on REF, LNG and FST with the full controller (load exit + ascending coordination, Sec 5.3, our reading: the
    text does not say). The thesis gives no number: "the performances decreased in both cases" (LNG: larger roll;
    FST: the longitudinal load transfer interferes)."""
    res = 4.0 if quick else 2.0
    forces = inclusive_range(res, 40.0, res)
    rows = []
    for pattern, label in PATTERNS.items():
        name = "fig5_4_load_exit_coordination" if pattern == "ref" else f"fig5_11_{pattern}"   # REF: fig5_4's own
        trials = _trials(out, name, [("push.leg", list(LEGS)), ("push.force", forces)],
                         LateralPush.after + 1.0 + SETTLE + JUDGE, workers, pattern=pattern, coordination=True)
        rows.append([label] + [largest_below_first_failure([(r["push.force"], bool(r["walk"])) for r in trials
                                                            if r["push.leg"] == leg]) for leg in LEGS])
    md = ["# Fig 5.11: maximum lateral push supported by REF, LNG and FST (N, load exit + coordination)\n",
          (fig5_11.__doc__ or "").split("\n\n")[0].replace("\n    ", " ").strip() + f" Grid {res:g} N, as fig5_4.\n",
          "| pattern | HL | FL | HR | FR | thesis |", "|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r[0]} | " + " | ".join(f"{v:g}" for v in r[1:]) + " | "
                  + ("the reference" if r[0].startswith("REF") else "lower than REF (no number in the text)") + " |")
    _write(out, "fig5_11", ["pattern"] + list(LEGS), rows, "\n".join(md) + "\n")
    _bar_plot(out / "fig5_11.png", rows, LEGS, "maximum lateral force supported (N)",
              "Fig 5.11: REF, LNG and FST under lateral pushes (load exit + coordination)")
    return rows


# ------------------------------------------------------------------ Sec 5.2.3: the phase-based stance exit, unpushed
PHI_OFFSETS = (0.0, 0.1, 0.2, 0.3, 0.5, 0.8)     # rad above the measured phi_tr


def sec5_2_3(out: Path, quick: bool, workers: int):
    """Sec 5.2.3 without a push: the phase-based stance exit (phi > phi_cnd) with phi_cnd = the measured phi_tr
    on REF and on LNG ("the walking gait did not survive ... and the model fell"), and phi_cnd above phi_tr for
    all legs and for the hind legs only ("the walking gait switched to a pace"); 20 s trials."""
    rows = []
    for pattern in ("ref", "lng"):
        phi_tr = trial_row(build(pattern, duration=12.0), with_phase_at_liftoff=True)["phi_tr"]
        for legs in ("all", "hind"):
            offsets = PHI_OFFSETS if pattern == "ref" else (0.0,)
            if legs == "hind" and offsets == (0.0,):
                continue
            sets = [{"stance_exit": "phase", **{f"{leg}.phi_cnd": round(float(phi_tr[leg]) + (
                d if legs == "all" or leg[0] == "H" else 0.0), 4) for leg in LEGS}} for d in offsets]
            table = _trials(out, f"sec5_2_3_{pattern}", [(k, [s[k] for s in sets]) for k in sets[0]], 20.0, workers,
                            pattern=pattern, zipped=True)
            for d, r in zip(offsets, table):
                rows.append([pattern.upper(), legs, d, r["fell"], r["gait"], r["gamma"], r["regularity_index"]])
    md = ["# Sec 5.2.3: the phase-based stance exit without a push\n",
          (sec5_2_3.__doc__ or "").replace("\n    ", " ").strip() + "\n",
          "| pattern | phi_cnd raised for | phi_cnd - phi_tr (rad) | fell | gait | gamma | I_r | thesis |",
          "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        thesis = ("walks, quite unstable" if r[0] == "REF" and r[2] == 0 else "fell" if r[0] == "LNG"
                  else "a pace")
        md.append(f"| {r[0]} | {r[1]} | {r[2]:g} | {r[3]} | {r[4]} | {_fmt(r[5])} | {_fmt(r[6])} | {thesis} |")
    # Fig 5.3(c): after a push the phase exit's walk "fell or the gait switched to a bound-like gait": the gaits
    # of fig5_4's phase-exit trials (the same trials, from its cache) that did not keep the walk
    phi_tr = trial_row(build("ref", duration=12.0), with_phase_at_liftoff=True)["phi_tr"]     # as fig5_4
    extra, _ = push_controllers(phi_tr)["phase exit"]
    forces = inclusive_range(4.0 if quick else 2.0, 40.0, 4.0 if quick else 2.0)
    pushed = _trials(out, "fig5_4_phase_exit", [("push.leg", list(LEGS)), ("push.force", forces)] + extra,
                     LateralPush.after + 1.0 + SETTLE + JUDGE, workers)
    lost = Counter(r["gait"] for r in pushed if not r["walk"])
    md += ["", f"After a push with the phase exit (fig5_4's {len(pushed)} trials), the walk was lost in {sum(lost.values())}: "
           + ", ".join(f"{g} {n}" for g, n in lost.most_common()) + " (thesis: the model fell or switched to a bound-like "
           "gait, Fig 5.3)."]
    _write(out, "sec5_2_3", ["pattern", "raised_for", "offset_rad", "fell", "gait", "gamma", "I_r"], rows,
           "\n".join(md) + "\n")
    with open(out / "sec5_2_3_pushed.csv", "w") as f:           # the gaits after a lost walk (README's sentence)
        f.write("gait,trials,of\n" + "".join(f"{g},{n},{len(pushed)}\n" for g, n in lost.most_common()))
    return rows


# ------------------------------------------------------------------ Eq 5.4 in ordinary walking (Sec 5.3)
EQ5_4_SKIP = 10          # lift-offs of each foreleg left out at the start (App. D's first steps)


def _eq5_4_walk(job):
    pattern, coordination = job
    from quadruped_runners import inprocess
    spec = build(pattern, duration=20.0, coordination=coordination)
    s = inprocess.simulate(spec)
    return s.arrays(), s.summary(), {leg: spec.legs[leg]["chi"] for leg in ("FL", "FR")}


def _liftoffs(a, leg: str):
    """(period index of each lift-off, the swing's duration in s or None if it never landed) of ``leg``."""
    i = LEGS.index(leg)
    st = a["stance"][:, i].astype(bool)
    lo = np.flatnonzero(st[:-1] & ~st[1:]) + 1
    td = np.flatnonzero(~st[:-1] & st[1:]) + 1
    out = []
    for k in lo:
        after = td[td > k]
        out.append((int(k), float(a["t"][after[0]] - a["t"][k]) if len(after) else None))
    return out


def eq5_4(out: Path, quick: bool, workers: int):
    """Eq 5.4 in an unperturbed walk: at each foreleg lift-off after the first ten, f_n,LO - chi^ and the
    omega_mod / omega^ Eq 5.4 gives the swing that follows (coordination.ascending with Table 5.1's lambda and
    chi_ampl: the coordination's own code); a swing is shortened where omega_mod > 0. Beside it, FL's mean swing
    and duty ratio with and without the coordination. 20 s in-process walks, REF and LNG."""
    from coordination.ascending import AscendingCoordination
    from coordination.params import core_arguments, validate

    jobs = [(p, c) for p in ("ref", "lng") for c in (True, False)]
    with ProcessPoolExecutor(max_workers=workers) as pool:
        walks = dict(zip(jobs, pool.map(_eq5_4_walk, jobs)))
    eq = AscendingCoordination(**core_arguments(validate({})))         # Table 5.1
    rows = []
    for pattern in ("ref", "lng"):
        (a, summ, chi), (a0, summ0, _) = walks[(pattern, True)], walks[(pattern, False)]
        dn, mod = [], []
        for leg in ("FL", "FR"):
            for k, _ in _liftoffs(a, leg)[EQ5_4_SKIP:]:
                f_lo = float(a["f_n"][k, LEGS.index(leg)])      # the load the controller lifted off with (its f_n_lo)
                dn.append(f_lo - chi[leg])
                mod.append(eq.on_foreleg_liftoff(leg, f_lo, chi[leg], 1.0))
        sw = [d for _, d in _liftoffs(a, "FL")[EQ5_4_SKIP:] if d is not None]
        sw0 = [d for _, d in _liftoffs(a0, "FL")[EQ5_4_SKIP:] if d is not None]
        rows.append([pattern.upper(), len(dn), float(np.mean(dn)), min(dn), max(dn), 100 * float(np.mean(mod)),
                     100 * min(mod), 100 * max(mod), 100 * float(np.mean(np.asarray(mod) > 0)),
                     float(np.mean(sw)), float(np.mean(sw0)), summ["beta"]["FL"], summ0["beta"]["FL"]])
    header = ["walk", "liftoffs", "dn_mean_N", "dn_min_N", "dn_max_N", "omega_mod_mean_pct", "omega_mod_min_pct",
              "omega_mod_max_pct", "shortened_pct", "fl_swing_s", "fl_swing_uncoordinated_s", "beta_fl",
              "beta_fl_uncoordinated"]
    md = ["# Eq 5.4 in an unperturbed walk: does it lengthen ordinary foreleg swings?\n",
          " ".join((eq5_4.__doc__ or "").split()) + "\n",
          "| walk | lift-offs | f_n,LO - chi^ (N): mean, range | omega_mod / omega^: mean, range | swings shortened "
          "| FL T_sw with / without coordination | FL beta with / without |", "|---|---|---|---|---|---|---|",
          *[f"| {r[0]} | {r[1]} | {r[2]:+.2f}, {r[3]:+.2f} ... {r[4]:+.2f} | {r[5]:+.2f} %, {r[6]:+.1f} % ... "
            f"{r[7]:+.1f} % | {r[8]:.0f} % | {r[9]:.4f} / {r[10]:.4f} s | {r[11]:.3f} / {r[12]:.3f} |" for r in rows],
          "\nThesis (Sec 5.3): \"the duration of the subsequent swing phase of the foreleg is shortened\" where a "
          "foreleg lifts off overloaded (f_n,LO > chi^); in ordinary walking it gives no number.\n"]
    _write(out, "eq5_4", header, rows, "\n".join(md))
    return rows

"""`quadruped league`: every registered leg controller scored on a fixed set of the thesis's trials.

The scenarios (LEAGUE_VERSION; their definitions and units: docs/league.md), each run for every controller of the
``quadruped.controllers`` entry points (the thesis's, the thesis's with the ascending coordination, Tegotae, and
any plug-in installed) at its own REF pattern (its parameter files for ``ref``):

* flat: the steady walk (20 s): speed, T_tot, gamma, mean beta, I_r, cost of transport;
* speed range: the flat walk at each value of the controller's declared speed knob (``Controller.speed_knob``: the
  thesis's beta^ at T_sw 0.15 s as Fig 4.15, Tegotae's omega), 20 s each: the slowest and fastest speeds among the
  walks that did not fall, and how many did not;
* push: 0.1 s toward the left at the first swing onset of each leg after 5 s (Fig 5.4's protocol): per leg, the
  largest force below the first that makes it fall (whatever gait it walks: a controller's gait is its own);
* terrain: Table 5.2's foreleg and hind-leg steps and up and down slopes: the largest below the first fall;
* freeze: each leg's controller frozen for 0.5 s at t = 5 s (a stalled process): the legs whose freeze it
  survives (the simulator stands the lost leg, App. D);
* through the ROS graph, on this machine (``graph_scores``; the full tier, or ``--graph``): free-running at the
  default pace (commands on time, the R achieved, gamma beside the lock-step walk's), and a leg controller
  SIGKILLed and started again three times (the kills survived).

Every in-process trial is a `quadruped sweep` row, cached by its specification's record (same inputs, same
numbers); `--dask ADDRESS` runs them on a cluster. The graph scenarios measure this machine: never cached, always
run here.
"""
from __future__ import annotations

import math
import shutil
from pathlib import Path

import numpy as np

from quadruped_analysis.survival import JUDGE, SETTLE
from quadruped_description.model import LEGS
from quadruped_runners.sweep import inclusive_range
from quadruped_experiments.chapter5 import TERRAINS
from quadruped_experiments.common import _fmt, _write, largest_below_first_failure

LEAGUE_VERSION = 3          # 2: the speed range; 3: free-running and a killed-and-restarted controller (the graph)
FLAT_S = 20.0
PUSH_S = 5.0 + 1.0 + SETTLE + JUDGE        # LateralPush's default 'after' (5 s), a cycle, then the judgement
FORCES = {True: [2.0, 6.0, 12.0], False: inclusive_range(2.0, 24.0, 2.0)}
TERRAIN_N = {True: 3, False: 10}           # magnitudes per terrain, evenly up to Table 5.2's bounds
LEAGUE_TERRAINS = ("Foreleg", "Hind leg", "Up slope", "Down slope")
FREEZE = {"freeze.start": 5.0, "freeze.duration": 0.5}
FREEZE_S = 9.0
FREE_S = 10.0                                    # sim s of the free-running walk (composed layout, default pace)
RESTARTS = {"duration": 40.0, "every": 10.0}     # wall s: quadruped soak with SIGKILL and restart only (3 kills)


def entrants(names=()) -> list:
    """[(entry name, controller, coordination)]: every registered controller, and the thesis's with the
    ascending coordination (the coordination is the thesis's, for its own controller)."""
    from quadruped_runtime.controllers import DEFAULT, registry
    known = registry()
    rows = [(name, name, False) for name in known] + [(f"{DEFAULT} + coordination", DEFAULT, True)]
    if names:
        unknown = sorted(set(names) - {r[0] for r in rows})
        if unknown:
            raise ValueError(f"unknown league entrant(s) {', '.join(unknown)}: choose from "
                             f"{', '.join(r[0] for r in rows)}")
        rows = [r for r in rows if r[0] in names]
    return rows


def _rows(out: Path, name: str, axes, duration: float, controller: str, coordination: bool, workers: int, dask):
    from quadruped_runners.sweep import run_sweep
    return run_sweep(axes, out / ".cache" / f"league_{name}", duration=duration, coordination=coordination,
                     workers=workers, dask=dask, plot=False, controllers=[controller])


def score(out: Path, controller: str, coordination: bool, quick: bool, workers: int, dask=None) -> dict:
    """One entrant's scores (LEAGUE_VERSION's scenarios)."""
    tag = f"{controller}_{int(coordination)}"
    flat, = _rows(out, f"flat_{tag}", [], FLAT_S, controller, coordination, workers, dask)
    beta = [flat[f"beta_{leg}"] for leg in LEGS if flat.get(f"beta_{leg}") is not None]
    row = {"fell_flat": flat.get("fell"), "gait": flat.get("gait"), "speed_mps": flat.get("speed_mps"),
           "T_tot_s": flat.get("T_tot_s"), "gamma": flat.get("gamma"), "beta_mean": float(np.mean(beta)) if beta else None,
           "regularity_index": flat.get("regularity_index"), "cost_of_transport": flat.get("cost_of_transport")}
    row.update(speed_range(out, controller, coordination, quick, workers, dask))
    pushes = _rows(out, f"push_{tag}", [("push.leg", list(LEGS)), ("push.force", FORCES[quick])], PUSH_S, controller,
                   coordination, workers, dask)
    for leg in LEGS:
        row[f"push_{leg}_N"] = largest_below_first_failure(       # survived: no fall (any gait may be a controller's)
            [(r["push.force"], not r["fell"]) for r in pushes if r["push.leg"] == leg])
    for name in LEAGUE_TERRAINS:
        ttype, key, top, unit, dur, *_ = TERRAINS[name]
        magnitudes = [float(v) for v in np.linspace(top / TERRAIN_N[quick], top, TERRAIN_N[quick])]
        trials = _rows(out, f"terrain_{name.replace(' ', '_')}_{tag}", [("terrain.type", [ttype]),
                                                                       (f"terrain.{key}", magnitudes)],
                       dur, controller, coordination, workers, dask)
        best = largest_below_first_failure([(abs(r[f"terrain.{key}"]), not r["fell"]) for r in trials])
        value = best * (1000.0 if unit == "mm" else 1.0)
        row[f"terrain_{name.lower().replace(' ', '_')}_{unit}"] = -value if top < 0 and value else value
    frozen = _rows(out, f"freeze_{tag}", [("freeze.leg", list(LEGS) if not quick else ["FL", "HR"])] +
                   [(k, [v]) for k, v in FREEZE.items()], FREEZE_S, controller, coordination, workers, dask)
    row["freeze_survived"] = f"{sum(not r['fell'] for r in frozen)} / {len(frozen)}"
    return row


def graph_scores(out: Path, controller: str, coordination: bool) -> dict:
    """The scenarios that need the ROS graph, run on this machine: free-running at the default pace (on time, the R
    achieved, gamma), and a leg controller SIGKILLed and started again (quadruped soak's kill_leg, 3 times)."""
    from quadruped_bench.soak import Soak, run_soak
    from quadruped_runners.bringup import run_trial
    from quadruped_runners.runs import trial_summary
    from quadruped_runners.spec import build
    from quadruped_runtime.controllers import registry

    tag = f"{controller}_{int(coordination)}"
    where = out / ".graph"
    shutil.rmtree(where / f"free_{tag}", ignore_errors=True)
    spec = build("ref", ["sim.mode=free"], [controller], duration=FREE_S, coordination=coordination)
    summary = trial_summary(spec, run_trial(spec, where / f"free_{tag}"))
    row = {"free_on_time_pct": summary["timing"].get("on_time_pct"),
           "free_realtime_factor": summary["timing"].get("realtime_factor_achieved"),
           "free_gamma": None if summary.get("fell") else summary.get("gamma")}
    if registry()[controller].executable is None:
        row["kills_survived"] = "needs its executables (layout nodes)"
        return row
    shutil.rmtree(where / f"restart_{tag}", ignore_errors=True)
    report = run_soak(Soak(out=where / f"restart_{tag}", kinds=("kill_leg",), controller=controller,
                           coordination=coordination, **RESTARTS), progress=lambda _line: None)
    kills = [tuple(f) for f in report["faults"]]
    fell_after = {tuple(f["after"]) for f in report["falls"] if f["after"] is not None}
    died = [d[1] for d in report["deaths"]]
    row["kills_survived"] = f"{len(kills) - len(fell_after)} / {len(kills)}" + (
        f" ({', '.join(died)} died)" if died else "")
    return row


def speed_range(out: Path, controller: str, coordination: bool, quick: bool, workers: int, dask=None) -> dict:
    """The slowest and fastest flat walks (m/s) over the controller's speed knob, and how many did not fall."""
    from quadruped_runtime.controllers import registry
    knob = registry()[controller].speed_knob
    if not knob:
        return {"speed_min_mps": None, "speed_max_mps": None, "speed_range_walked": "no knob declared"}
    key, values = knob[0], list(knob[1])
    if quick:
        values = [values[0], values[len(values) // 2], values[-1]]
    walks = _rows(out, f"speed_{controller}_{int(coordination)}", [(key, values)], FLAT_S, controller, coordination,
                  workers, dask)
    speeds = [r["speed_mps"] for r in walks if not r["fell"] and r.get("speed_mps") is not None]
    return {"speed_min_mps": min(speeds) if speeds else None, "speed_max_mps": max(speeds) if speeds else None,
            "speed_range_walked": f"{len(speeds)} / {len(walks)} ({key})"}


COLUMNS = [("gait", "gait", "s"), ("speed_mps", "speed (m/s)", ".3f"), ("T_tot_s", "T_tot (s)", ".3f"), ("gamma", "γ", ".3f"),
           ("beta_mean", "β̄", ".3f"), ("regularity_index", "I_r", ".1f"), ("cost_of_transport", "CoT", ".2f"),
           ("speed_min_mps", "slowest (m/s)", ".3f"), ("speed_max_mps", "fastest (m/s)", ".3f"),
           ("speed_range_walked", "speed knob: walked", "s")] + [
    (f"push_{leg}_N", f"push {leg} (N)", "g") for leg in LEGS] + [
    ("terrain_foreleg_mm", "fore step (mm)", ".0f"), ("terrain_hind_leg_mm", "hind step (mm)", ".0f"),
    ("terrain_up_slope_deg", "up slope (°)", ".0f"), ("terrain_down_slope_deg", "down slope (°)", ".0f"),
    ("freeze_survived", "0.5 s freeze survived", "s"),
    ("free_on_time_pct", "free-running: on time (%)", ".2f"), ("free_realtime_factor", "free-running: R", ".2f"),
    ("free_gamma", "free-running: γ", ".3f"), ("kills_survived", "SIGKILL + restart survived", "s")]
GRAPH_KEYS = ("free_on_time_pct", "free_realtime_factor", "free_gamma", "kills_survived")


def league(out: Path, quick: bool, workers: int, names=(), dask=None, graph: bool | None = None) -> list[dict]:
    """Score every entrant; write OUT/league.csv, league.md, league.png; the rows. ``graph``: run the graph
    scenarios (default: in the full tier only)."""
    out = Path(out)
    graph = not quick if graph is None else graph
    rows = []
    for name, controller, coordination in entrants(names):
        row = {"entrant": name, **score(out, controller, coordination, quick, workers, dask)}
        row.update(graph_scores(out, controller, coordination) if graph else dict.fromkeys(GRAPH_KEYS))
        rows.append(row)
    keys = ["entrant", "fell_flat"] + [k for k, _, _ in COLUMNS]
    tier = "quick" if quick else "full"
    command = "quadruped league" + (" --quick" if quick else "") + (
        " --graph" if graph and quick else " --no-graph" if not graph and not quick else "")
    md = [f"# The league, version {LEAGUE_VERSION} ({tier} tier)\n",
          "Every registered leg controller on the thesis's trials (docs/league.md: each score's definition, units "
          f"and what counts as survived). `{command}`" + ("" if graph else "; the graph scenarios not run (–)") + ".\n",
          "| entrant | " + " | ".join(h for _, h, _ in COLUMNS) + " |", "|---|" + "---|" * len(COLUMNS)]
    for r in rows:
        cells = [r[k] if f == "s" and r[k] is not None else _fmt(r[k], f) if r[k] is not None and not (
            isinstance(r[k], float) and math.isnan(r[k])) else "–" for k, _, f in COLUMNS]
        md.append(f"| {r['entrant']} | " + " | ".join(str(c) for c in cells) + " |")
    _write(out, "league", keys, [[r[k] for k in keys] for r in rows], "\n".join(md) + "\n")
    _plot(out / "league.png", rows)
    return rows


def _plot(path: Path, rows):
    """One panel per score group, an entrant per bar colour: what a reader takes in at a glance."""
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from quadruped_analysis.figures import save
    groups = [("speed (m/s): REF, slowest, fastest", ["speed_mps", "speed_min_mps", "speed_max_mps"]), ("cost of transport", ["cost_of_transport"]),
              ("push survived (N)", [f"push_{leg}_N" for leg in LEGS]),
              ("step (mm)", ["terrain_foreleg_mm", "terrain_hind_leg_mm"]),
              ("slope (°)", ["terrain_up_slope_deg", "terrain_down_slope_deg"]),
              ("free-running (graph): R achieved", ["free_realtime_factor"])]
    fig, axes = plt.subplots(1, len(groups), figsize=(3.2 * len(groups), 3.2))
    width = 0.8 / max(1, len(rows))
    for ax, (title, keys) in zip(axes, groups):
        for i, r in enumerate(rows):
            vals = [abs(r[k]) if isinstance(r[k], (int, float)) and r[k] is not None else 0.0 for k in keys]
            ax.bar(np.arange(len(keys)) + i * width, vals, width, label=r["entrant"])
        ax.set_xticks(np.arange(len(keys)) + width * (len(rows) - 1) / 2)
        ax.set_xticklabels([k.replace("terrain_", "").replace("push_", "").replace("_N", "").replace("_mm", "")
                            .replace("_deg", "").replace("_mps", "").replace("cost_of_transport", "CoT")
                            .replace("speed_min", "slowest").replace("speed_max", "fastest").replace("speed", "REF")
                            .replace("free_realtime_factor", "R")
                            for k in keys], rotation=30, fontsize=7)
        ax.set_title(title, fontsize=9)
    axes[0].legend(fontsize=6)
    fig.suptitle(f"quadruped league v{LEAGUE_VERSION}")
    save(fig, path, dpi=110)

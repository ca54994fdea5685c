"""`quadruped optimize`: the gait that costs least at a target speed, searched with Optuna's CMA-ES.

The search runs over a controller's declared parameters (its parameter table), each within a box that lies
inside the range the table declares (SEARCH: the default boxes; ``--range KEY=LO:HI`` narrows or moves one, never
outside the table's range). One Optuna trial is one parameter set, every leg alike, on the controller's REF
pattern (its other values from its parameter files), scored by

    value = CoT + SPEED_WEIGHT * max(0, |v - v*| / v* - SPEED_TOL) + PUSH_PENALTY * (legs whose push it fell after)

with CoT and v from the league's flat walk (quadruped_studies.league: FLAT_S s from 3 s on), v* the target speed,
and the league's push scenario as the constraint: a ``push`` N push at each leg's swing onset (Fig 5.4's
protocol). A set that falls on the flat scores FALL_VALUE. The constraint enters as a penalty because Optuna's
CMA-ES sampler takes no constraints function; every term is kept in the trial's user attributes.

The integration with Dask (or the local process pool): Optuna's ask-and-tell interface, a generation at a time
(a population of CMA-ES, ``popsize`` trials asked together), each generation's trials run as one batch of
in-process trials through quadruped_runners.sweep.run_specs (the sweep's backends and cache: the same inputs give
the same numbers). The study's storage (SQLite, OUT/study.db) stays with this process, so the workers need no
database, and a study stopped at any point resumes from it (trials left running are marked failed). A parameter
set the table refuses, or a trial whose run raised, is told FAILED with the reason in its user attributes, and
the study goes on.

Output: OUT/best.yaml, a parameter file on top of the REF pattern (``quadruped trial --pattern OUT/best.yaml``),
OUT/trials.csv (every trial) and OUT/study.png (the value per trial and the speed-cost of every set).
"""
from __future__ import annotations

import csv
import math
from dataclasses import dataclass, field
from pathlib import Path

from quadruped_description.model import LEGS
from quadruped_runners.spec import build
from quadruped_runners.sweep import Cache, run_specs
from quadruped_studies.league import FLAT_S, PUSH_S

SPEED_WEIGHT = 5.0     # value per unit of relative speed miss beyond SPEED_TOL
SPEED_TOL = 0.05       # relative speed miss that costs nothing
PUSH_PENALTY = 1.0     # per leg whose push it did not survive (a walk's CoT is about 0.6)
FALL_VALUE = 20.0      # a set that falls on the flat
QUICK = {"flat_s": 8.0, "push_legs": ("HL", "FL")}
FULL = {"flat_s": None, "push_legs": LEGS}    # None: the league's FLAT_S

# the default search box per controller (each inside its table's range): the gait's timing, stride and stiffness
SEARCH = {
    "thesis": {"T_sw": (0.08, 0.30), "beta": (0.50, 0.85), "L_str": (0.04, 0.16), "c": (0.5, 2.0)},
    "tegotae": {"omega": (8.0, 60.0), "sigma": (0.25, 6.0), "L_str": (0.02, 0.12)},
}


@dataclass
class Study:
    out: Path
    controller: str = "thesis"
    speed: float = 0.2                       # target v* (m/s)
    push: float = 4.0                        # N at each leg's swing onset, survived
    trials: int = 32                         # complete trials wanted (with the ones already in the storage)
    ranges: dict = field(default_factory=dict)   # KEY -> (lo, hi), replacing SEARCH's box for KEY
    seed: int = 1
    quick: bool = False
    popsize: int | None = None               # CMA-ES's default (4 + 3 ln n) if None
    workers: int | None = None
    dask: str | None = None

    def box(self) -> dict:
        """KEY -> (lo, hi): SEARCH's box with ``ranges`` applied, checked against the controller's table."""
        from quadruped_runtime.controllers import registry
        known = registry()
        if self.controller not in known:
            raise ValueError(f"--controller {self.controller!r}: choose from {', '.join(known)}")
        if self.popsize is not None and self.popsize < 4:
            raise ValueError(f"--popsize {self.popsize}: CMA-ES needs at least 4 (2 parents)")
        table = {p.name: p for p in known[self.controller].table().PARAMETERS}
        box = {**SEARCH.get(self.controller, {}), **self.ranges}
        if not box:
            raise ValueError(f"{self.controller}: no default search box; give --range KEY=LO:HI")
        for key, (lo, hi) in box.items():
            p = table.get(key)
            if p is None or isinstance(p.default, (bool, str, list)):
                raise ValueError(f"--range {key}: not a number parameter of the {self.controller} controller "
                                 f"(its numbers: {', '.join(n for n, q in table.items() if _numeric(q))})")
            if not lo < hi:
                raise ValueError(f"--range {key}={lo}:{hi}: LO must be below HI")
            if (p.lo is not None and lo < p.lo) or (p.hi is not None and hi > p.hi):
                raise ValueError(f"--range {key}={lo}:{hi} leaves the table's range [{p.lo}, {p.hi}]")
        return box


def _fmt(v) -> str:
    return "-" if v is None else f"{v:.3f}"


def _numeric(p) -> bool:
    return isinstance(p.default, (int, float)) and not isinstance(p.default, bool)


def parse_range(item: str) -> tuple:
    """``KEY=LO:HI`` -> (KEY, (lo, hi))."""
    key, sep, raw = item.partition("=")
    try:
        lo, hi = (float(x) for x in raw.split(":"))
    except ValueError:
        raise ValueError(f"--range {item!r}: expected KEY=LO:HI (numbers)") from None
    if not sep or not key:
        raise ValueError(f"--range {item!r}: expected KEY=LO:HI")
    return key, (lo, hi)


def specs_of(study: Study, params: dict) -> list:
    """The in-process trials that score one parameter set: the flat walk, then a push at each leg."""
    tier = QUICK if study.quick else FULL
    controllers = [] if study.controller == "thesis" else [study.controller]
    flat = build("ref", dict(params), controllers, duration=tier["flat_s"] or FLAT_S)
    pushes = [build("ref", {**params, "push.leg": leg, "push.force": study.push}, controllers, duration=PUSH_S)
              for leg in tier["push_legs"]]
    for s in [flat, *pushes]:
        s.refuse_for("inprocess")
    return [flat, *pushes]


def score(study: Study, rows) -> dict:
    """The value of one parameter set from its rows (specs_of's order), and every term of it."""
    flat, pushes = rows[0], rows[1:]
    fell_after = [leg for leg, r in zip((QUICK if study.quick else FULL)["push_legs"], pushes) if r["fell"]]
    speed, cot = flat.get("speed_mps"), flat.get("cost_of_transport")
    out = {"speed_mps": speed, "cost_of_transport": cot, "gait": flat.get("gait"), "fell_flat": bool(flat["fell"]),
           "fell_after_push": ",".join(fell_after)}
    if flat["fell"] or speed is None or cot is None or not math.isfinite(cot):
        out["value"] = FALL_VALUE
        return out
    miss = abs(speed - study.speed) / study.speed
    out["speed_miss"] = miss
    out["value"] = cot + SPEED_WEIGHT * max(0.0, miss - SPEED_TOL) + PUSH_PENALTY * len(fell_after)
    return out


def run_study(study: Study, progress=True) -> dict:
    """Run (or resume) the study until ``study.trials`` trials are complete; write the outputs; the best."""
    import optuna
    from optuna.trial import TrialState
    from tqdm import tqdm

    out = Path(study.out)
    out.mkdir(parents=True, exist_ok=True)
    box = study.box()
    optuna.logging.set_verbosity(optuna.logging.WARNING)
    name = f"{study.controller}_v{study.speed:g}_push{study.push:g}{'_quick' if study.quick else ''}"
    sampler = optuna.samplers.CmaEsSampler(seed=study.seed, popsize=study.popsize, warn_independent_sampling=False)
    opt = optuna.create_study(study_name=name, storage=f"sqlite:///{out / 'study.db'}", sampler=sampler,
                              direction="minimize", load_if_exists=True)
    for t in opt.get_trials(deepcopy=False, states=(TrialState.RUNNING,)):
        opt.tell(t.number, state=TrialState.FAIL)         # left running by a stopped run: trials.csv says so
    cache = Cache(out / ".cache")
    popsize = study.popsize or 4 + int(3 * math.log(len(box)))
    dists = {k: optuna.distributions.FloatDistribution(lo, hi) for k, (lo, hi) in box.items()}

    def complete():
        return len(opt.get_trials(deepcopy=False, states=(TrialState.COMPLETE,)))

    with tqdm(total=study.trials, initial=min(complete(), study.trials), desc=f"optimize {name}", unit="trial",
              disable=not progress) as bar:
        while complete() < study.trials:
            batch = [opt.ask(dists) for _ in range(min(popsize, study.trials - complete()))]
            _generation(study, opt, batch, cache)
            bar.n = min(complete(), study.trials)
            bar.refresh()
    return _report(study, opt, box, out)


def _generation(study: Study, opt, batch, cache):
    """Evaluate one generation's trials as one batch of runs; tell each its value or its failure."""
    from optuna.trial import TrialState
    specs, owners = [], []
    for trial in batch:
        try:
            mine = specs_of(study, trial.params)
        except ValueError as e:                     # the controller's table refused the set
            trial.set_user_attr("error", str(e))
            opt.tell(trial, state=TrialState.FAIL)
            continue
        specs += mine
        owners.append((trial, len(mine)))
    rows = run_specs(specs, cache, study.workers, study.dask, progress=False, keep_errors=True) if specs else []
    at = 0
    for trial, n in owners:
        mine, at = rows[at:at + n], at + n
        errors = [r for r in mine if isinstance(r, Exception)]
        if errors:
            trial.set_user_attr("error", f"{type(errors[0]).__name__}: {errors[0]}")
            opt.tell(trial, state=TrialState.FAIL)
            continue
        s = score(study, mine)
        for k, v in s.items():
            trial.set_user_attr(k, v)
        opt.tell(trial, s["value"])


def _report(study: Study, opt, box: dict, out: Path) -> dict:
    from optuna.trial import TrialState
    trials = opt.get_trials(deepcopy=False)
    keys = list(box)
    attrs = ["value", "speed_mps", "cost_of_transport", "gait", "fell_flat", "fell_after_push", "error"]
    with open(out / "trials.csv", "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["number", "state"] + keys + attrs)
        for t in trials:
            attr = {**t.user_attrs, "value": t.value}
            if t.state == TrialState.FAIL and "error" not in attr:
                attr["error"] = "interrupted (the study was stopped while it ran)"
            w.writerow([t.number, t.state.name] + [t.params.get(k) for k in keys] + [attr.get(k) for k in attrs])
    done = [t for t in trials if t.state == TrialState.COMPLETE]
    report = {"study": opt.study_name, "complete": len(done), "failed": sum(t.state == TrialState.FAIL for t in trials)}
    if done:
        best = opt.best_trial
        report.update({"best": dict(best.params), "value": best.value, **{k: best.user_attrs.get(k) for k in attrs[1:]}})
        write_pattern(out / "best.yaml", study, best)
    _plot(out / "study.png", study, done)
    return report


def write_pattern(path: Path, study: Study, trial):
    """The best set as a parameter file on top of the controller's REF pattern (quadruped trial --pattern FILE)."""
    import yaml
    from quadruped_runtime.controllers import registry
    prefix = registry()[study.controller].prefix
    got = {k: _fmt(trial.user_attrs.get(k)) for k in ("speed_mps", "cost_of_transport")}
    head = (f"# quadruped optimize: {study.controller}, target {study.speed:g} m/s, survives {study.push:g} N at each "
            f"leg's swing onset\n# (trial {trial.number} of {path.parent / 'study.db'}: value {trial.value:.4f}, "
            f"speed {got['speed_mps']} m/s, CoT {got['cost_of_transport']}). On top of the REF pattern:\n"
            f"#   quadruped trial --out DIR --pattern {path}"
            + ("" if study.controller == "thesis" else f" --controller {study.controller}") + "\n")
    body = {f"{prefix}_{leg}": {"ros__parameters": {k: round(float(v), 6) for k, v in trial.params.items()}}
            for leg in LEGS}
    path.write_text(head + yaml.safe_dump(body, sort_keys=False))


def _plot(path: Path, study: Study, done):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from quadruped_analysis.figures import save
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 3.8))
    vals = [t.value for t in sorted(done, key=lambda t: t.number)]
    a.plot(range(len(vals)), vals, "o", ms=4, label="trial")
    a.plot(range(len(vals)), [min(vals[:i + 1]) for i in range(len(vals))], "-", drawstyle="steps-post", label="best so far")
    a.set_xlabel("complete trial")
    a.set_ylabel("value (CoT + penalties)")
    a.set_yscale("log")
    a.legend(fontsize=8)
    a.set_title(f"{study.controller}: target {study.speed:g} m/s, {study.push:g} N pushes")
    ok = [t for t in done if not t.user_attrs.get("fell_flat") and t.user_attrs.get("speed_mps") is not None]
    pushed = [t for t in ok if t.user_attrs.get("fell_after_push")]
    survived = [t for t in ok if not t.user_attrs.get("fell_after_push")]
    for group, style, label in ((survived, "o", "walks, survives the pushes"), (pushed, "x", "falls after a push")):
        pts = [(t.user_attrs["speed_mps"], t.user_attrs["cost_of_transport"]) for t in group]
        if pts:
            b.plot(*zip(*pts), style, ms=5, label=label)
    b.axvline(study.speed, color="grey", lw=0.8, ls="--", label="target speed")
    b.set_xlabel("speed (m/s)")
    b.set_ylabel("cost of transport")
    b.legend(fontsize=8)
    b.grid(alpha=0.3)
    save(fig, path, dpi=110)


FRONT_SPEEDS = (0.15, 0.3, 0.45, 0.6)          # m/s: across Fig 4.15's 0.08-0.72
FRONT_TRIALS = {True: 16, False: 32}


def optimize_front(out: Path, quick: bool, workers: int):
    """`quadruped experiment optimize_front`: the speed-cost front, a study per controller and target speed
    (quadruped optimize's value, 4 N pushes), beside the thesis's adjusted patterns of Fig 4.15
    (OUT/fig4_15_adjusted.csv's settings, each walked 20 s for its cost of transport)."""

    from quadruped_experiments.common import _fmt as fmt, _write
    out = Path(out)
    rows = []
    for controller in ("thesis", "tegotae"):
        for i, v in enumerate(FRONT_SPEEDS):       # a seed per target: the studies do not draw the same sets
            s = Study(out / ".optimize" / f"{controller}_{v:g}{'_quick' if quick else ''}_s{i + 1}", controller, v,
                      4.0, FRONT_TRIALS[quick], seed=i + 1, quick=quick, workers=workers)
            r = run_study(s)
            rows.append([controller, v, r.get("value"), r.get("speed_mps"), r.get("cost_of_transport"), r.get("gait"),
                         r.get("fell_after_push") or "", "; ".join(f"{k}={x:.4g}" for k, x in r.get("best", {}).items())])
    adjusted = out / "fig4_15_adjusted.csv"
    if not adjusted.exists():
        raise ValueError(f"{adjusted}: run quadruped experiment fig4_15_adjusted first (its settings are compared)")
    with open(adjusted) as f:
        points = [r for r in csv.DictReader(f) if r["reached"] == "True"]
    sets = [{"T_sw": float(p["T_sw"]), "beta": float(p["beta"]), "FL.c": float(p["c_fore"]),
             "FR.c": float(p["c_fore"]), "HL.c": float(p["c_hind"]), "HR.c": float(p["c_hind"]),
             "FL.dy_aep": float(p["dy_aep_fore"]), "FR.dy_aep": float(p["dy_aep_fore"])} for p in points]
    walks = run_specs([build("ref", x, duration=FLAT_S) for x in sets], Cache(out / ".cache" / "optimize_front"),
                      workers, label="optimize_front")
    for x, w in zip(sets, walks):
        rows.append(["thesis, Fig 4.15 adjusted", None, None, w["speed_mps"], w["cost_of_transport"], w["gait"],
                     "", "; ".join(f"{k}={x[k]:.4g}" for k in ("T_sw", "beta", "FL.c", "HL.c", "FL.dy_aep"))])
    header = ["source", "target_speed_mps", "value", "speed_mps", "cost_of_transport", "gait", "fell_after_push",
              "parameters"]
    md = ["# optimize_front: the speed-cost front (quadruped optimize) beside the thesis's adjusted patterns\n",
          (optimize_front.__doc__ or "").split("\n\n")[0].split(": ", 1)[1].replace("\n    ", " ").strip()
          + f" {FRONT_TRIALS[quick]} complete trials per study ({'quick' if quick else 'full'} tier: "
          + ("8 s flat walks, pushes at HL and FL" if quick else "20 s flat walks, pushes at every leg") + ").\n",
          "| source | target (m/s) | value | speed (m/s) | CoT | gait | parameters |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        md.append(f"| {r[0]} | {fmt(r[1], 'g')} | {fmt(r[2])} | {fmt(r[3])} | {fmt(r[4])} | {r[5]} | {r[7]} |")
    _write(out, "optimize_front", header, rows, "\n".join(md) + "\n")
    _plot_front(out / "optimize_front.png", rows)
    return rows


def _plot_front(path: Path, rows):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from quadruped_analysis.figures import save
    fig, ax = plt.subplots(figsize=(6.5, 4))
    for source, style in (("thesis", "o-"), ("tegotae", "s-"), ("thesis, Fig 4.15 adjusted", "k^")):
        pts = sorted((r[3], r[4]) for r in rows if r[0] == source and r[3] is not None and r[4] is not None)
        if pts:
            ax.plot(*zip(*pts), style, ms=6, label=source + (" (optimized)" if "adjusted" not in source else ""))
    for v in FRONT_SPEEDS:
        ax.axvline(v, color="grey", lw=0.6, ls=":")
    ax.set_xlabel("speed (m/s)")
    ax.set_ylabel("cost of transport")
    ax.set_title("least cost of transport at each target speed (dotted), 4 N pushes survived")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    save(fig, path, dpi=110)

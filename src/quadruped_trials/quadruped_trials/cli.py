"""`quadruped`: walking trials, reports, bag info, experiments and the benchmark.

    quadruped trial --out DIR [--duration S] [--pattern ref|lng|fst|FILE.yaml] [--config FILE ...] [--set KEY=VALUE ...]
                    [--layout composed|nodes|roles] [--mode lockstep|free] [--realtime-factor R] [--push LEG:F]
    quadruped report BAG [--out DIR]
    quadruped bag info BAG
    quadruped experiment NAME|all [--quick] [--out DIR] [--jobs N]
    quadruped bench [--out FILE]
    quadruped video BAG [--out FILE.gif|FILE.mp4] [--from S] [--to S]
    quadruped sweep ...                 (a grid of in-process trials, cached; --dask)
    quadruped swap OLD:NEW ...          (swap leg controllers on a live graph)
    quadruped league [--quick] [--entrant NAME] [--dask [ADDRESS]]
    quadruped optimize --out DIR [--controller NAME] [--speed V] [--push F] [--trials N] [--dask [ADDRESS]]
    quadruped soak --out DIR [--duration S] [--every S] [--check]
"""
from __future__ import annotations

import argparse
import json
import math
import os
import signal
import sys
from pathlib import Path

from quadruped_analysis import summary as summary_file
from quadruped_runners.runs import timing_from_bag, trial_summary
from quadruped_runners.spec import DEFAULT_LAYOUT, LAYOUTS, build
from quadruped_runtime import controllers


def print_summary(s: dict, file=None):
    file = file or sys.stdout
    b = s.get("beta") or {}
    fmt = lambda v, f="{:.3f}": "n/a" if v is None or (isinstance(v, float) and not math.isfinite(v)) else f.format(v)  # noqa: E731
    print(f"  fell: {s['fell']}   sim {fmt(s['sim_duration_s'], '{:.2f}')} s", file=file)
    print(f"  T_tot {fmt(s['T_tot_s'])} s   gamma {fmt(s['gamma'])}   beta "
          + " ".join(f"{k} {fmt(v)}" for k, v in b.items()), file=file)
    print(f"  roll amplitude {fmt(s['roll_amplitude_rad'], '{:.4f}')} rad   I_r {fmt(s['regularity_index'], '{:.2f}')}"
          f"   speed {fmt(s['speed_mps'])} m/s   walk gait: {s.get('walk')}", file=file)
    if "gait" in s:
        print(f"  gait: {s['gait']} (touchdowns of FL, HR, FR after HL: "
              + ", ".join(fmt(v, '{:.2f}') for v in (s.get("relative_phases") or {}).values())
              + f" cycles)   cost of transport {fmt(s.get('cost_of_transport'), '{:.2f}')}", file=file)
    if s.get("samples_missing"):
        print(f"  incomplete: {s['samples_missing']} control periods lack one of the four phase states or /odom "
              "(lock-step: lost messages; free-running: states a controller skipped); metrics over the rest", file=file)


def _trial_spec(a):
    """The trial's specification from ``quadruped trial``'s arguments (ValueError / FileNotFoundError: bad input)."""
    sets = list(a.set or [])
    if a.mode:
        sets.append(f"sim.mode={a.mode}")
    if a.realtime_factor is not None:
        sets.append(f"sim.realtime_factor={a.realtime_factor}")
        if (a.mode or "lockstep") == "free":
            sets.append("sim.pace=fixed")          # an explicit R is held as asked
    sets += push_sets(a.push)
    spec = build(a.pattern, sets, a.controller or (), a.config, duration=a.duration, layout=a.layout,
                 coordination=a.coordination, foxglove=a.foxglove)
    spec.refuse_for("composed" if spec.layout == "composed" else "processes")
    return spec


def _run_with_progress(spec, out: Path):
    """The trial through the graph with a progress bar in sim seconds; (run, exit status if it did not finish)."""
    from tqdm import tqdm

    from quadruped_runtime.node_main import remember_sigint

    from quadruped_runners.bringup import run_trial

    interrupted, previous = remember_sigint()   # a SIGINT came: whatever it is raised as, it is an interruption
    with tqdm(total=spec.duration, unit="sim s", bar_format="{l_bar}{bar}| {n:.1f}/{total:.0f} sim s "
              "[{elapsed}<{remaining}]", mininterval=0.5 if sys.stderr.isatty() else 10.0) as bar:
        try:
            run = run_trial(spec, out, progress=lambda d: bar.update(min(d, spec.duration - bar.n)))
            bar.update(spec.duration - bar.n)
            return run, None
        except KeyboardInterrupt:
            print("\ninterrupted: every process stopped; the bag was finalised", file=sys.stderr)
            return None, 130
        except RuntimeError as e:
            if interrupted:        # Ctrl-C inside rclpy's C++ code reaches Python as a RuntimeError (pybind11)
                print("\ninterrupted: every process stopped; the bag was finalised", file=sys.stderr)
                return None, 130
            print(f"quadruped trial: {e}", file=sys.stderr)
            return None, 1
        finally:
            signal.signal(signal.SIGINT, previous)


def cmd_trial(a):
    from quadruped_analysis import figures

    try:
        spec = _trial_spec(a)
    except (ValueError, FileNotFoundError) as e:
        print(f"quadruped trial: {e}", file=sys.stderr)
        return 2
    out = Path(a.out)
    if (out / "bag").exists():
        print(f"quadruped trial: {out / 'bag'} already exists; choose another --out (nothing was overwritten)",
              file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    print(f"layout: {spec.layout} ({LAYOUTS[spec.layout]})", file=sys.stderr)
    if spec.foxglove is not None:
        print(f"live view: open ws://127.0.0.1:{spec.foxglove} in the Foxglove app", file=sys.stderr)
    run, status = _run_with_progress(spec, out)
    if status is not None:
        return status
    summary = trial_summary(spec, run)
    summary_file.write(out / "summary.json", summary)
    figs = figures.all_figures(run.series, summary, out)
    if not a.no_video:                    # a short clip of the end of the walk, beside the figures
        from .video import render
        end = summary["sim_duration_s"]
        render(run.bag, out / "clip.gif", max(0.0, end - 3.0), end, progress=sys.stderr.isatty())
        figs.append(str(out / "clip.gif"))
    print(f"Gait summary (steady state, t >= {summary['steady_start_s']:g} s):")
    print_summary(summary)
    print_timing(summary)
    if spec.push:
        p = summary["push"]
        print(f"  push {p['force']} N left at {p['leg']} swing onset #{p['cycle']}: " + (
            f"applied at t = {p['applied_at_s']:.3f} s, walk survived: {p['survived']}" if p["applied_at_s"] is not None
            else "never applied (no such swing onset in the trial)"))
    print(f"bag:     {run.bag}\nsummary: {out / 'summary.json'}\nfigures: " + ", ".join(Path(f).name for f in figs))
    return 0


def _refusing(name: str, *errors):
    """A command that turns ``errors`` into one line on stderr and exit status 2 (bad input, not a bug)."""
    def wrap(fn):
        def cmd(a):
            try:
                return fn(a)
            except errors as e:
                print(f"quadruped {name}: {e}", file=sys.stderr)
                return 2
        return cmd
    return wrap


def _pattern(names):
    """--pattern: a walking pattern's name, or an existing YAML parameter file."""
    def check(value: str) -> str:
        if value in names:
            return value
        if value.endswith((".yaml", ".yml")):
            if not Path(value).is_file():
                raise argparse.ArgumentTypeError(f"{value}: no such file")
            return value
        raise argparse.ArgumentTypeError(f"{value!r}: choose from {', '.join(names)} or give a FILE.yaml")
    return check


def push_sets(text) -> list:
    """--push LEG:FORCE[:CYCLE] -> the --set items of that push (none without --push)."""
    if not text:
        return []
    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ValueError(f"--push {text!r}: expected LEG:FORCE[:CYCLE], e.g. HL:10 or FR:8:2")
    return [f"push.{k}={v}" for k, v in zip(("leg", "force", "cycle"), parts)]


def print_timing(s: dict, file=None):
    file = file or sys.stdout
    t = s.get("timing") or {}
    if "realtime_factor_achieved" in t:
        print(f"  real-time factor {t['realtime_factor_achieved']:.3f} (simulator)   answer latency p50 "
              f"{t['answer_latency_p50_ms']:.2f} ms p99 {t['answer_latency_p99_ms']:.2f} ms", file=file)
        if t.get("leg_periods"):
            print(f"  free-running periods: on time {t['on_time_pct']:.2f} %, late {t['late_pct']:.2f} %, "
                  f"missing {t['missing_pct']:.2f} %", file=file)
            if "pace" in t:
                print(f"  pace: R {t['realtime_factor_pace']:.3f} at the end ({t['pace']})", file=file)
            if t["on_time_pct"] < 99.0:
                print(f"  WARNING: {100 - t['on_time_pct']:.1f} % of the commands came late or not at all: the legs "
                      "acted on older commands than the actuation delay allows, so this is not the walk the graph "
                      "computes when it keeps up; let the pace adapt (no --realtime-factor) or lower R", file=file)
    cpu = s.get("cpu_ms_per_period")
    if cpu:
        print("  CPU per 2 ms period (ms): " + ", ".join(f"{k} {v:.2f}" for k, v in cpu.items())
              + f"; total {sum(cpu.values()):.2f}", file=file)


def cmd_report(a):
    from quadruped_analysis import figures
    from quadruped_runners.runs import series_from_bag

    bag = Path(a.bag)
    try:
        series = series_from_bag(bag)
    except (FileNotFoundError, ValueError) as e:
        print(f"quadruped report: {e}", file=sys.stderr)
        return 2
    out = Path(a.out) if a.out else bag.parent
    out.mkdir(parents=True, exist_ok=True)
    summary = series.summary()
    summary["timing"] = timing_from_bag(bag)
    old = out / "summary.json"
    if old.exists():
        try:
            prev = json.loads(old.read_text())
            for k in ("configuration", "layout", "push", "wall_duration_s", "real_time_factor", "cpu_ms_per_period"):
                if k in prev:
                    summary[k] = prev[k]
        except ValueError:
            pass
    summary_file.write(out / "summary.json", summary)
    figs = figures.all_figures(series, summary, out)
    print(f"Gait summary of {bag}:")
    print_summary(summary)
    print_timing(summary)
    print(f"summary: {out / 'summary.json'}\nfigures: " + ", ".join(Path(f).name for f in figs))
    return 0


def cmd_bag_reindex(a):
    """rosbag2's `ros2 bag reindex`: a bag whose recorder was killed gets its summary and metadata back."""
    from quadruped_recorder.bag import rewrite

    try:
        n = rewrite(a.bag)
    except (FileNotFoundError, FileExistsError) as e:
        print(f"quadruped bag reindex: {e}", file=sys.stderr)
        return 2
    print(f"{a.bag}: rewritten with its summary and metadata.yaml, {n} messages (those of its complete chunks)")
    return 0


def cmd_bag_info(a):
    from quadruped_recorder.bag import info

    try:
        d = info(a.bag)
    except FileNotFoundError as e:
        print(f"quadruped bag info: {e}", file=sys.stderr)
        return 2
    print(f"Files:     {d['path']}\nDuration:  {d['duration_s']:.3f} s\nStart:     {d['start_s']:.3f} s (sim time)\n"
          f"Messages:  {d['message_count']}\nTopics:")
    w = max((len(t) for t in d["topics"]), default=5)
    wt = max((len(v["type"]) for v in d["topics"].values()), default=4)
    print(f"  {'topic':<{w}}  {'type':<{wt}}  {'count':>8}")
    for t, v in sorted(d["topics"].items()):
        print(f"  {t:<{w}}  {v['type']:<{wt}}  {v['count']:>8}")
    return 0


@_refusing("experiment", ValueError)
def cmd_experiment(a):
    from .experiments import run_experiment

    for name in run_experiment(a.name, Path(a.out), quick=a.quick, workers=a.jobs):
        made = [f"{name}.{x}" for x in ("csv", "md", "png") if (Path(a.out) / f"{name}.{x}").exists()]
        print(f"results in {a.out}: {', '.join(made)}")
    return 0


@_refusing("league", ValueError)
def cmd_league(a):
    from quadruped_studies.league import league

    rows = league(Path(a.out), a.quick, a.jobs or os.cpu_count() or 1, a.entrant or (), a.dask, a.graph)
    print(f"{len(rows)} entrants: {Path(a.out) / 'league.md'}, league.csv, league.png")
    return 0


@_refusing("optimize", ValueError)
def cmd_optimize(a):
    from quadruped_studies.optimize import Study, parse_range, run_study

    study = Study(Path(a.out), a.controller, a.speed, a.push, a.trials, dict(parse_range(r) for r in a.range or ()),
                  a.seed, a.quick, a.popsize, a.jobs, a.dask)
    r = run_study(study)
    print(f"{r['complete']} complete, {r['failed']} failed trials in {Path(a.out) / 'study.db'} ({r['study']})")
    if "best" in r:
        got = {k: "-" if r[k] is None else f"{r[k]:.3f}" for k in ("speed_mps", "cost_of_transport")}
        print(f"best: value {r['value']:.4f} (speed {got['speed_mps']} m/s, CoT {got['cost_of_transport']}, "
              f"{r['gait']}): " + ", ".join(f"{k}={v:.4g}" for k, v in r["best"].items()))
        print(f"pattern: {Path(a.out) / 'best.yaml'}; trials.csv, study.png")
    return 0


def cmd_soak(a):
    from quadruped_bench.soak import DEFAULT_KINDS, FAULTS, Soak, run_soak, verdict

    kinds = tuple(a.faults.split(",")) if a.faults else DEFAULT_KINDS
    bad = [k for k in kinds if k not in FAULTS]
    if bad or a.duration <= 0 or a.every <= 0:
        print("quadruped soak: " + (f"--faults {','.join(bad)}: choose from {', '.join(FAULTS)}" if bad
                                     else "--duration and --every are positive wall seconds"), file=sys.stderr)
        return 2
    out = Path(a.out)
    if out.exists() and any(out.iterdir()):
        print(f"quadruped soak: {out} exists and is not empty (a soak never writes over one)", file=sys.stderr)
        return 2
    out.mkdir(parents=True, exist_ok=True)
    report = run_soak(Soak(out, a.duration, a.every, a.seed, kinds))
    print(f"soak: {report['wall_s']:.0f} s of walking, {len(report['faults'])} faults, "
          f"{len(report['falls'])} falls ({sum(not f['allowed'] for f in report['falls'])} not after a fault that "
          f"may make it fall), {len(report['deaths'])} unplanned process exits")
    for name, g in sorted(report["memory"].items()):
        late = g.get("second_half_MB_per_hour")
        print(f"  {name:28s} {g['first_MB']:7.1f} -> {g['last_MB']:7.1f} MB  ({g['MB_per_hour']:+.1f} MB/h"
              + (f", {late:+.1f} MB/h in the second half)" if late is not None else ")"))
    print(f"  commands on time: min {report['on_time_pct']['min']}%, last {report['on_time_pct']['last']}%")
    rf = report["realtime_factor"]
    print(f"  real-time factor achieved: min {rf['min']}, median {rf['median']}, max {rf['max']}, last {rf['last']}")
    for b in report["bags"]:
        print(f"  {b['bag']}: " + (f"{b['messages']} messages, {len(b['gaps'])} /odom gaps, {len(b['resets'])} "
                                   "runs after a reset" if b["readable"] else f"NOT READABLE: {b['error']}"))
    print(f"report: {out / 'soak.json'}, {out / 'soak.png'}")
    if report["interrupted"]:
        return 130
    failures = verdict(report, a.max_growth)
    for f in failures:
        print(f"soak: FAILED: {f}", file=sys.stderr)
    return 1 if (a.check and failures) else 0


@_refusing("video", FileNotFoundError, ValueError)
def cmd_video(a):
    from .video import render

    n = render(a.bag, a.out, getattr(a, "from"), a.to, a.fps)
    print(f"video: {a.out} ({n} frames)")
    return 0


@_refusing("sweep", ValueError)
def cmd_sweep(a):
    from quadruped_runners.sweep import METRICS, parse_axis, run_sweep

    axes = [parse_axis(s) for s in a.set]
    metrics = [m for m in a.metrics.split(",") if m]
    bad = [m for m in metrics if m not in METRICS]
    if bad:
        raise ValueError(f"--metrics {','.join(bad)}: choose from {', '.join(METRICS)}")
    rows = run_sweep(axes, Path(a.out), a.pattern, a.duration, a.coordination, a.zip, a.jobs, a.dask, a.cache, metrics,
                     controllers=a.controller or ())
    print(f"{len(rows)} trials: {Path(a.out).with_suffix('.csv')}, {Path(a.out).with_suffix('.png')}")
    return 0


def cmd_swap(a):
    import rclpy
    from quadruped_runtime.executor import make_executor

    from quadruped_runners.swap import Switcher

    pairs = []
    for item in a.pairs:
        if ":" not in item:
            print(f"quadruped swap: {item!r}: expected OLD:NEW node names", file=sys.stderr)
            return 2
        pairs.append(tuple(item.split(":", 1)))
    rclpy.init()
    node = rclpy.create_node("quadruped_swap")
    ex = make_executor()
    ex.add_node(node)
    try:
        ok, msg = Switcher(node, lambda s: ex.spin_once(timeout_sec=s)).switch(pairs)
    except RuntimeError as e:
        ok, msg = False, str(e)
    finally:
        node.destroy_node()
        rclpy.try_shutdown()
    print(msg, file=sys.stdout if ok else sys.stderr)
    return 0 if ok else 1


def cmd_bench(a):
    from quadruped_bench.bench import executor, main as bench, pace_main
    if a.pace:
        with executor(a.executor or os.environ.get("QUADRUPED_EXECUTOR", "events")):
            pace_main(a.out if a.out != "bench.json" else "bench_pace.json", a.free_seconds, a.pace)
        return 0
    bench(a.out, a.seconds, a.executor, a.free_seconds)
    return 0


def _trial_parser(sub):
    """quadruped trial"""
    patterns = sorted(controllers.get(controllers.DEFAULT).patterns)
    known = ", ".join(controllers.registry())
    t = sub.add_parser("trial", help="run a walking trial through the ROS graph")
    t.add_argument("--out", required=True, help="output directory (bag/, summary.json, figures)")
    t.add_argument("--duration", type=float, default=20.0, help="sim seconds (default 20)")
    t.add_argument("--pattern", default="ref", type=_pattern(patterns), metavar="|".join(patterns) + "|FILE.yaml",
                   help="walking pattern (Sec 5.4), or a parameter file on top of REF (quadruped optimize's best.yaml)")
    t.add_argument("--config", action="append", help="extra leg-controller parameter file(s), applied last")
    t.add_argument("--set", action="append", metavar="KEY=VALUE",
                   help="KEY (all legs), LEG.KEY (one leg), sim.KEY, terrain.KEY, push.KEY, controller, coordination "
                        "(the grammar: quadruped_runners/spec.py)")
    t.add_argument("--controller", action="append", metavar="NAME|LEG=NAME", default=None,
                   help=f"leg controller ({known}; the entry points quadruped.controllers) for every leg, or "
                        "LEG=NAME for one leg (repeatable, applied in order: --controller tegotae --controller HL=thesis)")
    t.add_argument("--coordination", action="store_true", help="also run the ascending coordination node")
    t.add_argument("--foxglove", type=int, nargs="?", const=8765, default=None, metavar="PORT",
                   help="serve the running graph to the Foxglove app on ws://127.0.0.1:PORT (default 8765); pair "
                        "it with --realtime-factor 1 to watch at real time")
    t.add_argument("--no-video", action="store_true", help="skip the clip of the walk's last 3 s (clip.gif)")
    t.add_argument("--push", metavar="LEG:FORCE[:CYCLE]", default=None,
                   help="push the trunk FORCE newtons toward the left for 0.1 s at the CYCLE-th swing onset of LEG "
                        "after 5 s (Sec 5.2.1; starts the lateral_push node); the summary says whether the walk survived")
    t.add_argument("--mode", choices=("lockstep", "free"), default=None,
                   help="lockstep (default: deterministic) or free (the simulator paces to the wall clock, as a "
                        "robot runs; = --set sim.mode=free)")
    t.add_argument("--realtime-factor", type=float, default=None, metavar="R",
                   help="sim seconds per wall second: free mode's pace (default 1); lock-step's cap "
                        "(default 0 = as fast as possible)")
    t.add_argument("--layout", choices=list(LAYOUTS), default=DEFAULT_LAYOUT,
                   help="nodes: a process per node, as `ros2 run` gives; roles: the four leg controllers "
                        "in one process (composition by role), the other nodes each in their own; composed: every "
                        "node in this process on one executor, delivering in-process (the default: the fastest)")
    t.add_argument("--composed", action="store_const", const="composed", dest="layout",
                   help="= --layout composed")
    t.set_defaults(fn=cmd_trial)


def _bag_parsers(sub):
    """quadruped report, quadruped bag info | reindex"""
    r = sub.add_parser("report", help="recompute summary.json and the figures from a bag")
    r.add_argument("bag")
    r.add_argument("--out", help="where to write (default: next to the bag)")
    r.set_defaults(fn=cmd_report)
    b = sub.add_parser("bag", help="bag tools")
    bsub = b.add_subparsers(dest="bagcmd", required=True)
    bi = bsub.add_parser("info", help="topics, types, counts, duration")
    bi.add_argument("bag")
    bi.set_defaults(fn=cmd_bag_info)
    bx = bsub.add_parser("reindex", help="give a bag whose recorder was killed its summary and metadata back "
                                         "(as ros2 bag reindex): every reader opens it then")
    bx.add_argument("bag")
    bx.set_defaults(fn=cmd_bag_reindex)


def _cluster_arguments(p):
    """--jobs and --dask: where a command's trials run."""
    p.add_argument("--jobs", type=int, default=None, help="parallel trials (default: the cores)")
    p.add_argument("--dask", nargs="?", const="", default=None, metavar="ADDRESS",
                   help="run on Dask: a scheduler's address, or none for a LocalCluster on 127.0.0.1")


def _search_parsers(sub):
    """quadruped league, optimize, soak"""
    known = ", ".join(controllers.registry())
    lg = sub.add_parser("league", help="every registered leg controller scored on the thesis's trials (docs/league.md)")
    lg.add_argument("--out", default="results", help="where league.csv, .md, .png go (default results)")
    lg.add_argument("--quick", action="store_true", help="the quick tier (fewer forces and magnitudes; CI)")
    lg.add_argument("--entrant", action="append", help="only this entrant (repeatable; default: all)")
    lg.add_argument("--graph", action=argparse.BooleanOptionalAction, default=None,
                    help="the scenarios through the ROS graph on this machine (free-running, SIGKILL + restart); "
                         "default: in the full tier only")
    _cluster_arguments(lg)
    lg.set_defaults(fn=cmd_league)
    o = sub.add_parser("optimize", help="the gait that costs least at a target speed, surviving the league's push "
                                        "(Optuna CMA-ES; docs/league.md)")
    o.add_argument("--out", required=True, help="the study's folder: study.db (resumable), best.yaml, trials.csv, study.png")
    o.add_argument("--controller", default="thesis", help=f"whose parameters ({known}; default thesis)")
    o.add_argument("--speed", type=float, default=0.2, help="target speed v* (m/s, default 0.2)")
    o.add_argument("--push", type=float, default=4.0, help="N survived at each leg's swing onset (default 4)")
    o.add_argument("--trials", type=int, default=32, help="complete trials in the study (default 32)")
    o.add_argument("--range", action="append", metavar="KEY=LO:HI",
                   help="search KEY within LO..HI (inside its table's range; default: the controller's box)")
    o.add_argument("--seed", type=int, default=1)
    o.add_argument("--popsize", type=int, default=None, help="CMA-ES population (default 4 + 3 ln n)")
    o.add_argument("--quick", action="store_true", help="8 s flat walks, pushes at HL and FL only (CI)")
    _cluster_arguments(o)
    o.set_defaults(fn=cmd_optimize)
    k = sub.add_parser("soak", help="walk free-running for a long time with a fault every EVERY s (docs/benchmark.md)")
    k.add_argument("--out", required=True, help="output directory (new): the bags, soak.json, soak.png, logs/")
    k.add_argument("--duration", type=float, default=3600.0, help="wall seconds (default 3600)")
    k.add_argument("--every", type=float, default=30.0, help="wall seconds between faults (default 30)")
    k.add_argument("--seed", type=int, default=1, help="the fault schedule's seed (default 1)")
    k.add_argument("--faults", default="", help="the fault kinds, comma-separated (default: all)")
    k.add_argument("--check", action="store_true", help="exit 1 unless what must hold on any machine held")
    k.add_argument("--max-growth", type=float, default=50.0,
                   help="--check: MB a process's resident memory may grow after its first minute (default 50)")
    k.set_defaults(fn=cmd_soak)


def _study_parsers(sub):
    """quadruped experiment, video, sweep"""
    patterns = sorted(controllers.get(controllers.DEFAULT).patterns)
    known = ", ".join(controllers.registry())
    e = sub.add_parser("experiment", help="reproduce a thesis figure or table (in-process runner, parallel)")
    from .experiments import EXPERIMENTS
    e.add_argument("name", choices=[*EXPERIMENTS, "all"], metavar="NAME",
                   help=", ".join(EXPERIMENTS) + "; all: every one of them, in that order (every committed result)")
    e.add_argument("--quick", action="store_true", help="coarse version (a few minutes)")
    e.add_argument("--out", default="results", help="where to write NAME.csv/.md/.png")
    e.add_argument("--jobs", type=int, default=None, help="parallel trials (default: the cores)")
    e.set_defaults(fn=cmd_experiment)
    v = sub.add_parser("video", help="render the robot walking from a bag (GIF or MP4, no display needed)")
    v.add_argument("bag")
    v.add_argument("--out", default="walk.gif", help="FILE.gif or FILE.mp4 (default walk.gif)")
    v.add_argument("--from", type=float, default=None, metavar="S", help="start, sim seconds (default: the bag's)")
    v.add_argument("--to", type=float, default=None, metavar="S", help="end, sim seconds (default: the bag's)")
    v.add_argument("--fps", type=float, default=25.0, help="frames per second of sim time (default 25)")
    v.set_defaults(fn=cmd_video)
    sp = sub.add_parser("sweep", help="a grid of in-process trials over any parameters (cached, resumable; local or Dask)")
    sp.add_argument("--set", action="append", required=True, metavar="KEY=V1,V2|KEY=START:STOP:STEP",
                    help="an axis over any key of quadruped trial's --set (c, FL.dy_aep, sim.friction, push.force, "
                         "terrain.height, model.hip_x, controller, coordination)")
    sp.add_argument("--out", default="results/sweep", help="OUT.csv, OUT.png and the cache OUT.cache/")
    sp.add_argument("--duration", type=float, default=10.0, help="sim seconds per trial (default 10)")
    sp.add_argument("--pattern", default="ref", type=_pattern(patterns), metavar="|".join(patterns) + "|FILE.yaml")
    sp.add_argument("--coordination", action="store_true")
    sp.add_argument("--controller", action="append", metavar="NAME|LEG=NAME", default=None,
                    help=f"leg controller(s) ({known}), as quadruped trial's (an axis: --set controller=thesis,tegotae)")
    sp.add_argument("--zip", action="store_true", help="take the axes side by side instead of crossing them")
    sp.add_argument("--metrics", default="gamma,beta_hind,roll_amplitude_rad", help="what the plot shows")
    _cluster_arguments(sp)
    sp.add_argument("--cache", default=None, help="cache folder (default OUT.cache)")
    sp.set_defaults(fn=cmd_sweep)


def _live_parsers(sub):
    """quadruped swap, bench"""
    sw = sub.add_parser("swap", help="swap leg controllers on a live graph (strict, bumpless)")
    sw.add_argument("pairs", nargs="+", metavar="OLD:NEW", help="e.g. leg_controller_FL:leg_controller_FL_b")
    sw.set_defaults(fn=cmd_swap)
    bn = sub.add_parser("bench", help="real-time factors of the graph and its limits, side by side")
    bn.add_argument("--out", default="bench.json", help="JSON output (default bench.json)")
    bn.add_argument("--seconds", type=float, default=5.0, help="sim seconds per measurement")
    bn.add_argument("--free-seconds", type=float, default=10.0, help="sim seconds of each free-running walk (default 10)")
    bn.add_argument("--executor", choices=("events", "lean", "stock"), default=None,
                    help="what every node spins on (default: $QUADRUPED_EXECUTOR, else events)")
    bn.add_argument("--pace", nargs="?", const="composed", choices=("composed", "roles", "nodes"), default=None,
                    help="only the free-running pace: the default (adaptive) against fixed R 1, 0.75, 0.5, 0.25, "
                         "interleaved, twice, in this layout (default composed); --free-seconds each")
    bn.set_defaults(fn=cmd_bench)


def main(argv=None):
    p = argparse.ArgumentParser(prog="quadruped", description=__doc__, formatter_class=argparse.RawTextHelpFormatter)
    sub = p.add_subparsers(dest="cmd", required=True)
    for add in (_trial_parser, _bag_parsers, _search_parsers, _study_parsers, _live_parsers):
        add(sub)
    a = p.parse_args(argv)
    return a.fn(a)


if __name__ == "__main__":
    sys.exit(main())

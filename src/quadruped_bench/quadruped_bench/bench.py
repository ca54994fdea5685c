"""`quadruped bench`: how fast is the graph, measured against its own limits, in one run.

(a) PyBullet stepping of the model alone (Eq 4.12 at 0.5 ms, standing command)
(b) the in-process controller loop (same cores as the nodes, no DDS)
(c) the full graph in lock-step, every node its own process (simulator, 4 leg
    controllers, coordination, recorder); (c') the same with the four leg controllers in one
    process (quadruped trial --layout roles); CPU per period per process, publishes and
    deliveries per period
(d) the bare message pattern of (c): one publisher, four echo processes, wait for all four
(e) the graph of (c) composed: every node still its own node, all in one process on one
    executor, delivering in-process (quadruped_runtime.intra_process); (e0) the same through DDS
(f) the bare pattern of (e), in one process, in-process; (f0) through DDS
(g) Fast DDS data sharing against the default transport, a bounded message between two processes
    (quadruped_bench.bench_transport)
free-running: the REF walk against the wall clock at the default pace (adaptive, R <= 1), in the
    three layouts: achieved real-time factor, the pace, answer latency, on-time / late / missing
    periods, the gait against lock-step's
Real-time factor = sim seconds per wall second at the 2 ms control period. Every node spins
on the executor chosen by QUADRUPED_EXECUTOR (quadruped_runtime.executor; default 'events',
rclpy's EventsExecutor; 'lean'; 'stock'), the bare patterns (d), (f) too, so that each ratio
compares like with like. The targets are ratios: absolute figures depend on the machine.
"""
from __future__ import annotations

import contextlib
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from quadruped_description import interface
from quadruped_description.model import CONTROL_PERIOD, CONTROL_PERIOD_NS, LEGS, STANCE_KD, STANCE_KP
from quadruped_runtime.stamps import to_msg, to_ns

BENCH_STATE = "/bench/state"     # the bare pattern's state topic (rows d, f)



def bench_world(seconds: float) -> float:
    from quadruped_description.kinematics import inverse
    from quadruped_sim.world import World

    w = World()
    try:
        q, _ = inverse((0.0, 0.18), (0.0, 0.0))
        for i in range(4):
            w.set_command(i, q, (0, 0, 0), STANCE_KP, STANCE_KD)
        n = int(seconds / CONTROL_PERIOD)
        t0 = time.perf_counter()
        for _ in range(n):
            w.step()
            w.state()
        return n * CONTROL_PERIOD / (time.perf_counter() - t0)
    finally:
        w.close()


def bench_inprocess(seconds: float) -> float:
    from quadruped_runners import inprocess
    from quadruped_runners.spec import build

    spec = build("ref", duration=seconds)
    t0 = time.perf_counter()
    s = inprocess.simulate(spec)
    return s.t[-1] / (time.perf_counter() - t0)


# ------------------------------------------------------------- the bare pattern
def _echo_node(context, leg):
    from rclpy.node import Node
    from sensor_msgs.msg import JointState

    from quadruped_runtime import qos

    node = Node(f"echo_{leg}", context=context)
    pub = node.create_publisher(JointState, f"/bench/{leg}/answer", qos.COMMAND, event_callbacks=qos.LEAN_PUB)

    def on_state(msg):
        out = JointState(name=[f"{leg}_{j}/{i}" for j in ("hip", "knee", "ankle") for i in range(5)],
                         position=[0.0] * 15)
        out.header.stamp = msg.header.stamp
        pub.publish(out)

    node.create_subscription(JointState, BENCH_STATE, on_state, qos.STATE, event_callbacks=qos.LEAN_SUB)
    return node


class _Pinger:
    """Publishes a 12-joint state, waits for the four answers, repeats; records round trips."""

    def __init__(self, context):
        from rclpy.node import Node
        from sensor_msgs.msg import JointState

        from quadruped_runtime import qos

        self.node = Node("bench_pinger", context=context)
        self.JointState = JointState
        self.pub = self.node.create_publisher(JointState, BENCH_STATE, qos.STATE, event_callbacks=qos.LEAN_PUB)
        self.got = set()
        for leg in LEGS:
            self.node.create_subscription(JointState, f"/bench/{leg}/answer", lambda m, leg=leg: self._on(leg, m),
                                          qos.COMMAND, event_callbacks=qos.LEAN_SUB)
        self.k = 0
        self.sent_at = 0.0
        self.rtts = []

    def _on(self, leg, msg):
        if to_ns(msg.header.stamp) == self.k * CONTROL_PERIOD_NS:
            self.got.add(leg)
            if len(self.got) == 4:
                self.rtts.append(time.perf_counter() - self.sent_at)
                self.k += 1
                self.send()

    def send(self, again: bool = False):
        if not again:
            self.got = set()
        m = self.JointState(name=[f"j{i}" for i in range(12)], position=[0.0] * 12, velocity=[0.0] * 12,
                            effort=[0.0] * 12)
        m.header.stamp = to_msg(self.k * CONTROL_PERIOD_NS)
        self.sent_at = time.perf_counter()
        self.pub.publish(m)


def echo_main(leg):
    """A bare echo process (used by bench (d)), run as every node executable runs."""
    from quadruped_runtime.node_main import run
    run(lambda: _echo_node(None, leg), f"echo_{leg}", [])


def _drive(context, executor, pinger, steps, subscribers_ready):
    end = time.monotonic() + 30
    while not subscribers_ready():
        executor.spin_once(timeout_sec=0.05)
        if time.monotonic() > end:
            raise RuntimeError("bare pattern: the echo nodes did not connect")
    pinger.send()
    t0 = time.perf_counter()
    deadline = time.monotonic() + 120
    while pinger.k < steps and time.monotonic() < deadline:
        executor.spin_once(timeout_sec=0.5)
        if pinger.k == 0 and time.perf_counter() - pinger.sent_at > 1.0:
            # discovery raced the first message (some echo nodes matched after it): send it again;
            # answers already counted stay counted, and the clock starts at the first full answer
            pinger.send(again=True)
            t0 = time.perf_counter()
    wall = time.perf_counter() - t0
    return pinger.k * CONTROL_PERIOD / wall, pinger.rtts


def bench_bare(steps: int, composed: bool):
    import rclpy
    from quadruped_runtime.executor import make_executor

    from quadruped_runtime.intra_process import for_nodes
    from quadruped_runtime.node_main import loopback_env

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex = make_executor(ctx)
    procs, nodes, intra = [], [], None
    try:
        pinger = _Pinger(ctx)
        ex.add_node(pinger.node)
        if composed:
            for leg in LEGS:
                n = _echo_node(ctx, leg)
                nodes.append(n)
                ex.add_node(n)
            intra = for_nodes(ex, [pinger.node] + nodes)     # like (e): in-process unless QUADRUPED_INTRA_PROCESS=0
        else:
            for leg in LEGS:
                procs.append(subprocess.Popen([sys.executable, "-m", "quadruped_bench.bench", "--echo", leg],
                                              env=loopback_env(os.environ)))

        def ready():
            return (pinger.node.count_subscribers(BENCH_STATE) >= 4
                    and all(pinger.node.count_publishers(f"/bench/{leg}/answer") >= 1 for leg in LEGS))
        return _drive(ctx, ex, pinger, steps, ready)
    finally:
        if intra is not None:
            intra.close()
        for p in procs:
            p.terminate()
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                p.kill()
        for n in nodes:
            n.destroy_node()
        pinger.node.destroy_node()
        ex.shutdown()
        rclpy.try_shutdown(context=ctx)


# ------------------------------------------------------------- the full graph
def _deliveries(bag, subscribers: dict, periods: float) -> tuple[float, float]:
    """(publishes, deliveries) per control period: each message of the bag once per subscriber
    of its topic (every delivery is a DDS wake-up in another node)."""
    from quadruped_recorder.bag import info

    topics = info(bag)["topics"]
    pubs = sum(v["count"] for v in topics.values()) / periods
    dels = sum(v["count"] * subscribers.get(t, 1) for t, v in topics.items()) / periods
    return pubs, dels


def bench_graph(seconds: float, out: Path, composed: bool = False, layout: str = "nodes",
                coordination: bool = True, sim_params: dict | None = None) -> dict:
    """One trial of the REF walk through the graph: real-time factor (sim s per wall s), the
    simulator's answer timing, CPU per period per process, publishes and deliveries per period,
    and the gait summary."""
    from quadruped_runners.bringup import run_composed, run_graph
    from quadruped_runners.spec import build
    from quadruped_runners.runs import timing_from_bag

    spec = build("ref", {f"sim.{k}": v for k, v in (sim_params or {}).items()}, duration=seconds,
                 coordination=coordination, layout="composed" if composed else layout)
    subscribers, cpu = {}, {}

    def count(monitor):
        if not subscribers:
            for name, _ in monitor.node.get_topic_names_and_types():
                # the trial monitor itself follows /clock, /odom and /diagnostics: not part of the graph
                own = 1 if name in (interface.CLOCK, interface.ODOM, interface.DIAGNOSTICS) else 0
                subscribers[name] = max(0, monitor.node.count_subscribers(name) - own)

    if composed:
        r = run_composed(spec, out)
        rtt = (_pct(r.round_trips, 50), _pct(r.round_trips, 99))
    else:
        r = run_graph(spec, out, on_tick=count)
        cpu = r.cpu
        # the simulator process logs its round trips when it stops
        m = re.search(r"round trip .* p50 ([0-9.]+) ms, p99 ([0-9.]+) ms", (out / "logs" / "simulator.log").read_text())
        rtt = (float(m.group(1)), float(m.group(2))) if m else (float("nan"),) * 2
    periods = seconds / CONTROL_PERIOD
    res = {"rtf": seconds / r.wall, "rtt_ms": rtt, "timing": timing_from_bag(r.bag)}
    if cpu:
        res["cpu_ms_per_period"] = {k: 1e3 * v / periods for k, v in cpu.items()}
    if subscribers:
        res["publishes_per_period"], res["deliveries_per_period"] = _deliveries(r.bag, subscribers, periods)
    s = r.series.summary()
    res["gait"] = {k: s[k] for k in ("fell", "T_tot_s", "gamma", "regularity_index")}
    return res


PACE_FIXED = (1.0, 0.75, 0.5, 0.25)
SPEED_CHANGE = 1.25       # the machine's speed may change this much during a pace bench before its ratios mislead


def machine_speed(n: int = 10_000_000) -> float:
    """Wall seconds for ``n`` Python additions: how fast this machine is right now (shared machines of one kind
    differ 3-5x from day to day, and within a bench too)."""
    t0 = time.perf_counter()
    total = 0
    for i in range(n):
        total += i
    return time.perf_counter() - t0


def speed_changed(speeds) -> str | None:
    """A sentence when the machine's speed changed during the bench by more than SPEED_CHANGE, else None."""
    if len(speeds) < 2 or max(speeds) <= SPEED_CHANGE * min(speeds):
        return None
    return (f"the machine's speed changed {max(speeds) / min(speeds):.2f}x during the bench (10 M additions in "
            f"{', '.join(f'{x:.2f}' for x in speeds)} s): the ratios compare runs on different machines")


def bench_pace(seconds: float, out: Path, layout: str = "composed", fixed=PACE_FIXED, rounds: int = 2) -> dict:
    """The free-running pace: the default (adaptive, up to R = 1) against fixed R, interleaved (adaptive, fixed
    R_1, adaptive, fixed R_2, ...; ``rounds`` times over): each run's achieved real-time factor and share of
    commands on time; the highest fixed R with >= 99 % on time, and what the default achieved against it (issue's
    target: >= 0.9 of it)."""
    runs, speeds = [], [machine_speed()]
    for k in range(rounds):
        if k:
            speeds.append(machine_speed())
        for r_fixed in fixed:
            for pace, rate in (("adaptive", 1.0), ("fixed", r_fixed)):
                name = f"{len(runs):02d}_{pace}_{rate:g}"
                print(f"  pace {pace}, R {rate:g} (round {k + 1} of {rounds}) ...", flush=True)
                g = bench_graph(seconds, out / name, composed=layout == "composed", layout=layout, coordination=False,
                                sim_params={"mode": "free", "pace": pace, "realtime_factor": rate})
                t = g["timing"]
                runs.append({"pace": pace, "R": rate, "rtf": t.get("realtime_factor_achieved"),
                             "rtf_steady": t.get("realtime_factor_steady"),
                             "on_time_pct": t.get("on_time_pct"), "pace_end": t.get("realtime_factor_pace"),
                             "fell": g["gait"]["fell"]})
    speeds.append(machine_speed())
    kept = [r for r in runs if r["pace"] == "fixed" and (r["on_time_pct"] or 0) >= 99.0 and not r["fell"]]
    best = max((r["R"] for r in kept), default=None)
    adaptive = [r["rtf"] for r in runs if r["pace"] == "adaptive" and r["rtf"] is not None]
    ratio = None if best is None or not adaptive else float(np.median(adaptive)) / best
    best_rtf = None if best is None else float(np.median([r["rtf"] for r in kept if r["R"] == best]))
    # after the start-up (the adaptive pace's slow start, which the issue's target leaves out): the world's speed
    steady = [r["rtf_steady"] for r in runs if r["pace"] == "adaptive" and r.get("rtf_steady") == r.get("rtf_steady")
              and r.get("rtf_steady") is not None]
    best_steady = None if best is None else float(np.median([r["rtf_steady"] for r in kept if r["R"] == best]))
    return {"layout": layout, "seconds": seconds, "runs": runs, "machine_speed_s": speeds,
            "speed_changed": speed_changed(speeds), "best_fixed_R_on_time": best,
            "best_fixed_rtf_median": best_rtf, "adaptive_rtf_median": float(np.median(adaptive)) if adaptive else None,
            "ratio": ratio, "ratio_achieved": None if ratio is None else float(np.median(adaptive)) / best_rtf,
            "adaptive_rtf_steady_median": float(np.median(steady)) if steady else None,
            "ratio_steady": None if best is None or not steady else float(np.median(steady)) / best,
            "ratio_steady_achieved": None if best_steady is None or not steady else float(np.median(steady)) / best_steady}


def print_pace(p: dict):
    print(f"\nfree-running pace, layout {p['layout']}, {p['seconds']:g} s each, interleaved:")
    for r in p["runs"]:
        print(f"  {r['pace']:<8} R {r['R']:<5g}: achieved {r['rtf'] or float('nan'):.3f} "
              f"(after the start-up {r.get('rtf_steady') or float('nan'):.3f}), on time "
              f"{r['on_time_pct'] or float('nan'):.2f} %, pace at the end {r['pace_end'] or float('nan'):.3f}, "
              f"fell {r['fell']}")
    best = p["best_fixed_R_on_time"]
    print(f"  the highest fixed R with >= 99 % on time: {best if best is not None else 'none'}; the default achieved "
          f"{p['adaptive_rtf_median'] or float('nan'):.3f} (median), "
          f"{'–' if p['ratio'] is None else format(p['ratio'], '.2f')} of it (target >= 0.9), "
          f"{'–' if p['ratio'] is None else format(p['ratio_achieved'], '.2f')} of what that fixed R achieved")
    if p.get("ratio_steady") is not None:
        print(f"  after the start-up (the slow start left out): the default achieved {p['adaptive_rtf_steady_median']:.3f} "
              f"(median), {p['ratio_steady']:.2f} of that fixed R (target >= 0.9), {p['ratio_steady_achieved']:.2f} of "
              "what it achieved after its own first period")
    print(f"  the machine: 10 M additions in {', '.join(f'{x:.2f}' for x in p['machine_speed_s'])} s "
          "(before, between the rounds, after)")
    if p["speed_changed"]:
        print(f"  warning: {p['speed_changed']}")


def pace_main(out_file: str | None = None, seconds: float = 10.0, layout: str = "composed"):
    """`quadruped bench --pace`: bench_pace alone, printed and written to JSON."""
    p = bench_pace(seconds, Path(tempfile.mkdtemp(prefix="quadruped-bench-pace-")), layout)
    print_pace(p)
    path = Path(out_file) if out_file else Path("bench_pace.json")
    path.write_text(json.dumps(p, indent=2, default=float) + "\n")
    print(f"\nwritten: {path}")
    return p


@contextlib.contextmanager
def _environment(name: str, value: str):
    """Every node started meanwhile (in this process or a child) sees ``name=value``."""
    old = os.environ.get(name)
    os.environ[name] = value
    try:
        yield
    finally:
        if old is None:
            del os.environ[name]
        else:
            os.environ[name] = old


def executor(kind: str):
    """Every node started meanwhile spins on ``kind`` (quadruped_runtime.executor.make_executor)."""
    return _environment("QUADRUPED_EXECUTOR", kind)


def intra_process(on: bool):
    """Nodes started meanwhile deliver in-process among the nodes of one process (on) or only through DDS."""
    return _environment("QUADRUPED_INTRA_PROCESS", "1" if on else "0")


def _pct(x, q):
    return float(np.percentile(np.asarray(x) * 1e3, q)) if x else float("nan")


# ratios of one run (absolute figures depend on the machine's speed); the free-running walk at the default pace
TARGETS = {"ratio_e_b": ">= 0.7", "ratio_c_d": ">= 0.8", "ratio_b_a": ">= 0.9", "free_on_time_pct": ">= 99",
           "free_gamma_diff": "<= 0.03", "free_I_r": ">= 3"}
FREE_LAYOUTS = ("composed", "roles", "nodes")


def main(out_file: str | None = None, seconds: float = 5.0, kind: str | None = None, free_seconds: float = 10.0):

    kind = kind or os.environ.get("QUADRUPED_EXECUTOR", "events")
    res, rtt, graphs = _measure(kind, seconds, free_seconds, Path(tempfile.mkdtemp(prefix="quadruped-bench-")))
    _derive(res, rtt, graphs, free_seconds)
    _print(res, rtt, graphs, kind, free_seconds)
    res["machine"] = {"cpus": os.cpu_count()}
    path = Path(out_file) if out_file else Path("bench.json")
    path.write_text(json.dumps(res, indent=2, default=float) + "\n")
    print(f"\nwritten: {path}")
    return res


def _measure(kind: str, seconds: float, free_seconds: float, tmp: Path):
    """Every row, measured one after the other: (figures, round trips, graph trials)."""
    res, rtt, graphs = {"executor": kind}, {}, {}
    steps = int(seconds / CONTROL_PERIOD)
    with executor(kind):
        print("measuring (a) PyBullet alone ...", flush=True)
        res["a_world"] = bench_world(seconds)
        print("measuring (b) in-process controller loop ...", flush=True)
        res["b_inprocess"] = bench_inprocess(seconds)
        print("measuring (c) full graph, lock-step, one process per node ...", flush=True)
        graphs["c"] = bench_graph(seconds, tmp / "c")
        print("measuring (c') full graph, lock-step, the leg controllers in one process ...", flush=True)
        graphs["c_roles"] = bench_graph(seconds, tmp / "c_roles", layout="roles")
        print("measuring (d) bare pattern, processes ...", flush=True)
        res["d_bare"], r = bench_bare(steps, False)
        rtt["d"] = (_pct(r, 50), _pct(r, 99))
        print("measuring (e) full graph composed in one process, in-process delivery ...", flush=True)
        graphs["e"] = bench_graph(seconds, tmp / "e", composed=True)
        print("measuring (e0) the same through DDS ...", flush=True)
        with intra_process(False):
            graphs["e_dds"] = bench_graph(seconds, tmp / "e_dds", composed=True)
        print("measuring (f) bare pattern, one process, in-process delivery ...", flush=True)
        res["f_bare_composed"], r = bench_bare(steps, True)
        rtt["f"] = (_pct(r, 50), _pct(r, 99))
        with intra_process(False):
            print("measuring (f0) the same through DDS ...", flush=True)
            res["f_bare_composed_dds"], _ = bench_bare(steps, True)
        print("measuring (g) a bounded message between two processes, with and without data sharing ...", flush=True)
        from .bench_transport import bench_data_sharing
        res["g_data_sharing"] = bench_data_sharing()
        for layout in FREE_LAYOUTS:
            print(f"measuring free-running REF at the default pace (adaptive, R <= 1), {free_seconds:g} s, layout "
                  f"{layout} ...", flush=True)
            graphs[f"free_{layout}"] = bench_graph(free_seconds, tmp / f"free_{layout}", layout=layout,
                                                   composed=layout == "composed", coordination=False,
                                                   sim_params={"mode": "free"})
    return res, rtt, graphs


def _derive(res: dict, rtt: dict, graphs: dict, free_seconds: float):
    """The ratios, the round trips and the free-running rows from what _measure gave."""
    res["c_graph"], res["c_roles"], res["e_composed"], res["e_composed_dds"] = (
        graphs[k]["rtf"] for k in ("c", "c_roles", "e", "e_dds"))
    rtt.update({k: graphs[k]["rtt_ms"] for k in ("c", "c_roles", "e", "e_dds")})
    res["ratio_c_d"] = res["c_graph"] / res["d_bare"]
    res["ratio_e_f"] = res["e_composed"] / res["f_bare_composed"]
    res["ratio_e_b"] = res["e_composed"] / res["b_inprocess"]
    res["ratio_b_a"] = res["b_inprocess"] / res["a_world"]
    res["rtt_ms"] = {f"{k}_{q}": v[i] for k, v in rtt.items() for i, q in enumerate(("p50", "p99"))}
    from quadruped_runners import inprocess
    from quadruped_runners.spec import build
    lockstep_gamma = inprocess.simulate(build("ref", duration=free_seconds)).summary()["gamma"]
    for layout in FREE_LAYOUTS:
        g = graphs[f"free_{layout}"]
        t = g["timing"]
        res[f"free_{layout}"] = {"rtf": t.get("realtime_factor_achieved"), "pace": t.get("realtime_factor_pace"),
                                 "answer_latency_p50_ms": t.get("answer_latency_p50_ms"),
                                 "answer_latency_p99_ms": t.get("answer_latency_p99_ms"),
                                 "on_time_pct": t.get("on_time_pct"), "late_pct": t.get("late_pct"),
                                 "missing_pct": t.get("missing_pct"), "fell": g["gait"]["fell"],
                                 "gamma": g["gait"]["gamma"], "gamma_diff": abs(g["gait"]["gamma"] - lockstep_gamma),
                                 "I_r": g["gait"]["regularity_index"]}
    res["lockstep_gamma"] = lockstep_gamma
    res["graphs"] = graphs
    res["targets"] = TARGETS


def _print(res: dict, rtt: dict, graphs: dict, kind: str, free_seconds: float):
    lockstep_gamma = res["lockstep_gamma"]
    rows = [("(a) PyBullet stepping alone", "a_world", ""),
            ("(b) in-process controller loop", "b_inprocess", ""),
            ("(c) graph, a process per node, lock-step", "c_graph", ""),
            ("(c') graph, leg controllers in one process", "c_roles", ""),
            ("(d) bare pattern, processes", "d_bare", ""),
            ("(e) graph composed, in-process delivery", "e_composed", ""),
            ("(e0) graph composed, through DDS", "e_composed_dds", ""),
            ("(f) bare pattern, one process, in-process", "f_bare_composed", ""),
            ("(f0) bare pattern, one process, through DDS", "f_bare_composed_dds", ""),
            ("(e)/(b)", "ratio_e_b", TARGETS["ratio_e_b"]), ("(c)/(d)", "ratio_c_d", TARGETS["ratio_c_d"]),
            ("(e)/(f)", "ratio_e_f", ""), ("(b)/(a)", "ratio_b_a", TARGETS["ratio_b_a"])]
    print(f"\nexecutor: {kind}\n{'measurement':<48} {'real-time factor':>16}  target")
    for name, key, target in rows:
        if key in res:
            print(f"{name:<48} {res[key]:>16.2f}  {target}")
    print("\nlock-step round trip, state -> every answer (ms): " + "; ".join(
        f"({k}) p50 {v[0]:.2f} p99 {v[1]:.2f}" for k, v in rtt.items()))
    for key in ("c", "c_roles"):
        g = graphs[key]
        if "cpu_ms_per_period" in g:
            print(f"({key}) CPU per 2 ms period (ms): " + ", ".join(f"{k} {v:.2f}" for k, v in g["cpu_ms_per_period"].items())
                  + f"; total {sum(g['cpu_ms_per_period'].values()):.2f}; publishes {g['publishes_per_period']:.1f}, "
                  f"deliveries {g['deliveries_per_period']:.1f} per period")
    g = res["g_data_sharing"]
    print(f"(g) round trip of rosgraph_msgs/Clock between two processes (ms): p50 {g['plain_p50_ms']:.3f} without, "
          f"{g['data_sharing_p50_ms']:.3f} with data sharing (ratio {g['ratio']:.2f}; p99 {g['plain_p99_ms']:.3f} / "
          f"{g['data_sharing_p99_ms']:.3f}; data-sharing segments seen: {g['data_sharing_segments']})")
    print(f"\nfree-running REF at the default pace, {free_seconds:g} s (lock-step gamma {lockstep_gamma:.3f}); "
          f"targets: on time {TARGETS['free_on_time_pct']} %, |d gamma| {TARGETS['free_gamma_diff']}, "
          f"I_r {TARGETS['free_I_r']}, no fall")
    for layout in FREE_LAYOUTS:
        f = {k: ("–" if v is None else v) for k, v in res[f"free_{layout}"].items()}   # a short walk may lack one
        num = lambda v, spec: v if isinstance(v, str) else format(v, spec)         # noqa: E731
        print(f"  layout {layout:<8}: RTF {num(f['rtf'], '.3f')} (pace {num(f['pace'], '.3f')}), latency p50 "
              f"{num(f['answer_latency_p50_ms'], '.2f')} ms p99 {num(f['answer_latency_p99_ms'], '.2f')} ms, on time "
              f"{num(f['on_time_pct'], '.2f')} %, late {num(f['late_pct'], '.2f')} %, missing "
              f"{num(f['missing_pct'], '.2f')} %, gamma {num(f['gamma'], '.3f')} (|d| {num(f['gamma_diff'], '.3f')}), "
              f"I_r {num(f['I_r'], '.2f')}, fell {f['fell']}")


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--echo":
        echo_main(sys.argv[2])
    else:
        main(*(sys.argv[1:2]))

"""`quadruped bench`: how fast is the graph, measured against its own limits, in one run.

(a) PyBullet stepping of the model alone (Eq 4.12 at 0.5 ms, standing command)
(b) the in-process controller loop (same cores as the nodes, no DDS)
(c) the full graph in lock-step, every node its own process (simulator, 4 leg
    controllers, coordination, recorder)
(d) the bare message pattern of (c): one publisher, four echo processes, wait for all four
(e) the graph of (c) composed: every node still its own node, all in one process on one
    executor
(f) the bare pattern of (e), in one process
(d0), (f0) the bare patterns again on rclpy's own SingleThreadedExecutor (the issue's baselines)
Real-time factor = sim seconds per wall second at the 2 ms control period. Every node spins
on the executor chosen by QUADRUPED_EXECUTOR (quadruped_runtime.executor; default
'lean'), the bare patterns (d), (f) too, so that each ratio compares like with like.
"""
from __future__ import annotations

import contextlib
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

from quadruped_description.model import CONTROL_PERIOD, CONTROL_PERIOD_NS, LEGS
from quadruped_runtime.stamps import to_msg, to_ns



def bench_world(seconds: float) -> float:
    from quadruped_description.kinematics import inverse
    from quadruped_sim.world import World

    w = World()
    try:
        q, _ = inverse((0.0, 0.18), (0.0, 0.0))
        for i in range(4):
            w.set_command(i, q, (0, 0, 0), (40, 20, 10), (0.56, 0.4, 0.28))
        n = int(seconds / CONTROL_PERIOD)
        t0 = time.perf_counter()
        for _ in range(n):
            w.step()
            w.state()
        return n * CONTROL_PERIOD / (time.perf_counter() - t0)
    finally:
        w.close()


def bench_inprocess(seconds: float) -> float:
    from . import inprocess
    from .configuration import legs_for

    t0 = time.perf_counter()
    s = inprocess.run(legs_for(), duration=seconds)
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

    node.create_subscription(JointState, "/bench/state", on_state, qos.STATE, event_callbacks=qos.LEAN_SUB)
    return node


class _Pinger:
    """Publishes a 12-joint state, waits for the four answers, repeats; records round trips."""

    def __init__(self, context):
        from rclpy.node import Node
        from sensor_msgs.msg import JointState

        from quadruped_runtime import qos

        self.node = Node("bench_pinger", context=context)
        self.JointState = JointState
        self.pub = self.node.create_publisher(JointState, "/bench/state", qos.STATE, event_callbacks=qos.LEAN_PUB)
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
    """A bare echo process (used by bench (d))."""
    import rclpy
    from quadruped_runtime.executor import make_executor
    rclpy.init()
    node = _echo_node(None, leg)
    try:
        rclpy.spin(node, make_executor())
    except BaseException:
        pass
    finally:
        rclpy.try_shutdown()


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

    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    ex = make_executor(ctx)
    procs, nodes = [], []
    try:
        pinger = _Pinger(ctx)
        ex.add_node(pinger.node)
        if composed:
            for leg in LEGS:
                n = _echo_node(ctx, leg)
                nodes.append(n)
                ex.add_node(n)
        else:
            for leg in LEGS:
                procs.append(subprocess.Popen([sys.executable, "-m", "quadruped_trials.bench", "--echo", leg],
                                              env=dict(os.environ, ROS_AUTOMATIC_DISCOVERY_RANGE="LOCALHOST")))

        def ready():
            return (pinger.node.count_subscribers("/bench/state") >= 4
                    and all(pinger.node.count_publishers(f"/bench/{leg}/answer") >= 1 for leg in LEGS))
        return _drive(ctx, ex, pinger, steps, ready)
    finally:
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
def bench_graph(seconds: float, composed: bool, out: Path):
    """Real-time factor and the simulator's lock-step round trips (ms: p50, p99)."""
    from .bringup import GraphSpec, run_graph, run_composed
    from .configuration import legs_for

    legs = legs_for()
    spec = GraphSpec(leg_params=legs, coordination=True)
    if composed:
        _, _, wall, rtts = run_composed(spec, out, seconds)
        return seconds / wall, (_pct(rtts, 50), _pct(rtts, 99))
    _, _, wall = run_graph(spec, out, seconds)
    # the simulator process logs its round trips when it stops
    m = re.search(r"round trip .* p50 ([0-9.]+) ms, p99 ([0-9.]+) ms", (out / "logs" / "simulator.log").read_text())
    return seconds / wall, (float(m.group(1)), float(m.group(2))) if m else (float("nan"),) * 2


@contextlib.contextmanager
def executor(kind: str):
    """Every node started meanwhile (in this process or a child) spins on ``kind``."""
    old = os.environ.get("QUADRUPED_EXECUTOR")
    os.environ["QUADRUPED_EXECUTOR"] = kind
    try:
        yield
    finally:
        if old is None:
            del os.environ["QUADRUPED_EXECUTOR"]
        else:
            os.environ["QUADRUPED_EXECUTOR"] = old


def _pct(x, q):
    return float(np.percentile(np.asarray(x) * 1e3, q)) if x else float("nan")


def main(out_file: str | None = None, seconds: float = 5.0, kind: str | None = None):
    import tempfile

    kind = kind or os.environ.get("QUADRUPED_EXECUTOR", "lean")
    res, rtt = {"executor": kind}, {}
    steps = int(seconds / CONTROL_PERIOD)
    tmp = Path(tempfile.mkdtemp(prefix="quadruped-bench-"))
    with executor(kind):
        print("measuring (a) PyBullet alone ...", flush=True)
        res["a_world"] = bench_world(seconds)
        print("measuring (b) in-process controller loop ...", flush=True)
        res["b_inprocess"] = bench_inprocess(seconds)
        print("measuring (c) full graph, one process per node ...", flush=True)
        res["c_graph"], rtt["c"] = bench_graph(seconds, False, tmp / "c")
        print("measuring (d) bare pattern, processes ...", flush=True)
        res["d_bare"], r = bench_bare(steps, False)
        rtt["d"] = (_pct(r, 50), _pct(r, 99))
        print("measuring (e) full graph composed in one process ...", flush=True)
        res["e_composed"], rtt["e"] = bench_graph(seconds, True, tmp / "e")
        print("measuring (f) bare pattern, one process ...", flush=True)
        res["f_bare_composed"], r = bench_bare(steps, True)
        rtt["f"] = (_pct(r, 50), _pct(r, 99))
    if kind != "stock":
        with executor("stock"):
            print("measuring (d0), (f0) the bare patterns on rclpy's SingleThreadedExecutor ...", flush=True)
            res["d0_bare_stock"], _ = bench_bare(steps, False)
            res["f0_bare_composed_stock"], _ = bench_bare(steps, True)
    res["ratio_c_d"] = res["c_graph"] / res["d_bare"]
    res["ratio_e_f"] = res["e_composed"] / res["f_bare_composed"]
    res["ratio_b_a"] = res["b_inprocess"] / res["a_world"]
    res["rtt_ms"] = {f"{k}_{q}": v[i] for k, v in rtt.items() for i, q in enumerate(("p50", "p99"))}
    targets = {"c_graph": ">= 1.0", "ratio_c_d": ">= 0.8", "e_composed": ">= 1.5", "ratio_e_f": ">= 0.7",
               "b_inprocess": ">= 15"}
    rows = [("(a) PyBullet stepping alone", "a_world"),
            ("(b) in-process controller loop", "b_inprocess"),
            ("(c) graph, a process per node, lock-step", "c_graph"),
            ("(d) bare pattern, processes", "d_bare"),
            ("(e) graph composed, one process", "e_composed"),
            ("(f) bare pattern, one process", "f_bare_composed"),
            ("(c)/(d)", "ratio_c_d"), ("(e)/(f)", "ratio_e_f"), ("(b)/(a)", "ratio_b_a"),
            ("(d0) bare pattern, processes, rclpy executor", "d0_bare_stock"),
            ("(f0) bare pattern, one process, rclpy executor", "f0_bare_composed_stock")]
    print(f"\nexecutor: {kind}\n{'measurement':<48} {'real-time factor':>16}  target")
    for name, key in rows:
        if key in res:
            print(f"{name:<48} {res[key]:>16.2f}  {targets.get(key, '')}")
    print("\nlock-step round trip, state -> every answer (ms): " + "; ".join(
        f"({k}) p50 {v[0]:.2f} p99 {v[1]:.2f}" for k, v in rtt.items()))
    res["machine"] = {"cpus": os.cpu_count()}
    path = Path(out_file) if out_file else Path("bench.json")
    path.write_text(json.dumps(res, indent=2) + "\n")
    print(f"\nwritten: {path}")
    return res


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--echo":
        echo_main(sys.argv[2])
    else:
        main(*(sys.argv[1:2]))

"""Walking for a long time with faults (needs rclpy): `quadruped soak`.

A free-running trial at the default pace, a process per node, with a fault every ``every`` wall seconds drawn
from a seeded schedule (FAULTS); measured throughout: falls (each with the fault before it; the simulator is
reset and the walk goes on), every process's resident memory, CPU per control period, commands on time (the
simulator's /diagnostics), and at the end every bag (one per recorder: a killed recorder is replaced by a new
one with a new bag), read back with a reader that is not the recorder's own code path (mcap's), its /odom gaps
named. Ctrl-C stops it at any point: every process is stopped and every bag finalised.
"""
from __future__ import annotations

import collections
import json
import os
import random
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

from quadruped_description.timebase import nanoseconds, seconds
from quadruped_description import interface
from quadruped_description.model import CONTROL_PERIOD, LEGS

from quadruped_runtime.stamps import to_msg
from quadruped_runtime.waiting import spin_for, spin_until
from quadruped_runners.bringup import ProcessGraph, bring_up, ros_value
from quadruped_runners.monitor import Monitor
from quadruped_runners.spec import build
from quadruped_analysis.figures import save

# the faults, and whether the robot may fall after one (a fall after any other is a failure of the soak)
FAULTS = {
    "kill_leg": ("SIGKILL a leg controller, start it again: the simulator stands the lost leg, the new process "
                 "takes over", True),
    "stop_leg": ("SIGSTOP a leg controller for 1 s, then SIGCONT: lost, then resumed with the step limit", True),
    "swap": ("swap the four controllers to standby Tegotae controllers and back 5 s later (quadruped swap)", True),
    "push": ("a lateral push of 2 N for 0.1 s of sim time on /trunk_wrench", True),
    "bad_commands": ("another process publishes NaN and spoofed commands for 3 s: refused and counted", False),
    "kill_recorder": ("SIGKILL the recorder, start a new one with a new bag", False),
    "cpu_burst": ("a process that keeps one core busy for 5 s", True),
    "topple": ("a lateral push of 200 N for 0.1 s: the robot falls, the simulator is reset (~/reset) and the walk "
               "must go on from App. D's start", True),
}
TOPPLE_N = 200.0            # far beyond any push survived (24 N at most, results/league.md)
DEFAULT_KINDS = tuple(FAULTS)   # the topple too, since a bag's log time goes on across the reset (docs/benchmark.md, tenth round)
MAY_FALL_WITHIN = 10.0      # wall s after a fault that may make it fall
# ... or sim s: a fall develops in sim time, and at R 0.085 (an hour's soak beside another and a quota suite) 20 wall
# s were 1.7 s of sim time, shorter than a swap's fall took (21.4 s); at CI's R 0.12-0.35 they are 2.4-7 s
MAY_FALL_WITHIN_SIM = 3.0
SAMPLE_EVERY = 5.0          # wall s between measurements
LINGER = 3.0                # wall s the attacker stays in the graph after its last command (_attacker)
ATTACK_START = 60.0         # wall s the attacker waits at most for the simulator to match it and send a state
FAILED = "not made: "        # a fault's detail when it could not be made (its exception follows)
FIRST_MINUTE = 60.0         # wall s of a process's start-up, left out of its memory growth


@dataclass
class Soak:
    out: Path
    duration: float             # wall seconds
    every: float                # wall seconds between faults
    seed: int = 1
    kinds: tuple = DEFAULT_KINDS
    controller: str = "thesis"   # whose controllers walk (a registered controller with executables: layout nodes)
    coordination: bool = False
    faults: list = field(default_factory=list)     # (wall s, kind, detail)
    falls: list = field(default_factory=list)      # (wall s, sim s, the fault before it or None, sim s since it or None)
    samples: list = field(default_factory=list)    # (wall s, {process: RSS MB}, on-time %, realtime factor)
    deaths: list = field(default_factory=list)     # (wall s, process, return code): not killed on purpose
    bags: list = field(default_factory=list)       # bag directories, in order
    refused: dict = field(default_factory=dict)    # the simulator's refused-command counts at the end

    def __post_init__(self):
        unknown = [k for k in self.kinds if k not in FAULTS]
        if unknown or not self.kinds:
            raise ValueError(f"soak faults {unknown or '(none)'}: choose from {', '.join(FAULTS)}")

    def schedule(self) -> list:
        """The faults' kinds in order: every kind once in a seeded order, then seeded draws."""
        rng = random.Random(self.seed)
        n = max(1, int(self.duration // self.every) - 1)
        first = list(self.kinds)
        rng.shuffle(first)
        return (first + [rng.choice(self.kinds) for _ in range(max(0, n - len(first)))])[:n]


def _rss_mb(pid: int) -> float | None:
    try:
        for line in Path(f"/proc/{pid}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def _tegotae_standby() -> list:
    """Four Tegotae controllers, configured and inactive, waiting for a swap (as test_live_graph's)."""
    teg = build("ref", controllers=["tegotae"]).legs
    out = []
    for leg in LEGS:
        args = ["-p", f"leg:={leg}", "-p", "autostart:=false"]
        args += [a for k, v in teg[leg].items() if k not in ("leg", "autostart", "controller")
                 for a in ("-p", f"{k}:={ros_value(v)}")]
        out.append((f"tegotae_controller_{leg}", "tegotae_controller", "tegotae_controller", args))
    return out


class _Diagnostics:
    """The simulator's timing report (/diagnostics), as it comes."""

    def __init__(self, node):
        from diagnostic_msgs.msg import DiagnosticArray
        self.timing = {}
        self.refused = {}          # "LEG: publisher" -> the simulator's count of its refused commands
        node.create_subscription(DiagnosticArray, interface.DIAGNOSTICS, self._on, 10)

    def _on(self, msg):
        for st in msg.status:
            if st.name == interface.DIAG_LOCKSTEP:
                for kv in st.values:
                    try:
                        v = float(kv.value)
                    except ValueError:
                        continue
                    if v == v:                      # (NaN before the first window)
                        self.timing[kv.key] = v
            leg = interface.diag_command_leg(st.name)
            for kv in st.values if leg else ():
                if kv.key.startswith("refused from "):
                    self.refused[f"{leg}: {kv.key[len('refused from '):]}"] = int(kv.value)


def run_soak(soak: Soak, progress=print) -> dict:
    """Run the soak; its report (also written to OUT/soak.json)."""
    return _Run(soak, progress).run()


class _Run:
    """One soak: the graph, the monitor beside it, and the faults, each a method named after its kind."""

    def __init__(self, soak: Soak, progress):
        from geometry_msgs.msg import WrenchStamped
        from std_srvs.srv import Trigger

        from quadruped_runners.swap import Switcher

        self.soak, self.progress, self.out = soak, progress, Path(soak.out)
        self.spec = build("ref", ["sim.mode=free"], [soak.controller], duration=1e6, layout="nodes",
                          coordination=soak.coordination)
        self.graph = ProcessGraph(self.spec, self.out, extra_nodes=_tegotae_standby() if "swap" in soak.kinds else [])
        self.monitor = Monitor()
        self.diag = _Diagnostics(self.monitor.node)
        self.wrench = self.monitor.node.create_publisher(WrenchStamped, interface.TRUNK_WRENCH, 10)
        self.reset = self.monitor.node.create_client(Trigger, interface.SIMULATOR_RESET)
        self.switch = Switcher(self.monitor.node, self.monitor.spin)
        self.killed = set()          # processes ended on purpose (their exit is no failure)
        self.helpers = []            # attacker and load processes
        self.t_start = time.monotonic()
        self.fault_sim = None        # sim s at which the last fault ended (None: none since the last reset)

    def now(self) -> float:
        return time.monotonic() - self.t_start

    def watch(self, seconds: float):
        """Spin, noticing falls (reset and go on) and processes that died without being killed."""
        from std_srvs.srv import Trigger
        soak, monitor = self.soak, self.monitor
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            monitor.spin(0.1)
            for name, p in self.graph.procs.items():
                if p.poll() is not None and name not in self.killed:
                    soak.deaths.append((self.now(), name, p.returncode))
                    self.killed.add(name)        # reported once
            if monitor.fallen:
                before = soak.faults[-1] if soak.faults else None
                since = None if self.fault_sim is None else monitor.sim_time - self.fault_sim
                soak.falls.append((self.now(), monitor.sim_time, before, since))
                self.fault_sim = None               # sim time starts again at the reset
                self.progress(f"soak: fell at {self.now():.0f} s (sim {monitor.sim_time:.1f} s) after {before}")
                fut = self.reset.call_async(Trigger.Request())
                spin_until(monitor.spin, fut.done, 10.0, step=0.02)
                monitor.spin(1.0)                   # the states from before the reset are through
                monitor.fallen = False
                monitor.sim_time = 0.0

    def run(self) -> dict:
        soak, graph = self.soak, self.graph
        rng = random.Random(soak.seed + 1)
        interrupted, cpu = False, {}
        previous = signal.signal(signal.SIGINT, signal.default_int_handler)
        try:
            soak.bags.append(self.out / "bag")
            bring_up(self.spec, graph, self.monitor, self.out / "bag", 120.0)
            self.t_start = time.monotonic()
            plan = soak.schedule()
            cpu0, next_sample = graph.cpu_seconds(), 0.0
            for k in range(len(plan) + 1):
                until = (k + 1) * soak.every if k < len(plan) else soak.duration
                while self.now() < until:
                    self.watch(min(1.0, until - self.now()))
                    if self.now() >= next_sample:
                        self.sample()
                        next_sample = self.now() + SAMPLE_EVERY
                if k < len(plan):
                    try:
                        detail = getattr(self, plan[k])(rng.choice(LEGS))
                    except Exception as e:       # noqa: BLE001 - a fault not made is reported; the soak goes on
                        detail = f"{FAILED}{type(e).__name__}: {e}"
                    soak.faults.append((round(self.now(), 1), plan[k], detail))
                    self.fault_sim = self.monitor.sim_time
                    self.progress(f"soak: {self.now():6.0f} s  {plan[k]}: {detail}")
            cpu = {n: v - cpu0.get(n, 0.0) for n, v in graph.cpu_seconds().items()}
            soak.refused = dict(self.diag.refused)
        except KeyboardInterrupt:
            interrupted = True
        finally:
            signal.signal(signal.SIGINT, previous)
            self.stop()
        report = summarize(soak, cpu, interrupted)
        (self.out / "soak.json").write_text(json.dumps(report, indent=1, default=str) + "\n")
        plot(soak, self.out / "soak.png")
        return report

    def sample(self):
        rss = {f"{n} ({p.pid})": _rss_mb(p.pid) for n, p in self.graph.procs.items() if p.poll() is None}
        self.soak.samples.append((self.now(), rss, self.diag.timing.get("on_time_pct"),
                                  self.diag.timing.get("realtime_factor_achieved")))

    def stop(self):
        for h in self.helpers:
            if h.poll() is None:
                h.kill()
            h.wait(10)
        try:
            self.graph.stop()
        finally:
            self.monitor.close()

    # the faults (FAULTS): each takes the leg drawn for it and returns what it did

    def kill_leg(self, leg):
        name = self.spec.leg_node(leg)
        self.killed.add(name)
        os.killpg(self.graph.procs[name].pid, signal.SIGKILL)
        self.graph.procs[name].wait(10)
        self.watch(1.0)
        self.graph.restart(name, "-p", "configure_at_start:=true")
        self.killed.discard(name)
        return name

    def stop_leg(self, leg):
        pid = self.graph.procs[self.spec.leg_node(leg)].pid
        os.killpg(pid, signal.SIGSTOP)
        self.watch(1.0)
        os.killpg(pid, signal.SIGCONT)
        return self.spec.leg_node(leg)

    def swap(self, _leg):
        to = [(self.spec.leg_node(x), f"tegotae_controller_{x}") for x in LEGS]
        ok, msg = self.switch.switch(to, timeout=10.0)
        if ok:
            self.watch(5.0)
            ok, msg = self.switch.switch([(b, a) for a, b in to], timeout=10.0)
        return msg

    def push(self, _leg, force: float = 2.0):
        from geometry_msgs.msg import WrenchStamped
        m = WrenchStamped()
        m.header.stamp = to_msg(nanoseconds(self.monitor.sim_time + 0.1))      # the sim time it ends
        m.wrench.force.y = force
        self.wrench.publish(m)
        return f"{force:g} N"

    def topple(self, leg):
        """A fall on purpose: the soak must walk on after the reset (a reset once left every command late)."""
        return self.push(leg, TOPPLE_N)

    def bad_commands(self, _leg):
        self.helpers.append(subprocess.Popen([sys.executable, "-m", "quadruped_bench.soak", "attacker", "3"],
                                             env=self.graph.env, stdout=subprocess.DEVNULL,
                                             stderr=subprocess.DEVNULL, start_new_session=True))
        return "3 s"

    def kill_recorder(self, _leg):
        self.killed.add("recorder")
        os.killpg(self.graph.procs["recorder"].pid, signal.SIGKILL)
        self.graph.procs["recorder"].wait(10)
        bag = self.out / f"bag_{len(self.soak.bags)}"
        self.soak.bags.append(bag)
        self.graph.restart("recorder", "-p", f"out:={bag}")
        self.killed.discard("recorder")
        return str(bag.name)

    def cpu_burst(self, _leg):
        self.helpers.append(subprocess.Popen([sys.executable, "-c", "import time\nend = time.time() + 5\n"
                                              "while time.time() < end: pass"], start_new_session=True))
        return "5 s"


def read_bags(bags) -> list:
    """Each bag read back: its messages per topic, its /odom gaps of more than 10 control periods in log time
    (which goes on across a simulator reset: quadruped_recorder/timelines.py), the log times at which a new run
    begins after a reset (its /odom stamp goes back: the seam is where the run before ended, not a gap), and its
    first and last /odom's own sim stamps."""
    from quadruped_recorder.bag import read_messages, rewrite, stamp_of
    out = []
    for bag in bags:
        row = {"bag": str(bag), "readable": True, "messages": 0, "gaps": [], "resets": [], "first_odom_s": None,
               "last_odom_s": None}
        try:
            if not (Path(bag) / "metadata.yaml").exists():
                rewrite(bag)                    # a killed recorder's bag: `quadruped bag reindex`
            last = None
            for topic, _, t, data in read_messages(bag):
                row["messages"] += 1
                if topic == interface.ODOM:
                    stamp = seconds(stamp_of(data))
                    if last is not None and stamp < row["last_odom_s"]:
                        row["resets"].append(seconds(t))
                    elif last is not None and seconds(t - last) > 10 * CONTROL_PERIOD:
                        row["gaps"].append((seconds(last), seconds(t)))
                    last = t
                    row["first_odom_s"] = row["first_odom_s"] if row["first_odom_s"] is not None else stamp
                    row["last_odom_s"] = stamp
        except Exception as e:        # noqa: BLE001 - what a reader meets is the finding
            row.update(readable=False, error=f"{type(e).__name__}: {e}")
        out.append(row)
    return out


def summarize(soak: Soak, cpu: dict, interrupted: bool) -> dict:
    """The soak's figures and its verdict (what must hold on any machine)."""
    falls = []
    for t, sim_t, before, since in soak.falls:
        soon = before is not None and (t - before[0] <= MAY_FALL_WITHIN + 10.0
                                       or (since is not None and since <= MAY_FALL_WITHIN_SIM))
        allowed = soon and FAULTS[before[1]][1]
        falls.append({"wall_s": round(t, 1), "sim_s": round(sim_t, 2), "after": before,
                      "sim_s_after_it": None if since is None else round(since, 2), "allowed": bool(allowed)})
    growth = {}
    for name in {n for _, rss, _, _ in soak.samples for n in rss}:
        pts = [(t, rss[name]) for t, rss, _, _ in soak.samples if rss.get(name) is not None]
        # after the instance's own first minute: its start-up allocations are no leak (a recorder started again at
        # 220 s grew 42.8 -> 88.3 MB in its first 80 s under a 0.5-CPU quota, and then held)
        pts = [p for p in pts if p[0] >= pts[0][0] + FIRST_MINUTE]
        if (per_hour := _per_hour(pts)) is not None:
            growth[name] = {"first_MB": round(pts[0][1], 1), "last_MB": round(pts[-1][1], 1),
                            "MB_per_hour": per_hour, "second_half_MB_per_hour": _per_hour(_second_half(pts))}
    on_time = [s[2] for s in soak.samples if s[2] is not None]
    periods = max(1.0, sum(s[3] or 0 for s in soak.samples) * SAMPLE_EVERY / CONTROL_PERIOD)
    bags = read_bags(soak.bags)
    # the recorder's own gaps: from a killed recorder's last /odom to its successor's first (sim stamps)
    restarts = [(a["last_odom_s"], b["first_odom_s"]) for a, b in zip(bags, bags[1:])]
    return {"recorder_restarts": restarts, "refused": dict(soak.refused), "wall_s": round(soak.samples[-1][0], 1) if soak.samples else 0.0, "interrupted": interrupted,
            "seed": soak.seed, "faults": soak.faults, "falls": falls, "deaths": soak.deaths,
            "memory": growth, "memory_samples": _memory_samples(soak),
            "on_time_pct": {"min": min(on_time, default=None), "last": on_time[-1] if on_time else None},
            "cpu_ms_per_period": {k: round(1e3 * v / periods, 3) for k, v in cpu.items()}, "bags": bags,
            "realtime_factor": _quartiles([s[3] for s in soak.samples if s[3] is not None]),
            "pace": [(round(t, 1), s, r) for t, _, s, r in soak.samples]}      # (wall s, on time %, achieved R)


def _memory_samples(soak: Soak) -> dict:
    """Every process's resident memory over the soak: {name: [[wall s, MB], ...]} (what soak.png plots)."""
    out = collections.defaultdict(list)
    for t, rss, _, _ in soak.samples:
        for name, mb in rss.items():
            if mb is not None:
                out[name].append([round(t, 1), round(mb, 2)])
    return dict(out)


def _per_hour(pts) -> float | None:
    """Growth from the first (wall s, MB) point to the last, per hour (None for fewer than two points)."""
    if len(pts) < 2 or pts[-1][0] <= pts[0][0]:
        return None
    return round((pts[-1][1] - pts[0][1]) / (pts[-1][0] - pts[0][0]) * 3600, 1)


def _second_half(pts) -> list:
    """The points of the second half of the time they span. Memory that fills up to a bound (the writers' history
    pools after a recorder restart: docs/benchmark.md, thirteenth round) grows in the first half and holds; a leak
    grows in both."""
    mid = (pts[0][0] + pts[-1][0]) / 2
    return [p for p in pts if p[0] >= mid]


def _quartiles(xs) -> dict:
    """min, median, max and the last of what the simulator reported (achieved R), None without a sample."""
    if not xs:
        return {"min": None, "median": None, "max": None, "last": None}
    s = sorted(xs)
    return {"min": s[0], "median": s[len(s) // 2], "max": s[-1], "last": xs[-1]}


def verdict(report: dict, max_growth_mb: float) -> list:
    """What must hold on any machine: the failures (empty: it held)."""
    bad = [f"{d[1]} exited with code {d[2]} at {d[0]:.0f} s without being killed" for d in report["deaths"]]
    bad += [f"a fall at {f['wall_s']} s after {f['after']}: not a fault that may make it fall" for f in report["falls"]
            if not f["allowed"]]
    after = [tuple(f["after"]) for f in report["falls"] if f["after"] is not None]
    bad += [f"{n} falls after {fault} with no fault between: the walk did not go on after the reset"
            for fault, n in collections.Counter(after).items() if n > 1]
    bad += [f"the topple at {f[0]} s did not make it fall: the reset was not exercised" for f in report["faults"]
            if f[1] == "topple" and tuple(f) not in after]
    bad += [f"the {f[1]} at {f[0]} s was {f[2]}" for f in report["faults"] if str(f[2]).startswith(FAILED)]
    bad += [f"{b['bag']}: {b.get('error')}" for b in report["bags"] if not b["readable"]]
    bad += [f"{n}: resident memory grew {g['last_MB'] - g['first_MB']:.1f} MB (bound {max_growth_mb} MB)"
            for n, g in report["memory"].items() if g["last_MB"] - g["first_MB"] > max_growth_mb]
    bad += [f"{b['bag']}: /odom gap {a:.3f}-{z:.3f} s (not a recorder restart)" for b in report["bags"]
            for a, z in b["gaps"]]
    if any(f[1] == "bad_commands" for f in report["faults"]) and not any(
            k.endswith("/soak_attacker") and v > 0 for k, v in report["refused"].items()):
        bad.append("bad commands were sent but the simulator's /diagnostics counts none refused from /soak_attacker")
    return bad


def plot(soak: Soak, path: Path) -> None:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, (ax1, ax2, ax3) = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    for name in sorted({n for _, rss, _, _ in soak.samples for n in rss}):
        pts = [(t / 60, rss[name]) for t, rss, _, _ in soak.samples if rss.get(name) is not None]
        ax1.plot(*zip(*pts), label=name, lw=1)
    ax1.set_ylabel("resident memory (MB)")
    ax1.legend(fontsize=6, ncol=4)
    pts = [(t / 60, s) for t, _, s, _ in soak.samples if s is not None]
    if pts:
        ax2.plot(*zip(*pts), color="k", lw=1)
    ax2.set_ylabel("commands on time (%)")
    pts = [(t / 60, r) for t, _, _, r in soak.samples if r is not None]
    if pts:
        ax3.plot(*zip(*pts), color="tab:blue", lw=1)
    ax3.set_ylabel("real-time factor achieved")
    ax3.set_yscale("log")
    ax3.set_xlabel("wall time (min)")
    for t, kind, _ in soak.faults:
        for ax in (ax1, ax2, ax3):
            ax.axvline(t / 60, color="0.8", lw=0.5)
        ax3.annotate(kind, (t / 60, ax3.get_ylim()[0]), rotation=90, fontsize=5, va="bottom")
    for t, *_ in soak.falls:
        for ax in (ax1, ax2, ax3):
            ax.axvline(t / 60, color="r", lw=1)
    fig.suptitle("quadruped soak: faults (grey), falls (red)")
    save(fig, path, dpi=120)


def _attacker(seconds: float) -> None:
    """Another process: NaN commands on FL and well-formed ones on HR (current stamps), for ``seconds``."""
    import rclpy
    from quadruped_msgs.msg import JointCommand, LegCommand, LegState
    from std_msgs.msg import Header

    from quadruped_description.interface import COMMAND_INTERFACES
    from quadruped_runtime import matching, qos
    rclpy.init()
    node = rclpy.create_node("soak_attacker")
    pubs = {leg: node.create_publisher(LegCommand, interface.command_topic(leg), qos.COMMAND) for leg in ("FL", "HR")}

    attacking, sent = [True], [0]

    def on_state(msg):
        if not attacking[0] or matching.absent(node, [f"/{interface.SIMULATOR}"], pubs.values()):
            return           # not matched by the simulator yet: a reliable writer would send it these to no one
        for leg, value in (("FL", float("nan")), ("HR", 0.0)):
            joints = [JointCommand(**{k: value for k in COMMAND_INTERFACES}) for _ in range(3)]
            pubs[leg].publish(LegCommand(header=Header(stamp=msg.header.stamp), leg=leg, joints=joints))
        sent[0] += 1
    node.create_subscription(LegState, interface.leg_state_topic("FL"), on_state, qos.STATE)
    spin = lambda t: rclpy.spin_once(node, timeout_sec=t)  # noqa: E731
    # ``seconds`` of attack from its first command: on a loaded machine discovery alone took the 3 s once, and the
    # simulator counted nothing refused (the soak's CI check failed)
    spin_until(spin, lambda: sent[0] > 0, ATTACK_START)
    spin_for(spin, seconds)
    # then stay in the graph, silent, a while: the simulator names a refused publisher from the graph (its 1-s
    # /diagnostics), and one that has left before discovery named it is counted as "an unknown node"
    attacking[0] = False
    spin_for(spin, LINGER)
    node.destroy_node()
    rclpy.try_shutdown()


if __name__ == "__main__" and len(sys.argv) == 3 and sys.argv[1] == "attacker":
    _attacker(float(sys.argv[2]))

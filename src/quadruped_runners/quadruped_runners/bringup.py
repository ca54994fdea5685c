"""Bring a walking trial's graph up and down (ros2 launch is not installable here): the runners of a
TrialSpec (quadruped_runners.spec) that start nodes.

Layouts ``nodes`` and ``roles`` (run_graph): every node, or every role, is its own `ros2 run` process:
simulator (started paused), four leg controllers, the recorder, and optionally the coordination,
perturbation and Foxglove nodes. Layout ``composed`` (run_composed): the same nodes in this process.
Once the recorder has subscribed to every topic, the simulator is resumed; a monitor
node in this process follows /clock for progress and /odom for falls; the trial's Series
is read back from the finalised bag (the bag is the record of a trial). Every
process is ended by its pid (SIGINT, then SIGKILL after a grace period), also on Ctrl-C
or an error, and the recorder last so that the bag is finalised.
"""
from __future__ import annotations

import json
import contextlib
import os
import signal
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path

import yaml

from coordination.ascending import FORELEGS
from quadruped_runtime.node_main import loopback_env
from quadruped_runtime.waiting import spin_until
from quadruped_description.timebase import nanoseconds, seconds
from quadruped_description import interface
from quadruped_description.model import LEGS

from .runs import series_from_bag
from quadruped_runners.spec import TrialSpec
from quadruped_runtime.controllers import import_object
from quadruped_sim.params import sim_file

from .monitor import MONITOR_NODE, Monitor, state_topics, topics_ready, wait_recorded, wait_registered
from .swap import Switcher

def stuck_after(duration: float) -> float:
    """Wall seconds after which a trial of ``duration`` sim seconds has made no progress: start-up, and 20x
    slower than real time (lock-step on a slow machine under a CPU quota runs at 0.3-0.5x)."""
    return 60 + 20 * duration


def ros_value(v) -> str:
    """A Python value as a `-p name:=value` literal (rcl reads it as YAML: a string YAML would read as
    something else, such as a terrain mapping, is quoted)."""
    if isinstance(v, str):
        try:
            same = yaml.safe_load(v) == v
        except yaml.YAMLError:
            same = False
        return v if same else json.dumps(v)
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(ros_value(x) for x in v) + "]"
    return str(v)


class _PlainDumper(yaml.SafeDumper):
    """rcl's parameter-file parser refuses YAML aliases: write every value out."""

    def ignore_aliases(self, data):
        return True


@dataclass
class Run:
    """What a trial run gives: the Series read back from its bag, the bag, the wall seconds of the walk, the
    simulator's lock-step round trips (composed) and each process's CPU seconds during the walk (processes)."""
    series: object
    bag: Path
    wall: float
    round_trips: list = field(default_factory=list)
    cpu: dict = field(default_factory=dict)


def run_trial(spec: TrialSpec, out_dir: Path, progress=None, **kwargs) -> Run:
    """Run the trial in its layout: composed (run_composed) or a process per node or role (run_graph, which
    also takes ``progress`` and its keyword arguments)."""
    if spec.layout == "composed":
        return run_composed(spec, out_dir)
    return run_graph(spec, out_dir, progress=progress, **kwargs)


@dataclass(frozen=True)
class GraphNode:
    """One node of a trial's graph, as both layouts start it: ``ros2 run PACKAGE EXECUTABLE`` with ``params``
    (and ``params_file``), or the class ``node`` (module:class) in this process with the same values."""
    name: str
    package: str
    executable: str
    node: str
    params: dict
    params_file: Path | None = None
    leg: str | None = None        # a leg controller's leg


def file_params(path: Path, node: str) -> dict:
    """What a ROS parameter file gives the node ``node``: its '/**' entry, then its own (as rcl reads it)."""
    doc = yaml.safe_load(Path(path).read_text()) or {}
    out = {}
    for key in ("/**", node, "/" + node):
        out.update((doc.get(key) or {}).get("ros__parameters", {}))
    return out


def graph_nodes(spec: TrialSpec, bag_dir: Path) -> list:
    """Every node of the trial's graph, in the order they start: the one list both layouts read."""
    nodes = [GraphNode("simulator", "quadruped_sim", "simulator", "quadruped_sim.simulator_node:Simulator",
                       {"stop_at": spec.duration, **spec.sim_overrides(), "start_paused": True}, sim_file()),
             GraphNode("recorder", "quadruped_recorder", "recorder", "quadruped_recorder.recorder_node:Recorder",
                       {"out": str(bag_dir), "skip_repeats": True,
                        "types": [f"{t}={ty}" for t, ty in expected_topics(spec).items()]})]
    for leg in LEGS:
        c = spec.controller(leg)
        nodes.append(GraphNode(spec.leg_node(leg), c.package, c.executable, c.node,
                               {**spec.leg_overrides(leg), "configure_at_start": False}, leg=leg))
    if spec.coordination:
        nodes.append(GraphNode("ascending_coordination", "coordination", "ascending_coordination",
                               "coordination.coordination_node:CoordinationNode", dict(spec.coordination_params)))
    if spec.push:
        nodes.append(GraphNode("lateral_push", "perturbation", "lateral_push",
                               "perturbation.lateral_push_node:LateralPushNode", dict(spec.push)))
    if spec.foxglove is not None:
        nodes.append(GraphNode("foxglove_view", "quadruped_view", "foxglove_view",
                               "quadruped_view.foxglove_node:FoxgloveView", {"port": spec.foxglove}))
    # the bag holds what the trial's own nodes (and its monitor) publish, nothing an outside process adds
    nodes[1].params["publishers"] = ["/" + n.name for n in nodes] + ["/" + MONITOR_NODE]
    return nodes


class ProcessGraph:
    """The trial's nodes as `ros2 run` processes (layouts nodes and roles)."""

    def __init__(self, spec: TrialSpec, out_dir: Path, log_dir: Path | None = None, extra_nodes=()):
        spec.refuse_for("processes")
        self.spec = spec
        self.duration = spec.duration
        self.extra_nodes = list(extra_nodes)    # (name, package, executable, args): a test's own processes
        self.out = Path(out_dir)
        self.log_dir = Path(log_dir or self.out / "logs")
        self.procs: dict[str, subprocess.Popen] = {}
        self.commands: dict[str, tuple] = {}    # name -> (package, executable, args) it was started with
        self.env = loopback_env(os.environ)      # a trial's processes never leave this machine

    # ----------------------------------------------------------------- processes
    def _start(self, name, package, executable, args):
        self.log_dir.mkdir(parents=True, exist_ok=True)
        log = open(self.log_dir / f"{name}.log", "a")
        if "--ros-args" not in args:
            args = ["--ros-args", *args]
        p = subprocess.Popen(["ros2", "run", package, executable, *args],
                             stdout=log, stderr=subprocess.STDOUT, env=self.env, start_new_session=True)
        self.procs[name] = p
        self.commands[name] = (package, executable, args)
        with open(self.log_dir / "pids.txt", "a") as f:   # what this trial started, for the record
            f.write(f"{p.pid} {name}\n")
        return p

    def start(self, bag_dir: Path):
        s = self.spec
        nodes = graph_nodes(s, bag_dir)
        for name, _, _, args in self.extra_nodes:   # the bag takes what the trial's extra nodes publish too
            renamed = [a.split(":=", 1)[1] for a in args if a.startswith("__node:=")]
            nodes[1].params["publishers"].append("/" + (renamed[-1] if renamed else name))
        legs = [n for n in nodes if n.leg is not None]
        for n in nodes:
            if n.leg is None or s.layout == "nodes":
                args = ["--params-file", str(n.params_file)] if n.params_file else []
                args += ["-p", f"leg:={n.leg}"] if n.leg else []
                self._start(n.name, n.package, n.executable, args + [
                    a for k, v in n.params.items() for a in ("-p", f"{k}:={ros_value(v)}")])
        if s.layout == "roles":
            # one process per controller kind, a node per leg: per-node values through a parameter file
            for name in dict.fromkeys(s.controller(n.leg).name for n in legs):
                mine = [n for n in legs if s.controller(n.leg).name == name]
                kind = s.controller(mine[0].leg)
                legs_file = self.log_dir / f"{kind.container}.yaml"
                legs_file.write_text(yaml.dump({n.name: {"ros__parameters": {"leg": n.leg, **n.params}} for n in mine},
                                               Dumper=_PlainDumper))
                self._start(kind.container, kind.package, kind.container,
                            [n.leg for n in mine] + ["--ros-args", "--params-file", str(legs_file)])
        for name, package, executable, args in self.extra_nodes:
            self._start(name, package, executable, args)

    def log_tail(self, name: str, chars: int = 2000) -> str:
        """The end of the log of ``name``'s process (a leg controller's: its process's, in the roles layout)."""
        if name not in self.procs:
            name = next((self.spec.controller(n.leg).container for n in graph_nodes(self.spec, self.out)
                         if n.name == name and n.leg), name)
        try:
            return (self.log_dir / f"{name}.log").read_text()[-chars:]
        except OSError:
            return f"(no log for {name})"

    def restart(self, name: str, *more_args: str) -> subprocess.Popen:
        """Start ``name``'s process again (after it was killed) with its arguments and ``more_args`` after them
        (a later ``-p k:=v`` wins)."""
        package, executable, args = self.commands[name]
        return self._start(name, package, executable, [*args, *more_args])

    def check_alive(self):
        for name, p in self.procs.items():
            if p.poll() is not None:
                raise RuntimeError(f"{name} exited with code {p.returncode}:\n{self.log_tail(name)}")

    def cpu_seconds(self) -> dict:
        """CPU time (user + system) each process has used so far, from /proc."""
        tick = os.sysconf("SC_CLK_TCK")
        out = {}
        for name, p in self.procs.items():
            try:
                fields = Path(f"/proc/{p.pid}/stat").read_text().rsplit(")", 1)[1].split()
                out[name] = (int(fields[11]) + int(fields[12])) / tick
            except (OSError, IndexError, ValueError):
                pass
        return out

    def stop(self, grace: float = 10.0):
        """SIGINT every process (recorder last), SIGKILL what has not exited after ``grace`` s."""
        order = [n for n in self.procs if n != "recorder"] + (["recorder"] if "recorder" in self.procs else [])
        for batch in (order[:-1], order[-1:]):
            for n in batch:
                if self.procs[n].poll() is None:
                    self.procs[n].send_signal(signal.SIGINT)
            end = time.monotonic() + grace
            for n in batch:
                p = self.procs[n]
                try:
                    p.wait(max(0.1, end - time.monotonic()))
                except subprocess.TimeoutExpired:   # its whole session: a stock `ros2 run` has a child
                    with contextlib.suppress(ProcessLookupError):
                        os.killpg(p.pid, signal.SIGKILL)
                    p.wait(5)


def expected_topics(spec: TrialSpec) -> dict:
    """{topic: type} of the trial's graph, the leg controllers' lifecycle transition events included."""
    t = interface.graph_topics(FORELEGS if spec.coordination else ())
    if spec.push:
        t.update(interface.PUSH_TOPICS)
    t.update({f"/{spec.leg_node(leg)}/transition_event": "lifecycle_msgs/msg/TransitionEvent" for leg in LEGS})
    return t


def before_configure(spec: TrialSpec) -> dict:
    """The expected topics that exist before the leg controllers are configured (not their commands and phase
    states): what the recorder must follow before the bring-up configures them, so that the bag holds every
    lifecycle transition from the first."""
    theirs = {t for leg in LEGS for t in (interface.command_topic(leg), interface.phase_state_topic(leg))}
    return {t: ty for t, ty in expected_topics(spec).items() if t not in theirs}


def start_legs(spec: TrialSpec, transition) -> None:
    """Configure every leg controller, and activate those with autostart: ``transition(leg, 'configure' or
    'activate')`` returns whether it succeeded."""
    for leg in LEGS:
        for name in ("configure", "activate") if spec.legs[leg].get("autostart", True) else ("configure",):
            if not transition(leg, name):
                raise RuntimeError(f"{spec.leg_node(leg)}: the lifecycle transition {name} failed")


def _by_service(switch: Switcher, spec: TrialSpec, timeout: float, graph: "ProcessGraph"):
    from lifecycle_msgs.msg import Transition
    ids = {"configure": (Transition.TRANSITION_CONFIGURE, "inactive"),
           "activate": (Transition.TRANSITION_ACTIVATE, "active")}

    def transition(leg, name):
        node = spec.leg_node(leg)
        if switch.bring_to(node, *ids[name], timeout):
            return True
        # a lifecycle manager's failure names what it met, how many nodes answer to the name, and the node's log
        same = sum(n == node for n, _ in switch.node.get_node_names_and_namespaces())
        raise RuntimeError(f"{node}: the lifecycle transition {name} failed within {timeout} s "
                           f"({switch.attempts()}; {same} node(s) named {node} in the graph)\n"
                           + graph.log_tail(node))
    return transition


def bring_up(spec: TrialSpec, graph: "ProcessGraph", monitor: Monitor, bag_dir: Path, timeout: float) -> None:
    """Start the graph's processes and bring it up: the recorder follows the first topics, the leg controllers
    are configured and activated, every leg has registered, the recorder has the first state and its answers;
    then the simulator runs."""
    graph.start(bag_dir)
    end = time.monotonic() + timeout
    every = expected_topics(spec)
    for topics in (before_configure(spec), every):
        while not (monitor.publishers_on(topics) and monitor.subscribed_by("recorder", topics)
                   and monitor.recorder_matched):
            graph.check_alive()
            if time.monotonic() > end:
                raise RuntimeError(f"the graph did not come up within {timeout} s (logs: {graph.log_dir})")
            monitor.spin(0.1)
        if topics is not every:       # the recorder follows the first ones: now the controllers start
            start_legs(spec, _by_service(Switcher(monitor.node, monitor.spin), spec, timeout, graph))
    wait_registered(monitor, spec, timeout, graph.check_alive, graph.log_dir)
    wait_recorded(monitor, spec, timeout, graph.check_alive, graph.log_dir)
    monitor.set_paused(False)


def run_graph(spec: TrialSpec, out_dir: Path, progress=None, bring_up_timeout: float = 60.0,
              stop_on_fall: bool = True, on_tick=None, extra_nodes=()) -> Run:
    """Run one trial through a graph of processes (``progress(sim seconds advanced)``, ``on_tick(monitor)``
    while it runs; ``extra_nodes``: more processes, as ProcessGraph takes them)."""
    out_dir = Path(out_dir)
    bag_dir = out_dir / "bag"
    duration = spec.duration
    graph = ProcessGraph(spec, out_dir, extra_nodes=extra_nodes)
    monitor = Monitor()
    try:
        bring_up(spec, graph, monitor, bag_dir, bring_up_timeout)
        t0 = time.monotonic()
        cpu0 = graph.cpu_seconds()
        last = 0.0
        while monitor.sim_time < duration:
            monitor.spin(0.2)
            graph.check_alive()
            if on_tick is not None:
                on_tick(monitor)
            if progress is not None:
                progress(monitor.sim_time - last)
                last = monitor.sim_time
            if stop_on_fall and monitor.fallen:
                monitor.set_paused(True)   # the recorder and this monitor then hold the same messages
                break
            if time.monotonic() - t0 > stuck_after(duration):
                raise RuntimeError(f"the trial made no progress (sim time {monitor.sim_time:.2f} s)")
        wall = time.monotonic() - t0
        cpu = {k: v - cpu0.get(k, 0.0) for k, v in graph.cpu_seconds().items()}
        # the simulator holds at `duration` (or was paused on a fall): let the last messages arrive
        spin_until(monitor.spin, lambda: monitor.fallen or monitor.odom_ns >= nanoseconds(duration), 10.0)
        # and stop the publishers only once the recorder has the last state on every state topic, and in lock-step
        # every answer to it (a sample that DDS still repairs would be lost with its writer: seen, the last 0.3 s
        # of one leg's phase states); the recorder says how far each topic has come on /diagnostics, once a second.
        # Every topic has the last state (the simulator publishes all of them at stop_at); free-running, a
        # controller may never answer it. /joint_states is among them: the video's last frame comes from it.
        last = monitor.odom_ns
        # Stopped on a fall (paused between overview periods), only the per-period topics have it.
        overview = (interface.CLOCK, interface.JOINT_STATES, interface.IMU, interface.TRUNK_RPY, interface.TF)
        tail = [t for t in state_topics(spec)
                if (spec.is_lockstep or t == interface.ODOM or t in overview or t in {interface.leg_state_topic(leg) for leg in LEGS})
                and not (monitor.fallen and t in overview)]
        spin_until(monitor.spin, lambda: all(monitor.recorder_newest.get(t, -1) >= last for t in tail), 6.0)
        behind = [t for t in tail if monitor.recorder_newest.get(t, -1) < last]
        if behind:
            print(f"trial: the recorder had not received the last state ({seconds(last):.3f} s) on "
                  f"{', '.join(behind)} after 6 s; the bag ends earlier there", file=sys.stderr)
        monitor.spin(0.2)
    finally:
        try:
            graph.stop()
        finally:
            monitor.close()
    return Run(series_from_bag(bag_dir), bag_dir, wall, cpu=cpu)


def run_composed(spec: TrialSpec, out_dir: Path) -> Run:
    """The same graph with every node in this process on one executor (the ROS 2
    component-container habit)."""
    from rclpy.parameter import Parameter

    from rclpy.lifecycle import TransitionCallbackReturn

    from quadruped_recorder.recorder_node import Recorder
    from quadruped_runtime.executor import make_executor
    from quadruped_runtime.intra_process import for_nodes

    spec.refuse_for("composed")
    duration = spec.duration
    out_dir = Path(out_dir)
    bag_dir = out_dir / "bag"
    monitor = Monitor(follow_odom=False)
    ctx = monitor.context
    nodes = []
    ex = make_executor(ctx)
    intra = None
    try:
        graph = graph_nodes(spec, bag_dir)
        for n in graph:
            values = {**(file_params(n.params_file, n.name) if n.params_file else {}), **n.params}
            nodes.append(import_object(n.node)(context=ctx, **({"leg": n.leg} if n.leg else {}), parameter_overrides=[
                Parameter(k, value=v) for k, v in values.items()]))
        for n in nodes + [monitor.node]:
            ex.add_node(n)
        intra = for_nodes(ex, nodes + [monitor.node])      # one process: in-process delivery
        monitor._ex = ex
        sim, rec = nodes[0], nodes[1]
        legs = {n.leg: node for n, node in zip(graph, nodes) if n.leg}
        end = time.monotonic() + 30
        every = expected_topics(spec)
        for topics in (before_configure(spec), every):
            while not topics_ready(rec, topics):
                if time.monotonic() > end:
                    raise RuntimeError("composed graph: the recorder did not subscribe to every topic")
                ex.spin_once(timeout_sec=0.05)
            if topics is not every:       # the recorder follows the first ones: now the controllers start
                start_legs(spec, lambda leg, name: getattr(legs[leg], f"trigger_{name}")()
                           == TransitionCallbackReturn.SUCCESS)
        wait_registered(monitor, spec, 30)
        t0 = time.monotonic()      # before the resume: the walk's wall time holds all of the simulator's paced time
        monitor.set_paused(False)
        while sim.world.time < duration - 1e-9:
            ex.spin_once(timeout_sec=0.5)
            if time.monotonic() - t0 > stuck_after(duration):
                raise RuntimeError("composed graph made no progress")
        wall = time.monotonic() - t0
        monitor.spin(0.5)
        round_trips = sim.round_trips.values().tolist()
    finally:
        if intra is not None:
            intra.close()
        for n in nodes:
            if isinstance(n, Recorder):
                n.close()
            ex.remove_node(n)
            n.destroy_node()
        monitor.close()
    return Run(series_from_bag(bag_dir), bag_dir, wall, round_trips)

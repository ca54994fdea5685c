"""`ros2 launch quadruped_runners walk.launch.py`: the graph `quadruped trial --layout nodes` starts, from the same
list (quadruped_runners.launching over bringup.graph_nodes).

ros2 launch (launch, launch_ros) has no wheel and is not installed here: where it is missing, the launch file is
read through a stand-in of the four names it uses from launch's API, and the nodes it describes are started as
launch_ros starts a Node (`ros2 run PACKAGE EXECUTABLE --ros-args -r __node:=NAME --params-file FILE`); the
bag they record is read back. Where launch is installed (a stock Jazzy), the real one is used for the same checks.
"""
import importlib.util
import os
import signal
import subprocess
import sys
import time
import types
from pathlib import Path

import pytest
import yaml

from quadruped_runners.bringup import graph_nodes
from quadruped_runners.launching import ARGUMENTS, launch_nodes, spec_of
from quadruped_runtime.share import share_file

LAUNCH_FILE = share_file("quadruped_runners", "launch", "walk.launch.py")
HAVE_LAUNCH = importlib.util.find_spec("launch_ros") is not None


def _recorder_has(ns: int, topics) -> bool:
    """The recorder's /diagnostics (one message, `ros2 topic echo --once`) say it holds ``topics`` up to ``ns``."""
    from quadruped_description import interface
    out = subprocess.run(["ros2", "topic", "echo", "--once", "/diagnostics"], capture_output=True, text=True,
                         timeout=120).stdout
    msg = yaml.safe_load(out.split("---")[0] or "{}") or {}
    for st in msg.get("status") or []:
        if st.get("name") == interface.RECORDER:
            newest = {kv["key"][len(interface.NEWEST_NS):]: int(kv["value"]) for kv in st.get("values") or []
                      if kv["key"].startswith(interface.NEWEST_NS)}
            return all(newest.get(t, -1) >= ns for t in topics)
    return False


class _Described:
    """What a launch action was given (the stand-in of launch's classes)."""

    def __init__(self, *args, **kwargs):
        self.args, self.kwargs = args, kwargs


def _stand_in(monkeypatch):
    """Modules launch, launch.actions, launch.substitutions, launch_ros.actions with the names the file uses."""
    mods = {name: types.ModuleType(name) for name in ("launch", "launch.actions", "launch.substitutions",
                                                        "launch_ros", "launch_ros.actions")}
    mods["launch"].LaunchDescription = lambda entities: list(entities)
    mods["launch.actions"].DeclareLaunchArgument = type("DeclareLaunchArgument", (_Described,), {})
    mods["launch.actions"].OpaqueFunction = type("OpaqueFunction", (_Described,), {})

    class LaunchConfiguration:
        def __init__(self, name):
            self.name = name

        def perform(self, context):
            return context[self.name]
    mods["launch.substitutions"].LaunchConfiguration = LaunchConfiguration
    mods["launch_ros.actions"].Node = type("Node", (_Described,), {})
    for name, m in mods.items():
        monkeypatch.setitem(sys.modules, name, m)
    return True


def described_nodes(monkeypatch, **given):
    """The launch file's nodes for launch arguments ``given`` (the others at their declared defaults)."""
    _stand_in(monkeypatch)
    spec = importlib.util.spec_from_file_location("walk_launch", LAUNCH_FILE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    entities = module.generate_launch_description()
    declared = {e.args[0]: e.kwargs["default_value"] for e in entities if type(e).__name__ == "DeclareLaunchArgument"}
    assert declared == {k: d for k, (d, _) in ARGUMENTS.items()}
    opaque, = [e for e in entities if type(e).__name__ == "OpaqueFunction"]
    return opaque.kwargs["function"]({**declared, **given})


@pytest.mark.skipif(HAVE_LAUNCH, reason="launch is installed: test_the_launched_graph_walks runs ros2 launch itself")
def test_the_launch_file_starts_the_trials_graph(monkeypatch, tmp_path):
    """Every node of `quadruped trial --layout nodes` with its parameters; the leg controllers self-starting."""
    given = {"pattern": "lng", "coordination": "true", "push_leg": "HL", "push_force": "3.0",
             "out": str(tmp_path / "bag"), "duration": "4.0"}
    nodes = described_nodes(monkeypatch, **given)
    trial = graph_nodes(spec_of(given), tmp_path / "bag")
    assert [(n.kwargs["package"], n.kwargs["executable"], n.kwargs["name"]) for n in nodes] == [
        (n.package, n.executable, n.name) for n in trial]
    for node, t in zip(nodes, trial):
        params = node.kwargs["parameters"][-1]
        expected = dict(t.params)
        if t.leg:
            expected.update(leg=t.leg, configure_at_start=True, wait_for_subscribers=["/recorder"])
        if t.name == "simulator":
            expected.update(start_paused=False, wait_for_subscribers=["/recorder"])
        assert params == expected, t.name
    assert {n.kwargs["name"] for n in nodes} >= {"ascending_coordination", "lateral_push", "recorder"}


def test_a_bad_launch_argument_is_refused_by_name(tmp_path):
    with pytest.raises(ValueError, match="coordination:=maybe"):
        launch_nodes({"coordination": "maybe"}, tmp_path)
    with pytest.raises(ValueError, match="unknown launch argument"):
        launch_nodes({"patern": "ref"}, tmp_path)
    with pytest.raises(ValueError, match="leg = 'XX' is not one of"):
        launch_nodes({"push_leg": "XX"}, tmp_path)


@pytest.mark.graph
def test_the_launched_graph_walks_and_its_bag_reads_back(monkeypatch, tmp_path):
    """The described nodes started as launch_ros starts them, 2 s of sim time, SIGINT as Ctrl-C: the bag."""
    from quadruped_recorder.bag import read_messages
    # a domain of its own (201-231, beside the session's 1-200): the simulator and the controllers wait for a node
    # named /recorder, and a /recorder of an earlier test still in the session's domain (CI found one: destroyed
    # but not yet released, rclpy_compat.release) satisfied that wait before this graph's recorder had subscribed
    monkeypatch.setenv("ROS_DOMAIN_ID", str(201 + os.getpid() % 31))
    bag = tmp_path / "bag"
    procs = []
    try:
        if HAVE_LAUNCH:
            log = open(tmp_path / "launch.log", "w")
            procs.append(subprocess.Popen(["ros2", "launch", "quadruped_runners", "walk.launch.py", f"out:={bag}",
                                           "duration:=2.0"], stdout=log, stderr=subprocess.STDOUT,
                                          start_new_session=True))
            nodes = []
        else:
            nodes = described_nodes(monkeypatch, out=str(bag), duration="2.0")
        for n in nodes:
            f = tmp_path / f"{n.kwargs['name']}.yaml"
            f.write_text(yaml.safe_dump({"/**": {"ros__parameters": n.kwargs["parameters"][-1]}}))
            files = [a for p in n.kwargs["parameters"][:-1] for a in ("--params-file", p)]
            log = open(tmp_path / f"{n.kwargs['name']}.log", "w")
            procs.append(subprocess.Popen(["ros2", "run", n.kwargs["package"], n.kwargs["executable"], "--ros-args",
                                           "-r", f"__node:={n.kwargs['name']}", *files, "--params-file", str(f)],
                                          stdout=log, stderr=subprocess.STDOUT, start_new_session=True))
        end = time.monotonic() + 300
        while True:       # until the simulator holds at the duration (/clock stops there: a stamp is never
            # repeated on it; the held per-leg state is re-sent)
            out = subprocess.run(["ros2", "topic", "echo", "--once", "/FL/leg_state"], capture_output=True, text=True,
                                 timeout=120).stdout
            state = yaml.safe_load(out.split("---")[0] or "{}") or {}
            if state.get("header", {}).get("stamp", {}).get("sec", 0) >= 2:
                break
            assert time.monotonic() < end and all(p.poll() is None for p in procs), [
                f.read_text()[-500:] for f in tmp_path.glob("*.log")]
        while not _recorder_has(2_000_000_000, [f"/{leg}/leg_state" for leg in ("HL", "FL", "HR", "FR")]):
            # and until the recorder has the held last states too, as a trial waits before it stops its publishers
            # (a Ctrl-C right after the simulator reached them once cost the bag its four t = 2 s leg states)
            assert time.monotonic() < end and all(p.poll() is None for p in procs), [
                f.read_text()[-500:] for f in tmp_path.glob("*.log")]
    finally:
        for p in procs:
            if p.poll() is None:
                p.send_signal(signal.SIGINT)        # as launch does on Ctrl-C
        for p in procs:
            try:
                p.wait(30)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait(5)
    counts = {}
    for topic, _, t, _ in read_messages(bag):
        counts[topic] = counts.get(topic, 0) + 1
    # the whole trial, t = 0 to 2 s: the simulator's first step waited for the recorder (wait_for_subscribers)
    per_period = [f"/{leg}/{kind}" for leg in ("HL", "FL", "HR", "FR") for kind in ("leg_state", "joint_command",
                                                                                  "phase_state")] + ["/odom"]
    assert {t: counts.get(t, 0) for t in per_period} == {t: 1001 for t in per_period}, counts
    assert counts.get("/tf", 0) == 201, counts

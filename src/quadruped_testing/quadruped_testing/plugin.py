"""Launch-free ROS 2 node tests: a pytest plugin (installed with the workspace, no conftest needed).

With the workspace sourced, every pytest run loads it (entry point ``pytest11``) and gets:

* ``ros_graph``: nodes in one isolated rclpy context, with its own domain id and DDS on loopback,
  spun by the project's executor: ``add(factory, ...)``, ``spin_until(predicate, timeout)``,
  ``spin_for(seconds)``; torn down after the test, also when it fails.
* ``ros_processes``: ``start(package, executable, *ros_args)`` runs ``ros2 run`` processes, ended by
  their pid at teardown; their logs are attached to the report of a failed test.
* ``lockstep_sim``: the project's simulator in lock-step, reset to App. D, to which a test adds its
  own controller node(s), then steps N control periods deterministically and reads the state
  (trunk pose, foot forces, phase states) and the gait metrics (quadruped_testing.harness).

Assertion helpers are in ``quadruped_testing.asserts``. Every test process gets its own ROS domain
id (``QUADRUPED_TEST_DOMAIN_ID`` chooses it) and DDS on loopback only: the project's Fast DDS profile
(config/fastdds_loopback.xml) unless the environment chose ``ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST``
(quadruped_runtime.node_main.loopback_env).
"""
from __future__ import annotations

import os
import signal
import subprocess

import pytest

from quadruped_runtime.node_main import loopback_env  # noqa: E402
from quadruped_runtime.waiting import spin_for as wait_for, spin_until as wait_until  # noqa: E402

os.environ.update(loopback_env(os.environ))        # tests never leave this machine (before any rclpy.init)
DOMAIN_ID = int(os.environ.get("QUADRUPED_TEST_DOMAIN_ID", 1 + os.getpid() % 200))
os.environ["ROS_DOMAIN_ID"] = str(DOMAIN_ID)


class Graph:
    """Nodes in one isolated context, spun by one executor (the nodes' own: make_executor)."""

    def __init__(self):
        import rclpy
        from quadruped_runtime.executor import make_executor

        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context, domain_id=DOMAIN_ID)
        self.executor = make_executor(self.context)
        self.nodes = []

    def add(self, factory, *args, **kwargs):
        """Create a node in this context (``factory(*args, context=..., **kwargs)``) and spin it."""
        node = factory(*args, context=self.context, **kwargs)
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def spin_until(self, predicate, timeout=30.0, what="condition"):
        wait_until(lambda t: self.executor.spin_once(timeout_sec=t), predicate, timeout,
                   message=f"timed out after {timeout} s waiting for {what}")

    def spin_for(self, seconds):
        wait_for(lambda t: self.executor.spin_once(timeout_sec=t), seconds, step=0.02)

    def close(self):
        for node in reversed(self.nodes):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        self.rclpy.try_shutdown(context=self.context)


class Processes:
    """`ros2 run` processes started by a test; ended by their pid at teardown."""

    def __init__(self, tmp_path):
        self.procs = []
        self.tmp = tmp_path

    def start(self, package, executable, *ros_args, name=None):
        log = open(self.tmp / f"{name or executable}-{len(self.procs)}.log", "w")
        cmd = ["ros2", "run", package, executable, "--ros-args", *ros_args]
        p = subprocess.Popen(cmd, stdout=log, stderr=subprocess.STDOUT, env=dict(os.environ),
                             start_new_session=True)
        p.log_path = log.name
        p.label = name or executable
        self.procs.append(p)
        return p

    def log(self, p):
        with open(p.log_path) as f:
            return f.read()

    def stop(self, p, sig=signal.SIGINT, timeout=10.0):
        if p.poll() is None:
            p.send_signal(sig)
            try:
                p.wait(timeout)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(5)
        return p.returncode

    def close(self):
        for p in self.procs:
            self.stop(p)


@pytest.fixture
def ros_graph():
    g = Graph()
    try:
        yield g
    finally:
        g.close()


@pytest.fixture
def ros_processes(request, tmp_path):
    ps = Processes(tmp_path)
    request.node._quadruped_processes = ps
    try:
        yield ps
    finally:
        ps.close()


@pytest.fixture
def lockstep_sim(ros_graph):
    """``lockstep_sim(legs=("FL",), spec=None, **simulator_parameters)``: the simulator, waiting for the
    controllers of ``legs`` (default all four) before each step; ``spec`` a TrialSpec whose simulator
    parameters it takes and whose controllers ``add_controllers()`` adds."""
    from .harness import LockstepSim

    made = []

    def make(legs=None, spec=None, **params):
        sim = LockstepSim(ros_graph, legs, spec, **params)
        made.append(sim)
        return sim
    yield make


@pytest.hookimpl(wrapper=True)
def pytest_runtest_makereport(item, call):
    """Attach the logs of the test's `ros2 run` processes to its report when it fails."""
    report = yield
    ps = getattr(item, "_quadruped_processes", None)
    if ps is not None and report.failed:
        for p in ps.procs:
            try:
                report.sections.append((f"ros2 run {p.label} (pid {p.pid})", ps.log(p)[-4000:]))
            except OSError:
                pass
    return report


def pytest_configure(config):
    config.addinivalue_line("markers", "graph: whole-graph tests (several processes, slower)")

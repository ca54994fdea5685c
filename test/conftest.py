"""Launch-free test harness: in-process nodes on an isolated rclpy context, and real
`ros2 run` processes; both always cleaned up, even when a test fails.

Every test process gets its own ROS domain id and DDS stays on loopback.
"""
from __future__ import annotations

import os
import signal
import subprocess
import time

import pytest

os.environ["ROS_AUTOMATIC_DISCOVERY_RANGE"] = "LOCALHOST"
DOMAIN_ID = int(os.environ.get("QUADRUPED_TEST_DOMAIN_ID", 1 + os.getpid() % 200))
os.environ["ROS_DOMAIN_ID"] = str(DOMAIN_ID)
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "config")


def pytest_configure(config):
    config.addinivalue_line("markers", "graph: whole-graph tests (several processes, slower)")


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
        node = factory(*args, context=self.context, **kwargs)
        self.nodes.append(node)
        self.executor.add_node(node)
        return node

    def spin_until(self, predicate, timeout=30.0, what="condition"):
        end = time.monotonic() + timeout
        while not predicate():
            if time.monotonic() > end:
                raise TimeoutError(f"timed out after {timeout} s waiting for {what}")
            self.executor.spin_once(timeout_sec=0.05)

    def spin_for(self, seconds):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=0.02)

    def close(self):
        for node in reversed(self.nodes):
            self.executor.remove_node(node)
            node.destroy_node()
        self.executor.shutdown()
        self.rclpy.try_shutdown(context=self.context)


@pytest.fixture
def graph():
    g = Graph()
    try:
        yield g
    finally:
        g.close()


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
def processes(tmp_path):
    ps = Processes(tmp_path)
    try:
        yield ps
    finally:
        ps.close()

"""The project's tests run on its own pytest plugin, quadruped_testing (loaded through its `pytest11`
entry point once the workspace is sourced): isolated rclpy contexts, `ros2 run` processes, the
lock-step simulator harness. Here only the short names the tests use, and where the config is.
"""
from __future__ import annotations

import os

import pytest

from quadruped_testing.plugin import DOMAIN_ID, Graph  # noqa: F401  (tests build extra graphs with it)

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CONFIG = os.path.join(ROOT, "config")


@pytest.fixture
def graph(ros_graph):
    return ros_graph


@pytest.fixture
def processes(ros_processes):
    return ros_processes

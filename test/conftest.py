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


def leg_command(leg: str, stamp, values, name: str | None = None):
    """A quadruped_msgs/LegCommand for ``leg`` (its ``leg`` field ``name`` if given) from 15 values in the
    order of interface.pack_command."""
    from quadruped_msgs.msg import JointCommand, LegCommand
    from std_msgs.msg import Header

    from quadruped_description.interface import COMMAND_INTERFACES

    n = len(COMMAND_INTERFACES)
    joints = [JointCommand(**dict(zip(COMMAND_INTERFACES, map(float, values[n * j:n * j + n])))) for j in range(3)]
    return LegCommand(header=Header(stamp=stamp), leg=leg if name is None else name, joints=joints)

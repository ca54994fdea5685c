"""The colcon base paths of the interface packages this environment lacks (run by `make build`).

tf2_msgs is standard ROS 2: a stock Jazzy install has it, and it must never be shadowed by ours. The PyPI
wheels have none, so then third_party/tf2_msgs is built into the workspace. A tf2_msgs the workspace built
itself (ros2_ws/install) counts as missing: it is rebuilt with the rest.
"""
from __future__ import annotations

import importlib.util
import os
import sys

root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
found = importlib.util.find_spec("tf2_msgs")
ours = found is not None and os.path.realpath(found.origin).startswith(os.path.join(root, "ros2_ws", ""))
if found is None or ours:
    sys.stdout.write(os.path.join(root, "third_party") + "\n")

"""`ros2 run quadruped_recorder recorder --ros-args -p out:=bags/trial`: record every topic to MCAP.

Subscribes (serialized, no deserialisation) to every topic of the graph as it appears,
with QoS adapted to the publishers' offers as rosbag2 does, and writes a rosbag2-style
MCAP bag (quadruped_recorder.bag). Log times are sim time: the message's own header stamp
where its type starts with a Header (and /clock), else the node's sim clock at receipt. SIGINT / SIGTERM finalise the
bag (summary, index, metadata.yaml).
"""
from __future__ import annotations

import importlib
import sys

from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from quadruped_runtime.parameters import Param
from quadruped_runtime.qos import LEAN_SUB
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.ros_parameters import declare

from .bag import BagWriter, qos_yaml, schema_text, stamp_of

PARAMETERS = (
    Param("out", "", "bag directory to create (must not exist or be empty)", read_only=True),
    Param("topics", [""], "topics to record; [''] = every topic", read_only=True),
    Param("compression", "zstd", "chunk compression", choices=("zstd", "lz4", "none")),
    Param("chunk_size_kib", 256.0, "uncompressed chunk size (KiB): at most this much is lost to a SIGKILL",
          16.0, 65536.0, read_only=True),
    Param("discovery_period", 0.1, "wall seconds between looks for new topics", 0.01, 10.0, read_only=True),
    Param("batch_period", 0.01, "wall seconds the recorder lets messages collect between wake-ups, then "
          "takes them all (it is off the lock-step path); 0 = wake for every message", 0.0, 1.0, read_only=True),
)


def _message_class(type_name: str):
    pkg, sub, name = type_name.split("/")
    return getattr(importlib.import_module(f"{pkg}.{sub}"), name)


def _sim_stamped(type_name: str) -> bool:
    """Whether a message's own stamp is the sim time it refers to: types that start with a
    std_msgs/Header (every state topic of the graph) and /clock. Other stamps are node or wall
    time (rcl_interfaces' Log and ParameterEvent); those messages get the receive time."""
    if type_name == "rosgraph_msgs/msg/Clock":
        return True
    for line in schema_text(type_name).splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            return line.split()[0] in ("std_msgs/Header", "Header")
    return False


class Recorder(Node):
    def __init__(self, **kwargs):
        super().__init__("recorder", **kwargs)
        default_sim_time(self)
        v = declare(self, PARAMETERS)
        if not v["out"]:
            raise ValueError("recorder: parameter 'out' (the bag directory) is required")
        self.batch_period = v["batch_period"]   # read by node_main.run (the executor)
        self.wanted = {t for t in v["topics"] if t}
        self.bag = BagWriter(v["out"], v["compression"], int(v["chunk_size_kib"] * 1024))
        self._subs = {}
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(v["discovery_period"], self._discover, clock=steady)
        self.create_timer(2.0, self.bag.write_metadata, clock=steady)
        self._discover()
        self.get_logger().info(f"recording {'every topic' if not self.wanted else sorted(self.wanted)} "
                               f"to {self.bag.dir}")

    def _discover(self):
        for name, types in self.get_topic_names_and_types():
            if name in self._subs or (self.wanted and name not in self.wanted) or len(types) != 1:
                continue
            pubs = self.get_publishers_info_by_topic(name)
            if not pubs:
                continue
            reliable = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in pubs)
            latched = all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs)
            type_name = types[0]
            try:
                cls = _message_class(type_name)
                stamped = _sim_stamped(type_name)
            except (ImportError, AttributeError, FileNotFoundError) as e:
                self.get_logger().warning(f"not recording {name}: {e}")
                self._subs[name] = None
                continue
            self.bag.add_topic(name, type_name, qos_yaml(reliable, latched, pubs[0].qos_profile.depth))
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                             reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self._subs[name] = self.create_subscription(
                cls, name, lambda data, n=name, s=stamped: self._write(n, s, data), qos, raw=True,
                event_callbacks=LEAN_SUB)   # its QoS follows the publishers' offers: nothing to warn about

    def _write(self, topic: str, stamped: bool, data: bytes):
        if self.bag.closed:
            return
        t = stamp_of(data) if stamped else None
        self.bag.write(topic, data, t if t is not None else self.get_clock().now().nanoseconds)

    def recording(self) -> set[str]:
        return {n for n, s in self._subs.items() if s is not None}

    def close(self):
        self.bag.close()


def _finalise(node):
    node.close()
    print(f"recorder: bag finalised: {node.bag.dir} ({node.bag.count} messages)", file=sys.stderr)


def main(args=None):
    run(Recorder, "recorder", args, on_exit=_finalise)


if __name__ == "__main__":
    main()

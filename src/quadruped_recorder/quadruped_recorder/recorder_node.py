"""`ros2 run quadruped_recorder recorder --ros-args -p out:=bags/trial`: record every topic to MCAP.

Subscribes (serialized, no deserialisation) to every topic of the graph as it appears,
with QoS adapted to the publishers' offers as rosbag2 does, and writes a rosbag2-style
MCAP bag (quadruped_recorder.bag). Log times are sim time: the message's own header stamp
where its type starts with a Header (and /clock), else the node's sim clock at receipt; after a simulator
reset (sim time back to 0) they go on from where the run before ended (timelines.py). SIGINT / SIGTERM finalise the
bag (summary, index, metadata.yaml); a message being written when SIGINT comes is finished first, so
metadata.yaml counts what the file holds.
"""
from __future__ import annotations

import math
import sys
import time

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

from quadruped_description.timebase import nanoseconds
from quadruped_description import model
from quadruped_description import interface
from quadruped_runtime.parameters import Param
from quadruped_runtime.qos import LEAN_SUB
from quadruped_runtime.node_main import UNINTERRUPTED, default_sim_time, run
from quadruped_runtime.ros_parameters import declare
from quadruped_runtime.senders import SenderSubscription, sender_node

from .bag import BagWriter, message_class, qos_entry, schema_text, stamp_of
from .timelines import Timelines

ASK_GRAPH_EVERY = 0.1       # s: how often the graph is asked to name a publisher it has not named yet
# the topics only the simulator publishes, once per stamp: their sim time goes back only at its ~/reset (timelines.py)
SIM_TIMELINE_TOPICS = tuple(t for t in interface.ONCE_PER_STAMP if t != interface.TF) + tuple(
    interface.leg_state_topic(leg) for leg in model.LEGS)

PARAMETERS = (
    Param("out", "", "bag directory to create (must not exist or be empty)", read_only=True),
    Param("topics", [""], "topics to record; [''] = every topic", read_only=True),
    Param("types", [""], "the type each topic must be recorded as, 'TOPIC=pkg/msg/Type' (a topic published "
          "with several types is recorded as its declared one; without a declaration it is not recorded, as "
          "rosbag2 does); [''] = the graph's own interface (docs/interfaces.md), so that a stray publisher of "
          "another type on one of its topics never takes the topic over; declarations given here add to it and "
          "win", read_only=True),
    Param("publishers", [""], "record only what these nodes publish (full names, e.g. /simulator); [''] = every "
          "publisher, as rosbag2 does. A trial names its own nodes, so that an outside process publishing on the "
          "graph's topics (a stray ros2 topic pub, a spoofer) never enters its bag: such messages are counted by "
          "sending node on /diagnostics ('not recorded from <node>') and logged once. A publisher the graph does "
          "not know yet, or has not named the node of yet, is recorded (the recorder never drops what may be the "
          "trial's own)", read_only=True),
    Param("chunk_period", 0.25, "a chunk is also finished once it spans this much log (sim) time, so that a "
          "SIGKILL loses at most this and the reorder window (0.5 s)", 0.01, 10.0, read_only=True),
    Param("compression", "zstd", "chunk compression", choices=("zstd", "lz4", "none")),
    Param("chunk_size_kib", 256.0, "uncompressed chunk size (KiB): at most this much is lost to a SIGKILL",
          16.0, 65536.0, read_only=True),
    Param("discovery_period", 0.1, "wall seconds between looks for new topics", 0.01, 10.0, read_only=True),
    Param("skip_repeats", False, "do not record a message byte-identical to the previous one on its topic (a "
          "state re-published while the graph waits, and its re-sent answers); rosbag2 records them", read_only=True),
    Param("batch_period", 0.01, "wall seconds the recorder lets messages collect between wake-ups, then "
          "takes them all (it is off the lock-step path); 0 = wake for every message", 0.0, 1.0, read_only=True),
)


def _stamp_offset(type_name: str) -> int | None:
    """Where a message's own stamp is, when it is the sim time the message refers to (bag.stamp_of): types
    that start with a std_msgs/Header (every state topic of the graph), the quadruped_msgs types (a
    builtin_interfaces/Time first) and /clock at 4, tf2_msgs/TFMessage
    (its first transform's header) at 8. Other stamps are node or wall time (rcl_interfaces' Log and
    ParameterEvent): None, those messages get the receive time."""
    if type_name == "rosgraph_msgs/msg/Clock" or type_name.startswith("quadruped_msgs/"):
        return 4
    if type_name == "tf2_msgs/msg/TFMessage":
        return 8
    for line in schema_text(type_name).splitlines():
        line = line.split("#", 1)[0].strip()
        if line:
            return 4 if line.split()[0] in ("std_msgs/Header", "Header") else None
    return None


def offered_qos(q) -> dict:
    """A discovered publisher's QoS profile (rclpy's QoSProfile) as the bag's offered_qos_profiles entry."""
    return qos_entry(q.history.name.lower(), q.depth, q.reliability.name.lower(), q.durability.name.lower(),
                     q.deadline.nanoseconds, q.lifespan.nanoseconds, q.liveliness.name.lower(),
                     q.liveliness_lease_duration.nanoseconds, q.avoid_ros_namespace_conventions)


class Recorder(Node):
    def __init__(self, **kwargs):
        super().__init__(interface.RECORDER, **kwargs)
        default_sim_time(self)
        v = declare(self, PARAMETERS)
        if not v["out"]:
            raise ValueError("recorder: parameter 'out' (the bag directory) is required")
        self.batch_period = v["batch_period"]   # read by node_main.run (the executor)
        self.skip_repeats = v["skip_repeats"]
        self._previous = {}          # topic -> the last message's bytes (skip_repeats)
        self.repeats = 0
        self.newest = {}             # sim-stamped topic -> (timeline, newest stamp) of its latest timeline
        self.wanted = {t for t in v["topics"] if t}
        self.only_from = {"/" + n.strip("/") for n in v["publishers"] if n.strip("/")}
        self._senders = {}            # publisher GID -> its node (the graph's word)
        self._asked = {}              # topic -> monotonic time the graph was last asked about its publishers
        self.foreign = {}             # node -> messages from it not recorded (publishers)
        try:
            given = dict(item.split("=", 1) for item in v["types"] if item)
        except ValueError:
            raise ValueError(f"recorder: types {v['types']!r}: each item must be TOPIC=pkg/msg/Type") from None
        self.declared = {**interface.declared_topics(), **given}
        self._warned = set()          # (topic, types) already reported
        self.problems = {}            # topic -> what is wrong with it (on /diagnostics)
        self.pub_diag = self.create_publisher(DiagnosticArray, interface.DIAGNOSTICS, 10)
        self.bag = BagWriter(v["out"], v["compression"], int(v["chunk_size_kib"] * 1024),
                             chunk_period_ns=nanoseconds(v["chunk_period"]))
        # log time = stamp + its timeline's offset: a bag spanning a simulator reset never goes back in time
        self.timelines = Timelines(SIM_TIMELINE_TOPICS, model.CONTROL_PERIOD_NS, self.bag.window)
        self._subs = {}
        self._types = {}              # topic -> the type it is recorded as
        steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(v["discovery_period"], self._discover, clock=steady)
        self.create_timer(2.0, self.bag.write_metadata, clock=steady)
        self.create_timer(1.0, self._publish_diagnostics, clock=steady)
        self._discover()
        self.get_logger().info(f"recording {'every topic' if not self.wanted else sorted(self.wanted)} "
                               f"to {self.bag.dir}")

    def _type_of(self, name: str, types) -> str | None:
        """The type to record ``name`` as, or None (yet): its declared type once a publisher of it
        is there; else its only type. Several types, none declared: not recorded (rosbag2)."""
        want = self.declared.get(name)
        if want is not None:
            others = sorted(set(types) - {want})
            if others:
                self._problem(name, types, f"also published as {', '.join(others)}: recording only {want}, "
                                           "the declared type")
            return want if want in types else None
        if len(types) != 1:
            self._problem(name, types, f"published with several types ({', '.join(types)}) and none declared: "
                                       "not recorded")
            return None
        return types[0]

    def _problem(self, name: str, types, what: str):
        key = (name, tuple(sorted(types)))
        if key not in self._warned:
            self._warned.add(key)
            self.problems[name] = what
            self.get_logger().warning(f"{name}: {what}")
            self._publish_diagnostics()

    def _discover(self):
        for name, types in self.get_topic_names_and_types():
            if self.wanted and name not in self.wanted:
                continue
            if name in self._subs:
                if self._subs[name] is not None and len(types) > 1:
                    self._type_of(name, types)       # a second type appeared later: say so
                continue
            type_name = self._type_of(name, types)
            if type_name is None:
                continue
            pubs = [p for p in self.get_publishers_info_by_topic(name) if p.topic_type == type_name]
            if not pubs:
                continue
            reliable = all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in pubs)
            latched = all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in pubs)
            try:
                cls = message_class(type_name)
                stamped = _stamp_offset(type_name)
            except (ImportError, AttributeError, FileNotFoundError) as e:
                self.get_logger().warning(f"not recording {name}: {e}")
                self._subs[name] = None
                continue
            self.bag.add_topic(name, type_name, [offered_qos(p.qos_profile) for p in pubs])   # as rosbag2: one per publisher
            qos = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000,
                             reliability=ReliabilityPolicy.RELIABLE if reliable else ReliabilityPolicy.BEST_EFFORT,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL if latched else DurabilityPolicy.VOLATILE)
            self._types[name] = type_name
            if self.only_from:        # who sent each message decides (quadruped_runtime.senders)
                self._subs[name] = SenderSubscription(self, cls, name, qos, lambda data, gid, n=name, s=stamped:
                                                      self._write_from(n, s, data, gid))
                continue
            self._subs[name] = self.create_subscription(
                cls, name, lambda data, n=name, s=stamped: self._write(n, s, data), qos, raw=True,
                event_callbacks=LEAN_SUB)   # its QoS follows the publishers' offers: nothing to warn about

    def _write_from(self, topic: str, stamped: int | None, data: bytes, gid: bytes):
        node = self._senders.get(gid)
        if node is None and time.monotonic() - self._asked.get(topic, -math.inf) >= ASK_GRAPH_EVERY:
            self._asked[topic] = time.monotonic()           # a publisher not named yet: ask the graph
            for p in self.get_publishers_info_by_topic(topic):
                name = sender_node(p)
                if name is not None:  # one the graph lists before it knows its node is asked for again
                    self._senders[bytes(p.endpoint_gid[:16])] = name
            node = self._senders.get(gid)
        if node is None or node in self.only_from:          # unnamed yet: recorded (it may be the trial's own)
            self._write(topic, stamped, data)
            return
        if node not in self.foreign:
            self.get_logger().warning(f"not recording what {node} publishes (on {topic} and any other topic): "
                                      f"only {', '.join(sorted(self.only_from))} (parameter publishers)")
        self.foreign[node] = self.foreign.get(node, 0) + 1

    def _write(self, topic: str, stamped: int | None, data: bytes):
        if self.bag.closed:
            return
        if self.skip_repeats:
            if self._previous.get(topic) == data:
                self.repeats += 1
                return
            self._previous[topic] = data
        t = stamp_of(data, stamped) if stamped else None
        stamp = t if t is not None else self.get_clock().now().nanoseconds
        log_ns, line = self.timelines.place(topic, stamp)
        if t is not None and (line, t) > self.newest.get(topic, (-1, -1)):
            self.newest[topic] = (line, t)
        with UNINTERRUPTED:          # a Ctrl-C waits for the message to be in the bag and counted
            self.bag.write(topic, data, log_ns)

    def recording(self) -> set[str]:
        return {n for n, s in self._subs.items() if s is not None}

    def matched(self) -> bool:
        """Every recorded topic's subscription has matched every publisher of its type in the graph."""
        for name, sub in self._subs.items():
            if sub is None:
                continue
            pubs = [p for p in self.get_publishers_info_by_topic(name) if p.topic_type == self._types[name]]
            if sub.get_publisher_count() < len(pubs):
                return False
        return True

    def _publish_diagnostics(self):
        st = DiagnosticStatus(name=interface.RECORDER, hardware_id="quadruped_recorder",
                              level=DiagnosticStatus.WARN if self.problems else DiagnosticStatus.OK,
                              message="; ".join(f"{t}: {w}" for t, w in sorted(self.problems.items())) or "recording")
        st.values = [KeyValue(key="topics", value=str(len(self.recording()))),
                     KeyValue(key="matched", value=str(self.matched())),
                     KeyValue(key="messages", value=str(self.bag.received)),
                     KeyValue(key="on_disk", value=str(self.bag.on_disk)),   # in finished chunks: survive a SIGKILL
                     KeyValue(key="written out of time order", value=str(self.bag.late))]
        # how far each sim-stamped topic has come: a trial stops its publishers only once these reach its last state
        st.values.append(KeyValue(key="simulator resets", value=str(self.timelines.resets)))
        st.values += [KeyValue(key=f"{interface.NEWEST_NS}{t}", value=str(ns))
                      for t, (_, ns) in sorted(self.newest.items())]
        st.values += [KeyValue(key=f"not recorded from {n}", value=str(c)) for n, c in sorted(self.foreign.items())]
        arr = DiagnosticArray(status=[st])
        arr.header.stamp = self.get_clock().now().to_msg()
        self.pub_diag.publish(arr)

    def close(self):
        self.bag.close()


def _finalise(node):
    try:
        with UNINTERRUPTED:
            node.close()
    except KeyboardInterrupt:
        pass         # a second Ctrl-C while the bag was finalised: it is, and the recorder exits as asked
    print(f"recorder: bag finalised: {node.bag.dir} ({node.bag.count} messages, {node.bag.late} of them later "
          "than the reorder window)", file=sys.stderr)


def main(args=None):
    run(Recorder, interface.RECORDER, args, on_exit=_finalise)


if __name__ == "__main__":
    main()

"""The trial process's view of the graph while it comes up and walks (needs rclpy): the Monitor node (sim time,
falls, registrations, what the recorder holds, the simulator's pause service) and the bring-up's waits."""
from __future__ import annotations

import time

from coordination.ascending import FORELEGS
from quadruped_analysis.gait_metrics import fallen
from quadruped_runners.spec import TrialSpec
from quadruped_description.timebase import seconds
from quadruped_description import interface
from quadruped_description.model import LEGS
from quadruped_description.orientation import roll_pitch_yaw
from quadruped_runtime.stamps import to_ns
from quadruped_runtime.waiting import spin_for


MONITOR_NODE = "trial_monitor"

class Monitor:
    """A node in the trial process: sim time (progress), falls (from /odom), which controllers have
    registered (/diagnostics), and the simulator's pause service. The trial's data is the bag:
    the Series comes from it once the recorder has finalised it (series_from_bag)."""

    def __init__(self, follow_odom: bool = True):
        import rclpy
        from diagnostic_msgs.msg import DiagnosticArray
        from nav_msgs.msg import Odometry
        from rclpy.qos import QoSProfile, ReliabilityPolicy
        from rosgraph_msgs.msg import Clock
        from std_srvs.srv import SetBool

        from quadruped_runtime import qos

        self.rclpy = rclpy
        self.context = rclpy.Context()
        rclpy.init(context=self.context)
        self.node = rclpy.create_node(MONITOR_NODE, context=self.context)
        self.sim_time = 0.0
        self.odom_ns = -1          # stamp of the last /odom seen
        self.fallen = False
        deep = QoSProfile(depth=1000, reliability=ReliabilityPolicy.RELIABLE)
        self.node.create_subscription(Clock, interface.CLOCK, self._on_clock, deep, event_callbacks=qos.LEAN_SUB)
        if follow_odom:       # (a composed trial reads its simulator directly)
            self.node.create_subscription(Odometry, interface.ODOM, self._on_odom, deep, event_callbacks=qos.LEAN_SUB)
        self.pause = self.node.create_client(SetBool, interface.SIMULATOR_PAUSE)
        self.modulated: set[str] = set()   # forelegs whose modulation for the first period was seen
        self._mod_subs = []
        self.registered: set[str] = set()
        self.recorder_matched = False     # the recorder's subscriptions have matched every publisher
        self.recorder_newest: dict[str, int] = {}   # topic -> the newest stamp the recorder has (its /diagnostics)
        self.node.create_subscription(DiagnosticArray, interface.DIAGNOSTICS, self._on_diagnostics, deep)

    def _on_odom(self, msg):
        q = msg.pose.pose.orientation
        roll, pitch, _ = roll_pitch_yaw((q.x, q.y, q.z, q.w))
        self.fallen = self.fallen or bool(fallen(msg.pose.pose.position.z, roll, pitch))
        self.odom_ns = to_ns(msg.header.stamp)
        self.sim_time = max(self.sim_time, seconds(self.odom_ns))

    def _on_diagnostics(self, msg):
        for st in msg.status:
            if st.name == interface.RECORDER:
                self.recorder_matched = any(kv.key == "matched" and kv.value == "True" for kv in st.values)
                self.recorder_newest.update({kv.key[len(interface.NEWEST_NS):]: int(kv.value) for kv in st.values
                                             if kv.key.startswith(interface.NEWEST_NS)})
            leg = interface.diag_command_leg(st.name)
            if leg is not None:
                if any(kv.key == "registered" and kv.value == "True" for kv in st.values):
                    self.registered.add(leg)

    def watch_modulation(self, on: bool):
        """During bring-up: note when the coordination has answered the first period for each foreleg."""
        from quadruped_msgs.msg import Modulation

        from quadruped_runtime import qos
        for sub in self._mod_subs:
            self.node.destroy_subscription(sub)
        self._mod_subs = [] if not on else [
            self.node.create_subscription(Modulation, interface.modulation_topic(leg), lambda m, leg=leg: self.modulated.add(leg),
                                          qos.COMMAND, event_callbacks=qos.LEAN_SUB) for leg in FORELEGS]

    def _on_clock(self, msg):
        self.sim_time = max(self.sim_time, seconds(to_ns(msg.clock)))

    def spin(self, seconds: float):
        from quadruped_runtime.executor import make_executor
        if not hasattr(self, "_ex"):
            self._ex = make_executor(self.context, batch=0.005)   # off the lock-step path
            self._ex.add_node(self.node)
        spin_for(lambda t: self._ex.spin_once(timeout_sec=t), seconds, step=0.01)

    def subscribed_by(self, node_name: str, topics) -> bool:
        for t in topics:
            if not any(i.node_name == node_name for i in self.node.get_subscriptions_info_by_topic(t)):
                return False
        return True

    def publishers_on(self, topics) -> bool:
        return all(self.node.count_publishers(t) > 0 for t in topics)

    def set_paused(self, paused: bool, timeout: float = 10.0):
        from std_srvs.srv import SetBool
        if not self.pause.wait_for_service(timeout_sec=timeout):
            raise RuntimeError("the simulator's pause service did not appear")
        fut = self.pause.call_async(SetBool.Request(data=paused))
        end = time.monotonic() + timeout
        while not fut.done():
            if time.monotonic() > end:
                raise RuntimeError("the simulator did not answer the resume request")
            self.spin(0.05)

    def close(self):
        if hasattr(self, "_ex"):
            self._ex.shutdown()
        self.node.destroy_node()
        self.rclpy.try_shutdown(context=self.context)


def wait_registered(monitor, spec: TrialSpec, timeout: float, check_alive=lambda: None, log_dir=None):
    """Until every leg controller has answered the first (held) state and, with coordination, the
    coordination node has answered that period for both forelegs; then one re-publish period more,
    so that a subscriber matched late gets the re-sent answers (lock-step stays deterministic)."""
    monitor.watch_modulation(spec.coordination)
    end = time.monotonic() + timeout
    try:
        while not (monitor.registered >= set(LEGS) and (not spec.coordination or monitor.modulated >= set(FORELEGS))):
            check_alive()
            if time.monotonic() > end:
                missing = sorted(set(LEGS) - monitor.registered)
                what = (f"leg controller(s) {', '.join(missing)} did not register with the simulator" if missing
                        else "the coordination node did not answer the first period")
                raise RuntimeError(f"{what} within {timeout} s (logs: {log_dir})")
            monitor.spin(0.1)
        if spec.coordination:
            monitor.spin(0.7)
    finally:
        monitor.watch_modulation(False)


def state_topics(spec: TrialSpec) -> list[str]:
    """Every topic that carries the simulated state or an answer to it (the graph's, /diagnostics aside)."""
    return [t for t in interface.graph_topics(FORELEGS if spec.coordination else ()) if t != interface.DIAGNOSTICS]


def first_state_topics(spec: TrialSpec) -> list[str]:
    """The topics that carry the held first state (t = 0) and its answers while the bring-up waits: the
    simulator re-publishes the legs' states, and the controllers and the coordination re-send their answers.
    The rest of t = 0 (interface.ONCE_PER_STAMP) goes out once, at the first step, after the simulator's
    writers have matched every subscription the graph shows (simulator_node._rest_due)."""
    return [t for t in state_topics(spec) if t not in interface.ONCE_PER_STAMP]


def wait_recorded(monitor, spec: TrialSpec, timeout: float, check_alive=lambda: None, log_dir=None):
    """Until the recorder has the first state and every answer to it on every topic (its /diagnostics).

    The recorder's subscription matching a publisher (what ``Recorder.matched`` sees) does not mean the
    publisher has matched the subscription: discovery runs separately at each end, and a reliable writer
    sends only to the readers it knows. On a slow machine a leg controller's first answers (t = 0, 2 ms)
    were lost that way, so two runs of one trial recorded different messages. A message received from
    every writer is the proof that each one has matched; the held state is re-published meanwhile."""
    topics = first_state_topics(spec)
    end = time.monotonic() + timeout
    while True:
        missing = [t for t in topics if monitor.recorder_newest.get(t, -1) < 0]
        if not missing:
            return
        check_alive()
        if time.monotonic() > end:
            raise RuntimeError(f"the recorder had no message on {', '.join(missing)} within {timeout} s "
                               f"(logs: {log_dir})")
        monitor.spin(0.1)


def topics_ready(recorder, topics) -> bool:
    recorder._discover()
    return set(topics) <= recorder.recording() and recorder.matched()

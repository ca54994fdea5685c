"""cdr.zero_padding: rclpy's serialize_message with its padding zeroed and its length cut is byte for byte
what Fast DDS delivers to a subscriber in another context (as in another process)."""
import time

import rclpy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.serialization import deserialize_message, serialize_message
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import String, UInt8

from quadruped_runtime.cdr import zero_padding
from quadruped_runtime.executor import make_executor

MESSAGES = [JointState(name=["a", "bcd"], position=[0.0, 1.0]), Odometry(child_frame_id="base_link"), String(data="ab"),
            UInt8(data=3), Imu(), Vector3Stamped(), Clock(),
            DiagnosticArray(status=[DiagnosticStatus(name="xy", level=b"\x01", values=[KeyValue(key="k", value="v")])]),
            JointState(name=["FL_hip"] * 3, position=[1.0] * 3, velocity=[2.0] * 3, effort=[0.5] * 3)]


def test_the_bytes_are_those_dds_delivers():
    contexts = [rclpy.Context(), rclpy.Context()]
    for c in contexts:
        rclpy.init(context=c)
    a, b = Node("cdr_pub", context=contexts[0]), Node("cdr_sub", context=contexts[1])
    got, pubs = {}, []
    for i, m in enumerate(MESSAGES):
        if hasattr(m, "header"):
            m.header.frame_id = "odom"
        b.create_subscription(type(m), f"/cdr{i}", lambda d, i=i: got.__setitem__(i, d), 10, raw=True)
        pubs.append(a.create_publisher(type(m), f"/cdr{i}", 10))
    ex = [make_executor(c) for c in contexts]
    ex[0].add_node(a)
    ex[1].add_node(b)
    try:
        end = time.monotonic() + 60
        while any(p.get_subscription_count() < 1 for p in pubs):
            assert time.monotonic() < end, "the subscriptions did not match"
            for e in ex:
                e.spin_once(timeout_sec=0.05)
        for p, m in zip(pubs, MESSAGES):
            p.publish(m)
        while len(got) < len(MESSAGES):
            assert time.monotonic() < end, f"only {len(got)} of {len(MESSAGES)} arrived"
            ex[1].spin_once(timeout_sec=0.05)
    finally:
        for n, e, c in zip((a, b), ex, contexts):
            n.destroy_node()
            e.shutdown()
            rclpy.try_shutdown(context=c)
    for i, m in enumerate(MESSAGES):
        ours = zero_padding(m, serialize_message(m))
        assert ours == got[i], type(m).__name__
        assert deserialize_message(ours, type(m)) == m


def test_a_template_packs_the_bytes_a_message_object_serializes_to():
    from std_msgs.msg import Header

    from quadruped_runtime.cdr import Template
    t = Template(Odometry(header=Header(frame_id="odom"), child_frame_id="base_link"))
    t.stamp(3_000_000_007)
    t.pack("pose.pose.position.x", "7d", 1.0, 2.0, 3.0, 0.1, 0.2, 0.3, 0.9)
    t.pack("twist.twist.angular.x", "3d", -1.0, -2.0, -3.0)
    m = Odometry(header=Header(frame_id="odom"), child_frame_id="base_link")
    m.header.stamp.sec, m.header.stamp.nanosec = 3, 7
    p = m.pose.pose
    p.position.x, p.position.y, p.position.z = 1.0, 2.0, 3.0
    p.orientation.x, p.orientation.y, p.orientation.z, p.orientation.w = 0.1, 0.2, 0.3, 0.9
    a = m.twist.twist.angular
    a.x, a.y, a.z = -1.0, -2.0, -3.0
    assert t.data() == zero_padding(m, serialize_message(m))
    j = Template(JointState(name=["a", "bc"], position=[0.0] * 2, velocity=[0.0] * 2, effort=[0.0] * 2))
    j.pack("velocity", "2d", 4.0, 5.0)
    assert deserialize_message(j.data(), JointState).velocity.tolist() == [4.0, 5.0]

"""/tf for a trial's bag: every link of the robot placed from the recorded /odom and /joint_states.

tf2_msgs is not installable here, so nothing publishes /tf on this machine; a trial writes it into
its bag afterwards as ``tf2_msgs/msg/TFMessage`` (quadruped_view.tf), one message per /joint_states
(10 ms). With /robot_description in the same bag, Foxglove's 3D panel draws the walking robot.
"""
from __future__ import annotations

from quadruped_description import interface
from quadruped_recorder.bag import add_messages, decoded
from quadruped_runtime.stamps import to_ns
from quadruped_view.tf import TF_TYPE, encode, tf_message


def tf_messages(bag):
    """(log ns, TFMessage dict) for every /joint_states that has the /odom of its period."""
    odom, joints = {}, []
    for topic, _, msg in decoded(bag, {interface.ODOM, interface.JOINT_STATES}):
        ns = to_ns(msg.header.stamp)
        if topic == interface.ODOM:
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            odom[ns] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        else:
            joints.append((ns, list(msg.position)))
    for ns, angles in joints:
        if ns in odom:
            yield ns, tf_message(ns, *odom[ns], angles)


def add_tf(bag) -> int:
    """Write /tf into a finalised bag (in log-time order with the rest); returns how many messages
    (0 if the bag has /tf already: where tf2_msgs is installed, the simulator publishes it live)."""
    from quadruped_recorder.bag import info
    if interface.TF in info(bag)["topics"]:
        return 0
    msgs = [(ns, encode(m)) for ns, m in tf_messages(bag)]
    add_messages(bag, interface.TF, TF_TYPE, msgs)
    return len(msgs)

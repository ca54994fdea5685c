"""/tf for a trial's bag: every link of the robot placed from the recorded /odom and /joint_states.

tf2_msgs is not installable here, so the simulator publishes no /tf on this machine; a trial writes
it into its bag afterwards as ``tf2_msgs/msg/TFMessage`` (the standard definition, CDR-encoded with
mcap-ros2-support), one message per /joint_states (10 ms): odom -> base_link from /odom, then each
joint's transform from the joint angles (quadruped_description.frames). With /robot_description in
the same bag, Foxglove's 3D panel draws the walking robot.
"""
from __future__ import annotations

from mcap_ros2.decoder import DecoderFactory
from mcap_ros2.writer import serialize_dynamic

from quadruped_description import frames
from quadruped_recorder.bag import add_messages, read_messages, schema_text
from quadruped_runtime.stamps import NS, to_ns

TF_TYPE = "tf2_msgs/msg/TFMessage"


def _transform(stamp, parent, child, xyz, quat):
    return {"header": {"stamp": stamp, "frame_id": parent}, "child_frame_id": child,
            "transform": {"translation": dict(zip("xyz", xyz)), "rotation": dict(zip("xyzw", quat))}}


def tf_messages(bag):
    """(log ns, TFMessage as a dict) for every /joint_states that has the /odom of its period."""
    factory = DecoderFactory()
    decoders, odom, joints = {}, {}, []
    for topic, schema, _, data in read_messages(bag, {"/odom", "/joint_states"}):
        dec = decoders.get(schema.name) or decoders.setdefault(schema.name, factory.decoder_for("cdr", schema))
        msg = dec(data)
        ns = to_ns(msg.header.stamp)
        if topic == "/odom":
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            odom[ns] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
        else:
            joints.append((ns, list(msg.position)))
    for ns, angles in joints:
        if ns not in odom:
            continue
        stamp = {"sec": ns // NS, "nanosec": ns % NS}
        base = [_transform(stamp, frames.ODOM, frames.BASE, *odom[ns])]
        yield ns, {"transforms": base + [_transform(stamp, parent, child, xyz, quat)
                                         for parent, child, xyz, quat in frames.joint_transforms(angles)]}


def add_tf(bag) -> int:
    """Write /tf into a finalised bag (in log-time order with the rest); returns how many messages."""
    encode = serialize_dynamic(TF_TYPE, schema_text(TF_TYPE))[TF_TYPE]
    msgs = [(ns, encode(m)) for ns, m in tf_messages(bag)]
    add_messages(bag, "/tf", TF_TYPE, msgs)
    return len(msgs)

"""tf2_msgs/msg/TFMessage records of the robot, without tf2_msgs (not installable here; no rclpy).

One record places every link: odom -> base_link from /odom's pose, then each joint's transform
from the joint angles (quadruped_description.frames). Encoded as CDR from the message's standard
definition (mcap-ros2-support), so a bag or a Foxglove client reads it as the real type.
"""
from __future__ import annotations

from functools import lru_cache

from quadruped_description import frames
from quadruped_runtime.stamps import NS

TF_TYPE = "tf2_msgs/msg/TFMessage"


def _transform(stamp, parent, child, xyz, quat):
    return {"header": {"stamp": stamp, "frame_id": parent}, "child_frame_id": child,
            "transform": {"translation": dict(zip("xyz", xyz)), "rotation": dict(zip("xyzw", quat))}}


def tf_message(stamp_ns: int, base_position, base_orientation, joint_angles) -> dict:
    """The TFMessage (as a dict) of one instant: base_link in odom, then every joint of the URDF."""
    stamp = {"sec": stamp_ns // NS, "nanosec": stamp_ns % NS}
    return {"transforms": [_transform(stamp, frames.ODOM, frames.BASE, base_position, base_orientation)]
            + [_transform(stamp, parent, child, xyz, quat)
               for parent, child, xyz, quat in frames.joint_transforms(joint_angles)]}


@lru_cache(maxsize=1)
def _encoder():
    from mcap_ros2.writer import serialize_dynamic

    from quadruped_recorder.bag import schema_text
    return serialize_dynamic(TF_TYPE, schema_text(TF_TYPE))[TF_TYPE]


def encode(message: dict) -> bytes:
    """CDR bytes of a TFMessage dict."""
    return _encoder()(message)

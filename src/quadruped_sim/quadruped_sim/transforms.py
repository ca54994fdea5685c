"""/tf and /tf_static of the robot (tf2_msgs/TFMessage), as the simulator publishes them.

/tf: odom -> base_link (the pose /odom carries) and every moving joint of the URDF from its angle
(quadruped_description.frames), every overview period, written into a CDR template (quadruped_runtime.cdr:
143 us a message here against 454 us through the message object). /tf_static: the fixed sensor mounts, once.
"""
from __future__ import annotations

from geometry_msgs.msg import TransformStamped
from tf2_msgs.msg import TFMessage

from quadruped_description import frames
from quadruped_runtime.cdr import Template
from quadruped_runtime.stamps import to_msg


def transform(stamp, parent, child, xyz, quat) -> TransformStamped:
    m = TransformStamped()
    m.header.stamp, m.header.frame_id, m.child_frame_id = stamp, parent, child
    tr, ro = m.transform.translation, m.transform.rotation
    tr.x, tr.y, tr.z = (float(v) for v in xyz)
    ro.x, ro.y, ro.z, ro.w = (float(v) for v in quat)
    return m


def transforms(stamp, position, orientation, joint_angles) -> list:
    """geometry_msgs/TransformStamped of odom -> base_link (``position`` (x, y, z), ``orientation``
    (x, y, z, w): /odom's pose) and of every moving URDF joint, for /tf."""
    return [transform(stamp, frames.ODOM, frames.BASE, position, orientation)] + [
        transform(stamp, *tf) for tf in frames.joint_transforms(joint_angles, fixed=False)]


def static_message() -> TFMessage:
    """/tf_static: the URDF's fixed joints, stamped 0 (they hold at every time)."""
    return TFMessage(transforms=[transform(to_msg(0), *tf) for tf in frames.fixed_transforms()])


class LiveTF:
    """/tf as CDR bytes: a template of the message whose stamps, translations and rotations are rewritten."""

    def __init__(self, n_joints: int):
        tf = TFMessage(transforms=transforms(to_msg(0), (0.0, 0.0, 0.0), (0.0, 0.0, 0.0, 1.0), [0.0] * n_joints))
        self._tpl = Template(tf)
        self._paths = [(f"transforms[{i}].header.stamp.sec", f"transforms[{i}].transform.translation.x")
                       for i in range(len(tf.transforms))]

    def data(self, ns: int, position, orientation, joint_angles) -> bytes:
        places = [(position, orientation)] + [
            (xyz, quat) for _, _, xyz, quat in frames.joint_transforms(joint_angles, fixed=False)]
        for (stamp_path, pose_path), (xyz, quat) in zip(self._paths, places, strict=True):
            self._tpl.stamp(ns, stamp_path)
            self._tpl.pack(pose_path, "7d", *xyz, *quat)
        return self._tpl.data()

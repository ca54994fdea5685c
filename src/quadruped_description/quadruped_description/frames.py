"""REP-105 frames of the robot and its link transforms from the joint angles (no rclpy).

``odom`` is the world-fixed frame the trunk starts in (x forward, z up), ``base_link`` the
trunk's own frame (the URDF's root link, at the trunk's geometric centre; its centre of mass
sits COM_X ahead, Sec 4.3). /odom carries base_link's pose in odom and its twist in base_link,
as nav_msgs/Odometry defines; the transforms below give every link of the URDF from the joint
angles (forward kinematics of model.leg_joints), which is what a TF consumer (Foxglove, RViz)
needs, with /robot_description, to draw the walking robot.
"""
from __future__ import annotations

import math

from . import model
from .orientation import rotate, rotate_inverse

ODOM, BASE = "odom", model.BASE_LINK
_COM_OFFSET = (model.COM_X, 0.0, 0.0)       # base_link -> the trunk's centre of mass (URDF inertial origin)


def base_link_position(com_position, q):
    """base_link's origin in odom, from the trunk's centre of mass (what PyBullet reports) and orientation."""
    off = rotate(q, _COM_OFFSET)
    return (com_position[0] - off[0], com_position[1] - off[1], com_position[2] - off[2])


def base_link_twist(q, com_velocity, angular_velocity):
    """(linear, angular) velocity of base_link expressed in base_link (nav_msgs/Odometry's twist), from
    the centre of mass's velocity and the angular velocity in odom."""
    off = rotate(q, _COM_OFFSET)
    wx, wy, wz = angular_velocity
    # the origin sits -off from the centre of mass: v = v_com + w x (-off)
    v = (com_velocity[0] - (wy * off[2] - wz * off[1]),
         com_velocity[1] - (wz * off[0] - wx * off[2]),
         com_velocity[2] - (wx * off[1] - wy * off[0]))
    return rotate_inverse(q, v), rotate_inverse(q, angular_velocity)


def world_velocity(q, linear_body):
    """base_link's velocity in odom axes, from /odom's twist (what a script wants for forward speed)."""
    return rotate(q, linear_body)


def _pitch_quaternion(angle: float):
    return (0.0, math.sin(angle / 2.0), 0.0, math.cos(angle / 2.0))


def joint_transforms(joint_angles, fixed: bool = True):
    """[(parent, child, translation, rotation quaternion x y z w)] of every URDF joint, for the 12 joint
    angles in model.JOINT_NAMES order: the origin's pitch and the joint's rotation about its y axis
    compose into one pitch (every joint is a pitch joint). ``fixed=False``: the moving joints only (what
    /tf carries; the fixed sensor mounts are fixed_transforms(), on /tf_static)."""
    out = []
    for i, leg in enumerate(model.LEGS):
        for j, (_, parent, child, xyz, pitch, axis) in enumerate(model.leg_joints(leg)):
            if axis or fixed:
                angle = pitch + (axis * joint_angles[3 * i + j] if axis else 0.0)
                out.append((parent, child, tuple(float(c) for c in xyz), _pitch_quaternion(angle)))
    return out


def fixed_transforms():
    """The URDF's fixed joints (the four foot-sensor mounts), as joint_transforms gives them: for /tf_static."""
    return [(parent, child, tuple(float(c) for c in xyz), _pitch_quaternion(pitch))
            for leg in model.LEGS for (_, parent, child, xyz, pitch, axis) in model.leg_joints(leg) if not axis]

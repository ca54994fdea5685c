"""Trunk orientation conventions shared by the simulator, the monitors and the analysis (no rclpy)."""
from __future__ import annotations

import math


def roll_pitch_yaw(quaternion) -> tuple[float, float, float]:
    """Trunk roll (about x; positive = right side down), pitch (about y; positive = nose down) and yaw."""
    x, y, z, w = quaternion
    roll = math.atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y))
    pitch = math.asin(max(-1.0, min(1.0, 2 * (w * y - z * x))))
    yaw = math.atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))
    return roll, pitch, yaw


def quaternion(roll: float, pitch: float, yaw: float) -> tuple[float, float, float, float]:
    """The quaternion (x, y, z, w) of roll, pitch, yaw (rad): the inverse of roll_pitch_yaw."""
    cr, sr, cp, sp = math.cos(roll / 2), math.sin(roll / 2), math.cos(pitch / 2), math.sin(pitch / 2)
    cy, sy = math.cos(yaw / 2), math.sin(yaw / 2)
    return (sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy, cr * cp * sy - sr * sp * cy,
            cr * cp * cy + sr * sp * sy)


def rotate(q, v):
    """v, given in the frame of orientation q (x, y, z, w), expressed in the world frame."""
    x, y, z, w = q
    tx = 2 * (y * v[2] - z * v[1])
    ty = 2 * (z * v[0] - x * v[2])
    tz = 2 * (x * v[1] - y * v[0])
    return (v[0] + w * tx + (y * tz - z * ty), v[1] + w * ty + (z * tx - x * tz),
            v[2] + w * tz + (x * ty - y * tx))


def rotate_inverse(q, v):
    """v expressed in the frame of orientation q (x, y, z, w)."""
    x, y, z, w = q
    # rotate by the conjugate
    ux, uy, uz = -x, -y, -z
    tx = 2 * (uy * v[2] - uz * v[1])
    ty = 2 * (uz * v[0] - ux * v[2])
    tz = 2 * (ux * v[1] - uy * v[0])
    return (v[0] + w * tx + (uy * tz - uz * ty), v[1] + w * ty + (uz * tx - ux * tz),
            v[2] + w * tz + (ux * ty - uy * tx))


def specific_force(q, acceleration, gravity: float):
    """What an accelerometer fixed to the trunk reads, in the trunk frame (sensor_msgs/Imu convention):
    the world-frame acceleration minus gravity (0, 0, −g); at rest (0, 0, +g) rotated into the trunk."""
    ax, ay, az = acceleration
    return rotate_inverse(q, (ax, ay, az + gravity))

"""The simplified quadruped of thesis Sec 4.3, Table 4.2, as a URDF.

Frames: world and trunk x forward, y left, z up (REP-103). Every leg joint is a
pitch joint whose angle equals the thesis's angle of App. C.3 (Fig C.2):

* ``<LEG>_hip``   = theta_1: the thigh's direction, measured from straight down,
  positive when the thigh points forward;
* ``<LEG>_knee``  = theta_2: the interior angle between thigh and shank
  (pi = straight leg);
* ``<LEG>_ankle`` = theta_3: the interior angle between shank and foot.

With theta_2 = theta_3 the foot stays parallel to the thigh (App. C.3). Segment
frames sit at their proximal joint and each segment extends along its frame's -z.
The force-sensor sphere is centred on the foot tip, so the IK's foot point r is
the sphere centre. Run ``python -m quadruped_description.model`` to print the URDF.
"""
from __future__ import annotations

import math
from .timebase import nanoseconds

LEGS = ("HL", "FL", "HR", "FR")
JOINTS = ("hip", "knee", "ankle")
JOINT_NAMES = tuple(f"{leg}_{j}" for leg in LEGS for j in JOINTS)

# Table 4.2 (metres, kilograms)
TRUNK_LENGTH = 0.23
TRUNK_RADIUS = 0.03
TRUNK_MASS = 3.0
TRUNK_COM_FROM_FRONT = 0.40  # fraction of the length (Sec 4.3)
HIP_WIDTH = 0.12
# (length along the segment, width, height, mass): thigh, shank, foot
SEGMENTS = {
    "thigh": (0.09, 0.03, 0.03, 0.2025),
    "shank": (0.10, 0.02, 0.02, 0.100),
    "foot": (0.06, 0.02, 0.02, 0.060),
}
SENSOR_RADIUS = 0.015
SENSOR_MASS = 0.050
LEG_LENGTHS = tuple(SEGMENTS[s][0] for s in ("thigh", "shank", "foot"))  # l1, l2, l3

TOTAL_MASS = TRUNK_MASS + 4 * (sum(s[3] for s in SEGMENTS.values()) + SENSOR_MASS)
GRAVITY = 9.81

# Timing of App. E.1, defined once: the controller level runs every h_c, the PD law of Eq 4.12
# is evaluated at every physics step h_p (the simulator's parameters default to these).
PHYSICS_STEP = 0.0005       # h_p (s)
CONTROL_PERIOD = 0.002      # h_c (s)
CONTROL_PERIOD_NS = nanoseconds(CONTROL_PERIOD)

# Table 4.3's stance gains (hip, knee, ankle), defined once: the leg controller's defaults, and
# what the simulator holds a lost leg's App. D posture with.
STANCE_KP = (40.0, 20.0, 10.0)      # N m / rad
STANCE_KD = (0.56, 0.40, 0.28)      # N m s / rad

# Not in the thesis text (docs/thesis.md, choices): hips at the trunk's ends, on its axis.
HIP_X = TRUNK_LENGTH / 2.0
COM_X = TRUNK_LENGTH / 2.0 - TRUNK_COM_FROM_FRONT * TRUNK_LENGTH  # +0.023 m


def hip_position(leg: str, hip_x: float = HIP_X) -> tuple[float, float, float]:
    """Hip joint position in the trunk's geometric frame."""
    x = hip_x if leg[0] == "F" else -hip_x
    y = HIP_WIDTH / 2.0 if leg[1] == "L" else -HIP_WIDTH / 2.0
    return (x, y, 0.0)


def _box_inertia(m, a, b, c):
    """Inertia of a box with edges a (x), b (y), c (z)."""
    return (m * (b * b + c * c) / 12.0, m * (a * a + c * c) / 12.0, m * (a * a + b * b) / 12.0)


def _inertial(mass, xyz, ixx, iyy, izz):
    return (
        f'    <inertial><origin xyz="{xyz[0]:.6g} {xyz[1]:.6g} {xyz[2]:.6g}"/>'
        f'<mass value="{mass:.6g}"/>'
        f'<inertia ixx="{ixx:.6g}" ixy="0" ixz="0" iyy="{iyy:.6g}" iyz="0" izz="{izz:.6g}"/></inertial>\n'
    )


def _segment_link(name, length, width, height, mass, colour):
    ixx, iyy, izz = _box_inertia(mass, width, height, length)  # long axis along z
    z = -length / 2.0
    geometry = f'<geometry><box size="{width:.6g} {height:.6g} {length:.6g}"/></geometry>'
    return (
        f'  <link name="{name}">\n'
        + _inertial(mass, (0, 0, z), ixx, iyy, izz)
        + f'    <visual><origin xyz="0 0 {z:.6g}"/>{geometry}<material name="{colour}"/></visual>\n'
        + f'    <collision><origin xyz="0 0 {z:.6g}"/>{geometry}</collision>\n'
        + "  </link>\n"
    )


def _joint(name, parent, child, xyz, pitch, axis_y, lower, upper):
    return (
        f'  <joint name="{name}" type="revolute">\n'
        f'    <parent link="{parent}"/><child link="{child}"/>\n'
        f'    <origin xyz="{xyz[0]:.6g} {xyz[1]:.6g} {xyz[2]:.6g}" rpy="0 {pitch:.9g} 0"/>\n'
        f'    <axis xyz="0 {axis_y} 0"/>\n'
        f'    <limit lower="{lower:.6g}" upper="{upper:.6g}" effort="100" velocity="100"/>\n'
        "  </joint>\n"
    )


BASE_LINK = "base_link"   # the trunk (REP-105's base_link)


def leg_joints(leg: str, hip_x: float = HIP_X):
    """The leg's joints as the URDF defines them: (name, parent link, child link, origin xyz,
    origin pitch, axis y sign); the last is the fixed sensor mount (axis 0)."""
    l1, l2, l3 = LEG_LENGTHS
    return (
        # hip: thigh angle from straight down, positive forward = rotation about -y
        (f"{leg}_hip", BASE_LINK, f"{leg}_thigh", hip_position(leg, hip_x), 0.0, -1),
        # knee: shank relative to thigh is theta_2 - pi (forward-positive), so origin pitch pi, axis -y
        (f"{leg}_knee", f"{leg}_thigh", f"{leg}_shank", (0.0, 0.0, -l1), math.pi, -1),
        # ankle: foot relative to shank is pi - theta_3, so origin pitch pi, axis +y
        (f"{leg}_ankle", f"{leg}_shank", f"{leg}_foot", (0.0, 0.0, -l2), math.pi, 1),
        (f"{leg}_sensor_mount", f"{leg}_foot", f"{leg}_sensor", (0.0, 0.0, -l3), 0.0, 0),
    )


KNEES = ("forward", "backward")   # the knee's bend direction (kinematics.inverse)

# The model constants the thesis does not fix, which an ablation may vary (urdf(**overrides); quadruped
# sweep's model.KEY): hip placement along the trunk, a factor on the trunk's inertia, the foot sphere, and
# the knee's bend direction (KNEES: Fig C.2 draws it, the text does not say it).
CHOICES = {"hip_x": HIP_X, "trunk_inertia_scale": 1.0, "sensor_radius": SENSOR_RADIUS, "sensor_mass": SENSOR_MASS,
           "knee": "forward"}


def urdf(**overrides) -> str:
    """The URDF of the model (Table 4.2); ``overrides`` change the CHOICES (ablations only)."""
    unknown = set(overrides) - set(CHOICES)
    if unknown:
        raise ValueError(f"model choices are {', '.join(CHOICES)}; not {', '.join(sorted(unknown))}")
    choice = {**CHOICES, **overrides}
    if choice["knee"] not in KNEES:
        raise ValueError(f"model choice knee {choice['knee']!r}: expected one of {', '.join(KNEES)}")
    # theta_2 = theta_3 below pi bends the knee forward, above pi backward (kinematics.inverse)
    bend = (0.0, math.pi) if choice["knee"] == "forward" else (math.pi, 2 * math.pi)
    sensor_radius, sensor_mass = choice["sensor_radius"], choice["sensor_mass"]
    ixx = 0.5 * TRUNK_MASS * TRUNK_RADIUS**2 * choice["trunk_inertia_scale"]
    iyy = TRUNK_MASS * (3 * TRUNK_RADIUS**2 + TRUNK_LENGTH**2) / 12.0 * choice["trunk_inertia_scale"]
    cyl = f'<geometry><cylinder radius="{TRUNK_RADIUS}" length="{TRUNK_LENGTH}"/></geometry>'
    out = [
        '<?xml version="1.0"?>\n',
        "<!-- Generated by quadruped_description.model (thesis Table 4.2); do not edit by hand. -->\n",
        '<robot name="maufroy_quadruped">\n',
        '  <material name="trunk"><color rgba="0.55 0.6 0.7 1"/></material>\n',
        '  <material name="left"><color rgba="0.85 0.45 0.2 1"/></material>\n',
        '  <material name="right"><color rgba="0.2 0.5 0.85 1"/></material>\n',
        '  <material name="sensor"><color rgba="0.15 0.15 0.15 1"/></material>\n',
        f'  <link name="{BASE_LINK}">\n',
        # uniform cylinder inertia about the shifted centre of mass (Sec 4.3: COM at 40 % from the front)
        _inertial(TRUNK_MASS, (COM_X, 0, 0), ixx, iyy, iyy),
        f'    <visual><origin rpy="0 {math.pi / 2:.9g} 0"/>{cyl}<material name="trunk"/></visual>\n',
        f'    <collision><origin rpy="0 {math.pi / 2:.9g} 0"/>{cyl}</collision>\n',
        "  </link>\n",
    ]
    l3 = LEG_LENGTHS[2]
    for leg in LEGS:
        colour = "left" if leg[1] == "L" else "right"
        for seg in ("thigh", "shank", "foot"):
            length, width, height, mass = SEGMENTS[seg]
            out.append(_segment_link(f"{leg}_{seg}", length, width, height, mass, colour))
        for (name, parent, child, xyz, pitch, axis), (lower, upper) in zip(
                leg_joints(leg, choice["hip_x"])[:3], ((-math.pi, math.pi), bend, bend)):
            out.append(_joint(name, parent, child, xyz, pitch, axis, lower, upper))
        i = 2.0 / 5.0 * sensor_mass * sensor_radius**2
        sphere = f'<geometry><sphere radius="{sensor_radius}"/></geometry>'
        out.append(
            f'  <link name="{leg}_sensor">\n'
            + _inertial(sensor_mass, (0, 0, 0), i, i, i)
            + f'    <visual>{sphere}<material name="sensor"/></visual>\n'
            + f"    <collision>{sphere}</collision>\n"
            + "  </link>\n"
            + f'  <joint name="{leg}_sensor_mount" type="fixed">\n'
            + f'    <parent link="{leg}_foot"/><child link="{leg}_sensor"/>\n'
            + f'    <origin xyz="0 0 {-l3:.6g}"/>\n'
            + "  </joint>\n"
        )
    out.append("</robot>\n")
    return "".join(out)


if __name__ == "__main__":
    print(urdf(), end="")

"""Topic names and the layout of the project's labelled messages (no rclpy).

Only standard message types are used (docs/thesis.md, message types). Where a message must carry named
values that no standard type has fields for, it is a ``sensor_msgs/JointState`` used
as a *labelled record*: ``header.stamp`` is the time the record refers to, ``name[i]``
labels ``position[i]``, and ``velocity`` / ``effort`` are empty. Joint-command labels
follow ros2_control's ``<joint>/<interface>`` naming. docs/interfaces.md is the
reference for every topic.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

from .model import JOINTS, LEGS

# ---- the graph's fixed topic names (each spelled here only)
CLOCK = "/clock"
ODOM = "/odom"                     # nav_msgs/Odometry: the trunk (base_link) in odom, every control period
JOINT_STATES = "/joint_states"     # the whole robot's joints, at the overview rate
IMU = "/imu"
TRUNK_RPY = "/trunk_rpy"           # roll, pitch, yaw of the trunk (rad)
DIAGNOSTICS = "/diagnostics"
ROBOT_DESCRIPTION = "/robot_description"
TF = "/tf"                         # tf2_msgs/TFMessage: odom -> base_link and the moving joints, overview rate
TF_STATIC = "/tf_static"           # tf2_msgs/TFMessage: the fixed joints, once (transient local)
TRUNK_WRENCH = "/trunk_wrench"     # a force on the trunk, to the simulator (its stamp: when it ends)
PUSH_APPLIED = "/lateral_push/applied"   # the push as applied (its stamp: when it starts)

# ---- joint command: one per leg, the PD law's setpoint and gains (Eq 4.12)
COMMAND_INTERFACES = ("position", "velocity", "stiffness", "damping", "effort")
MAX_STIFFNESS = 1000.0   # N m / rad: anything above is refused as absurd
MAX_DAMPING = 20.0       # N m s / rad
MAX_EFFORT = 50.0        # N m feed-forward


def command_topic(leg: str) -> str:
    return f"/{leg}/joint_command"


def leg_state_topic(leg: str) -> str:
    return f"/{leg}/leg_state"


def phase_state_topic(leg: str) -> str:
    return f"/{leg}/phase_state"


def modulation_topic(leg: str) -> str:
    return f"/{leg}/modulation"


def command_labels(leg: str) -> list[str]:
    return [f"{leg}_{j}/{i}" for j in JOINTS for i in COMMAND_INTERFACES]


# ---- leg state: one per leg, what its controller reads (ros2_control-style state interfaces)
STATE_INTERFACES = ("position", "velocity", "effort")


def leg_state_labels(leg: str) -> list[str]:
    """Per joint angle (rad), speed (rad/s), applied torque (N m); then the foot's normal force f_n (N)."""
    return [f"{leg}_{j}/{i}" for j in JOINTS for i in STATE_INTERFACES] + [f"{leg}_foot/force.z"]


def pack_leg_state(q, qd, tau, f_n) -> list[float]:
    out = []
    for j in range(3):
        out += [float(q[j]), float(qd[j]), float(tau[j])]
    return out + [float(f_n)]


def unpack_leg_state(values) -> tuple[tuple[float, float, float], float]:
    """(joint angles, f_n) from values in the order of leg_state_labels()."""
    return (values[0], values[3], values[6]), values[9]


def unpack_leg_effort(values) -> tuple[tuple[float, float, float], tuple[float, float, float]]:
    """(joint speeds, joint torques) from values in the order of leg_state_labels()."""
    return (values[1], values[4], values[7]), (values[2], values[5], values[8])


class CommandError(ValueError):
    """A joint command that must not reach the actuators."""


def check_leg(leg: str) -> str:
    if leg not in LEGS:
        raise ValueError(f"unknown leg {leg!r}: expected one of {', '.join(LEGS)}")
    return leg


def pack_command(q_hat, qd_hat, kp, kd, ff=(0.0, 0.0, 0.0)) -> list[float]:
    """Values in the order of command_labels(): per joint position, velocity, K_P, K_D, effort."""
    out = []
    for j in range(3):
        out += [float(q_hat[j]), float(qd_hat[j]), float(kp[j]), float(kd[j]), float(ff[j])]
    return out


def unpack_command(leg: str, labels, values):
    """(q_hat, qd_hat, kp, kd, ff), each 3 floats, from a labelled command; CommandError if bad."""
    labels = list(labels)
    values = list(values)
    expected = command_labels(leg)
    if len(labels) != len(values):
        raise CommandError(f"{len(labels)} labels but {len(values)} values")
    if labels != expected:
        if sorted(labels) == sorted(expected):
            values = [values[labels.index(lab)] for lab in expected]
        else:
            unknown = sorted(set(labels) - set(expected))
            missing = sorted(set(expected) - set(labels))
            other = {lab.split("_", 1)[0] for lab in labels} - {leg}
            if other and other <= set(LEGS):
                raise CommandError(f"command for leg {'/'.join(sorted(other))} on leg {leg}'s topic")
            raise CommandError(
                "bad labels: " + ", ".join(
                    ([f"unknown {unknown}"] if unknown else []) + ([f"missing {missing}"] if missing else [])
                    + (["duplicated labels"] if not unknown and not missing else [])))
    return check_command(leg, values)


def check_command(leg: str, values):
    """(q_hat, qd_hat, kp, kd, ff) from 15 values in the order of command_labels(); CommandError if
    a value is not finite or a gain or effort is out of range."""
    values = [float(v) for v in values]
    for k, v in enumerate(values):
        if not math.isfinite(v):
            raise CommandError(f"{command_labels(leg)[k]} is {v}")
    cols = [values[k::5] for k in range(5)]
    for name, col, top in (("stiffness", cols[2], MAX_STIFFNESS), ("damping", cols[3], MAX_DAMPING)):
        for j, v in zip(JOINTS, col):
            if not 0.0 <= v <= top:
                raise CommandError(f"{leg}_{j}/{name} = {v} outside [0, {top}]")
    for j, v in zip(JOINTS, cols[4]):
        if abs(v) > MAX_EFFORT:
            raise CommandError(f"{leg}_{j}/effort = {v} outside [-{MAX_EFFORT}, {MAX_EFFORT}]")
    return tuple(cols)


# ---- what a leg controller's core returns each control period (every controller: thesis, Tegotae, a plug-in)
@dataclass
class Output:
    q_hat: tuple        # joint angle setpoints hip, knee, ankle (rad), Eq 4.12
    qd_hat: tuple       # joint speed setpoints (rad/s)
    kp: tuple           # PD stiffness per joint (N m/rad)
    kd: tuple           # PD damping per joint (N m s/rad)
    stance: bool
    phi: float
    omega: float
    chi: float
    touchdown: bool
    liftoff: bool
    f_n_lo: float
    f_n: float          # the foot force this step used
    chi_hat: float      # the nominal values in force (a live change shows here first)
    omega_hat: float
    phi_aep: float


# ---- phase state: one per leg, published by its leg controller at every control period.
# Each label is also the name of the controller output it carries (Output above).
PHASE_STATE_LABELS = (
    "stance",      # 1 in stance, 0 in swing
    "phi",         # oscillator phase (rad), Eq 4.3 / 4.7
    "omega",       # oscillator angular frequency in use (rad/s)
    "f_n",         # foot normal force the controller used (N)
    "chi",         # stance-exit threshold in use chi^ + chi_mod (N)
    "touchdown",   # 1 on the control period where swing -> stance happened
    "liftoff",     # 1 on the control period where stance -> swing happened
    "f_n_lo",      # f_n at the last lift-off (N), Eq 5.4
    "chi_hat",     # nominal threshold chi^ in force (N): Eq 5.2, 5.4 follow a live change
    "omega_hat",   # nominal angular frequency omega^ in force (rad/s), Eq 4.1, 5.4
    "phi_aep",     # phi^_AEP in force (rad), Eq 4.2; Table 5.1's Phi_s, Phi_e of a hind leg
)


def pack_phase_state(output) -> list[float]:
    """A controller output's values in the order of PHASE_STATE_LABELS."""
    return [float(getattr(output, label)) for label in PHASE_STATE_LABELS]

# ---- modulation inputs of a leg controller (Eq 4.3, Sec 4.4.3): zero unless set
MODULATION_LABELS = ("omega_mod", "chi_mod")


def graph_topics(modulated=()) -> dict:
    """{topic: type} the graph publishes (docs/interfaces.md); ``modulated``: the legs the
    coordination modulates, if it runs. A recorder is told these types (a topic published with
    another type as well is recorded as its own)."""
    joint_state = "sensor_msgs/msg/JointState"
    t = {CLOCK: "rosgraph_msgs/msg/Clock", JOINT_STATES: joint_state, ODOM: "nav_msgs/msg/Odometry",
         IMU: "sensor_msgs/msg/Imu", TRUNK_RPY: "geometry_msgs/msg/Vector3Stamped",
         DIAGNOSTICS: "diagnostic_msgs/msg/DiagnosticArray", TF: "tf2_msgs/msg/TFMessage"}
    for leg in LEGS:
        t.update({leg_state_topic(leg): joint_state, command_topic(leg): joint_state,
                  phase_state_topic(leg): joint_state})
    t.update({modulation_topic(leg): joint_state for leg in modulated})
    return t


PUSH_TOPICS = {TRUNK_WRENCH: "geometry_msgs/msg/WrenchStamped", PUSH_APPLIED: "geometry_msgs/msg/WrenchStamped"}


def declared_topics() -> dict:
    """{topic: type} of everything the graph's nodes publish, the coordination and the push included: what a
    recorder records each topic as unless told otherwise."""
    return {**graph_topics(("FL", "FR")), **PUSH_TOPICS, ROBOT_DESCRIPTION: "std_msgs/msg/String",
            TF_STATIC: "tf2_msgs/msg/TFMessage"}

"""Topic names and the value layouts of the project's own messages (no rclpy).

The per-leg topics carry the quadruped_msgs types (src/quadruped_msgs/msg: LegState, LegCommand,
PhaseState, Modulation), each a std_msgs/Header (frame_id: frame_id()), the leg's name and numbers; everything else is
a standard type.
The nodes exchange the per-leg messages as CDR bytes (quadruped_runtime.codec.Record); the functions
here put a controller's numbers in each message's field order and check a command's values.
docs/interfaces.md is the reference for every topic.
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

# ---- what nodes agree on besides topics: node names, services, /diagnostics entries (each spelled here only)
SIMULATOR = "simulator"                       # the simulator node's name
SIMULATOR_PAUSE = f"/{SIMULATOR}/pause"       # std_srvs/SetBool (the node's ~/pause)
SIMULATOR_RESET = f"/{SIMULATOR}/reset"       # std_srvs/Trigger (the node's ~/reset)
RECORDER = "recorder"                         # the recorder node's name, and its /diagnostics entry
DIAG_LOCKSTEP = f"{SIMULATOR}: lock-step"     # the simulator's entry with its lock-step status and timing
NEWEST_NS = "newest_ns "                      # the recorder's key prefix: "newest_ns <topic>" -> its newest stamp


def diag_command(leg: str) -> str:
    """The simulator's /diagnostics entry for one leg's commands."""
    return f"{SIMULATOR}: {leg} command"


def diag_command_leg(name: str) -> str | None:
    """The leg of a simulator's command entry (diag_command), else None."""
    head, tail = f"{SIMULATOR}: ", " command"
    leg = name[len(head):-len(tail)] if name.startswith(head) and name.endswith(tail) else None
    return leg if leg in LEGS else None


# ---- joint command: one per leg, the PD law's setpoint and gains (Eq 4.12): quadruped_msgs/LegCommand
COMMAND_INTERFACES = ("position", "velocity", "stiffness", "damping", "effort")   # a JointCommand's fields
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


def command_names(leg: str) -> list[str]:
    """What each command value is, in the order of pack_command (ros2_control's ``<joint>/<interface>``)."""
    return [f"{leg}_{j}/{i}" for j in JOINTS for i in COMMAND_INTERFACES]


# ---- leg state: one per leg, what its controller reads: quadruped_msgs/LegState
def pack_leg_state(q, qd, tau, f_n) -> list[float]:
    """A LegState's values in field order: joint angles (rad), speeds (rad/s), torques (N m), f_n (N)."""
    return [float(v) for v in q] + [float(v) for v in qd] + [float(v) for v in tau] + [float(f_n)]


def unpack_leg_state(values) -> tuple[tuple[float, float, float], float]:
    """(joint angles, f_n) from a LegState's values in field order."""
    return (values[0], values[1], values[2]), values[9]


class CommandError(ValueError):
    """A joint command that must not reach the actuators."""


def check_leg(leg: str) -> str:
    if leg not in LEGS:
        raise ValueError(f"unknown leg {leg!r}: expected one of {', '.join(LEGS)}")
    return leg


def frame_id(msg_type: str, leg: str) -> str:
    """A per-leg message's header.frame_id: the leg's foot-sensor link where the message carries f_n (LegState,
    PhaseState), empty for the joint-space command and the modulation."""
    return f"{leg}_sensor" if msg_type in ("LegState", "PhaseState") else ""


def pack_command(q_hat, qd_hat, kp, kd, ff=(0.0, 0.0, 0.0)) -> list[float]:
    """A LegCommand's values in field order: per joint (hip, knee, ankle) position, velocity, K_P, K_D, effort."""
    out = []
    for j in range(3):
        out += [float(q_hat[j]), float(qd_hat[j]), float(kp[j]), float(kd[j]), float(ff[j])]
    return out


def command_of(leg: str, msg):
    """(q_hat, qd_hat, kp, kd, ff), each 3 floats, from a LegCommand message object; CommandError if bad."""
    if msg.leg != leg:
        raise CommandError(f"command for leg {msg.leg!r} on leg {leg}'s topic")
    return check_command(leg, [getattr(j, i) for j in msg.joints for i in COMMAND_INTERFACES])


def check_command(leg: str, values):
    """(q_hat, qd_hat, kp, kd, ff) from 15 values in the order of pack_command(); CommandError if
    a value is not finite or a gain or effort is out of range."""
    values = [float(v) for v in values]
    for k, v in enumerate(values):
        if not math.isfinite(v):
            raise CommandError(f"{command_names(leg)[k]} is {v}")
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


# ---- phase state: one per leg, published by its leg controller at every control period:
# quadruped_msgs/PhaseState, whose fields (after stamp and leg) are these controller outputs (Output above)
PHASE_STATE_FIELDS = ("stance", "touchdown", "liftoff", "phi", "omega", "f_n", "chi", "f_n_lo", "chi_hat",
                      "omega_hat", "phi_aep")
_FLAGS = ("stance", "touchdown", "liftoff")


def pack_phase_state(output) -> list:
    """A controller output's values in the PhaseState's field order."""
    return [bool(getattr(output, f)) for f in _FLAGS] + [float(getattr(output, f)) for f in PHASE_STATE_FIELDS[3:]]


# ---- modulation inputs of a leg controller (Eq 4.3, Sec 5.3): quadruped_msgs/Modulation; zero unless set
MODULATION_FIELDS = ("omega_mod", "chi_mod")

LEG_STATE_TYPE = "quadruped_msgs/msg/LegState"
COMMAND_TYPE = "quadruped_msgs/msg/LegCommand"
PHASE_STATE_TYPE = "quadruped_msgs/msg/PhaseState"
MODULATION_TYPE = "quadruped_msgs/msg/Modulation"


def graph_topics(modulated=()) -> dict:
    """{topic: type} the graph publishes (docs/interfaces.md); ``modulated``: the legs the
    coordination modulates, if it runs. A recorder is told these types (a topic published with
    another type as well is recorded as its own)."""
    t = {CLOCK: "rosgraph_msgs/msg/Clock", JOINT_STATES: "sensor_msgs/msg/JointState", ODOM: "nav_msgs/msg/Odometry",
         IMU: "sensor_msgs/msg/Imu", TRUNK_RPY: "geometry_msgs/msg/Vector3Stamped",
         DIAGNOSTICS: "diagnostic_msgs/msg/DiagnosticArray", TF: "tf2_msgs/msg/TFMessage"}
    for leg in LEGS:
        t.update({leg_state_topic(leg): LEG_STATE_TYPE, command_topic(leg): COMMAND_TYPE,
                  phase_state_topic(leg): PHASE_STATE_TYPE})
    t.update({modulation_topic(leg): MODULATION_TYPE for leg in modulated})
    return t


# what the simulator publishes once per stamp (the rest of the state beside the per-leg states, which the lock-step
# protocol re-sends while the world waits): never a stamp twice on these
ONCE_PER_STAMP = (ODOM, TF, JOINT_STATES, IMU, TRUNK_RPY, CLOCK)

PUSH_TOPICS = {TRUNK_WRENCH: "geometry_msgs/msg/WrenchStamped", PUSH_APPLIED: "geometry_msgs/msg/WrenchStamped"}


def declared_topics() -> dict:
    """{topic: type} of everything the graph's nodes publish, the coordination and the push included: what a
    recorder records each topic as unless told otherwise."""
    return {**graph_topics(("FL", "FR")), **PUSH_TOPICS, ROBOT_DESCRIPTION: "std_msgs/msg/String",
            TF_STATIC: "tf2_msgs/msg/TFMessage"}

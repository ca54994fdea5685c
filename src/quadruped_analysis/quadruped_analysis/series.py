"""The time series a trial produces, and the summary computed from them (no rclpy)."""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from quadruped_description.timebase import seconds
from . import gait_metrics
from quadruped_description import interface
from quadruped_description.interface import PHASE_STATE_FIELDS, leg_state_topic, phase_state_topic
from quadruped_description.model import CONTROL_PERIOD, GRAVITY, LEGS, TOTAL_MASS
from quadruped_description.frames import world_velocity
from quadruped_description.orientation import roll_pitch_yaw
from quadruped_runtime.stamps import to_ns


@dataclass
class Series:
    """One row per control period (sim time t)."""
    t: list = field(default_factory=list)
    stance: list = field(default_factory=list)     # 4 booleans HL, FL, HR, FR
    phi: list = field(default_factory=list)        # 4 oscillator phases
    f_n: list = field(default_factory=list)        # 4 foot forces (N)
    chi: list = field(default_factory=list)        # 4 thresholds in use (N)
    base: list = field(default_factory=list)       # x, y, z, roll, pitch, yaw, vx
    joints: list = field(default_factory=list)     # 12 joint angles
    ground: list = field(default_factory=list)     # ground height under the trunk (in-process runner only)
    power: list = field(default_factory=list)      # sum over joints of |torque x joint speed| (W; from /<LEG>/leg_state in a bag)
    push_applied_at: float | None = None           # sim s the push began (in-process runner; a bag has /push_applied)
    frozen: tuple | None = None                    # (leg, from s, to s) a controller was frozen (in-process runner)

    def arrays(self) -> dict:
        """The per-period rows as arrays."""
        return {k: np.asarray(v) for k, v in self.__dict__.items() if isinstance(v, list)}

    def summary(self, t_start: float = gait_metrics.STEADY_FROM) -> dict:
        """Gait metrics from t_start."""
        a = self.arrays()
        if len(a["t"]) == 0:
            raise ValueError("no samples recorded")
        out = gait_metrics.summarize(a["t"], a["stance"], a["base"][:, 3], a["base"][:, 0], a["base"][:, 2],
                                     pitch=a["base"][:, 4], t_start=t_start,
                                     ground_z=a["ground"] if len(a["ground"]) == len(a["t"]) else None)
        out["cost_of_transport"] = cost_of_transport(a, t_start) if not out["fell"] else None
        out["samples_missing"] = samples_missing(a["t"])
        return out


def samples_missing(t, period: float = CONTROL_PERIOD) -> int:
    """Control periods between the first and the last sample that have no sample (a bag that lost messages; free-
    running, a state some controller skipped): 0 for a complete series. Its metrics are computed over what is
    there."""
    if len(t) < 2:
        return 0
    steps = np.rint(np.diff(np.asarray(t, dtype=float)) / period).astype(int)
    return int(np.sum(np.maximum(steps - 1, 0)))


def leg_power(effort, velocity) -> float:
    """One leg's mechanical power: the sum over its joints of |torque x joint speed| (W)."""
    return sum(abs(e * w) for e, w in zip(effort, velocity))


def cost_of_transport(a: dict, t_start: float):
    """Mechanical cost of transport from t_start: the work of the joints, sum of |torque x joint speed| over
    the control periods, per weight (TOTAL_MASS g) and forward distance. None without power samples or
    progress."""
    if len(a["power"]) != len(a["t"]):
        return None
    m = a["t"] >= t_start
    if m.sum() < 2:
        return None
    dt = float(np.median(np.diff(a["t"][m])))
    distance = float(a["base"][m, 0][-1] - a["base"][m, 0][0])
    if distance <= 1e-3:
        return None
    return float(np.sum(a["power"][m]) * dt / (TOTAL_MASS * GRAVITY * distance))


class SeriesBuilder:
    """Assemble a Series from the graph's messages (live, or read back from a bag).

    Rows are keyed by stamp; a row is complete once the four phase states and /odom of that
    stamp have arrived (roll, pitch, yaw from its quaternion, as /trunk_rpy has them).
    Duplicates (a re-published state) replace.
    """
    LEGS = LEGS
    TOPICS = tuple(phase_state_topic(leg) for leg in LEGS) + (interface.ODOM,)
    POWER_TOPICS = tuple(leg_state_topic(leg) for leg in LEGS)   # optional: the joints' power, for a bag

    def __init__(self):
        self.rows: dict[int, dict] = {}

    def add(self, topic: str, msg):
        ns = to_ns(msg.header.stamp)
        row = self.rows.setdefault(ns, {})
        if topic == interface.ODOM:
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            lin = msg.twist.twist.linear                  # in base_link (REP-105): the forward speed in odom
            quat = (q.x, q.y, q.z, q.w)
            row["odom"] = (p.x, p.y, p.z, world_velocity(quat, (lin.x, lin.y, lin.z))[0])
            row["rpy"] = roll_pitch_yaw(quat)
        elif topic in self.POWER_TOPICS:
            row["power_" + LEGS[self.POWER_TOPICS.index(topic)]] = leg_power(tuple(msg.effort), tuple(msg.velocity))
        else:                                             # a phase state
            row[LEGS[self.TOPICS.index(topic)]] = {f: getattr(msg, f) for f in PHASE_STATE_FIELDS}

    def series(self) -> Series:
        s = Series()
        for ns in sorted(self.rows):
            row = self.rows[ns]
            if not all(k in row for k in self.LEGS + ("odom", "rpy")):
                continue
            x, y, z, vx = row["odom"]
            roll, pitch, yaw = row["rpy"]
            s.t.append(seconds(ns))
            s.stance.append([row[leg]["stance"] > 0.5 for leg in self.LEGS])
            s.phi.append([row[leg]["phi"] for leg in self.LEGS])
            s.f_n.append([row[leg]["f_n"] for leg in self.LEGS])
            s.chi.append([row[leg]["chi"] for leg in self.LEGS])
            s.base.append([x, y, z, roll, pitch, yaw, vx])
            power = [row.get("power_" + leg) for leg in self.LEGS]
            if None not in power:
                s.power.append(float(sum(power)))    # as the in-process runner sums: joint by joint, leg by leg
        if len(s.power) != len(s.t):
            s.power = []
        return s

"""The per-leg messages (quadruped_msgs): the value orders the nodes pack, and a command's validation."""
import math

import pytest
from quadruped_msgs.msg import LegCommand, LegState, Modulation, PhaseState
from rclpy.serialization import deserialize_message, serialize_message

from conftest import leg_command
from quadruped_description import interface
from quadruped_runtime.cdr import zero_padding
from quadruped_runtime.codec import Record

GOOD = interface.pack_command((0.5, 1.5, 1.5), (0, 0, 0), (40, 20, 10), (0.56, 0.4, 0.28))


def test_a_command_reads_back_per_joint():
    msg = leg_command("FL", None, GOOD)
    assert [j.stiffness for j in msg.joints] == [40, 20, 10]
    q, qd, kp, kd, ff = interface.command_of("FL", msg)
    assert q == [0.5, 1.5, 1.5] and kp == [40, 20, 10] and kd == [0.56, 0.4, 0.28] and ff == [0, 0, 0]


@pytest.mark.parametrize("mutate,match", [
    (lambda m: setattr(m, "leg", "HR"), "command for leg 'HR' on leg FL"),
    (lambda m: setattr(m.joints[0], "position", math.nan), "FL_hip/position is nan"),
    (lambda m: setattr(m.joints[0], "stiffness", math.inf), "FL_hip/stiffness is inf"),
    (lambda m: setattr(m.joints[0], "stiffness", 1e6), "stiffness = 1000000.0 outside"),
    (lambda m: setattr(m.joints[0], "damping", -1.0), "damping = -1.0 outside"),
    (lambda m: setattr(m.joints[2], "effort", 51.0), "FL_ankle/effort = 51.0 outside"),
])
def test_bad_commands_are_rejected_with_a_reason(mutate, match):
    msg = leg_command("FL", None, GOOD)
    mutate(msg)
    with pytest.raises(interface.CommandError, match=match):
        interface.command_of("FL", msg)


def test_the_packed_orders_are_the_messages_field_orders():
    """What the nodes pack (interface) lands in the fields the .msg files name (codec.Record)."""
    assert Record(PhaseState, "FL").fields == list(interface.PHASE_STATE_FIELDS)
    assert Record(Modulation, "FL").fields == list(interface.MODULATION_FIELDS)
    assert Record(LegCommand, "FL").fields == [f"joints[{j}].{i}" for j in range(3) for i in interface.COMMAND_INTERFACES]
    state = Record(LegState, "HL")
    m = deserialize_message(state.encode(5_000_000, interface.pack_leg_state((1, 2, 3), (4, 5, 6), (7, 8, 9), 10)),
                            LegState)
    assert (list(m.position), list(m.velocity), list(m.effort), m.foot_force) == ([1, 2, 3], [4, 5, 6], [7, 8, 9], 10)
    assert interface.unpack_leg_state(state.values_of(m)) == ((1, 2, 3), 10)


@pytest.mark.parametrize("msg_type", [LegState, LegCommand, PhaseState, Modulation])
def test_a_record_is_the_bytes_rclpy_and_fast_dds_carry(msg_type):
    """encode() writes what serialize_message writes (padding zeroed, as Fast DDS sends it); decode() reads
    rclpy's bytes back and refuses another leg's."""
    r = Record(msg_type, "HR")
    values = [k % 2 == 0 if f in ("stance", "touchdown", "liftoff") else 0.25 * k for k, f in enumerate(r.fields)]
    data = r.encode(12_345_678_901, values)
    msg = deserialize_message(data, msg_type)
    assert (msg.leg, msg.header.stamp.sec, msg.header.stamp.nanosec) == ("HR", 12, 345_678_901)
    assert r.values_of(msg) == values
    assert zero_padding(msg, serialize_message(msg)) == data
    assert r.decode(serialize_message(msg)) == (12_345_678_901, tuple(values))
    assert Record(msg_type, "FR").decode(data) is None and r.decode(data[:-1]) is None


def test_unknown_leg():
    with pytest.raises(ValueError, match="unknown leg 'XX'"):
        interface.check_leg("XX")

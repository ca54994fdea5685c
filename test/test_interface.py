"""The labelled joint-command layout and its validation."""
import math

import pytest

from quadruped_description import interface


def good():
    return interface.command_labels("FL"), interface.pack_command((0.5, 1.5, 1.5), (0, 0, 0), (40, 20, 10),
                                                                   (0.56, 0.4, 0.28))


def test_round_trip_and_reordering():
    labels, values = good()
    q, qd, kp, kd, ff = interface.unpack_command("FL", labels, values)
    assert q == [0.5, 1.5, 1.5] and kp == [40, 20, 10] and ff == [0, 0, 0]
    pairs = list(zip(labels, values))[::-1]
    assert interface.unpack_command("FL", [p[0] for p in pairs], [p[1] for p in pairs])[2] == [40, 20, 10]


@pytest.mark.parametrize("mutate,match", [
    (lambda l, v: (l, v[:-1]), "15 labels but 14 values"),
    (lambda l, v: (l[:-1], v[:-1]), "missing"),
    (lambda l, v: (l[:-1] + ["FL_toe/position"], v), "unknown"),
    (lambda l, v: ([x.replace("FL", "HR") for x in l], v), "command for leg HR on leg FL"),
    (lambda l, v: (l, [math.nan] + v[1:]), "FL_hip/position is nan"),
    (lambda l, v: (l, v[:2] + [math.inf] + v[3:]), "FL_hip/stiffness is inf"),
    (lambda l, v: (l, v[:2] + [1e6] + v[3:]), "stiffness = 1000000.0 outside"),
    (lambda l, v: (l, v[:3] + [-1.0] + v[4:]), "damping = -1.0 outside"),
])
def test_bad_commands_are_rejected_with_a_reason(mutate, match):
    labels, values = mutate(*good())
    with pytest.raises(interface.CommandError, match=match):
        interface.unpack_command("FL", labels, values)


def test_unknown_leg():
    with pytest.raises(ValueError, match="unknown leg 'XX'"):
        interface.check_leg("XX")

"""Trunk orientation helpers (quadruped_description.orientation): conventions and the IMU's specific force."""
import math

import numpy as np
import pytest

from quadruped_description.orientation import roll_pitch_yaw, rotate_inverse, specific_force

G = 9.81
ROLL_RIGHT_90 = (math.sin(math.pi / 4), 0.0, 0.0, math.cos(math.pi / 4))   # +90 deg about x
YAW_LEFT_90 = (0.0, 0.0, math.sin(math.pi / 4), math.cos(math.pi / 4))     # +90 deg about z


def test_roll_pitch_yaw_of_single_axis_rotations():
    assert roll_pitch_yaw(ROLL_RIGHT_90) == pytest.approx((math.pi / 2, 0, 0))
    assert roll_pitch_yaw(YAW_LEFT_90) == pytest.approx((0, 0, math.pi / 2))


def test_rotate_inverse_expresses_a_world_vector_in_the_trunk_frame():
    # the trunk yawed 90 deg left: the world x axis is the trunk's -y
    assert rotate_inverse(YAW_LEFT_90, (1.0, 0.0, 0.0)) == pytest.approx((0, -1, 0))
    assert rotate_inverse((0, 0, 0, 1), (1.0, 2.0, 3.0)) == pytest.approx((1, 2, 3))


def test_specific_force_at_rest_in_free_fall_and_rolled():
    assert specific_force((0, 0, 0, 1), (0, 0, 0), G) == pytest.approx((0, 0, G))
    assert np.allclose(specific_force((0, 0, 0, 1), (0, 0, -G), G), 0)
    # rolled 90 deg (right side down): world up is the trunk's +y
    assert specific_force(ROLL_RIGHT_90, (0, 0, 0), G) == pytest.approx((0, G, 0))
    # a forward acceleration of the level trunk reads forward
    assert specific_force((0, 0, 0, 1), (2.0, 0, 0), G) == pytest.approx((2.0, 0, G))

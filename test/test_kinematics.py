"""App. C.3 inverse kinematics against forward kinematics, and the URDF's joint convention."""
import math

import numpy as np
import pybullet as pb
import pytest

from quadruped_description import model
from quadruped_description.kinematics import forward, inverse


@pytest.mark.parametrize("rx", np.linspace(-0.08, 0.08, 9))
@pytest.mark.parametrize("ry", np.linspace(0.12, 0.22, 6))
def test_ik_round_trip(rx, ry):
    theta, _ = inverse((rx, ry), (0.0, 0.0))
    assert theta[1] == theta[2]                     # theta_knee = theta_ankle (App. C.3)
    x, y = forward(theta)
    assert x == pytest.approx(rx, abs=1e-12) and y == pytest.approx(ry, abs=1e-12)


@pytest.mark.parametrize("r,v", [((0.0, 0.18), (-0.3, 0.0)), ((0.05, 0.17), (0.2, -0.4)), ((-0.04, 0.19), (0.1, 0.3))])
def test_joint_speeds_are_the_derivative_of_the_angles(r, v):
    h = 1e-6
    _, thd = inverse(r, v)
    th0, _ = inverse((r[0] - v[0] * h, r[1] - v[1] * h), v)
    th1, _ = inverse((r[0] + v[0] * h, r[1] + v[1] * h), v)
    numeric = [(b - a) / (2 * h) for a, b in zip(th0, th1)]
    assert thd == pytest.approx(numeric, rel=1e-5, abs=1e-7)


@pytest.mark.parametrize("r,v", [((0.0, 0.18), (-0.3, 0.0)), ((0.05, 0.17), (0.2, -0.4)), ((-0.04, 0.19), (0.1, 0.3))])
def test_the_backward_knee_reaches_the_same_foot_point_bent_the_other_way(r, v):
    """model.knee=backward: the mirror image of C.35-C.44, the knee behind the hip-foot line (theta_2 > pi)."""
    (t1, t2, t3), _ = inverse(r, v)
    (b1, b2, b3), bd = inverse(r, v, knee="backward")
    assert b2 == b3 and b2 > math.pi > t2
    assert forward((b1, b2, b3)) == pytest.approx(r, abs=1e-12)
    mirrored, _ = inverse((-r[0], r[1]), v)
    assert (b1, b2) == pytest.approx((-mirrored[0], 2 * math.pi - mirrored[1]), abs=1e-12)
    h = 1e-6
    ahead, _ = inverse((r[0] + v[0] * h, r[1] + v[1] * h), v, knee="backward")
    assert bd == pytest.approx([(b - a) / h for a, b in zip((b1, b2, b3), ahead)], rel=1e-4, abs=1e-5)
    with pytest.raises(ValueError, match="knee 'sideways'"):
        inverse(r, v, knee="sideways")


def test_the_backward_knee_stands_within_its_joint_limits():
    """The URDF's knee and ankle limits follow the model's knee, and the App. D posture is inside them."""
    from quadruped_sim.world import World, WorldConfig

    w = World(WorldConfig(model={"knee": "backward"}))
    try:
        w.reset()
        for k in range(4):
            w.stand(k)
        for _ in range(500):                             # 1 s standing on Table 4.3's stance gains
            w.step()
        s = w.state()
        assert s.base_position[2] > 0.17                 # hips at H^ above the sphere centres, less the sag
        for k in range(4):
            knee = pb.getJointInfo(w.robot, w.joint_index[3 * k + 1], physicsClientId=w.client)
            assert (knee[8], knee[9]) == pytest.approx((math.pi, 2 * math.pi))
            assert math.pi < s.position[3 * k + 1] < 2 * math.pi and s.position[3 * k] < 0   # thigh points back
        assert sum(s.foot_force) == pytest.approx(model.TOTAL_MASS * model.GRAVITY, rel=0.02)
    finally:
        w.close()
    with pytest.raises(ValueError, match="model choice knee"):
        model.urdf(knee="sideways")


def test_out_of_reach_is_an_error():
    with pytest.raises(ValueError, match="out of the leg's reach"):
        inverse((0.0, 0.30), (0.0, 0.0))


def test_urdf_file_is_the_generated_model():
    import quadruped_description
    import os
    pkg = os.path.dirname(os.path.dirname(quadruped_description.__file__))
    for candidate in (os.path.join(pkg, "urdf", "quadruped.urdf"),
                      os.path.join(os.path.dirname(__file__), "..", "ros2_ws", "src", "quadruped_description",
                                   "urdf", "quadruped.urdf")):
        if os.path.exists(candidate):
            with open(candidate) as f:
                assert f.read() == model.urdf()
            return
    pytest.fail("urdf/quadruped.urdf not found")


def test_urdf_joint_angles_are_the_thesis_angles():
    """PyBullet's foot-sensor position, in the hip frame, equals forward(theta) for random poses."""
    from quadruped_sim.world import World

    w = World()
    try:
        rng = np.random.default_rng(0)
        for _ in range(5):
            q = np.concatenate([[rng.uniform(-0.6, 0.9), rng.uniform(0.6, 2.6), rng.uniform(0.6, 2.6)]
                                for _ in range(4)])
            for i, j in enumerate(w.joint_index):
                pb.resetJointState(w.robot, j, q[i], physicsClientId=w.client)
            pb.resetBasePositionAndOrientation(w.robot, (model.COM_X, 0, 1), (0, 0, 0, 1), physicsClientId=w.client)
            for k, leg in enumerate(model.LEGS):
                hip = np.array(model.hip_position(leg)) + (0, 0, 1)
                tip = np.array(pb.getLinkState(w.robot, w.sensor_index[k], physicsClientId=w.client)[4])
                x, y = forward(q[3 * k:3 * k + 3])
                assert tip[0] - hip[0] == pytest.approx(x, abs=1e-6)
                assert hip[2] - tip[2] == pytest.approx(y, abs=1e-6)      # y points down
                assert tip[1] == pytest.approx(hip[1], abs=1e-6)          # sagittal plane
    finally:
        w.close()


def test_model_masses_match_table_4_2():
    assert model.TOTAL_MASS == pytest.approx(4.65)
    assert model.COM_X == pytest.approx(0.023)
    assert math.isclose(model.HIP_WIDTH, 0.12)

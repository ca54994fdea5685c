"""REP-105 frames and the links' transforms against PyBullet's own link frames."""
import math

import numpy as np
import pybullet as pb
import pytest

from quadruped_description import frames, model
from quadruped_description.orientation import rotate, rotate_inverse
from quadruped_sim.world import World


def _compose(p1, q1, p2, q2):
    p = tuple(a + b for a, b in zip(p1, rotate(q1, p2)))
    x1, y1, z1, w1 = q1
    x2, y2, z2, w2 = q2
    return p, (w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2, w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
               w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2, w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2)


def test_link_transforms_from_the_joint_angles_are_pybullets_link_frames():
    w = World()
    try:
        q = [0.3, 2.0, 1.9, -0.2, 2.4, 2.2, 0.1, 1.5, 1.6, 0.0, 2.8, 2.0]
        for i, j in enumerate(w.joint_index):
            pb.resetJointState(w.robot, j, q[i], 0.0, physicsClientId=w.client)
        pb.resetBasePositionAndOrientation(w.robot, (0.1, 0.2, 0.3), pb.getQuaternionFromEuler((0.1, -0.2, 0.3)),
                                           physicsClientId=w.client)
        com, orn = pb.getBasePositionAndOrientation(w.robot, physicsClientId=w.client)
        poses = {frames.BASE: (frames.base_link_position(com, orn), orn)}
        tfs = frames.joint_transforms(q)
        assert len(tfs) == 16 and all(abs(np.linalg.norm(r) - 1) < 1e-12 for _, _, _, r in tfs)
        for parent, child, t, r in tfs:
            poses[child] = _compose(*poses[parent], t, r)
        for k in range(pb.getNumJoints(w.robot, physicsClientId=w.client)):
            link = pb.getJointInfo(w.robot, k, physicsClientId=w.client)[12].decode()
            ls = pb.getLinkState(w.robot, k, computeForwardKinematics=True, physicsClientId=w.client)
            p, r = poses[link]
            assert np.allclose(ls[4], p, atol=1e-6), link                       # the URDF link frame
            assert min(np.abs(np.subtract(ls[5], r)).max(), np.abs(np.add(ls[5], r)).max()) < 1e-6, link
    finally:
        w.close()


def test_base_link_twist_is_in_base_link_and_world_velocity_undoes_it():
    q = (math.sin(0.2), 0.0, 0.0, math.cos(0.2))           # rolled 0.4 rad
    v, w = (0.3, 0.1, -0.05), (0.0, 0.0, 0.0)
    lin, ang = frames.base_link_twist(q, v, w)
    assert lin == pytest.approx(rotate_inverse(q, v)) and ang == pytest.approx((0, 0, 0))
    assert frames.world_velocity(q, lin) == pytest.approx(v)
    # spinning about z, the origin (behind the centre of mass) moves sideways
    lin, _ = frames.base_link_twist((0, 0, 0, 1), (0, 0, 0), (0, 0, 1.0))
    assert lin == pytest.approx((0.0, -model.COM_X, 0.0))

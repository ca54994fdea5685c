"""The robot standing still: each foot's load and each hip's height, rigid or with soft joints (no rclpy).

``python -m quadruped_sim.standing`` prints the static stance of both joint models beside what App. E.2's joint
springs predict (docs/deviations.md, "Soft joints"); test_joints.py asserts it.
"""
from __future__ import annotations

import pybullet as pb

from quadruped_description.model import LEGS

from .world import World, WorldConfig


def standing(seconds: float = 2.0, **config) -> dict:
    """Stand in the App. D posture with Table 4.3's stance gains for ``seconds`` (WorldConfig ``config``): each
    foot's load f_n (N) and each hip's height (m), order model.LEGS."""
    w = World(WorldConfig(**config))
    try:
        for leg in range(len(LEGS)):
            w.stand(leg)
        for _ in range(round(seconds / w.config.control_period)):
            w.step()
        links = {pb.getJointInfo(w.robot, i, physicsClientId=w.client)[12].decode(): i
                 for i in range(pb.getNumJoints(w.robot, physicsClientId=w.client))}
        hips = [pb.getLinkState(w.robot, links[f"{leg}_thigh"], physicsClientId=w.client)[4][2] for leg in LEGS]
        return {"f_n": [float(f) for f in w.state().foot_force], "hip_z": hips}
    finally:
        w.close()


if __name__ == "__main__":
    rigid = standing(joints="rigid")
    for n in (3, 4):
        soft = standing(joints="erp_cfm", joints_in_series=n)
        for i, leg in enumerate(LEGS):
            print(f"{leg}: f_n {rigid['f_n'][i]:.2f} N rigid, {soft['f_n'][i]:.2f} N soft (n {n}); the hip "
                  f"{1e3 * (rigid['hip_z'][i] - soft['hip_z'][i]):.3f} mm lower, springs predict "
                  f"{1e3 * soft['f_n'][i] * n / 3e4:.3f} mm")

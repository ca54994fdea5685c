"""App. E.2's soft joints (quadruped_sim/joints.py): the series law, and a static stance that sags as the
springs predict."""
import pybullet as pb
import pytest

from quadruped_description import model
from quadruped_sim.joints import foot_contact, series
from quadruped_sim.params import validate, world_config
from quadruped_sim.world import World, WorldConfig

from test_world import stand


def test_series_of_equal_time_constants_is_one_kelvin_voigt_element():
    assert series((3e4, 2e3), (3e4, 2e3)) == pytest.approx((1.5e4, 1e3))
    k, d = series((3e4, 2e3), *[(3e4, 2e3)] * 3)
    assert (k, d) == pytest.approx((7.5e3, 500.0)) and d / k == pytest.approx(2e3 / 3e4)


def test_rigid_joints_leave_the_contact_as_app_e2_gives_it():
    assert foot_contact(WorldConfig()) == (3e4, 2e3)
    assert foot_contact(WorldConfig(joints="erp_cfm", joints_in_series=4)) == pytest.approx((6e3, 400.0))


def hip_heights(w):
    """World z (m) of each leg's hip joint (its thigh's link frame)."""
    thighs = {pb.getJointInfo(w.robot, i, physicsClientId=w.client)[12].decode(): i
              for i in range(pb.getNumJoints(w.robot, physicsClientId=w.client))}
    return [pb.getLinkState(w.robot, thighs[f"{leg}_thigh"], physicsClientId=w.client)[4][2] for leg in model.LEGS]


@pytest.mark.parametrize("n", [3, 4])
def test_a_static_stance_sags_by_each_feet_load_over_the_joint_springs(n):
    """Standing on four feet, each hip of the soft-jointed robot stands lower than the rigid one's by its foot's
    load times n / k_j (n rows of k_j = 3e4 N/m in its load path); the load split itself is unchanged."""
    worlds = [World(WorldConfig()), World(world_config(validate({"joints": "erp_cfm", "joints_in_series": n})))]
    try:
        states = [stand(w, 2.0) for w in worlds]
        (rigid, soft), (f_rigid, f_soft) = [hip_heights(w) for w in worlds], [s.foot_force for s in states]
    finally:
        for w in worlds:
            w.close()
    assert f_soft == pytest.approx(f_rigid, rel=0.01)
    for leg in range(4):
        predicted = f_soft[leg] * n / 3e4                                  # about 1 mm (hind) to 1.8 mm (fore)
        assert rigid[leg] - soft[leg] == pytest.approx(predicted, rel=0.05), model.LEGS[leg]


def test_a_bad_joint_model_is_refused_by_name():
    with pytest.raises(ValueError, match="joints = 'ode'"):
        validate({"joints": "ode"})
    with pytest.raises(ValueError, match="joints_in_series"):
        validate({"joints_in_series": 5})
    with pytest.raises(ValueError, match="joints 'ode'"):
        World(WorldConfig(joints="ode"))

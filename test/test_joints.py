"""App. E.2's soft joints (quadruped_sim/joints.py): the series law, and a static stance that sags as the
springs predict."""
import pytest

from quadruped_description import model
from quadruped_sim.joints import foot_contact, series
from quadruped_sim.standing import standing
from quadruped_sim.params import validate
from quadruped_sim.world import World, WorldConfig


def test_series_of_equal_time_constants_is_one_kelvin_voigt_element():
    assert series((3e4, 2e3), (3e4, 2e3)) == pytest.approx((1.5e4, 1e3))
    k, d = series((3e4, 2e3), *[(3e4, 2e3)] * 3)
    assert (k, d) == pytest.approx((7.5e3, 500.0)) and d / k == pytest.approx(2e3 / 3e4)


def test_rigid_joints_leave_the_contact_as_app_e2_gives_it():
    assert foot_contact(WorldConfig(joints="rigid")) == (3e4, 2e3)
    assert foot_contact(WorldConfig(joints="erp_cfm", joints_in_series=4)) == pytest.approx((6e3, 400.0))


@pytest.mark.parametrize("n", [3, 4])
def test_a_static_stance_sags_by_each_feet_load_over_the_joint_springs(n):
    """Standing on four feet, each hip of the soft-jointed robot stands lower than the rigid one's by its foot's
    load times n / k_j (n rows of k_j = 3e4 N/m in its load path); the load split itself is unchanged."""
    rigid, soft = standing(joints="rigid"), standing(joints="erp_cfm", joints_in_series=n)
    assert soft["f_n"] == pytest.approx(rigid["f_n"], rel=0.01)
    assert sum(soft["f_n"]) == pytest.approx(model.TOTAL_MASS * model.GRAVITY, rel=0.01)
    for leg in range(4):
        predicted = soft["f_n"][leg] * n / 3e4                            # about 0.9 mm (hind) to 1.8 mm (fore)
        assert rigid["hip_z"][leg] - soft["hip_z"][leg] == pytest.approx(predicted, rel=0.05), model.LEGS[leg]


def test_a_bad_joint_model_is_refused_by_name():
    with pytest.raises(ValueError, match="joints = 'ode'"):
        validate({"joints": "ode"})
    with pytest.raises(ValueError, match="joints_in_series"):
        validate({"joints_in_series": 5})
    with pytest.raises(ValueError, match="joints 'ode'"):
        World(WorldConfig(joints="ode"))

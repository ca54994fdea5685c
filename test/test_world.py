"""Physics of the simulator core: collapse, standing load, determinism, pushes (App. D, E)."""
import numpy as np
import pytest

from quadruped_description import model
from quadruped_description.kinematics import inverse
from quadruped_description.orientation import roll_pitch_yaw, specific_force
from quadruped_sim.world import World, WorldConfig

STAND, _ = inverse((0.0, 0.18), (0.0, 0.0))


@pytest.fixture
def world():
    w = World()
    yield w
    w.close()


def stand(w, seconds):
    for leg in range(4):
        w.set_command(leg, STAND, (0, 0, 0), model.STANCE_KP, model.STANCE_KD)
    for _ in range(int(seconds / 0.002)):
        w.step()
    return w.state()


def test_zero_gains_collapse_and_come_to_rest(world):
    z0 = world.state().base_position[2]
    for _ in range(1500):                      # 3 s, gains zero (the reset state)
        world.step()
    s = world.state()
    assert s.base_position[2] < z0 - 0.08      # the trunk has dropped
    assert np.linalg.norm(s.base_linear_velocity) < 0.02 and np.abs(s.velocity).max() < 0.2


def test_standing_feet_carry_the_weight_within_2_percent(world):
    s = stand(world, 1.0)
    weight = model.TOTAL_MASS * model.GRAVITY
    assert s.foot_force.sum() == pytest.approx(weight, rel=0.02)
    assert (s.foot_force > 0).all()
    # the centre of mass is 40 % from the front: the forelegs carry more
    assert s.foot_force[1] > s.foot_force[0] and s.foot_force[3] > s.foot_force[2]


def test_trunk_acceleration_in_the_first_fall_then_at_rest(world):
    world.step()                                  # gains zero: the trunk starts falling
    a = world.state().base_linear_acceleration
    assert a[2] == pytest.approx(-model.GRAVITY, abs=0.5)    # nearly free fall in the first period
    s = stand(world, 1.0)                         # then stands: an accelerometer reads +g up
    assert np.allclose(specific_force(s.base_orientation, s.base_linear_acceleration, model.GRAVITY),
                       (0, 0, model.GRAVITY), atol=0.2)


def test_same_commands_give_bit_identical_states():
    runs = []
    rng = np.random.default_rng(1)
    seq = [STAND + rng.normal(0, 0.05, 3) for _ in range(300)]
    for _ in range(2):
        w = World()
        try:
            out = []
            for q in seq:
                for leg in range(4):
                    w.set_command(leg, q, (0, 0, 0), model.STANCE_KP, model.STANCE_KD)
                w.step()
                s = w.state()
                out.append(np.r_[s.position, s.velocity, s.foot_force, s.base_position])
            runs.append(np.array(out))
        finally:
            w.close()
    assert np.array_equal(runs[0], runs[1])


def test_push_to_the_left_moves_the_trunk_left(world):
    stand(world, 0.5)
    y0 = world.state().base_position[1]
    world.push((0.0, 20.0, 0.0), 0.1)
    s = stand(world, 0.3)
    assert s.base_position[1] > y0 + 0.002
    roll = roll_pitch_yaw(s.base_orientation)[0]
    assert abs(roll) < 0.5


def test_torque_limit_is_applied():
    w = World(WorldConfig(torque_limit=1.0))
    try:
        for leg in range(4):
            w.set_command(leg, (1.5, 2.5, 2.5), (0, 0, 0), (1000, 1000, 1000), (0, 0, 0))
        w.step()
        assert np.abs(w.state().effort).max() <= 1.0
    finally:
        w.close()


def test_bad_timing_is_refused():
    with pytest.raises(ValueError, match="whole multiple"):
        WorldConfig(physics_step=0.0007, control_period=0.002).substeps


def test_f_n_along_the_sensor_axis_is_the_load_times_the_cosine_of_the_foot_tilt():
    """foot_force 'axis' (a candidate: Webots' "force" TouchSensor, |f| cos alpha): standing in App. D's posture the
    foot, parallel to the thigh, is tilted by theta_1 from the vertical, so each sphere reads its load x cos theta_1
    (friction is nil when standing still); 'normal' and 'total' read the load itself."""
    import math
    reads = {}
    for mode in ("normal", "total", "axis"):
        w = World(WorldConfig(foot_force=mode))
        try:
            w.reset()
            for k in range(4):
                w.stand(k)
            for _ in range(500):
                w.step()
            reads[mode] = w.foot_forces()
        finally:
            w.close()
    (theta_1, _, _), _ = inverse((0.0, 0.18), (0.0, 0.0))
    assert reads["total"] == pytest.approx(reads["normal"], rel=1e-3)
    assert reads["axis"] == pytest.approx(reads["normal"] * math.cos(theta_1), rel=0.02)

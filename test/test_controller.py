"""Oscillator, transitions, gains, start-up and parameters of the leg controller (Sec 4.4, App. D)."""
import math

import pytest

from leg_controller import transitions
from leg_controller.controller import LegController
from leg_controller.gains import stance_gains
from leg_controller.oscillator import Oscillator, nominal_omega, phi_aep
from leg_controller.params import DEFAULTS, validate
from quadruped_runtime.param_files import load as load_files


def load(paths):
    """The thesis controller's parameter files, as its nodes read them."""
    return load_files(paths, validate, "leg_controller")

THETA0 = (0.589, 1.5675, 1.5675)   # App. D pose


def test_nominal_values_eq_4_1_4_2():
    assert nominal_omega(0.15, 0.75) == pytest.approx(2 * math.pi * 0.25 / 0.15)
    assert phi_aep(0.75) == pytest.approx(math.pi / 2)


def test_swing_phase_is_held_at_aep_and_reset_on_transitions():
    o = Oscillator(0.15, 0.75, stance=False, phi=0.0)
    for _ in range(1000):
        o.advance(0.002)
    assert o.phi == pytest.approx(o.phi_aep) and o.phi_dot == 0.0      # Eq 4.3 hold
    o.start_stance()
    assert o.stance and o.phi == o.phi_aep
    for _ in range(1000):
        o.advance(0.002, omega_mod=100.0)                              # omega_mod ignored in stance (Eq 4.7)
    assert o.phi == pytest.approx(2 * math.pi) and o.phi_dot == 0.0
    o.start_swing()
    assert not o.stance and o.phi == 0.0


def test_omega_mod_speeds_up_swing():
    a, b = Oscillator(0.15, 0.75, False, 0.0), Oscillator(0.15, 0.75, False, 0.0)
    a.advance(0.01)
    b.advance(0.01, omega_mod=b.omega_hat)
    assert b.phi == pytest.approx(2 * a.phi)


def test_transition_conditions_sec_4_4_3():
    pa = math.pi / 2
    assert not transitions.touchdown(5.0, 0.4 * pa, pa)                # too early in swing
    assert not transitions.touchdown(0.0, 0.9 * pa, pa)                # no contact
    assert transitions.touchdown(0.1, 0.6 * pa, pa)
    assert not transitions.load_exit(5.0, pa + math.pi / 2 - 0.01, pa, 10.0)   # too early in stance
    assert not transitions.load_exit(12.0, 5.0, pa, 10.0)              # still loaded
    assert transitions.load_exit(9.0, 5.0, pa, 10.0)
    assert transitions.phase_exit(4.5, 4.4) and not transitions.phase_exit(4.3, 4.4)


def test_gain_scaling_eq_4_17_4_18():
    kp, kd = stance_gains((40, 20, 10), (0.56, 0.40, 0.28), 4.0)
    assert kp == (40, 80, 40) and kd == pytest.approx((0.56, 0.80, 0.56))


def test_app_d_start_right_legs_swing_left_legs_stand():
    right = LegController({**DEFAULTS, "leg": "FR"})
    left = LegController({**DEFAULTS, "leg": "HL"})
    assert not right.osc.stance and right.osc.phi == 0.0
    assert right.startup_omega_mod == pytest.approx(right.osc.omega_hat)
    assert left.osc.stance and left.osc.phi == pytest.approx(math.pi)
    o = right.step(0.002, THETA0, 11.0)
    assert o.kp == (20.0, 10.0, 5.0)                                   # swing gains
    assert left.step(0.002, THETA0, 11.0).kp == (40.0, 20.0, 10.0)     # stance gains


def test_first_swing_is_half_as_long_then_nominal():
    c = LegController({**DEFAULTS, "leg": "FR"})
    steps = 0
    while c.osc.phi < c.osc.phi_aep:
        c.step(0.002, THETA0, 0.0)
        steps += 1
    assert steps * 0.002 == pytest.approx(0.15 / 2, abs=0.0021)        # App. D
    c.step(0.002, THETA0, 5.0)                                         # touchdown
    assert c.osc.stance and c.startup_omega_mod == 0.0


def test_lift_off_and_touch_down_events_carry_the_force():
    c = LegController({**DEFAULTS, "leg": "HL"})
    events = []
    for _ in range(400):
        o = c.step(0.002, THETA0, 3.0)
        if o.liftoff:
            events.append(("lo", o.f_n_lo))
    assert events and events[0] == ("lo", 3.0)


def test_parameters_are_validated_with_the_name():
    with pytest.raises(ValueError, match="beta"):
        validate({"beta": 1.0})
    with pytest.raises(ValueError, match="T_sw"):
        validate({"T_sw": 0.0})
    with pytest.raises(ValueError, match="leg"):
        validate({"leg": "XX"})
    with pytest.raises(ValueError, match="unknown parameter 'betta'"):
        validate({"betta": 0.7})
    with pytest.raises(ValueError, match="kp_stance"):
        validate({"kp_stance": [1.0, 2.0]})


def test_update_validates_before_changing_anything():
    c = LegController({**DEFAULTS, "leg": "HL"})
    with pytest.raises(ValueError):
        c.update({"chi": 12.0, "beta": 2.0})
    assert c.p.chi == 10.0
    c.update({"chi": 12.0, "beta": 0.7})
    assert c.p.chi == 12.0 and c.p.beta == 0.75                  # timing waits for the next transition


def test_config_files_name_the_file_and_key(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    betaa: 0.7\n")
    with pytest.raises(ValueError, match=r"bad\.yaml.*'betaa'"):
        load([str(bad)])
    broken = tmp_path / "broken.yaml"
    broken.write_text("/**: [unclosed\n")
    with pytest.raises(ValueError, match=r"broken\.yaml: malformed YAML"):
        load([str(broken)])


def test_reference_config_is_table_4_3():
    import os
    cfg = load([os.path.join(os.path.dirname(__file__), "..", "config", "ref.yaml")])
    assert cfg["FL"]["dy_aep"] == 0.01 and cfg["HL"]["dy_aep"] == 0.0
    for leg in cfg.values():
        assert leg["T_sw"] == 0.15 and leg["beta"] == 0.75 and leg["chi"] == 10.0
        assert leg["kp_stance"] == [40, 20, 10] and leg["kd_swing"] == [0.40, 0.28, 0.20]


@pytest.mark.parametrize("steps", [30, 60, 120, 170])
def test_take_over_is_bumpless(steps):
    """A second controller taking over from the first's phase state and last command continues
    with nearly the same commands. Criterion: setpoint within 1 degree and 1 rad/s of what the old
    controller would have sent (measured: <= 0.013 rad, <= 0.6 rad/s, late in swing where the rest
    of the swing is a re-fitted cycloid; a 1 degree step at swing gains is a 0.17 N m torque step)."""
    a = LegController({**DEFAULTS, "leg": "HL"})
    theta = THETA0
    outs = []
    for k in range(steps):
        f_n = 15.0 if k < 100 else 0.0        # loaded, then unloaded: lift-off and swing
        outs.append(a.step(0.002, theta, f_n))
    last = outs[-1]
    b = LegController({**DEFAULTS, "leg": "HL"})
    b.take_over(last.stance, last.phi, last.q_hat, last.qd_hat, last.f_n_lo)
    f_n = 15.0 if steps < 100 else 0.0
    na, nb = a.step(0.002, theta, f_n), b.step(0.002, theta, f_n)
    assert na.stance == nb.stance
    assert max(abs(x - y) for x, y in zip(na.q_hat, nb.q_hat)) < math.radians(1.0)
    assert max(abs(x - y) for x, y in zip(na.qd_hat, nb.qd_hat)) < 1.0     # rad/s


def test_parameters_are_a_frozen_typed_set():
    from dataclasses import FrozenInstanceError

    from leg_controller.params import LegParams
    p = LegParams.of({"leg": "FL", "kp_swing": [1.0, 2.0, 3.0]})
    assert p.leg == "FL" and p.T_sw == 0.15 and p.kp_swing == (1.0, 2.0, 3.0)
    with pytest.raises(FrozenInstanceError):
        p.chi = 12.0
    q = p.with_changes({"chi": 12.0})
    assert (p.chi, q.chi) == (10.0, 12.0) and q.as_dict()["kp_swing"] == [1.0, 2.0, 3.0]
    with pytest.raises(ValueError, match=r"leg controller parameters: beta"):
        p.with_changes({"beta": 2.0})
    assert LegParams.of(q.as_dict()) == q                        # as_dict is what ROS and YAML take back

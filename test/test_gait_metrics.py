"""Gait metrics on synthetic signals with known answers (Sec 4.5.1, Eq 4.13-4.16)."""
import math

import numpy as np
import pytest

from quadruped_analysis import gait_metrics as gm

DT = 0.002


def synthetic(T=0.4, beta=0.7, gamma=0.22, dur=10.0):
    """Stance flags of a walk: HL touches down at k T, FL gamma T later, right legs half a cycle later."""
    t = np.arange(0, dur, DT)
    offsets = {"HL": 0.0, "FL": gamma, "HR": 0.5, "FR": 0.5 + gamma}
    stance = np.stack([((t / T - offsets[leg]) % 1.0) < beta for leg in gm.LEGS], axis=1)
    return t, stance


def test_cycle_beta_gamma_recovered():
    t, st = synthetic()
    s = gm.summarize(t, st, roll=0.05 * np.sin(2 * np.pi * t / 0.4), x=0.2 * t, z=0.19 + 0 * t, t_start=1.0)
    assert s["T_tot_s"] == pytest.approx(0.4, abs=DT)
    for leg in gm.LEGS:
        assert s["beta"][leg] == pytest.approx(0.7, abs=0.01)
    assert s["gamma"] == pytest.approx(0.22, abs=0.01)
    assert s["speed_mps"] == pytest.approx(0.2, rel=1e-6)
    assert s["walk"] and not s["fell"]


def test_negative_gamma_when_the_foreleg_leads():
    t, st = synthetic(gamma=-0.1)
    assert gm.phase_difference(t, st[:, 0], st[:, 1]).mean() == pytest.approx(-0.1, abs=0.01)


def test_roll_amplitude_and_regularity():
    t = np.arange(0, 10, DT)
    roll = 0.05 * np.sin(2 * np.pi * t / 0.4)
    _, th = gm.roll_extrema(t, roll)
    Theta, sigma, I_r = gm.regularity(th)
    assert Theta == pytest.approx(0.05, rel=1e-3)
    assert sigma < 1e-3 and I_r > 6
    # alternate extrema of 0.04 and 0.06: sigma = 0.2, I_r = -ln 0.2
    amp = np.where((t // 0.2) % 2 == 0, 0.04, 0.06)
    _, th = gm.roll_extrema(t, amp * np.sin(2 * np.pi * t / 0.4))
    Theta, sigma, I_r = gm.regularity(th)
    assert Theta == pytest.approx(0.05, rel=1e-2) and sigma == pytest.approx(0.2, rel=2e-2)
    assert I_r == pytest.approx(-math.log(0.2), rel=2e-2)


def test_fall_detector():
    z = np.r_[np.full(100, 0.19), np.full(10, 0.05)]
    assert gm.fell(z, np.zeros(110), np.zeros(110)) == (True, 100)
    assert gm.fell(np.full(10, 0.19), np.r_[np.zeros(5), np.full(5, 1.0)], np.zeros(10)) == (True, 5)
    assert gm.fell(np.full(10, 0.19), np.zeros(10), np.zeros(10)) == (False, -1)


def test_fall_direction_is_the_larger_tilt_at_the_fall():
    from quadruped_analysis.gait_metrics import fall_direction, summarize
    assert fall_direction(0.1, 0.9) == "forward" and fall_direction(0.1, -0.9) == "backward"   # pitch > 0: nose down
    assert fall_direction(0.9, 0.2) == "right" and fall_direction(-0.9, 0.2) == "left"       # roll > 0: left side up
    assert fall_direction(0.02, 0.05) == "down"
    t = np.arange(0.0, 4.0, 0.01)
    pitch = np.where(t > 3.0, 1.0, 0.0)                    # nose down past MAX_TILT at 3 s
    s = summarize(t, np.ones((len(t), 4)), np.zeros_like(t), t, np.full_like(t, 0.18), pitch=pitch, t_start=0.5)
    assert s["fell"] and s["fall_direction"] == "forward" and abs(s["fall_time_s"] - 3.01) < 1e-9
    ok = summarize(t, np.ones((len(t), 4)), np.zeros_like(t), t, np.full_like(t, 0.18), t_start=0.5)
    assert not ok["fell"] and ok["fall_direction"] is None

"""Assertions for controller tests (no rclpy): walking, not falling, rates, message contents."""
from __future__ import annotations

import math

from quadruped_analysis import gait_metrics
from quadruped_description.timebase import seconds


def walks(series, t_start: float = gait_metrics.STEADY_FROM, min_regularity: float = 1.8) -> dict:
    """Assert the series is a walk from ``t_start`` on (Sec 4.5.1: no fall, gamma in the walk band,
    I_r above Fig 4.7's threshold); returns the gait summary."""
    s = series.summary(t_start=t_start)
    assert not s["fell"], f"the robot fell at t = {s['fall_time_s']} s"
    lo, hi = gait_metrics.WALK_BAND
    assert lo <= s["gamma"] <= hi, f"not a walk: gamma = {s['gamma']:.3f}, outside [{lo}, {hi}]"
    assert s["regularity_index"] >= min_regularity, f"irregular: I_r = {s['regularity_index']:.2f}"
    return s


def not_fallen(run):
    """Assert the robot did not fall: ``run`` is a Series, or a lockstep_sim (which follows /odom
    itself, so it works with controllers that publish no phase states)."""
    if hasattr(run, "fell"):
        assert not run.fell(), "the robot fell"
        return
    s = run.summary(t_start=0.0)
    assert not s["fell"], f"the robot fell at t = {s['fall_time_s']} s"


def rate(stamps_ns, hz: float, rel: float = 0.05):
    """Assert messages with these header stamps (ns of sim time) came at ``hz`` (within ``rel``)."""
    stamps = sorted(stamps_ns)
    assert len(stamps) >= 3, f"only {len(stamps)} messages"
    got = (len(stamps) - 1) / (seconds(stamps[-1] - stamps[0]))
    assert abs(got - hz) <= rel * hz, f"published at {got:.2f} Hz, expected {hz} Hz"


def message_matches(msg, abs_tol: float = 1e-9, **fields):
    """Assert ``msg.<field>`` equals each given value (numbers within ``abs_tol``; dotted names via __)."""
    for name, want in fields.items():
        value = msg
        for part in name.split("__"):
            value = getattr(value, part)
        if isinstance(want, float):
            assert math.isclose(value, want, abs_tol=abs_tol), f"{name} = {value}, expected {want}"
        else:
            assert value == want, f"{name} = {value!r}, expected {want!r}"

"""The free-running pace (quadruped_sim.pace): no bunching after a late tick; the adaptive R."""
import pytest

from quadruped_sim.pace import Pacer

H = 0.002


def test_a_late_tick_is_not_followed_by_early_ones():
    p = Pacer(H, 1.0, adaptive=False)
    p.start(0.0)
    p.ticked(0.0)
    assert p.wait(0.0) == pytest.approx(H)
    p.ticked(0.0021)                     # a little late: the schedule keeps its phase
    assert p.due == pytest.approx(2 * H)
    p.ticked(0.010)                      # 3 periods late: the next one is a full period later, not at once
    assert p.due == pytest.approx(0.012)


def test_a_fixed_pace_never_changes():
    p = Pacer(H, 0.5, adaptive=False)
    for _ in range(1000):
        assert p.counted(4, 0) is None
    assert p.r == 0.5 and p.reason.startswith("fixed")
    p.ticked(0.0)
    p.ticked(p.due)
    assert p.due == pytest.approx(2 * H / 0.5)


def test_the_adaptive_pace_falls_while_commands_are_late_and_rises_back_when_they_are_not():
    p = Pacer(H, 1.0, adaptive=True, window=50, hold=10, start=1.0)
    for _ in range(50):
        p.counted(4, 2)                  # half the commands late for one window
    assert p.r == pytest.approx(0.5) and "late" in p.reason
    for _ in range(50 * 10):             # ten windows all on time: one raise
        p.counted(4, 4)
    assert p.r == pytest.approx(0.525)
    for _ in range(50):                  # the raise fails: back down, and the next raise waits twice as long
        p.counted(4, 3)
    assert p.r == pytest.approx(0.525 * 0.75)
    assert p.lowerings == 2              # counted for summary.json: the late share was answered
    r = p.r
    for _ in range(50 * 19):
        p.counted(4, 4)
    assert p.r == r
    p_r = [p.counted(4, 4) for _ in range(50)]
    assert p.r == pytest.approx(r * 1.05) and sum(x is not None for x in p_r) == 1


def test_the_adaptive_pace_never_exceeds_its_ceiling():
    p = Pacer(H, 0.8, adaptive=True, window=10, hold=1)
    for _ in range(10_000):
        p.counted(4, 4)
    assert p.r == 0.8 and "ceiling" in p.reason


def test_the_adaptive_pace_starts_low_doubles_and_steps_back_at_the_first_late_window():
    p = Pacer(H, 1.0, adaptive=True, window=10)
    assert p.r == pytest.approx(0.125)
    for _ in range(20):
        p.counted(4, 4)
    assert p.r == pytest.approx(0.5)
    for _ in range(10):
        p.counted(4, 3)                  # late at 0.5: back to 0.25, which kept up
    assert p.r == pytest.approx(0.25) and "back to" in p.reason
    for _ in range(10):
        p.counted(4, 4)                  # from now on, raises are by 5 % after `hold` windows
    assert p.r == pytest.approx(0.25)


def test_a_world_that_steps_slower_than_asked_sets_the_pace_it_achieves():
    p = Pacer(H, 1.0, adaptive=True, window=10, start=1.0)
    t = 0.0
    for _ in range(25):                  # every command on time, but a period takes 4 ms of wall time
        p.counted(4, 4)
        p.ticked(t)
        t += 2 * H
    assert p.r == pytest.approx(0.5) and "cannot step faster" in p.reason

"""The free-running pace (quadruped_sim.pace): no bunching after a late tick; the adaptive R."""
import math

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


def test_a_tick_that_squeezes_no_one_makes_up_its_lateness_half_a_period_apart():
    """catch_up (this process answers the states itself): up to 5 periods of lateness keep the schedule's phase,
    the next ticks at least half a period apart until it is met; more is dropped, as without it."""
    p = Pacer(H, 1.0, adaptive=False)
    p.start(0.0)
    p.ticked(0.0, catch_up=True)
    p.ticked(0.010, catch_up=True)       # 4 periods late (due at 0.002)
    ticks = [0.010]
    while p.due - ticks[-1] < H - 1e-9:  # half a period apart while behind the schedule
        ticks.append(p.due)
        p.ticked(p.due, catch_up=True)
    assert ticks == pytest.approx([0.010 + k * H / 2 for k in range(9)])
    assert p.due == pytest.approx(0.020)  # period 10's due time, as if no tick had been late
    p.ticked(0.020 + 5.5 * H, catch_up=True)   # 5.5 periods late: lost, as without catch_up
    assert p.due == pytest.approx(0.020 + 6.5 * H)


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
    assert p.r == pytest.approx(0.5) and "late" in p.reason and p.late_at == 1.0
    for _ in range(50 * 10):             # ten windows all on time: raised by 25 %, toward where it came late
        p.counted(4, 4)
    assert p.r == pytest.approx(0.625)
    for _ in range(50 * 20):             # ... never past 0.95 of it
        p.counted(4, 4)
    assert p.r == pytest.approx(0.95)
    for _ in range(50 * 10):             # from there a probe of 5 %
        p.counted(4, 4)
    assert p.r == pytest.approx(0.9975) and "trying" in p.reason
    for _ in range(50):                  # the probe fails: down, and the next probe waits twice as long
        p.counted(4, 3)
    assert p.r == pytest.approx(0.9975 * 0.75) and p.late_at == pytest.approx(0.9975)
    assert p.lowerings == 2              # counted for summary.json: the late share was answered
    for _ in range(50 * 40):             # back to 0.95 of the new limit
        p.counted(4, 4)
    assert p.r == pytest.approx(0.95 * 0.9975)
    r = p.r
    for _ in range(50 * 19):
        p.counted(4, 4)
    assert p.r == r
    p_r = [p.counted(4, 4) for _ in range(50)]
    assert p.r == pytest.approx(min(1.0, r * 1.05)) and sum(x is not None for x in p_r) == 1


def test_a_passing_slowdown_lowers_the_pace_for_a_while_never_for_good():
    """Two windows with late commands at R = 1, then every command on time: R is back at 1 within 40 windows
    (the defaults: raises of 25 % after 5 good windows)."""
    p = Pacer(H, 1.0, adaptive=True, window=50, start=1.0)
    for _ in range(2 * 50):
        p.counted(4, 3)
    low = p.r
    assert low < 0.6
    windows = 0
    while p.r < 1.0 and windows < 100:
        for _ in range(50):
            p.counted(4, 4)
        windows += 1
    assert p.r == 1.0 and windows <= 40, (low, windows)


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
        p.counted(4, 4)                  # from now on, raises are by 25 % after `hold` windows
    assert p.r == pytest.approx(0.25)


def test_a_world_that_steps_slower_than_asked_keeps_the_pace_asked_and_reports_what_it_achieves():
    """Every command on time, but a period takes 4 ms of wall time (the process cannot step faster): R stays 1
    (lowering it to what a window achieved ratcheted it down, a window at a time), the reason says so."""
    p = Pacer(H, 1.0, adaptive=True, window=10, start=1.0)
    t = 0.0
    for _ in range(250):
        p.counted(4, 4)
        p.ticked(t)
        t += 2 * H
    assert p.r == 1.0 and p.achieved == pytest.approx(0.5)
    assert "cannot step faster" in p.reason and "0.5" in p.reason


def test_a_world_a_little_slower_than_asked_does_not_ratchet_the_pace_down():
    """Each window achieves 0.86 of what it asks (a tick's wake-up latency), every command on time: R stays at
    its ceiling for 200 windows."""
    p = Pacer(H, 1.0, adaptive=True, window=50)
    t = 0.0
    for _ in range(200 * 50):
        p.counted(4, 4)
        p.ticked(t)
        t += H / (0.86 * p.r)
    assert p.r == 1.0 and p.achieved == pytest.approx(0.86, rel=0.01)


def test_a_late_burst_the_recent_windows_absorb_does_not_lower_the_pace():
    """A window with 5 of its 200 commands late after four good ones (a machine that holds R with 99.4 % on time
    has such bursts): R stays; windows that keep coming late lower it."""
    p = Pacer(H, 1.0, adaptive=True, window=50, start=1.0)
    for _ in range(4 * 50):
        p.counted(4, 4)
    for k in range(50):
        p.counted(4, 3 if k < 5 else 4)           # 97.5 % on time, 99.5 % over the last five windows
    assert p.r == 1.0 and p.lowerings == 0
    for _ in range(3 * 50):
        p.counted(4, 3)                           # late for good: lowered
    assert p.r < 1.0 and p.lowerings >= 1


def test_one_stalled_leg_is_not_the_machines_speed():
    """A controller stopped for a while (its commands late, the three others on time) leaves R where it is."""
    p = Pacer(H, 1.0, adaptive=True, window=50, start=0.8)
    p._slow_start = False
    for _ in range(200):
        p.counted(4, 3, late={"FL"})
    assert p.r >= 0.8 and p.lowerings == 0
    for _ in range(50):                  # two legs late: that is the pace
        p.counted(4, 2, late={"FL", "HR"})
    assert p.r < 0.8 and p.lowerings == 1


def test_a_limit_that_passes_stops_holding_the_pace_down():
    """The machine keeps up only below R = 0.5 for 20 s (a burst of load), then at any R: the pace stays near 0.5
    meanwhile, probing above it and failing, then comes back to its ceiling (its limits forgotten)."""
    p = Pacer(H, 1.0, adaptive=True, window=50, start=1.0, forget=20.0)
    p._slow_start = False
    now, highest_meanwhile = 0.0, 0.0
    while now < 60.0:
        late = p.r > 0.5 and now < 20.0
        p.counted(4, 0 if late else 4, late={"FL", "FR", "HL", "HR"} if late else ())
        p.ticked(now)
        now += H / p.r
        if 5.0 < now < 20.0:
            highest_meanwhile = max(highest_meanwhile, p.r)
    assert 0.4 < highest_meanwhile <= 0.5 * 1.25 + 1e-9
    assert p.r == 1.0 and p.late_at is None


def test_a_window_at_a_low_pace_ends_within_its_wall_time():
    p = Pacer(H, 1.0, adaptive=True, window=50, start=0.02, window_wall=0.5)
    p._slow_start = False
    now, periods = 0.0, 0
    while p.achieved is None:
        p.counted(4, 4)
        p.ticked(now)
        now += H / p.r                   # 0.1 s a period at R = 0.02: 50 periods would take 5 s
        periods += 1
    assert periods <= 7 and now <= 0.8


def test_the_steady_real_time_factor_leaves_the_start_up_out():
    """realtime_factor_steady counts only what comes after mark_steady (the slow start's end); the whole run's
    factor keeps the start-up."""
    from quadruped_sim.timing import PeriodStats
    t = PeriodStats(("HL",))
    t.running(True, 0.0)
    for _ in range(100):                     # start-up: 0.2 s of sim time in 1.6 wall s (R 0.125)
        t.stepped(2_000_000)
    assert math.isnan(t.realtime_factor_steady(1.6))
    t.mark_steady(1.6)
    for _ in range(1000):                    # then 2 s of sim time in 2.5 wall s (R 0.8)
        t.stepped(2_000_000)
    t.mark_steady(3.0)                       # a second mark changes nothing
    assert t.realtime_factor_steady(4.1) == pytest.approx(0.8)
    assert t.realtime_factor(4.1) == pytest.approx(2.2 / 4.1)
    assert t.summary(4.1)["realtime_factor_steady"] == pytest.approx(0.8)


def test_the_pace_says_when_its_slow_start_is_over():
    p = Pacer(0.002, 1.0, adaptive=True)
    assert p.starting
    assert not Pacer(0.002, 1.0, adaptive=False).starting


def test_the_timing_ring_keeps_the_last_values_in_memory_allocated_once():
    from quadruped_sim.timing import Ring
    r = Ring(3)
    assert len(r) == 0 and r.values().tolist() == []
    for x in (1.0, 2.0):
        r.append(x)
    assert r.values().tolist() == [1.0, 2.0]
    buffer = r._a
    for x in (3.0, 4.0, 5.0):
        r.append(x)
    assert len(r) == 3 and r.values().tolist() == [3.0, 4.0, 5.0] and r._a is buffer

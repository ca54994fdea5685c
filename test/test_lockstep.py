"""The lock-step protocol's two halves (quadruped_runtime.lockstep), without rclpy."""
from quadruped_runtime.lockstep import Action, Answerer, Stepper, Verdict

H = 2_000_000
LEGS = ("HL", "FL", "HR", "FR")


def test_the_world_steps_once_every_active_leg_answered_the_current_state():
    s = Stepper(LEGS, LEGS)
    for leg in LEGS[:3]:
        assert s.command(leg, 0, 0).verdict is Verdict.ACCEPTED
        assert not s.ready(0)
    r = s.command("FR", 0, 0)
    assert r.verdict is Verdict.ACCEPTED and r.registered
    assert s.ready(0) and not s.ready(H)         # answered 0, not the next state
    assert not s.command("FR", H, H).registered  # registered once


def test_nothing_steps_before_the_legs_waited_for_have_registered():
    s = Stepper(LEGS, ("HL", "FL"))
    s.command("HL", 0, 0)
    assert not s.started() and not s.ready(0) and s.late(0) == []
    s.command("FL", 0, 0)
    assert s.ready(0)


def test_stale_and_future_stamps_are_refused_but_a_stale_one_registers():
    s = Stepper(LEGS, ())
    assert s.command("HL", H, 0).verdict is Verdict.FUTURE and "HL" not in s.registered
    r = s.command("HL", 0, H)
    assert r.verdict is Verdict.STALE and r.registered and s.answered["HL"] == -1
    assert s.command("HL", 0, H, lockstep=False).verdict is Verdict.ACCEPTED     # free-running: any past state


def test_a_lost_leg_is_stepped_without_and_waited_for_again_when_it_answers():
    s = Stepper(LEGS, LEGS)
    for leg in LEGS:
        s.command(leg, 0, 0)
    for leg in ("HL", "FL", "HR"):
        s.command(leg, H, H)
    assert s.late(H) == ["FR"] and not s.ready(H)
    s.lose(["FR"])
    assert s.ready(H) and s.late(H) == []
    r = s.command("FR", 2 * H, 2 * H)
    assert r.back and "FR" not in s.lost and not s.ready(2 * H)


def test_reset_forgets_the_answers():
    s = Stepper(LEGS, ("HL",))
    s.command("HL", 0, 0)
    s.reset()
    assert not s.ready(0)


def test_a_leg_answers_each_state_once_with_the_time_since_the_last():
    a = Answerer(H)
    d = a.decide(0, True)
    assert d.action is Action.ANSWER and d.dt == H / 1e9 and not d.reset     # first: one period
    assert a.decide(0, True).action is Action.RESEND                          # re-published
    assert a.decide(3 * H, True).dt == 3 * H / 1e9
    d = a.decide(0, True)                                                     # time went back
    assert d.action is Action.ANSWER and d.reset and d.dt == H / 1e9


def test_inactive_it_keeps_the_clock_and_answers_nothing():
    a = Answerer(H)
    assert a.decide(0, False).action is Action.SKIP
    assert a.decide(H, True).dt == H / 1e9


def test_with_coordination_it_waits_for_the_previous_periods_modulation():
    a = Answerer(H, wait_for_modulation=True)
    assert a.decide(0, True, wall_now=0.0).action is Action.ANSWER            # the first needs none
    assert a.decide(H, True, wall_now=1.0).action is Action.WAIT              # modulation of 0 missing
    assert not a.modulation_overdue(1.4, 0.5) and a.modulation_overdue(1.6, 0.5)
    assert a.on_modulation(0)                                                  # the first one
    assert a.decide(H, True, wall_now=2.0).action is Action.ANSWER
    assert a.decide(2 * H, True).action is Action.WAIT
    a.modulation_stopped()                                                     # coordination gone
    assert a.decide(2 * H, True).action is Action.ANSWER


def test_take_over_answers_a_state_nobody_answered_one_period_on():
    a = Answerer(H)
    a.decide(4 * H, False)
    a.take_over(4 * H, answered_by_other=False)
    d = a.decide(4 * H, True)
    assert d.action is Action.ANSWER and d.dt == H / 1e9
    b = Answerer(H)
    b.decide(4 * H, False)
    b.take_over(4 * H, answered_by_other=True)
    assert b.decide(4 * H, True).action is Action.RESEND                       # wait for the next state


def test_after_a_long_gap_a_leg_steps_at_most_the_limit():
    from quadruped_runtime.lockstep import MAX_STEP_PERIODS
    a = Answerer(H)
    a.decide(0, True)
    assert a.decide(3 * H, True).dt == 3 * H / 1e9                          # short gaps are real time steps
    assert a.decide(500 * H, True).dt == MAX_STEP_PERIODS * H / 1e9         # a frozen controller resumes
    b = Answerer(H, max_step_ns=None)                                        # the first round's rule
    b.decide(0, True)
    assert b.decide(500 * H, True).dt == 500 * H / 1e9

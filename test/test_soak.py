"""quadruped soak's schedule and verdict (quadruped_bench.soak), on synthetic runs; CI runs the real one (.ci/run)."""
from pathlib import Path

import pytest

from quadruped_bench import soak
from quadruped_bench.soak import FAULTS, Soak, summarize, verdict


def test_the_schedule_gives_every_kind_once_first_and_is_seeded():
    a, b = Soak(Path("x"), 300, 20, seed=1), Soak(Path("x"), 300, 20, seed=1)
    plan = a.schedule()
    assert plan == b.schedule() and len(plan) == 14 and set(plan[:len(soak.DEFAULT_KINDS)]) == set(soak.DEFAULT_KINDS)
    assert set(soak.DEFAULT_KINDS) == set(FAULTS)          # the topple too: CI's soak exercises the reset
    assert Soak(Path("x"), 300, 20, seed=2).schedule() != plan


def test_the_verdict_names_what_must_not_happen(tmp_path):
    s = Soak(tmp_path, 100, 20)
    s.faults = [(20.0, "push", "2 N"), (40.0, "bad_commands", "3 s")]
    s.falls = [(25.0, 3.0, s.faults[0], None), (45.0, 9.0, s.faults[1], None)]          # after a push: allowed; after bad commands: not
    s.deaths = [(50.0, "recorder", -9)]
    s.samples = [(t, {"simulator (1)": 120.0 + (60.0 if t >= 90 else 0.0)}, 99.0, 1.0) for t in (0, 60, 90)]
    s.samples += [(t, {"recorder (2)": 40.0 + t - 70}, 99.0, 1.0) for t in (70, 90)]   # started late: start-up only
    s.refused = {}
    report = summarize(s, {}, interrupted=False)
    assert [f["allowed"] for f in report["falls"]] == [True, False]
    failures = verdict(report, max_growth_mb=50.0)
    assert any("recorder exited with code -9" in f for f in failures)
    assert any("a fall at 45.0 s after" in f for f in failures)
    assert any("simulator (1): resident memory grew 60.0 MB" in f for f in failures)
    assert any("none refused from /soak_attacker" in f for f in failures)
    assert not any("push" in f for f in failures) and not any("recorder (2)" in f for f in failures)
    assert "recorder (2)" not in report["memory"]          # no minute of its own yet: no growth measured


def test_a_fall_soon_after_its_fault_in_sim_time_is_allowed_however_slow_the_machine(tmp_path):
    s = Soak(tmp_path, 100, 20)
    s.faults = [(20.0, "swap", "switched"), (60.0, "push", "2 N")]
    s.falls = [(41.4, 9.0, s.faults[0], 1.8),       # 21.4 wall s but 1.8 sim s after the swap (R 0.085): allowed
               (90.0, 14.0, s.faults[1], 4.0)]      # 30 wall s and 4 sim s after the push: not
    s.samples, s.refused = [(0.0, {}, 99.0, 1.0)], {}
    report = summarize(s, {}, interrupted=False)
    assert [(f["allowed"], f["sim_s_after_it"]) for f in report["falls"]] == [(True, 1.8), (False, 4.0)]


def test_a_fault_that_could_not_be_made_is_named_by_the_verdict(tmp_path):
    s = Soak(tmp_path, 100, 20)
    s.faults = [(20.0, "push", "2 N"), (40.1, "swap", soak.FAILED + "RuntimeError: tegotae_controller_FL: the call timed out")]
    s.samples, s.refused = [(0.0, {}, 99.0, 1.0)], {}
    failures = verdict(summarize(s, {}, interrupted=False), max_growth_mb=50.0)
    assert failures == ["the swap at 40.1 s was not made: RuntimeError: tegotae_controller_FL: the call timed out"]


def test_memory_that_fills_to_a_bound_is_told_from_a_leak_by_its_second_half(tmp_path):
    s = Soak(tmp_path, 3600, 30)
    ts = range(0, 3601, 60)
    # "filled": +12 MB between minutes 2 and 10, then flat; "leak": +12 MB/h throughout
    s.samples = [(t, {"filled (1)": 120.0 + min(12.0, max(0.0, (t - 120) / 40)), "leak (2)": 80.0 + t / 300},
                  99.0, 1.0) for t in ts]
    s.refused = {}
    report = summarize(s, {}, interrupted=False)
    filled, leak = report["memory"]["filled (1)"], report["memory"]["leak (2)"]
    assert filled["MB_per_hour"] == pytest.approx(12.2, abs=0.1) and filled["second_half_MB_per_hour"] == 0.0
    assert leak["MB_per_hour"] == leak["second_half_MB_per_hour"] == 12.0
    assert report["memory_samples"]["leak (2)"][:2] == [[0, 80.0], [60, 80.2]]


def test_the_verdict_wants_one_fall_after_a_topple_and_the_walk_going_on_after_the_reset(tmp_path):
    s = Soak(tmp_path, 100, 20)
    s.faults = [(20.0, "topple", "200 N"), (40.0, "push", "2 N"), (60.0, "topple", "200 N")]
    s.falls = [(21.0, 4.0, s.faults[0], None),                             # the topple's own fall: wanted
               (41.0, 8.0, s.faults[1], None), (52.0, 0.2, s.faults[1], None)]   # fell again after the reset
    s.samples, s.refused = [(0.0, {}, 99.0, 1.0)], {}
    failures = verdict(summarize(s, {}, interrupted=False), max_growth_mb=50.0)
    assert [f for f in failures if "walk did not go on" in f] == [
        "2 falls after (40.0, 'push', '2 N') with no fault between: the walk did not go on after the reset"]
    assert [f for f in failures if "topple" in f] == [
        "the topple at 60.0 s did not make it fall: the reset was not exercised"]


def test_every_fault_kind_has_its_fault_and_an_unknown_kind_is_refused(tmp_path):
    assert all(callable(getattr(soak._Run, kind, None)) for kind in soak.FAULTS)
    with pytest.raises(ValueError, match="'sleep'.*choose from kill_leg"):
        soak.Soak(tmp_path, 60, 30, kinds=("push", "sleep"))


def test_the_figure_draws_falls_with_the_sim_time_since_their_fault(tmp_path):
    s = Soak(tmp_path, 100, 20)
    s.faults = [(20.0, "swap", "switched")]
    s.falls = [(25.0, 3.0, s.faults[0], 1.0)]
    s.samples = [(float(t), {"simulator (1)": 120.0 + t / 100}, 99.0, 0.5) for t in range(0, 100, 5)]
    soak.plot(s, tmp_path / "soak.png")
    assert (tmp_path / "soak.png").stat().st_size > 0

"""Real time: free-running trials, the actuation-delay model, the lock-step real-time cap."""
import json

import numpy as np
import pytest

from quadruped_sim.timing import DelayedCommands, PeriodStats
from quadruped_runners import inprocess
from quadruped_runners.spec import build
from quadruped_runners.bringup import run_composed
from quadruped_trials.cli import main as cli
from quadruped_runners.runs import timing_from_bag

H = 2_000_000


# ------------------------------------------------------------------------- the pure parts
def test_a_command_acts_the_delay_after_its_state_and_a_first_one_at_once():
    d = DelayedCommands(("HL",), delay_ns=H)
    assert not d.add("HL", 0, "c0", now_ns=0)
    assert d.due(0) == ({"HL": "c0"}, {"HL"})           # the first acts at once
    assert not d.add("HL", H, "c1", now_ns=H)
    assert d.due(H) == ({}, {"HL"})                     # c0 is still the one due; c1 one period after its state
    assert d.due(2 * H) == ({"HL": "c1"}, {"HL"})
    assert d.due(3 * H) == ({}, set())                  # c2 has not come: c1 holds, not on time
    assert d.add("HL", 2 * H, "c2", now_ns=4 * H)       # arrives after its period began: late
    d.add("HL", 3 * H, "c3", now_ns=4 * H)
    assert d.due(4 * H) == ({"HL": "c3"}, {"HL"})       # the newest due wins; c2 never acts


def test_period_stats_count_on_time_late_and_missing():
    s = PeriodStats(("HL", "FR"))
    s.running(True, 0.0)
    for k in range(4):
        s.published(k * H, wall=k * 0.002)
        s.stepped(H)
    s.answered("HL", 0, wall=0.0005)
    s.answered("HL", H, wall=0.0052, late=True)
    s.period({"HL", "FR"}, on_time={"HL"})
    s.period({"HL", "FR"}, on_time=set())
    t = s.summary(wall=0.008)
    assert t["realtime_factor_achieved"] == pytest.approx(1.0)
    assert t["leg_periods"] == 4 and t["on_time_pct"] == 25.0 and t["late_pct"] == 25.0 and t["missing_pct"] == 50.0
    assert t["answer_latency_p50_ms"] == pytest.approx((0.5 + 3.2) / 2)


# --------------------------------------------------------------------------- the graph
def test_free_running_that_keeps_up_is_the_inprocess_runner_with_the_delay(graph):
    """The free-running simulator node with four leg-controller nodes, its ticks given by hand once
    every leg has answered (a graph that keeps up): the trajectory is the in-process runner's with
    actuation_delay 1, bit for bit, and not lock-step's."""
    from rclpy.parameter import Parameter

    from leg_controller.leg_controller_node import LegControllerNode
    from quadruped_description import frames, model
    from quadruped_sim.simulator_node import Simulator

    n = 300
    spec = build("ref", duration=(n - 1) * 0.002)
    legs = spec.legs
    sim = graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free"), Parameter("start_paused", value=True),
                                                    Parameter("realtime_factor", value=1e-6),
                                                    Parameter("pace", value="fixed")])  # no tick of its own
    for leg in model.LEGS:
        graph.add(LegControllerNode, leg=leg, parameter_overrides=[
            Parameter(k, value=v) for k, v in legs[leg].items() if k != "leg"])
    base = []
    graph.spin_until(lambda: all(sim.stepper.answered[leg] == 0 for leg in model.LEGS), 30, "the first answers")
    sim.paused = False        # (the bring-up's resume, without its timing bookkeeping)
    for _ in range(n):
        now = sim.world.time_ns
        graph.spin_until(lambda: all(sim.stepper.answered[leg] == now for leg in model.LEGS), 10, "every answer")
        st = sim.world.state()
        base.append(frames.base_link_position(st.base_position, st.base_orientation))   # as the Series has it
        sim._free_period()
    t = sim.timing.summary(0.0)
    assert t["on_time_pct"] == 100.0 and t["leg_periods"] == 4 * n
    free = build("ref", ["sim.mode=free", "sim.actuation_delay=1"], duration=spec.duration)
    delayed = inprocess.simulate(free).arrays()["base"][:, :3]
    lockstep = inprocess.simulate(spec).arrays()["base"][:, :3]
    assert np.array_equal(np.array(base), delayed)
    assert not np.array_equal(delayed, lockstep)


@pytest.mark.graph
def test_free_running_trial_walks_and_reports_its_timing(tmp_path, capsys):
    """`quadruped trial --mode free` with its defaults (processes, the adaptive pace up to R = 1): whatever
    the machine's speed, the pace settles where the commands come on time, so the robot walks; summary.json
    holds the achieved real-time factor, the pace and why, the answer latency and the on-time/late/missing
    shares. (How fast the graph can go is `quadruped bench`'s question, not this test's.)"""
    assert cli(["trial", "--out", str(tmp_path), "--mode", "free", "--duration", "6",
                "--layout", "roles", "--no-video"]) == 0
    s = json.loads((tmp_path / "summary.json").read_text())
    t = s["timing"]
    for k in ("realtime_factor_achieved", "answer_latency_p50_ms", "answer_latency_p99_ms", "late_pct",
              "missing_pct", "on_time_pct", "realtime_factor_pace"):
        assert k in t and t[k] == t[k], k                     # present and not NaN
    assert t["pace"].startswith("adaptive")
    assert not s["fell"] and s["walk"]
    # On time, or the pace answered the late commands: a shared machine can slow down mid-trial (CI saw
    # 98.85 % with R lowered from 0.080 to 0.068), and each window that comes short costs its late
    # commands before R is lowered; what must hold is that R was lowered and the user was told.
    out = capsys.readouterr().out
    if t["on_time_pct"] < 99.0:
        assert t["pace_lowerings"] >= 1, t
        assert "WARNING" in out
    assert t["on_time_pct"] >= 90.0, t
    assert 0 < t["realtime_factor_achieved"] <= 1.02 and 0 < t["realtime_factor_pace"] <= 1.0
    assert t["on_time_pct"] + t["late_pct"] + t["missing_pct"] == pytest.approx(100.0, abs=1e-3)  # each rounded to 6 digits (/diagnostics)
    assert s["cpu_ms_per_period"]["simulator"] > 0
    assert "answer latency" in out and "pace: R" in out


@pytest.mark.graph
def test_lockstep_with_a_realtime_cap_never_runs_ahead_of_the_wall_clock(tmp_path):
    spec = build("ref", {"sim.realtime_factor": 0.5}, duration=1.0)
    r = run_composed(spec, tmp_path)
    assert r.wall >= 1.0 / 0.5 * 0.97                        # 1 s of sim took at least ~2 s of wall
    rtf = timing_from_bag(r.bag)["realtime_factor_achieved"]
    assert 0 < rtf <= 0.51                                    # never ahead (how close to 0.5: quadruped bench)
    local = inprocess.simulate(build("ref", duration=1.0)).arrays()   # and it is still lock-step, bit for bit
    graph = r.series.arrays()
    common, gi, li = np.intersect1d(graph["t"], local["t"], return_indices=True)
    assert len(common) > 490 and np.array_equal(graph["base"][gi], local["base"][li])

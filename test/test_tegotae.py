"""The Tegotae controller: its rule, its target, the take-over mapping, the node on the thesis node's
interfaces, mixed --controller configurations, and the gait classification it is judged by."""
import math

import numpy as np
import pytest
from rclpy.parameter import Parameter

from quadruped_analysis import gait_metrics as gm
from quadruped_description.kinematics import forward
from quadruped_runners.spec import build, legs_for, parse_controllers
from quadruped_runtime.controllers import make_core
from tegotae_controller import phase
from tegotae_controller.controller import TegotaeController, phase_from
from tegotae_controller.target import foot_target


def test_the_rule_slows_a_loaded_leg_late_in_stance_and_speeds_it_early():
    late, early = 1.9 * math.pi, 1.1 * math.pi
    assert phase.phase_rate(15.7, 3.0, 0.0, late) == 15.7                   # unloaded: omega
    assert phase.phase_rate(15.7, 3.0, 10.0, late) < 15.7 < phase.phase_rate(15.7, 3.0, 10.0, early)
    assert phase.phase_rate(15.7, 3.0, 10.0, late) == pytest.approx(15.7 - 30.0 * math.cos(late))
    assert phase.advance(2 * math.pi - 0.01, 10.0, 0.002) == pytest.approx(0.01, abs=1e-12)


def test_the_target_lifts_in_swing_presses_in_stance_and_sweeps_back():
    (x0, y0), _ = foot_target(0.0, 0.0, 0.1, 0.18, 0.02, 0.005)
    (x1, y1), (vx, vy) = foot_target(0.5 * math.pi, 10.0, 0.1, 0.18, 0.02, 0.005)
    (x2, _), _ = foot_target(math.pi, 0.0, 0.1, 0.18, 0.02, 0.005)
    (x3, y3), (vx3, _) = foot_target(1.5 * math.pi, 10.0, 0.1, 0.18, 0.02, 0.005)
    assert (x0, x2) == pytest.approx((-0.05, 0.05)) and y0 == pytest.approx(0.18)
    assert y1 == pytest.approx(0.16) and vx == pytest.approx(0.5) and vy == pytest.approx(0.0, abs=1e-12)
    assert y3 == pytest.approx(0.185) and vx3 == pytest.approx(-0.5)     # stance: pushed down, moving back
    # the velocity is the derivative of the position along phi
    (xa, ya), _ = foot_target(0.7, 0.0, 0.1, 0.18, 0.02, 0.0)
    (xb, yb), (vxb, vyb) = foot_target(0.7 + 1e-6, 1.0, 0.1, 0.18, 0.02, 0.0)
    assert ((xb - xa) / 1e-6, (yb - ya) / 1e-6) == pytest.approx((vxb, vyb), rel=1e-4)


def test_take_over_keeps_the_phase_fraction_and_the_foot_where_it_was():
    assert phase_from(False, 0.5 * math.pi / 2, math.pi / 2) == pytest.approx(0.5 * math.pi)       # half the swing
    assert phase_from(True, math.pi / 2 + 0.75 * 1.5 * math.pi, math.pi / 2) == pytest.approx(1.75 * math.pi)
    c = TegotaeController({"leg": "FL"})
    q = (0.3, 2.2, 2.2)
    c.take_over(True, 4.0, q, (0.0, 0.0, 0.0), 3.0, phi_aep=math.pi / 2)
    o = c.step(0.002, q, 12.0)
    assert math.dist(forward(o.q_hat), forward(q)) < 2e-3            # bumpless: from the last command
    assert o.stance and o.phi_aep == math.pi and o.chi == 0.0
    # and back: the thesis controller maps the Tegotae phase by the same fractions
    from leg_controller.controller import LegController
    t = LegController(legs_for()["FL"])
    t.take_over(True, 1.75 * math.pi, o.q_hat, o.qd_hat, 3.0, phi_aep=math.pi)
    assert t.osc.phi == pytest.approx(math.pi / 2 + 0.75 * 1.5 * math.pi)


def test_touchdown_and_liftoff_flags_follow_the_half_cycles():
    c = TegotaeController({"leg": "HR", "sigma": 0.0, "omega": 15.7})
    flags = [(o.touchdown, o.liftoff) for o in (c.step(0.002, (0.3, 2.2, 2.2), 0.0) for _ in range(210))]
    tds = [k for k, (td, _) in enumerate(flags) if td]
    los = [k for k, (_, lo) in enumerate(flags) if lo]
    assert tds == [100] and los == [200]        # omega 15.7 rad/s: pi in 100.06 periods of 2 ms


def test_mixed_controllers_and_sets():
    assert parse_controllers(["tegotae", "HL=thesis"]) == {"HL": "thesis", "FL": "tegotae", "HR": "tegotae",
                                                           "FR": "tegotae"}
    legs = legs_for(sets={"sigma": 2.0, "c": 1.2}, controllers=["tegotae", "HL=thesis"])
    assert legs["FL"]["controller"] == "tegotae" and legs["FL"]["sigma"] == 2.0 and legs["HL"]["c"] == 1.2
    assert type(make_core(legs["FL"])).__name__ == "TegotaeController"
    assert type(make_core(legs["HL"])).__name__ == "LegController"
    with pytest.raises(ValueError, match="'c' is not a parameter of the tegotae"):
        legs_for(sets={"c": 2.0}, controllers=["tegotae"])
    with pytest.raises(ValueError, match="expected one of thesis, tegotae"):
        parse_controllers(["FL=cpg"])


def test_gait_classification_from_touchdown_phases():
    t = np.arange(0, 10, 0.002)

    def stance(offsets, beta=0.7, T=0.4):
        return np.stack([((t / T - o) % 1.0) < beta for o in offsets], axis=1)
    for name, offsets in (("walk", (0, 0.25, 0.5, 0.75)), ("trot", (0, 0.5, 0.5, 0.0)), ("pace", (0, 0.0, 0.5, 0.5)),
                          ("bound", (0, 0.5, 0.0, 0.5)), ("pronk", (0, 0, 0, 0))):
        assert gm.classify_gait(gm.relative_phases(t, stance(offsets))) == name, name
    assert gm.classify_gait(gm.relative_phases(t, stance((0, 0.375, 0.5, 0.75)))) == "irregular"
    rng = np.random.default_rng(1)
    jitter = stance((0, 0.25, 0.5, 0.75)) & (rng.random((len(t), 4)) > 0.0)
    assert gm.classify_gait(gm.relative_phases(t, jitter)) == "walk"


def test_the_node_has_the_leg_controllers_interfaces(graph):
    from quadruped_description import interface
    from quadruped_sim.simulator_node import Simulator
    from tegotae_controller.tegotae_node import TegotaeControllerNode
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"])])
    node = graph.add(TegotaeControllerNode, leg="FL")
    assert node.get_name() == "tegotae_controller_FL" and node.get_parameter("sigma").value == 0.5
    assert "load feedback" in node.describe_parameter("sigma").description
    graph.spin_until(lambda: sim.world.time >= 0.1, 60, "0.1 s of lock-step with a Tegotae leg")
    assert sim.stepper.registered == {"FL"} and not sim.rejected["FL"]
    from quadruped_runtime.rclpy_compat import GID_SIZE, publisher_gid
    wanted = {interface.command_topic("FL"): ("quadruped_msgs/msg/LegCommand", node.pub_cmd),
              interface.phase_state_topic("FL"): ("quadruped_msgs/msg/PhaseState", node.pub_phase)}

    def listed(topic):
        """The graph's type for this node's own publisher of ``topic``, found by its GID (not by the node's name:
        a node of an earlier test in this domain may still be listed under the same name until its lease ends)."""
        gid = publisher_gid(wanted[topic][1])
        return [i.topic_type for i in node.get_publishers_info_by_topic(topic)
                if bytes(i.endpoint_gid)[:GID_SIZE] == gid and i.node_name == node.get_name()]
    # the ROS graph is eventually consistent (a node's own entities reach it through discovery): wait for them
    seen = []
    try:
        graph.spin_until(lambda: seen.append({t: listed(t) for t in wanted})
                         or all(seen[-1][t] == [v[0]] for t, v in wanted.items()), 120,
                         "the node's command and phase-state publishers in the ROS graph, with their types")
    except TimeoutError as e:       # say what the graph held instead
        raise AssertionError(f"{e}; last seen: {seen[-1] if seen else None}; nodes: "
                             f"{node.get_node_names_and_namespaces()}") from None
    refused = node.set_parameters([Parameter("sigma", value=-1.0)])[0]
    assert not refused.successful and "sigma" in refused.reason
    assert node.set_parameters([Parameter("omega", value=20.0)])[0].successful and node.controller.p.omega == 20.0


def test_swaps_both_ways_keep_the_commanded_foot_continuous(monkeypatch):
    """In-process, every leg handed from the thesis controller to a Tegotae one at t = 3 s and back at 5 s (as
    the nodes do on activation: last phase state and command): in the swap period the commanded foot point moves
    no more than twice the most it moves in a period of the thesis's own walk (1-3 s: 4.4 mm), and the robot does
    not fall. Measured: 1.2 mm into Tegotae, 6.7 mm back (FR, handed over at the end of its swing, loaded: the
    thesis's touchdown starts the stance from the measured foot, r_TD); without the blend (take_over_blend 0) the
    Tegotae take-over jumps 30 mm and this fails."""
    from leg_controller.controller import LegController
    from quadruped_runners import inprocess

    jumps = {"swap": [], "other": []}

    class Handover:
        def __init__(self, p):
            self.thesis, self.tegotae = LegController(p), TegotaeController({"leg": p["leg"]})
            self.cur, self.t, self.last, self.r = self.thesis, 0.0, None, None

        def step(self, dt, theta, f_n, om=0.0, cm=0.0):
            self.t += dt
            swap = None
            if self.cur is self.thesis and 3.0 <= self.t < 5.0:
                swap = self.tegotae
            elif self.cur is self.tegotae and self.t >= 5.0:
                swap = self.thesis
            if swap is not None:
                o = self.last
                swap.take_over(o.stance, o.phi, o.q_hat, o.qd_hat, o.f_n_lo, phi_aep=o.phi_aep)
                self.cur = swap
            self.last = self.cur.step(dt, theta, f_n, om, cm)
            r = forward(self.last.q_hat)
            if self.r is not None and (swap is not None or 1.0 < self.t < 3.0):    # the walk, after App. D's start-up
                jumps["swap" if swap is not None else "other"].append(math.dist(r, self.r))
            self.r = r
            return self.last

    monkeypatch.setattr(inprocess, "make_core", Handover)
    series = inprocess.simulate(build("ref", duration=7.0))
    assert not series.summary()["fell"] and series.t[-1] >= 7.0 - 1e-9
    assert len(jumps["swap"]) == 8                                      # 4 legs, 2 swaps
    assert max(jumps["swap"]) <= 2.0 * max(jumps["other"]), (max(jumps["swap"]), max(jumps["other"]))

"""Hostile input: no request crashes a node, read-only parameters refuse, bad files get one line,
each distinct rejection reason is logged."""
import math

import pytest
from rclpy.parameter import Parameter

from leg_controller.leg_controller_node import LegControllerNode
from quadruped_description import interface
from quadruped_sim.simulator_node import Simulator
from test_sim_node import Commander


def test_a_wrongly_typed_list_parameter_is_refused_and_the_simulator_goes_on(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"])])
    r = sim.set_parameters([Parameter("wait_for_legs", value=5)])[0]
    assert not r.successful and "wait_for_legs" in r.reason
    assert sim.get_parameter("wait_for_legs").value == ["FL"]
    cmd = graph.add(Commander, legs=("FL",))
    graph.spin_until(lambda: len(cmd.states) >= 3, 30, "the simulator still steps")


def test_a_good_live_change_reaches_the_simulator(graph):
    sim = graph.add(Simulator)
    assert sim.set_parameters([Parameter("torque_limit", value=12.0)])[0].successful
    assert sim.world.config.torque_limit == 12.0 and sim.values["terrain"] == {"type": "flat"}


def test_any_exception_in_a_set_request_becomes_a_refusal(graph):
    sim = graph.add(Simulator)

    sim.stepper = None      # _on_params touches the lock-step state: AttributeError inside the request
    r = sim.set_parameters([Parameter("torque_limit", value=10.0)])[0]
    assert not r.successful and "AttributeError" in r.reason
    assert sim.get_parameter("torque_limit").value == 20.0


def test_leg_is_read_only_and_refused_atomically_with_the_rest(graph):
    leg = graph.add(LegControllerNode, leg="FL")
    r = leg.set_parameters([Parameter("leg", value="HL")])[0]
    assert not r.successful and "read-only" in r.reason
    assert leg.get_parameter("leg").value == "FL" and leg.leg == "FL"
    r = leg.set_parameters_atomically([Parameter("leg", value="HL"), Parameter("chi", value=12.0)])
    assert not r.successful
    assert leg.get_parameter("chi").value == 10.0 and leg.controller.p.chi == 10.0
    results = leg.set_parameters([Parameter("leg", value="HL"), Parameter("chi", value=12.0)])
    assert [x.successful for x in results] == [False, True]          # each reported as it is
    assert leg.controller.p.chi == 12.0 and leg.get_parameter("chi").value == 12.0


def test_each_distinct_rejection_reason_is_logged_once(graph, capfd):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"]),
                                                    Parameter("lockstep_timeout", value=30.0)])
    cmd = graph.add(Commander, legs=("FL",))
    graph.spin_until(lambda: len(cmd.states) >= 3, 30, "3 states")
    cmd.legs = ()
    graph.spin_for(0.2)
    stamp = cmd.get_clock().now().to_msg()
    stamp.sec, stamp.nanosec = divmod(sim.world.time_ns, 10**9)
    good = interface.pack_command((0.1, 0.2, 0.3), (0, 0, 0), (1, 1, 1), (0, 0, 0))
    bad = [good[:k] + [math.nan] + good[k + 1:] for k in range(5)]          # five reasons, one kind
    for values in bad + bad:
        cmd.send("FL", stamp, None, None, None, None, values=values)
    graph.spin_until(lambda: sim.rejected["FL"].get("invalid", 0) >= 10, 10, "the rejections")
    lines = [ln for ln in capfd.readouterr().err.splitlines() if "rejected a FL joint command" in ln]
    assert len(lines) == 5, lines
    assert sim.rejected["FL"] == {"invalid": 10}


@pytest.mark.graph
@pytest.mark.parametrize("package,executable,text,key", [
    ("leg_controller", "leg_controller", "/**:\n  ros__parameters:\n    c: -1.0\n", "c"),
    ("quadruped_sim", "simulator", "simulator:\n  ros__parameters:\n    contact_stiffness: -30000.0\n",
     "contact_stiffness"),
    ("leg_controller", "leg_controller", "/**:\n  ros__parameters:\n    c: -1\n", "c"),
], ids=["float-out-of-range", "sim-float-out-of-range", "int-out-of-range"])
def test_a_bad_value_in_a_file_exits_2_with_one_line(processes, tmp_path, package, executable, text, key):
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    p = processes.start(package, executable, "-p", "leg:=FL", "--params-file", str(f)) if executable == \
        "leg_controller" else processes.start(package, executable, "--params-file", str(f))
    assert p.wait(30) == 2
    log = processes.log(p)
    assert "Traceback" not in log, log
    line = [ln for ln in log.splitlines() if str(f) in ln]
    assert line and f"{key} =" in line[0] and "outside" in line[0], log


@pytest.mark.graph
def test_a_malformed_yaml_file_exits_2_with_one_line(processes, tmp_path):
    f = tmp_path / "broken.yaml"
    f.write_text("simulator: [unclosed\n")
    p = processes.start("quadruped_sim", "simulator", "--params-file", str(f))
    assert p.wait(30) == 2
    log = processes.log(p)
    assert "Traceback" not in log and "broken.yaml" in log, log


def test_a_lost_leg_is_held_in_the_app_d_posture(graph):
    import numpy as np
    from quadruped_description import model
    from quadruped_description.kinematics import inverse
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["HL"]),
                                                    Parameter("lockstep_timeout", value=0.2)])
    leg = graph.add(LegControllerNode, leg="HL")
    graph.spin_until(lambda: sim.world.time >= 0.1, 60, "0.1 s of lock-step")
    leg.trigger_deactivate()
    graph.spin_until(lambda: "HL" in sim.stepper.lost, 10, "HL declared lost")
    q, _ = inverse((0.0, 0.18), (0.0, 0.0))
    assert np.allclose(sim.world.q_hat[:3], q) and np.all(sim.world.qd_hat[:3] == 0)
    assert tuple(sim.world.kp[:3]) == model.STANCE_KP and tuple(sim.world.kd[:3]) == model.STANCE_KD

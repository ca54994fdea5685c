"""The leg controller node in-process: parameters, and one leg answering the simulator."""
import pytest
from rclpy.parameter import Parameter

from leg_controller.leg_controller_node import LegControllerNode
from quadruped_sim.simulator_node import Simulator


def test_declares_table_4_3_with_descriptions(graph):
    node = graph.add(LegControllerNode, leg="FL")
    assert node.get_parameter("T_sw").value == 0.15
    desc = node.describe_parameter("beta")
    assert "duty ratio" in desc.description and desc.floating_point_range


@pytest.mark.parametrize("name,value,reason", [("beta", 1.5, "beta"), ("T_sw", -0.1, "T_sw"),
                                               ("stance_exit", "magic", "stance_exit"), ("kp_stance", [1.0], "kp_stance")])
def test_bad_parameters_are_refused_with_the_reason(graph, name, value, reason):
    node = graph.add(LegControllerNode, leg="HL")
    before = node.get_parameter(name).value
    result = node.set_parameters([Parameter(name, value=value)])[0]
    assert not result.successful and reason in result.reason
    assert node.get_parameter(name).value == before


def test_good_parameter_reaches_the_controller(graph):
    node = graph.add(LegControllerNode, leg="HL")
    assert node.set_parameters([Parameter("chi", value=12.5)])[0].successful
    assert node.controller.p.chi == 12.5


def test_unknown_key_in_a_config_file_fails_naming_the_key(graph, tmp_path):
    import rclpy
    bad = tmp_path / "legs.yaml"
    bad.write_text("/**:\n  ros__parameters:\n    chii: 3.0\n")
    ctx = rclpy.Context()
    rclpy.init(context=ctx, args=["x", "--ros-args", "--params-file", str(bad)])
    try:
        with pytest.raises(ValueError, match=r"unknown parameter 'chii'"):
            LegControllerNode(leg="HL", context=ctx)
    finally:
        rclpy.try_shutdown(context=ctx)


def test_one_leg_answers_every_state(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["HL"])])
    leg = graph.add(LegControllerNode, leg="HL")
    graph.spin_until(lambda: sim.world.time >= 0.2, 60, "0.2 s of lock-step")
    assert sim.stepper.registered == {"HL"} and not sim.rejected["HL"]
    assert leg.answerer.last_ns in (sim.world.time_ns, sim.world.time_ns - 2_000_000)


def test_the_first_answer_waits_for_the_named_subscribers(graph):
    """wait_for_subscribers (a launch's recorder): no command until that node subscribes to the command and
    phase-state topics and the controller's writers have matched it; then lock-step goes on."""
    from rclpy.node import Node
    from quadruped_msgs.msg import LegCommand, PhaseState
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["HL"])])
    leg = graph.add(LegControllerNode, leg="HL", parameter_overrides=[
        Parameter("wait_for_subscribers", value=["/late_recorder"])])
    graph.spin_until(lambda: leg._js_ns is not None, 60, "the held t = 0 state at the controller")
    graph.spin_for(0.5)                       # the controller's retry timer fires meanwhile (every 0.1 s)
    assert leg.last_answer is None and sim.world.time_ns == 0 and leg._wait_for == ["/late_recorder"]
    got = []
    late = graph.add(lambda context: Node("late_recorder", context=context))
    late.create_subscription(LegCommand, "/HL/joint_command", got.append, 10)
    late.create_subscription(PhaseState, "/HL/phase_state", got.append, 10)
    graph.spin_until(lambda: sim.world.time >= 0.1, 60, "0.1 s of lock-step once it has subscribed")
    assert leg._wait_for == [] and got and min(m.header.stamp.nanosec for m in got if isinstance(m, LegCommand)) == 0


def test_lifecycle_deactivate_cleanup_and_back(graph):
    """Deactivated it stops commanding (the simulator goes on without it); cleanup releases the
    controller, its publishers and subscriptions; configured again it starts from App. D, and
    activated it commands its leg once more."""
    from leg_controller.controller import LegController
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["HL"]),
                                                    Parameter("lockstep_timeout", value=0.2)])
    leg = graph.add(LegControllerNode, leg="HL")
    graph.spin_until(lambda: sim.world.time >= 0.1, 60, "0.1 s of lock-step")
    leg.trigger_deactivate()
    assert leg._state_machine.current_state[1] == "inactive" and not leg.active
    graph.spin_until(lambda: "HL" in sim.stepper.lost, 10, "HL declared lost once it no longer answers")
    sent = leg.last_answer[0]
    graph.spin_for(0.3)
    assert leg.last_answer[0] == sent                         # nothing new sent
    topics = {"/HL/joint_command", "/HL/phase_state", "/HL/leg_state", "/HL/modulation"}
    mine = lambda: {e.topic_name for e in list(leg.publishers) + list(leg.subscriptions)}  # noqa: E731
    assert topics <= mine()
    timers = len(list(leg.timers))
    leg.trigger_cleanup()
    assert leg._state_machine.current_state[1] == "unconfigured" and leg.controller is None
    assert not topics & mine() and len(list(leg.timers)) == timers - 1   # everything of configure released
    leg.trigger_configure()
    fresh = LegController(leg.parameters())
    assert (leg.controller.osc.phi, leg.controller.osc.stance) == (fresh.osc.phi, fresh.osc.stance)
    assert leg.controller.r_cmd == fresh.r_cmd
    leg.trigger_activate()
    assert leg._state_machine.current_state[1] == "active"
    graph.spin_until(lambda: "HL" not in sim.stepper.lost, 10, "HL back in lock-step")
    t = sim.world.time
    graph.spin_until(lambda: sim.world.time >= t + 0.05, 30, "lock-step on with the re-activated controller")


def test_another_legs_state_or_garbage_is_ignored(graph):
    from quadruped_msgs.msg import LegState
    from rclpy.serialization import serialize_message
    leg = graph.add(LegControllerNode, leg="FL")
    leg._on_leg_state(serialize_message(LegState(leg="HL", position=[0.3, 0.2, 0.1])))
    leg._on_leg_state(b"\x00\x01\x00\x00\x07")
    assert leg._js_ns is None and leg._theta is None        # nothing taken, nothing answered
    leg._on_leg_state(serialize_message(LegState(leg="FL", position=[0.3, 0.2, 0.1], foot_force=2.5)))
    assert leg._js_ns == 0 and leg._theta == (0.3, 0.2, 0.1) and leg._f_n == 2.5     # its own leg's: taken


def test_a_transition_callback_that_raises_is_refused_and_says_why(graph, capfd):
    """rclpy turns the exception into ERROR silently; the node logs it, and a second configure can succeed."""
    from rclpy.lifecycle import TransitionCallbackReturn

    class Flaky(LegControllerNode):
        failures = 1

        def on_configure(self, state):
            if Flaky.failures:
                Flaky.failures -= 1
                raise OSError("the sensor mount is missing")
            return super().on_configure(state)

    node = graph.add(Flaky, leg="HL", parameter_overrides=[Parameter("configure_at_start", value=False)])
    assert node.trigger_configure() == TransitionCallbackReturn.ERROR
    assert "on_configure failed" in capfd.readouterr().err and node.controller is None
    assert node.trigger_configure() == TransitionCallbackReturn.SUCCESS and node.controller is not None

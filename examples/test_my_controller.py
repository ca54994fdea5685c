"""Test your own leg controller against the thesis's robot, with no launch file and no conftest:
the quadruped_testing plugin (installed with the workspace) provides the fixtures.

Run it with `source env.sh && python -m pytest examples/test_my_controller.py` (make test does).
Here the "own" controller is the project's leg controller with its Table 4.3 parameters; put
yours in its place: any node that answers /<LEG>/leg_state on /<LEG>/joint_command.
"""
from rclpy.parameter import Parameter

from leg_controller.leg_controller_node import LegControllerNode
from quadruped_testing import asserts


def test_my_controller_walks_for_5_s(lockstep_sim):
    sim = lockstep_sim()                                  # the simulator, lock-step, App. D start
    for leg in ("HL", "FL", "HR", "FR"):
        fore = [Parameter("dy_aep", value=0.01)] if leg[0] == "F" else []      # Table 4.3's forelegs
        sim.add(LegControllerNode, leg=leg, parameter_overrides=fore)
    sim.run_for(5.0)                                      # 2,500 control periods, each answered by all four
    state = sim.state()
    assert state["base_position"][2] > 0.15               # the trunk is up
    asserts.walks(sim.series(), t_start=2.0)              # no fall, gamma in the walk band, regular

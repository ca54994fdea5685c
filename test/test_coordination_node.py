"""The ascending-coordination node on a live in-process graph: it follows the forelegs' parameters."""
import pytest
from rclpy.parameter import Parameter
from quadruped_msgs.msg import Modulation, PhaseState

from coordination.coordination_node import CoordinationNode
from leg_controller.leg_controller_node import LegControllerNode
from quadruped_description import model
from quadruped_description.interface import MODULATION_FIELDS, PHASE_STATE_FIELDS
from quadruped_runtime import qos
from quadruped_runtime.stamps import to_ns
from quadruped_sim.simulator_node import Simulator


class Tap:
    """Records FL's phase states and modulations by stamp."""

    def __init__(self, node):
        self.phase, self.mod = {}, {}
        fields = lambda m, names: {f: getattr(m, f) for f in names}  # noqa: E731
        node.create_subscription(PhaseState, "/FL/phase_state",
                                 lambda m: self.phase.__setitem__(to_ns(m.header.stamp), fields(m, PHASE_STATE_FIELDS)),
                                 qos.COMMAND)
        node.create_subscription(Modulation, "/FL/modulation",
                                 lambda m: self.mod.__setitem__(to_ns(m.header.stamp), fields(m, MODULATION_FIELDS)),
                                 qos.COMMAND)


def test_eq_5_4_follows_a_live_chi_change_on_the_foreleg(graph):
    sim = graph.add(Simulator)
    for leg in model.LEGS:
        over = [Parameter("dy_aep", value=0.01)] if leg[0] == "F" else []
        if leg[0] == "F":
            over.append(Parameter("wait_for_modulation", value=True))
        graph.add(LegControllerNode, leg=leg, parameter_overrides=over)
    coord = graph.add(CoordinationNode)
    tap = Tap(coord)
    graph.spin_until(lambda: sim.world.time >= 1.0, 120, "1 s of coordinated lock-step")
    fl = next(n for n in graph.nodes if n.get_name() == "leg_controller_FL")
    assert fl.set_parameters([Parameter("chi", value=14.0)])[0].successful
    t_change = sim.world.time_ns
    after = lambda: [ns for ns, p in tap.phase.items() if ns > t_change and p["liftoff"] > 0.5 and ns in tap.mod]  # noqa: E731
    graph.spin_until(lambda: len(after()) >= 2, 120, "two FL lift-offs after the change")
    before = [ns for ns, p in tap.phase.items() if ns < t_change and p["liftoff"] > 0.5 and ns in tap.mod]
    assert before, "FL lifted off before the change"
    core = coord.core
    for ns, chi in [(ns, 10.0) for ns in before] + [(ns, 14.0) for ns in after()]:
        p = tap.phase[ns]
        assert p["chi_hat"] == chi
        expected = core.lam * (p["f_n_lo"] - chi) / core.chi_ampl * p["omega_hat"]      # Eq 5.4
        assert tap.mod[ns]["omega_mod"] == pytest.approx(expected, abs=1e-12)

"""The smallest harness to test a controller against the thesis's robot (needs rclpy).

The project's simulator, in lock-step, in the test's isolated context: a test adds its controller
node(s), or a trial specification's (quadruped_runners.spec; what the harness cannot honour, such as a push,
is refused by name), steps N control periods (deterministically: each step waits for every controller's
answer), and reads what the robot did.
"""
from __future__ import annotations

from nav_msgs.msg import Odometry
from quadruped_msgs.msg import PhaseState

from quadruped_description.timebase import NS, seconds
from quadruped_description import interface
from quadruped_description.model import CONTROL_PERIOD_NS, LEGS
from quadruped_runtime import qos
from quadruped_runtime.stamps import to_ns


class LockstepSim:
    def __init__(self, graph, legs=None, spec=None, **params):
        """The simulator waiting for the controllers of ``legs`` (default all four), with ``spec.sim`` (a
        TrialSpec) and then ``params`` as its parameters."""
        from rclpy.parameter import Parameter

        from quadruped_analysis.series import SeriesBuilder
        from quadruped_sim.simulator_node import Simulator

        if spec is not None:
            spec.refuse_for("harness")
        self.graph, self.spec = graph, spec
        self.legs = legs = list(legs or LEGS)
        # the graph's simulator parameters (TrialSpec.sim_overrides), but the owners: a test's controllers may have
        # names of their own, and add_controllers hands each leg to its controller
        given = {k: v for k, v in (spec.sim_overrides() if spec else {}).items() if not k.startswith("owner.")}
        overrides = [Parameter(k, value=v) for k, v in {"wait_for_legs": legs, "realtime_factor": 0.0, **given,
                                                         **params}.items()]
        self.sim = graph.add(Simulator, parameter_overrides=overrides)
        self.phase: dict[str, dict] = {}        # the last phase state of each leg
        self._series = SeriesBuilder()
        probe = self.sim                          # the simulator's own node listens too: no extra node
        for leg in LEGS:
            probe.create_subscription(PhaseState, interface.phase_state_topic(leg),
                                      lambda m, leg=leg: self._on_phase(leg, m), qos.COMMAND)
        self.trunk = []                           # (t, height, roll, pitch) of every /odom
        probe.create_subscription(Odometry, interface.ODOM, self._on_odom, qos.STATE)

    def _on_odom(self, msg):
        from quadruped_description.orientation import roll_pitch_yaw
        q = msg.pose.pose.orientation
        roll, pitch, _ = roll_pitch_yaw((q.x, q.y, q.z, q.w))
        self.trunk.append((seconds(to_ns(msg.header.stamp)), msg.pose.pose.position.z,
                           roll, pitch))
        self._series.add(interface.ODOM, msg)

    def _on_phase(self, leg, msg):
        self.phase[leg] = {f: getattr(msg, f) for f in interface.PHASE_STATE_FIELDS}
        self._series.add(interface.phase_state_topic(leg), msg)

    def add(self, factory, *args, **kwargs):
        """Add a controller node (``factory(*args, context=..., **kwargs)``) to the graph."""
        return self.graph.add(factory, *args, **kwargs)

    def add_controllers(self) -> list:
        """The specification's controller node on each of the legs (the REF walk's without a spec)."""
        from rclpy.parameter import Parameter

        from quadruped_runners.spec import build
        from quadruped_runtime.controllers import import_object

        spec = self.spec or build("ref")
        nodes = [self.add(import_object(spec.controller(leg).node), leg=leg, parameter_overrides=[
            Parameter(k, value=v) for k, v in spec.leg_overrides(leg).items()]) for leg in self.legs]
        # each leg owned by its controller from its first command (quadruped_sim.ownership)
        self.sim.set_parameters([Parameter(f"owner.{leg}", value=n.get_fully_qualified_name())
                                 for leg, n in zip(self.legs, nodes)])
        return nodes

    @property
    def time(self) -> float:
        return self.sim.world.time

    def step(self, n: int = 1, timeout: float = 120.0):
        """Advance exactly n control periods (each waits for every controller's answer), then hold."""
        from rclpy.parameter import Parameter

        target = self.sim.world.time_ns + n * CONTROL_PERIOD_NS
        self.sim.set_parameters([Parameter("stop_at", value=seconds(target))])   # the world holds there
        self.graph.spin_until(lambda: self.sim.world.time_ns >= target, timeout,
                              f"{n} lock-step periods (are the controllers answering?)")
        self.graph.spin_for(0.05)                 # the last state's answers and phase states arrive

    def run_for(self, seconds: float, timeout: float = 300.0):
        self.step(round(seconds * NS / CONTROL_PERIOD_NS), timeout)

    def state(self) -> dict:
        """Trunk pose (base_link position, orientation), foot forces per leg, phase states per leg."""
        from quadruped_description.frames import base_link_position
        s = self.sim.world.state()
        return {"time": seconds(s.time_ns),
                "base_position": base_link_position(s.base_position, s.base_orientation),
                "base_orientation": s.base_orientation,
                "foot_force": dict(zip(LEGS, map(float, s.foot_force))),
                "phase": {leg: dict(p) for leg, p in self.phase.items()}}

    def fell(self) -> bool:
        """Whether the trunk fell at any /odom so far (gait_metrics.fallen: too low or too tilted)."""
        from quadruped_analysis.gait_metrics import fell
        if not self.trunk:
            return False
        _, z, roll, pitch = zip(*self.trunk)
        return fell(z, roll, pitch)[0]

    def series(self):
        """What the robot did so far, as the analysis reads a bag (quadruped_analysis.series.Series); needs
        every leg's /<LEG>/phase_state (the project's controllers publish them)."""
        return self._series.series()

"""`ros2 run leg_controller leg_controller --ros-args -p leg:=FL`: one leg's controller.

Translates only: its own leg's state (joint angles and foot force, /<LEG>/leg_state) ->
LegController.step -> joint command + phase state. It answers each simulator state
once, with that state's stamp, which is what lets the simulator run in lock-step.
Topics: docs/interfaces.md.

A lifecycle node (configure / activate / deactivate). Only an active controller
commands its leg. An inactive one keeps listening, to its leg's state and to the
commands and phase states of whichever controller is active, so that when it is
activated (quadruped swap) it takes over from the live state, bumpless. With
`autostart` (the default) it configures and activates itself at start-up.
"""
from __future__ import annotations

import math
import sys

from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.parameter import Parameter
from sensor_msgs.msg import JointState

from quadruped_description import interface
from quadruped_runtime import qos
from quadruped_runtime.stamps import to_msg, to_ns as _ns
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.ros_parameters import declare

from .controller import LegController
from .params import PARAMETERS

CONTROL_PERIOD_NS = 2_000_000  # h_c, used only for the very first state (no previous stamp)
MODULATION_TIMEOUT = 0.5       # wall s without the modulation of the previous period: coordination is gone


class LegControllerNode(LifecycleNode):
    def __init__(self, leg: str | None = None, node_name: str | None = None, **kwargs):
        overrides = list(kwargs.pop("parameter_overrides", []))
        if leg is not None:
            overrides.append(Parameter("leg", value=leg))
        super().__init__(node_name or (f"leg_controller_{leg}" if leg else "leg_controller"),
                         parameter_overrides=overrides, **kwargs)
        default_sim_time(self)
        self.values = declare(self, PARAMETERS, self._on_params)
        self.leg = interface.check_leg(self.values["leg"])
        self.controller = LegController(self.values)
        self._labels = interface.leg_state_labels(self.leg)
        self._theta = None
        self._js_ns = None
        self._last_ns = None
        self._f_n = 0.0
        self.omega_mod = 0.0
        self.chi_mod = 0.0
        # stamp of the last modulation (None: no coordination running; -1: expected, none yet)
        self._mod_ns = -1 if self.values["wait_for_modulation"] else None
        self._deferred_since = None  # steady ns since an answer waits for the modulation
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.create_timer(0.1, self._check_modulation, clock=self._steady)
        self.pub_cmd = self.create_publisher(JointState, interface.command_topic(self.leg), qos.COMMAND, event_callbacks=qos.LEAN_PUB)
        self.pub_phase = self.create_publisher(JointState, interface.phase_state_topic(self.leg), qos.COMMAND, event_callbacks=qos.LEAN_PUB)
        self.create_subscription(JointState, interface.leg_state_topic(self.leg), self._on_leg_state, qos.STATE,
                                 event_callbacks=qos.LEAN_SUB)
        self.create_subscription(JointState, interface.modulation_topic(self.leg), self._on_modulation, qos.COMMAND, event_callbacks=qos.LEAN_SUB)
        self._cmd = JointState(name=interface.command_labels(self.leg))
        self._phase = JointState(name=list(interface.PHASE_STATE_LABELS))
        # what the active controller of this leg (another node, while this one is inactive) last sent
        self.active = False
        self._seen_cmd = self._seen_phase = None
        self._tracking = []
        self._track(True)
        if self.values["autostart"]:
            self.trigger_configure()
            self.trigger_activate()
        self.get_logger().info(f"{self.leg} leg controller ready (stance exit: {self.values['stance_exit']}, "
                               f"{'active' if self.active else 'inactive: waiting to be activated'})")

    def _track(self, on: bool):
        """While inactive, follow the active controller of this leg (its commands and phase states);
        an active controller drops these subscriptions (they would echo its own messages)."""
        for sub in self._tracking:
            self.destroy_subscription(sub)
        self._tracking = [] if not on else [
            self.create_subscription(JointState, interface.command_topic(self.leg), self._on_other_command,
                                     qos.COMMAND, event_callbacks=qos.LEAN_SUB),
            self.create_subscription(JointState, interface.phase_state_topic(self.leg), self._on_other_phase,
                                     qos.COMMAND, event_callbacks=qos.LEAN_SUB)]

    # ---------------------------------------------------------------- lifecycle
    def on_configure(self, state) -> TransitionCallbackReturn:
        return TransitionCallbackReturn.SUCCESS

    def on_activate(self, state) -> TransitionCallbackReturn:
        if self._seen_cmd is not None and self._seen_phase is not None:
            ph = self._seen_phase
            q, qd = self._seen_cmd[1], self._seen_cmd[2]
            self.controller.take_over(ph["stance"] > 0.5, ph["phi"], q, qd, ph["f_n_lo"])
            self.get_logger().info(f"taking over {self.leg} in {'stance' if ph['stance'] > 0.5 else 'swing'} "
                                   f"at phi = {ph['phi']:.3f}")
        self.active = True
        self._track(False)
        if self._seen_cmd is not None and self._seen_cmd[0] == self._js_ns:
            self._last_ns = self._js_ns        # the old controller already answered this state
        elif self._js_ns is not None and self._last_ns == self._js_ns:
            # nobody answered the current state yet: answer it now, one control period on
            self._last_ns = self._js_ns - CONTROL_PERIOD_NS
        self._answer()
        return TransitionCallbackReturn.SUCCESS

    def on_deactivate(self, state) -> TransitionCallbackReturn:
        self.active = False
        self._seen_cmd = self._seen_phase = None
        self._track(True)
        return TransitionCallbackReturn.SUCCESS

    def on_cleanup(self, state) -> TransitionCallbackReturn:
        self.controller = LegController(self.values)
        self._seen_cmd = self._seen_phase = None
        return TransitionCallbackReturn.SUCCESS

    def _on_other_command(self, msg: JointState):
        if self.active:
            return
        try:
            q, qd, _, _, _ = interface.unpack_command(self.leg, msg.name, msg.position)
        except interface.CommandError:
            return
        self._seen_cmd = (_ns(msg.header.stamp), q, qd)

    def _on_other_phase(self, msg: JointState):
        if not self.active:
            self._seen_phase = dict(zip(msg.name, msg.position))

    def _on_params(self, changed: dict):
        if "leg" in changed and changed["leg"] != self.leg:
            self.get_logger().error("the leg of a running controller cannot change; start another node")
            return
        self.controller.update(changed)
        self.values.update(changed)

    def _on_leg_state(self, msg: JointState):
        if msg.name != self._labels or len(msg.position) != len(self._labels):
            self.get_logger().error(f"ignored a {interface.leg_state_topic(self.leg)} message with labels "
                                    f"{list(msg.name)}: expected {self._labels}", throttle_duration_sec=5.0)
            return
        self._theta, self._f_n = interface.unpack_leg_state(msg.position)
        self._js_ns = _ns(msg.header.stamp)
        self._answer(resend=True)

    def _on_modulation(self, msg: JointState):
        vals = dict(zip(msg.name, msg.position))
        om, cm = vals.get("omega_mod", 0.0), vals.get("chi_mod", 0.0)
        if not (math.isfinite(om) and math.isfinite(cm)):
            self.get_logger().warning(f"ignored a non-finite modulation {vals}")
            return
        if self._mod_ns is None or self._mod_ns < 0:
            self.get_logger().info("coordination is modulating this leg; answers wait for it")
        self.omega_mod, self.chi_mod = om, cm
        self._mod_ns = _ns(msg.header.stamp)
        self._answer()

    def _check_modulation(self):
        if self._deferred_since is None:
            return
        if (self._steady.now().nanoseconds - self._deferred_since) * 1e-9 > MODULATION_TIMEOUT:
            self.get_logger().warning("no modulation for the last period: coordination stopped; inputs back to zero")
            self.omega_mod = self.chi_mod = 0.0
            self._mod_ns = None
            self._deferred_since = None
            self._answer()

    def _answer(self, resend: bool = False):
        ns = self._js_ns
        if ns is None:
            return
        if ns == self._last_ns:
            # the simulator re-published a state it is still waiting on: our answer may have been
            # sent before its (or the coordination's) subscription matched ours, so send it again
            if resend and self.active and self._cmd.position and _ns(self._cmd.header.stamp) == ns:
                self.pub_cmd.publish(self._cmd)
                self.pub_phase.publish(self._phase)
            return
        if not self.active:
            self._last_ns = ns        # keep the clock, so that dt is one period when activated
            return
        if self._mod_ns is not None and self._last_ns is not None and self._mod_ns < self._last_ns <= ns:
            # lock-step with coordination: use the modulation computed from the previous period
            if self._deferred_since is None:
                self._deferred_since = self._steady.now().nanoseconds
            return
        self._deferred_since = None
        if self._last_ns is not None and ns < self._last_ns:
            self.get_logger().info("sim time went back (reset): restarting from the App. D state")
            self.controller = LegController(self.values)
            self._last_ns = None
        dt = (CONTROL_PERIOD_NS if self._last_ns is None else ns - self._last_ns) / 1e9
        self._last_ns = ns
        o = self.controller.step(dt, self._theta, self._f_n, self.omega_mod, self.chi_mod)
        cmd = self._cmd
        cmd.header.stamp = to_msg(ns)
        cmd.position = interface.pack_command(o.q_hat, o.qd_hat, o.kp, o.kd)
        self.pub_cmd.publish(cmd)
        ph = self._phase
        ph.header.stamp = cmd.header.stamp
        ph.position = [float(o.stance), o.phi, o.omega, self._f_n, o.chi,
                       float(o.touchdown), float(o.liftoff), o.f_n_lo]
        self.pub_phase.publish(ph)


def _leg_from_argv(argv) -> str | None:
    for a in argv:
        if a.startswith("leg:="):
            return a.split(":=", 1)[1]
    return None


def main(args=None):
    argv = sys.argv if args is None else args
    leg = _leg_from_argv(argv)
    run(lambda: LegControllerNode(node_name=f"leg_controller_{leg}" if leg else None), "leg_controller", argv)


if __name__ == "__main__":
    main()

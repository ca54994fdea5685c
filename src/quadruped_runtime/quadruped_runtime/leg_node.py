"""The lifecycle node every leg controller shares (needs rclpy): a controller is this class with its own
``CORE``, ``PARAMETERS``, ``VALIDATE`` and ``NAME`` (quadruped_runtime.controllers says what each is).

Translates only: its own leg's state (joint angles and foot force, /<LEG>/leg_state) ->
``CORE.step`` -> joint command + phase state. It answers each simulator state
once, with that state's stamp, which is what lets the simulator run in lock-step
(the rules: quadruped_runtime.lockstep.Answerer). Topics: docs/interfaces.md.

A lifecycle node, as ros2/demos' lifecycle talker: ``on_configure`` creates the controller
core, its lifecycle publishers, subscriptions and timer; ``on_activate`` enables the
publishers (only an active controller commands its leg); ``on_cleanup`` releases them all.
A configured but inactive controller listens to its leg's state and to the commands and
phase states of whichever controller is active, so that when it is activated (quadruped
swap) it takes over from the live state, bumpless. ``autostart`` true: configure and
activate at start-up; false: configure only, and wait inactive for a swap. ``configure_at_start`` false: do
neither, and wait unconfigured for a lifecycle manager (a trial's bring-up).
"""
from __future__ import annotations

import functools
import math
import sys
import traceback

from rclpy.clock import Clock, ClockType
from rclpy.lifecycle import LifecycleNode, TransitionCallbackReturn
from rclpy.parameter import Parameter
from rclpy.serialization import deserialize_message
from quadruped_msgs.msg import LegCommand, LegState, Modulation, PhaseState

from quadruped_description.timebase import seconds
from quadruped_description import interface
from quadruped_description.model import CONTROL_PERIOD_NS

from . import matching, qos
from .codec import Record
from .lockstep import Action, Answerer
from .node_main import default_sim_time, run
from .rclpy_compat import release
from .ros_parameters import declare
from .stamps import to_ns as _ns

MODULATION_TIMEOUT = 0.5       # wall s without the modulation of the previous period: coordination is gone


def _reported(callback):
    """A transition callback whose exception is logged: rclpy 7.1.6 turns it into ERROR without a word
    (LifecycleNode.__execute_callback), and a lifecycle manager then sees only a refused transition."""
    @functools.wraps(callback)
    def wrapper(self, state):
        try:
            return callback(self, state)
        except Exception:
            self.get_logger().error(f"{callback.__name__} failed:\n{traceback.format_exc()}")
            return TransitionCallbackReturn.ERROR
    return wrapper


class LegNode(LifecycleNode):
    """The node around a leg-controller core; a subclass names the core, its table and its node name."""
    CORE = PARAMETERS = VALIDATE = NAME = None
    SHOWN = ()                    # the parameters its start-up line names

    TRANSITIONS = ("on_configure", "on_activate", "on_deactivate", "on_cleanup")

    def __init_subclass__(cls, **kwargs):
        """A subclass's own transition callbacks are reported too (_reported)."""
        super().__init_subclass__(**kwargs)
        for name in cls.TRANSITIONS:
            if name in cls.__dict__:
                setattr(cls, name, _reported(cls.__dict__[name]))

    def __init__(self, leg: str | None = None, node_name: str | None = None, **kwargs):
        overrides = list(kwargs.pop("parameter_overrides", []))
        if leg is not None:
            overrides.append(Parameter("leg", value=leg))
        super().__init__(node_name or (f"{self.NAME}_{leg}" if leg else self.NAME),
                         parameter_overrides=overrides, **kwargs)
        default_sim_time(self)
        start = declare(self, self.PARAMETERS, self._on_params)
        self.leg = interface.check_leg(start["leg"])
        self.controller = None      # the core: exists while configured
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        # the per-leg records go out and come in serialized (quadruped_runtime.codec)
        self._state_codec = Record(LegState, self.leg)
        self._cmd_codec = Record(LegCommand, self.leg)
        self._phase_codec = Record(PhaseState, self.leg)
        self._mod_codec = Record(Modulation, self.leg)
        self.last_answer = None      # (stamp, command bytes, phase-state bytes) last sent
        self._wait_for = [n for n in start["wait_for_subscribers"] if n]    # until they have matched (_answer)
        if start["configure_at_start"]:
            self.trigger_configure()
            if start["autostart"]:
                self.trigger_activate()
        state = ("active" if self.active else "inactive: waiting to be activated" if self.controller is not None
                 else "unconfigured: waiting to be configured")
        self.get_logger().info(f"{self.leg} {self.NAME.replace('_', ' ')} ready ("
                               + "".join(f"{k.replace('_', ' ')}: {start[k]}, " for k in self.SHOWN) + f"{state})")

    def destroy_node(self):
        super().destroy_node()
        release(self)          # the lifecycle state machine: the node leaves the graph now (rclpy_compat.release)

    @property
    def active(self) -> bool:
        return self.controller is not None and self.pub_cmd.is_activated

    def parameters(self) -> dict:
        """The parameters in force, as the ROS parameter store holds them."""
        return {p.name: self.get_parameter(p.name).value for p in self.PARAMETERS}

    # ---------------------------------------------------------------- lifecycle
    @_reported
    def on_configure(self, state) -> TransitionCallbackReturn:
        self.controller = self.CORE(self.parameters())
        self.answerer = Answerer(CONTROL_PERIOD_NS, self.get_parameter("wait_for_modulation").value)
        self._theta, self._js_ns, self._f_n = None, None, 0.0
        self.omega_mod = self.chi_mod = 0.0
        self._seen_cmd = self._seen_phase = None
        self.pub_cmd = self.create_lifecycle_publisher(LegCommand, interface.command_topic(self.leg), qos.COMMAND,
                                                       event_callbacks=qos.LEAN_PUB)
        self.pub_phase = self.create_lifecycle_publisher(PhaseState, interface.phase_state_topic(self.leg),
                                                         qos.COMMAND, event_callbacks=qos.LEAN_PUB)
        self._subs = [
            self.create_subscription(LegState, interface.leg_state_topic(self.leg), self._on_leg_state,
                                     qos.LATEST, raw=True, event_callbacks=qos.LEAN_SUB),
            self.create_subscription(Modulation, interface.modulation_topic(self.leg), self._on_modulation,
                                     qos.COMMAND, raw=True, event_callbacks=qos.LEAN_SUB)]
        self._timer = self.create_timer(0.1, self._check_modulation, clock=self._steady)
        self._tracking = []
        self._track(True)
        return TransitionCallbackReturn.SUCCESS

    @_reported
    def on_activate(self, state) -> TransitionCallbackReturn:
        if self._seen_cmd is not None and self._seen_phase is not None:
            ph = self._seen_phase
            q, qd = self._seen_cmd[1], self._seen_cmd[2]
            # the phase state says where its own swing ends (phi_aep): the new core maps the phase by the
            # fraction of the current swing or stance done, so a thesis and a Tegotae controller can swap
            self.controller.take_over(ph["stance"] > 0.5, ph["phi"], q, qd, ph["f_n_lo"],
                                      phi_aep=ph.get("phi_aep", math.nan))
            self.get_logger().info(f"taking over {self.leg} in {'stance' if ph['stance'] > 0.5 else 'swing'} "
                                   f"at phi = {ph['phi']:.3f}")
        self.answerer.take_over(self._js_ns, self._seen_cmd is not None and self._seen_cmd[0] == self._js_ns)
        result = super().on_activate(state)     # enables the lifecycle publishers
        self._track(False)
        self._answer()
        return result

    @_reported
    def on_deactivate(self, state) -> TransitionCallbackReturn:
        result = super().on_deactivate(state)
        self._seen_cmd = self._seen_phase = None
        self._track(True)
        return result

    @_reported
    def on_cleanup(self, state) -> TransitionCallbackReturn:
        self._track(False)
        for sub in self._subs:
            self.destroy_subscription(sub)
        self.destroy_timer(self._timer)
        self.destroy_lifecycle_publisher(self.pub_cmd)
        self.destroy_lifecycle_publisher(self.pub_phase)
        self.controller = None
        return TransitionCallbackReturn.SUCCESS

    def _track(self, on: bool):
        """While inactive, follow the active controller of this leg (its commands and phase states);
        an active controller drops these subscriptions (they would echo its own messages)."""
        for sub in self._tracking:
            self.destroy_subscription(sub)
        self._tracking = [] if not on else [
            self.create_subscription(LegCommand, interface.command_topic(self.leg), self._on_other_command,
                                     qos.COMMAND, event_callbacks=qos.LEAN_SUB),
            self.create_subscription(PhaseState, interface.phase_state_topic(self.leg), self._on_other_phase,
                                     qos.COMMAND, event_callbacks=qos.LEAN_SUB)]

    def _on_other_command(self, msg: LegCommand):
        try:
            q, qd, _, _, _ = interface.command_of(self.leg, msg)
        except interface.CommandError:
            return
        self._seen_cmd = (_ns(msg.header.stamp), q, qd)

    def _on_other_phase(self, msg: PhaseState):
        if msg.leg == self.leg:
            self._seen_phase = {f: getattr(msg, f) for f in interface.PHASE_STATE_FIELDS}

    # --------------------------------------------------------------- parameters
    def _on_params(self, changes: dict):
        """A set request, validated once by the core (ValueError refuses it whole)."""
        if self.controller is not None:
            self.controller.update(changes)
        else:
            self.VALIDATE({**self.parameters(), **changes}, self.get_name())

    # ------------------------------------------------------------------- inputs
    def _on_leg_state(self, data: bytes):
        decoded = self._state_codec.decode(data)
        if decoded is None:
            msg = _deserialized(data, LegState)
            if msg is None or msg.leg != self.leg:
                self.get_logger().error(f"ignored a {interface.leg_state_topic(self.leg)} message "
                                        + (f"for leg {msg.leg!r}" if msg is not None else "that does not decode"),
                                        throttle_duration_sec=5.0)
                return
            decoded = _ns(msg.header.stamp), self._state_codec.values_of(msg)
        self._js_ns, values = decoded
        self._theta, self._f_n = interface.unpack_leg_state(values)
        self._answer(resend=True)

    def _on_modulation(self, data: bytes):
        decoded = self._mod_codec.decode(data)
        if decoded is None:       # another serializer's bytes: take the message
            msg = _deserialized(data, Modulation)
            if msg is None or msg.leg != self.leg:
                return
            decoded = _ns(msg.header.stamp), self._mod_codec.values_of(msg)
        ns, vals = decoded[0], dict(zip(interface.MODULATION_FIELDS, decoded[1]))
        om, cm = vals["omega_mod"], vals["chi_mod"]
        if not (math.isfinite(om) and math.isfinite(cm)):
            self.get_logger().warning(f"ignored a non-finite modulation {vals}")
            return
        if self.answerer.on_modulation(ns):
            self.get_logger().info("coordination is modulating this leg; answers wait for it")
        self.omega_mod, self.chi_mod = om, cm
        self._answer()

    def _check_modulation(self):
        if self._wait_for:
            self._answer()         # the first answer waits for wait_for_subscribers: try again
        if self.answerer.modulation_overdue(seconds(self._steady.now().nanoseconds), MODULATION_TIMEOUT):
            self.get_logger().warning("no modulation for the last period: coordination stopped; inputs back to zero")
            self.omega_mod = self.chi_mod = 0.0
            self.answerer.modulation_stopped()
            self._answer()

    # ------------------------------------------------------------------ output
    def _answer(self, resend: bool = False):
        ns = self._js_ns
        if ns is None:
            return
        if self._wait_for and self.active:
            self._wait_for = matching.absent(self, self._wait_for, (self.pub_cmd, self.pub_phase))
            if self._wait_for:
                self.get_logger().info(f"waiting for {', '.join(self._wait_for)} to subscribe to the command and "
                                       "phase-state topics (wait_for_subscribers)", throttle_duration_sec=5.0)
                return
        d = self.answerer.decide(ns, self.active, seconds(self._steady.now().nanoseconds))
        if d.action is Action.RESEND:
            # the simulator re-published a state it is still waiting on: our answer may have been
            # sent before its (or the coordination's) subscription matched ours, so send it again
            if resend and self.active and self.last_answer is not None and self.last_answer[0] == ns:
                self.pub_cmd.publish(self.last_answer[1])
                self.pub_phase.publish(self.last_answer[2])
            return
        if d.action is not Action.ANSWER:
            return
        if d.reset:
            self.get_logger().info("sim time went back (reset): restarting from the App. D state")
            self.controller = self.CORE(self.controller.params)
        o = self.controller.step(d.dt, self._theta, self._f_n, self.omega_mod, self.chi_mod)
        cmd = self._cmd_codec.encode(ns, interface.pack_command(o.q_hat, o.qd_hat, o.kp, o.kd))
        phase = self._phase_codec.encode(ns, interface.pack_phase_state(o))
        self.last_answer = (ns, cmd, phase)
        self.pub_cmd.publish(cmd)
        self.pub_phase.publish(phase)


def _deserialized(data: bytes, msg_type):
    try:
        return deserialize_message(data, msg_type)
    except Exception:      # noqa: BLE001 - a malformed message is ignored, never a crash
        return None


def _leg_from_argv(argv) -> str | None:
    for a in argv:
        if a.startswith("leg:="):
            return a.split(":=", 1)[1]
    return None


def main(node_class, args=None):
    """`ros2 run PACKAGE EXECUTABLE --ros-args -p leg:=LEG`: one leg's controller."""
    argv = sys.argv if args is None else args
    leg = _leg_from_argv(argv)
    run(lambda: node_class(node_name=f"{node_class.NAME}_{leg}" if leg else None), node_class.NAME, argv)


def main_container(node_class, args=None):
    """`ros2 run PACKAGE CONTAINER [LEG ...] --ros-args --params-file F`: several leg controllers in one
    process on one executor (composition by role, as a component container would hold them). Each is the
    same independent node, `PREFIX_<LEG>`, talking only over topics; parameter-file sections apply per node
    name. Default: all four legs."""
    from rclpy.utilities import remove_ros_args

    from quadruped_description.model import LEGS

    argv = sys.argv if args is None else args

    def nodes():
        legs = remove_ros_args(argv)[1:] or list(LEGS)     # after rclpy.init: the ROS arguments are valid
        return [node_class(leg=interface.check_leg(leg)) for leg in legs]
    run(nodes, f"{node_class.NAME}s", argv)


def mains(node_class):
    """(main, main_container) of a controller package's console scripts, for ``node_class``."""
    return (lambda args=None: main(node_class, args)), (lambda args=None: main_container(node_class, args))

"""`ros2 run quadruped_sim simulator`: the PyBullet world on the ROS graph.

Translates only: parameters -> World, commands -> World.set_command, World.state ->
messages, and the lock-step bookkeeping (which leg controllers have answered which
state). Topics, QoS and semantics: docs/interfaces.md.
"""
from __future__ import annotations

import math

from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Vector3Stamped, WrenchStamped
from nav_msgs.msg import Odometry
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from rosgraph_msgs.msg import Clock as ClockMsg
from quadruped_msgs.msg import LegState
from sensor_msgs.msg import Imu, JointState
from std_msgs.msg import Header, String
from std_srvs.srv import SetBool, Trigger

from quadruped_description.timebase import NS, nanoseconds, seconds
from quadruped_description import frames, interface, model
from quadruped_runtime import intra_process, matching, qos
from quadruped_runtime.stamps import to_msg as stamp, to_ns as stamp_ns
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_description.orientation import roll_pitch_yaw, rotate_inverse, specific_force
from quadruped_runtime.ros_parameters import declare

from quadruped_runtime.cdr import Template
from quadruped_runtime.codec import Record
from quadruped_runtime.lockstep import Stepper, Verdict

from tf2_msgs.msg import TFMessage

from . import transforms
from .command_intake import CommandIntake
from .params import PARAMETERS, validate, world_config
from .pace import Pacer
from .timing import DelayedCommands, PeriodStats, Ring
from .world import World

MATCH_WAIT = 5.0     # wall s the first step waits for this node's writers to match the graph's subscriptions

STATE_QOS, COMMAND_QOS, LATCHED_QOS = qos.STATE, qos.COMMAND, qos.LATCHED


class Simulator(Node):
    def __init__(self, **kwargs):
        super().__init__(interface.SIMULATOR, **kwargs)
        default_sim_time(self)  # its own /clock for the simulator: logs carry sim time like every node
        self.values = validate(declare(self, PARAMETERS, self._on_params), self.get_name())   # the one store
        self.world = World(world_config(self.values))
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.paused = self.values["start_paused"]
        self.stepper = Stepper(model.LEGS, self.values["wait_for_legs"])   # who has answered what
        self.silent_for = {leg: 0.0 for leg in model.LEGS}  # wall seconds without an answer when last declared lost
        self._heard = {leg: -math.inf for leg in model.LEGS}   # wall s of each owner's last valid command
        self.steps_published = 0
        self._last_state_ns = None
        self.round_trips = Ring(200_000)   # wall s from a state to its last answer (lock-step)
        self.timing = PeriodStats(model.LEGS)
        self._h_ns = nanoseconds(self.world.config.control_period)
        self.delayed = DelayedCommands(model.LEGS, round(self.values["actuation_delay"]) * self._h_ns)

        self._create_publishers()
        # the per-leg records go out and come in serialized (quadruped_runtime.codec); commands are obeyed from
        # each leg's owner only (command_intake, ownership)
        self._state_codecs = [Record(LegState, leg) for leg in model.LEGS]
        self.intake = CommandIntake(self, self._accept, self._owner_lost, self._publish_diagnostics)
        self.rejected, self.last_reason = self.intake.rejected, self.intake.last_reason
        for leg in model.LEGS:
            self.intake.hand_over(leg, self.values[f"owner.{leg}"])
        self.create_subscription(WrenchStamped, interface.TRUNK_WRENCH, self._on_wrench, COMMAND_QOS)
        self.create_service(Trigger, "~/reset", self._on_reset)
        self.create_service(SetBool, "~/pause", self._on_pause)

        self._create_templates()
        self.create_timer(0.05, self._watchdog, clock=self._steady)
        self.create_timer(1.0, self._idle_diagnostics, clock=self._steady)
        self._pace_timer = None
        self._configure_mode()
        self._rest_pubs = (self.pub_odom, self.pub_tf, self.pub_joints, self.pub_imu, self.pub_rpy, self.pub_clock)
        assert {p.topic_name for p in self._rest_pubs} == set(interface.ONCE_PER_STAMP)
        self._rest_ns, self._rest_waiting_since = None, None
        self._publish_state(rest=False)        # the held t = 0 for the controllers; the rest at the first step
        self._stepped_at = self._published_at
        self.get_logger().info(
            f"simulator ready: mode={self.values['mode']}, h_p={self.world.config.physics_step} s, "
            f"h_c={self.world.config.control_period} s, terrain={self.values['terrain']['type']}")

    def _create_publishers(self):
        """Every state topic (lean: no QoS events), /diagnostics, and the latched description and /tf_static."""
        self.pub_clock = self.create_publisher(ClockMsg, interface.CLOCK, STATE_QOS, event_callbacks=qos.LEAN_PUB)
        self.pub_joints = self.create_publisher(JointState, interface.JOINT_STATES, STATE_QOS, event_callbacks=qos.LEAN_PUB)
        self.pub_legs = [self.create_publisher(LegState, interface.leg_state_topic(leg), STATE_QOS,
                                               event_callbacks=qos.LEAN_PUB) for leg in model.LEGS]
        self.pub_odom = self.create_publisher(Odometry, interface.ODOM, STATE_QOS, event_callbacks=qos.LEAN_PUB)
        self.pub_imu = self.create_publisher(Imu, interface.IMU, STATE_QOS, event_callbacks=qos.LEAN_PUB)
        self.pub_rpy = self.create_publisher(Vector3Stamped, interface.TRUNK_RPY, STATE_QOS, event_callbacks=qos.LEAN_PUB)
        self.pub_diag = self.create_publisher(DiagnosticArray, interface.DIAGNOSTICS, COMMAND_QOS)
        self.pub_description = self.create_publisher(String, interface.ROBOT_DESCRIPTION, LATCHED_QOS)
        # /tf (odom -> base_link and the moving joints, at the overview rate) and /tf_static (the fixed sensor
        # mounts, once, latched): tf2_msgs from a stock Jazzy install, or built from third_party/ (make build)
        self.pub_tf = self.create_publisher(TFMessage, interface.TF, STATE_QOS)
        self.pub_tf_static = self.create_publisher(TFMessage, interface.TF_STATIC, LATCHED_QOS)
        self.pub_description.publish(String(data=model.urdf()))
        self.pub_tf_static.publish(transforms.static_message())

    def _create_templates(self):
        """The state messages as CDR templates (quadruped_runtime.cdr.Template): numbers packed into fixed bytes."""
        n = len(model.JOINT_NAMES)
        self._tpl_joints = Template(JointState(name=list(model.JOINT_NAMES), position=[0.0] * n,
                                               velocity=[0.0] * n, effort=[0.0] * n))
        self._tpl_odom = Template(Odometry(header=Header(frame_id=frames.ODOM), child_frame_id=frames.BASE))
        self._tpl_imu = Template(Imu(header=Header(frame_id=frames.BASE)))
        self._tpl_rpy = Template(Vector3Stamped(header=Header(frame_id=frames.ODOM)))
        self._tpl_clock = Template(ClockMsg())
        self._tf = transforms.LiveTF(n)

    # ---------------------------------------------------------------- parameters
    def _on_params(self, changes: dict):
        """Validate a set request as a whole and apply it (ValueError refuses it: nothing changes)."""
        raw = {p.name: self.get_parameter(p.name).value for p in PARAMETERS}   # as the ROS store holds them
        self.values = validate({**raw, **changes}, self.get_name())
        changed = {k: self.values[k] for k in changes}
        for leg in model.LEGS:
            if f"owner.{leg}" in changed:
                self.intake.hand_over(leg, changed[f"owner.{leg}"])
        self.stepper.wait_for = set(self.values["wait_for_legs"])
        if "torque_limit" in changed:
            self.world.config.torque_limit = changed["torque_limit"]
        if "actuation_delay" in changed:
            self.delayed.delay_ns = round(self.values["actuation_delay"]) * self._h_ns
        if "mode" in changed or "realtime_factor" in changed or "pace" in changed:
            self._configure_mode()
        if "wait_for_legs" in changed or "stop_at" in changed:   # who is waited for, or a hold moved on
            self._try_step()

    def _configure_mode(self):
        """The pace: free-running, a step every h_c / R of wall time; in lock-step with R > 0, a
        step once every leg has answered and no earlier than R x the wall clock allows."""
        if self._pace_timer is not None:
            self.destroy_timer(self._pace_timer)
            self._pace_timer = None
        self._pace_origin = (self._steady.now().nanoseconds, self.world.time_ns)
        R = self.values["realtime_factor"]
        free = self.values["mode"] == "free"
        self.pacer = Pacer(self.world.config.control_period, R, free and self.values["pace"] == "adaptive") \
            if free else None
        if R > 0:
            # free-running, the timer is re-armed after each period for the next one's due time (self.pacer)
            tick = self._on_pace_tick if free else self._try_step
            self._pace_timer = self.create_timer(self.world.config.control_period / R, tick, clock=self._steady)
            if free:
                self.pacer.start(self._wall())
        self.timing.running(False, self._wall())
        self.timing.running(not self.paused, self._wall())

    def _wall(self) -> float:
        return seconds(self._steady.now().nanoseconds)

    def _paced(self) -> bool:
        """Lock-step with a real-time cap: the next state may go out now (never ahead of R x wall)."""
        R = self.values["realtime_factor"]
        if R <= 0:
            return True
        wall0, sim0 = self._pace_origin
        due = wall0 + (self.world.time_ns + self._h_ns - sim0) / R
        return self._steady.now().nanoseconds >= due

    # ------------------------------------------------------------------- inputs
    def _owner_lost(self, leg: str) -> bool:
        """The leg's controller is lost (lock-step: declared by the watchdog; free-running: no valid command for
        lockstep_timeout wall seconds): another publisher may take the leg over (quadruped_sim.ownership)."""
        if self.values["mode"] == "lockstep":
            return leg in self.stepper.lost
        return self._wall() - self._heard[leg] > self.values["lockstep_timeout"]

    def _accept(self, i: int, leg: str, ns: int, command):
        """A well-formed command answering the state ``ns``: the lock-step protocol decides."""
        q_hat, qd_hat, kp, kd, ff = command
        now = self.world.time_ns
        self._heard[leg] = self._wall()
        receipt = self.stepper.command(leg, ns, now, self.values["mode"] == "lockstep")
        if receipt.back:
            self.get_logger().info(f"{leg} controller is back; lock-step waits for it again")
        if receipt.verdict is Verdict.FUTURE:
            self.intake.reject(leg, receipt.verdict.value, f"stamp {seconds(ns):.4f} s is ahead of sim time {seconds(now):.4f} s")
            return
        if receipt.verdict is Verdict.STALE:
            self.intake.reject(leg, receipt.verdict.value, f"answers state {seconds(ns):.4f} s, current is {seconds(now):.4f} s")
        elif self.values["mode"] == "lockstep":
            self.world.set_command(i, q_hat, qd_hat, kp, kd, ff)
            self.timing.answered(leg, ns, self._wall())
        else:   # free-running: it acts actuation_delay periods after its state (timing.DelayedCommands)
            late = self.delayed.add(leg, ns, (q_hat, qd_hat, kp, kd, ff), now)
            self.timing.answered(leg, ns, self._wall(), late)
        if receipt.registered:
            self.get_logger().info(f"{leg} controller registered")
        if receipt.registered or receipt.back:
            self._publish_diagnostics()
        self._try_step()

    def _on_wrench(self, msg: WrenchStamped):
        f = msg.wrench.force
        vals = (f.x, f.y, f.z)
        if not all(math.isfinite(v) for v in vals) or any(abs(v) > 1000 for v in vals):
            self.get_logger().warning(f"rejected /trunk_wrench {vals}: force must be finite and within 1000 N")
            return
        end = stamp_ns(msg.header.stamp)
        duration = seconds(end - self.world.time_ns) if end > 0 else math.inf
        self.world.push(vals, max(duration, 0.0))

    def _on_reset(self, request, response):
        self.world.reset()
        self.stepper.reset()
        self.delayed.reset()
        self._pace_origin = (self._steady.now().nanoseconds, self.world.time_ns)   # lock-step's R cap from here
        self._rest_ns = None
        self._publish_state(rest=False)
        response.success = True
        response.message = "reset to the App. D pose at t = 0; leg controllers restart from App. D when they see time go back"
        return response

    def _on_pause(self, request, response):
        self.paused = bool(request.data)
        response.success = True
        response.message = "paused" if self.paused else "running"
        self.timing.running(not self.paused, self._wall())
        if not self.paused:
            self._stepped_at = self._steady.now().nanoseconds
            self._pace_origin = (self._stepped_at, self.world.time_ns)
            if self.pacer is not None:
                self.pacer.start(self._wall())
            self._try_step()
        return response

    # ----------------------------------------------------------------- stepping
    def _try_step(self):
        if self.paused or self.values["mode"] != "lockstep":
            return
        if self.stepper.ready(self.world.time_ns) and self._paced() and self._rest_due():
            self.round_trips.append((self._steady.now().nanoseconds - self._published_at) * 1e-9)
            self._step()

    def _on_pace_tick(self):
        """Free-running: the pace timer. Start the period that is due, then re-arm for the next one."""
        if self.paused or self._holds() or not self._rest_due():
            return
        now = self._wall()
        if self.pacer.wait(now) > 0:
            return                        # ahead of its period (a timer re-armed before a change of R)
        # A composed graph: what this process published waits for its delivery task (the last period's states
        # among it, and commands answering them). rclpy 7.1.6's EventsExecutor ran this timer before that task when
        # the machine was busy, so two periods stepped before a leg controller saw the first state, whose answer
        # then never came (keep-last 1): its command counted late. Delivered first (docs/benchmark.md, fifteenth
        # round); nothing to do in a process of its own.
        intra_process.deliver_now()
        on_time = self._free_period()
        registered = self.stepper.registered
        changed = self.pacer.counted(len(registered), len(on_time & registered), registered - on_time)
        if changed:
            self.get_logger().info(changed, throttle_duration_sec=2.0)
        if not self.pacer.starting:
            self.timing.mark_steady(now)
        # the states went to controllers in this process (deliver_now answers them at the next tick): catching up a
        # late tick squeezes no one's time (pace.py)
        self.pacer.ticked(now, catch_up=all(map(intra_process.delivered_here, self.pub_legs)))
        if self._pace_timer is not None:          # the next period's due time: never early, never bunched
            self._pace_timer.timer_period_ns = max(10_000, nanoseconds(self.pacer.wait(self._wall())))
            self._pace_timer.reset()

    def _free_period(self) -> set:
        """One free-running control period: the commands due act, the world steps; returns the legs on time.
        (Its caller, the pace tick, has checked that the world does not hold.)"""
        act, on_time = self.delayed.due(self.world.time_ns)
        for leg, command in act.items():
            self.world.set_command(model.LEGS.index(leg), *command)
        self.timing.period(self.stepper.registered, on_time)
        self._step()
        return on_time

    def _holds(self) -> bool:
        """The world holds at stop_at (its timing stops running there)."""
        stop = self.values["stop_at"]
        if stop > 0 and self.world.time_ns >= nanoseconds(stop):
            self.timing.running(False, self._wall())
            return True
        return False

    def _step(self):
        if self._holds():
            return
        self.world.step()
        self.timing.stepped(self._h_ns)
        self._publish_state()
        self._stepped_at = self._published_at
        if self.world.time_ns % NS == 0:      # 1 Hz of sim time, as every other rate here
            self._publish_diagnostics()

    def _idle_diagnostics(self):
        """While the world does not step (waiting for controllers, paused, held at stop_at): 1 Hz of wall time."""
        if (self._steady.now().nanoseconds - self._stepped_at) * 1e-9 >= 1.0:
            self._publish_diagnostics()

    def _watchdog(self):
        now_ns = self._steady.now().nanoseconds
        if self.values["mode"] != "lockstep" and not self.paused:
            return
        if not self.paused and self._rest_ns != self.world.time_ns:
            self._try_step()               # the first step waits for its writers to match (_rest_due)
        if seconds(now_ns - self._published_at) >= self.values["republish_period"]:
            self._publish_state(rest=False)  # the legs' states again while the world waits: for late controllers
        if self.values["mode"] != "lockstep":
            return
        waited = seconds(now_ns - self._stepped_at)
        if self.paused or waited < self.values["lockstep_timeout"]:
            return
        late = self.stepper.late(self.world.time_ns)
        if not late:
            return
        self.stepper.lose(late)
        for leg in late:
            self.silent_for[leg] = waited
            if self.values["lost_leg"] == "stand":
                self.world.stand(model.LEGS.index(leg))
            held = "holding it in the App. D posture" if self.values["lost_leg"] == "stand" else "holding its last command"
            self.get_logger().error(f"{leg} controller lost: no answer for {waited:.2f} s; {held} and stepping without it")
        self._publish_diagnostics()
        if self.stepper.active():
            self._try_step()
        else:
            self._step()  # nobody left to wait for: keep the world moving on the held commands
            # (next steps come from the watchdog at its period until a controller returns)

    # ------------------------------------------------------------------ outputs
    def _publish_state(self, legs: bool = True, rest: bool = True):
        """The current state: the per-leg states (what the lock-step protocol answers; re-sent while the world
        waits) and the rest (/odom, the overview topics, /clock), which go out once per stamp: a tf2 listener
        never sees a stamp twice. At start-up and after a reset the rest of t = 0 waits for the first step."""
        s = self.world.state()
        if legs and not rest:      # a held state (start-up, reset, re-send): who it goes to (_rest_due); not per step
            self._leg_readers = [p.get_subscription_count() for p in self.pub_legs]
        # what the leg controllers wait for goes out first: they compute while the rest is published
        for i, (pub, codec) in enumerate(zip(self.pub_legs, self._state_codecs) if legs else ()):
            j = slice(3 * i, 3 * i + 3)
            pub.publish(codec.encode(s.time_ns, interface.pack_leg_state(s.position[j], s.velocity[j],
                                                                         s.effort[j], s.foot_force[i])))
        if rest:
            self._publish_rest(s)
            self._rest_ns = s.time_ns
        self._last_state_ns = s.time_ns
        self._published_at = self._steady.now().nanoseconds
        self.timing.published(s.time_ns, seconds(self._published_at))
        self.steps_published += 1

    def _rest_due(self) -> bool:
        """Before the world steps from a stamp whose rest has not gone out (t = 0 held at start-up or after a
        reset): publish it now, once every subscription the graph shows on those topics has been matched by this
        node's writers (a reliable writer sends only to the readers it knows: the recorder would miss it), or
        after MATCH_WAIT s without. False: not yet, the caller tries again later."""
        if self._rest_ns == self.world.time_ns:
            return True
        if [p.get_subscription_count() for p in self.pub_legs] != self._leg_readers:
            # a reader matched since the held per-leg states went out (they are re-sent only every
            # republish_period): send them once more, so that it has them too (a recorder that matched in between
            # missed the four t = 0 leg states), and step once the answers to them are in
            self._publish_state(rest=False)
            return False
        absent = matching.absent(self, self.values["wait_for_subscribers"], (*self.pub_legs, *self._rest_pubs))
        if absent:
            self.get_logger().info(f"waiting for {', '.join(absent)} to subscribe to the state topics "
                                   "(wait_for_subscribers)", throttle_duration_sec=5.0)
            return False
        now = self._steady.now().nanoseconds
        self._rest_waiting_since = self._rest_waiting_since or now
        unmatched = [p.topic_name for p in self._rest_pubs if p.get_subscription_count() < self.count_subscribers(p.topic_name)]
        if unmatched and seconds(now - self._rest_waiting_since) < MATCH_WAIT:
            return False
        if unmatched:
            self.get_logger().warning(f"starting with subscriptions not matched after {MATCH_WAIT:g} s on "
                                      f"{', '.join(unmatched)} (incompatible QoS?): they miss the first state")
        self._rest_waiting_since = None
        self._publish_state(legs=False)
        return True

    def _publish_rest(self, s):
        # REP-105: base_link in odom; its twist in base_link
        position = frames.base_link_position(s.base_position, s.base_orientation)
        o = self._tpl_odom
        o.stamp(s.time_ns)
        o.pack("pose.pose.position.x", "7d", *position, *s.base_orientation)     # position, then orientation
        o.pack("twist.twist.linear.x", "6d", *(v for xyz in frames.base_link_twist(
            s.base_orientation, s.base_linear_velocity, s.base_angular_velocity) for v in xyz))
        self.pub_odom.publish(o.data())
        if self._due(s.time_ns, "overview_period"):
            self.pub_tf.publish(self._tf.data(s.time_ns, position, s.base_orientation, s.position))
            m, n = self._tpl_joints, len(s.position)
            m.stamp(s.time_ns)
            m.pack("position", f"{n}d", *s.position)
            m.pack("velocity", f"{n}d", *s.velocity)
            m.pack("effort", f"{n}d", *s.effort)
            self.pub_joints.publish(m.data())
            imu = self._tpl_imu
            imu.stamp(s.time_ns)
            imu.pack("orientation.x", "4d", *s.base_orientation)
            imu.pack("angular_velocity.x", "3d", *rotate_inverse(s.base_orientation, s.base_angular_velocity))
            imu.pack("linear_acceleration.x", "3d",
                     *specific_force(s.base_orientation, s.base_linear_acceleration, model.GRAVITY))
            self.pub_imu.publish(imu.data())
            r = self._tpl_rpy
            r.stamp(s.time_ns)
            r.pack("vector.x", "3d", *roll_pitch_yaw(s.base_orientation))
            self.pub_rpy.publish(r.data())
        if self._due(s.time_ns, "clock_period"):
            self._tpl_clock.stamp(s.time_ns, "clock.sec")
            self.pub_clock.publish(self._tpl_clock.data())

    def _due(self, ns: int, period: str) -> bool:
        """Every ``period`` (a parameter), and at stop_at."""
        h = nanoseconds(self.world.config.control_period)
        k = max(1, round(self.values[period] / self.world.config.control_period))
        stop = self.values["stop_at"]
        return ns % (k * h) == 0 or (stop > 0 and ns >= nanoseconds(stop))

    def _publish_diagnostics(self):
        arr = DiagnosticArray()
        arr.header.stamp = stamp(self.world.time_ns)
        for leg in model.LEGS:
            st = DiagnosticStatus(name=interface.diag_command(leg), hardware_id="quadruped_sim")
            if leg in self.stepper.lost:
                st.level, st.message = DiagnosticStatus.ERROR, "controller lost; holding its last command"
            elif self.rejected[leg]:
                st.level, st.message = DiagnosticStatus.WARN, f"rejected commands: {self.last_reason[leg]}"
            elif leg in self.stepper.registered:
                st.level, st.message = DiagnosticStatus.OK, "controller registered"
            else:
                st.level, st.message = DiagnosticStatus.WARN, "no controller yet"
            st.values = [KeyValue(key="registered", value=str(leg in self.stepper.registered)),
                         KeyValue(key="lost", value=str(leg in self.stepper.lost)),
                         KeyValue(key="lost_after_s", value=f"{self.silent_for[leg]:.3f}")]
            st.values += self.intake.diagnostics(leg)
            arr.status.append(st)
        st = DiagnosticStatus(name=interface.DIAG_LOCKSTEP, hardware_id="quadruped_sim",
                              level=DiagnosticStatus.OK, message=self.values["mode"])
        st.values = [KeyValue(key="sim_time_s", value=f"{self.world.time:.3f}"),
                     KeyValue(key="paused", value=str(self.paused))]
        if self.pacer is not None:      # free-running: the pace in force and why
            st.values += [KeyValue(key="realtime_factor_pace", value=f"{self.pacer.r:.6g}"),
                          KeyValue(key="pace", value=self.pacer.reason),
                          KeyValue(key="pace_lowerings", value=str(self.pacer.lowerings))]
        st.values += [KeyValue(key=k, value=f"{v:.6g}") for k, v in self.timing.summary(self._wall()).items()]
        arr.status.append(st)
        self.pub_diag.publish(arr)

    def destroy_node(self):
        if len(self.round_trips):
            rt = sorted(self.round_trips.values())
            p = lambda q: rt[min(len(rt) - 1, int(q * len(rt)))] * 1e3  # noqa: E731
            self.get_logger().info(f"lock-step round trip (state -> every answer) over {len(rt)} steps: "
                                   f"p50 {p(0.5):.3f} ms, p99 {p(0.99):.3f} ms")
        t = self.timing.summary(self._wall())
        self.get_logger().info(f"timing: real-time factor {t['realtime_factor_achieved']:.3f}, answer latency p50 "
                               f"{t['answer_latency_p50_ms']:.3f} ms, p99 {t['answer_latency_p99_ms']:.3f} ms, "
                               f"late {t['late_pct']:.2f} %, missing {t['missing_pct']:.2f} %")
        self.world.close()
        return super().destroy_node()


def main(args=None):
    run(Simulator, interface.SIMULATOR, args)


if __name__ == "__main__":
    main()

"""The simulator node in-process: topics, lock-step, rejected commands, determinism."""
import math

import numpy as np
import pytest
from nav_msgs.msg import Odometry
from rclpy.node import Node
from rclpy.parameter import Parameter
from rosgraph_msgs.msg import Clock
from quadruped_msgs.msg import LegCommand, LegState
from sensor_msgs.msg import Imu, JointState

from conftest import leg_command

from quadruped_description import interface, model
from quadruped_runtime import qos
from quadruped_description.kinematics import inverse
from quadruped_description.orientation import rotate, specific_force
from quadruped_runtime.stamps import to_ns
from quadruped_sim.simulator_node import Simulator

STAND, _ = inverse((0.0, 0.18), (0.0, 0.0))


class Commander(Node):
    """Answers every simulator state for the given legs with a scripted command (like a leg controller)."""

    def __init__(self, legs=model.LEGS, script=None, **kw):
        super().__init__("commander", **kw)
        self.legs = legs
        self.script = script or (lambda k, leg: (STAND, (0, 0, 0), model.STANCE_KP, model.STANCE_KD))
        self.pubs = {leg: self.create_publisher(LegCommand, interface.command_topic(leg), qos.COMMAND)
                     for leg in legs}
        self.states = []
        self.answered = set()
        self.rows = {}
        for leg in model.LEGS:   # like a leg controller, from the per-leg states (every control period)
            self.create_subscription(LegState, interface.leg_state_topic(leg),
                                     lambda m, leg=leg: self.on_leg_state(leg, m), qos.STATE)

    def on_leg_state(self, leg, msg):
        ns = to_ns(msg.header.stamp)
        row = self.rows.setdefault(ns, {})
        row[leg] = tuple(msg.position)
        if len(row) < len(model.LEGS) or ns in self.answered:
            return
        del self.rows[ns]
        self.answered.add(ns)
        self.states.append((ns, [q for leg in model.LEGS for q in row[leg]]))   # model.JOINT_NAMES order
        k = len(self.states) - 1
        for leg in self.legs:
            self.send(leg, msg.header.stamp, *self.script(k, leg))

    def send(self, leg, stamp, q, qd, kp, kd, name=None, values=None):
        """A command (``name``: what its ``leg`` field says, if not ``leg``; ``values``: the 15 values, or
        bytes to publish as they are)."""
        if isinstance(values, bytes):
            self.pubs[leg].publish(values)
            return
        values = values if values is not None else interface.pack_command(q, qd, kp, kd)
        self.pubs[leg].publish(leg_command(leg, stamp, values, name))


def test_publishes_state_topics(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free"),
                                                    Parameter("overview_period", value=0.002)])
    probe = graph.add(Node, "probe")
    got = {}
    legs = {}
    for topic, T in (("/clock", Clock), ("/joint_states", JointState), ("/odom", Odometry),
                     ("/FL/leg_state", LegState), ("/imu", Imu)):
        probe.create_subscription(T, topic, lambda m, t=topic: got.setdefault(t, m), qos.STATE)
    probe.create_subscription(LegState, "/FL/leg_state", lambda m: legs.setdefault(to_ns(m.header.stamp), m),
                              qos.STATE)
    joints = {}
    probe.create_subscription(JointState, "/joint_states", lambda m: joints.setdefault(to_ns(m.header.stamp), m),
                              qos.STATE)
    graph.spin_until(lambda: len(got) == 5 and set(legs) & set(joints), 20, "the state topics")
    assert list(got["/joint_states"].name) == list(model.JOINT_NAMES)
    assert got["/odom"].pose.pose.position.z == pytest.approx(0.195, abs=0.01)
    assert got["/FL/leg_state"].leg == "FL"
    ns = min(set(legs) & set(joints))
    j, leg = joints[ns], legs[ns]
    fl = [model.JOINT_NAMES.index(f"FL_{n}") for n in model.JOINTS]
    for field in ("position", "velocity", "effort"):
        assert list(getattr(leg, field)) == [getattr(j, field)[i] for i in fl]
    assert leg.foot_force >= 0.0                           # f_n, the foot's normal force
    assert sim.world.time > 0  # free mode steps on its own
    assert got["/imu"].header.frame_id == "base_link" and got["/imu"].linear_acceleration_covariance[0] == 0.0
    assert (got["/odom"].header.frame_id, got["/odom"].child_frame_id) == ("odom", "base_link")     # REP-105


def test_the_simulator_offers_pause_and_reset_under_the_interfaces_names(graph):
    """The node declares ~/pause and ~/reset; monitor, soak and users call interface.SIMULATOR_PAUSE/RESET: the two
    spellings must name the same services, and a pause through the interface's name reaches the node."""
    from std_srvs.srv import SetBool, Trigger
    sim = graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free")])
    probe = graph.add(Node, "probe")
    services = dict(sim.get_service_names_and_types())
    assert services.get(interface.SIMULATOR_PAUSE) == ["std_srvs/srv/SetBool"], sorted(services)
    assert services.get(interface.SIMULATOR_RESET) == ["std_srvs/srv/Trigger"], sorted(services)
    pause = probe.create_client(SetBool, interface.SIMULATOR_PAUSE)
    graph.spin_until(pause.service_is_ready, 20, "the simulator's pause service")
    future = pause.call_async(SetBool.Request(data=True))
    graph.spin_until(future.done, 20, "the pause answer")
    assert future.result().success and sim.paused


def test_live_tf_and_a_latched_tf_static_place_every_link(graph):
    """/tf at the overview rate (odom -> base_link from /odom's pose, then each moving joint from its angle) and
    /tf_static once, transient local, for the four fixed sensor mounts: a subscriber that comes later gets it."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    from tf2_msgs.msg import TFMessage

    from quadruped_description import frames

    graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free")])
    probe = graph.add(Node, "probe")
    tf, odom, joints, static = {}, {}, {}, []
    probe.create_subscription(TFMessage, "/tf", lambda m: tf.setdefault(to_ns(m.transforms[0].header.stamp), m),
                              qos.STATE)
    probe.create_subscription(Odometry, "/odom", lambda m: odom.setdefault(to_ns(m.header.stamp), m), qos.STATE)
    probe.create_subscription(JointState, "/joint_states", lambda m: joints.setdefault(to_ns(m.header.stamp), m),
                              qos.STATE)
    graph.spin_until(lambda: set(tf) & set(odom) & set(joints), 30, "/tf with the /odom and /joint_states it places")
    latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL)
    probe.create_subscription(TFMessage, "/tf_static", static.append, latched)     # after the simulator published
    graph.spin_until(lambda: static, 30, "the latched /tf_static")
    ns = min(set(tf) & set(odom) & set(joints))
    m, o = tf[ns], odom[ns].pose.pose
    assert (m.transforms[0].header.frame_id, m.transforms[0].child_frame_id) == ("odom", "base_link")
    assert m.transforms[0].transform.translation.z == o.position.z
    moving = frames.joint_transforms(list(joints[ns].position), fixed=False)
    assert [(t.header.frame_id, t.child_frame_id) for t in m.transforms[1:]] == [(p, c) for p, c, _, _ in moving]
    for t, (_, _, _, quat) in zip(m.transforms[1:], moving):
        r = t.transform.rotation
        assert (r.x, r.y, r.z, r.w) == pytest.approx(quat, abs=1e-12)
    assert len(static) == 1 and [(t.header.frame_id, t.child_frame_id) for t in static[0].transforms] == [
        (p, c) for p, c, _, _ in frames.fixed_transforms()] and len(static[0].transforms) == 4


def test_imu_reads_the_trunk_acceleration_minus_gravity_in_the_trunk_frame(graph):
    graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free"),
                                              Parameter("overview_period", value=0.002)])
    probe = graph.add(Node, "probe")
    odom, imu = {}, {}
    probe.create_subscription(Odometry, "/odom", lambda m: odom.setdefault(to_ns(m.header.stamp), m), qos.STATE)
    probe.create_subscription(Imu, "/imu", lambda m: imu.setdefault(to_ns(m.header.stamp), m), qos.STATE)
    both = lambda: [ns for ns in imu if ns - 2_000_000 in odom and ns in odom]   # noqa: E731
    graph.spin_until(lambda: len(both()) >= 20, 20, "/imu with /odom of this period and the one before")
    def com_velocity(m):
        """The centre of mass's velocity in odom, from /odom's base_link twist (REP-105: in base_link)."""
        q = m.pose.pose.orientation
        quat = (q.x, q.y, q.z, q.w)
        lin, ang = m.twist.twist.linear, m.twist.twist.angular
        v = rotate(quat, (lin.x, lin.y, lin.z))
        w = rotate(quat, (ang.x, ang.y, ang.z))
        r = rotate(quat, (model.COM_X, 0.0, 0.0))
        return (v[0] + w[1] * r[2] - w[2] * r[1], v[1] + w[2] * r[0] - w[0] * r[2], v[2] + w[0] * r[1] - w[1] * r[0])

    for ns in both():        # the trunk falls (zero gains), then lands: the readings vary
        v0, v1 = (com_velocity(odom[t]) for t in (ns - 2_000_000, ns))
        a = [(b - c) / 0.002 for c, b in zip(v0, v1)]
        q = odom[ns].pose.pose.orientation
        expected = specific_force((q.x, q.y, q.z, q.w), a, model.GRAVITY)
        got = imu[ns].linear_acceleration
        assert (got.x, got.y, got.z) == pytest.approx(expected, abs=1e-6)


def test_clock_every_clock_period_states_every_control_period(graph):
    graph.add(Simulator, parameter_overrides=[Parameter("clock_period", value=0.01)])
    cmd = graph.add(Commander)
    probe = graph.add(Node, "probe")
    clocks = []
    probe.create_subscription(Clock, "/clock", lambda m: clocks.append(to_ns(m.clock)), qos.STATE)
    graph.spin_until(lambda: len(cmd.states) >= 60, 30, "60 lock-step states")
    graph.spin_for(0.2)
    assert [s[0] for s in cmd.states[:60]] == [k * 2_000_000 for k in range(60)]
    steady = [c for c in clocks if c <= cmd.states[59][0]]
    assert all(c % 10_000_000 == 0 for c in steady)                  # no /clock between
    assert set(range(10_000_000, 110_000_000, 10_000_000)) <= set(steady)   # and none missed


def test_lockstep_advances_one_period_per_answer(graph):
    sim = graph.add(Simulator)
    cmd = graph.add(Commander)
    graph.spin_until(lambda: len(cmd.states) >= 50, 30, "50 lock-step states")
    stamps = [s[0] for s in cmd.states[:50]]
    assert stamps == [k * 2_000_000 for k in range(50)]
    # standing under stiff PD: the robot stays up
    assert sim.world.state().base_position[2] > 0.17


def test_no_stamp_repeats_on_tf_clock_or_odom_while_the_world_waits(graph):
    """While nobody answers, the held t = 0 goes out again on the per-leg topics only (for controllers that start
    late); /tf, /clock and /odom get each stamp once, t = 0 at the first step (tf2 warns on a repeated stamp)."""
    from tf2_msgs.msg import TFMessage
    graph.add(Simulator, parameter_overrides=[Parameter("republish_period", value=0.05),
                                              Parameter("overview_period", value=0.002)])
    probe = graph.add(Node, "probe")
    seen = {"/FL/leg_state": [], "/tf": [], "/clock": [], "/odom": []}
    probe.create_subscription(LegState, "/FL/leg_state", lambda m: seen["/FL/leg_state"].append(to_ns(m.header.stamp)), qos.STATE)
    probe.create_subscription(TFMessage, "/tf", lambda m: seen["/tf"].append(to_ns(m.transforms[0].header.stamp)),
                              qos.STATE)
    probe.create_subscription(Clock, "/clock", lambda m: seen["/clock"].append(to_ns(m.clock)), qos.STATE)
    probe.create_subscription(Odometry, "/odom", lambda m: seen["/odom"].append(to_ns(m.header.stamp)), qos.STATE)
    graph.spin_until(lambda: seen["/FL/leg_state"].count(0) >= 3, 30, "t = 0 re-sent on /FL/leg_state")
    assert seen["/tf"] == seen["/clock"] == seen["/odom"] == []          # the world has not stepped
    cmd = graph.add(Commander)
    graph.spin_until(lambda: len(seen["/tf"]) >= 20 and len(cmd.states) >= 20, 30, "20 lock-step periods")
    for topic in ("/tf", "/odom"):
        assert seen[topic][0] == 0 and all(b > a for a, b in zip(seen[topic], seen[topic][1:])), topic
    assert seen["/clock"][0] == 0 and len(set(seen["/clock"])) == len(seen["/clock"])


def test_lockstep_waits_for_every_registered_leg(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"]),
                                                    Parameter("lockstep_timeout", value=30.0)])
    cmd = graph.add(Commander, legs=("FL", "HR"))
    graph.spin_until(lambda: len(cmd.states) >= 10, 30, "10 states")
    # HR stops answering: the simulator must not advance past the state HR has not answered
    cmd.legs = ("FL",)
    t_before = sim.world.time_ns
    graph.spin_for(1.0)
    assert sim.world.time_ns <= t_before + 2_000_000
    assert "HR" in sim.stepper.registered and not sim.stepper.lost


def test_free_running_commands_act_again_after_a_reset(graph):
    """A reset takes sim time back to 0: the commands that answer the new timeline's states must act, not wait
    behind the old timeline's (which stamped the command in force up to the fall: quadruped soak's resets after a
    fall then left every leg without commands and the robot fell again within 0.2 s, over and over)."""
    from std_srvs.srv import Trigger
    sim = graph.add(Simulator, parameter_overrides=[Parameter("mode", value="free"),
                                                    Parameter("realtime_factor", value=0.25)])
    commander = graph.add(Commander)
    graph.spin_until(lambda: sim.world.time > 0.2, 60, "0.2 s of free-running walk")
    reset = commander.create_client(Trigger, interface.SIMULATOR_RESET)
    old_timeline = min(sim.delayed.applied.values())      # the commands in force before the reset, at least this late
    future = reset.call_async(Trigger.Request())
    graph.spin_until(future.done, 20, "the reset")
    commander.answered.clear()              # a leg controller restarts when it sees time go back (leg_node)
    commander.rows.clear()
    acted = []
    set_command = sim.world.set_command
    sim.world.set_command = lambda i, *a: (acted.append((model.LEGS[i], sim.world.time_ns)), set_command(i, *a))
    graph.spin_until(lambda: {leg for leg, _ in acted} == set(model.LEGS) or sim.world.time_ns > old_timeline, 60,
                     "every leg's commands acting after the reset")
    assert {leg for leg, ns in acted if ns < old_timeline} == set(model.LEGS), (old_timeline, acted[:8])
    assert max(sim.delayed.applied.values()) <= sim.world.time_ns


def test_lost_controller_is_reported_and_skipped(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"]),
                                                    Parameter("lockstep_timeout", value=0.3)])
    cmd = graph.add(Commander, legs=("FL", "HR"))
    graph.spin_until(lambda: len(cmd.states) >= 10, 30, "10 states")
    cmd.legs = ("FL",)
    graph.spin_until(lambda: "HR" in sim.stepper.lost, 10, "HR declared lost")
    n = len(cmd.states)
    graph.spin_until(lambda: len(cmd.states) >= n + 20, 10, "stepping without HR")
    cmd.legs = ("FL", "HR")
    graph.spin_until(lambda: "HR" not in sim.stepper.lost, 10, "HR back")


@pytest.mark.parametrize("name,values,kind", [
    (None, [math.nan] + [0.0] * 14, "invalid"),
    ("HR", [0.0] * 15, "invalid"),                                                     # another leg's command
    ("", [0.0] * 15, "invalid"),                                                       # no leg named
    (None, [0.0, 0.0, 5e4] + [0.0] * 12, "invalid"),                                   # absurd stiffness
    (None, [0.0, math.inf] + [0.0] * 13, "invalid"),
    (None, b"\x00\x01\x00\x00" + bytes(11), "undecodable"),                           # cut short
    ("stale", None, "stale stamp"),
    ("future", None, "future stamp"),
])
def test_bad_command_is_rejected_and_previous_stays(graph, name, values, kind):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"]),
                                                    Parameter("lockstep_timeout", value=30.0)])
    cmd = graph.add(Commander, legs=("FL",))
    graph.spin_until(lambda: len(cmd.states) >= 5, 30, "5 states")
    cmd.legs = ()
    graph.spin_for(0.3)          # the last answer lands; the simulator then holds, waiting for FL
    before = (sim.world.q_hat.copy(), sim.world.kp.copy())
    stamp = cmd.get_clock().now().to_msg()
    special = name if name in ("stale", "future") else None
    ns = sim.world.time_ns + {"stale": -2_000_000, "future": 2_000_000}.get(special, 0)
    stamp.sec, stamp.nanosec = divmod(ns, 10**9)
    if special:
        name, values = None, interface.pack_command((0.1, 0.2, 0.3), (0, 0, 0), (1, 1, 1), (0, 0, 0))
    for _ in range(2):   # counted every time, reported once
        cmd.send("FL", stamp, None, None, None, None, name=name, values=values)
    graph.spin_until(lambda: sum(sim.rejected["FL"].values()) >= 2, 10, "the rejections")
    assert sim.rejected["FL"] == {kind: 2}
    assert sim.last_reason["FL"]
    assert np.array_equal(sim.world.q_hat, before[0]) and np.array_equal(sim.world.kp, before[1])


def _lockstep_run(n, ctx_graph):
    rng = np.random.default_rng(7)
    seq = [STAND + rng.normal(0, 0.08, 3) for _ in range(n + 5)]
    ctx_graph.add(Simulator)
    cmd = ctx_graph.add(Commander, script=lambda k, leg: (seq[k], (0, 0, 0), model.STANCE_KP, model.STANCE_KD))
    ctx_graph.spin_until(lambda: len(cmd.states) >= n, 60, f"{n} states")
    return np.array([s[1] for s in cmd.states[:n]])


def test_two_lockstep_runs_are_bit_identical():
    from conftest import Graph
    runs = []
    for _ in range(2):
        g = Graph()
        try:
            runs.append(_lockstep_run(300, g))
        finally:
            g.close()
    assert np.array_equal(runs[0], runs[1])
    assert not np.array_equal(runs[0][0], runs[0][-1])   # it did move

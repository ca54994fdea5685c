"""One owner per leg: the simulator obeys one publisher on each /<LEG>/joint_command (quadruped_sim.ownership);
a spoofer, a second controller started by mistake and a stray publisher are refused, counted, named on
/diagnostics and logged once, and the lock-step trajectory stays bit-identical."""
import bisect
from pathlib import Path

import numpy as np
import pytest
from diagnostic_msgs.msg import DiagnosticArray
from rclpy.node import Node
from rclpy.parameter import Parameter

from leg_controller.leg_controller_node import LegControllerNode
from quadruped_description import interface, model
from quadruped_msgs.msg import LegCommand, LegState, PhaseState
from quadruped_runtime import qos
from quadruped_runtime.stamps import to_ns
from quadruped_sim.ownership import Claim, Ownership
from quadruped_sim.simulator_node import Simulator
from quadruped_testing.harness import LockstepSim
from quadruped_testing.plugin import Graph
from conftest import CONFIG
from test_sim_node import STAND, Commander, leg_command

A, B, C = b"a" * 16, b"b" * 16, b"c" * 16
NAMES = {A: "/fl_controller", B: "/spoofer", C: "/fl_tegotae"}.get


def test_the_first_valid_command_registers_and_only_its_publisher_is_obeyed():
    o = Ownership(model.LEGS)
    assert o.claim("FL", A, NAMES, lambda: False) is Claim.REGISTERED
    assert o.claim("FL", A, NAMES, lambda: pytest.fail("not asked for the owner")) is Claim.OWNER
    assert [o.claim("FL", B, NAMES, lambda: False) for _ in range(3)] == [Claim.REFUSED] * 3
    assert o.refused["FL"] == {B: 3} and o.owner["FL"] == A
    assert o.claim("HL", B, NAMES, lambda: False) is Claim.REGISTERED       # legs are owned one by one


def test_a_hand_over_names_a_node_once_and_a_lost_owner_is_taken_over():
    o = Ownership(model.LEGS)
    o.claim("FL", A, NAMES, lambda: False)
    o.hand_over("FL", "/fl_tegotae")
    assert o.claim("FL", B, NAMES, lambda: False) is Claim.REFUSED         # not the node named
    assert o.claim("FL", C, NAMES, lambda: False) is Claim.HANDED_OVER
    assert o.claim("FL", A, NAMES, lambda: False) is Claim.REFUSED         # the old owner, after the swap
    assert o.claim("FL", A, NAMES, lambda: True) is Claim.TAKEN_OVER       # ... until the new one is lost
    o2 = Ownership(model.LEGS)
    o2.hand_over("HR", "/fl_tegotae")                                     # set before anyone registered
    assert o2.claim("HR", A, NAMES, lambda: False) is Claim.REFUSED
    assert o2.claim("HR", C, NAMES, lambda: False) is Claim.HANDED_OVER


class Spoofer(Node):
    """Answers every FL state with a well-formed command of the current stamp, as a controller would."""

    def __init__(self, name="spoofer", **kw):
        super().__init__(name, **kw)
        self.pub = self.create_publisher(LegCommand, interface.command_topic("FL"), qos.COMMAND)
        self.sent, self.quiet = 0, False
        self.create_subscription(LegState, interface.leg_state_topic("FL"), self._on_state, qos.STATE)
        self.diagnostics = None
        self.create_subscription(DiagnosticArray, interface.DIAGNOSTICS, self._on_diag, qos.COMMAND)

    def _on_state(self, msg):
        if self.quiet:
            return
        self.pub.publish(leg_command("FL", msg.header.stamp, interface.pack_command(STAND, (0, 0, 0), (5, 5, 5), (0, 0, 0))))
        self.sent += 1

    def _on_diag(self, msg):
        for st in msg.status:
            if st.name == "simulator: FL command":
                self.diagnostics = {kv.key: kv.value for kv in st.values}


def _walk(seconds, *extra):
    """A lock-step REF walk of ``seconds`` with the nodes ``extra`` (factories) beside it, in a graph of its
    own: the final world state, the simulator's FL diagnostics and the extra nodes' results."""
    g = Graph()
    try:
        sim = LockstepSim(g)
        sim.add_controllers()
        others = [g.add(f) for f in extra]
        sim.run_for(seconds)
        s = sim.sim.world.state()
        spoofer = next((n for n in others if isinstance(n, Spoofer)), None)
        if spoofer is not None:    # the last /diagnostics the spoofer heard names it
            g.spin_until(lambda: spoofer.diagnostics and any(k.startswith("refused from") for k in spoofer.diagnostics),
                         30, "/diagnostics naming the refused publishers")
        return (np.concatenate([s.position, s.velocity, s.base_position, s.base_orientation, s.foot_force]),
                dict(sim.sim.rejected["FL"]), sim.sim.intake.refused_by_node("FL"),
                spoofer.diagnostics if spoofer else None, [getattr(n, "sent", None) for n in others])
    finally:
        g.close()


def test_a_spoofer_and_a_second_controller_are_refused_and_change_nothing(capfd):
    clean, rejected, _, _, _ = _walk(0.3)
    assert rejected == {}
    second = lambda **kw: LegControllerNode(leg="FL", **kw)    # noqa: E731 - started by mistake, the same name
    attacked, rejected, refused, diag, sent = _walk(0.3, Spoofer, second)
    assert sent[0] >= 150                                  # the spoofer answered every state of 0.3 s
    assert rejected["not the owner"] >= sent[0] + 100      # its commands and the second controller's
    assert refused["/spoofer"] == sent[0] and refused["/leg_controller_FL"] >= 100, refused
    assert diag["owner"] == "/leg_controller_FL" and int(diag["refused from /spoofer"]) > 0, diag
    assert np.array_equal(clean, attacked)                 # bit for bit
    log = capfd.readouterr().err
    assert sum("/spoofer is not FL's owner" in ln for ln in log.splitlines()) == 1, log


def test_owner_parameter_hands_a_leg_over_and_a_lost_owner_is_taken_over(graph):
    sim = graph.add(Simulator, parameter_overrides=[Parameter("wait_for_legs", value=["FL"]),
                                                    Parameter("lockstep_timeout", value=0.3)])
    first = graph.add(LegControllerNode, leg="FL")
    graph.spin_until(lambda: sim.world.time >= 0.05, 60, "FL's controller driving")
    spoofer = graph.add(Spoofer)
    graph.spin_until(lambda: sim.intake.refused_by_node("FL").get("/spoofer", 0) >= 10, 30, "the spoofer refused")
    assert sim.intake.name_of("FL", sim.intake.owners.owner["FL"]) == "/leg_controller_FL"
    r = sim.set_parameters([Parameter("owner.FL", value="spoofer")])[0]        # hand FL over, by name
    assert r.successful and sim.get_parameter("owner.FL").value == "spoofer"
    graph.spin_until(lambda: sim.intake.name_of("FL", sim.intake.owners.owner["FL"]) == "/spoofer", 30, "hand-over")
    assert sim.values["owner.FL"] == "/spoofer"
    t = sim.world.time
    graph.spin_until(lambda: sim.world.time >= t + 0.02, 30, "steps answered by the new owner")
    assert "FL" in sim.stepper.registered and "FL" not in sim.stepper.lost
    # the new owner stops: after lockstep_timeout the leg is lost and the old controller takes it back
    spoofer.quiet = True
    graph.spin_until(lambda: sim.intake.name_of("FL", sim.intake.owners.owner["FL"]) == "/leg_controller_FL", 30,
                     "the lost leg taken over")
    t = sim.world.time
    graph.spin_until(lambda: sim.world.time >= t + 0.02 and "FL" not in sim.stepper.lost, 30, "steps again")
    assert not sim.set_parameters([Parameter("owner.FL", value="no such/ node")])[0].successful
    assert first.active


# the attack begins 0.2 s of sim time into the walk: the recorder records a publisher it cannot name yet (it may be
# the trial's own), and the name of a node that was there before the recorder started reaches it within a discovery
# round; on a slow machine the attacker's first commands at t = 0 were once recorded before it was named
ATTACK_FROM_NS = 200_000_000


class Attacker(Node):
    """Beside a trial: answers every state from ATTACK_FROM_NS on with a NaN command on FL and a well-formed one on
    HR (the current stamp), and publishes std_msgs/String on /HL/joint_command."""

    def __init__(self, **kw):
        from std_msgs.msg import String
        super().__init__("attacker", **kw)
        self.fl = self.create_publisher(LegCommand, interface.command_topic("FL"), qos.COMMAND)
        self.hr = self.create_publisher(LegCommand, interface.command_topic("HR"), qos.COMMAND)
        self.hl = self.create_publisher(String, interface.command_topic("HL"), qos.COMMAND)
        self.String, self.sent = String, 0
        self.create_subscription(LegState, interface.leg_state_topic("FL"), self._on_state, qos.STATE)

    def _on_state(self, msg):
        if to_ns(msg.header.stamp) < ATTACK_FROM_NS:
            return
        good = interface.pack_command(STAND, (0, 0, 0), (5, 5, 5), (0, 0, 0))
        self.fl.publish(leg_command("FL", msg.header.stamp, [float("nan")] + good[1:]))
        self.hr.publish(leg_command("HR", msg.header.stamp, good))
        self.hl.publish(self.String(data="not a command"))
        self.sent += 1


@pytest.mark.graph
def test_an_attacker_beside_a_trial_changes_neither_its_bag_nor_its_trajectory(tmp_path):
    """Two lock-step trials of the 'nodes' layout, the second with an outside process commanding FL (NaN), HR
    (well-formed, current stamps) and HL (another type): the same messages in both bags, byte for byte."""
    import threading

    from quadruped_runners.spec import build
    from quadruped_recorder.bag import read_messages
    from quadruped_runners.bringup import run_graph
    spec = build("ref", duration=1.0, layout="nodes")
    wall_timed = {"/rosout", "/parameter_events", "/diagnostics"}

    def bag(run):
        return sorted((topic, t, data) for topic, _, t, data in read_messages(run.bag) if topic not in wall_timed
                      and not topic.endswith("/transition_event"))

    clean = bag(run_graph(spec, tmp_path / "clean"))
    g = Graph()
    attacker = g.add(Attacker)
    stop = threading.Event()
    spinner = threading.Thread(target=lambda: [g.executor.spin_once(timeout_sec=0.05) for _ in iter(stop.is_set, True)])
    spinner.start()
    try:
        attacked = bag(run_graph(spec, tmp_path / "attacked"))
    finally:
        stop.set()
        spinner.join()
        g.close()
    assert attacker.sent >= 350                      # it answered the walk's states from 0.2 s (1 s = 500)
    assert len(clean) > 5000 and attacked == clean


@pytest.mark.graph
def test_a_controller_restarted_after_a_kill_takes_over_without_a_fall_every_time(processes, graph):
    """Four times, one leg's controller is SIGKILLed mid-walk and a new one started with ros2 run (the same
    name, a new publisher): each takes its leg over once the old one is declared lost, and the robot walks on
    without falling for 3 s of sim time after each."""
    from diagnostic_msgs.msg import DiagnosticArray
    from nav_msgs.msg import Odometry

    from quadruped_analysis.gait_metrics import fell
    from quadruped_description.orientation import roll_pitch_yaw
    from quadruped_runtime import qos

    ref = str(Path(CONFIG) / "ref.yaml")
    # lock-step capped at a tenth of real time: uncapped, the world steps on without a lost leg as soon as the
    # three others answer, and a newly started process must win that race before it can take over (seconds of
    # sim time on three legs and a standing one, where the robot fell in about one run of three); at a quarter,
    # a machine loaded by a second suite started the new process late enough for a fall once (CI run 10)
    processes.start("quadruped_sim", "simulator", "-p", "lockstep_timeout:=0.5", "-p", "realtime_factor:=0.1",
                    name="simulator")
    start = lambda leg, k: processes.start("leg_controller", "leg_controller", "-p", f"leg:={leg}",  # noqa: E731
                                           "--params-file", ref, name=f"leg_{leg}_{k}")
    legs = {leg: start(leg, 0) for leg in model.LEGS}
    probe = graph.add(Commander, legs=())
    trunk = []

    def on_odom(m):
        q = m.pose.pose.orientation
        roll, pitch, _ = roll_pitch_yaw((q.x, q.y, q.z, q.w))
        trunk.append((m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.pose.pose.position.z, roll, pitch))

    probe.create_subscription(Odometry, interface.ODOM, on_odom, qos.STATE)
    lost = {}
    probe.create_subscription(DiagnosticArray, "/diagnostics", lambda m: lost.update(
        {st.name.split()[1]: {kv.key: kv.value for kv in st.values}.get("lost") for st in m.status
         if st.name.endswith(" command")}), qos.COMMAND)
    phases = {leg: [] for leg in model.LEGS}         # (sim s, stance) of every phase state: what a failure shows
    for leg in model.LEGS:
        probe.create_subscription(PhaseState, interface.phase_state_topic(leg), lambda m, leg=leg: phases[leg].append(
            (m.header.stamp.sec + m.header.stamp.nanosec * 1e-9, m.stance)), qos.COMMAND)
    now = lambda: trunk[-1][0] if trunk else 0.0     # noqa: E731

    def before(t_fall):
        """Each leg in stance (S) or swing (.) every 0.05 s of sim time over the 1.5 s before the fall."""
        def at(p, t):
            i = bisect.bisect_right([tt for tt, _ in p], t)
            return "S" if i and p[i - 1][1] else "."
        return {leg: "".join(at(p, t) for t in np.arange(t_fall - 1.5, t_fall, 0.05)) for leg, p in phases.items()}

    graph.spin_until(lambda: now() >= 2.0, 120, "2 s of walking")
    for k, leg in enumerate(("FL", "HR", "FR", "HL"), start=1):
        legs[leg].kill()
        legs[leg].wait(10)
        t_kill = now()
        graph.spin_until(lambda: lost.get(leg) == "True", 60, f"{leg} declared lost")
        legs[leg] = start(leg, k)
        graph.spin_until(lambda: lost.get(leg) == "False", 120, f"{leg}'s new controller taking over")
        t_back = now()
        graph.spin_until(lambda: now() >= t_back + 3.0, 300, f"3 s after {leg}'s new controller took over")
        t, z, roll, pitch = zip(*[row for row in trunk if row[0] >= t_kill])
        down, i = fell(z, roll, pitch)
        assert not down, dict(leg=leg, k=k, killed=t_kill, taken_over=t_back, fell=t[i], z=min(z),
                              roll=max(map(abs, roll)), pitch=max(map(abs, pitch)), stance_before=before(t[i]))

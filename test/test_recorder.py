"""The recorder in-process: a topic published with two types, and matching before a trial starts."""
import pytest
import yaml
from rclpy.parameter import Parameter
from quadruped_msgs.msg import LegCommand
from sensor_msgs.msg import JointState
from std_msgs.msg import String

from quadruped_recorder.bag import info
from quadruped_recorder.recorder_node import Recorder
from quadruped_runtime import qos


@pytest.fixture
def other():
    """A second participant (its own context): Fast DDS refuses two types on one topic in one."""
    from conftest import Graph
    g = Graph()
    try:
        yield g
    finally:
        g.close()


def _publisher_node(graph, name, msg_type, topic="/FL/joint_command"):
    from rclpy.node import Node

    class P(Node):
        def __init__(self, **kw):
            super().__init__(name, **kw)
            self.pub = self.create_publisher(msg_type, topic, qos.COMMAND)
    return graph.add(P)


def test_an_intruder_type_does_not_take_the_topic_from_the_declared_one(graph, other, tmp_path):
    """A std_msgs/String publisher on /FL/joint_command, present before the recorder starts and before
    the real publisher: the bag records the graph's own LegCommand (declared by default, as `ros2 run
    quadruped_recorder recorder` starts it), every one of them, and says why."""
    intruder = _publisher_node(other, "intruder", String)
    graph.spin_for(0.3)
    rec = graph.add(Recorder, parameter_overrides=[Parameter("out", value=str(tmp_path / "bag"))])  # types: the graph's
    graph.spin_for(0.3)
    assert "/FL/joint_command" not in rec.recording()          # only the intruder's type so far: wait
    real = _publisher_node(graph, "leg_controller_FL", LegCommand)
    graph.spin_until(lambda: (rec._discover() or True) and "/FL/joint_command" in rec.recording() and rec.matched(),
                     10, "the recorder subscribed to the declared type and matched its publisher")
    for k in range(20):
        intruder.pub.publish(String(data=f"noise {k}"))
        m = LegCommand(leg="FL")
        m.header.stamp.sec = k + 1
        real.pub.publish(m)
    graph.spin_until(lambda: rec.bag.received >= 20, 10, "20 commands recorded")
    graph.spin_for(0.2)
    assert "/FL/joint_command" in rec.problems and "std_msgs/msg/String" in rec.problems["/FL/joint_command"]
    rec.close()
    topics = info(tmp_path / "bag")["topics"]
    assert topics["/FL/joint_command"]["type"] == "quadruped_msgs/msg/LegCommand"
    assert topics["/FL/joint_command"]["count"] == 20


def test_without_a_declared_type_a_topic_with_two_types_is_not_recorded(graph, other, tmp_path):
    _publisher_node(other, "intruder", String, topic="/not_the_graphs")     # a topic outside the interface
    _publisher_node(graph, "someone", JointState, topic="/not_the_graphs")
    graph.spin_for(0.3)
    rec = graph.add(Recorder, parameter_overrides=[Parameter("out", value=str(tmp_path / "bag"))])
    graph.spin_until(lambda: (rec._discover() or True) and "/not_the_graphs" in rec.problems, 10,
                     "the conflict reported")
    assert "/not_the_graphs" not in rec.recording() and "not recorded" in rec.problems["/not_the_graphs"]
    rec.close()


def test_the_bag_file_is_in_log_time_order_even_when_messages_come_late(tmp_path):
    from quadruped_recorder.bag import BagWriter, read_messages
    w = BagWriter(tmp_path / "bag", reorder_window_ns=100)
    w.add_topic("/a", "std_msgs/msg/String", [])
    w.add_topic("/b", "std_msgs/msg/String", [])
    data = bytes([0, 1, 0, 0, 2, 0, 0, 0, 120, 0, 0, 0])        # a CDR std_msgs/String "x"
    for t in (50, 10, 30, 400, 220, 1000, 5, 990):           # 220 (and 5) come after later ones were written
        w.write("/a" if t % 20 else "/b", data, t)
    assert w.late >= 1
    w.close()
    times = [t for _, _, t, _ in read_messages(tmp_path / "bag")]
    assert times == sorted(times) and len(times) == 8


def test_reindex_gives_a_killed_bag_its_summary_back(tmp_path, capsys):
    """A bag cut off as a SIGKILL leaves it (no summary, a torn last chunk): `quadruped bag reindex` rewrites it
    with every message of its complete chunks, and the seeking reader (make_reader) opens it."""
    import shutil

    from mcap.reader import make_reader

    from quadruped_recorder.bag import BagWriter
    from quadruped_trials.cli import main as cli
    w = BagWriter(tmp_path / "live", reorder_window_ns=0, chunk_size=64)
    w.add_topic("/a", "std_msgs/msg/String", [{"history": "keep_last", "depth": 10}])
    data = bytes([0, 1, 0, 0, 2, 0, 0, 0, 120, 0, 0, 0])
    for t in range(100):
        w.write("/a", data, t)
    on_disk = w.on_disk
    killed = tmp_path / "killed"
    shutil.copytree(tmp_path / "live", killed)          # what the disk holds before close: no summary
    mcap = next(killed.glob("*.mcap"))
    mcap.write_bytes(mcap.read_bytes() + b"\x06\x00\x00")      # and a torn record after the last chunk
    w.close()
    with open(mcap, "rb") as f, pytest.raises(Exception):
        make_reader(f).get_summary().statistics
    assert cli(["bag", "reindex", str(killed)]) == 0
    assert f"{on_disk} messages" in capsys.readouterr().out
    mcaps = list(killed.glob("*.mcap"))                 # one file, named for the bag it now is
    assert [m.name for m in mcaps] == ["killed_0.mcap"]
    with open(mcaps[0], "rb") as f:
        summary = make_reader(f).get_summary()
    assert summary.statistics.message_count == on_disk > 0
    assert yaml.safe_load(next(iter(summary.channels.values())).metadata["offered_qos_profiles"]) == \
        [{"history": "keep_last", "depth": 10}]
    assert cli(["bag", "reindex", str(tmp_path / "nothing")]) == 2


def test_report_names_a_bag_of_the_old_labelled_layout_in_one_line(tmp_path, capsys):
    """A bag recorded before quadruped_msgs (per-leg topics as labelled JointState) is refused by name, exit 2."""
    from rclpy.serialization import serialize_message

    from quadruped_recorder.bag import BagWriter
    from quadruped_trials.cli import main as cli

    w = BagWriter(tmp_path / "old", reorder_window_ns=0)
    w.add_topic("/FL/phase_state", "sensor_msgs/msg/JointState", [])
    old = JointState(name=["stance", "phi"], position=[1.0, 0.5])
    old.header.stamp.nanosec = 2_000_000
    w.write("/FL/phase_state", serialize_message(old), 2_000_000)
    w.close()
    assert cli(["report", str(tmp_path / "old"), "--out", str(tmp_path / "report")]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "recorded before quadruped_msgs" in err[0] and "/FL/phase_state" in err[0], err
    assert not (tmp_path / "report" / "summary.json").exists()


def test_with_publishers_named_only_their_messages_enter_the_bag(graph, tmp_path):
    """publishers: [/leg_controller_FL] (as a trial names its nodes): a second LegCommand publisher on the same
    topic, /spoofer, is not recorded, and is counted by name; 1,500 messages of the named one, sent in bursts,
    are all in the bag (LeanExecutor's batches and the EventsExecutor drain the sender-aware subscription)."""
    from quadruped_description import interface
    from quadruped_recorder.bag import read_messages
    from builtin_interfaces.msg import Time

    from conftest import leg_command
    rec = graph.add(Recorder, parameter_overrides=[Parameter("out", value=str(tmp_path / "bag")),
                                                   Parameter("publishers", value=["leg_controller_FL"]),
                                                   Parameter("batch_period", value=0.05)])
    real = _publisher_node(graph, "leg_controller_FL", LegCommand)
    spoofer = _publisher_node(graph, "spoofer", LegCommand)
    graph.spin_until(lambda: (rec._discover() or True) and "/FL/joint_command" in rec.recording() and rec.matched(),
                     10, "the recorder subscribed and matched both publishers")
    values = interface.pack_command((0.1, 0.2, 0.3), (0, 0, 0), (1, 1, 1), (0, 0, 0))
    for k in range(1500):
        stamp = Time()
        stamp.sec, stamp.nanosec = divmod(2_000_000 * (k + 1), 10**9)
        real.pub.publish(leg_command("FL", stamp, values))
        spoofer.pub.publish(leg_command("FL", stamp, values))
        if k % 500 == 499:
            graph.spin_for(0.1)
    graph.spin_until(lambda: rec.bag.received >= 1500 and rec.foreign.get("/spoofer", 0) >= 1500, 60,
                     "every message of both")
    graph.spin_for(0.3)
    rec.close()
    assert rec.foreign["/spoofer"] >= 1500        # its 1,500 commands (and its node's /parameter_events)
    got = [t for topic, _, t, _ in read_messages(tmp_path / "bag") if topic == "/FL/joint_command"]
    assert len(got) == 1500, (len(got), len(set(got)), got[:5])


def test_a_publisher_listed_before_its_node_is_named_is_recorded_and_named_later(graph, tmp_path):
    """Discovery can list a publisher before the name of its node (rmw_dds_common then says _NODE_NAME_UNKNOWN_):
    with publishers named, such a publisher's messages are recorded (it may be the trial's own) and the graph
    is asked again until it names the node; the placeholder is never taken for an outside node."""
    from types import SimpleNamespace

    from quadruped_description import interface
    from quadruped_recorder.bag import read_messages
    from quadruped_runtime.senders import sender_node
    from builtin_interfaces.msg import Time

    from conftest import leg_command
    rec = graph.add(Recorder, parameter_overrides=[Parameter("out", value=str(tmp_path / "bag")),
                                                   Parameter("publishers", value=["leg_controller_FL"]),
                                                   Parameter("batch_period", value=0.05)])
    real = _publisher_node(graph, "leg_controller_FL", LegCommand)
    graph.spin_until(lambda: (rec._discover() or True) and "/FL/joint_command" in rec.recording() and rec.matched(),
                     10, "the recorder subscribed and matched the publisher")
    graph_says, asked = rec.get_publishers_info_by_topic, []

    def early(topic):               # the first three answers list the endpoint without its node's name
        asked.append(topic)
        infos = graph_says(topic)
        if len(asked) > 3:
            return infos
        return [SimpleNamespace(node_name="_NODE_NAME_UNKNOWN_", node_namespace="_NODE_NAMESPACE_UNKNOWN_",
                                endpoint_gid=i.endpoint_gid, topic_type=i.topic_type) for i in infos]
    rec.get_publishers_info_by_topic = early
    values = interface.pack_command((0.1, 0.2, 0.3), (0, 0, 0), (1, 1, 1), (0, 0, 0))
    for k in range(300):
        stamp = Time()
        stamp.sec, stamp.nanosec = divmod(2_000_000 * (k + 1), 10**9)
        real.pub.publish(leg_command("FL", stamp, values))
        if k % 50 == 49:
            graph.spin_for(0.15)    # longer than ASK_GRAPH_EVERY: the graph is asked again
    graph.spin_until(lambda: rec.bag.received >= 300, 60, "every message")
    rec.close()
    assert len(asked) > 3, asked
    assert not any("UNKNOWN" in node for node in [*rec.foreign, *rec._senders.values()]), (rec.foreign, rec._senders)
    assert "/leg_controller_FL" in rec._senders.values() and "/leg_controller_FL" not in rec.foreign
    assert len([t for topic, _, t, _ in read_messages(tmp_path / "bag") if topic == "/FL/joint_command"]) == 300
    assert sender_node(SimpleNamespace(node_name="_NODE_NAME_UNKNOWN_", node_namespace="/")) is None
    assert sender_node(SimpleNamespace(node_name="n", node_namespace="/")) == "/n"
    assert sender_node(SimpleNamespace(node_name="n", node_namespace="/ns")) == "/ns/n"


def test_timelines_put_a_reset_run_after_the_one_before():
    """The simulator's reset takes sim time back to 0: log time goes on one period after the old run's newest
    stamp; a late message of the old run keeps the old offset; the other authorities join the new timeline."""
    from quadruped_recorder.timelines import Timelines
    ms = 1_000_000
    tl = Timelines(("/clock", "/odom"), step_ns=2 * ms, slack_ns=500 * ms)
    assert [tl.place("/clock", t * ms) for t in (0, 1000, 3000)] == [(0, 0), (1000 * ms, 0), (3000 * ms, 0)]
    assert tl.place("/odom", 3000 * ms) == (3000 * ms, 0)
    assert tl.place("/FL/joint_command", 3000 * ms) == (3000 * ms, 0)
    assert tl.place("/odom", 0) == (3002 * ms, 1) and tl.resets == 1        # /odom went back: a new run
    assert tl.place("/FL/joint_command", 2990 * ms) == (2990 * ms, 0)       # the old run's, arriving late
    assert tl.place("/clock", 3000 * ms) == (3000 * ms, 0)                  # /clock not yet back: still old
    assert tl.place("/clock", 0) == (3002 * ms, 1) and tl.resets == 1       # now it joins the new run
    assert tl.place("/FL/joint_command", 2 * ms) == (3004 * ms, 1)          # the new run's command
    assert tl.place("/odom", 2 * ms) == (3004 * ms, 1)
    assert tl.place("/odom", 0) == (3006 * ms, 2) and tl.resets == 2        # a second reset, 2 ms in


def test_a_bag_across_a_simulator_reset_never_goes_back_in_log_time(graph, tmp_path):
    """Sim time 0..1 s, a reset, 0..1 s again, as the simulator publishes /clock: the bag holds both runs one
    after the other (log time 0..2.002 s in file order), and each message's own stamp is the simulator's."""
    from rclpy.node import Node
    from rclpy.serialization import deserialize_message
    from rosgraph_msgs.msg import Clock
    from quadruped_description import interface
    from quadruped_recorder.bag import read_messages

    class Sim(Node):
        def __init__(self, **kw):
            super().__init__("simulator", **kw)
            self.pub = self.create_publisher(Clock, interface.CLOCK, qos.STATE)
    rec = graph.add(Recorder, parameter_overrides=[Parameter("out", value=str(tmp_path / "bag"))])
    sim = graph.add(Sim)
    graph.spin_until(lambda: (rec._discover() or True) and interface.CLOCK in rec.recording() and rec.matched(),
                     10, "the recorder subscribed to /clock")
    for run in range(2):
        for k in range(501):
            m = Clock()
            m.clock.sec, m.clock.nanosec = divmod(2_000_000 * k, 10**9)
            sim.pub.publish(m)
            if k % 100 == 99:
                graph.spin_for(0.05)
        graph.spin_until(lambda: rec.newest.get(interface.CLOCK) == (run, 1_000_000_000), 30, f"run {run} recorded")
    rec.close()
    got = [(t, deserialize_message(d, Clock).clock) for topic, _, t, d in read_messages(tmp_path / "bag")
           if topic == interface.CLOCK]
    log = [t for t, _ in got]
    assert len(log) == 1002 and log == sorted(log) and len(set(log)) == 1002
    assert log[0] == 0 and log[500] == 1_000_000_000 and log[501] == 1_002_000_000 and log[-1] == 2_002_000_000
    assert (got[500][1].sec, got[501][1].sec, got[501][1].nanosec, got[-1][1].sec) == (1, 0, 0, 1)   # the stamps
    assert rec.timelines.resets == 1 and rec.bag.late == 0

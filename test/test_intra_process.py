"""In-process delivery (quadruped_runtime.intra_process): the bytes DDS would carry, QoS as DDS applies it,
and DDS for everyone as soon as a subscriber elsewhere is matched."""
import rclpy
from rclpy.node import Node
from rclpy.qos import QoSProfile, ReliabilityPolicy
from rclpy.serialization import serialize_message
from sensor_msgs.msg import JointState

from quadruped_runtime import intra_process
from quadruped_runtime.cdr import zero_padding
from quadruped_runtime.intra_process import IntraProcess

RELIABLE = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE)


def _pair(graph, sub_qos=RELIABLE, pub_qos=RELIABLE, raw=False):
    a, b = graph.add(Node, "intra_a"), graph.add(Node, "intra_b")
    pub = a.create_publisher(JointState, "/intra_probe", pub_qos)
    got = []
    b.create_subscription(JointState, "/intra_probe", got.append, sub_qos, raw=raw)
    group = IntraProcess(graph.executor)
    group.add(a)
    group.add(b)
    return pub, got, group


def _counting_dds(monkeypatch):
    sent = []
    plain = intra_process._plain_publish
    monkeypatch.setattr(intra_process, "_plain_publish", lambda pub, msg: (sent.append(pub.topic_name), plain(pub, msg)))
    return sent


def test_a_message_goes_in_process_as_the_bytes_dds_would_carry(graph, monkeypatch):
    sent = _counting_dds(monkeypatch)
    pub, got, group = _pair(graph, raw=True)
    try:
        msg = JointState(name=["a"], position=[0.0])
        expected = []
        for k in range(3):
            msg.position = [0.1 * k]           # the publisher reuses its message: each delivery is a snapshot
            msg.header.stamp.nanosec = k
            expected.append(zero_padding(msg, serialize_message(msg)))
            pub.publish(msg)
        graph.spin_until(lambda: len(got) == 3, 10, "three messages")
        assert got == expected and "/intra_probe" not in sent and group.delivered == 3
        assert intra_process.delivered_here(pub)
    finally:
        group.close()


def test_a_subscription_for_objects_gets_equal_copies(graph):
    pub, got, group = _pair(graph)
    try:
        msg = JointState(name=["a"], position=[1.5])
        pub.publish(msg)
        msg.position = [2.5]
        graph.spin_until(lambda: len(got) == 1, 10, "a message")
        assert list(got[0].position) == [1.5] and got[0] is not msg
    finally:
        group.close()


def test_keep_last_depth_drops_the_oldest_waiting(graph):
    pub, got, group = _pair(graph, sub_qos=QoSProfile(depth=2, reliability=ReliabilityPolicy.RELIABLE))
    try:
        for k in range(5):                    # published before the executor runs: only the last two wait
            pub.publish(JointState(position=[float(k)]))
        graph.spin_until(lambda: len(got) == 2, 10, "two messages")
        for _ in range(20):
            graph.executor.spin_once(timeout_sec=0.01)
        assert [m.position[0] for m in got] == [3.0, 4.0]
    finally:
        group.close()


def test_an_incompatible_qos_gets_nothing(graph, monkeypatch):
    best_effort = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT)
    pub, got, group = _pair(graph, pub_qos=best_effort)       # a reliable subscription, a best-effort offer
    try:
        pub.publish(JointState(position=[1.0]))
        for _ in range(20):
            graph.executor.spin_once(timeout_sec=0.01)
        assert got == [] and group.delivered == 0
    finally:
        group.close()


def test_a_subscriber_elsewhere_makes_it_go_through_dds_for_everyone(graph, monkeypatch):
    sent = _counting_dds(monkeypatch)
    pub, got, group = _pair(graph)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    from quadruped_runtime.executor import make_executor
    outside = Node("intra_outside", context=ctx)        # not in the group: as if in another process
    far = []
    outside.create_subscription(JointState, "/intra_probe", far.append, RELIABLE)
    ex = make_executor(ctx)
    ex.add_node(outside)
    try:
        graph.spin_until(lambda: pub.get_subscription_count() >= 2, 20, "both subscriptions to match")
        for k in range(3):
            pub.publish(JointState(position=[float(k)]))

        def both():
            ex.spin_once(timeout_sec=0.01)
            return len(got) >= 3 and len(far) >= 3
        graph.spin_until(both, 20, "three messages at each subscriber")
        for _ in range(20):
            graph.executor.spin_once(timeout_sec=0.01)
            ex.spin_once(timeout_sec=0.01)
        assert [m.position[0] for m in got] == [0.0, 1.0, 2.0]     # once each: DDS only, not also in-process
        assert [m.position[0] for m in far] == [0.0, 1.0, 2.0]
        assert [t for t in sent if t == "/intra_probe"] == ["/intra_probe"] * 3 and group.delivered == 0
        assert not intra_process.delivered_here(pub)
    finally:
        group.close()
        outside.destroy_node()
        ex.shutdown()
        rclpy.try_shutdown(context=ctx)


def test_nothing_of_rclpy_is_patched_and_a_closed_group_leaves_its_nodes_as_they_were(graph):
    """In-process delivery goes through the group's own nodes and publishers (attributes on those instances):
    rclpy's classes are untouched, a node in no group publishes as rclpy does, and close() takes it all back."""
    from rclpy.publisher import Publisher
    plain = (Publisher.publish, Node.create_publisher, Node.create_subscription, Node.destroy_subscription)
    pub, got, group = _pair(graph)
    outsider = graph.add(Node, "intra_outsider")
    other = outsider.create_publisher(JointState, "/intra_other", RELIABLE)
    a = group.nodes[0]
    late = a.create_publisher(JointState, "/intra_late", RELIABLE)   # created after the node joined
    try:
        assert (Publisher.publish, Node.create_publisher, Node.create_subscription, Node.destroy_subscription) == plain
        assert "publish" in vars(pub) and "publish" in vars(late) and "publish" not in vars(other)
        pub.publish(JointState(position=[1.0]))
        graph.spin_until(lambda: len(got) == 1, 10, "a message")
        assert intra_process.delivered_here(pub) and not intra_process.delivered_here(other)
    finally:
        group.close()
    assert "publish" not in vars(pub) and "publish" not in vars(late) and "create_publisher" not in vars(a)
    assert not intra_process.delivered_here(pub)


def test_an_inactive_lifecycle_publisher_delivers_nothing_in_process(graph):
    from rclpy.lifecycle import LifecycleNode
    a, b = graph.add(LifecycleNode, "intra_life_a"), graph.add(Node, "intra_life_b")
    got = []
    b.create_subscription(JointState, "/intra_life", got.append, RELIABLE)
    group = IntraProcess(graph.executor)
    group.add(a)
    group.add(b)
    try:
        pub = a.create_lifecycle_publisher(JointState, "/intra_life", RELIABLE)
        pub.publish(JointState(position=[1.0]))           # unconfigured, inactive: dropped, as rclpy drops it
        for _ in range(20):
            graph.executor.spin_once(timeout_sec=0.01)
        assert got == [] and group.delivered == 0
        pub.on_activate(None)
        pub.publish(JointState(position=[2.0]))
        graph.spin_until(lambda: len(got) == 1, 10, "a message once active")
        assert got[0].position[0] == 2.0 and group.delivered == 1
    finally:
        group.close()


def test_deliver_now_delivers_from_the_callers_callback_what_waits_for_its_task(graph):
    """What the simulator's free-running tick does before it steps a composed graph (simulator_node)."""
    pub, got, group = _pair(graph)
    try:
        intra_process.deliver_now()                        # what earlier tests' groups may have left waiting
        for k in range(3):
            pub.publish(JointState(position=[float(k)]))
        assert got == []                                   # queued for a task not yet run
        assert intra_process.deliver_now() == 3 and [m.position[0] for m in got] == [0.0, 1.0, 2.0]
        for _ in range(5):
            graph.executor.spin_once(timeout_sec=0.01)    # the task then finds nothing left
        assert len(got) == 3 and intra_process.deliver_now() == 0
    finally:
        group.close()


def test_a_subscription_of_no_known_node_means_dds_until_discovery_says_whose_it_is(graph, monkeypatch):
    """rmw lists a subscription whose node discovery has not (or no longer) told as _NODE_NAME_UNKNOWN_ (a context
    just shut down in this process left such ones for seconds): DDS for now, asked again every half second, and
    in-process as soon as it is gone, though the matched count has not changed."""
    from types import SimpleNamespace
    sent = _counting_dds(monkeypatch)
    pub, got, group = _pair(graph)
    a = group.nodes[0]
    real = a.get_subscriptions_info_by_topic
    ghost = [SimpleNamespace(node_namespace="_NODE_NAMESPACE_UNKNOWN_", node_name="_NODE_NAME_UNKNOWN_")]
    monkeypatch.setattr(a, "get_subscriptions_info_by_topic", lambda topic: real(topic) + ghost)
    monkeypatch.setattr(intra_process, "_UNSURE_RECHECK", 0.0)
    try:
        graph.spin_until(lambda: pub.get_subscription_count() >= 1, 20, "the subscription to match")
        pub.publish(JointState(position=[0.0]))
        assert sent.count("/intra_probe") == 1 and not intra_process.delivered_here(pub)
        pub.publish(JointState(position=[1.0]))          # asked again: still there
        assert sent.count("/intra_probe") == 2
        ghost.clear()
        pub.publish(JointState(position=[2.0]))          # gone: in-process from now on
        assert sent.count("/intra_probe") == 2 and intra_process.delivered_here(pub)
        graph.spin_until(lambda: len(got) == 3, 10, "three messages")
        assert sorted(m.position[0] for m in got) == [0.0, 1.0, 2.0]
    finally:
        group.close()

"""quadruped_runtime.rclpy_compat: every workaround of rclpy 7.1.6 still works, and each test fails once rclpy
offers the public way (then the workaround can go)."""
from rclpy.node import Node
from rclpy.parameter import Parameter
from std_msgs.msg import String

from quadruped_runtime import rclpy_compat as compat


def test_the_installed_rclpy_is_the_one_written_for():
    assert compat.differences() == [], "see quadruped_runtime/rclpy_compat.py for what each difference affects"


def test_parameter_overrides_and_declared_names(graph):
    node = graph.add(Node, "compat_params", parameter_overrides=[Parameter("chi", value=12.0)],
                     allow_undeclared_parameters=False)
    assert compat.parameter_overrides(node)["chi"].value == 12.0
    node.declare_parameter("omega", 1.0)
    assert "omega" in compat.declared(node) and "chi" not in compat.declared(node)
    assert not hasattr(Node, "get_parameter_overrides"), "rclpy has a public way now: use it in rclpy_compat"


def test_message_only_tells_the_callbacks_apart(graph):
    node = graph.add(Node, "compat_subs")
    plain = node.create_subscription(String, "/compat_a", lambda m: None, 10)
    with_info = node.create_subscription(String, "/compat_b", lambda m, info: None, 10)
    assert compat.message_only(plain) and not compat.message_only(with_info)


def test_the_message_info_has_no_publisher_gid_so_rcl_is_taken_through_ctypes(graph):
    """rclpy 7.1.6's MessageInfo carries timestamps only (and its EventsExecutor delivers none: a stock executor
    spins this node); ``Rcl`` takes with rcl's own rmw_message_info_t. Once rclpy's info has publisher_gid
    (ros2/rclpy#1466) this fails: senders.py can use it instead."""
    from rclpy.executors import SingleThreadedExecutor
    node = Node("compat_gid", context=graph.context)
    ex = SingleThreadedExecutor(context=graph.context)
    ex.add_node(node)
    try:
        infos = []
        node.create_subscription(String, "/compat_gid", lambda m, info: infos.append(info), 10)
        pub = node.create_publisher(String, "/compat_gid", 10)
        pub.publish(String(data="x"))
        for _ in range(200):
            if infos:
                break
            ex.spin_once(timeout_sec=0.05)
        assert infos, "no message in 10 s"
        assert "publisher_gid" not in infos[0], "rclpy gives the publisher GID now: drop rclpy_compat.Rcl"
        gid = compat.publisher_gid(pub)             # the ctypes binding still works: the graph's own GID
        listed = [bytes(i.endpoint_gid)[:compat.GID_SIZE] for i in node.get_publishers_info_by_topic("/compat_gid")]
        assert gid in listed
    finally:
        ex.shutdown()
        node.destroy_node()


def test_the_executor_internals_leanexecutor_uses_are_there(graph):
    from rclpy.executors import SingleThreadedExecutor
    ex = SingleThreadedExecutor(context=graph.context)
    try:
        with compat.executor_tasks(ex) as tasks:
            assert isinstance(tasks, list)
        assert len(compat.own_guards(ex)) == 2
    finally:
        ex.shutdown()


def test_an_events_executor_is_made_without_faulthandler_trouble(graph):
    ex = compat.events_executor(graph.context)
    assert hasattr(ex, "spin_once")
    ex.shutdown()


def test_a_destroyed_lifecycle_node_leaves_the_graph_only_once_released(graph):
    """rclpy 7.1.6: destroy_node leaves a LifecycleNode's state machine, which holds the node handle, so the node
    stays listed (and matched) until the garbage collector frees it; ``release`` destroys it at once. Fails once
    destroy_node alone is enough (then release can go)."""
    from rclpy.lifecycle import LifecycleNode
    observer = graph.add(Node, "compat_observer")
    listed = lambda name: any(n == name for n, _ in observer.get_node_names_and_namespaces())  # noqa: E731
    kept = LifecycleNode("compat_kept_lifecycle", context=graph.context)     # referenced: no collector frees it
    graph.spin_until(lambda: listed("compat_kept_lifecycle"), 60, "the lifecycle node in the graph")
    kept.destroy_node()
    graph.spin_for(2.0)
    assert listed("compat_kept_lifecycle"), "destroy_node is enough now: rclpy_compat.release can go"
    compat.release(kept)
    graph.spin_until(lambda: not listed("compat_kept_lifecycle"), 60, "the released node out of the graph")

"""The executors: rclpy's EventsExecutor (every node's default) and LeanExecutor, a drop-in for rclpy's
SingleThreadedExecutor (timers, subscriptions, services, clients, futures, coroutine callbacks), whose
batched mode drains every queue; spin_forever fires timers on the EventsExecutor."""
import time

import pytest
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.node import Node
from std_msgs.msg import Int32
from std_srvs.srv import Trigger

from quadruped_runtime.executor import LeanExecutor, make_executor, spin_forever


def test_the_graph_fixture_runs_on_the_nodes_executor(graph, monkeypatch):
    from rclpy.experimental import EventsExecutor
    assert type(graph.executor) is type(EventsExecutor(context=graph.context))
    monkeypatch.setenv("QUADRUPED_EXECUTOR", "lean")
    assert isinstance(make_executor(graph.context), LeanExecutor)


@pytest.mark.parametrize("kind", ["events", "lean"])
def test_spin_forever_fires_timers_until_shutdown(kind, monkeypatch):
    """rclpy 7.1.6's EventsExecutor.spin() never fires a timer (0 ticks in 10 s, measured); spin_forever does."""
    monkeypatch.setenv("QUADRUPED_EXECUTOR", kind)
    ctx = rclpy.Context()
    rclpy.init(context=ctx)
    node = Node("spin_probe", context=ctx)
    ticks = []

    def tick():
        ticks.append(1)
        if len(ticks) == 5:
            ctx.try_shutdown()
    node.create_timer(0.02, tick, clock=Clock(clock_type=ClockType.STEADY_TIME))
    ex = make_executor(ctx)
    ex.add_node(node)
    try:
        spin_forever(ex)              # returns once the context is shut down
    finally:
        node.destroy_node()
        rclpy.try_shutdown(context=ctx)
    assert len(ticks) == 5


@pytest.mark.parametrize("kind", ["events", "lean"])
def test_timers_subscriptions_services_clients(kind, graph, monkeypatch):
    monkeypatch.setenv("QUADRUPED_EXECUTOR", kind)
    graph.executor = make_executor(graph.context)
    node = graph.add(Node, "exec_probe")
    got, ticks = [], []

    def on_msg(msg):
        got.append(msg.data)

    _exercise(graph, node, on_msg, got, ticks)


def test_lean_runs_coroutine_callbacks(graph, monkeypatch):
    """LeanExecutor hands a coroutine callback to rclpy's Task machinery. (rclpy 7.1.6's EventsExecutor
    never awaits a coroutine subscription callback: none of the project's nodes has one.)"""
    monkeypatch.setenv("QUADRUPED_EXECUTOR", "lean")
    graph.executor = make_executor(graph.context)
    node = graph.add(Node, "exec_probe")
    got, ticks = [], []

    async def on_msg(msg):            # a coroutine callback goes through rclpy's Task machinery
        got.append(msg.data)

    _exercise(graph, node, on_msg, got, ticks)


def _exercise(graph, node, on_msg, got, ticks):

    node.create_subscription(Int32, "/exec_probe", on_msg, 10)
    pub = node.create_publisher(Int32, "/exec_probe", 10)
    node.create_timer(0.01, lambda: ticks.append(1))

    def on_trigger(request, response):
        response.success, response.message = True, "triggered"
        return response

    node.create_service(Trigger, "/exec_probe/trigger", on_trigger)
    client = node.create_client(Trigger, "/exec_probe/trigger")
    assert client.wait_for_service(timeout_sec=10)
    future = client.call_async(Trigger.Request())
    graph.executor.spin_until_future_complete(future, timeout_sec=10)
    assert future.done() and future.result().message == "triggered"
    graph.spin_until(lambda: pub.get_subscription_count() >= 1, 10, "the subscription to match")
    for k in range(3):
        pub.publish(Int32(data=k))
    graph.spin_until(lambda: got == [0, 1, 2], 10, "three messages, in order")
    graph.spin_until(lambda: len(ticks) >= 3, 10, "three timer ticks")


def test_batched_mode_takes_every_queued_message_in_one_spin(graph):
    sender = graph.add(Node, "batch_sender")
    pub = sender.create_publisher(Int32, "/batch_probe", 100)
    receiver = Node("batch_receiver", context=graph.context)
    got = []
    receiver.create_subscription(Int32, "/batch_probe", lambda m: got.append(m.data), 100)
    ex = LeanExecutor(context=graph.context, batch=0.001)
    ex.add_node(receiver)
    try:
        end = time.monotonic() + 10
        while pub.get_subscription_count() < 1:
            assert time.monotonic() < end, "the subscription did not match"
            ex.spin_once(timeout_sec=0.05)
        for k in range(20):
            pub.publish(Int32(data=k))
        time.sleep(0.2)                 # all 20 are queued now
        ex.spin_once(timeout_sec=1.0)   # one wait, one ready subscription: drained
        assert got == list(range(20))
    finally:
        ex.remove_node(receiver)
        receiver.destroy_node()
        ex.shutdown()


def test_unknown_executor_kind_is_refused(monkeypatch):
    monkeypatch.setenv("QUADRUPED_EXECUTOR", "fast")
    with pytest.raises(ValueError, match="QUADRUPED_EXECUTOR='fast'"):
        make_executor()

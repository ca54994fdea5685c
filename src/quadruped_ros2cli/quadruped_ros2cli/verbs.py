"""The `ros2` verbs a user types at a running graph, for an environment without ros2cli (PyPI wheels only):
`node list`, `topic list|info|echo|hz|pub`, `service list`, `param list|get|set`, `lifecycle get|set`,
`interface show`. tools/ros2cli/ros2 hands them to this module; on a stock Jazzy install the real ros2cli is
on the path instead and this module is never used.

Each command's output follows ros2cli's (jazzy) so that what a user reads in ROS documentation is what they
see here. It is not ros2cli: no daemon, no completion, and only the options listed by ``--help``.

Discovery: a fresh participant knows nothing of the graph. ros2cli's daemon keeps a warm view; without one, a
command waits until the graph it sees stops changing (``--spin-time``, ros2cli's own option for the no-daemon
case), so that the first `ros2 topic list` beside a running trial lists every topic.
"""
from __future__ import annotations

import argparse
import importlib
import math
import sys
import time
from pathlib import Path

import yaml

# s: the graph unchanged this long counts as discovered: longer than Fast DDS's participant announcement period
# (3 s), so that a participant the first exchange missed has announced itself once (measured: 1.8 s of quiet
# before the last four nodes of a trial appeared)
SETTLE = 3.5
SPIN_TIME = 15.0        # s: at most this long to discover it (ros2cli's --spin-time)
MATCH_GRACE = 1.0       # s: after a publisher matched its subscribers, before its first sample, and after its last
RESEND = 3.0            # s: a query not answered by then is sent again (a request sent before the match is lost)
UNKNOWN = "_NODE_NAME_UNKNOWN_"     # rmw's node name of an endpoint whose node it has not heard of yet


# ---------------------------------------------------------------------- messages as YAML (rosidl_runtime_py's way)
def to_plain(msg):
    """A message as nested dicts and lists, field by field in the order of its definition."""
    if hasattr(msg, "get_fields_and_field_types"):
        return {name: to_plain(getattr(msg, name)) for name in msg.get_fields_and_field_types()}
    if isinstance(msg, (list, tuple)) or type(msg).__name__ == "ndarray" or type(msg).__name__ == "array":
        return [to_plain(v) for v in msg]
    if isinstance(msg, bytes):
        return list(msg)
    if hasattr(msg, "item"):          # numpy scalars
        return msg.item()
    return msg


def fill(msg, values, where: str = ""):
    """Set ``msg``'s fields from a mapping (what `ros2 topic pub` reads as YAML); ValueError names a bad field."""
    if values is None:
        return msg
    if not isinstance(values, dict):
        raise ValueError(f"{where or 'the message'}: expected a mapping of fields, got {values!r}")
    fields = msg.get_fields_and_field_types()
    for name, value in values.items():
        if name not in fields:
            raise ValueError(f"{where + '.' if where else ''}{name}: {type(msg).__name__} has no such field "
                             f"(fields: {', '.join(fields)})")
        current = getattr(msg, name)
        if hasattr(current, "get_fields_and_field_types"):
            fill(current, value, f"{where + '.' if where else ''}{name}")
        else:
            try:
                setattr(msg, name, value)
            except (TypeError, ValueError, AssertionError) as e:
                raise ValueError(f"{where + '.' if where else ''}{name} = {value!r}: {e}") from None
    return msg


def message_class(type_name: str):
    """'pkg/msg/Type' (or 'pkg/Type') -> the Python class; ValueError if it is not installed."""
    parts = type_name.split("/")
    if len(parts) == 2:
        parts = [parts[0], "msg", parts[1]]
    if len(parts) != 3 or not all(parts):
        raise ValueError(f"{type_name!r}: expected a type name such as std_msgs/msg/String")
    try:
        return getattr(importlib.import_module(f"{parts[0]}.{parts[1]}"), parts[2])
    except (ImportError, AttributeError):
        raise ValueError(f"The passed message type is invalid: {type_name}") from None


# ---------------------------------------------------------------------- a node that has seen the graph
class Graph:
    def __init__(self, use_sim_time: bool = False):
        import rclpy
        from rclpy.executors import SingleThreadedExecutor
        from rclpy.parameter import Parameter
        rclpy.init(args=["--ros-args", "--disable-rosout-logs"])
        self.node = rclpy.create_node(f"_ros2cli_{__import__('os').getpid()}", start_parameter_services=False,
                                      parameter_overrides=[Parameter("use_sim_time", value=use_sim_time)])
        self.executor = SingleThreadedExecutor()
        self.executor.add_node(self.node)

    def close(self):
        import rclpy
        self.executor.shutdown()
        self.node.destroy_node()
        rclpy.try_shutdown()

    def spin(self, seconds: float):
        end = time.monotonic() + seconds
        while time.monotonic() < end:
            self.executor.spin_once(timeout_sec=max(0.0, min(0.05, end - time.monotonic())))

    def view(self):
        n = self.node
        return (tuple(sorted(n.get_node_names_and_namespaces())), tuple(sorted((t, tuple(ty)) for t, ty in
                n.get_topic_names_and_types())), tuple(sorted((s, tuple(ty)) for s, ty in n.get_service_names_and_types())))

    def unattributed(self) -> int:
        """Endpoints discovered whose node is not known yet: a participant's endpoints arrive by DDS discovery,
        the nodes they belong to by its ros_discovery_info, later (rmw_dds_common's graph cache)."""
        n, count = self.node, 0
        for topic, _ in n.get_topic_names_and_types():
            for info in n.get_publishers_info_by_topic(topic) + n.get_subscriptions_info_by_topic(topic):
                count += info.node_name == UNKNOWN
        return count

    def settle(self, spin_time: float = SPIN_TIME, until=None):
        """Spin until the graph has not changed for SETTLE s and every endpoint is attributed to its node (or
        ``until()`` holds), at most ``spin_time`` s."""
        end = time.monotonic() + spin_time
        last, since = None, time.monotonic()
        while time.monotonic() < end:
            self.spin(0.1)
            if until is not None and until():
                return
            v = self.view()
            if v != last or self.unattributed():
                last, since = v, time.monotonic()
            elif until is None and time.monotonic() - since >= SETTLE and len(v[0]) > 1:
                return

    def call(self, srv_type, name: str, request, timeout: float = 10.0, repeatable: bool = True):
        """The service's answer. service_is_ready() compares the counts of its request readers and response
        writers, which a same-named node that left lately can keep apart: after a while the request is sent
        anyway; a ``repeatable`` request (a query) is sent again every RESEND s until answered."""
        cli = self.node.create_client(srv_type, name)
        end = time.monotonic() + timeout
        ready_by = time.monotonic() + (min(3.0, timeout / 2) if repeatable else timeout)
        while not cli.service_is_ready() and time.monotonic() < ready_by:
            self.spin(0.05)
        node = name.rsplit("/", 1)[0].rsplit("/", 1)[-1]
        listed = lambda: any(n == node for n, _ in self.node.get_node_names_and_namespaces())  # noqa: E731
        if not cli.service_is_ready() and not listed():
            # not seen yet: a fresh participant on a loaded machine can take longer than 3 s to discover the node
            # (under a 0.5-CPU quota beside a suite, `ros2 lifecycle get` once said "no such service" of a live one)
            self.settle(until=lambda: cli.service_is_ready() or listed())
            if not cli.service_is_ready() and not listed():
                raise LookupError(f"{name}: no such service (is the node running?)")
        while True:
            fut = cli.call_async(request)
            again = time.monotonic() + RESEND
            while not fut.done() and time.monotonic() < min(end, again if repeatable else end):
                self.spin(0.02)
            if fut.done():
                return fut.result()
            cli.remove_pending_request(fut)
            if time.monotonic() >= end:
                raise TimeoutError(f"{name}: no answer within {timeout:g} s")


def _node_name(name: str) -> str:
    return name if name.startswith("/") else "/" + name


# ---------------------------------------------------------------------- verbs
def node_list(a, g: Graph):
    g.settle(a.spin_time)
    me = g.node.get_fully_qualified_name()
    for name, ns in sorted(g.node.get_node_names_and_namespaces(), key=lambda x: (x[1], x[0])):
        full = (ns.rstrip("/") + "/" + name)
        if full != me:
            print(full)


def topic_list(a, g: Graph):
    g.settle(a.spin_time)
    for name, types in sorted(g.node.get_topic_names_and_types()):
        print(f"{name} [{', '.join(types)}]" if a.show_types else name)


def _wait_publishers(g: Graph, topic: str, spin_time: float):
    g.settle(spin_time, until=lambda: g.node.count_publishers(topic) > 0)
    return g.node.get_publishers_info_by_topic(topic)


def _qos_of(publishers):
    """A subscription that matches every publisher (as ros2topic's choose_qos): reliable and transient local only
    if all offer it."""
    from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
    q = QoSProfile(depth=10)
    if publishers and all(p.qos_profile.reliability == ReliabilityPolicy.RELIABLE for p in publishers):
        q.reliability = ReliabilityPolicy.RELIABLE
    else:
        q.reliability = ReliabilityPolicy.BEST_EFFORT
    if publishers and all(p.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL for p in publishers):
        q.durability = DurabilityPolicy.TRANSIENT_LOCAL
    return q


def _topic_type(g: Graph, topic: str, given: str | None, spin_time: float):
    pubs = _wait_publishers(g, topic, spin_time)
    if given:
        return message_class(given), pubs
    types = {ty for t, tys in g.node.get_topic_names_and_types() if t == topic for ty in tys}
    if not types:
        raise LookupError(f"WARNING: topic [{topic}] does not appear to be published yet\n"
                          f"Could not determine the type for the passed topic")
    if len(types) > 1:
        raise LookupError(f"{topic}: more than one type ({', '.join(sorted(types))}): name one")
    return message_class(types.pop()), pubs


def topic_echo(a, g: Graph):
    cls, pubs = _topic_type(g, a.topic, a.type, a.spin_time)
    got = []

    def on(msg):
        got.append(1)
        print(yaml.safe_dump(to_plain(msg), sort_keys=False, default_flow_style=False).rstrip() + "\n---",
              flush=True)
    g.node.create_subscription(cls, a.topic, on, _qos_of(pubs))
    while not (a.once and got):
        g.spin(0.05)


def topic_hz(a, g: Graph):
    cls, pubs = _topic_type(g, a.topic, None, a.spin_time)
    stamps = []
    clock = g.node.get_clock()
    g.node.create_subscription(cls, a.topic, lambda _m: stamps.append(clock.now().nanoseconds * 1e-9), _qos_of(pubs))
    shown = 0
    while a.count is None or shown < a.count:
        g.spin(1.0)
        window = stamps[-a.window:]
        if len(window) < 2 or window[-1] <= window[0]:
            continue
        dts = [b - x for x, b in zip(window, window[1:])]
        mean = sum(dts) / len(dts)
        sd = math.sqrt(sum((d - mean) ** 2 for d in dts) / len(dts))
        print(f"average rate: {1.0 / mean:.3f}\n\tmin: {min(dts):.3f}s max: {max(dts):.3f}s std dev: {sd:.5f}s "
              f"window: {len(window)}", flush=True)
        shown += 1


def topic_info(a, g: Graph):
    g.settle(a.spin_time, until=lambda: g.node.count_publishers(a.topic) + g.node.count_subscribers(a.topic) > 0)
    types = {ty for t, tys in g.node.get_topic_names_and_types() if t == a.topic for ty in tys}
    if not types:
        raise LookupError(f"Unknown topic '{a.topic}'")
    print(f"Type: {', '.join(sorted(types))}\nPublisher count: {g.node.count_publishers(a.topic)}\n"
          f"Subscription count: {g.node.count_subscribers(a.topic)}")


def topic_pub(a, g: Graph):
    cls = message_class(a.type)
    msg = fill(cls(), yaml.safe_load(a.values) if a.values else {})
    from rclpy.duration import Duration
    from rclpy.qos import QoSProfile
    pub = g.node.create_publisher(cls, a.topic, QoSProfile(depth=10))
    wanted = a.wait_matching_subscriptions
    if wanted is None:
        wanted = 1 if a.once else 0         # ros2topic's default
    # wait for the subscribers to match (as ros2topic), and for every one the graph shows, not the first to
    # match only (the recorder's subscription to /trunk_wrench matched, the simulator's not yet: a push that
    # never came, CI of stop 38); then a little more: discovery runs at each end on its own, and a reader drops a
    # sample from a writer it does not know yet
    if wanted:
        g.settle(a.spin_time)
        g.settle(a.spin_time, until=lambda: pub.get_subscription_count() >= max(
            wanted, g.node.count_subscribers(a.topic)))
        g.spin(MATCH_GRACE)
    print(f"publisher: beginning loop\npublishing #1: {msg}\n", flush=True)
    pub.publish(msg)
    if a.once:
        # before leaving, every matched reader has the sample: one whose end had not matched this writer yet
        # dropped it and gets it again once it has (a writer that left first loses it: under load, a `pub --once`
        # that left 1 s after publishing never pushed the trunk, CI of stop 38)
        if not pub.wait_for_all_acked(Duration(seconds=a.spin_time)):
            print(f"warning: not every subscriber of {a.topic} acknowledged the message within {a.spin_time:g} s",
                  file=sys.stderr, flush=True)
        g.spin(a.keep_alive)
        return
    k = 1
    while True:
        g.spin(1.0 / a.rate)
        k += 1
        print(f"publishing #{k}: {msg}\n", flush=True)
        pub.publish(msg)


def service_list(a, g: Graph):
    g.settle(a.spin_time)
    for name, types in sorted(g.node.get_service_names_and_types()):
        print(f"{name} [{', '.join(types)}]" if a.show_types else name)


_PARAM_KIND = {1: ("Boolean", "bool_value"), 2: ("Integer", "integer_value"), 3: ("Double", "double_value"),
               4: ("String", "string_value"), 5: ("Byte array", "byte_array_value"),
               6: ("Boolean array", "bool_array_value"), 7: ("Integer array", "integer_array_value"),
               8: ("Double array", "double_array_value"), 9: ("String array", "string_array_value")}


def param_get(a, g: Graph):
    from rcl_interfaces.srv import GetParameters
    values = g.call(GetParameters, f"{_node_name(a.node)}/get_parameters", GetParameters.Request(names=[a.name]),
                    a.spin_time * 2).values
    if not values or values[0].type == 0:
        print("Parameter not set.")
        return 1
    kind, field = _PARAM_KIND[values[0].type]
    value = getattr(values[0], field)
    print(f"{kind} value is: {list(value) if kind.endswith('array') else value}")


def param_value(text: str):
    """A command-line value as ros2param reads it (YAML): a ParameterValue."""
    from rclpy.parameter import Parameter
    return Parameter("_", value=yaml.safe_load(text)).to_parameter_msg().value


def param_set(a, g: Graph):
    from rcl_interfaces.msg import Parameter as ParameterMsg
    from rcl_interfaces.srv import SetParameters
    try:
        value = param_value(a.value)
    except (TypeError, ValueError) as e:
        print(f"Setting parameter failed: {a.value!r} is not a parameter value ({e})")
        return 1
    result = g.call(SetParameters, f"{_node_name(a.node)}/set_parameters",
                    SetParameters.Request(parameters=[ParameterMsg(name=a.name, value=value)]), a.spin_time * 2,
                    repeatable=False).results[0]
    if result.successful:
        print("Set parameter successful")
        return 0
    print("Setting parameter failed" + (f": {result.reason}" if result.reason else ""))
    return 1


def param_list(a, g: Graph):
    from rcl_interfaces.srv import ListParameters
    names = g.call(ListParameters, f"{_node_name(a.node)}/list_parameters", ListParameters.Request(),
                   a.spin_time * 2).result.names
    print(f"{_node_name(a.node)}:")
    for n in sorted(names):
        print(f"  {n}")


def lifecycle_get(a, g: Graph):
    from lifecycle_msgs.srv import GetState
    state = g.call(GetState, f"{_node_name(a.node)}/get_state", GetState.Request(), a.spin_time * 2).current_state
    print(f"{state.label} [{state.id}]")


def lifecycle_set(a, g: Graph):
    from lifecycle_msgs.srv import ChangeState, GetAvailableTransitions
    node = _node_name(a.node)
    available = g.call(GetAvailableTransitions, f"{node}/get_available_transitions",
                       GetAvailableTransitions.Request(), a.spin_time * 2).available_transitions
    by_label = {t.transition.label: t.transition.id for t in available}
    if a.transition not in by_label:
        print("Unknown transition requested, available ones are:\n"
              + "".join(f"- {label} [{tid}]\n" for label, tid in by_label.items()), end="")
        return 1
    from lifecycle_msgs.msg import Transition
    ok = g.call(ChangeState, f"{node}/change_state",
                ChangeState.Request(transition=Transition(id=by_label[a.transition])), a.spin_time * 2,
                repeatable=False).success
    print("Transitioning successful" if ok else "Transitioning failed")
    return 0 if ok else 1


def interface_show(a, _g=None):
    from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    parts = a.type.split("/")
    if len(parts) != 3:
        raise ValueError(f"{a.type!r}: expected PACKAGE/msg/TYPE (or srv, action)")
    try:
        share = Path(get_package_share_directory(parts[0]))
    except PackageNotFoundError:
        raise LookupError(f"Unknown package '{parts[0]}'") from None
    f = share / parts[1] / f"{parts[2]}.{parts[1]}"
    if not f.is_file():
        raise LookupError(f"Could not find the interface '{f}'")
    print(f.read_text().rstrip())


# ---------------------------------------------------------------------- the command line
def parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="ros2", description="ros2's graph verbs for an environment without ros2cli "
                                "(quadruped_ros2cli.verbs); on a stock Jazzy install the real ros2cli runs")
    verbs = p.add_subparsers(dest="command", required=True)

    def add(group, name, func, help, *args, graph=True):
        s = group.add_parser(name, help=help)
        for a, kw in args:
            s.add_argument(*a, **kw)
        if graph:
            s.add_argument("--spin-time", type=float, default=SPIN_TIME,
                           help=f"how long to wait for discovery (s, default {SPIN_TIME:g})")
            s.add_argument("--no-daemon", action="store_true", help="accepted for ros2cli's sake: there is no daemon")
            s.add_argument("--use-sim-time", action="store_true", help="take time from /clock")
        s.set_defaults(func=func, graph=graph)

    node = verbs.add_parser("node", help="nodes").add_subparsers(dest="verb", required=True)
    add(node, "list", node_list, "the nodes of the graph")
    topic = verbs.add_parser("topic", help="topics").add_subparsers(dest="verb", required=True)
    add(topic, "list", topic_list, "the topics of the graph",
        (("-t", "--show-types"), {"action": "store_true", "help": "with their types"}))
    add(topic, "info", topic_info, "a topic's type and endpoint counts", (("topic",), {}))
    add(topic, "echo", topic_echo, "print a topic's messages as YAML", (("topic",), {}),
        (("type",), {"nargs": "?", "help": "its type (found from the graph otherwise)"}),
        (("--once",), {"action": "store_true", "help": "print one message and leave"}))
    add(topic, "hz", topic_hz, "a topic's rate (every second)", (("topic",), {}),
        (("-w", "--window"), {"type": int, "default": 10000, "help": "messages in the window"}),
        (("--count",), {"type": int, "default": None, "help": "leave after this many reports (not in ros2cli)"}))
    add(topic, "pub", topic_pub, "publish a message given as YAML", (("topic",), {}), (("type",), {}),
        (("values",), {"nargs": "?", "default": "{}"}),
        (("-1", "--once"), {"action": "store_true", "help": "publish one message and leave once every matched "
                                                             "subscriber acknowledged it"}),
        (("-r", "--rate"), {"type": float, "default": 1.0, "help": "Hz"}),
        (("-w", "--wait-matching-subscriptions"), {"type": int, "default": None, "metavar": "N",
                                                    "help": "wait for N matching subscriptions first, and "
                                                            "for every one discovered (default 1 with --once, "
                                                            "else 0)"}),
        (("--keep-alive",), {"type": float, "default": MATCH_GRACE, "metavar": "S",
                             "help": f"stay this long after the last message (s, default {MATCH_GRACE:g})"}))
    service = verbs.add_parser("service", help="services").add_subparsers(dest="verb", required=True)
    add(service, "list", service_list, "the services of the graph",
        (("-t", "--show-types"), {"action": "store_true", "help": "with their types"}))
    param = verbs.add_parser("param", help="parameters").add_subparsers(dest="verb", required=True)
    add(param, "list", param_list, "a node's parameters", (("node",), {}))
    add(param, "get", param_get, "a parameter's value", (("node",), {}), (("name",), {}))
    add(param, "set", param_set, "set a parameter (the node may refuse, and says why)", (("node",), {}),
        (("name",), {}), (("value",), {}))
    life = verbs.add_parser("lifecycle", help="lifecycle nodes").add_subparsers(dest="verb", required=True)
    add(life, "get", lifecycle_get, "a lifecycle node's state", (("node",), {}))
    add(life, "set", lifecycle_set, "trigger a transition by its label (configure, activate, deactivate, ...)",
        (("node",), {}), (("transition",), {}))
    iface = verbs.add_parser("interface", help="interfaces").add_subparsers(dest="verb", required=True)
    add(iface, "show", interface_show, "print an interface's definition", (("type",), {}), graph=False)
    return p


def main(argv=None) -> int:
    a = parser().parse_args(argv)
    g = None
    try:
        if a.graph:
            g = Graph(use_sim_time=a.use_sim_time)
        return a.func(a, g) or 0
    except (LookupError, ValueError, TimeoutError) as e:
        print(str(e).strip("'\""), file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        return 0
    finally:
        if g is not None:
            g.close()


if __name__ == "__main__":
    sys.exit(main())

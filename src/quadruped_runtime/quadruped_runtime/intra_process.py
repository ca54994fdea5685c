"""In-process delivery between the nodes of one process, as rclcpp's intra-process communication does
(needs rclpy).

rclpy has none (ros2/rclpy#889): a message from one node of a composed graph to another goes through
DDS, serialized, written to Fast DDS's history, carried over the loopback transport, taken and
deserialized again, with an executor wake-up at each end. ``IntraProcess(executor)``, with the nodes of
a process added to it, hands such a message over directly: ``Publisher.publish`` serializes it once (a
snapshot: publishers reuse their message objects) and queues the bytes for each subscription of the
topic in this process; the executor runs the callbacks from a task, with the message deserialized for
a subscription that wants objects, the bytes as they are for a ``raw`` one.

The rules, and where they differ from rclcpp:

* A publisher delivers in-process while every subscription matched to it is in this process; as soon
  as one elsewhere is matched (a recorder or Foxglove view in another process, an outside tool), it
  publishes through DDS for everyone, the subscriptions here included. rclcpp then writes to DDS only
  for the outside ones and has its own subscriptions ignore those samples (the rmw option
  ``ignore_local_publications``); rclpy 7.1.6 cannot set that option, and without it a subscription
  here would get the sample twice. Every message therefore takes exactly one path, and an outside
  reader sees the same bytes as before.
* QoS as DDS applies it: a subscription receives only from a publisher whose QoS is compatible
  (``qos_check_compatible``) and of its type; keep-last depth is honoured per subscription (the oldest
  waiting message is dropped); delivery is reliable and in publish order. Transient-local publishers
  (late joiners must get the last sample) always publish through DDS, and so do callbacks that take a
  MessageInfo (there is no DDS sample to describe).
* Callbacks run on the executor, never inside ``publish``: a drain task takes the messages queued when
  it starts and schedules another for those queued meanwhile, so timers, services and DDS messages
  interleave with a busy in-process loop.

It works on any executor with ``create_task`` (rclpy's EventsExecutor, LeanExecutor, the stock ones).
The lock-step trajectory is unchanged bit for bit: the subscriber gets the very bytes DDS would carry.
"""
from __future__ import annotations

import collections
import weakref

from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSCompatibility, qos_check_compatible
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.subscription import Subscription

from .cdr import zero_padding

import os

_GROUPS: list["IntraProcess"] = []
_ROUTES: "weakref.WeakKeyDictionary[Publisher, _Route | None]" = weakref.WeakKeyDictionary()
_VERSION = [0]          # bumped whenever a subscription is created or destroyed anywhere in the process
_DROPPED = object()


class _Route:
    """One publisher's in-process subscriptions, re-resolved when subscriptions change."""

    def __init__(self, group: "IntraProcess", pub: Publisher):
        self.group, self.pub = group, pub
        self.version = -1
        self.locals: list[Subscription] = []
        self.count = -1          # the publisher's matched subscriptions when `external` was last decided
        self.external = True

    def _resolve(self):
        pub, topic = self.pub, self.pub.topic_name
        # a transient-local publisher (late joiners get its last sample) always publishes through DDS
        self.locals = [] if pub.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL else [
                       s for s in self.group.subscriptions()
                       if s.topic_name == topic and s.msg_type is pub.msg_type
                       and qos_check_compatible(pub.qos_profile, s.qos_profile)[0] != QoSCompatibility.ERROR]
        # a callback that takes a MessageInfo gets its messages through DDS (there is no sample to describe);
        # one that wants the sender's GID (quadruped_runtime.senders) gets this publisher's
        self.plain = all(getattr(s, "with_sender", False) or s._callback_type is Subscription.CallbackType.MessageOnly
                         for s in self.locals)
        self.gid = None
        self.version = _VERSION[0]
        self.count = -1

    def deliver(self, msg) -> bool:
        """Queue ``msg`` for this process's subscriptions; False: publish it through DDS instead."""
        if self.version != _VERSION[0]:
            self._resolve()
        if not self.locals:
            return False
        count = self.pub.get_subscription_count()
        if count != self.count:
            self.count = count
            self.external = self.group.subscribed_elsewhere(self.pub.topic_name)
        if self.external or not self.plain:
            return False
        data = msg if isinstance(msg, bytes) else zero_padding(msg, serialize_message(msg))   # as DDS carries it
        for sub in self.locals:
            if getattr(sub, "with_sender", False):
                if self.gid is None:
                    from .senders import publisher_gid
                    self.gid = publisher_gid(self.pub)
                self.group.put(sub, data, self.gid)
            else:
                self.group.put(sub, data)
        return True


def enabled() -> bool:
    """In-process delivery is on unless ``QUADRUPED_INTRA_PROCESS=0`` (for comparisons: quadruped bench)."""
    v = os.environ.get("QUADRUPED_INTRA_PROCESS", "1")
    if v not in ("0", "1"):
        raise ValueError(f"QUADRUPED_INTRA_PROCESS={v!r}: expected '0' or '1'")
    return v == "1"


def for_nodes(executor, nodes):
    """An IntraProcess holding ``nodes`` (when enabled() and there is more than one), else None."""
    if len(nodes) < 2 or not enabled():
        return None
    group = IntraProcess(executor)
    for n in nodes:
        group.add(n)
    return group


class IntraProcess:
    """In-process delivery among the nodes added to it, run by ``executor``."""

    def __init__(self, executor):
        self.executor = executor
        self.nodes: list[Node] = []
        self._fifo = collections.deque()          # (subscription, [bytes]) in publish order
        self._inbox: dict[Subscription, tuple] = {}   # per subscription: (its waiting entries, keep-last depth)
        self._scheduled = False
        self._alive = (-1, set())                  # (_VERSION, the subscriptions of the nodes then)
        self.delivered = 0                         # messages handed over in-process
        _install()
        _GROUPS.append(self)

    def add(self, node: Node):
        self.nodes.append(node)
        self._changed()

    def remove(self, node: Node):
        if node in self.nodes:
            self.nodes.remove(node)
        self._changed()

    def close(self):
        self.nodes.clear()
        if self in _GROUPS:
            _GROUPS.remove(self)
        self._changed()

    def _changed(self):
        _VERSION[0] += 1
        for pub in [p for p, r in _ROUTES.items() if r is None or r.group is self]:
            del _ROUTES[pub]           # decided again at its next publish

    def subscriptions(self):
        return [s for n in self.nodes for s in n.subscriptions] + \
               [w for n in self.nodes for w in n.waitables if getattr(w, "with_sender", False)]

    def publishes(self, pub: Publisher) -> bool:
        return any(pub in n.publishers for n in self.nodes)

    def subscribed_elsewhere(self, topic: str) -> bool:
        """Whether a node not added here subscribes to ``topic`` (the graph, as discovery has it)."""
        if not self.nodes:
            return True
        here = {(n.get_namespace(), n.get_name()) for n in self.nodes}
        return any((i.node_namespace, i.node_name) not in here
                   for i in self.nodes[0].get_subscriptions_info_by_topic(topic))

    # ------------------------------------------------------------------ the queue
    def put(self, sub: Subscription, data: bytes, sender: bytes | None = None):
        entry = [data, sender]
        try:
            inbox, depth = self._inbox[sub]
        except KeyError:
            qos = sub.qos_profile
            depth = qos.depth if qos.history == HistoryPolicy.KEEP_LAST and qos.depth > 0 else 0
            inbox, _ = self._inbox[sub] = (collections.deque(), depth)
        inbox.append(entry)
        if depth and len(inbox) > depth:
            inbox.popleft()[0] = _DROPPED           # keep-last: the oldest waiting message goes
        self._fifo.append((sub, entry))
        if not self._scheduled:
            self._scheduled = True
            self.executor.create_task(self._drain)

    def _drain(self):
        self._scheduled = False
        fifo = self._fifo
        if self._alive[0] != _VERSION[0]:      # recomputed only when subscriptions or nodes changed
            self._alive = (_VERSION[0], set(self.subscriptions()))
        alive = self._alive[1]
        for _ in range(len(fifo)):        # what was queued when this task started; later ones get a task of their own
            sub, entry = fifo.popleft()
            data = entry[0]
            if data is _DROPPED:
                continue
            self._inbox[sub][0].popleft()
            if sub not in alive:
                continue                  # destroyed meanwhile
            self.delivered += 1
            if entry[1] is not None:
                sub.callback(data, entry[1])
            else:
                sub.callback(data if sub.raw else deserialize_message(data, sub.msg_type))
        if not fifo:
            self._inbox = {s: q for s, q in self._inbox.items() if s in alive}


def changed():
    """A subscription was created or destroyed other than through Node (quadruped_runtime.senders)."""
    _VERSION[0] += 1


def _route_of(pub: Publisher):
    try:
        return _ROUTES[pub]
    except KeyError:
        pass
    group = next((g for g in _GROUPS if g.publishes(pub)), None)
    route = _ROUTES[pub] = _Route(group, pub) if group is not None else None
    return route


_plain_publish = Publisher.publish


def _publish(self, msg):
    route = _route_of(self) if _GROUPS else None
    if route is not None and isinstance(msg, (self.msg_type, bytes)) and route.deliver(msg):
        return
    _plain_publish(self, msg)


def _install():
    """Route Publisher.publish through the groups, and follow subscriptions being created and destroyed
    (both done once per process; a process with no group publishes exactly as before)."""
    if Publisher.publish is _publish:
        return
    create, destroy = Node.create_subscription, Node.destroy_subscription

    def create_subscription(self, *args, **kwargs):
        sub = create(self, *args, **kwargs)
        _VERSION[0] += 1
        return sub

    def destroy_subscription(self, subscription):
        done = destroy(self, subscription)
        _VERSION[0] += 1
        return done

    Node.create_subscription, Node.destroy_subscription = create_subscription, destroy_subscription
    Publisher.publish = _publish

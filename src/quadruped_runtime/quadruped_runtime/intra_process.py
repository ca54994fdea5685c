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
  reader sees the same bytes as before. A subscription that discovery ties to no node yet (or no
  longer) counts as elsewhere, and the publisher asks again every half second while there is one.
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
import os
import time
import weakref

from rclpy.node import Node
from rclpy.publisher import Publisher
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSCompatibility, qos_check_compatible
from rclpy.serialization import deserialize_message, serialize_message
from rclpy.subscription import Subscription

from .cdr import zero_padding
from .rclpy_compat import message_only, publisher_gid

_UNKNOWN_NODE = "_NODE_NAME_UNKNOWN_"   # rmw's name for an endpoint whose node discovery has not told
_UNSURE_RECHECK = 0.5                   # s between decisions while one is in the graph
_VERSION = [0]          # bumped whenever a node of a group creates or destroys a subscription
_DROPPED = object()
_MAKERS = ("create_publisher", "create_lifecycle_publisher")       # (LifecycleNode's calls Node.create_publisher)
_HOOKS = ("create_subscription", "destroy_subscription", "add_waitable", "remove_waitable")


class _Route:
    """One publisher's in-process subscriptions, re-resolved when subscriptions change."""

    def __init__(self, group: "IntraProcess", pub: Publisher):
        self.group, self.pub = group, pub
        self.version = -1
        self.locals: list[Subscription] = []
        self.count = -1          # the publisher's matched subscriptions when `external` was last decided
        self.external = True
        self.ask_again_at = None  # monotonic s at which to decide again (a subscription of no known node)

    def _resolve(self):
        pub, topic = self.pub, self.pub.topic_name
        # a transient-local publisher (late joiners get its last sample) always publishes through DDS
        self.locals = [] if pub.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL else [
                       s for s in self.group.subscriptions()
                       if s.topic_name == topic and s.msg_type is pub.msg_type
                       and qos_check_compatible(pub.qos_profile, s.qos_profile)[0] != QoSCompatibility.ERROR]
        # a callback that takes a MessageInfo gets its messages through DDS (there is no sample to describe);
        # one that wants the sender's GID (quadruped_runtime.senders) gets this publisher's
        self.plain = all(getattr(s, "with_sender", False) or message_only(s) for s in self.locals)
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
        if count != self.count or (self.ask_again_at is not None and time.monotonic() >= self.ask_again_at):
            self.count = count
            elsewhere = self.group.subscribed_elsewhere(self.pub.topic_name)
            # None, a subscription discovery has not yet (or no longer) tied to a node: DDS for now, ask again soon
            self.external = elsewhere is not False
            self.ask_again_at = time.monotonic() + _UNSURE_RECHECK if elsewhere is None else None
        if self.external or not self.plain:
            return False
        data = msg if isinstance(msg, bytes) else zero_padding(msg, serialize_message(msg))   # as DDS carries it
        for sub in self.locals:
            if getattr(sub, "with_sender", False):
                if self.gid is None:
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


_GROUPS = weakref.WeakSet()    # every IntraProcess of this process


def deliver_now() -> int:
    """Deliver now, from the caller's callback, what waits for a delivery task in this process (the task finds
    nothing left). Returns how many messages waited (0 without a group: nothing to do)."""
    waiting = 0
    for g in list(_GROUPS):
        if g._fifo and g._scheduled:
            waiting += len(g._fifo)
            g._drain()
    return waiting


def delivered_here(pub: Publisher) -> bool:
    """Whether ``pub``'s latest message went to subscriptions in this process only (no DDS)."""
    return pub.__dict__.get("delivered_here", False)


def for_nodes(executor, nodes):
    """An IntraProcess holding ``nodes`` (when enabled() and there is more than one), else None."""
    if len(nodes) < 2 or not enabled():
        return None
    group = IntraProcess(executor)
    for n in nodes:
        group.add(n)
    return group


class IntraProcess:
    """In-process delivery among the nodes added to it, run by ``executor``.

    Nothing of rclpy is patched: adding a node routes its publishers (their ``publish``, on the instance), those
    it makes later too (its ``create_publisher`` and ``create_lifecycle_publisher``, on the node instance), and
    follows its subscriptions and waitables being created and destroyed (``create_subscription``,
    ``destroy_subscription``, ``add_waitable``, ``remove_waitable``); removing it, or closing the group, takes
    that back. A node in no group publishes as rclpy does."""

    def __init__(self, executor):
        self.executor = executor
        self.nodes: list[Node] = []
        self._fifo = collections.deque()          # (subscription, [bytes]) in publish order
        self._inbox: dict[Subscription, tuple] = {}   # per subscription: (its waiting entries, keep-last depth)
        self._scheduled = False
        self._alive = (-1, set())                  # (_VERSION, the subscriptions of the nodes then)
        self._routes: dict[Publisher, _Route] = {}
        self.delivered = 0                         # messages handed over in-process
        _GROUPS.add(self)

    def add(self, node: Node):
        self.nodes.append(node)
        for pub in node.publishers:
            self._route(pub)
        cls = type(node)

        def making(name):
            def call(*args, **kwargs):
                return self._route(getattr(cls, name)(node, *args, **kwargs))
            return call

        def changing(name):
            def call(*args, **kwargs):
                out = getattr(cls, name)(node, *args, **kwargs)
                self._changed()
                return out
            return call
        for name in _MAKERS:
            if hasattr(cls, name):
                setattr(node, name, making(name))
        for name in _HOOKS:
            setattr(node, name, changing(name))
        self._changed()

    def remove(self, node: Node):
        if node in self.nodes:
            self.nodes.remove(node)
            for name in _MAKERS + _HOOKS:
                node.__dict__.pop(name, None)
            for pub in node.publishers:
                pub.__dict__.pop("publish", None)
                pub.__dict__.pop("delivered_here", None)
                self._routes.pop(pub, None)
        self._changed()

    def close(self):
        """Give every node back; what still waits is dropped (no node of the group is left to get it)."""
        for node in list(self.nodes):
            self.remove(node)
        self._fifo.clear()
        self._inbox.clear()
        _GROUPS.discard(self)

    def _route(self, pub: Publisher) -> Publisher:
        """Route ``pub`` through this group: its publish, on the instance, delivers here while it can (a lifecycle
        publisher only while active, as its own publish does)."""
        def publish(msg):
            if getattr(pub, "is_activated", True) and isinstance(msg, (pub.msg_type, bytes)):
                route = self._routes.get(pub)
                if route is None:
                    route = self._routes[pub] = _Route(self, pub)
                if route.deliver(msg):
                    pub.delivered_here = True
                    return
            pub.delivered_here = False
            _plain_publish(pub, msg)
        pub.publish = publish
        return pub

    def _changed(self):
        _VERSION[0] += 1
        self._routes.clear()                       # decided again at each publisher's next publish

    def subscriptions(self):
        return [s for n in self.nodes for s in n.subscriptions] + \
               [w for n in self.nodes for w in n.waitables if getattr(w, "with_sender", False)]

    def subscribed_elsewhere(self, topic: str) -> bool | None:
        """Whether a node not added here subscribes to ``topic`` (the graph, as discovery has it); None when the
        only ones not here are subscriptions discovery ties to no node (rmw's _NODE_NAME_UNKNOWN_: seen before their
        node's discovery information came, or after it went: the nodes of a context just shut down in this
        process kept the next composed run on DDS for all of it, docs/benchmark.md, sixteenth round)."""
        if not self.nodes:
            return True
        here = {(n.get_namespace(), n.get_name()) for n in self.nodes}
        others = {i.node_name for i in self.nodes[0].get_subscriptions_info_by_topic(topic)
                  if (i.node_namespace, i.node_name) not in here}
        if others - {_UNKNOWN_NODE}:
            return True
        return None if others else False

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


def _plain_publish(pub: Publisher, msg):
    """Through DDS, as rclpy publishes (LifecyclePublisher's publish checks its activation first)."""
    type(pub).publish(pub, msg)

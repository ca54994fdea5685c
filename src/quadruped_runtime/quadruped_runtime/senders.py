"""A subscription that tells who sent each message (needs rclpy): ``SenderSubscription(node, msg_type, topic,
qos, callback)`` calls ``callback(data, gid)`` with the serialized message and its publisher's GID (16 bytes),
the GID the graph lists for that publisher (``node.get_publishers_info_by_topic(topic)[i].endpoint_gid``, which
names its node). The simulator uses it to obey one publisher per leg (docs/interfaces.md, "One owner per leg").

rclpy 7.1.6's message info has no publisher GID (it came with ros2/rclpy#1466, after Jazzy's 7.1), and its
EventsExecutor takes a subscription's messages itself without any info. So this is a Waitable owning its own
rcl subscription: every executor (EventsExecutor, LeanExecutor, rclpy's own) waits on it like a subscription,
and it takes each message with rcl's own ``rcl_take_serialized_message``, whose ``rmw_message_info_t`` carries
the GID, called through ctypes on the libraries rclpy has loaded (quadruped_runtime.rclpy_compat.Rcl). In-process
delivery (quadruped_runtime.intra_process) hands the sending publisher's GID along (``rclpy_compat.publisher_gid``).
"""
from __future__ import annotations

import ctypes

from rclpy.type_support import check_for_type_support
from rclpy.waitable import NumberOfEntities, Waitable

from .rclpy_compat import (RCL_RET_OK, RCL_RET_SUBSCRIPTION_TAKE_FAILED, Bytes, MessageInfo, Rcl,
                           subscription_handle)


# what rmw_dds_common's graph says of an endpoint whose node it has not learnt yet (discovery sends a
# participant's endpoints and its node names separately): a name to ask again for, never to keep
_UNKNOWN_NODE = ("_NODE_NAME_UNKNOWN_", "_NODE_NAMESPACE_UNKNOWN_")


def sender_node(info) -> str | None:
    """The full name (/namespace/name) of the node of a graph endpoint (``TopicEndpointInfo``), or None while
    the graph does not know it yet."""
    if info.node_name in _UNKNOWN_NODE or info.node_namespace in _UNKNOWN_NODE:
        return None
    return f"{info.node_namespace.rstrip('/')}/{info.node_name}"


class SenderSubscription(Waitable):
    """A raw subscription whose callback gets ``(data, publisher_gid)`` (see the module's docstring)."""
    with_sender = True       # for quadruped_runtime.intra_process: deliver with the sender's GID
    raw = True

    def __init__(self, node, msg_type, topic: str, qos_profile, callback):
        super().__init__(node.default_callback_group)
        self.msg_type, self.qos_profile, self.callback = msg_type, qos_profile, callback
        check_for_type_support(msg_type)
        self.handle = subscription_handle(node, msg_type, topic, qos_profile)
        self.topic_name = self.handle.get_topic_name()
        self._node = node
        self._lib = Rcl.get()
        self._buffer = Bytes()
        if self._lib.array_init(ctypes.byref(self._buffer), 256, ctypes.byref(self._lib.allocator)) != RCL_RET_OK:
            raise MemoryError("rcutils_uint8_array_init failed")
        self._info = MessageInfo()
        self._index = None
        self._destroyed = False
        node.add_waitable(self)

    def get_publisher_count(self) -> int:
        return self.handle.get_publisher_count()

    # ------------------------------------------------------------- Waitable
    def __enter__(self):
        self.handle.__enter__()

    def __exit__(self, t, v, tb):
        self.handle.__exit__(t, v, tb)

    def get_num_entities(self):
        return NumberOfEntities(1, 0, 0, 0, 0)

    def add_to_wait_set(self, wait_set):
        self._index = wait_set.add_subscription(self.handle)

    def is_ready(self, wait_set):
        return self._index is not None and wait_set.is_ready("subscription", self._index)

    def take_data(self):
        """Every message waiting (up to the history depth), each with its sender: a wait finds the
        subscription ready once however many messages came, as for rclpy's own subscriptions in
        LeanExecutor's batches; the EventsExecutor's later calls for the same messages then take none."""
        taken = []
        if self._destroyed:          # an event the executor had queued before the waitable left it
            return taken
        with self.handle:
            for _ in range(max(1, self.qos_profile.depth)):
                ret = self._lib.take(self.handle.pointer, ctypes.byref(self._buffer), ctypes.byref(self._info), None)
                if ret == RCL_RET_SUBSCRIPTION_TAKE_FAILED:
                    break
                if ret != RCL_RET_OK:
                    raise RuntimeError(f"rcl_take_serialized_message on {self.topic_name} failed ({ret})")
                taken.append((ctypes.string_at(self._buffer.buffer, self._buffer.buffer_length),
                              bytes(self._info.publisher_gid.data)))
        return taken

    async def execute(self, taken_data):
        for data, gid in taken_data:
            self.callback(data, gid)

    def destroy(self):
        """Remove it from its node. The rcl subscription and the take buffer go with this object, once no
        executor holds it (destroying the handle at once, as rclpy's own subscriptions do, crashed rclpy 7.1.6's
        EventsExecutor when the node was destroyed before the executor had let go of the waitable; destroyed in
        the node's destroy_node, after the executor's shutdown, it aborted a simulator process at exit, "Destroying
        callback manager with callbacks remaining", in 1 of 2 CI runs). Until then the node stays in the graph."""
        if self._destroyed:
            return
        self._destroyed = True
        self._node.remove_waitable(self)

    def __del__(self):
        lib = getattr(self, "_lib", None)
        if lib is not None and getattr(self, "_buffer", None) is not None:
            lib.array_fini(ctypes.byref(self._buffer))
            self._buffer = None

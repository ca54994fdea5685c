"""QoS profiles of the project's topics (docs/interfaces.md); needs rclpy."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# Every control and state topic: reliable (a bag must hold every message), volatile, and a
# history deep enough (1000 samples = 2 s of sim time) that a subscriber that falls behind for
# a moment (the recorder on a busy machine) loses nothing (docs/benchmark.md has the measurement). Keep-last, not
# keep-all: a slow reader must never block the simulator's publish. A controller started late gets the state it must answer
# because the simulator re-publishes the current state while it waits (docs/interfaces.md).
# The depth's price: a reader that dies without leaving (SIGKILL) holds up to 1000 unacknowledged samples in each of
# its writers until its lease ends, memory the writer keeps for reuse: one fill, about 9 MB in the simulator, not a
# rate (docs/benchmark.md, thirteenth round).
STATE = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1000, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.VOLATILE)
COMMAND = STATE
# What a controller reads each period: only the newest sample matters. A reader that fell behind
# (free-running, a busy machine) answers the newest state instead of working through a backlog of
# old ones; in lock-step there is never more than one state outstanding, so nothing changes there.
LATEST = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE)
# /robot_description: latched
LATCHED = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                     durability=DurabilityPolicy.TRANSIENT_LOCAL)

# High-rate topics skip rclpy's default QoS-event handlers (incompatible QoS / type warnings):
# every handler is a waitable the executor re-adds to its wait set on every spin, which
# measured as the largest cost of a lock-step graph (docs/benchmark.md).
from rclpy.event_handler import PublisherEventCallbacks, SubscriptionEventCallbacks  # noqa: E402

LEAN_PUB = PublisherEventCallbacks(use_default_callbacks=False)
LEAN_SUB = SubscriptionEventCallbacks(use_default_callbacks=False)

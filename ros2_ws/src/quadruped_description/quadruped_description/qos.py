"""QoS profiles of the project's topics (docs/interfaces.md); needs rclpy."""
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

# simulator state (/clock, /joint_states, foot forces, /odom, ...): reliable (a bag must hold every
# message), transient-local depth 1 so that a controller started later still receives the state it
# must answer. Subscribers that need that last state use the same profile.
STATE = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=1, reliability=ReliabilityPolicy.RELIABLE,
                   durability=DurabilityPolicy.TRANSIENT_LOCAL)
# commands, phase states, modulations, diagnostics, pushes: reliable, volatile, depth 10
COMMAND = QoSProfile(history=HistoryPolicy.KEEP_LAST, depth=10, reliability=ReliabilityPolicy.RELIABLE)
# /robot_description: latched
LATCHED = STATE

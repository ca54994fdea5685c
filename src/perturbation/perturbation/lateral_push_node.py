"""`ros2 run perturbation lateral_push --ros-args -p leg:=HL -p force:=10.0`: Sec 5.2.1 on a live graph.

Watches the chosen leg's phase state; at its chosen swing onset it sends the simulator a
force toward the robot's left at the trunk's centre of mass, ending `duration` later in
sim time (/trunk_wrench), and records what it applied on /lateral_push/applied.
"""
from __future__ import annotations

from geometry_msgs.msg import WrenchStamped
from rclpy.node import Node
from quadruped_msgs.msg import PhaseState

from quadruped_description.timebase import nanoseconds, seconds
from quadruped_description import frames, interface
from quadruped_runtime import qos
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.stamps import to_msg, to_ns
from quadruped_runtime.ros_parameters import declare

from .params import PARAMETERS
from .push import LateralPush

class LateralPushNode(Node):
    def __init__(self, **kwargs):
        super().__init__("lateral_push", **kwargs)
        default_sim_time(self)
        v = declare(self, PARAMETERS)
        self.core = LateralPush(**v)
        self.pub = self.create_publisher(WrenchStamped, interface.TRUNK_WRENCH, qos.COMMAND)
        self.pub_applied = self.create_publisher(WrenchStamped, interface.PUSH_APPLIED, qos.COMMAND)
        self.create_subscription(PhaseState, interface.phase_state_topic(v["leg"]), self._on_phase, qos.COMMAND,
                                 event_callbacks=qos.LEAN_SUB)
        self.get_logger().info(f"will push {v['force']} N left for {v['duration']} s at {v['leg']} swing onset "
                               f"#{v['cycle']} after t = {v['after']} s")

    def _on_phase(self, msg: PhaseState):
        ns = to_ns(msg.header.stamp)
        if not self.core.due(seconds(ns), msg.liftoff):
            return
        w = WrenchStamped()
        w.header.frame_id = frames.ODOM      # the world-fixed frame (REP-105)
        w.wrench.force.y = float(self.core.force)
        w.header.stamp = to_msg(ns + nanoseconds(self.core.duration))   # the sim time it ends
        self.pub.publish(w)
        w.header.stamp = msg.header.stamp                                    # the sim time it starts
        self.pub_applied.publish(w)
        self.get_logger().info(f"pushed {self.core.force} N left at t = {seconds(ns):.3f} s "
                               f"({self.core.leg} swing onset) for {self.core.duration} s")


def main(args=None):
    run(LateralPushNode, "lateral_push", args)


if __name__ == "__main__":
    main()

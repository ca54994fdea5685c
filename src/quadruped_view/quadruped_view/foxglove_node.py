"""`ros2 run quadruped_view foxglove_view`: the running graph, live, in the Foxglove app.

Serves the graph over Foxglove's WebSocket protocol (the `foxglove-sdk` server), bound to
127.0.0.1 by default: connect the app to ws://127.0.0.1:8765. It forwards, as their own ROS 2
types (ros2msg schemas, CDR messages, untouched bytes), /robot_description, /odom, /joint_states,
/trunk_rpy, /imu and every leg's /<LEG>/phase_state and /<LEG>/leg_state, and it adds /tf
(tf2_msgs/msg/TFMessage, quadruped_view.tf) from /odom and /joint_states, so the 3D panel draws
the robot from the URDF while plots show roll, foot forces and phases as the gait forms.

Translates only: ROS messages in, Foxglove channels out. Off the lock-step path: it lets messages
collect for ``batch_period`` between wake-ups, like the recorder.
"""
from __future__ import annotations

import collections

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from rclpy.serialization import deserialize_message

from quadruped_description import interface
from quadruped_description.model import LEGS
from quadruped_recorder.bag import message_class, schema_text, stamp_of
from quadruped_runtime import qos
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.parameters import Param
from quadruped_runtime.ros_parameters import declare

from .tf import TF_TYPE, encode, tf_message

FORWARDED = {interface.ROBOT_DESCRIPTION: "std_msgs/msg/String", interface.ODOM: "nav_msgs/msg/Odometry",
             interface.JOINT_STATES: "sensor_msgs/msg/JointState", interface.TRUNK_RPY: "geometry_msgs/msg/Vector3Stamped",
             interface.IMU: "sensor_msgs/msg/Imu",
             **{interface.phase_state_topic(leg): "sensor_msgs/msg/JointState" for leg in LEGS},
             **{interface.leg_state_topic(leg): "sensor_msgs/msg/JointState" for leg in LEGS}}

PARAMETERS = (
    Param("host", "127.0.0.1", "address the WebSocket server binds (loopback by default)", read_only=True),
    Param("port", 8765, "TCP port of the WebSocket server; 0 = any free port", 0, 65535, read_only=True),
    Param("batch_period", 0.02, "wall seconds messages collect between wake-ups (off the lock-step path)",
          0.0, 1.0, read_only=True),
)


class FoxgloveView(Node):
    def __init__(self, **kwargs):
        import foxglove

        super().__init__("foxglove_view", **kwargs)
        default_sim_time(self)
        v = declare(self, PARAMETERS)
        self.batch_period = v["batch_period"]            # read by node_main.run (the executor)
        self._urdf = None
        self._odom = collections.OrderedDict()
        self.channels = {t: self._channel(t, ty) for t, ty in {**FORWARDED, interface.TF: TF_TYPE}.items()}
        self.server = foxglove.start_server(name="quadruped", host=v["host"], port=int(v["port"]),
                                            server_listener=self)
        self.port = self.server.port
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        from std_msgs.msg import String
        self.create_subscription(String, interface.ROBOT_DESCRIPTION, self._on_description, latched, raw=True)
        for topic, type_name in FORWARDED.items():
            if topic == interface.ROBOT_DESCRIPTION:
                continue
            self.create_subscription(message_class(type_name), topic,
                                     lambda data, t=topic: self._forward(t, data), qos.STATE, raw=True,
                                     event_callbacks=qos.LEAN_SUB)
        self.get_logger().info(f"Foxglove live view on ws://{v['host']}:{self.port} (open it in the Foxglove app)")

    def _channel(self, topic: str, type_name: str):
        import foxglove
        return foxglove.Channel(topic, message_encoding="cdr", schema=foxglove.Schema(
            name=type_name, encoding="ros2msg", data=schema_text(type_name).encode()))

    # --------------------------------------------------------------- ROS -> Foxglove
    def _forward(self, topic: str, data: bytes):
        t = stamp_of(data)
        self.channels[topic].log(data, log_time=t if t is not None else self.get_clock().now().nanoseconds)
        if topic == interface.ODOM:
            from nav_msgs.msg import Odometry
            m = deserialize_message(data, Odometry)
            p, q = m.pose.pose.position, m.pose.pose.orientation
            self._odom[t] = ((p.x, p.y, p.z), (q.x, q.y, q.z, q.w))
            while len(self._odom) > 64:          # the poses of the last periods, for the next /joint_states
                self._odom.popitem(last=False)
        elif topic == interface.JOINT_STATES and t in self._odom:
            from sensor_msgs.msg import JointState
            angles = list(deserialize_message(data, JointState).position)
            self.channels[interface.TF].log(encode(tf_message(t, *self._odom[t], angles)), log_time=t)

    def _on_description(self, data: bytes):
        self._urdf = data
        self.channels[interface.ROBOT_DESCRIPTION].log(data, log_time=self.get_clock().now().nanoseconds)

    # ------------------------------------------------------------ Foxglove listener
    def on_subscribe(self, client, channel):
        """A client that subscribes to the (latched) robot description gets it at once."""
        if channel.topic == interface.ROBOT_DESCRIPTION and self._urdf is not None:
            self.channels[interface.ROBOT_DESCRIPTION].log(self._urdf, log_time=self.get_clock().now().nanoseconds)

    def destroy_node(self):
        self.server.stop()
        return super().destroy_node()


def main(args=None):
    run(FoxgloveView, "foxglove_view", args)


if __name__ == "__main__":
    main()

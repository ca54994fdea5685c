"""`ros2 run quadruped_view foxglove_view`: the running graph, live, in the Foxglove app.

Serves the graph over Foxglove's WebSocket protocol (the `foxglove-sdk` server), bound to
127.0.0.1 by default: connect the app to ws://127.0.0.1:8765. It forwards, as their own ROS 2
types (ros2msg schemas, CDR messages, untouched bytes), /robot_description, /tf, /tf_static, /odom,
/joint_states, /trunk_rpy, /imu and every leg's /<LEG>/phase_state and /<LEG>/leg_state, so the 3D
panel draws the robot from the URDF while plots show roll, foot forces and phases as the gait forms.

Translates only: ROS messages in, Foxglove channels out. Off the lock-step path: it lets messages
collect for ``batch_period`` between wake-ups, like the recorder.
"""
from __future__ import annotations

from rclpy.node import Node
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy

from quadruped_description import interface
from quadruped_description.model import LEGS
from quadruped_recorder.bag import message_class, schema_text, stamp_of
from quadruped_runtime import qos
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.parameters import Param
from quadruped_runtime.ros_parameters import declare

TF_TYPE = "tf2_msgs/msg/TFMessage"
LATCHED = {interface.ROBOT_DESCRIPTION: "std_msgs/msg/String", interface.TF_STATIC: TF_TYPE}   # sent once
FORWARDED = {**LATCHED, interface.TF: TF_TYPE, interface.ODOM: "nav_msgs/msg/Odometry",
             interface.JOINT_STATES: "sensor_msgs/msg/JointState", interface.TRUNK_RPY: "geometry_msgs/msg/Vector3Stamped",
             interface.IMU: "sensor_msgs/msg/Imu",
             **{interface.phase_state_topic(leg): interface.PHASE_STATE_TYPE for leg in LEGS},
             **{interface.leg_state_topic(leg): interface.LEG_STATE_TYPE for leg in LEGS}}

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
        self._latched = {}                               # topic -> its latched message, for late clients
        self.channels = {t: self._channel(t, ty) for t, ty in FORWARDED.items()}
        self.server = foxglove.start_server(name="quadruped", host=v["host"], port=int(v["port"]),
                                            server_listener=self)
        self.port = self.server.port
        latched = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                             durability=DurabilityPolicy.TRANSIENT_LOCAL)
        for topic, type_name in FORWARDED.items():
            self.create_subscription(message_class(type_name), topic, lambda data, t=topic: self._forward(t, data),
                                     latched if topic in LATCHED else qos.STATE, raw=True,
                                     event_callbacks=qos.LEAN_SUB)
        self.get_logger().info(f"Foxglove live view on ws://{v['host']}:{self.port} (open it in the Foxglove app)")

    def _channel(self, topic: str, type_name: str):
        import foxglove
        return foxglove.Channel(topic, message_encoding="cdr", schema=foxglove.Schema(
            name=type_name, encoding="ros2msg", data=schema_text(type_name).encode()))

    # --------------------------------------------------------------- ROS -> Foxglove
    def _forward(self, topic: str, data: bytes):
        if topic in LATCHED:
            self._latched[topic] = data
            t = self.get_clock().now().nanoseconds
        else:          # sim time: the header's stamp (a TFMessage's is its first transform's)
            t = stamp_of(data, 8 if topic == interface.TF else 4)
        self.channels[topic].log(data, log_time=t if t is not None else self.get_clock().now().nanoseconds)

    # ------------------------------------------------------------ Foxglove listener
    def on_subscribe(self, client, channel):
        """A client that subscribes to a latched topic (the robot description, /tf_static) gets it at once."""
        if channel.topic in self._latched:
            self.channels[channel.topic].log(self._latched[channel.topic],
                                             log_time=self.get_clock().now().nanoseconds)

    def destroy_node(self):
        self.server.stop()
        return super().destroy_node()


def main(args=None):
    run(FoxgloveView, "foxglove_view", args)


if __name__ == "__main__":
    main()

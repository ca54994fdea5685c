"""The live Foxglove view: a WebSocket client speaking Foxglove's protocol, on loopback, gets the
robot's transforms (/tf, and the latched /tf_static) and its roll as the graph walks."""
import json
import math
import struct

from mcap.records import Schema
from mcap_ros2.decoder import DecoderFactory
from rclpy.parameter import Parameter

from leg_controller.leg_controller_node import LegControllerNode
from quadruped_description import model
from quadruped_sim.simulator_node import Simulator
from quadruped_view.foxglove_node import FoxgloveView


def test_a_foxglove_client_receives_live_transforms_and_roll(graph):
    from websockets.sync.client import connect

    sim = graph.add(Simulator)
    for leg in model.LEGS:
        graph.add(LegControllerNode, leg=leg, parameter_overrides=[Parameter("dy_aep", value=0.01)] if leg[0] == "F"
                  else [])
    view = graph.add(FoxgloveView, parameter_overrides=[Parameter("port", value=0)])
    assert view.port > 0
    listening = [ln.split()[1] for ln in open("/proc/net/tcp").read().splitlines()[1:] if ln.split()[3] == "0A"]
    assert f"0100007F:{view.port:04X}" in listening                      # bound to 127.0.0.1 only
    assert not any(a.endswith(f":{view.port:04X}") and not a.startswith("0100007F") for a in listening)
    graph.spin_until(lambda: sim.world.time > 0.2, 60, "the walk under way")
    got = {}
    with connect(f"ws://127.0.0.1:{view.port}", subprotocols=["foxglove.sdk.v1", "foxglove.websocket.v1"],
                 open_timeout=10) as ws:
        channels, subscribed = {}, False
        deadline = sim.world.time + 1.0
        while sim.world.time < deadline and not ({"/tf", "/tf_static", "/trunk_rpy", "/robot_description"} <= set(got)):
            graph.spin_for(0.02)
            try:
                frame = ws.recv(timeout=0.01)
            except TimeoutError:
                continue
            if isinstance(frame, str):
                msg = json.loads(frame)
                if msg["op"] == "advertise":
                    channels.update({c["id"]: c for c in msg["channels"]})
                if not subscribed and {"/tf", "/tf_static", "/trunk_rpy", "/robot_description"} <= {c["topic"] for c in channels.values()}:
                    wanted = [c for c in channels.values() if c["topic"] in ("/tf", "/tf_static", "/trunk_rpy", "/robot_description")]
                    ws.send(json.dumps({"op": "subscribe", "subscriptions": [
                        {"id": k, "channelId": c["id"]} for k, c in enumerate(wanted)]}))
                    subs = {k: c for k, c in enumerate(wanted)}
                    subscribed = True
            elif frame[0] == 1:                               # message data: op, subscription, time, payload
                sub, _ = struct.unpack_from("<IQ", frame, 1)
                c = subs[sub]
                schema = Schema(id=0, name=c["schemaName"], encoding=c["schemaEncoding"], data=c["schema"].encode())
                got.setdefault(c["topic"], DecoderFactory().decoder_for(c["encoding"], schema)(frame[13:]))
    tf, rpy = got["/tf"], got["/trunk_rpy"]
    assert len(tf.transforms) == 13                                      # base_link and the 12 moving joints
    assert (tf.transforms[0].header.frame_id, tf.transforms[0].child_frame_id) == ("odom", "base_link")
    assert {t.child_frame_id for t in tf.transforms} >= {f"{leg}_foot" for leg in model.LEGS}
    static = got["/tf_static"].transforms                                  # latched: sent to a late client
    assert [t.header.frame_id for t in static] == [f"{leg}_foot" for leg in model.LEGS] and len(static) == 4
    assert math.isfinite(rpy.vector.x) and abs(rpy.vector.x) < 0.5        # the trunk's roll, live
    assert "<robot" in got["/robot_description"].data

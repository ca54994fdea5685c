"""`ros2 run coordination ascending_coordination`: Eq 5.2-5.4 on a live graph.

Translates only: the four phase states of a control period -> AscendingCoordination ->
the forelegs' /<LEG>/modulation, stamped with that period. The forelegs' controllers then
wait for it before answering the next state (lock-step stays deterministic); when this
node stops they fall back to zero modulation (docs/interfaces.md).
"""
from __future__ import annotations

from rclpy.node import Node
from rclpy.serialization import deserialize_message
from quadruped_msgs.msg import Modulation, PhaseState

from quadruped_description import interface
from quadruped_runtime import qos
from quadruped_description.model import LEGS
from quadruped_runtime.node_main import default_sim_time, run
from quadruped_runtime.codec import Record
from quadruped_runtime.ros_parameters import declare
from quadruped_runtime.stamps import to_ns

from .ascending import PAIRS, AscendingCoordination
from .params import PARAMETERS, core_arguments



class _State:
    """A phase state as the core reads it: one attribute per PhaseState field."""

    def __init__(self, values):
        self.__dict__.update(zip(interface.PHASE_STATE_FIELDS, values))


class CoordinationNode(Node):
    def __init__(self, **kwargs):
        super().__init__("ascending_coordination", **kwargs)
        default_sim_time(self)
        v = declare(self, PARAMETERS, lambda _: self._rebuild())
        self._rebuild(v)
        self.pending: dict[int, dict] = {}
        self._done_ns = -1     # the last period computed: Eq 5.2-5.4 keep state, so each period once
        # one modulation message per foreleg, holding the last period's values (sent again for a re-sent
        # phase state)
        self._out = {fore: b"" for _, fore in PAIRS}
        self._phase_codecs = {leg: Record(PhaseState, leg) for leg in LEGS}     # serialized records (codec)
        self._mod_codecs = {fore: Record(Modulation, fore) for _, fore in PAIRS}
        self.pubs = {fore: self.create_publisher(Modulation, interface.modulation_topic(fore), qos.COMMAND,
                                                 event_callbacks=qos.LEAN_PUB) for _, fore in PAIRS}
        for leg in LEGS:
            self.create_subscription(PhaseState, interface.phase_state_topic(leg),
                                     lambda data, leg=leg: self._on_phase(leg, data), qos.COMMAND,
                                     raw=True, event_callbacks=qos.LEAN_SUB)
        self.get_logger().info("ascending coordination running (Eq 5.2-5.4)")

    def _rebuild(self, v=None):
        v = v or {p.name: self.get_parameter(p.name).value for p in PARAMETERS}
        self.core = AscendingCoordination(**core_arguments(v))

    def _on_phase(self, leg: str, data: bytes):
        codec = self._phase_codecs[leg]
        decoded = codec.decode(data)
        if decoded is None:       # another serializer's bytes: take the message if it is this leg's
            try:
                msg = deserialize_message(data, PhaseState)
            except Exception:      # noqa: BLE001 - a malformed message is ignored, never a crash
                msg = None
            if msg is None or msg.leg != leg:
                self.get_logger().warning(f"ignored a {interface.phase_state_topic(leg)} message that is not {leg}'s "
                                          "phase state (docs/interfaces.md)", throttle_duration_sec=5.0)
                return
            decoded = to_ns(msg.header.stamp), codec.values_of(msg)
        ns, values = decoded
        if ns < self._done_ns:
            if ns != 0:
                return            # a straggler of a period already computed
            self._rebuild()       # the simulator was reset: start Eq 5.2-5.4 afresh
            self._done_ns, self.pending = -1, {}
        if ns == self._done_ns:   # a leg re-sent its answer to a re-published state: so do we
            for fore, m in self._out.items():
                self.pubs[fore].publish(m)
            return
        row = self.pending.setdefault(ns, {})
        row[leg] = _State(values)
        if len(row) < len(LEGS):
            return
        del self.pending[ns]
        for old in [k for k in self.pending if k < ns]:
            del self.pending[old]
        out = self.core.update(row)
        self._done_ns = ns
        for fore in self._out:
            self._out[fore] = self._mod_codecs[fore].encode(ns, out[fore])
            self.pubs[fore].publish(self._out[fore])


def main(args=None):
    run(CoordinationNode, "ascending_coordination", args)


if __name__ == "__main__":
    main()

"""The simulator's command intake (needs rclpy): every leg's /<LEG>/joint_command, decoded, checked, and obeyed
only from the leg's owner (quadruped_sim.ownership). Whatever is refused is counted by kind and by sending
node, logged once per distinct reason, and put on /diagnostics; it changes nothing else (the lock-step
bookkeeping, the world and the trajectory never see it). docs/interfaces.md, "Bad input and faults".
"""
from __future__ import annotations

import math
import time

from diagnostic_msgs.msg import KeyValue
from rclpy.serialization import deserialize_message
from quadruped_msgs.msg import LegCommand

from quadruped_description import interface, model
from quadruped_runtime import qos
from quadruped_runtime.codec import Record
from quadruped_runtime.senders import SenderSubscription, sender_node
from quadruped_runtime.stamps import to_ns as stamp_ns

from .ownership import Claim, Ownership

GRAPH_REFRESH = 0.1      # wall s: the graph (who publishes on a command topic) is asked at most this often


class CommandIntake:
    MAX_LOGGED_REASONS = 50    # distinct rejection reasons logged per leg; every rejection is counted

    def __init__(self, node, accept, owner_lost, changed):
        """accept(i, leg, stamp_ns, command): a valid command from the leg's owner; owner_lost(leg): whether the
        simulator has lost the leg's controller; changed(): something to report on /diagnostics."""
        self.node, self._accept, self._owner_lost, self._changed = node, accept, owner_lost, changed
        self.owners = Ownership(model.LEGS)
        self.rejected = {leg: {} for leg in model.LEGS}   # reason kind -> count
        self.last_reason = {leg: "" for leg in model.LEGS}
        self._logged_reasons = {leg: set() for leg in model.LEGS}
        self._codecs = [Record(LegCommand, leg) for leg in model.LEGS]
        self._names: dict[bytes, str] = {}      # publisher GID -> its node, as the graph last said
        self._present: dict[str, set] = {}      # topic -> GIDs of its publishers at the last look
        self._looked = {}                       # topic -> wall time of the last look
        self.subscriptions = [SenderSubscription(node, LegCommand, interface.command_topic(leg), qos.COMMAND,
                                                 lambda data, gid, i=i, leg=leg: self._on_bytes(i, leg, data, gid))
                              for i, leg in enumerate(model.LEGS)]

    # ------------------------------------------------------------------ the graph
    def _look(self, topic: str, force: bool = False) -> None:
        now = time.monotonic()
        if not force and now - self._looked.get(topic, -math.inf) < GRAPH_REFRESH:
            return
        self._looked[topic] = now
        present = set()
        for info in self.node.get_publishers_info_by_topic(topic):
            gid = bytes(info.endpoint_gid[:16])
            name = sender_node(info)
            if name is not None:                # a node the graph has not named yet is asked for again
                self._names[gid] = name
            present.add(gid)
        self._present[topic] = present

    def name_of(self, leg: str, gid: bytes | None) -> str:
        if gid is None:
            return ""
        if gid not in self._names:
            self._look(interface.command_topic(leg))
        return self._names.get(gid, f"an unknown node (publisher {gid.hex()}, not yet in the graph)")

    def _gone(self, leg: str) -> bool:
        """The owner's publisher was in the graph and has left it (its node ended or was killed and
        discovery has noticed)."""
        owner, topic = self.owners.owner[leg], interface.command_topic(leg)
        self._look(topic)
        return owner in self._names and owner not in self._present.get(topic, ())

    def hand_over(self, leg: str, node_name: str) -> None:
        self.owners.hand_over(leg, node_name)
        if node_name:
            self.node.get_logger().info(f"{leg}: handed over to {node_name} from its next command")

    # -------------------------------------------------------------------- input
    def reject(self, leg: str, kind: str, reason: str):
        """Refuse a command: count it by kind (on /diagnostics), log each distinct reason once."""
        counts = self.rejected[leg]
        counts[kind] = counts.get(kind, 0) + 1
        self.last_reason[leg] = reason
        logged = self._logged_reasons[leg]
        if reason in logged or len(logged) > self.MAX_LOGGED_REASONS:
            return
        logged.add(reason)
        if len(logged) > self.MAX_LOGGED_REASONS:
            self.node.get_logger().warning(f"more than {self.MAX_LOGGED_REASONS} distinct reasons to reject {leg} "
                                           "commands: further ones are only counted on /diagnostics")
        else:
            self.node.get_logger().warning(f"rejected a {leg} joint command ({kind}): {reason}; the previous "
                                           "command stays in force (repeats are counted on /diagnostics)")
        self._changed()

    def _on_bytes(self, i: int, leg: str, data: bytes, gid: bytes):
        """A command as a controller sends it is decoded by its codec; anything else (another leg's name,
        another serializer's bytes) is deserialized and checked in full. Then: is it the owner's?"""
        decoded = self._codecs[i].decode(data)
        try:
            if decoded is None:
                msg = deserialize_message(data, LegCommand)
                ns, command = stamp_ns(msg.header.stamp), interface.command_of(leg, msg)
            else:
                ns, command = decoded[0], interface.check_command(leg, decoded[1])
        except interface.CommandError as e:
            self.reject(leg, "invalid", str(e))
            return
        except Exception as e:      # noqa: BLE001 - nothing a publisher sends may stop the simulator
            self.reject(leg, "undecodable", f"{type(e).__name__}: {e}")
            return
        if gid == self.owners.owner[leg]:      # the owner's command, every control period: nothing else to ask
            self._accept(i, leg, ns, command)
            return
        claim = self.owners.claim(leg, gid, lambda g: self.name_of(leg, g),
                                  lambda: self._owner_lost(leg) or self._gone(leg))
        if claim is Claim.REFUSED:
            self.reject(leg, "not the owner", f"{self.name_of(leg, gid)} is not {leg}'s owner "
                        f"({self.name_of(leg, self.owners.owner[leg]) or self.owners.successor[leg]}); hand a leg "
                        f"over with quadruped swap or the simulator's parameter owner.{leg}")
            return
        if claim is not Claim.OWNER:
            self.node.get_logger().info(f"{leg}: {claim.value}: owned by {self.name_of(leg, gid)} from now on")
            self._changed()
        self._accept(i, leg, ns, command)

    # ------------------------------------------------------------------ output
    def refused_by_node(self, leg: str) -> dict:
        """The refusals on ``leg`` per sending node, as the graph names the publishers now (a publisher refused
        before discovery had named it is counted under its node once it has)."""
        out = {}
        for gid, n in self.owners.refused[leg].items():
            name = self.name_of(leg, gid)
            out[name] = out.get(name, 0) + n
        return out

    def diagnostics(self, leg: str) -> list:
        values = [KeyValue(key="owner", value=self.name_of(leg, self.owners.owner[leg]))]
        if self.owners.successor[leg]:
            values.append(KeyValue(key="handed over to", value=self.owners.successor[leg]))
        values += [KeyValue(key=f"rejected: {k}", value=str(v)) for k, v in self.rejected[leg].items()]
        values += [KeyValue(key=f"refused from {n}", value=str(v)) for n, v in self.refused_by_node(leg).items()]
        return values

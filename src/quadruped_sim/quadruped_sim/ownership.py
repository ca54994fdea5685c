"""One owner per leg (no rclpy): which publisher's commands the simulator obeys (docs/interfaces.md, "One owner
per leg").

A leg's owner is one publisher, known by its GID (quadruped_runtime.senders), not by its node's name: a second
controller started by mistake under the same name is a different publisher. A publisher becomes the owner

* by **registering**: the first valid command on a leg nobody owns;
* by an explicit **hand-over**: the simulator's parameter ``owner.<LEG>`` names a node (``quadruped swap`` sets
  it to the new controller before activating it); that node's publisher becomes the owner at its next valid
  command. Naming a node hands over once: a later, different publisher of that name is refused;
* by **taking over a lost leg**: the owner's controller was declared lost (lock-step: no answer within
  ``lockstep_timeout``; free-running: no command for as long) or its publisher left the graph; the first valid
  command from another publisher takes the leg (a controller restarted with ``ros2 run`` after a kill).

Anything else is refused and counted per sending publisher (named by its node when reported). This is protection against mistakes and outside
processes on an open DDS domain, not cryptography; DDS Security's access control (SROS2) is where a stock
Jazzy install can add that.
"""
from __future__ import annotations

from enum import Enum
from typing import Callable


class Claim(Enum):
    OWNER = "owner"                  # the owner's command
    REGISTERED = "registered"        # the first valid command on a leg nobody owned
    HANDED_OVER = "handed over"      # from the node owner.<LEG> names
    TAKEN_OVER = "taken over"        # the owner was lost or left the graph
    REFUSED = "refused"


class Ownership:
    def __init__(self, legs):
        self.owner: dict[str, bytes | None] = {leg: None for leg in legs}   # the owner's publisher GID
        self.owner_name = {leg: "" for leg in legs}
        self.successor = {leg: "" for leg in legs}       # a node named by owner.<LEG>, not yet bound
        self.refused: dict[str, dict[bytes, int]] = {leg: {} for leg in legs}   # sending publisher -> count

    def hand_over(self, leg: str, node: str) -> None:
        """owner.<LEG> was set: ``node``'s publisher becomes the owner at its next valid command ('' = none)."""
        self.successor[leg] = node

    def claim(self, leg: str, sender: bytes, name_of: Callable[[bytes], str],
              owner_lost: Callable[[], bool]) -> Claim:
        """A valid command on ``leg`` from the publisher ``sender``: obey it or not (and who owns the leg now).
        ``name_of(gid)`` names a publisher's node (from the graph); ``owner_lost()`` says whether the owner is lost
        or gone. Both are asked only when the sender is not the owner."""
        if sender == self.owner[leg]:
            return Claim.OWNER
        name = name_of(sender)
        if self.successor[leg] and name == self.successor[leg]:
            verdict = Claim.HANDED_OVER
            self.successor[leg] = ""
        elif self.owner[leg] is None and not self.successor[leg]:
            verdict = Claim.REGISTERED
        elif self.owner[leg] is not None and owner_lost():
            verdict = Claim.TAKEN_OVER
        else:
            counts = self.refused[leg]
            counts[sender] = counts.get(sender, 0) + 1
            return Claim.REFUSED
        self.owner[leg], self.owner_name[leg] = sender, name
        return verdict

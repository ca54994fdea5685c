"""The lock-step protocol between the simulator and the leg controllers (pure Python, no rclpy).

The simulator publishes a state stamped with sim time t; each leg controller answers it with
one command stamped t; once every active controller has answered t, the world advances one
control period (docs/interfaces.md, "Lock-step"). Both ends keep their half of the rules here,
so the simulator node, the leg-controller node and the in-process runner share one
implementation, tested on its own (test/test_lockstep.py):

* ``Stepper`` (the simulator's half): which legs have registered (sent a command), which are
  lost (silent too long: their last command is held and the world steps without them),
  which have answered the current state, and whether the world may step.
* ``Answerer`` (a leg controller's half): answer each state once, with the time step since
  the last one; answer a re-published state again; with the ascending coordination
  (``wait_for_modulation``), answer a state only once the modulation computed from the
  previous period has arrived; a state older than the last one means the world was reset.
"""
from __future__ import annotations

from enum import Enum
from typing import NamedTuple
from quadruped_description.timebase import seconds


# ------------------------------------------------------------------ the simulator's half
class Verdict(Enum):
    ACCEPTED = "accepted"        # the command answers the current state (or, free-running, any past one)
    STALE = "stale stamp"        # lock-step: an older state; free-running: older than the command in force.
                                 # Refused, but the leg is registered
    FUTURE = "future stamp"      # it claims a state that was never published; refused


class Receipt(NamedTuple):
    verdict: Verdict
    registered: bool = False     # this command registered the leg
    back: bool = False           # the leg had been lost and is back


class Stepper:
    def __init__(self, legs, wait_for_legs=()):
        self.legs = tuple(legs)
        self.wait_for = set(wait_for_legs)
        self.registered: set[str] = set()
        self.lost: set[str] = set()
        self.answered = {leg: -1 for leg in self.legs}   # stamp of each leg's last accepted answer

    def command(self, leg: str, stamp_ns: int, now_ns: int, lockstep: bool = True) -> Receipt:
        """A command from ``leg`` answering the state ``stamp_ns``, while the world is at ``now_ns``."""
        if stamp_ns > now_ns:
            return Receipt(Verdict.FUTURE)
        back = leg in self.lost
        self.lost.discard(leg)
        new = leg not in self.registered
        self.registered.add(leg)
        if stamp_ns < (now_ns if lockstep else self.answered[leg]):
            return Receipt(Verdict.STALE, new, back)     # lock-step: not the current state; free: older than in force
        self.answered[leg] = stamp_ns
        return Receipt(Verdict.ACCEPTED, new, back)

    def active(self) -> set[str]:
        return self.registered - self.lost

    def started(self) -> bool:
        """Every leg the first step waits for has registered, and someone is answering."""
        return bool(self.active()) and self.wait_for <= self.registered

    def ready(self, now_ns: int) -> bool:
        """The world may advance from ``now_ns``: every active leg has answered it."""
        return self.started() and all(self.answered[leg] == now_ns for leg in self.active())

    def late(self, now_ns: int) -> list[str]:
        """Active legs that have not answered ``now_ns`` (once the walk has started)."""
        if not self.started():
            return []
        return [leg for leg in self.legs if leg in self.active() and self.answered[leg] != now_ns]

    def lose(self, legs) -> None:
        """Declare legs lost: the world steps without them until they answer again."""
        self.lost.update(legs)

    def reset(self) -> None:
        """The world went back to t = 0: nobody has answered it yet."""
        self.answered = {leg: -1 for leg in self.legs}


# ---------------------------------------------------------------- a leg controller's half
class Action(Enum):
    ANSWER = "answer"     # step the controller by dt and send the command
    RESEND = "resend"     # the state was re-published: send the same answer again
    SKIP = "skip"         # inactive: keep the clock, send nothing
    WAIT = "wait"         # the modulation of the previous period has not arrived yet


class Decision(NamedTuple):
    action: Action
    dt: float = 0.0       # seconds since the last state answered (ANSWER)
    reset: bool = False   # the world was reset: start the controller afresh (ANSWER)


# After a gap longer than this many periods (the controller was stopped or frozen) a leg controller
# steps this many, not the gap: jumping the oscillator over a 1 s freeze made 8 of 32 frozen walks
# fall, 0 of 32 with the limit (`quadruped experiment freeze`, docs/interfaces.md). Lock-step never
# has a gap; free-running rarely one this long.
MAX_STEP_PERIODS = 5
DEFAULT_STEP_LIMIT = "default"     # Answerer(max_step_ns=...): MAX_STEP_PERIODS periods (None: no limit)


class Answerer:
    def __init__(self, period_ns: int, wait_for_modulation: bool = False,
                 max_step_ns: int | str | None = DEFAULT_STEP_LIMIT):
        self.period_ns = period_ns       # dt of the first answer (no previous state)
        # the longest step (default MAX_STEP_PERIODS periods; None: no limit, the whole gap)
        self.max_step_ns = MAX_STEP_PERIODS * period_ns if max_step_ns == DEFAULT_STEP_LIMIT else max_step_ns
        self.last_ns = None              # the last state answered (or passed while inactive)
        # stamp of the last modulation: None = no coordination running; -1 = expected, none yet
        self.modulation_ns = -1 if wait_for_modulation else None
        self.waiting_since = None        # wall time since an answer waits for the modulation

    def decide(self, stamp_ns: int, active: bool, wall_now=None) -> Decision:
        """What to do with the state ``stamp_ns``; ``wall_now`` (any clock) times a wait."""
        last = self.last_ns
        if stamp_ns == last:
            return Decision(Action.RESEND)
        if not active:
            self.last_ns = stamp_ns      # keep the clock, so that dt is one period when activated
            return Decision(Action.SKIP)
        if self.modulation_ns is not None and last is not None and self.modulation_ns < last <= stamp_ns:
            if self.waiting_since is None:
                self.waiting_since = wall_now
            return Decision(Action.WAIT)
        self.waiting_since = None
        reset = last is not None and stamp_ns < last
        gap = self.period_ns if last is None or reset else stamp_ns - last
        if self.max_step_ns is not None and gap > self.max_step_ns:
            gap = self.max_step_ns
        dt = seconds(gap)
        self.last_ns = stamp_ns
        return Decision(Action.ANSWER, dt, reset)

    def on_modulation(self, stamp_ns: int) -> bool:
        """The modulation computed from the state ``stamp_ns`` arrived; True if it is the first."""
        first = self.modulation_ns is None or self.modulation_ns < 0
        self.modulation_ns = stamp_ns
        return first

    def modulation_overdue(self, wall_now, timeout) -> bool:
        """An answer has waited longer than ``timeout`` for the modulation."""
        return self.waiting_since is not None and wall_now - self.waiting_since > timeout

    def modulation_stopped(self) -> None:
        """The coordination is gone: answer without waiting from now on."""
        self.modulation_ns = None
        self.waiting_since = None

    def take_over(self, stamp_ns, answered_by_other: bool) -> None:
        """On activation, with the state ``stamp_ns`` current: the old controller answered it
        already (then wait for the next), or nobody did (then answer it, one period on)."""
        if answered_by_other:
            self.last_ns = stamp_ns
        elif stamp_ns is not None and self.last_ns == stamp_ns:
            self.last_ns = stamp_ns - self.period_ns

"""Lateral push of thesis Sec 5.2.1: a force toward the robot's left at the trunk's centre of
mass for 0.1 s, from the onset of the swing phase of a chosen leg in a chosen cycle; no rclpy.
"""
from __future__ import annotations

from dataclasses import dataclass

from quadruped_description.model import LEGS


@dataclass
class LateralPush:
    leg: str = "FL"            # timing: the swing onset of this leg
    force: float = 5.0         # N, toward the left (+y, world frame)
    duration: float = 0.1      # s
    after: float = 5.0         # s of sim time: steady state reached (App. D: ~1.6 s)
    cycle: int = 1             # the cycle-th swing onset of `leg` after `after`
    applied_at: float | None = None
    _count: int = 0

    def __post_init__(self):
        if self.leg not in LEGS:
            raise ValueError(f"unknown leg {self.leg!r}: expected one of {', '.join(LEGS)}")
        if self.duration <= 0 or self.cycle < 1:
            raise ValueError("duration must be > 0 and cycle >= 1")

    def due(self, t: float, liftoff: bool) -> bool:
        """True exactly once: at the chosen swing onset of the chosen leg."""
        if self.applied_at is not None or not liftoff or t < self.after:
            return False
        self._count += 1
        if self._count == self.cycle:
            self.applied_at = t
            return True
        return False

    @property
    def vector(self):
        return (0.0, float(self.force), 0.0)

    def update(self, t, states, world):
        """In-process use: push the world when due."""
        if self.due(t, bool(states[self.leg].liftoff)):
            world.push(self.vector, self.duration)

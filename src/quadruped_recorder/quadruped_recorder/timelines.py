"""A bag's log time across simulator resets (no rclpy).

The simulator's ``~/reset`` takes sim time back to 0 (App. D's pose at t = 0), and the recorder's log
times are sim stamps. Written as they are, a bag that spans a reset holds two runs on one time axis,
and every reader, which orders by log time, interleaves them. So log time = stamp + the offset of the
stamp's timeline: each new timeline starts one control period after the newest stamp of the one before,
and a bag's log time never goes back. The stamps inside the messages stay the simulator's.

Who says a new timeline began: a topic only the simulator publishes, once per stamp (``authorities``),
whose stamp goes back. Each such topic moves to its next timeline on its own (DDS keeps one writer's
order), so the first of them to go back opens it and the others join it. Any other message (a leg
controller's, /diagnostics) belongs to the newest timeline whose stamps it fits, within ``slack`` of
that timeline's newest stamp: a message of the old run that arrives after the reset keeps the old
offset.
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass
class Timeline:
    offset_ns: int          # log time = stamp + offset_ns
    newest_ns: int          # the newest stamp seen in it


class Timelines:
    def __init__(self, authorities, step_ns: int, slack_ns: int):
        """``authorities``: topics whose stamps go back only at a reset; ``step_ns``: the gap left between two
        timelines (a control period); ``slack_ns``: how far ahead of a timeline's newest stamp a message
        may be and still belong to it."""
        self.authorities = frozenset(authorities)
        self.step, self.slack = step_ns, slack_ns
        self.lines: list[Timeline] = []
        self._last = {}             # authority topic -> (its timeline index, its last stamp)

    @property
    def resets(self) -> int:
        """Timelines begun after the first: the simulator's resets seen."""
        return max(len(self.lines) - 1, 0)

    def place(self, topic: str, stamp_ns: int) -> tuple[int, int]:
        """(log time, timeline index) of a message on ``topic`` stamped ``stamp_ns``."""
        if not self.lines:
            self.lines.append(Timeline(0, stamp_ns))
        if topic in self.authorities:
            k, last = self._last.get(topic, (0, stamp_ns))
            if stamp_ns < last:                      # this topic's sim time went back: its next timeline
                k += 1
                if k == len(self.lines):
                    before = self.lines[-1]
                    self.lines.append(Timeline(before.offset_ns + before.newest_ns + self.step, stamp_ns))
            self._last[topic] = (k, stamp_ns)
        else:
            k = next((i for i in range(len(self.lines) - 1, -1, -1)
                      if stamp_ns <= self.lines[i].newest_ns + self.slack), len(self.lines) - 1)
        line = self.lines[k]
        line.newest_ns = max(line.newest_ns, stamp_ns)
        return stamp_ns + line.offset_ns, k

"""Free-running actuation and how well the graph keeps its control period (no rclpy).

Free-running, a command acts a fixed actuation delay after the state it answers: the command
answering the state of period k acts from period k + d (``actuation_delay`` d, in control
periods). That is the read -> update -> write cycle of ros2_control with the write landing d
cycles later, as on a real leg whose bus and drive add a delay; lock-step is d = 0. With a
fixed d, a free-running trial whose commands all arrive in time is the in-process runner's
trajectory with the same delay (``inprocess.simulate`` of ``--set sim.mode=free sim.actuation_delay=d``). A command that misses
its period (late) acts from the next period it can; meanwhile the leg holds its last command.

``PeriodStats`` measures, in wall time on the simulator's steady clock:

* the achieved real-time factor: sim time advanced / wall time spent running (pauses excluded);
* answer latency: wall time from publishing a state to receiving a leg's command answering it;
* free-running, per leg and period, whether the command due in that period was there (*on
  time*), came after it (*late*), or never came (*missing*).
"""
from __future__ import annotations

import collections

import numpy as np
from quadruped_description.timebase import seconds


class DelayedCommands:
    """Commands waiting for their period: each acts ``delay_ns`` after the state it answers."""

    def __init__(self, legs, delay_ns: int):
        self.delay_ns = delay_ns
        self.legs = tuple(legs)
        self.reset()

    def reset(self) -> None:
        """Forget every command: sim time went back (the simulator's ~/reset), and the old timeline's stamps would
        hold every new command back as older than the one in force."""
        self.pending = {leg: collections.deque() for leg in self.legs}   # (stamp, command), oldest first
        self.applied = {leg: -1 for leg in self.legs}                     # stamp of the command in force
        self.first = {}                                                   # stamp of each leg's first command

    def add(self, leg: str, stamp_ns: int, command, now_ns: int) -> bool:
        """Queue a command; True if its period has already begun (it is late)."""
        self.pending[leg].append((stamp_ns, command))
        return stamp_ns + self.delay_ns < now_ns

    def due(self, now_ns: int):
        """For the period starting at ``now_ns``: ({leg: command to act from now}, legs on time).

        A leg is on time when the command in force is the one due now: the one answering the
        state ``delay`` periods ago (or, in a leg's first ``delay`` periods, its first command)."""
        limit = now_ns - self.delay_ns
        act, on_time = {}, set()
        for leg, queue in self.pending.items():
            newest = None
            if queue and self.applied[leg] < 0:
                newest = queue.popleft()      # a leg's first command acts at once: nothing to hold before it
                self.first[leg] = newest[0]
            while queue and queue[0][0] <= limit:
                newest = queue.popleft()
            if newest is not None and newest[0] > self.applied[leg]:
                self.applied[leg] = newest[0]
                act[leg] = newest[1]
            if self.applied[leg] >= 0 and self.applied[leg] == max(limit, self.first[leg]):
                on_time.add(leg)
        return act, on_time


class Ring:
    """The last ``size`` numbers, in one buffer allocated at the start: its memory never grows (a bounded deque of
    Python floats grows to 32 bytes a value until it is full, +6.4 MB for 200,000 over the first hour of a slow
    free-running walk, which an hour's soak showed as the simulator's growth)."""

    def __init__(self, size: int):
        self._a = np.zeros(size)
        self._n = 0

    def append(self, x: float) -> None:
        self._a[self._n % len(self._a)] = x
        self._n += 1

    def __len__(self) -> int:
        return min(self._n, len(self._a))

    def values(self) -> np.ndarray:
        """The values held (oldest first)."""
        if self._n <= len(self._a):
            return self._a[:self._n].copy()
        k = self._n % len(self._a)
        return np.concatenate([self._a[k:], self._a[:k]])


class PeriodStats:
    def __init__(self, legs, history: int = 200_000):
        self.legs = tuple(legs)
        self.latency = Ring(history)      # wall s, state published -> its answer
        self._published = collections.OrderedDict()           # stamp -> wall s, the last states
        self.counts = {leg: {"due": 0, "on_time": 0, "late": 0} for leg in self.legs}
        self.run_wall = 0.0          # wall s spent running
        self.run_sim_ns = 0          # sim ns advanced while running
        self._running_since = None
        self._steady = None          # (sim ns, wall s spent) when the pace left its start-up (mark_steady)

    # ------------------------------------------------------------------ events
    def published(self, stamp_ns: int, wall: float) -> None:
        if stamp_ns not in self._published:
            self._published[stamp_ns] = wall
            while len(self._published) > 256:
                self._published.popitem(last=False)

    def answered(self, leg: str, stamp_ns: int, wall: float, late: bool = False) -> None:
        """An accepted command of ``leg`` answering the state ``stamp_ns`` (late: after its period began)."""
        sent = self._published.get(stamp_ns)
        if sent is not None:
            self.latency.append(wall - sent)
        if late:
            self.counts[leg]["late"] += 1

    def period(self, legs, on_time: set) -> None:
        """Free-running: a period began; ``legs`` were due a command, ``on_time`` had theirs."""
        for leg in legs:
            self.counts[leg]["due"] += 1
            if leg in on_time:
                self.counts[leg]["on_time"] += 1

    def running(self, on: bool, wall: float) -> None:
        """The world starts (on) or stops (off) advancing with the wall clock."""
        if on and self._running_since is None:
            self._running_since = wall
        elif not on and self._running_since is not None:
            self.run_wall += wall - self._running_since
            self._running_since = None

    def stepped(self, h_ns: int) -> None:
        self.run_sim_ns += h_ns

    def mark_steady(self, wall: float) -> None:
        """The pace has left its start-up (the adaptive pace's slow start; a fixed pace at once): what comes after
        is the world's speed (realtime_factor_steady)."""
        if self._steady is None:
            self._steady = (self.run_sim_ns, self._spent(wall))

    # ------------------------------------------------------------------ figures
    def _spent(self, wall: float) -> float:
        return self.run_wall + (wall - self._running_since if self._running_since is not None else 0.0)

    def realtime_factor(self, wall: float) -> float:
        spent = self._spent(wall)
        return seconds(self.run_sim_ns) / spent if spent > 0 else float("nan")

    def realtime_factor_steady(self, wall: float) -> float:
        """The real-time factor since mark_steady (NaN before it, or lock-step: no pace)."""
        if self._steady is None:
            return float("nan")
        spent = self._spent(wall) - self._steady[1]
        return seconds(self.run_sim_ns - self._steady[0]) / spent if spent > 0 else float("nan")

    def summary(self, wall: float) -> dict:
        lat = self.latency.values() * 1e3
        total = {k: sum(c[k] for c in self.counts.values()) for k in ("due", "on_time", "late")}
        n = total["due"]
        total["missing"] = max(0, n - total["on_time"] - total["late"])
        return {
            "realtime_factor_achieved": self.realtime_factor(wall),
            "realtime_factor_steady": self.realtime_factor_steady(wall),
            "answer_latency_p50_ms": float(np.percentile(lat, 50)) if len(lat) else float("nan"),
            "answer_latency_p99_ms": float(np.percentile(lat, 99)) if len(lat) else float("nan"),
            "answers": int(len(lat)),
            "leg_periods": n,
            "late_pct": 100.0 * total["late"] / n if n else 0.0,
            "missing_pct": 100.0 * total["missing"] / n if n else 0.0,
            "on_time_pct": 100.0 * total["on_time"] / n if n else float("nan"),
        }

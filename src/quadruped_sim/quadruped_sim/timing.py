"""How well the graph keeps its control period: the simulator's timing statistics (no rclpy).

Measured in wall time on the simulator's steady clock, for both modes:

* achieved real-time factor: sim time advanced / wall time spent running (pauses excluded);
* answer latency: wall time from publishing a state to receiving a leg's command answering it;
* free-running only, per leg and control period, what the step that follows a state found:
  the command answering that state (*on time*), only a command answering an older state
  (*late*), or no new command since the previous step (*missing*).

In free-running mode a command acts from the first physics step after it arrives: a command
answering the state of period k arrives during period k and acts from period k + 1, a fixed
actuation delay of one control period (the read -> update -> write cycle of ros2_control,
with the write landing at the next cycle). A late command still acts (it is the newest the
leg has sent); a command older than the one in force is refused (docs/interfaces.md).
"""
from __future__ import annotations

import collections

import numpy as np


class PeriodStats:
    def __init__(self, legs, history: int = 200_000):
        self.legs = tuple(legs)
        self.latency = collections.deque(maxlen=history)      # wall s, state published -> its answer
        self._published = collections.OrderedDict()           # stamp -> wall s, the last states
        self._fresh = {leg: False for leg in self.legs}       # a command arrived since the last step
        self.counts = {leg: {"on_time": 0, "late": 0, "missing": 0} for leg in self.legs}
        self.run_wall = 0.0          # wall s spent running
        self.run_sim_ns = 0          # sim ns advanced while running
        self._running_since = None

    # ------------------------------------------------------------------ events
    def published(self, stamp_ns: int, wall: float) -> None:
        if stamp_ns not in self._published:
            self._published[stamp_ns] = wall
            while len(self._published) > 256:
                self._published.popitem(last=False)

    def answered(self, leg: str, stamp_ns: int, wall: float) -> None:
        """An accepted command of ``leg`` answering the state ``stamp_ns``."""
        self._fresh[leg] = True
        sent = self._published.get(stamp_ns)
        if sent is not None:
            self.latency.append(wall - sent)

    def before_free_step(self, current_ns: int, answered: dict, active) -> None:
        """Free-running: classify each active leg's command for the state ``current_ns``."""
        for leg in active:
            if answered.get(leg, -1) == current_ns:
                kind = "on_time"
            elif self._fresh[leg]:
                kind = "late"
            else:
                kind = "missing"
            self.counts[leg][kind] += 1
            self._fresh[leg] = False

    def running(self, on: bool, wall: float) -> None:
        """The world starts (on) or stops (off) advancing with the wall clock."""
        if on and self._running_since is None:
            self._running_since = wall
        elif not on and self._running_since is not None:
            self.run_wall += wall - self._running_since
            self._running_since = None

    def stepped(self, h_ns: int) -> None:
        self.run_sim_ns += h_ns

    # ------------------------------------------------------------------ figures
    def realtime_factor(self, wall: float) -> float:
        spent = self.run_wall + (wall - self._running_since if self._running_since is not None else 0.0)
        return self.run_sim_ns * 1e-9 / spent if spent > 0 else float("nan")

    def summary(self, wall: float) -> dict:
        lat = np.asarray(self.latency) * 1e3
        total = {k: sum(c[k] for c in self.counts.values()) for k in ("on_time", "late", "missing")}
        n = sum(total.values())
        return {
            "realtime_factor_achieved": self.realtime_factor(wall),
            "answer_latency_p50_ms": float(np.percentile(lat, 50)) if len(lat) else float("nan"),
            "answer_latency_p99_ms": float(np.percentile(lat, 99)) if len(lat) else float("nan"),
            "answers": int(len(lat)),
            "leg_periods": n,
            "late_pct": 100.0 * total["late"] / n if n else 0.0,
            "missing_pct": 100.0 * total["missing"] / n if n else 0.0,
            "on_time_pct": 100.0 * total["on_time"] / n if n else float("nan"),
        }

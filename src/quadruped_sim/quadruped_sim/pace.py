"""The free-running pace: when each control period starts in wall time, and at what real-time factor
(no rclpy).

Free-running, the world advances one control period h every h / R of wall time, and a command acts
``actuation_delay`` periods after the state it answers (timing.DelayedCommands). A machine that cannot
answer within h / R makes commands late or missing, and the legs act on old commands: at R = 1 on a
machine 4x slower than the one the graph was written on, 41 % of the commands were missing and the
robot fell. Two rules keep that from happening silently:

* **No bunching.** A tick that comes late (the process was busy) does not make the next ones come
  early to catch up: the next period starts h / R after the late one. Catching up would squeeze the
  controllers' time exactly when they are behind. A tick within half a period of its due time keeps
  the schedule's phase.
  **Except where it squeezes no one**: when this process answers the states itself (a composed graph,
  the states delivered in-process: the tick hands the last period's states to the controllers and
  their commands to the world, quadruped_runtime.intra_process.deliver_now), a tick up to
  ``catch_up_periods`` late keeps the phase too, the next ones coming at least half a period apart
  until the schedule is met. Measured (docs/benchmark.md, sixteenth round), composed, interleaved with
  the rule before it: fixed R 1 achieved 0.91-0.96 against 0.74-0.85, the default 0.89-0.96 after its
  start-up against 0.71-0.83, every command on time in all 16 runs. With the controllers in another
  process, catching up cost the default a fifth of its R (0.30-0.35 against 0.43-0.45): not done there.
* **Adaptive R** (the default), judged over windows of ``window`` control periods: R starts at an
  eighth of its ceiling (``realtime_factor``) and doubles after each window whose commands were all
  on time, until the ceiling or the first window with fewer than ``target`` on time, which takes it
  back to the last R that kept up (TCP's slow start: the App. D transient is never run late to find
  out). From then on R is lowered only when a window falls short of ``target`` and so do the last
  ``judge`` windows together (a late burst the recent windows absorb is not a reason: a machine that
  holds R with 99.4 % on time has such bursts), to R x the share on time, by at least ``shrink``; the
  R of that window is remembered as where commands came late.
  After ``hold`` windows on time R is raised: by ``grow`` while it is below 0.95 of that R (never
  past it), so that a passing slowdown lowers R for a while, never for good (back within about 20
  windows); from there by ``probe`` (5 %), a probe that fails doubling the wait before the next one
  (up to 8x) and one that holds forgetting the old limit. So the pace settles just below the highest
  R at which the graph answers on time, and the probes above it cost few late commands. A world that steps slower than
  asked while every command is on time (one process holding the whole graph that cannot step faster,
  or a tick's own wake-up latency) does not lower R: nothing came late, and lowering R to what a
  window achieved ratcheted the pace down (each window achieves a little less than it asks); the pace
  it achieved is reported (``achieved``, ``reason``). With a fixed pace R is held as asked, and the
  late and missing shares say how well the graph kept it.

Three rules keep faults from ratcheting the pace down (measured: an hour of `quadruped soak` with a fault every
30 s took R from 0.2 to 0.014 before them, docs/benchmark.md):

* **One leg is not the machine.** A window whose late commands all came from one leg, the others on time, is a
  controller's own stall (stopped, killed, taking over), not the pace: its late commands are left out.
* **Limits are forgotten.** Where commands came late (``late_at``) and the longer holds of failed probes are
  forgotten ``forget`` wall seconds after that window: a slowdown that passed no longer caps R.
* **Windows are short in wall time too.** A window ends after ``window`` periods or ``window_wall`` wall seconds
  (at least 5 periods), so that at a low R the pace still adapts within seconds.
"""
from __future__ import annotations

import collections


class Pacer:
    def __init__(self, control_period: float, realtime_factor: float, adaptive: bool, window: int = 50,
                 target: float = 0.99, grow: float = 1.25, shrink: float = 0.85, hold: int = 5, probe: float = 1.05,
                 judge: int = 5, forget: float = 20.0, window_wall: float = 0.5,
                 r_min: float = 0.01, start: float | None = None, catch_up_periods: float = 5.0):
        self.h = control_period
        self.catch_up_periods = catch_up_periods   # lateness a tick that squeezes no one makes up (ticked)
        self.r_max = realtime_factor
        self.adaptive = adaptive
        self.r = realtime_factor if not adaptive else (start if start is not None else realtime_factor / 8)
        self._slow_start = adaptive and self.r < self.r_max
        self.window, self.target, self.grow, self.shrink, self.probe = window, target, grow, shrink, probe
        self.late_at = None          # the R of the last window whose commands came late (None: none yet)
        self._late_wall = None       # wall s of that window
        self.forget, self.window_wall = forget, window_wall
        self._late_legs = collections.Counter()   # late commands per leg in the current window
        self._recent = collections.deque(maxlen=judge)     # (on time, due) of the last windows at this R
        self.hold_base = self.hold = hold
        self.r_min = min(r_min, realtime_factor)
        self.due = None              # wall s at which the next period starts
        self._schedule = None        # wall s at which the next period is due on the schedule (due, or before it)
        self._window_wall = None     # wall s at which the current window's first period started
        self._periods = 0            # periods in the current window
        self._now = 0.0              # wall s of the latest period
        self._n = self._ok = 0       # commands due / on time in the current window
        self._good = 0               # windows all on time since the last change
        self._probing = False        # the last change was a raise
        self.changes = 0
        self.achieved = None         # the R the last window achieved (wall clock), None before one
        self.lowerings = 0           # times R was lowered because a window came short of target
        self.reason = (f"adaptive: starting at R = {self.r:g} (ceiling {self.r_max:g})" if adaptive
                       else f"fixed: R = {self.r:g} as asked")

    @property
    def starting(self) -> bool:
        """Still in the slow start (adaptive): its R is not yet the world's speed."""
        return self._slow_start

    # ------------------------------------------------------------------ time
    def start(self, now: float) -> None:
        self.due = self._schedule = now

    def wait(self, now: float) -> float:
        """Wall seconds until the next period is due (<= 0: it is due now)."""
        return (self.due if self.due is not None else now) - now

    def ticked(self, now: float, catch_up: bool = False) -> None:
        """A period started at ``now``: schedule the next one, without catching up after a late tick (unless
        ``catch_up``: this process answers the states itself, and a tick up to ``catch_up_periods`` late
        keeps the schedule's phase, the next ones at least half a period apart)."""
        if self._window_wall is None:
            self._window_wall = now
        self._periods += 1
        self._now = now
        period = self.h / self.r
        on = self._schedule if self._schedule is not None else now
        kept = (self.catch_up_periods if catch_up else 0.5) * period      # lateness that keeps the schedule's phase
        self._schedule = on + period if now - on < kept else now + period
        self.due = max(self._schedule, now + 0.5 * period)

    # ------------------------------------------------------------------ adaptation
    def counted(self, due: int, on_time: int, late=()) -> str | None:
        """One period's commands: ``due`` were due, ``on_time`` of them on time (``late``: the legs whose command
        was not). Returns a sentence when the adaptive pace changed R (for the log), else None."""
        if not self.adaptive or due == 0:
            return None
        self._n += due
        self._ok += on_time
        self._late_legs.update(late)
        short_in_wall = (self._window_wall is not None and self._periods >= 5
                         and self._now - self._window_wall >= self.window_wall)
        if self._n < self.window * due and not short_in_wall:
            return None
        share, recent = self._close_window(due)
        old = self.r
        if share < self.target and not self._slow_start and recent >= self.target:
            return None          # absorbed by the recent windows: R stays, and so does the count of good windows
        if share < self.target:
            self._lower(share, old)
        elif self._slow_start:
            self.r = min(self.r_max, 2 * self.r)
            self._slow_start = self.r < self.r_max
            self.reason = f"adaptive: every command of a window on time at R = {old:.3g}, doubled to {self.r:.3g}"
        elif not self._on_time(old):
            return None
        if self.r == old:
            return None
        self.changes += 1
        return self.reason

    def _close_window(self, due: int):
        """End a window: its share of commands on time, the recent windows' share, the R the world achieved."""
        if self._one_leg_stalled(due) is not None:
            self._n = self._ok          # one leg's stall is not the pace: its late commands are left out
        self._late_legs.clear()
        share = self._ok / self._n
        self._recent.append((self._ok, self._n))
        recent = sum(ok for ok, _ in self._recent) / sum(n for _, n in self._recent)
        self._n = self._ok = 0
        if self.late_at is not None and self._late_wall is not None and self._now - self._late_wall > self.forget:
            self.late_at, self.hold, self._probing = None, self.hold_base, False      # a slowdown that passed
        # the world itself may not keep R (the process cannot step that fast, every command on time
        # nonetheless): R stays asked, and what the window achieved is reported
        if self._window_wall is not None and self._periods > 1 and self._now > self._window_wall:
            self.achieved = (self._periods - 1) * self.h / (self._now - self._window_wall)
        self._window_wall, self._periods = None, 0
        return share, recent

    def _lower(self, share: float, old: float) -> None:
        """A window with too many late commands: halve R in the slow start, else shrink it toward the share."""
        self.lowerings += 1
        self.late_at, self._late_wall = old, self._now
        self._recent.clear()
        if self._slow_start:
            self.r, self._slow_start = max(self.r_min, self.r / 2), False
            self.reason = (f"adaptive: {100 * (1 - share):.1f} % of the commands of a window came late at "
                           f"R = {old:.3g}, back to {self.r:.3g}")
            return
        self.r = max(self.r_min, self.r * min(self.shrink, max(0.5, share)))
        if self._probing:
            self.hold = min(8 * self.hold_base, 2 * self.hold)
        self._probing, self._good = False, 0
        self.reason = (f"adaptive: {100 * (1 - share):.1f} % of the commands of a window came late at "
                       f"R = {old:.3g}, lowered to {self.r:.3g}")

    def _on_time(self, old: float) -> bool:
        """A window with its commands on time: after ``hold`` of them, raise R (back toward where commands came
        late, or a probe past it). False: R stays and nothing is to be said."""
        self._good += 1
        if self._probing and self._good >= self.hold_base:      # the probe held: the old limit is gone
            self._probing, self.hold, self.late_at = False, self.hold_base, None
        if self.achieved is not None and self.achieved < 0.9 * self.r:
            self.reason = (f"adaptive: every command on time, but the world stepped at R = {self.achieved:.3g} "
                           f"here (asked {self.r:.3g}): the process cannot step faster")
        elif self.r >= self.r_max:
            self.reason = f"adaptive: every command on time at the ceiling R = {self.r_max:g}"
        if self.r >= self.r_max or self._good < self.hold:
            return False
        if self.late_at is not None and self.r < 0.95 * self.late_at:      # back toward where it came late
            self.r = min(self.r_max, self.r * self.grow, 0.95 * self.late_at)
            self._good = 0
            self.reason = (f"adaptive: {self.hold} windows on time at R = {old:.3g}, raised to {self.r:.3g} "
                           f"(commands came late at {self.late_at:.3g})")
        else:
            self.r = min(self.r_max, self.r * (self.grow if self.late_at is None else self.probe))
            self._probing, self._good = True, 0
            self.reason = f"adaptive: {self.hold} windows on time at R = {old:.3g}, trying {self.r:.3g}"
        return True

    def _one_leg_stalled(self, due: int):
        """The leg all of a window's late commands came from, if the others were on time (else None)."""
        if len(self._late_legs) != 1 or self._ok >= self.target * self._n:
            return None
        (leg, late), = self._late_legs.items()
        return leg if due > 1 and self._n - self._ok == late else None

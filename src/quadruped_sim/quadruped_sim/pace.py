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
* **Adaptive R** (the default), judged over windows of ``window`` control periods: R starts at an
  eighth of its ceiling (``realtime_factor``) and doubles after each window whose commands were all
  on time, until the ceiling or the first window with fewer than ``target`` on time, which takes it
  back to the last R that kept up (TCP's slow start: the App. D transient is never run late to find
  out). From then on R is lowered as soon as a window falls short of ``target`` (to R x the share on
  time, by at least ``shrink``), and raised by ``grow`` after ``hold`` windows on time; a raise that
  fails doubles the wait before the next one (up to 8x), so the pace settles just below the highest R
  at which the graph answers on time. A window in which the world itself stepped slower than 0.9 R
  (every command on time, the process simply cannot step faster: one process holding the whole graph)
  sets R to what it achieved. ``reason`` says why R is what it is. With a fixed pace R is held
  as asked, and the late and missing shares say how well the graph kept it.
"""
from __future__ import annotations


class Pacer:
    def __init__(self, control_period: float, realtime_factor: float, adaptive: bool, window: int = 50,
                 target: float = 0.99, grow: float = 1.05, shrink: float = 0.85, hold: int = 20,
                 r_min: float = 0.01, start: float | None = None):
        self.h = control_period
        self.r_max = realtime_factor
        self.adaptive = adaptive
        self.r = realtime_factor if not adaptive else (start if start is not None else realtime_factor / 8)
        self._slow_start = adaptive and self.r < self.r_max
        self.window, self.target, self.grow, self.shrink = window, target, grow, shrink
        self.hold_base = self.hold = hold
        self.r_min = min(r_min, realtime_factor)
        self.due = None              # wall s at which the next period starts
        self._window_wall = None     # wall s at which the current window's first period started
        self._periods = 0            # periods in the current window
        self._now = 0.0              # wall s of the latest period
        self._n = self._ok = 0       # commands due / on time in the current window
        self._good = 0               # windows all on time since the last change
        self._probing = False        # the last change was a raise
        self.changes = 0
        self.lowerings = 0           # times R was lowered because a window came short of target
        self.reason = (f"adaptive: starting at R = {self.r:g} (ceiling {self.r_max:g})" if adaptive
                       else f"fixed: R = {self.r:g} as asked")

    # ------------------------------------------------------------------ time
    def start(self, now: float) -> None:
        self.due = now

    def wait(self, now: float) -> float:
        """Wall seconds until the next period is due (<= 0: it is due now)."""
        return (self.due if self.due is not None else now) - now

    def ticked(self, now: float) -> None:
        """A period started at ``now``: schedule the next one, without catching up after a late tick."""
        if self._window_wall is None:
            self._window_wall = now
        self._periods += 1
        self._now = now
        period = self.h / self.r
        due = self.due if self.due is not None else now
        self.due = due + period if now - due < 0.5 * period else now + period

    # ------------------------------------------------------------------ adaptation
    def counted(self, due: int, on_time: int) -> str | None:
        """One period's commands: ``due`` were due, ``on_time`` of them on time. Returns a sentence when
        the adaptive pace changed R (for the log), else None."""
        if not self.adaptive or due == 0:
            return None
        self._n += due
        self._ok += on_time
        if self._n < self.window * due:
            return None
        share = self._ok / self._n
        self._n = self._ok = 0
        old = self.r
        # the world itself may not keep R (the process cannot step that fast, every command on time
        # nonetheless): then R is what it achieved, so that the pace reported is the pace run
        achieved = None
        if self._window_wall is not None and self._periods > 1 and self._now > self._window_wall:
            achieved = (self._periods - 1) * self.h / (self._now - self._window_wall)
        self._window_wall, self._periods = None, 0
        if achieved is not None and share >= self.target and achieved < 0.9 * self.r:
            self.r = max(self.r_min, achieved)
            self._slow_start, self._probing, self._good = False, False, 0
            self.reason = (f"adaptive: every command on time, but the world stepped at R = {achieved:.3g} here "
                           f"(asked {old:.3g}): the process cannot step faster")
            self.changes += 1
            return self.reason
        if share < self.target:
            self.lowerings += 1
        if share < self.target and self._slow_start:
            self.r, self._slow_start = max(self.r_min, self.r / 2), False
            self.reason = (f"adaptive: {100 * (1 - share):.1f} % of the commands of a window came late at "
                           f"R = {old:.3g}, back to {self.r:.3g}")
        elif share < self.target:
            self.r = max(self.r_min, self.r * min(self.shrink, max(0.5, share)))
            if self._probing:
                self.hold = min(8 * self.hold_base, 2 * self.hold)
            self._probing, self._good = False, 0
            self.reason = (f"adaptive: {100 * (1 - share):.1f} % of the commands of a window came late at "
                           f"R = {old:.3g}, lowered to {self.r:.3g}")
        elif self._slow_start:
            self.r = min(self.r_max, 2 * self.r)
            self._slow_start = self.r < self.r_max
            self.reason = f"adaptive: every command of a window on time at R = {old:.3g}, doubled to {self.r:.3g}"
        else:
            self._good += 1
            if self._probing and self._good >= self.hold_base:      # the raise held
                self._probing, self.hold = False, self.hold_base
            if self.r >= self.r_max:
                self.reason = f"adaptive: every command on time at the ceiling R = {self.r_max:g}"
                return None
            if self._good < self.hold:
                return None
            self.r = min(self.r_max, self.r * self.grow)
            self._probing, self._good = True, 0
            self.reason = f"adaptive: {self.hold} windows on time at R = {old:.3g}, trying {self.r:.3g}"
        if self.r == old:
            return None
        self.changes += 1
        return self.reason

"""The one way this project waits for the graph: spin until a condition holds or a wall-clock timeout passes.

``spin`` is whatever advances the caller's executor by at most the given wall seconds (an executor's
``spin_once`` or a monitor's ``spin``); the condition is checked before every spin, so a condition that
already holds returns at once. A wait in a test is for an event, with a generous timeout, never a duration.
"""
from __future__ import annotations

import time
from typing import Callable


def spin_until(spin: Callable[[float], object], done: Callable[[], bool], timeout: float, step: float = 0.05,
               message: str | None = None) -> bool:
    """Spin in steps of at most ``step`` s until ``done()``; True if it held within ``timeout`` s.

    With ``message``, a timeout raises TimeoutError(message) instead of returning False."""
    end = time.monotonic() + timeout
    while not done():
        left = end - time.monotonic()
        if left <= 0:
            if message is not None:
                raise TimeoutError(message)
            return False
        spin(min(step, left))
    return True


def spin_for(spin: Callable[[float], object], seconds: float, step: float = 0.05) -> None:
    """Spin for ``seconds`` of wall time (to let messages arrive, never to wait for an event)."""
    spin_until(spin, lambda: False, seconds, step)

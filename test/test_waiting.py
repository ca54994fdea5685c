"""The one wait helper: it checks before spinning, never spins past its step, and says what it waited for."""
import time

import pytest

from quadruped_runtime.waiting import spin_for, spin_until


def test_a_condition_that_holds_returns_without_spinning():
    spun = []
    assert spin_until(spun.append, lambda: True, timeout=0.0)
    assert spun == []


def test_the_condition_is_met_after_some_spins_and_each_spin_is_at_most_the_step():
    spun = []
    assert spin_until(spun.append, lambda: len(spun) >= 3, timeout=60.0, step=0.02)
    assert len(spun) == 3 and all(0 < s <= 0.02 for s in spun)


def test_a_timeout_returns_false_or_raises_the_message():
    assert not spin_until(time.sleep, lambda: False, timeout=0.01, step=0.005)
    with pytest.raises(TimeoutError, match="the recorder never subscribed"):
        spin_until(time.sleep, lambda: False, timeout=0.01, step=0.005, message="the recorder never subscribed")


def test_spin_for_spins_until_its_time_is_up():
    spun = []
    start = time.monotonic()
    spin_for(lambda s: (spun.append(s), time.sleep(s)), 0.02, step=0.005)
    assert time.monotonic() - start >= 0.02 and spun and all(0 < s <= 0.005 for s in spun)

"""quadruped bench --pace's guard against a machine whose speed changes during the bench (quadruped_bench.bench)."""
from quadruped_bench.bench import SPEED_CHANGE, speed_changed


def test_a_machine_that_held_its_speed_gives_no_warning_and_one_that_halved_it_does():
    assert speed_changed([0.86, 0.90, 0.95]) is None
    assert speed_changed([0.86]) is None
    note = speed_changed([0.86, 1.20, 1.71])
    assert note is not None and "1.99x" in note and "0.86, 1.20, 1.71" in note
    assert speed_changed([1.0, SPEED_CHANGE]) is None and speed_changed([1.0, SPEED_CHANGE + 0.01]) is not None


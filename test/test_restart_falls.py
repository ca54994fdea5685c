"""tools/restart_falls.py (docs/benchmark.md, fourteenth round): kills and restarts in-process, both starts."""
import importlib.util
from pathlib import Path

import pytest

spec = importlib.util.spec_from_file_location("restart_falls", Path(__file__).parents[1] / "tools" / "restart_falls.py")
restart_falls = importlib.util.module_from_spec(spec)
spec.loader.exec_module(restart_falls)


@pytest.mark.parametrize("start", ["app_d", "measured"])
def test_a_leg_killed_for_a_tenth_of_a_second_and_restarted_walks_on(start, capsys):
    restart_falls.main(["--lost", "0.1", "--first", "2.0:2.01:0.1", "--gap", "1.5", "--legs", "FR", "--start", start])
    out = capsys.readouterr().out
    assert "first kill 2.0000 s: walked on" in out and out.rstrip().endswith(
        f"0 of 1 runs fell (start {start}, lost 0.1 s, kills 1.5 s apart)"), out


def test_the_measured_start_puts_a_loaded_foot_in_stance_by_where_it_is_in_the_stroke():
    from quadruped_description.kinematics import inverse
    front, middle = inverse((0.04, 0.18), (0.0, 0.0))[0], inverse((0.0, 0.18), (0.0, 0.0))[0]
    assert restart_falls.measured_phase(front, 10.0, 0.08) == (True, pytest.approx(3.14159265, abs=1e-5))
    assert restart_falls.measured_phase(middle, 10.0, 0.08) == (True, pytest.approx(1.5 * 3.14159265, abs=1e-5))
    assert restart_falls.measured_phase(middle, 0.0, 0.08) == (False, pytest.approx(0.5 * 3.14159265, abs=1e-5))

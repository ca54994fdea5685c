"""quadruped bench --pace's guard against a machine whose speed changes during the bench (quadruped_bench.bench)."""
from quadruped_bench.bench import SPEED_CHANGE, speed_changed


def test_a_machine_that_held_its_speed_gives_no_warning_and_one_that_halved_it_does():
    assert speed_changed([0.86, 0.90, 0.95]) is None
    assert speed_changed([0.86]) is None
    note = speed_changed([0.86, 1.20, 1.71])
    assert note is not None and "1.99x" in note and "0.86, 1.20, 1.71" in note
    assert speed_changed([1.0, SPEED_CHANGE]) is None and speed_changed([1.0, SPEED_CHANGE + 0.01]) is not None


def test_the_pace_bench_compares_the_default_with_the_highest_fixed_r_held_and_times_the_machine(monkeypatch, tmp_path):
    from quadruped_bench import bench

    def graph(seconds, out, composed=False, layout="nodes", coordination=True, sim_params=None):
        r, adaptive = sim_params["realtime_factor"], sim_params["pace"] == "adaptive"
        rtf = 0.7 if adaptive else 0.9 * r
        on_time = 99.5 if adaptive or r <= 0.75 else 97.0           # fixed R 1 does not hold 99 %
        return {"timing": {"realtime_factor_achieved": rtf, "realtime_factor_steady": rtf, "on_time_pct": on_time,
                           "realtime_factor_pace": r}, "gait": {"fell": False}}

    speeds = iter([1.0, 1.1, 1.6])
    monkeypatch.setattr(bench, "bench_graph", graph)
    monkeypatch.setattr(bench, "machine_speed", lambda: next(speeds))
    p = bench.bench_pace(1.0, tmp_path)
    assert len(p["runs"]) == 16 and p["best_fixed_R_on_time"] == 0.75
    assert abs(p["ratio"] - 0.7 / 0.75) < 1e-9 and abs(p["ratio_achieved"] - 0.7 / 0.675) < 1e-9
    assert p["machine_speed_s"] == [1.0, 1.1, 1.6] and "1.60x" in p["speed_changed"]

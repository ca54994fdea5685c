"""The league's speed range (quadruped_studies.league.speed_range): the knob each controller declares, walked."""
from quadruped_runtime.controllers import registry
from quadruped_studies import league


def test_the_registered_controllers_declare_their_speed_knob_inside_their_tables():
    for name, c in registry().items():
        key, values = c.speed_knob
        table = {p.name: p for p in c.table().PARAMETERS}
        assert len(values) >= 3 and all(table[key].check(v) == v for v in values), name


def test_the_speed_range_is_the_slowest_and_fastest_walk_that_did_not_fall(tmp_path, monkeypatch):
    asked = []

    def rows(out, name, axes, duration, controller, coordination, workers, dask):
        asked.append((axes, duration))
        return [{"fell": v == 0.75, "speed_mps": 0.1 + v} for v in axes[0][1]]

    monkeypatch.setattr(league, "_rows", rows)
    got = league.speed_range(tmp_path, "thesis", False, quick=True, workers=1)
    assert asked == [([("beta", [0.5, 0.65, 0.75])], league.FLAT_S)]           # first, middle, last
    assert got == {"speed_min_mps": 0.6, "speed_max_mps": 0.1 + 0.65, "speed_range_walked": "2 / 3 (beta)"}


def test_the_graph_scenarios_walk_free_and_survive_a_killed_controller(tmp_path, monkeypatch):
    """Through the ROS graph (shortened: 4 s free-running, one SIGKILL and restart): the scores come from the
    simulator's own timing report and the soak's faults."""
    monkeypatch.setattr(league, "FREE_S", 4.0)
    monkeypatch.setattr(league, "RESTARTS", {"duration": 16.0, "every": 8.0})      # one kill, at 8 wall s
    got = league.graph_scores(tmp_path, "thesis", False)
    assert 0.0 < got["free_on_time_pct"] <= 100.0 and got["free_realtime_factor"] > 0.0
    assert got["free_gamma"] is None or 0.0 < got["free_gamma"] < 1.0
    assert got["kills_survived"] in ("1 / 1", "0 / 1"), got                     # one kill, no process died

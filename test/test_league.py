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

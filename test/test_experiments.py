"""The thesis experiments run on quadruped sweep: the same trial as trial_row, the model's open choices, and the
"largest value below the first failure" rule."""
import numpy as np
import pytest

from quadruped_description import model
from quadruped_runners import sweep, trial
from quadruped_experiments import chapter4, common
from quadruped_runners.spec import build


def test_largest_below_first_failure():
    f = common.largest_below_first_failure
    assert f([(4, True), (2, True), (6, False), (8, True)]) == 4      # order-free; 8 after the failure does not count
    assert f([(2, False), (4, True)]) == 0.0
    assert f([(2, True), (4, True)]) == 4


def test_a_chapter4_curve_is_the_sweep_of_trial_row(tmp_path):
    rows = chapter4._sweep("curve", [0.9, 1.2], lambda v: {"c": v, "FL.dy_aep": 0.012}, "c", tmp_path, 2, "note",
                              duration=6.0)
    for v, row in zip((0.9, 1.2), rows):
        direct = trial.trial_row(build("ref", {"c": v, "FL.dy_aep": 0.012}, duration=6.0))
        assert row[2] is not None and row[2:4] == [direct["T_tot_s"], direct["gamma"]] and row[4] == direct["beta"]["HL"]
    assert (tmp_path / "curve.csv").exists() and len(list((tmp_path / ".cache" / "curve.cache").glob("*.json"))) == 2


def test_model_choices_reach_the_urdf_and_the_sweep():
    assert model.urdf(**model.CHOICES) == model.urdf()
    moved = model.urdf(hip_x=0.1, sensor_radius=0.02)
    assert 'xyz="0.1 0.06 0"' in moved and 'sphere radius="0.02"' in moved and 'xyz="0.1 0.06 0"' not in model.urdf()
    with pytest.raises(ValueError, match="hip_x"):
        model.urdf(hip=0.1)
    spec = sweep.trial_spec({"model.trunk_inertia_scale": 2, "sim.friction": 0.9}, duration=1.0)
    world = spec.world_config()
    assert world.friction == 0.9 and world.model == {"trunk_inertia_scale": 2.0}
    with pytest.raises(ValueError, match="model constants"):
        sweep.trial_spec({"model.mass": 1.0})


def test_a_model_choice_changes_the_trajectory():
    from quadruped_runners import inprocess
    ref = inprocess.simulate(build("ref", duration=0.5)).arrays()
    heavy = inprocess.simulate(build("ref", {"model.sensor_mass": 0.1}, duration=0.5)).arrays()
    assert not np.array_equal(ref["base"], heavy["base"])
    assert np.isfinite(heavy["base"]).all()


def test_leg_stiffness_reads_the_swing_path_as_the_controller_draws_it():
    """experiments.stiffness's 'path still above its end' is the implemented swing (C.12/C.17) for a lift-off at
    the AEP's height: sampled at tau, the path's height above its end point."""
    import math

    from leg_controller.swing import SwingTrajectory
    from quadruped_studies.stiffness import swing_height_left

    phi_aep = 1.5
    traj = SwingTrajectory(r_lo=(-0.05, 0.18), v_lo=(0.0, 0.0), r_aep=(0.05, 0.18), phi_aep=phi_aep)
    for tau in (0.25, 0.5, 0.83, 0.95):
        (_, y), _ = traj.sample(tau * phi_aep, 0.0, 0.0)
        assert 0.18 - y == pytest.approx(swing_height_left(tau), abs=1e-12)      # y down: above = smaller y
    assert swing_height_left(0.83) == pytest.approx(0.0052, abs=1e-4) and math.isclose(swing_height_left(1.0), 0.0,
                                                                                      abs_tol=1e-12)


def _row(gamma=0.2, hind=0.67, fore=0.67, fell=False, i_r=5.0):
    return {"fell": fell, "gamma": gamma, "beta_hind": hind, "beta_fore": fore, "regularity_index": i_r}


def test_the_adjustment_target_is_the_thesis_sentence():
    """Sec 4.6.1: "stable walk with gamma ~ 0.20 and beta_bar in [0.65, 0.70]", fore and hind each, I_r >= 1.8."""
    from quadruped_experiments.adjustments import miss
    assert miss(_row()) == 0.0
    assert miss(_row(gamma=0.23)) == pytest.approx(3.0)
    assert miss(_row(hind=0.62, fore=0.72)) == pytest.approx(5.0)         # 0.03 below, 0.02 above
    assert miss(_row(fell=True)) == miss(_row(i_r=1.0)) == miss(_row(gamma=None)) == float("inf")


def test_the_adjustment_search_walks_to_the_best_neighbour(monkeypatch, tmp_path):
    """The search itself, on a made-up landscape (no simulation): gamma grows with the fore c, beta with dy; it
    refines from the coarse grid's best toward the target and reports every trial it ran."""
    from quadruped_experiments import adjustments as adj
    runs = []

    def fake(out, name, sets, workers):
        runs.append(len(sets))
        return [_row(gamma=0.2 + 0.1 * (s["FL.c"] - 0.5), hind=0.6 + 2 * s["FL.dy_aep"], fore=0.675) for s in sets]
    monkeypatch.setattr(adj, "_run", fake)
    best = adj.search(tmp_path, "t", {(0.15, 0.75): adj.coarse(0.15, 0.75)}, 1)
    s, r, m, n = best[(0.15, 0.75)]
    assert runs[0] == len(adj.C_GRID) * len(adj.DY_GRID) and n == sum(runs)
    coarse_best = min(adj.miss(fake(None, None, [x], 1)[0]) for x in adj.coarse(0.15, 0.75))
    assert m < coarse_best          # the refinement improved on the grid (here: to the target itself)
    assert s["FL.c"] == s["FR.c"] and s["HL.c"] == s["HR.c"] and 0.4 <= s["FL.c"] <= 0.6 and s["FL.dy_aep"] >= 0.025
    assert m <= adj.REACHED


def test_experiment_all_names_every_experiment_and_refuses_unknown_ones():
    from quadruped_trials.experiments import EXPERIMENTS, run_experiment
    with pytest.raises(ValueError, match="unknown experiment 'fig9'"):
        run_experiment("fig9", "/nonexistent")
    assert {"patterns", "fig4_7", "fig4_8", "fig5_11", "sec5_2_3"} <= set(EXPERIMENTS)


def test_settled_from_is_the_first_time_every_later_value_stays_near_the_steady_one():
    from quadruped_experiments.traces import settled_from
    t = np.arange(10.0)
    v = np.array([5.0, 0.5, 1.3, 1.02, 0.97, 1.0, 1.0, 1.01, 0.99, 1.0])    # steady 1.0 from t = 5 on
    assert settled_from(t, v, 5.0) == 3.0                                   # 1.3 at t = 2 is the last miss
    assert settled_from(t, np.r_[v[:-1], 2.0], 5.0) is None                  # still moving at the end


def test_four_legs_loaded_counts_only_the_time_between_the_push_and_the_lift_off():
    from quadruped_experiments.traces import _four_legs_loaded
    t = np.arange(0.0, 1.0, 0.002)
    stance = np.ones((len(t), 4), dtype=bool)
    stance[t < 0.3, 0] = False                      # HL swings until 0.3 s: four feet down from 0.3 s on
    r = {"_a": {"t": t, "stance": stance}, "push_at_s": 0.2, "liftoff_after_push_s": 0.3}
    assert _four_legs_loaded(r) == pytest.approx(0.2, abs=0.003)      # 0.3 .. 0.5 s
    assert _four_legs_loaded({**r, "liftoff_after_push_s": None}) == pytest.approx(0.7, abs=0.003)


def test_the_stance_foot_after_the_pep_is_a_leg_parameter_and_refuses_other_readings():
    assert {leg["after_pep"] for leg in build("ref", ["after_pep=hold"]).legs.values()} == {"hold"}
    with pytest.raises(ValueError, match="after_pep = 'stop' is not one of continue, hold"):
        build("ref", ["after_pep=stop"])

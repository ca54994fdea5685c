"""quadruped optimize (quadruped_studies.optimize): its value, its search box, failures recorded and never
stopping the study, the storage it resumes from and the pattern file it writes (the runs are made short here:
the driver builds every trial's specification, so the tier is the driver's to shorten)."""
import math
import subprocess
import sys

import optuna
import pytest

from quadruped_runners.spec import build
from quadruped_studies import optimize
from quadruped_studies.optimize import FALL_VALUE, PUSH_PENALTY, SPEED_TOL, SPEED_WEIGHT, Study, score


def _row(fell=False, speed=0.2, cot=0.5):
    return {"fell": fell, "speed_mps": speed, "cost_of_transport": cot, "gait": "walk"}


def test_the_value_is_the_cost_of_transport_plus_its_penalties(tmp_path):
    s = Study(tmp_path, speed=0.2, quick=True)                      # pushes at HL and FL
    assert score(s, [_row(speed=0.205), _row(), _row()])["value"] == pytest.approx(0.5)   # within SPEED_TOL
    miss = score(s, [_row(speed=0.3), _row(), _row(fell=True)])
    assert miss["value"] == pytest.approx(0.5 + SPEED_WEIGHT * (0.5 - SPEED_TOL) + PUSH_PENALTY)
    assert miss["fell_after_push"] == "FL"
    assert score(s, [_row(fell=True), _row(), _row()])["value"] == FALL_VALUE


def test_the_search_box_stays_inside_the_parameter_table(tmp_path):
    assert set(Study(tmp_path).box()) == {"T_sw", "beta", "L_str", "c"}
    assert set(Study(tmp_path, controller="tegotae").box()) == {"omega", "sigma", "L_str"}
    with pytest.raises(ValueError, match=r"beta=0.5:1.5 leaves the table's range \[0.0, 0.99\]"):
        Study(tmp_path, ranges={"beta": (0.5, 1.5)}).box()
    with pytest.raises(ValueError, match="'omega'|omega: not a number parameter of the thesis"):
        Study(tmp_path, ranges={"omega": (1.0, 2.0)}).box()
    with pytest.raises(ValueError, match="--controller 'nobody'"):
        Study(tmp_path, controller="nobody").box()
    with pytest.raises(ValueError, match="--popsize 2: CMA-ES needs at least 4"):
        Study(tmp_path, popsize=2).box()
    with pytest.raises(ValueError, match="KEY=LO:HI"):
        optimize.parse_range("c=1")


def test_a_refused_set_and_a_crashed_trial_are_told_failed_and_the_study_goes_on(tmp_path, monkeypatch):
    s = Study(tmp_path, quick=True)
    opt = optuna.create_study(sampler=optuna.samplers.RandomSampler(seed=0))
    dists = {"c": optuna.distributions.FloatDistribution(0.5, 2.0)}
    batch = [opt.ask(dists) for _ in range(3)]
    real = optimize.specs_of

    def specs_of(study, params):
        if params == batch[0].params:
            raise ValueError("leg_controller: c refused")
        return real(study, params)

    def run_specs(specs, *args, **kwargs):        # trial 1's runs raise, trial 2's walk
        assert kwargs["keep_errors"]
        return [RuntimeError("the simulator crashed")] * 3 + [_row(), _row(), _row()]

    monkeypatch.setattr(optimize, "specs_of", specs_of)
    monkeypatch.setattr(optimize, "run_specs", run_specs)
    optimize._generation(s, opt, batch, cache=None)
    states = [t.state for t in opt.get_trials()]
    assert states == [optuna.trial.TrialState.FAIL, optuna.trial.TrialState.FAIL, optuna.trial.TrialState.COMPLETE]
    assert opt.trials[0].user_attrs["error"] == "leg_controller: c refused"
    assert opt.trials[1].user_attrs["error"] == "RuntimeError: the simulator crashed"
    assert opt.trials[2].value == pytest.approx(0.5)


def test_a_short_study_resumes_from_its_storage_and_its_best_is_a_pattern_a_trial_runs(tmp_path, monkeypatch):
    monkeypatch.setattr(optimize, "QUICK", {"flat_s": 4.0, "push_legs": ("HL",)})
    monkeypatch.setattr(optimize, "PUSH_S", 4.0)
    out = tmp_path / "study"
    first = optimize.run_study(Study(out, trials=2, popsize=4, quick=True, workers=2), progress=False)
    assert first["complete"] == 2 and first["failed"] == 0
    before = [(t.params, t.value) for t in optuna.load_study(study_name=first["study"],
                                                              storage=f"sqlite:///{out / 'study.db'}").trials]
    again = optimize.run_study(Study(out, trials=3, popsize=4, quick=True, workers=2), progress=False)
    trials = optuna.load_study(study_name=first["study"], storage=f"sqlite:///{out / 'study.db'}").trials
    assert again["complete"] == 3 and [(t.params, t.value) for t in trials[:2]] == before
    assert math.isfinite(again["value"]) and (out / "trials.csv").read_text().count("\n") == 4
    legs = build(str(out / "best.yaml")).legs
    for leg in legs.values():
        assert {k: round(leg[k], 6) for k in again["best"]} == {k: round(v, 6) for k, v in again["best"].items()}
    assert legs["FL"]["dy_aep"] == 0.01 and legs["HL"]["dy_aep"] == 0.0      # on top of REF
    assert (out / "study.png").stat().st_size > 0


def test_the_command_line_names_what_was_wrong(tmp_path):
    def run(*args):
        return subprocess.run([sys.executable, "-m", "quadruped_trials.cli", *args], capture_output=True, text=True)
    r = run("optimize", "--out", str(tmp_path / "o"), "--range", "c=0.01:2")
    assert r.returncode == 2 and "--range c=0.01:2.0 leaves the table's range [0.05, 10.0]" in r.stderr
    assert not (tmp_path / "o" / "study.db").exists()
    r = run("trial", "--out", str(tmp_path / "t"), "--pattern", str(tmp_path / "missing.yaml"))
    assert r.returncode == 2 and "missing.yaml: no such file" in r.stderr

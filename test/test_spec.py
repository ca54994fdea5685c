"""One trial specification for every runner: the --set grammar, validation once by the declaring table, and
what each runner refuses by name (quadruped_runners.spec)."""
import numpy as np
import pytest

from quadruped_runners.spec import build, parse_sets
from quadruped_description.model import LEGS


def test_the_grammar_reaches_every_part_of_a_trial():
    spec = build("lng", ["c=1.2", "FL.dy_aep=0.02", "sim.friction=0.8", "terrain.type=hind_step",
                         "terrain.height=0.01", "model.hip_x=0.1", "push.leg=HL", "push.force=6", "coordination=true",
                         "controller=HR=tegotae"], duration=7.0)
    assert all(spec.legs[leg]["c"] == 1.2 for leg in ("HL", "FL", "FR")) and "c" not in spec.legs["HR"]
    assert spec.legs["FL"]["dy_aep"] == 0.02 and spec.legs["FL"]["T_sw"] == 0.25          # LNG's, then the set
    assert spec.legs["HR"]["controller"] == "tegotae" and "controller" not in spec.legs["HL"]
    assert spec.push == {"leg": "HL", "force": 6.0, "duration": 0.1, "after": 5.0, "cycle": 1}   # the table's defaults
    assert spec.coordination and spec.model == {"hip_x": 0.1} and spec.duration == 7.0
    world = spec.world_config()
    assert world.friction == 0.8 and world.terrain["type"] == "hind_step" and world.terrain["height"] == 0.01
    assert world.model == {"hip_x": 0.1}
    r = spec.record()
    assert r["controllers"]["HR"] == "tegotae" and r["set"][0] == "c=1.2" and r["pattern"] == "lng"


def test_a_dict_and_items_build_the_same_specification():
    a = build("ref", ["c=0.9", "push.force=5.0"])
    b = build("ref", {"c": 0.9, "push.force": 5.0})
    assert a.legs == b.legs and a.push == b.push and a.record()["set"] == b.record()["set"]


@pytest.mark.parametrize("items,message", [
    (["c"], "expected KEY=VALUE"),
    (["c=-1"], r"c = -1 is outside"),                                     # the controller's table says why
    (["FL.omega=3"], "'omega' is not a parameter of the thesis controller"),
    (["XX.c=1"], "unknown leg 'XX'"),
    (["sim.mode=fre"], "mode = 'fre' is not one of lockstep, free"),      # the simulator's table
    (["sim.physics_step=0.0007"], "whole multiple"),
    (["terrain.type=cliff"], "terrain type 'cliff'"),
    (["model.mass=1"], "the model constants are"),
    (["model.knee=1"], r"model.knee=1: expected one of forward, backward"),
    (["model.knee=backward"], "model.knee=backward but HL has knee=forward"),   # the IK would fold the knee
    (["FL.knee=backward"], "model.knee=forward but FL has knee=backward"),
    (["model.knee=backward", "controller=tegotae"], "HL has knee=forward .its controller has no other"),
    (["push.cycle=1.5"], "cycle must be a whole number"),
    (["push.leg=XL"], "leg = 'XL' is not one of"),
    (["controller=cpg"], "expected one of thesis"),
    (["coordination=maybe"], "expected true or false"),
    (["sim.=1"], "expected sim.KEY"),
])
def test_a_bad_value_is_refused_by_its_key_before_anything_runs(items, message):
    with pytest.raises(ValueError, match=message):
        build("ref", items)


def test_each_runner_refuses_what_it_cannot_honour():
    model = build("ref", ["model.sensor_mass=0.1"])
    model.refuse_for("inprocess")
    for runner in ("composed", "processes", "harness"):
        with pytest.raises(ValueError, match=f"the {runner} runner cannot honour: model.sensor_mass"):
            model.refuse_for(runner)
    free = build("ref", ["sim.mode=free", "sim.realtime_factor=0.5"])
    with pytest.raises(ValueError, match="sim.realtime_factor"):   # free-running's delay, but no pacing
        free.refuse_for("inprocess")
    free.refuse_for("composed")
    build("ref", ["sim.mode=free", "sim.actuation_delay=2", "sim.lost_leg=hold"]).refuse_for("inprocess")
    pushed = build("ref", ["push.force=3"], coordination=True)
    with pytest.raises(ValueError, match="push; coordination"):
        pushed.refuse_for("harness")
    with pytest.raises(ValueError, match="layout"):
        build("ref", layout="threads")


def test_values_read_as_yaml():
    assert parse_sets(["kp_swing=[1, 2, 3]", "stance_exit=phase", "c=1"]) == {
        "kp_swing": [1, 2, 3], "stance_exit": "phase", "c": 1}
    spec = build("ref", ["kp_swing=[1, 2, 3]"])
    assert all(spec.legs[leg]["kp_swing"] == [1.0, 2.0, 3.0] for leg in LEGS)


def test_the_inprocess_runner_refuses_before_it_steps():
    from quadruped_runners import inprocess
    with pytest.raises(ValueError, match="sim.realtime_factor"):
        inprocess.simulate(build("ref", ["sim.realtime_factor=0.5"]))


def test_a_freeze_is_a_key_of_the_specification_and_only_the_inprocess_runner_takes_it():
    """freeze.* (a leg controller that stops answering) is validated once, recorded, refused by every graph
    runner by name, and the in-process Series says when it held and when the push began."""
    from quadruped_runners import inprocess
    spec = build("ref", ["freeze.leg=FR", "freeze.start=0.2", "freeze.duration=0.1", "push.leg=HL",
                         "push.force=2", "push.after=0.1"], duration=0.6)
    assert spec.freeze == {"leg": "FR", "start": 0.2, "duration": 0.1, "step_limit": True}
    assert spec.record()["freeze"] == spec.freeze
    for runner in ("processes", "composed", "harness"):
        with pytest.raises(ValueError, match="freeze"):
            spec.refuse_for(runner)
    s = inprocess.simulate(spec, stop_on_fall=False)
    assert s.frozen == ("FR", 0.2, pytest.approx(0.3)) and 0.1 <= s.push_applied_at <= 0.6
    for bad, why in (("freeze.leg=XX", "freeze.leg='XX'"), ("freeze.start=-1", "freeze.start=-1"),
                     ("freeze.when=1", "freeze.when"), ("freeze.step_limit=2", "true or false")):
        with pytest.raises(ValueError, match=why.replace("(", r"\(").replace(".", r"\.")):
            build("ref", ["freeze.leg=FL", "freeze.start=1", "freeze.duration=0.5", bad])
    with pytest.raises(ValueError, match="freeze.duration: missing"):
        build("ref", ["freeze.leg=FL", "freeze.start=1"])


def test_a_coordination_parameter_turns_it_on_and_reaches_every_runner(tmp_path):
    """--set coordination.lambda=0 (Fig 5.10's "mod. chi only"): validated by the coordination's table, given to the
    graph's coordination node, and the in-process core's ω modulation is off (the trajectory differs from λ = 1)."""
    from coordination.params import core_arguments
    from quadruped_runners import inprocess
    from quadruped_runners.bringup import graph_nodes
    chi_only = build("ref", ["coordination.lambda=0"], duration=1.5)
    assert chi_only.coordination and core_arguments(chi_only.coordination_values())["lam"] == 0.0
    assert chi_only.record()["coordination_params"] == {"lambda": 0}
    node = next(n for n in graph_nodes(chi_only, tmp_path) if n.name == "ascending_coordination")
    assert node.params == {"lambda": 0}
    with pytest.raises(ValueError, match="lambda = 11 is outside"):
        build("ref", ["coordination.lambda=11"])
    with pytest.raises(ValueError, match="coordination is off"):
        build("ref", ["coordination.lambda=0"], coordination=False)
    both = build("ref", duration=1.5, coordination=True)
    a, b = (inprocess.simulate(s, stop_on_fall=False).arrays() for s in (chi_only, both))
    assert (a["chi"] > 10.0).any() and (b["chi"] > 10.0).any()       # χ modulated in both (Eq 5.2-5.3)
    assert not np.array_equal(a["base"], b["base"])                 # ω (Eq 5.4) only with λ = 1

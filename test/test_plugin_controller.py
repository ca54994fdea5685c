"""A leg controller from a package outside src/, found through the entry-point group quadruped.controllers
(as pip would install it: a dist-info with its entry points), run by `quadruped trial --controller NAME` and
`quadruped sweep`, with its own parameters validated by its own table; what it cannot do is refused by name."""
import csv
import json
import os
import subprocess
import sys
import textwrap

import pytest

PACKAGE = {
    "stand_controller/__init__.py": "",
    # the controller's parameter table: the node's own, and one of its own
    "stand_controller/params.py": """
        from quadruped_runtime.controllers import NODE_PARAMETERS
        from quadruped_runtime.parameters import Param, validate_values

        PARAMETERS = NODE_PARAMETERS + (
            Param("stiffness", 1.0, "scale of Table 4.3's stance gains", 0.1, 5.0),
        )


        def validate(values, source="stand controller parameters"):
            return validate_values(PARAMETERS, values, source)
        """,
    # a core that holds the App. D posture: the foot under the hip, in stance, forever
    "stand_controller/core.py": """
        from quadruped_description.interface import Output
        from quadruped_description.kinematics import inverse
        from quadruped_description.model import STANCE_KD, STANCE_KP

        from .params import validate


        class StandController:
            def __init__(self, params):
                self.params = validate(params)

            def update(self, changes):
                self.params = validate({**self.params, **changes})

            def take_over(self, stance, phi, q_cmd, qd_cmd, f_n_lo=0.0, phi_aep=float("nan")):
                pass

            def step(self, dt, theta, f_n, omega_mod=0.0, chi_mod=0.0):
                q, _ = inverse((0.0, 0.18), (0.0, 0.0))
                s = self.params["stiffness"]
                return Output(q, (0.0, 0.0, 0.0), tuple(s * k for k in STANCE_KP), tuple(STANCE_KD), True, 3.14,
                              0.0, 0.0, False, False, 0.0, f_n, 0.0, 0.0, 3.14)
        """,
    "stand_controller/node.py": """
        from quadruped_runtime.leg_node import LegNode

        from .core import StandController
        from .params import PARAMETERS, validate


        class StandControllerNode(LegNode):
            CORE, PARAMETERS, VALIDATE, NAME = StandController, PARAMETERS, staticmethod(validate), "stand_controller"
        """,
    "stand_controller/plugin.py": """
        from quadruped_runtime.controllers import Controller

        CONTROLLER = Controller(name="stand", core="stand_controller.core:StandController",
                                params="stand_controller.params", node="stand_controller.node:StandControllerNode")
        """,
    "stand_controller-0.1.dist-info/METADATA": "Metadata-Version: 2.1\nName: stand_controller\nVersion: 0.1\n",
    "stand_controller-0.1.dist-info/entry_points.txt":
        "[quadruped.controllers]\nstand = stand_controller.plugin:CONTROLLER\n",
}


@pytest.fixture(scope="module")
def outside(tmp_path_factory):
    """The package installed on a path of its own (PYTHONPATH), nowhere in the workspace."""
    root = tmp_path_factory.mktemp("site")
    for name, text in PACKAGE.items():
        (root / name).parent.mkdir(parents=True, exist_ok=True)
        (root / name).write_text(textwrap.dedent(text).lstrip())
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")]))
    return root, env


def quadruped(env, *args, timeout=900):
    return subprocess.run([sys.executable, "-m", "quadruped_trials.cli", *args], env=env, capture_output=True,
                          text=True, timeout=timeout)


def test_the_entry_point_makes_the_controller_known(outside):
    _, env = outside
    probe = ("from quadruped_runtime.controllers import core_mismatches, make_core, registry; "
             "from quadruped_runners.spec import build; "
             "print(list(registry())); s = build('ref', {'stiffness': 2.0}, ['FL=stand']); "
             "print(s.legs['FL']['controller'], s.legs['FL']['stiffness'], s.legs['HL'].get('controller')); "
             "print(core_mismatches(make_core(s.legs['FL'])))")
    out = subprocess.run([sys.executable, "-c", probe], env=env, capture_output=True, text=True, check=True).stdout
    assert out.split("\n")[:3] == ["['thesis', 'stand', 'tegotae']", "stand 2.0 None", "[]"]   # the protocol, too


@pytest.mark.graph
def test_trial_and_sweep_run_a_controller_from_outside(outside, tmp_path):
    _, env = outside
    r = quadruped(env, "trial", "--out", str(tmp_path / "t"), "--duration", "2", "--controller", "stand",
                  "--set", "stiffness=1.5", "--no-video")
    assert r.returncode == 0, r.stderr[-3000:]
    s = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert s["configuration"]["controllers"] == {leg: "stand" for leg in ("HL", "FL", "HR", "FR")}
    assert s["configuration"]["legs"]["FL"]["stiffness"] == 1.5
    assert not s["fell"] and s["gait"] == "no stepping" and s["sim_duration_s"] >= 1.99   # it stands, as it says
    r = quadruped(env, "sweep", "--set", "stiffness=1.0,2.0", "--controller", "stand", "--duration", "1",
                  "--out", str(tmp_path / "s"), "--jobs", "1")
    assert r.returncode == 0, r.stderr[-3000:]
    with open(tmp_path / "s.csv") as f:
        rows = list(csv.DictReader(f))
    assert [float(row["stiffness"]) for row in rows] == [1.0, 2.0]
    assert all(row["fell"] == "False" and row["gait"] == "no stepping" for row in rows)


def test_what_the_controller_cannot_do_is_refused_by_name(outside, tmp_path):
    _, env = outside
    r = quadruped(env, "trial", "--out", str(tmp_path / "n"), "--duration", "1", "--controller", "stand",
                  "--layout", "nodes")
    assert r.returncode == 2 and "controller stand on HL (it has no ros2 executable" in r.stderr
    r = quadruped(env, "trial", "--out", str(tmp_path / "p"), "--duration", "1", "--controller", "stand",
                  "--set", "stiffnes=2")
    assert r.returncode == 2 and "'stiffnes' is not a parameter of the stand controller" in r.stderr
    assert not (tmp_path / "n").exists() or not any((tmp_path / "n").iterdir())


def test_a_plug_in_controller_is_scored_in_the_league_without_an_edit(outside, tmp_path):
    """quadruped league finds the plug-in through its entry point: its row in league.csv, every score present."""
    _, env = outside
    r = quadruped(env, "league", "--quick", "--entrant", "stand", "--out", str(tmp_path), "--jobs", "2")
    assert r.returncode == 0, r.stderr[-3000:]
    with open(tmp_path / "league.csv") as f:
        rows = list(csv.DictReader(f))
    assert [row["entrant"] for row in rows] == ["stand"]
    row = rows[0]
    assert row["gait"] == "no stepping" and row["fell_flat"] == "False"       # it stands, as it says
    assert all(row[f"push_{leg}_N"] != "" for leg in ("HL", "FL", "HR", "FR")) and row["freeze_survived"] == "2 / 2"
    assert row["speed_range_walked"] == "no knob declared" and row["speed_max_mps"] == ""
    assert "| stand | no stepping |" in (tmp_path / "league.md").read_text()

"""A stock-Jazzy-style install: a plain `colcon build` (no --symlink-install) of a copy of the
workspace, then `ros2 run` of every node from another folder, with only that install sourced."""
import os
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from conftest import ROOT

pytestmark = pytest.mark.graph

NODES = [  # package, executable, extra ros args, what its log says once it is up
    ("quadruped_sim", "simulator", ["--params-file", "{install}/quadruped_sim/share/quadruped_sim/config/sim.yaml"], "simulator ready"),
    ("leg_controller", "leg_controller", ["-p", "leg:=FL", "--params-file", "{install}/leg_controller/share/leg_controller/config/ref.yaml"],
     "FL leg controller ready"),
    ("tegotae_controller", "tegotae_controller", ["-p", "leg:=FL", "--params-file",
                                                  "{install}/tegotae_controller/share/tegotae_controller/config/tegotae.yaml"],
     "FL tegotae controller ready"),
    ("coordination", "ascending_coordination", [], "ascending coordination running"),
    ("perturbation", "lateral_push", ["-p", "leg:=HL"], "will push"),
    ("quadruped_recorder", "recorder", ["-p", "out:={tmp}/bag"], "recording"),
]


def _clean_env(install: Path) -> dict:
    """This process's environment without the repository's own install, then `install` sourced. Where the
    workspace built tf2_msgs (the wheels have none) that one package stays, as a stock install's would."""
    own = str(Path(ROOT) / "ros2_ws" / "install")
    standard = os.path.join(own, "tf2_msgs")
    env = {k: v for k, v in os.environ.items() if not k.startswith("COLCON")}
    for key in ("AMENT_PREFIX_PATH", "PYTHONPATH", "CMAKE_PREFIX_PATH", "LD_LIBRARY_PATH"):
        env[key] = os.pathsep.join(p for p in env.get(key, "").split(os.pathsep)
                                   if p and (own not in p or p.startswith(standard)))
    out = subprocess.run(["bash", "-c", f". {install}/local_setup.sh && env -0"], env=env, check=True,
                         capture_output=True).stdout
    return dict(item.split("=", 1) for item in out.decode().split("\0") if "=" in item)


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    base = tmp_path_factory.mktemp("stock")
    for d in ("src", "config", "ros2_ws"):
        shutil.copytree(Path(ROOT) / d, base / d, symlinks=True,
                        ignore=shutil.ignore_patterns("build", "install", "log", "__pycache__"))
    # the underlay on AMENT_PREFIX_PATH as a stock install has /opt/ros/jazzy (here the wheels' venv: the
    # interface package quadruped_msgs finds the rosidl typesupports through it), as `make build` does
    env = {**os.environ, "AMENT_PREFIX_PATH": os.pathsep.join([sys.prefix, os.environ.get("AMENT_PREFIX_PATH", "")])}
    build = subprocess.run(["colcon", "--log-base", "log", "build", "--base-paths", "../src", "--cmake-args",
                            "-DCMAKE_BUILD_TYPE=Release"], cwd=base / "ros2_ws", capture_output=True, text=True,
                           timeout=900, env=env)
    assert build.returncode == 0, build.stdout[-3000:] + build.stderr[-3000:]
    install = base / "ros2_ws" / "install"
    return base, install, _clean_env(install)


def test_the_install_holds_copies_not_links_to_the_sources(installed):
    base, install, env = installed
    for pkg, name in (("leg_controller", "ref.yaml"), ("leg_controller", "lng.yaml"), ("quadruped_sim", "sim.yaml"),
                      ("tegotae_controller", "tegotae.yaml")):
        f = install / pkg / "share" / pkg / "config" / name
        assert f.is_file() and not f.is_symlink()
    where = subprocess.run(["python3", "-c", "import quadruped_sim, quadruped_sim.params as c, "
                            "quadruped_trials.experiments as e; "
                            "print(quadruped_sim.__file__); print(c.sim_file()); print(e.__file__)"],
                           cwd=base, env=env, capture_output=True, text=True, check=True).stdout.split()
    assert all(w.startswith(str(install)) for w in where), where      # code and config from the copy


@pytest.mark.parametrize("package,executable,args,ready", NODES, ids=[n[1] for n in NODES])
def test_ros2_run_of_each_node_from_the_plain_install(installed, tmp_path, package, executable, args, ready):
    base, install, env = installed
    args = [a.format(install=install, tmp=tmp_path) for a in args]
    log = tmp_path / "node.log"
    with open(log, "w") as f:
        p = subprocess.Popen(["ros2", "run", package, executable, "--ros-args", *args], cwd=tmp_path, env=env,
                             stdout=f, stderr=subprocess.STDOUT, start_new_session=True)
    try:
        end = time.monotonic() + 60
        while ready not in log.read_text():
            assert p.poll() is None, log.read_text()
            assert time.monotonic() < end, log.read_text()
            time.sleep(0.1)
    finally:
        if p.poll() is None:
            p.send_signal(signal.SIGINT)
            try:
                p.wait(15)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait(5)
    assert p.returncode == 0, log.read_text()

"""The leg controllers a trial can run, found by name through the entry-point group ``quadruped.controllers``
(no rclpy).

As pytest finds its plugins (``pytest11``) and ros2_control its controllers (pluginlib), a package makes a
controller known by declaring, in its setup.py / pyproject.toml::

    entry_points={"quadruped.controllers": ["NAME = my_package.plugin:CONTROLLER"]}

where ``CONTROLLER`` is a :class:`Controller`. Nothing else lists controllers: ``quadruped trial
--controller NAME``, ``quadruped sweep``, the in-process runner, docs/interfaces.md's tables (docgen) and the
sweep cache's code version all read this group. A controller is

* a pure **core**: ``Core(params)`` satisfying :class:`ControllerCore` (``step``, ``update``, ``take_over``,
  ``params``; ``test_controllers.py`` checks every registered core against it);
* a **parameter table**: a module with ``PARAMETERS`` (starting with :data:`NODE_PARAMETERS`) and
  ``validate(values, source)``;
* a **node**: a subclass of ``quadruped_runtime.leg_node.LegNode`` naming the two above (lifecycle,
  lock-step answers, the per-leg topics of docs/interfaces.md);
* optionally a ROS package with ``ros2 run`` executables (one node; several in one process) and
  parameter files under its share/config. Without them it runs in the composed layout (every node in the
  trial's own process) and in the in-process runner.
"""
from __future__ import annotations

import importlib
import inspect
from dataclasses import dataclass, field
from importlib.metadata import entry_points
from pathlib import Path
from typing import Protocol, runtime_checkable

from quadruped_description.model import LEGS

from .parameters import Param

GROUP = "quadruped.controllers"
DEFAULT = "thesis"            # the thesis's controller (leg_controller): every leg unless told otherwise

# What every leg-controller node declares (quadruped_runtime.leg_node: lifecycle, lock-step with a
# modulating node); each controller's table starts with these.
NODE_PARAMETERS = (
    Param("leg", "HL", "which leg this controller drives (fixed for the node's life)", choices=LEGS,
          read_only=True),
    Param("autostart", True, "activate at start-up (lifecycle); false: configure only and wait, inactive "
          "but following the leg's state, for a swap (quadruped swap) to bring it in", read_only=True),
    Param("configure_at_start", True, "configure (and, with autostart, activate) at start-up; false: stay "
          "unconfigured until a lifecycle manager configures it (a trial's bring-up does, once its recorder "
          "follows the node's transition_event, so that the bag holds every transition from the first)",
          read_only=True),
    Param("wait_for_modulation", False, "lock-step with the ascending coordination node (forelegs): from the "
          "second period on, answer a state only once the modulation computed from the previous period has "
          "arrived, as the in-process runner does; without it for 0.5 s, go on with zero modulation",
          read_only=True),
    Param("wait_for_subscribers", [""], "the nodes (full names, e.g. /recorder) that must subscribe to this "
          "controller's command and phase-state topics, and be matched by its writers, before its first answer (a "
          "launch's recorder: the bag then holds the whole trial; lock-step waits meanwhile); [''] = none",
          read_only=True),
)


@runtime_checkable
class ControllerCore(Protocol):
    """What the node (quadruped_runtime.leg_node) and the in-process runner ask of a controller's core."""
    params: dict                      # its validated parameters (the built-in cores keep a parameters.parameter_set)

    def step(self, dt: float, theta, f_n: float, omega_mod: float = 0.0, chi_mod: float = 0.0):
        """One control period: joint angles theta (hip, knee, ankle) and foot force f_n in, an
        quadruped_description.interface.Output (the PD setpoint and gains of Eq 4.12, and its state) out."""

    def update(self, changes: dict) -> None:
        """Parameters changed at run time (validated by its table; raise ValueError to refuse)."""

    def take_over(self, stance: bool, phi: float, q_cmd, qd_cmd, f_n_lo: float = 0.0,
                  phi_aep: float = float("nan")) -> None:
        """Continue from another controller's state (quadruped swap: bumpless): its phase, stance, the joint
        command it last sent (q_cmd, qd_cmd), the load at its last lift-off and its φ̂_AEP."""


def core_mismatches(core) -> list[str]:
    """How ``core`` falls short of ControllerCore: missing members, or methods whose parameters are not the
    protocol's (by name, in order; more may follow with defaults). Empty: it satisfies it."""
    out = [f"no {name}" for name in ("params", "step", "update", "take_over") if not hasattr(core, name)]
    for name in ("step", "update", "take_over"):
        if hasattr(core, name):
            want = list(inspect.signature(getattr(ControllerCore, name)).parameters)[1:]
            have = list(inspect.signature(getattr(core, name)).parameters)
            if have[:len(want)] != want:
                out.append(f"{name}({', '.join(have)}): expected ({', '.join(want)})")
    return out


@dataclass(frozen=True)
class Controller:
    """A leg controller a trial can run on a leg (see the module's docstring)."""
    name: str
    core: str                      # module:class of the pure core
    params: str                    # module holding PARAMETERS and validate
    node: str                      # module:class of its node (a LegNode)
    package: str | None = None     # ROS package of its executables and parameter files (None: composed only)
    executable: str | None = None  # one node: ros2 run PACKAGE EXECUTABLE --ros-args -p leg:=LEG
    container: str | None = None   # several in one process (--layout roles)
    files: tuple = ()              # its parameter files (share/PACKAGE/config), applied in order
    patterns: dict = field(default_factory=dict)   # walking pattern -> files instead (the thesis's: --pattern)
    speed_knob: tuple = ()         # (KEY, (values...)): the parameter that sets its speed (the league's speed range)

    @property
    def prefix(self) -> str:
        """Its nodes' names: PREFIX_LEG."""
        return self.executable or f"{self.name}_controller"

    def table(self):
        """Its parameter module (PARAMETERS, validate)."""
        return import_object(self.params)

    def parameter_names(self) -> set:
        return {p.name for p in self.table().PARAMETERS}

    def config_files(self, pattern: str | None = None) -> list:
        """Its parameter files for a walking pattern (only a controller with ``patterns`` has several); a
        pattern that is a YAML file (``quadruped optimize``'s best.yaml) goes on top of the REF pattern."""
        from .share import config_file

        if pattern is not None and pattern.endswith((".yaml", ".yml")):
            if not Path(pattern).is_file():
                raise ValueError(f"--pattern {pattern}: no such file")
            return self.config_files("ref") + [str(Path(pattern).resolve())]
        if self.patterns:
            if pattern not in self.patterns:
                raise ValueError(f"--pattern {pattern!r}: expected one of {', '.join(self.patterns)}")
            names = self.patterns[pattern]
        else:
            names = self.files
        return [str(config_file(self.package, f)) for f in names]


def registry() -> dict:
    """{name: Controller} of every installed controller (the entry-point group, read each call: a package
    installed meanwhile is found). A malformed entry is an error naming it."""
    out = {}
    for ep in sorted(entry_points(group=GROUP), key=lambda e: (e.name != DEFAULT, e.name)):   # the default first
        c = ep.load()
        if not isinstance(c, Controller) or c.name != ep.name:
            raise RuntimeError(f"entry point {GROUP} {ep.name} = {ep.value}: expected a "
                               f"quadruped_runtime.controllers.Controller named {ep.name!r}, got {c!r}")
        out.setdefault(ep.name, c)      # the same distribution seen twice on sys.path: the first wins
    if DEFAULT not in out:
        raise RuntimeError(f"no {DEFAULT!r} controller in the entry-point group {GROUP}: is leg_controller "
                           "installed (colcon build, source env.sh)?")
    return out


def get(name: str) -> Controller:
    known = registry()
    if name not in known:
        raise ValueError(f"unknown controller {name!r}: expected one of {', '.join(known)}")
    return known[name]


def of(params: dict) -> Controller:
    """The controller a leg's parameter dict is for (the thesis's carry no 'controller' key)."""
    return get(params.get("controller", DEFAULT))


def make_core(params: dict):
    """The pure controller core for one leg's parameters (the in-process runner's, the node's)."""
    return import_object(of(params).core)({k: v for k, v in params.items() if k != "controller"})


def import_object(path: str):
    """``module:attribute`` (or a module) by its dotted path."""
    module, _, name = path.partition(":")
    m = importlib.import_module(module)
    return getattr(m, name) if name else m

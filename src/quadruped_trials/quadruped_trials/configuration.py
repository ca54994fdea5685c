"""A trial's configuration: walking pattern, parameter files and `--set` overrides, validated (no rclpy).

The parameter files are the ones the packages install (config/*.yaml in the repository,
share/<package>/config/ once built): the leg controllers' in leg_controller, the
simulator's in quadruped_sim. The CLI, the experiments and the benchmark all build their
trials here.
"""
from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import yaml

from quadruped_description.model import LEGS
from quadruped_runtime.share import config_file

# Sec 5.4: REF (Table 4.3), LNG (T_sw = 0.25 s with the Fig 4.11 adjustments), FST (beta = 0.60)
PATTERNS = {"ref": ("ref.yaml",), "lng": ("ref.yaml", "lng.yaml"), "fst": ("ref.yaml", "fst.yaml")}
LEG_PACKAGE, SIM_PACKAGE = "leg_controller", "quadruped_sim"


@dataclass(frozen=True)
class Controller:
    """A leg controller a trial can run on a leg (--controller): where its node is and how its parameters load.
    Every one has the thesis controller's node interface (topics, labels, lifecycle, lock-step answers)."""
    package: str
    executable: str       # one node: ros2 run PACKAGE EXECUTABLE --ros-args -p leg:=LEG
    container: str        # several in one process (--layout roles)
    core: str             # module:class of the pure core
    params: str           # module holding PARAMETERS and validate
    node: str             # module:class of its node (a composed graph holds it in-process)
    files: tuple = ()     # its own parameter files (the thesis controller's come from --pattern)

    @property
    def prefix(self) -> str:       # node name: PREFIX_LEG
        return self.executable


CONTROLLERS = {
    "thesis": Controller("leg_controller", "leg_controller", "leg_controllers", "leg_controller.controller:LegController",
                         "leg_controller.params", "leg_controller.leg_controller_node:LegControllerNode"),
    "tegotae": Controller("tegotae_controller", "tegotae_controller", "tegotae_controllers",
                          "tegotae_controller.controller:TegotaeController", "tegotae_controller.params",
                          "tegotae_controller.tegotae_node:TegotaeControllerNode", ("tegotae.yaml",)),
}
DEFAULT_CONTROLLER = "thesis"


def import_object(path: str):
    import importlib
    module, _, name = path.partition(":")
    m = importlib.import_module(module)
    return getattr(m, name) if name else m


def controller_of(params: dict) -> str:
    """Which controller a leg's parameter dict is for (the thesis's carry no 'controller' key)."""
    return params.get("controller", DEFAULT_CONTROLLER)


def make_core(params: dict):
    """The pure controller core for one leg's parameters (the in-process runner's, the node's)."""
    kind = CONTROLLERS[controller_of(params)]
    return import_object(kind.core)({k: v for k, v in params.items() if k != "controller"})


def parse_controllers(items) -> dict:
    """--controller NAME (every leg) / LEG=NAME (one leg), in order -> {leg: name}."""
    choice = {leg: DEFAULT_CONTROLLER for leg in LEGS}
    for item in items or []:
        leg, _, name = item.rpartition("=")
        if name not in CONTROLLERS:
            raise ValueError(f"--controller {item!r}: expected one of {', '.join(CONTROLLERS)} (or LEG=NAME)")
        if leg and leg not in LEGS:
            raise ValueError(f"--controller {item!r}: unknown leg {leg!r} (expected one of {', '.join(LEGS)})")
        for target in ([leg] if leg else LEGS):
            choice[target] = name
    return choice


def pattern_files(pattern: str) -> list[str]:
    """The leg-controller parameter files of a walking pattern, in the order they apply."""
    if pattern not in PATTERNS:
        raise ValueError(f"--pattern {pattern!r}: expected one of {', '.join(PATTERNS)}")
    return [str(config_file(LEG_PACKAGE, f)) for f in PATTERNS[pattern]]


def sim_file() -> Path:
    return config_file(SIM_PACKAGE, "sim.yaml")


def sim_file_values() -> dict:
    """The simulator's parameters as sim.yaml sets them."""
    return yaml.safe_load(sim_file().read_text())["simulator"]["ros__parameters"]


def parse_sets(items):
    """--set KEY=VALUE (all legs), LEG.KEY=VALUE (one leg), sim.KEY=VALUE (the simulator)."""
    legs, sim = {}, {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--set {item!r}: expected KEY=VALUE")
        key, raw = item.split("=", 1)
        value = yaml.safe_load(raw)
        if key.startswith("sim."):
            sim[key[4:]] = value
        else:
            legs[key] = value
    return legs, sim


def _split_sets(leg_sets: dict, choice: dict) -> dict:
    """--set keys per controller: KEY goes to every leg whose controller has it, LEG.KEY to that leg
    (whose controller must have it); a KEY no chosen controller has is an error."""
    tables = {name: {p.name for p in import_object(CONTROLLERS[name].params).PARAMETERS} for name in set(choice.values())}
    out = {name: {} for name in tables}
    for key, value in leg_sets.items():
        leg, _, k = key.rpartition(".")
        if leg and leg not in LEGS:
            raise ValueError(f"--set {key}: unknown leg {leg!r}")
        names = {choice[leg]} if leg else {n for n, t in tables.items() if k in t}
        if not names or (leg and k not in tables[choice[leg]]):
            raise ValueError(f"--set {key}: {k!r} is not a parameter of the "
                             f"{' or '.join(sorted({choice[leg]} if leg else tables))} controller")
        for n in names:
            out[n][key] = value
    return out


def resolve(pattern: str, configs=(), sets=(), controllers=()):
    """Validated configuration of a trial: (leg params per leg, sim overrides, description). ``controllers``:
    --controller items (default: the thesis's on every leg); a leg's dict names its controller unless thesis."""
    from leg_controller.config import load
    from quadruped_sim.params import validate as validate_sim

    choice = parse_controllers(controllers)
    extra = [str(Path(c).resolve()) for c in configs or []]
    leg_sets, sim_sets = parse_sets(sets)
    per_controller = _split_sets(leg_sets, choice)
    legs, files = {}, {}
    for name, kind in CONTROLLERS.items():
        chosen = tuple(leg for leg in LEGS if choice[leg] == name)
        if not chosen:
            continue
        mine = (pattern_files(pattern) if name == DEFAULT_CONTROLLER else
                [str(config_file(kind.package, f)) for f in kind.files]) + extra
        table = import_object(kind.params)
        others = [c.prefix for n, c in CONTROLLERS.items() if n != name]
        foreign = {p.name for n, c in CONTROLLERS.items() if n != name for p in import_object(c.params).PARAMETERS}
        got = load(mine, per_controller[name], validate=table.validate, prefix=kind.prefix, others=others,
                   skip=foreign - {p.name for p in table.PARAMETERS}, legs=chosen)
        for leg, p in got.items():
            legs[leg] = p if name == DEFAULT_CONTROLLER else {**p, "controller": name}
        files[name] = mine
    legs = {leg: legs[leg] for leg in LEGS}
    sim_values = sim_file_values()
    validate_sim({**sim_values, **sim_sets}, f"{sim_file()} + --set sim.*")
    config = {"pattern": pattern, "leg_files": files.get(DEFAULT_CONTROLLER, []), "set": list(sets or []),
              "leg_params": legs, "sim_params": {**sim_values, **sim_sets}}
    if set(choice.values()) != {DEFAULT_CONTROLLER}:
        config["controllers"] = choice
        config["controller_files"] = files
    return legs, sim_sets, config


def legs_for(pattern: str = "ref", sets: dict | None = None, controllers=(), **per_leg) -> dict:
    """{leg: validated parameters} of a pattern, with ``sets`` ('KEY' or 'LEG.KEY' -> value) and
    ``per_leg`` (KEY=value for every leg) applied; ``controllers`` as --controller."""
    legs, _, _ = resolve(pattern, (), [f"{k}={v}" for k, v in (sets or {}).items()], controllers)
    for leg in LEGS:
        legs[leg].update(per_leg)
    return legs

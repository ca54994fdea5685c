"""A trial's configuration: walking pattern, parameter files and `--set` overrides, validated (no rclpy).

The parameter files are the ones the packages install (config/*.yaml in the repository,
share/<package>/config/ once built): the leg controllers' in leg_controller, the
simulator's in quadruped_sim. The CLI, the experiments and the benchmark all build their
trials here.
"""
from __future__ import annotations

from pathlib import Path

import yaml

from quadruped_description.model import LEGS
from quadruped_runtime.share import config_file

# Sec 5.4: REF (Table 4.3), LNG (T_sw = 0.25 s with the Fig 4.11 adjustments), FST (beta = 0.60)
PATTERNS = {"ref": ("ref.yaml",), "lng": ("ref.yaml", "lng.yaml"), "fst": ("ref.yaml", "fst.yaml")}
LEG_PACKAGE, SIM_PACKAGE = "leg_controller", "quadruped_sim"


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


def resolve(pattern: str, configs=(), sets=()):
    """Validated configuration of a trial: (leg params per leg, sim overrides, description)."""
    from leg_controller.config import load
    from quadruped_sim.params import validate as validate_sim

    files = pattern_files(pattern) + [str(Path(c).resolve()) for c in configs or []]
    leg_sets, sim_sets = parse_sets(sets)
    legs = load(files, leg_sets)
    sim_values = sim_file_values()
    validate_sim({**sim_values, **sim_sets}, f"{sim_file()} + --set sim.*")
    config = {"pattern": pattern, "leg_files": files, "set": list(sets or []), "leg_params": legs,
              "sim_params": {**sim_values, **sim_sets}}
    return legs, sim_sets, config


def legs_for(pattern: str = "ref", sets: dict | None = None, **per_leg) -> dict:
    """{leg: validated parameters} of a pattern, with ``sets`` ('KEY' or 'LEG.KEY' -> value) and
    ``per_leg`` (KEY=value for every leg) applied."""
    legs, _, _ = resolve(pattern, (), [f"{k}={v}" for k, v in (sets or {}).items()])
    for leg in LEGS:
        legs[leg].update(per_leg)
    return legs

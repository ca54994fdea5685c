"""A trial's specification: one description of a trial for every runner, built by one ``--set`` grammar and
validated once, by the tables that declare each value (no rclpy).

``quadruped trial``, ``quadruped sweep`` (one specification per point of its grid), the experiments, the
benchmark and the test plugin's harness all build a :class:`TrialSpec` with :func:`build`; the runners take
it: a graph of processes (layouts ``nodes`` and ``roles``), the composed graph (``composed``: every node in
the trial's process), the in-process runner (quadruped_runners.inprocess, no DDS) and the plugin's lock-step
harness (quadruped_testing.harness). A value a runner cannot honour is refused by its key
(:meth:`TrialSpec.refuse_for`), never silently dropped.

The ``--set`` grammar (KEY=VALUE, the value read as YAML):

=====================  ============================================================  ==========================
key                    sets                                                          validated by
=====================  ============================================================  ==========================
``KEY``                a leg-controller parameter on every leg whose controller has   the controller's table
                       it (``c``, ``chi``, ``omega``)
``LEG.KEY``            that leg's (``FL.dy_aep``)                                     the controller's table
``controller``         ``NAME`` on every leg or ``LEG=NAME`` on one (also             quadruped.controllers
                       ``--controller``)
``coordination``       run the ascending coordination (true / false)                  bool
``coordination.KEY``   a parameter of it, Table 5.1 (``coordination.lambda=0``:       coordination.params
                       Fig 5.10's "mod. chi only"); turns it on
``sim.KEY``            a simulator parameter (``sim.friction``, ``sim.mode``)         quadruped_sim.params
``terrain.KEY``        a key of the simulator's terrain mapping (``terrain.type``,   quadruped_sim.terrain
                       ``terrain.height``)
``model.KEY``          a model constant the thesis does not fix (``model.hip_x``)     model.CHOICES
``push.KEY``           a lateral push (Sec 5.2.1) and its parameter (``push.force``)  perturbation.params
``freeze.KEY``         a leg controller that stops answering (``freeze.leg``,         FREEZE (below)
                       ``.start``, ``.duration`` s; ``.step_limit``: it steps at most
                       5 periods on resuming); in-process only
=====================  ============================================================  ==========================
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from dataclasses import replace
from pathlib import Path

import yaml

from quadruped_description.model import CHOICES, KNEES, LEGS
from quadruped_runtime import controllers as ctl
from quadruped_runtime.param_files import load

LAYOUTS = {"composed": "every node in this process, on one executor, in-process delivery",
           "roles": "the leg controllers of a kind in one process, the other nodes each in their own",
           "nodes": "a process per node"}
DEFAULT_LAYOUT = "composed"
RUNNERS = ("processes", "composed", "inprocess", "harness")
# a frozen leg controller (as SIGSTOP freezes its process): key -> (default, check, what it must be)
FREEZE = {"leg": (None, lambda v: v in LEGS, f"one of {', '.join(LEGS)}"),
          "start": (None, lambda v: _number(v) and v >= 0, "sim seconds >= 0"),
          "duration": (None, lambda v: _number(v) and v > 0, "sim seconds > 0"),
          "step_limit": (True, lambda v: isinstance(v, bool), "true or false")}
# the simulator's parameters the in-process runner honours beside its world's: the free-running simulator's
# actuation delay (mode free: every command on time, no pacing) and what a lost leg gets
INPROCESS_SIM = ("mode", "actuation_delay", "lost_leg")


def _number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def validate_freeze(values: dict) -> dict:
    """--set freeze.* -> the complete freeze (ValueError names the bad key)."""
    unknown = sorted(set(values) - set(FREEZE))
    if unknown:
        raise ValueError(f"--set freeze.{unknown[0]}: the freeze keys are freeze.{', freeze.'.join(FREEZE)}")
    out = {k: values.get(k, default) for k, (default, _, _) in FREEZE.items()}
    for k, (_, ok, what) in FREEZE.items():
        if out[k] is None:
            raise ValueError(f"--set freeze.{k}: missing (a freeze needs freeze.leg, freeze.start, freeze.duration)")
        if not ok(out[k]):
            raise ValueError(f"--set freeze.{k}={out[k]!r}: expected {what}")
    out["start"], out["duration"] = float(out["start"]), float(out["duration"])
    return out


@dataclass
class TrialSpec:
    """What a trial is: every value validated, complete where a table declares it."""
    legs: dict                                    # leg -> parameters (with 'controller' unless the thesis's)
    sim: dict = field(default_factory=dict)       # simulator parameters set (over sim.yaml), as given
    model: dict = field(default_factory=dict)     # model.CHOICES overrides (in-process only)
    push: dict | None = None                      # lateral push parameters (complete), or None
    freeze: dict | None = None                    # a frozen leg controller (FREEZE, complete), or None
    coordination: bool = False
    coordination_params: dict = field(default_factory=dict)   # its parameters set (Table 5.1's otherwise)
    duration: float = 10.0                        # sim seconds
    layout: str = DEFAULT_LAYOUT
    foxglove: int | None = None                   # serve the live graph to the Foxglove app on this port
    pattern: str = "ref"                          # where the legs' values came from (for the record)
    files: dict = field(default_factory=dict)     # controller name -> its parameter files
    sets: list = field(default_factory=list)      # the --set items, as given

    def __post_init__(self):
        if self.layout not in LAYOUTS:
            raise ValueError(f"layout {self.layout!r}: expected one of {', '.join(LAYOUTS)}")
        if not (self.duration > 0 and math.isfinite(self.duration)):
            raise ValueError(f"duration must be a positive number of sim seconds, got {self.duration!r}")

    # ------------------------------------------------------------------ the simulator
    def sim_values(self) -> dict:
        """Every simulator parameter: sim.yaml, then ``sim``; validated (terrain as a mapping)."""
        from quadruped_sim.params import file_values, sim_file, validate
        return validate({**file_values(), **self.sim}, f"{sim_file()} + sim.*")

    @property
    def is_lockstep(self) -> bool:
        return self.sim_values()["mode"] == "lockstep"

    def sim_overrides(self) -> dict:
        """What a graph's simulator node is given over sim.yaml: a lock-step trial runs as fast as its answers
        come (realtime_factor 0) unless it asks for a real-time cap; each leg is owned by the trial's controller
        node from its first command (owner.<LEG>, quadruped_sim.ownership): nothing else may register it."""
        p = dict(self.sim)
        if self.is_lockstep:
            p.setdefault("realtime_factor", 0.0)
        for leg in LEGS:
            p.setdefault(f"owner.{leg}", "/" + self.leg_node(leg))
        return p

    def world_config(self):
        """The in-process runner's world (quadruped_sim.world.WorldConfig)."""

        from quadruped_sim.params import world_config
        return replace(world_config(self.sim_values()), model=dict(self.model))

    def coordination_values(self) -> dict:
        """Every coordination parameter: Table 5.1's, then ``coordination_params``; validated."""
        from coordination.params import PARAMETERS, validate
        return validate({**{p.name: p.default for p in PARAMETERS}, **self.coordination_params},
                        "--set coordination.*")

    # ------------------------------------------------------------------ the legs
    def controller(self, leg: str) -> ctl.Controller:
        return ctl.of(self.legs[leg])

    def leg_node(self, leg: str) -> str:
        return f"{self.controller(leg).prefix}_{leg}"

    def leg_overrides(self, leg: str) -> dict:
        """The leg node's parameters (its leg is its own); with coordination, the forelegs wait for its
        modulation (lock-step)."""
        from coordination.ascending import FORELEGS

        p = {k: v for k, v in self.legs[leg].items() if k not in ("leg", "controller")}
        if self.coordination and leg in FORELEGS:
            p["wait_for_modulation"] = True
        return p

    # ------------------------------------------------------------------ runners
    def refuse_for(self, runner: str) -> None:
        """ValueError naming every key of this specification that ``runner`` cannot honour."""
        from quadruped_sim.params import WORLD_KEYS

        if runner not in RUNNERS:
            raise ValueError(f"unknown runner {runner!r}: expected one of {', '.join(RUNNERS)}")
        bad = []
        if runner != "inprocess" and self.model:
            bad += [f"model.{k} (the simulator node has no model constants: the in-process runner, as "
                    "`quadruped sweep` and the experiments use, takes them)" for k in self.model]
        if runner != "inprocess" and self.freeze:
            bad.append("freeze (a frozen controller is the in-process runner's instrument: in a graph, SIGSTOP "
                       "the controller's process)")
        if runner == "inprocess":
            honoured = WORLD_KEYS + INPROCESS_SIM
            bad += [f"sim.{k} (the in-process runner has no pacing: it takes sim.{', sim.'.join(honoured)})"
                    for k in self.sim if k not in honoured]
            if self.foxglove is not None:
                bad.append("foxglove (no graph runs)")
        if runner == "processes":
            bad += [f"controller {self.controller(leg).name} on {leg} (it has no ros2 executable: use the composed "
                    "layout)" for leg in LEGS if self.controller(leg).executable is None]
        if runner == "harness":
            bad += [k for k, on in (("push", self.push), ("coordination", self.coordination),
                                    ("foxglove", self.foxglove is not None)) if on]
        if bad:
            raise ValueError(f"the {runner} runner cannot honour: " + "; ".join(bad))

    # ------------------------------------------------------------------ the record
    def record(self) -> dict:
        """The specification as summary.json and the sweep cache hold it (JSON-safe, complete)."""
        out = {"pattern": self.pattern, "files": self.files, "set": list(self.sets), "legs": self.legs,
               "sim": self.sim, "model": self.model, "push": self.push, "coordination": self.coordination,
               "duration": self.duration, "layout": self.layout}
        if self.freeze:
            out["freeze"] = self.freeze
        if self.coordination_params:
            out["coordination_params"] = self.coordination_params
        if set(controller_names(self.legs).values()) != {ctl.DEFAULT}:
            out["controllers"] = controller_names(self.legs)
        return out


def controller_names(legs: dict) -> dict:
    return {leg: legs[leg].get("controller", ctl.DEFAULT) for leg in LEGS}


# ---------------------------------------------------------------------- the grammar
def parse_sets(items) -> dict:
    """--set KEY=VALUE items (VALUE read as YAML) -> {KEY: value}, in order."""
    out = {}
    for item in items or []:
        if "=" not in item:
            raise ValueError(f"--set {item!r}: expected KEY=VALUE")
        key, raw = item.split("=", 1)
        if not key:
            raise ValueError(f"--set {item!r}: empty KEY")
        try:
            out[key] = yaml.safe_load(raw)
        except yaml.YAMLError as e:
            raise ValueError(f"--set {item!r}: the value is not YAML: {e}") from None
    return out


def parse_controllers(items) -> dict:
    """--controller NAME (every leg) / LEG=NAME (one leg), in order -> {leg: name}."""
    known = ctl.registry()
    choice = {leg: ctl.DEFAULT for leg in LEGS}
    for item in items or []:
        leg, _, name = str(item).rpartition("=")
        if name not in known:
            raise ValueError(f"--controller {item!r}: expected one of {', '.join(known)} (or LEG=NAME)")
        if leg and leg not in LEGS:
            raise ValueError(f"--controller {item!r}: unknown leg {leg!r} (expected one of {', '.join(LEGS)})")
        for target in ([leg] if leg else LEGS):
            choice[target] = name
    return choice


def build(pattern: str = "ref", sets=None, controllers=(), configs=(), **fields) -> TrialSpec:
    """The validated specification: walking ``pattern`` (the default controller's parameter files), extra
    parameter ``configs``, ``sets`` (--set items or a {KEY: value} dict, the grammar above), ``controllers``
    (--controller items) and the remaining TrialSpec fields (duration, layout, foxglove, coordination)."""
    from perturbation.params import validate as validate_push
    from quadruped_sim import terrain as terrain_mod

    items = [f"{k}={v}" for k, v in sets.items()] if isinstance(sets, dict) else list(sets or [])
    values = dict(sets) if isinstance(sets, dict) else parse_sets(items)
    wanted = list(controllers)
    leg_sets, sim, terrain, model, push, coordination, freeze = {}, {}, {}, {}, {}, {}, {}
    for key, value in values.items():
        head, _, tail = key.partition(".")
        if key == "controller":
            wanted.append(str(value))
        elif key == "coordination":
            if not isinstance(value, bool):
                raise ValueError(f"--set coordination={value!r}: expected true or false")
            fields["coordination"] = value
        elif head == "coordination" and tail:
            coordination[tail] = value
        elif head in ("sim", "terrain", "model", "push", "freeze") and not tail:
            raise ValueError(f"--set {key}: expected {head}.KEY")
        elif head == "sim":
            sim[tail] = value
        elif head == "terrain":
            terrain[tail] = value
        elif head == "model":
            if tail not in CHOICES:
                raise ValueError(f"--set {key}: the model constants are model.{', model.'.join(CHOICES)}")
            if isinstance(CHOICES[tail], str):
                if value not in KNEES:
                    raise ValueError(f"--set {key}={value!r}: expected one of {', '.join(KNEES)}")
                model[tail] = value
            elif isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
                raise ValueError(f"--set {key}={value!r}: expected a number")
            else:
                model[tail] = float(value)
        elif head == "push":
            push[tail] = value
        elif head == "freeze":
            freeze[tail] = value
        else:
            leg_sets[key] = value
    if isinstance(sim.get("terrain"), dict):        # --set 'sim.terrain={type: hind_step}': a YAML mapping
        sim["terrain"] = yaml.safe_dump(sim["terrain"], default_flow_style=True).strip()
    if terrain:
        if "terrain" in sim:
            raise ValueError("--set sim.terrain and terrain.*: give the terrain one way")
        sim["terrain"] = yaml.safe_dump(terrain_mod.validate(terrain), default_flow_style=True).strip()
    if coordination:
        if fields.get("coordination") is False:
            raise ValueError("--set coordination.*: the coordination is off (coordination=false)")
        fields["coordination"] = True
    legs, files = _legs(pattern, configs, leg_sets, parse_controllers(wanted))
    spec = TrialSpec(legs=legs, sim=sim, model=model, push=validate_push(push, "--set push.*") if push else None,
                     freeze=validate_freeze(freeze) if freeze else None, pattern=pattern, files=files, sets=items,
                     coordination_params=coordination, **fields)
    _same_knee(spec)
    spec.sim_values()                  # validated here, once: a bad sim.* is refused before anything runs
    spec.coordination_values()         # and a bad coordination.*
    return spec


def _legs(pattern: str, configs, leg_sets: dict, choice: dict):
    """{leg: validated parameters} and {controller: files}: each controller's files, then ``leg_sets``
    ('KEY' to every leg whose controller has it, 'LEG.KEY' to that leg, whose controller must have it)."""
    extra = [str(Path(c).resolve()) for c in configs or []]
    known = ctl.registry()
    chosen = {name: known[name] for name in dict.fromkeys(choice.values())}
    tables = {name: c.parameter_names() for name, c in chosen.items()}
    per = {name: {} for name in chosen}
    for key, value in leg_sets.items():
        leg, _, k = key.rpartition(".")
        if leg and leg not in LEGS:
            raise ValueError(f"--set {key}: unknown leg {leg!r} (or prefix: sim., terrain., model., push., freeze.)")
        names = {choice[leg]} if leg else {n for n, t in tables.items() if k in t}
        if not names or (leg and k not in tables[choice[leg]]):
            raise ValueError(f"--set {key}: {k!r} is not a parameter of the "
                             f"{' or '.join(sorted({choice[leg]} if leg else tables))} controller")
        for n in names:
            per[n][key] = value
    if pattern.endswith((".yaml", ".yml")):
        _pattern_names_a_chosen_controller(pattern, chosen)
    legs, files = {}, {}
    for name, c in chosen.items():
        mine = c.config_files(pattern) + extra
        others = [o.prefix for n, o in known.items() if n != name]
        foreign = set().union(*(o.parameter_names() for n, o in known.items() if n != name)) - tables[name]
        got = load(mine, c.table().validate, c.prefix, per[name], others=others, skip=foreign,
                   legs=tuple(leg for leg in LEGS if choice[leg] == name))
        for leg, p in got.items():
            legs[leg] = p if name == ctl.DEFAULT else {**p, "controller": name}
        files[name] = mine
    return {leg: legs[leg] for leg in LEGS}, files


def _same_knee(spec: TrialSpec):
    """The model's knee (model.knee) and every leg controller's IK branch (its ``knee``) must agree: a leg whose
    IK bends the other way would fold its knee through the joint limit."""
    knee = spec.model.get("knee", CHOICES["knee"])
    bad = [f"{leg} has knee={p.get('knee', 'forward (its controller has no other)')}" for leg, p in spec.legs.items()
           if p.get("knee", "forward") != knee]
    if bad:
        raise ValueError(f"model.knee={knee} but {', '.join(bad)}: the model and the controllers must bend the knee "
                         "the same way (--set model.knee=backward knee=backward)")


def _pattern_names_a_chosen_controller(pattern: str, chosen: dict):
    """A pattern file whose sections are all another controller's would be ignored: say which to choose."""
    try:
        sections = {str(s).lstrip("/") for s in (yaml.safe_load(Path(pattern).read_text()) or {})}
    except (OSError, yaml.YAMLError, TypeError) as e:
        raise ValueError(f"--pattern {pattern}: cannot read it as a parameter file ({e})") from None
    mine = {"**"} | {f"{c.prefix}_{leg}" for c in chosen.values() for leg in LEGS}
    if not sections & mine:
        owners = sorted({n for n, c in ctl.registry().items() if any(s.startswith(c.prefix + "_") for s in sections)})
        raise ValueError(f"--pattern {pattern}: its sections are for " + (
            f"the {', '.join(owners)} controller: add --controller {owners[0]}" if owners else
            f"no controller of this trial ({', '.join(sorted(sections)) or 'none'})"))


def legs_for(pattern: str = "ref", sets: dict | None = None, controllers=(), **per_leg) -> dict:
    """{leg: validated parameters} of a pattern, with ``sets`` ('KEY' or 'LEG.KEY' -> value) and ``per_leg``
    (KEY=value for every leg whose controller has it) applied; ``controllers`` as --controller."""
    return build(pattern, {**(sets or {}), **per_leg}, controllers).legs

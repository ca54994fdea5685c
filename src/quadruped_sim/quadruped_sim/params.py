"""The simulator's parameters, declared once (see docs/interfaces.md)."""
from __future__ import annotations

import re

import yaml

from quadruped_description.model import LEGS
from quadruped_runtime.parameters import Param, validate_values

from . import terrain
from .joints import JOINT_MODELS
from .world import FOOT_FORCES, WorldConfig

PARAMETERS = (
    Param("mode", "lockstep", "'lockstep': advance one control period when every registered leg controller "
          "has answered the latest state; 'free': pace to the wall clock with the latest commands",
          choices=("lockstep", "free")),
    Param("wait_for_subscribers", [""], "the nodes (full names, e.g. /recorder) that must subscribe to every state "
          "topic, and be matched by the simulator's writers, before the first step from t = 0 (a launch's recorder: "
          "the bag then holds the whole trial); [''] = none", read_only=True),
    Param("wait_for_legs", list(LEGS), "lock-step: legs whose controller must have registered before the first "
          "step (a controller registers by publishing a command)", choices=LEGS),
    Param("lockstep_timeout", 1.0, "lock-step: wall seconds to wait for a registered controller before "
          "declaring it lost, holding its last command and stepping without it", 0.0, 60.0, open_lo=True),
    Param("lost_leg", "stand", "lock-step: what a lost controller's leg gets: 'stand', the App. D posture with "
          "Table 4.3's stance gains (fewest falls over frozen controllers: docs/interfaces.md), or 'hold', its last "
          "command", choices=("stand", "hold")),
    Param("republish_period", 0.5, "lock-step: while waiting, re-publish the current per-leg states every this many "
          "wall seconds, so that a controller started later gets a state to answer", 0.01, 60.0),
    *(Param(f"owner.{leg}", "", f"the node (full name, e.g. /leg_controller_{leg}) whose publisher may take {leg} over "
            "at its next valid command: quadruped swap sets it before activating the new controller. Empty: the "
            "first publisher to send a valid command owns the leg; a leg's owner is one publisher, and another "
            "takes it over only this way or once the owner is lost (docs/interfaces.md, 'One owner per leg')")
      for leg in LEGS),
    Param("start_paused", False, "start paused (resume with the ~/pause service); lets a bring-up connect "
          "its recorder before the first step", read_only=True),
    Param("stop_at", 0.0, "hold the world at this sim time (s), still answering services; 0 = run on. "
          "A trial sets it to its duration so that every recorder sees the same end; set later live, the world "
          "runs on to it", 0.0, 1e6),
    Param("realtime_factor", 1.0, "sim seconds per wall second: free mode, the pace; lock-step, the most it may "
          "run (never ahead of R x the wall clock), 0 = as fast as the answers come (lock-step only)", 0.0, 100.0),
    Param("pace", "adaptive", "free mode: 'adaptive' runs at the highest R up to realtime_factor at which the "
          "commands come on time (>= 99 %), lowering and raising it while it runs; 'fixed' holds realtime_factor "
          "(quadruped_sim/pace.py)", choices=("adaptive", "fixed")),
    Param("actuation_delay", 1.0, "free mode: control periods from a state to the period its command acts in "
          "(the command answering period k acts from period k + d; lock-step has none); see quadruped_sim/timing.py",
          0.0, 50.0),
    # (the control period h_c = 2 ms of App. E.1 is model.CONTROL_PERIOD, the one every node uses: not a parameter)
    Param("physics_step", WorldConfig.physics_step, "physics step h_p (s), App. E.1; the control period (2 ms) must "
          "be a whole multiple of it", 1e-5, 0.002, read_only=True),
    Param("clock_period", 0.01, "sim seconds between /clock messages, rounded to whole control periods "
          "(Gazebo's habit: the state topics carry every period's stamp, and every node that follows sim "
          "time handles each /clock message)", 0.0, 1.0, open_lo=True),
    Param("overview_period", 0.01, "sim seconds between /joint_states, /imu and /trunk_rpy messages, rounded "
          "to whole control periods (whole-robot views for tools; every period's state is in "
          "/<LEG>/leg_state and /odom); the control period for every period", 0.0, 1.0, open_lo=True),
    Param("torque_limit", WorldConfig.torque_limit, "|joint torque| limit of the PD law (N m)", 0.0, 200.0, open_lo=True),
    Param("contact_stiffness", WorldConfig.contact_stiffness, "foot sensor contact stiffness (N/m), App. E.2", 1.0, 1e8, read_only=True),
    Param("contact_damping", WorldConfig.contact_damping, "foot sensor contact damping (N s/m), App. E.2", 0.0, 1e6, read_only=True),
    Param("joints", WorldConfig.joints, "the joints: " + "; ".join(f"'{k}', {v}" for k, v in JOINT_MODELS.items())
          + " (App. E.2; quadruped_sim/joints.py)", choices=tuple(JOINT_MODELS), read_only=True),
    Param("joint_stiffness", WorldConfig.joint_stiffness, "joints 'erp_cfm': a joint row's stiffness (N/m), the k_p "
          "Webots' world ERP/CFM gave (App. E.2)", 1.0, 1e8, read_only=True),
    Param("joint_damping", WorldConfig.joint_damping, "joints 'erp_cfm': a joint row's damping (N s/m), the k_d "
          "of App. E.2", 0.0, 1e6, open_lo=True, read_only=True),
    Param("joints_in_series", WorldConfig.joints_in_series, "joints 'erp_cfm': joints in a foot's load path, 3 "
          "(hip, knee, ankle) or 4 (and the sensor sphere's fixed mount)", choices=(3, 4), read_only=True),
    Param("contact_restitution", WorldConfig.contact_restitution, "bounce of the foot contact (0: none, as the thesis "
          "does not say; Webots' ContactProperties default 0.5, above 0.01 m/s)", 0.0, 1.0, read_only=True),
    Param("foot_force", WorldConfig.foot_force, "what f_n is: 'normal', the sum of the sensor sphere's contact normal "
          "forces (Table 4.1: the normal reaction force); candidates: 'total', the magnitude of its total contact force, "
          "'axis', that force along the sensor's own axis (the foot's), as Webots' 'force' TouchSensor reports it",
          choices=FOOT_FORCES, read_only=True),
    Param("friction", WorldConfig.friction, "Coulomb friction coefficient of feet and ground (not in the thesis)", 0.0, 10.0,
          read_only=True),
    Param("body_height", WorldConfig.body_height, "initial hip height above the foot sensor centres (m), App. D", 0.10, 0.24),
    Param("terrain", "{type: flat}", "terrain as a YAML mapping, e.g. '{type: hind_step, height: 0.01}' "
          "(types: " + ", ".join(terrain.TYPES) + "; see quadruped_sim/terrain.py)", read_only=True),
    Param("gui", False, "open the PyBullet GUI (needs a display); headless by default", read_only=True),
)


def validate(values: dict, source: str = "simulator parameters") -> dict:
    out = validate_values(PARAMETERS, values, source)
    if out["actuation_delay"] != round(out["actuation_delay"]):
        raise ValueError(f"{source}: actuation_delay is a whole number of control periods, got {out['actuation_delay']}")
    try:
        WorldConfig(physics_step=out["physics_step"]).substeps
    except ValueError as e:
        raise ValueError(f"{source}: {e}") from None
    for leg in LEGS:            # a node's full name; 'fl_controller' means '/fl_controller'
        name = out[f"owner.{leg}"].strip()
        if name and not re.fullmatch(r"(/[A-Za-z_][A-Za-z0-9_]*)+|[A-Za-z_][A-Za-z0-9_]*(/[A-Za-z_][A-Za-z0-9_]*)*", name):
            raise ValueError(f"{source}: owner.{leg} = {name!r} is not a node name (e.g. /fl_controller)")
        out[f"owner.{leg}"] = "/" + name.lstrip("/") if name else ""
    if out["mode"] == "free" and out["realtime_factor"] <= 0:
        raise ValueError(f"{source}: mode 'free' paces to the wall clock: realtime_factor must be > 0")
    try:
        spec = yaml.safe_load(out["terrain"]) if isinstance(out["terrain"], str) else out["terrain"]
        out["terrain"] = terrain.validate(spec or {"type": "flat"})
    except (yaml.YAMLError, ValueError) as e:
        raise ValueError(f"{source}: terrain: {e}") from None
    return out


def sim_file():
    """The simulator's parameter file as installed (share/quadruped_sim/config/sim.yaml)."""
    from quadruped_runtime.share import config_file
    return config_file("quadruped_sim", "sim.yaml")


def file_values() -> dict:
    """The simulator's parameters as sim.yaml sets them."""
    return yaml.safe_load(sim_file().read_text())["simulator"]["ros__parameters"]


# The simulator parameters the in-process runner honours (the world's; the rest are the node's pacing)
WORLD_KEYS = ("physics_step", "torque_limit", "contact_stiffness", "contact_damping", "joints", "joint_stiffness",
              "joint_damping", "joints_in_series", "contact_restitution", "foot_force", "friction", "body_height", "terrain")


def world_config(v: dict) -> WorldConfig:
    """WorldConfig from validated values (see validate)."""
    return WorldConfig(gui=v["gui"], **{k: v[k] for k in WORLD_KEYS})

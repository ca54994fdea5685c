"""Ground and the uneven terrains of thesis Sec 5.5, Fig 5.12 (no rclpy).

``terrain`` configuration (a dict, from the simulator's parameters or a config file):

* ``{type: flat}``                                  the default
* ``{type: hind_step, height: H}``                  a block met once by the right hind leg
* ``{type: fore_step, height: H}``                  a block met once by the right foreleg
* ``{type: lateral_step, height: H}``               a long block under both right legs
* ``{type: slope, angle_deg: A}``                   uphill (A > 0) or downhill (A < 0) from ``start_x``

Lengths in metres, x forward from the robot's start. The single-leg steps appear at sim
time ``at_time`` (default 5 s, in steady walking) just ahead of that leg's foot, ``length``
long, so that this foot lands on it at its next touchdown and the other right leg, 0.23 m
away, does not meet it (the thesis does not say how its blocks were placed). The lateral
step and the slopes start at ``start_x`` (default 0.6 m, reached after about 3 s).
"""
from __future__ import annotations

import math

import pybullet as pb

TYPES = ("flat", "hind_step", "fore_step", "lateral_step", "slope")
# defaults (m): where each block starts along x and how long it is
_DEFAULTS = {
    "hind_step": {"at_time": 5.0, "gap": 0.02, "length": 0.10},
    "fore_step": {"at_time": 5.0, "gap": 0.02, "length": 0.10},
    "lateral_step": {"start_x": 0.6, "length": 20.0},
    "slope": {"start_x": 0.6, "length": 20.0},
}
STEP_LEG = {"hind_step": "HR", "fore_step": "FR"}


class Terrain:
    def __init__(self, spec: dict):
        self.spec = spec

    def height_at(self, x: float, y: float = 0.0) -> float:
        """Ground height under (x, y); used to place the robot on reset."""
        t = self.spec.get("type", "flat")
        if t == "slope":
            x0 = self.spec["start_x"]
            return max(0.0, x - x0) * math.tan(math.radians(self.spec["angle_deg"]))
        return 0.0


def validate(spec: dict) -> dict:
    """Complete ``spec`` with defaults; ValueError naming the bad key."""
    if not isinstance(spec, dict):
        raise ValueError(f"terrain must be a mapping, got {spec!r}")
    t = spec.get("type", "flat")
    if t not in TYPES:
        raise ValueError(f"terrain type {t!r} is not one of {', '.join(TYPES)}")
    out = {"type": t, **_DEFAULTS.get(t, {})}
    allowed = {"type"} | set(_DEFAULTS.get(t, {}))
    allowed |= {"angle_deg"} if t == "slope" else ({"height"} if t != "flat" else set())
    for key, value in spec.items():
        if key not in allowed:
            raise ValueError(f"terrain key {key!r} is not used by type {t!r} (allowed: {', '.join(sorted(allowed))})")
        out[key] = value
    if t.endswith("step") and not 0.0 <= float(out.get("height", -1)) <= 0.1:
        raise ValueError("terrain height must be given, in metres, within [0, 0.1]")
    if t == "slope" and not -30.0 <= float(out.get("angle_deg", 99)) <= 30.0:
        raise ValueError("terrain angle_deg must be given within [-30, 30] degrees")
    return out


def right_block(client, x0: float, length: float, height: float, friction: float):
    """A block on the right side only: y from -0.25 m to -0.01 m (the right feet are at y = -0.06 m)."""
    if height > 0:
        _box(client, (length / 2, 0.12, height / 2), (x0 + length / 2, -0.13, height / 2), friction)


def _box(client, half, pos, friction, pitch=0.0):
    col = pb.createCollisionShape(pb.GEOM_BOX, halfExtents=half, physicsClientId=client)
    vis = pb.createVisualShape(pb.GEOM_BOX, halfExtents=half, rgbaColor=(0.6, 0.55, 0.45, 1),
                               physicsClientId=client)
    orn = pb.getQuaternionFromEuler((0, pitch, 0))
    body = pb.createMultiBody(0, col, vis, pos, orn, physicsClientId=client)
    pb.changeDynamics(body, -1, lateralFriction=friction, physicsClientId=client)
    return body


def build_terrain(client: int, spec: dict, friction: float) -> Terrain:
    """Create the ground (a plane at z = 0) and the terrain's blocks in ``client``."""
    spec = validate(spec)
    col = pb.createCollisionShape(pb.GEOM_PLANE, physicsClientId=client)
    plane = pb.createMultiBody(0, col, physicsClientId=client)
    pb.changeDynamics(plane, -1, lateralFriction=friction, physicsClientId=client)
    t = spec["type"]
    if t == "lateral_step":
        right_block(client, float(spec["start_x"]), float(spec["length"]), float(spec["height"]), friction)
    elif t == "slope":
        a = math.radians(float(spec["angle_deg"]))
        x0, length, thick = float(spec["start_x"]), float(spec["length"]), 0.5
        # a thick slab hinged at (x0, z = 0): its top face is the inclined ground beyond x0
        cx = x0 + (length / 2) * math.cos(a) + (thick / 2) * math.sin(a)
        cz = (length / 2) * math.sin(a) - (thick / 2) * math.cos(a)
        _box(client, (length / 2, 2.0, thick / 2), (cx, 0, cz), friction, pitch=-a)
        if a < 0:
            # going down: the plane at z = 0 would cover the slope, so lower it beyond x0
            pb.resetBasePositionAndOrientation(plane, (0, 0, -10.0), (0, 0, 0, 1), physicsClientId=client)
            _box(client, (5.0, 2.0, 0.25), (x0 - 5.0, 0, -0.25), friction)
    return Terrain(spec)

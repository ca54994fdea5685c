"""PyBullet world of the thesis model: physics, PD actuation, contact sensing (no rclpy).

Timing of App. E.1: the controller level runs every h_c = 2 ms, the PD torque law of
Eq 4.12 is evaluated at every physics step h_p = 0.5 ms from the latest command
(setpoint and gains), see docs/thesis.md (timing) for why. Ground contact of App. E.2: the foot
sensor spheres have stiffness 3.0e4 N/m and damping 2.0e3 N s/m; with ``joints="erp_cfm"`` the
joints' translational rows, which Webots' world ERP/CFM softened as well (App. E.2), act in series
with it along the contact normal (joints.py, docs/deviations.md "Soft joints").
"""
from __future__ import annotations

import os
import tempfile
from dataclasses import dataclass, field

import numpy as np
import pybullet as pb

from quadruped_description.timebase import nanoseconds, seconds
from quadruped_description import model
from quadruped_description.orientation import rotate
from quadruped_description.kinematics import inverse  # the one IK (App. C.3)


from .joints import JOINT_MODELS, foot_contact

FOOT_FORCES = ("normal", "total", "axis")
from .terrain import STEP_LEG, build_terrain, right_block


@dataclass
class WorldConfig:
    physics_step: float = model.PHYSICS_STEP        # h_p (App. E.1)
    control_period: float = model.CONTROL_PERIOD    # h_c (App. E.1)
    torque_limit: float = 20.0            # N m, |Gamma| clip per joint
    contact_stiffness: float = 3.0e4      # N/m (App. E.2)
    contact_damping: float = 2.0e3        # N s/m (App. E.2)
    # App. E.2: "the computation of the constraining forces associated to predefined constraints or collisions
    # involves two parameters: ERP and CFM"; set once per world, they soften the joints' rows too (joints.py)
    joints: str = "erp_cfm"               # 'erp_cfm' (App. E.2) | 'rigid' (PyBullet's exact joints)
    joint_stiffness: float = 3.0e4        # N/m, a joint row's k_p under Webots' world ERP/CFM (App. E.2)
    joint_damping: float = 2.0e3          # N s/m, its k_d
    joints_in_series: int = 3             # joints in a foot's load path: hip, knee, ankle (+1: the sensor mount)
    friction: float = 1.0                 # Coulomb, not given in the thesis (docs/thesis.md, choices)
    contact_restitution: float = 0.0      # bounce of the foot contact (Webots' ContactProperties default: 0.5)
    foot_force: str = "normal"            # f_n: 'normal' (Table 4.1: "normal reaction force"), 'total' |F|, 'axis'
    body_height: float = 0.18             # H^ of App. D: foot sensor centre 0.18 m below the hips
    terrain: dict = field(default_factory=lambda: {"type": "flat"})
    model: dict = field(default_factory=dict)   # model.CHOICES overrides (ablations; not a simulator parameter)
    gui: bool = False

    @property
    def substeps(self) -> int:
        n = round(self.control_period / self.physics_step)
        if n < 1 or abs(n * self.physics_step - self.control_period) > 1e-12:
            raise ValueError(
                f"control_period {self.control_period} s must be a whole multiple of physics_step {self.physics_step} s")
        return n


@dataclass
class State:
    """What the simulator publishes after each control period."""
    time_ns: int
    position: np.ndarray      # 12 joint angles (rad), order model.JOINT_NAMES
    velocity: np.ndarray      # 12 joint speeds (rad/s)
    effort: np.ndarray        # 12 torques applied at the last physics step (N m)
    foot_force: np.ndarray    # 4 normal forces f_n (N), order model.LEGS
    base_position: tuple      # trunk centre of mass, world (m)
    base_orientation: tuple   # quaternion x, y, z, w
    base_linear_velocity: tuple
    base_angular_velocity: tuple
    base_linear_acceleration: tuple   # mean over the last control period (world frame; m/s^2)


class World:
    """One PyBullet DIRECT (or GUI) client holding the robot and its terrain."""

    def __init__(self, config: WorldConfig | None = None):
        self.config = config or WorldConfig()
        cfg = self.config
        self._substeps = cfg.substeps
        self.knee = cfg.model.get("knee", model.CHOICES["knee"])    # the IK branch of the App. D posture
        self.client = pb.connect(pb.GUI if cfg.gui else pb.DIRECT)
        pb.setGravity(0, 0, -model.GRAVITY, physicsClientId=self.client)
        pb.setTimeStep(cfg.physics_step, physicsClientId=self.client)
        self.ground = build_terrain(self.client, cfg.terrain, cfg.friction)
        with tempfile.NamedTemporaryFile("w", suffix=".urdf", delete=False) as f:
            f.write(model.urdf(**cfg.model))
            path = f.name
        try:
            self.robot = pb.loadURDF(path, flags=pb.URDF_USE_INERTIA_FROM_FILE, physicsClientId=self.client)
        finally:
            os.unlink(path)
        names = {}
        for i in range(pb.getNumJoints(self.robot, physicsClientId=self.client)):
            info = pb.getJointInfo(self.robot, i, physicsClientId=self.client)
            names[info[1].decode()] = i
            names.setdefault("link:" + info[12].decode(), i)
        self.joint_index = [names[n] for n in model.JOINT_NAMES]
        self.sensor_index = [names[f"link:{leg}_sensor"] for leg in model.LEGS]
        # PyBullet defaults that the thesis model does not have (docs/thesis.md, PyBullet)
        for link in [-1] + list(range(pb.getNumJoints(self.robot, physicsClientId=self.client))):
            pb.changeDynamics(self.robot, link, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=self.client)
        if cfg.joints not in JOINT_MODELS:
            raise ValueError(f"joints {cfg.joints!r}: expected one of {', '.join(JOINT_MODELS)}")
        self.contact = foot_contact(cfg)        # (k, d) of each foot's contact, joints in series if soft
        if cfg.foot_force not in FOOT_FORCES:
            raise ValueError(f"foot_force {cfg.foot_force!r}: expected one of {', '.join(FOOT_FORCES)}")
        for link in self.sensor_index:
            pb.changeDynamics(self.robot, link, contactStiffness=self.contact[0],
                              contactDamping=self.contact[1], lateralFriction=cfg.friction,
                              restitution=cfg.contact_restitution, physicsClientId=self.client)
        if cfg.contact_restitution > 0:          # Webots' bounceVelocity 0.01 m/s
            pb.setPhysicsEngineParameter(restitutionVelocityThreshold=0.01, physicsClientId=self.client)
            self._ground_restitution()
        # free the joints from PyBullet's default velocity motors before torque control
        pb.setJointMotorControlArray(self.robot, self.joint_index, pb.VELOCITY_CONTROL,
                                     forces=[0.0] * 12, physicsClientId=self.client)
        n = len(model.JOINT_NAMES)
        self.q_hat = np.zeros(n)
        self.qd_hat = np.zeros(n)
        self.kp = np.zeros(n)
        self.kd = np.zeros(n)
        self.ff = np.zeros(n)
        self.effort = np.zeros(n)
        self.steps = 0
        self._push_force = np.zeros(3)
        self._push_until = -1.0
        spec = self.ground.spec
        self._block = (spec["at_time"], model.LEGS.index(STEP_LEG[spec["type"]]), spec) \
            if spec["type"] in STEP_LEG else None
        self.block_x = None
        self.reset()

    @property
    def time_ns(self) -> int:
        """Sim time in integer nanoseconds (exact: a whole number of physics steps)."""
        return self.steps * nanoseconds(self.config.physics_step)

    @property
    def time(self) -> float:
        return seconds(self.time_ns)

    # ----------------------------------------------------------------- set-up
    def reset(self, joint_angles=None):
        """App. D initial condition: every foot at r = (0, H^) below its hip, trunk at rest.

        ``joint_angles`` (12 values) overrides the pose; the trunk is placed so that the
        lowest sensor sphere just touches the ground.
        """
        if joint_angles is None:
            theta, _ = inverse((0.0, self.config.body_height), (0.0, 0.0), knee=self.knee)
            joint_angles = list(theta) * 4
        q = np.asarray(joint_angles, dtype=float)
        for i, j in enumerate(self.joint_index):
            pb.resetJointState(self.robot, j, q[i], 0.0, physicsClientId=self.client)
        # put the trunk level with its hips at the height that makes the lowest sphere touch z = ground
        pb.resetBasePositionAndOrientation(self.robot, (0, 0, 1.0), (0, 0, 0, 1), physicsClientId=self.client)
        lowest = min(pb.getLinkState(self.robot, s, physicsClientId=self.client)[0][2] for s in self.sensor_index)
        ground_z = self.ground.height_at(0.0)
        z = 1.0 - lowest + self.config.model.get("sensor_radius", model.SENSOR_RADIUS) + ground_z
        pb.resetBasePositionAndOrientation(self.robot, (model.COM_X, 0, z), (0, 0, 0, 1),
                                           physicsClientId=self.client)
        pb.resetBaseVelocity(self.robot, (0, 0, 0), (0, 0, 0), physicsClientId=self.client)
        self.q_hat[:] = q
        self.qd_hat[:] = 0.0
        self.kp[:] = 0.0
        self.kd[:] = 0.0
        self.ff[:] = 0.0
        self.steps = 0
        self.effort[:] = 0.0
        self._velocity = (0.0, 0.0, 0.0)        # trunk velocity at the end of the last period
        self._acceleration = (0.0, 0.0, 0.0)
        self._push_until = -1.0

    def _ground_restitution(self):
        """PyBullet multiplies the two bodies' restitutions: every body but the robot gets 1, so that a foot
        bounces with contact_restitution."""
        for i in range(pb.getNumBodies(physicsClientId=self.client)):
            body = pb.getBodyUniqueId(i, physicsClientId=self.client)
            if body != self.robot:
                pb.changeDynamics(body, -1, restitution=1.0, physicsClientId=self.client)

    def set_command(self, leg_index: int, q_hat, qd_hat, kp, kd, ff=(0.0, 0.0, 0.0)):
        """Latest PD setpoint and gains for one leg (3 joints, order hip, knee, ankle)."""
        s = slice(3 * leg_index, 3 * leg_index + 3)
        self.q_hat[s] = q_hat
        self.qd_hat[s] = qd_hat
        self.kp[s] = kp
        self.kd[s] = kd
        self.ff[s] = ff

    def stand(self, leg_index: int):
        """Hold one leg in the App. D posture (foot at r = (0, H^) under its hip, at rest) with Table 4.3's
        stance gains: what the simulator commands a leg whose controller is lost."""
        q, _ = inverse((0.0, self.config.body_height), (0.0, 0.0), knee=self.knee)
        self.set_command(leg_index, q, (0.0, 0.0, 0.0), model.STANCE_KP, model.STANCE_KD)

    def push(self, force, duration: float):
        """External force (N, world frame) at the trunk's centre of mass for ``duration`` s (Sec 5.2.1)."""
        self._push_force = np.asarray(force, dtype=float)
        self._push_until = self.time + duration

    # ---------------------------------------------------------------- stepping
    def _place_block(self):
        """The single-leg step of Sec 5.5 appears just ahead of its leg's foot (terrain.py)."""
        t_at, leg, spec = self._block
        if self.block_x is not None or self.time < t_at:
            return
        foot = pb.getLinkState(self.robot, self.sensor_index[leg], physicsClientId=self.client)[0]
        self.block_x = foot[0] + spec["gap"]
        right_block(self.client, self.block_x, spec["length"], float(spec["height"]), self.config.friction)
        if self.config.contact_restitution > 0:
            self._ground_restitution()

    def step(self):
        """Advance one control period: Eq 4.12 at every physics step from the held command."""
        c = self.client
        if self._block is not None:
            self._place_block()
        lim = self.config.torque_limit
        for _ in range(self._substeps):
            js = pb.getJointStates(self.robot, self.joint_index, physicsClientId=c)
            q = np.array([s[0] for s in js])
            qd = np.array([s[1] for s in js])
            tau = self.kp * (self.q_hat - q) + self.kd * (self.qd_hat - qd) + self.ff   # Eq 4.12
            np.clip(tau, -lim, lim, out=tau)
            pb.setJointMotorControlArray(self.robot, self.joint_index, pb.TORQUE_CONTROL,
                                         forces=tau.tolist(), physicsClientId=c)
            if self.time < self._push_until - 1e-9:
                com, _ = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)
                pb.applyExternalForce(self.robot, -1, self._push_force.tolist(), com, pb.WORLD_FRAME,
                                      physicsClientId=c)
            pb.stepSimulation(physicsClientId=c)
            self.steps += 1
            self.effort = tau
        v = pb.getBaseVelocity(self.robot, physicsClientId=c)[0]
        self._acceleration = tuple((b - a) / self.config.control_period for a, b in zip(self._velocity, v))
        self._velocity = v

    def foot_forces(self) -> np.ndarray:
        """f_n per leg: the sum of the normal forces of the sensor sphere's contacts (App. E.2; Table 4.1's "normal
        reaction force measured by the foot force sensor"). Candidates of docs/deviations.md, not the thesis's
        definition: foot_force 'total', the magnitude of the total contact force (friction included); 'axis', that
        force along the sensor's own axis, as Webots' "force" TouchSensor reports it (|f| cos of the angle between
        f and the sensor's z-axis), the axis here along the foot segment (the sensor's frame is the foot's), not
        below 0."""
        contacts = [pb.getContactPoints(bodyA=self.robot, linkIndexA=s, physicsClientId=self.client)
                    for s in self.sensor_index]
        if self.config.foot_force == "normal":
            return np.array([sum(cp[9] for cp in cps) for cps in contacts])
        # the ground's force on each sphere (normal and both friction directions: PyBullet's are on body A)
        forces = [sum((cp[9] * np.array(cp[7]) + cp[10] * np.array(cp[11]) + cp[12] * np.array(cp[13])
                       for cp in cps), np.zeros(3)) for cps in contacts]
        if self.config.foot_force == "total":
            return np.array([np.linalg.norm(f) for f in forces])
        axes = [rotate(pb.getLinkState(self.robot, s, physicsClientId=self.client)[5], (0.0, 0.0, 1.0))
                for s in self.sensor_index]         # +z: from the foot's tip up the foot, toward the ankle
        return np.array([max(0.0, float(np.dot(f, z))) for f, z in zip(forces, axes)])

    def state(self) -> State:
        c = self.client
        js = pb.getJointStates(self.robot, self.joint_index, physicsClientId=c)
        pos, orn = pb.getBasePositionAndOrientation(self.robot, physicsClientId=c)
        lin, ang = pb.getBaseVelocity(self.robot, physicsClientId=c)
        return State(
            time_ns=self.time_ns,
            position=np.array([s[0] for s in js]),
            velocity=np.array([s[1] for s in js]),
            effort=self.effort.copy(),
            foot_force=self.foot_forces(),
            base_position=pos, base_orientation=orn,
            base_linear_velocity=lin, base_angular_velocity=ang,
            base_linear_acceleration=self._acceleration,
        )

    def close(self):
        if self.client is not None and pb.isConnected(self.client):
            pb.disconnect(self.client)
        self.client = None

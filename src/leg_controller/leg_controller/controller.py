"""One leg controller: oscillator + trajectories + IK + transitions + gains (thesis Sec 4.4).

Pure Python; the ROS node (leg_controller_node) only feeds it sensor values and
publishes what it returns. Start-up follows App. D.
"""
from __future__ import annotations

import math
from dataclasses import replace

from quadruped_description.interface import Output
from quadruped_description.kinematics import forward, inverse, reachable

from . import transitions
from .gains import stance_gains
from .oscillator import Oscillator, remap_phase
from .params import LegParams
from .stance import StanceTrajectory
from .swing import SwingTrajectory

class _Offset:
    """A swing trajectory started part-way, at phase phi0 (take-over)."""

    def __init__(self, traj, phi0: float):
        self.traj, self.phi0 = traj, phi0

    def sample(self, phi, phi_dot, dt):
        return self.traj.sample(phi - self.phi0, phi_dot, dt)


# parameters that act at once; the others (timing, geometry) take effect at the next transition
IMMEDIATE = {"chi", "kp_stance", "kd_stance", "kp_swing", "kd_swing", "c", "stance_exit", "phi_cnd"}


class LegController:
    def __init__(self, params: dict):
        p = LegParams.of(params)
        self.p = p
        self.leg = p.leg
        self._pending = None
        self._derive(p)
        # App. D: every foot at r = (0, H^), at rest; right legs swing with phi = 0 and a
        # first-swing omega_mod = omega^, left legs stand with phi = pi.
        right = self.leg[1] == "R"
        self.osc = Oscillator(p.T_sw, p.beta, stance=not right, phi=0.0 if right else math.pi)
        self.r_cmd, self.v_cmd = (0.0, p.H), (0.0, 0.0)
        self.startup_omega_mod = self.osc.omega_hat if right else 0.0
        self.f_n_lo = 0.0
        self.traj = self._swing() if right else self._stance(self.r_cmd)

    def _derive(self, p):
        self.r_aep = (p.L_str / 2.0, p.H - p.dy_aep)                  # Eq 4.5, 4.6
        self.kp_st, self.kd_st = stance_gains(p.kp_stance, p.kd_stance, p.c)
        self.kp_sw, self.kd_sw = p.kp_swing, p.kd_swing
        self.exit_rule = p.stance_exit

    def update(self, changes: dict):
        """Change parameters on the fly (ValueError if invalid, nothing changed then).

        Gains, chi, c and the stance-exit rule act at once; T_sw, beta, H, L_str,
        dy_aep and the trajectory shapes at the leg's next transition.
        """
        p = (self._pending or self.p).with_changes(changes)   # on top of a change still waiting for its transition
        self.p = replace(self.p, **{k: getattr(p, k) for k in IMMEDIATE})
        self._derive(self.p)
        if self.p != p:
            self._pending = p

    @property
    def params(self) -> dict:
        """Every parameter as it will be after the next transition (what a restart starts from)."""
        return (self._pending or self.p).as_dict()

    def _transition(self):
        if self._pending is not None:
            p, self._pending = self._pending, None
            self.p = p
            self._derive(p)
            self.osc.retime(p.T_sw, p.beta)

    def _swing(self):
        p = self.p
        return SwingTrajectory(self.r_cmd, self.v_cmd, self.r_aep, self.osc.phi_aep, p.a1, p.h_tc)

    def _stance(self, r_td):
        p = self.p
        return StanceTrajectory(r_td, self.osc.phi_aep, p.L_str, p.H, p.a_td, p.a_m, p.a_d, p.kappa,
                                after_pep=p.after_pep)

    def take_over(self, stance: bool, phi: float, q_cmd, qd_cmd, f_n_lo: float = 0.0, phi_aep: float = math.nan):
        """Continue a leg another controller was driving (bumpless swap).

        stance / phi: the old controller's last phase state; q_cmd / qd_cmd: its last joint
        command, from which the commanded foot position and velocity are recovered (FK).
        The trajectory resumes from there, over what is left of the current phase. phi_aep: where
        the old controller's swing ended (its phase state says); another split (a Tegotae
        controller's pi) is mapped by the fraction of the phase done.
        """
        p, osc = self.p, self.osc
        if math.isfinite(phi_aep):
            phi = remap_phase(stance, phi, phi_aep, osc.phi_aep)
        r = forward(q_cmd)
        eps = 1e-6
        r2 = forward([q + eps * qd for q, qd in zip(q_cmd, qd_cmd)])
        v = ((r2[0] - r[0]) / eps, (r2[1] - r[1]) / eps)
        self.r_cmd, self.v_cmd = r, v
        self.startup_omega_mod = 0.0
        self.f_n_lo = f_n_lo
        osc.stance = bool(stance)
        if osc.stance:
            osc.phi = min(max(phi, osc.phi_aep), 2 * math.pi)
            self.traj = StanceTrajectory(r, osc.phi_aep, p.L_str, p.H, p.a_td, p.a_m, p.a_d,
                                         p.kappa, phi_t0=osc.phi - osc.phi_aep, after_pep=p.after_pep)
        else:
            osc.phi = min(max(phi, 0.0), osc.phi_aep * (1 - 1e-6))
            # from the commanded point and velocity to the AEP over the rest of the swing; the toe
            # clearance is already in the current height, so no second bump (h_tc = 0)
            self.traj = _Offset(SwingTrajectory(r, v, self.r_aep, osc.phi_aep - osc.phi, p.a1, 0.0), osc.phi)

    def _stance_exit(self, f_n: float, chi: float) -> bool:
        if self.exit_rule == "phase":
            return transitions.phase_exit(self.osc.phi, self.p.phi_cnd)
        return transitions.load_exit(f_n, self.osc.phi, self.osc.phi_aep, chi)

    def step(self, dt: float, theta, f_n: float, omega_mod: float = 0.0, chi_mod: float = 0.0) -> Output:
        """One control period: transitions from the sensors, then the next setpoint.

        theta: this leg's measured joint angles (hip, knee, ankle); f_n: its foot force.
        """
        osc = self.osc
        chi = self.p.chi + chi_mod
        td = lo = False
        if not osc.stance and transitions.touchdown(f_n, osc.phi, osc.phi_aep):
            r_td = forward(theta)              # r_TD measured from the joint angles (docs/thesis.md, choices)
            self._transition()
            osc.start_stance()
            self.traj = self._stance(r_td)
            self.startup_omega_mod = 0.0
            td = True
        elif osc.stance and self._stance_exit(f_n, chi):
            self._transition()
            osc.start_swing()                  # r_LO, v_LO: the command at lift-off (docs/thesis.md, choices)
            self.traj = self._swing()
            self.f_n_lo = f_n
            lo = True
        if osc.stance:
            osc.advance(dt)
            r, v = self.traj.sample(osc.phi, osc.omega, dt)
            kp, kd = self.kp_st, self.kd_st
        else:
            phi_dot = osc.advance(dt, omega_mod + self.startup_omega_mod)
            r, v = self.traj.sample(osc.phi, phi_dot, dt)
            kp, kd = self.kp_sw, self.kd_sw
        self.r_cmd, self.v_cmd = r, v
        q, qd = inverse(reachable(r), v, knee=self.p.knee)
        return Output(q, qd, kp, kd, osc.stance, osc.phi, osc.omega, chi, td, lo, self.f_n_lo, f_n,
                      self.p.chi, osc.omega_hat, osc.phi_aep)

"""One Tegotae leg controller (pure Python): the phase rule, the foot target, the thesis's IK and PD command.

It has the thesis controller's interface (leg_controller.controller.LegController: ``step``, ``update``,
``params``, ``take_over``, the same ``Output``), so the node, the in-process runner, the recorder and the
gait metrics take it unchanged. Phase convention for the outputs: phi in [0, 2 pi), swing on [0, pi),
stance on [pi, 2 pi), so ``phi_aep`` = pi (the thesis's swing/stance split at phi_AEP, with beta^ = 0.5);
``stance`` is the stance half; touchdown / liftoff mark the period the phase crosses pi / 2 pi.
"""
from __future__ import annotations

import math

from quadruped_description.kinematics import forward, inverse

from quadruped_description.interface import Output
from quadruped_description.kinematics import reachable
from leg_controller.oscillator import remap_phase

from . import phase
from .params import TegotaeParams
from .target import foot_target


def phase_from(stance: bool, phi: float, phi_aep: float) -> float:
    """The Tegotae phase equivalent to another controller's (stance, phi, phi_AEP): the same phase, and the
    same fraction of it done (swing [0, phi_AEP) -> [0, pi), stance [phi_AEP, 2 pi) -> [pi, 2 pi))."""
    return remap_phase(stance, phi, phi_aep, math.pi)


class TegotaeController:
    def __init__(self, params: dict):
        self._set(TegotaeParams.of(params))
        self.leg = self.p.leg
        # App. D's start, as the thesis controller: right legs begin their swing, left legs their stance
        self.phi = 0.0 if self.leg[1] == "R" else math.pi
        self.f_n_lo = 0.0
        self._blend = None        # after a take-over: (foot offset from the Tegotae target, seconds left, total)

    def update(self, changes: dict):
        """Change parameters on the fly (ValueError if invalid, nothing changed then); all act at once."""
        self._set(self.p.with_changes(changes))

    def _set(self, p: TegotaeParams):
        self.p = p
        self._gains = {True: (p.kp_stance, p.kd_stance), False: (p.kp_swing, p.kd_swing)}   # per half of the cycle

    @property
    def params(self) -> dict:
        return self.p.as_dict()

    def take_over(self, stance: bool, phi: float, q_cmd, qd_cmd, f_n_lo: float = 0.0, phi_aep: float = math.pi):
        """Continue a leg another controller was driving: its phase mapped by ``phase_from``, and the foot
        target moved from its last command (FK of q_cmd) to the Tegotae target over ``take_over_blend`` s."""
        self.phi = phase_from(stance, phi, phi_aep if math.isfinite(phi_aep) else math.pi)
        self.f_n_lo = f_n_lo
        r0 = forward(q_cmd)
        r_t, _ = self._target(0.0)
        total = self.p.take_over_blend
        self._blend = ((r0[0] - r_t[0], r0[1] - r_t[1]), total, total) if total > 0 else None

    def _target(self, phi_dot):
        p = self.p
        return foot_target(self.phi, phi_dot, p.L_str, p.H, p.h_sw, p.h_st)

    def step(self, dt: float, theta, f_n: float, omega_mod: float = 0.0, chi_mod: float = 0.0) -> Output:
        """One control period: the phase advanced by the Tegotae rule from this period's foot force, then the
        foot target, the IK and the gains of the half of the cycle the phase is in. ``chi_mod`` is unused."""
        p = self.p
        was_stance = phase.is_stance(self.phi)
        rate = phase.phase_rate(p.omega + omega_mod, p.sigma, f_n, self.phi)
        self.phi = phase.advance(self.phi, rate, dt)
        stance = phase.is_stance(self.phi)
        td, lo = stance and not was_stance, was_stance and not stance
        if lo:
            self.f_n_lo = f_n
        r, v = self._target(rate)
        if self._blend is not None:          # the offset shrinks linearly to zero over the blend
            (ox, oy), left, total = self._blend
            r = (r[0] + left / total * ox, r[1] + left / total * oy)
            v = (v[0] - ox / total, v[1] - oy / total)
            self._blend = ((ox, oy), left - dt, total) if left - dt > 0 else None
        q, qd = inverse(reachable(r), v)
        kp, kd = self._gains[stance]
        return Output(q, qd, kp, kd, stance, self.phi, rate, 0.0, td, lo, self.f_n_lo, f_n,
                      0.0, p.omega, math.pi)

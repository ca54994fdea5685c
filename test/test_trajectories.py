"""Swing (App. C.1) and stance (App. C.2) trajectories: boundary conditions and consistency."""
import math

import numpy as np
import pytest

from leg_controller.oscillator import nominal_omega, phi_aep
from leg_controller.stance import StanceTrajectory
from leg_controller.swing import SwingTrajectory

T_SW, BETA, L, H = 0.15, 0.75, 0.10, 0.18
OMEGA, PHI_AEP = nominal_omega(T_SW, BETA), phi_aep(BETA)
DT = 1e-5


def run_swing(r_lo, v_lo, r_aep):
    tr = SwingTrajectory(r_lo, v_lo, r_aep, PHI_AEP)
    phi, out = 0.0, []
    while True:
        r, v = tr.sample(phi, OMEGA, DT)
        out.append((phi, r, v))
        if phi >= PHI_AEP:
            break
        phi = min(phi + OMEGA * DT, PHI_AEP)
    return out


def test_swing_boundary_conditions_c1():
    r_lo, v_lo, r_aep = (-0.05, 0.18), (-0.44, 0.05), (0.05, 0.17)
    out = run_swing(r_lo, v_lo, r_aep)
    (_, r0, v0), (_, r1, v1) = out[0], out[-1]
    assert r0 == pytest.approx(r_lo, abs=1e-12)
    assert v0 == pytest.approx(v_lo, abs=1e-12)              # continuous velocity at lift-off
    assert r1 == pytest.approx(r_aep, abs=1e-5)              # reaches the AEP (integration error of p only)
    assert v1 == pytest.approx((0.0, 0.0), abs=1e-12)        # v^_AEP = 0


def test_swing_velocity_is_the_derivative_of_the_position():
    out = run_swing((-0.05, 0.18), (-0.44, 0.05), (0.05, 0.17))
    r = np.array([o[1] for o in out])
    v = np.array([o[2] for o in out])
    num = np.gradient(r, DT, axis=0)
    assert np.max(np.abs(num[5:-5] - v[5:-5])) < 1e-2 * np.max(np.abs(v))


def test_swing_lifts_the_foot_by_the_toe_clearance():
    out = run_swing((0.0, 0.18), (0.0, 0.0), (0.0, 0.18))
    ys = [o[1][1] for o in out]
    assert min(ys) == pytest.approx(0.18 - 0.02, abs=1e-9)   # h_tc = 2 cm at mid-swing (y points down)


def run_stance(r_td, extra=0.0, after_pep="continue"):
    tr = StanceTrajectory(r_td, PHI_AEP, L, H, after_pep=after_pep)
    phi, out = PHI_AEP, []
    end = 2 * math.pi
    while phi < end + extra:
        r, v = tr.sample(min(phi, end), OMEGA, DT)
        out.append((phi, r, v))
        phi += OMEGA * DT
    return tr, out


def test_stance_boundary_conditions_c22():
    tr, out = run_stance((0.05, 0.17))
    (_, r0, v0), (_, r1, v1) = out[0], out[-1]
    assert r0 == pytest.approx((0.05, 0.17))
    assert v0 == pytest.approx((0.0, 0.0), abs=1e-12)                     # v_TD = 0
    assert r1[1] == pytest.approx(H, abs=1e-5)                            # recovers H^ (C.31-C.34)
    assert v1[1] == pytest.approx(0.0, abs=2e-3)                          # nu_y decays to kappa b_y
    v_pep = -L * (1 - BETA) / (BETA * T_SW)                               # Eq 4.11 / C.23
    assert v1[0] == pytest.approx(v_pep)
    # r_PEP,x = r_TD,x - L^ less the ramp-up of the first a_td of the phase (C.29)
    assert r1[0] == pytest.approx(0.05 - L + 0.5 * tr.b_x * tr.phi_td, abs=1e-4)


def test_stance_foot_passes_under_the_hip_at_phi_n():
    tr, out = run_stance((0.05, 0.17))
    phi_t = np.array([o[0] for o in out]) - PHI_AEP
    x = np.array([o[1][0] for o in out])
    crossing = phi_t[np.argmax(x <= 0)]
    phi_n = tr.phi_m / 0.2                                                # C.25: phi_m = a_m phi_n
    assert crossing == pytest.approx(phi_n, rel=1e-3)


def test_stance_keeps_moving_back_while_phase_is_held():
    _, out = run_stance((0.05, 0.17), extra=0.5)
    _, r_a, v_a = out[-2]
    _, r_b, _ = out[-1]
    assert v_a[0] < 0 and r_b[0] < r_a[0] and v_a[1] == 0.0           # docs/thesis.md errata for C.30


def test_stance_holds_at_the_pep_while_phase_is_held_when_asked():
    """after_pep 'hold' (Eq 4.8's r_st(2 pi) = r^_PEP): the foot stops where the phase ran out; the way there
    is the same as 'continue'."""
    _, held = run_stance((0.05, 0.17), extra=0.5, after_pep="hold")
    _, moving = run_stance((0.05, 0.17), extra=0.5)
    end = next(i for i, o in enumerate(held) if o[0] >= 2 * math.pi)
    assert [o[1] for o in held[:end]] == [o[1] for o in moving[:end]]
    assert held[-1][1] == pytest.approx(held[end][1], abs=1e-12) and held[-1][2] == (0.0, 0.0)
    assert moving[-1][1][0] < held[-1][1][0] - 0.01
    with pytest.raises(ValueError, match="after_pep 'stop'"):
        StanceTrajectory((0.05, 0.17), PHI_AEP, L, H, after_pep="stop")

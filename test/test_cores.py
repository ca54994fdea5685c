"""Pure cores without tests of their own elsewhere: ascending coordination (Eq 5.2-5.4),
the lateral push (Sec 5.2.1) and the terrain (Sec 5.5)."""
import math
from types import SimpleNamespace

import pytest

from coordination.ascending import AscendingCoordination
from perturbation.push import LateralPush
from quadruped_sim import terrain


def _state(phi=0.0, liftoff=False, touchdown=False, f_n_lo=0.0, chi_hat=10.0, omega_hat=10.0, phi_aep=math.pi / 2):
    return SimpleNamespace(stance=False, phi=phi, liftoff=liftoff, touchdown=touchdown, f_n_lo=f_n_lo,
                           chi_hat=chi_hat, omega_hat=omega_hat, phi_aep=phi_aep)


def test_chi_mod_rises_linearly_over_the_hind_legs_swing_window():
    c = AscendingCoordination(chi_ampl=15.0)
    aep = math.pi / 2                                  # beta^ = 0.75
    assert c.chi_mod(0.5 * aep, aep) == 0.0            # before Phi_s = 0.55 phi^_AEP
    assert c.chi_mod(0.55 * aep, aep) == 0.0
    assert c.chi_mod(0.775 * aep, aep) == pytest.approx(7.5)   # halfway: chi_ampl / 2 (Eq 5.3)
    assert c.chi_mod(aep, aep) == pytest.approx(15.0)  # Phi_e
    assert c.chi_mod(1.01 * aep, aep) == 0.0


def test_omega_mod_is_set_at_foreleg_liftoff_from_the_load_and_cleared_at_touchdown():
    c = AscendingCoordination(chi_ampl=15.0, lam=1.0)
    legs = {leg: _state() for leg in ("HL", "HR", "FR")}
    out = c.update({**legs, "FL": _state(liftoff=True, f_n_lo=16.0, chi_hat=10.0, omega_hat=20.0)})
    assert out["FL"][0] == pytest.approx((16.0 - 10.0) / 15.0 * 20.0)     # Eq 5.4
    assert out["HL"] == (0.0, 0.0) and out["FR"] == (0.0, 0.0)
    assert c.update({**legs, "FL": _state()})["FL"][0] == pytest.approx(8.0)   # held through the swing
    assert c.update({**legs, "FL": _state(touchdown=True)})["FL"][0] == 0.0


def test_eq_5_4_uses_the_forelegs_current_chi_hat():
    """A live change of chi^ on the foreleg reaches Eq 5.4 through its phase state."""
    c = AscendingCoordination()
    legs = {leg: _state() for leg in ("HL", "HR", "FR")}
    a = c.update({**legs, "FL": _state(liftoff=True, f_n_lo=16.0, chi_hat=10.0)})["FL"][0]
    b = c.update({**legs, "FL": _state(liftoff=True, f_n_lo=16.0, chi_hat=14.0)})["FL"][0]
    assert a == pytest.approx(6 / 15 * 10.0) and b == pytest.approx(2 / 15 * 10.0)


def test_push_is_due_once_at_the_chosen_swing_onset_after_steady_state():
    p = LateralPush("HL", force=5.0, duration=0.1, after=5.0, cycle=2)
    assert not p.due(4.0, True)                       # before `after`
    assert not p.due(5.1, False)                      # not a swing onset
    assert not p.due(5.2, True)                       # first onset after 5 s
    assert p.due(5.6, True) and p.applied_at == 5.6   # the second
    assert not p.due(6.0, True)                       # only once
    assert p.vector == (0.0, 5.0, 0.0)


@pytest.mark.parametrize("kw", [{"leg": "XX"}, {"duration": 0.0}, {"cycle": 0}])
def test_push_refuses_bad_settings(kw):
    with pytest.raises(ValueError):
        LateralPush(**kw)


def test_terrain_validation_completes_defaults_and_names_bad_keys():
    assert terrain.validate({"type": "hind_step", "height": 0.01})["gap"] == 0.02
    with pytest.raises(ValueError, match="hieght"):
        terrain.validate({"type": "hind_step", "hieght": 0.01})
    with pytest.raises(ValueError, match="not one of"):
        terrain.validate({"type": "stairs"})
    with pytest.raises(ValueError, match="height"):
        terrain.validate({"type": "fore_step", "height": 0.5})
    with pytest.raises(ValueError, match="angle_deg"):
        terrain.validate({"type": "slope", "angle_deg": 45})


def test_slope_height_rises_beyond_its_start():
    t = terrain.Terrain(terrain.validate({"type": "slope", "angle_deg": 10.0}))
    x0 = t.spec["start_x"]
    assert t.height_at(x0 - 0.1) == 0.0
    assert t.height_at(x0 + 1.0) == pytest.approx(math.tan(math.radians(10.0)))
    assert terrain.Terrain({"type": "flat"}).height_at(3.0) == 0.0

"""nfc.plant.atmosphere: q_bar = rho V^2 / 2 with the standard atmosphere's density,
against the tabulated U.S. Standard Atmosphere 1976 and JSBSim's own q_bar."""
from __future__ import annotations

import pytest

from nfc.plant.atmosphere import dynamic_pressure_pa
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim

# U.S. Standard Atmosphere 1976, density [kg/m^3] at geometric altitude [m]
TABLE = [(0.0, 1.2250), (1000.0, 1.1117), (5000.0, 0.73643), (11000.0, 0.36480),
         (15000.0, 0.19476)]


@pytest.mark.parametrize("alt_m,rho", TABLE)
def test_density_of_the_standard_atmosphere(alt_m, rho):
    assert dynamic_pressure_pa(1.0, alt_m) * 2.0 == pytest.approx(rho, rel=1e-4)


def test_qbar_is_half_rho_v_squared():
    assert dynamic_pressure_pa(100.0, 0.0) == pytest.approx(0.5 * 1.225 * 100.0**2, rel=1e-12)


@pytest.mark.parametrize("vt_mps,alt_m", [(70.0, 1000.0), (130.0, 1500.0), (200.0, 5000.0)])
def test_qbar_matches_jsbsim(vt_mps, alt_m):
    sim = Simulation("f16_tp1538")
    trim(sim, vt_mps, alt_m)
    jsbsim_pa = sim.fdm["aero/qbar-psf"] * 47.88025898
    assert dynamic_pressure_pa(vt_mps, alt_m) == pytest.approx(jsbsim_pa, rel=2e-3)

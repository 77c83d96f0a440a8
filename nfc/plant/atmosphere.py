"""The dynamic pressure in the standard atmosphere (ISO 2533 / US 1976).

Troposphere (geopotential H < 11 km): T = T_0 - L H, rho = rho_0 (T / T_0)^(g_0 / (R L) - 1);
above it, the isothermal layer rho = rho_11 exp(-g_0 (H - 11 km) / (R T_11)),
valid to 20 km.  q_bar = rho V_t^2 / 2.  Plain arithmetic on floats, so the
controller compiles it (numba) and calls it every frame without allocating.
"""
from __future__ import annotations

import math

RHO0_KGPM3 = 1.225
T0_K = 288.15
LAPSE_KPM = 0.0065
G0_MPS2 = 9.80665
R_JPKGK = 287.05287
TROPOPAUSE_M = 11_000.0
EARTH_RADIUS_M = 6_356_766.0
_EXPONENT = G0_MPS2 / (R_JPKGK * LAPSE_KPM) - 1.0  # 4.2559 ...
_T11_K = T0_K - LAPSE_KPM * TROPOPAUSE_M
_RHO11_KGPM3 = RHO0_KGPM3 * (_T11_K / T0_K) ** _EXPONENT


def dynamic_pressure_pa(vt_mps: float, alt_m: float) -> float:
    """q_bar = rho(h) V_t^2 / 2 [Pa], rho of the standard atmosphere at geometric
    altitude ``alt_m`` (geopotential H = r_0 h / (r_0 + h))."""
    h = EARTH_RADIUS_M * alt_m / (EARTH_RADIUS_M + alt_m)
    if h < TROPOPAUSE_M:
        rho = RHO0_KGPM3 * ((T0_K - LAPSE_KPM * h) / T0_K) ** _EXPONENT
    else:
        rho = _RHO11_KGPM3 * math.exp(-G0_MPS2 * (h - TROPOPAUSE_M) / (R_JPKGK * _T11_K))
    return 0.5 * rho * vt_mps * vt_mps

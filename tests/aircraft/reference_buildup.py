"""Independent reference implementation of the NASA TP-1538 F-16 coefficient build-up.

Everything here is written from the model specification,
``/work/shared/nasa_tp1538/README.md`` (called "the README" below), and from the raw
wind-tunnel tables in ``aircraft/f16_tp1538/data``.  Nothing is taken from the
generator (``scripts/generate_f16_tp1538.py``) or from the generated JSBSim XML, so
that the tests comparing the JSBSim model against this module are a genuine
cross-check.

Conventions (README, "Total coefficients"):

* angles (alpha, beta, surface and flap deflections) in degrees,
* body rates p, q, r in rad/s, true airspeed V_t in ft/s,
* body axes: X forward, Y right, Z down (so C_Z,t < 0 in normal flight),
* moments about x_cg,ref = 0.35 cbar unless a different ``x_cg`` is given; the
  README's C_m,t and C_n,t formulas include the transfer terms
  C_Z,t*(x_ref - x_cg) and -C_Y,t*(x_ref - x_cg)*cbar/b.

Table layout (README, top): each ``.dat`` file is a whitespace-separated list with
alpha varying fastest, then beta, then elevator: value ``[k_dh][j_beta][i_alpha]``
is at flat index ``i + n_alpha*(j + n_beta*k)``.  All tables clamp at their edges
(no extrapolation), which is implemented by clipping every input to its breakpoint
range before a multilinear ``scipy.interpolate.RegularGridInterpolator`` lookup.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from pathlib import Path

import numpy as np
from scipy.interpolate import RegularGridInterpolator

#: ``aircraft/f16_tp1538/data`` of this repository (derived from this file's location).
DATA_DIR = Path(__file__).resolve().parents[2] / "aircraft" / "f16_tp1538" / "data"

# README, "Airframe"
S_FT2 = 300.0
B_FT = 30.0
CBAR_FT = 11.32
X_CG_REF = 0.35
WEIGHT_LBF = 20500.0
MASS_SLUG_README = 637.2
IXX, IYY, IZZ, IXZ = 9496.0, 55814.0, 63100.0, 982.0
H_ENGINE = 160.0  # slug ft^2/s along body X

# README, "Control actuators" and "Leading-edge flap"
ELEVATOR_LIMIT_DEG = 25.0
AILERON_LIMIT_DEG = 20.0
RUDDER_LIMIT_DEG = 30.0
ACTUATOR_BANDWIDTH_RADPS = 20.2
ELEVATOR_RATE_DPS = 60.0
AILERON_RATE_DPS = 80.0
RUDDER_RATE_DPS = 120.0
LEF_MAX_DEG = 25.0
LEF_RATE_DPS = 25.0

#: README "Tables": symbol -> (file stem, axes).  Axis names are breakpoint files.
TABLE_FILES: dict[str, tuple[str, tuple[str, ...]]] = {
    # basic tables
    "Cx": ("CX0120_ALPHA1_BETA1_DH1_201", ("ALPHA1", "BETA1", "DH1")),
    "Cz": ("CZ0120_ALPHA1_BETA1_DH1_301", ("ALPHA1", "BETA1", "DH1")),
    "Cm": ("CM0120_ALPHA1_BETA1_DH1_101", ("ALPHA1", "BETA1", "DH1")),
    "Cy": ("CY0320_ALPHA1_BETA1_401", ("ALPHA1", "BETA1")),
    "Cn": ("CN0120_ALPHA1_BETA1_DH2_501", ("ALPHA1", "BETA1", "DH2")),
    "Cl": ("CL0120_ALPHA1_BETA1_DH2_601", ("ALPHA1", "BETA1", "DH2")),
    # totals with the LEF at 25 deg
    "Cx_lef": ("CX0820_ALPHA2_BETA1_202", ("ALPHA2", "BETA1")),
    "Cz_lef": ("CZ0820_ALPHA2_BETA1_302", ("ALPHA2", "BETA1")),
    "Cm_lef": ("CM0820_ALPHA2_BETA1_102", ("ALPHA2", "BETA1")),
    "Cy_lef": ("CY0820_ALPHA2_BETA1_402", ("ALPHA2", "BETA1")),
    "Cn_lef": ("CN0820_ALPHA2_BETA1_502", ("ALPHA2", "BETA1")),
    "Cl_lef": ("CL0820_ALPHA2_BETA1_602", ("ALPHA2", "BETA1")),
    # damping derivatives
    "Cxq": ("CX1120_ALPHA1_204", ("ALPHA1",)),
    "Czq": ("CZ1120_ALPHA1_304", ("ALPHA1",)),
    "Cmq": ("CM1120_ALPHA1_104", ("ALPHA1",)),
    "Cyp": ("CY1220_ALPHA1_408", ("ALPHA1",)),
    "Cyr": ("CY1320_ALPHA1_406", ("ALPHA1",)),
    "Clp": ("CL1220_ALPHA1_608", ("ALPHA1",)),
    "Clr": ("CL1320_ALPHA1_606", ("ALPHA1",)),
    "Cnp": ("CN1220_ALPHA1_508", ("ALPHA1",)),
    "Cnr": ("CN1320_ALPHA1_506", ("ALPHA1",)),
    # LEF increments of the damping derivatives
    "dCxq_lef": ("CX1420_ALPHA2_205", ("ALPHA2",)),
    "dCzq_lef": ("CZ1420_ALPHA2_305", ("ALPHA2",)),
    "dCmq_lef": ("CM1420_ALPHA2_105", ("ALPHA2",)),
    "dCyp_lef": ("CY1520_ALPHA2_409", ("ALPHA2",)),
    "dCyr_lef": ("CY1620_ALPHA2_407", ("ALPHA2",)),
    "dClp_lef": ("CL1520_ALPHA2_609", ("ALPHA2",)),
    "dClr_lef": ("CL1620_ALPHA2_607", ("ALPHA2",)),
    "dCnp_lef": ("CN1520_ALPHA2_509", ("ALPHA2",)),
    "dCnr_lef": ("CN1620_ALPHA2_507", ("ALPHA2",)),
    # totals with 20 deg aileron (clean and with LEF), 30 deg rudder
    "Cy_a20": ("CY0620_ALPHA1_BETA1_403", ("ALPHA1", "BETA1")),
    "Cn_a20": ("CN0620_ALPHA1_BETA1_504", ("ALPHA1", "BETA1")),
    "Cl_a20": ("CL0620_ALPHA1_BETA1_604", ("ALPHA1", "BETA1")),
    "Cy_a20_lef": ("CY0920_ALPHA2_BETA1_404", ("ALPHA2", "BETA1")),
    "Cn_a20_lef": ("CN0920_ALPHA2_BETA1_505", ("ALPHA2", "BETA1")),
    "Cl_a20_lef": ("CL0920_ALPHA2_BETA1_605", ("ALPHA2", "BETA1")),
    "Cy_r30": ("CY0720_ALPHA1_BETA1_405", ("ALPHA1", "BETA1")),
    "Cn_r30": ("CN0720_ALPHA1_BETA1_503", ("ALPHA1", "BETA1")),
    "Cl_r30": ("CL0720_ALPHA1_BETA1_603", ("ALPHA1", "BETA1")),
    # extra increments (Brett)
    "dCnbeta": ("CN9999_ALPHA1_brett", ("ALPHA1",)),
    "dClbeta": ("CL9999_ALPHA1_brett", ("ALPHA1",)),
    "dCm": ("CM9999_ALPHA1_brett", ("ALPHA1",)),
    "eta_dh": ("ETA_DH1_brett", ("DH1",)),
}

BREAKPOINT_NAMES = ("ALPHA1", "ALPHA2", "BETA1", "DH1", "DH2")


def read_dat(stem: str) -> np.ndarray:
    """Read a whitespace-separated ``.dat`` file of ``DATA_DIR`` as a flat float array."""
    text = (DATA_DIR / f"{stem}.dat").read_text()
    return np.array([float(tok) for tok in text.split()], dtype=float)


@lru_cache(maxsize=None)
def breakpoints(name: str) -> np.ndarray:
    """Breakpoint vector ``ALPHA1``, ``ALPHA2``, ``BETA1``, ``DH1`` or ``DH2`` (deg)."""
    return read_dat(name)


@lru_cache(maxsize=None)
def raw_table(symbol: str) -> np.ndarray:
    """Table ``symbol`` as an array indexed ``[i_alpha, j_beta, k_dh]`` (only the axes it has).

    The file holds ``[k_dh][j_beta][i_alpha]`` at flat index ``i + n_alpha*(j + n_beta*k)``
    (README), i.e. C order with shape ``(n_dh, n_beta, n_alpha)``; the result is the
    transpose of that, so that the axis order matches ``TABLE_FILES[symbol][1]``.
    """
    stem, axes = TABLE_FILES[symbol]
    flat = read_dat(stem)
    shape = tuple(len(breakpoints(a)) for a in axes)
    if flat.size != int(np.prod(shape)):
        raise ValueError(f"{stem}: {flat.size} values, expected {shape}")
    return flat.reshape(shape[::-1]).transpose()


class ClampedTable:
    """Multilinear interpolation over a regular grid, inputs clipped to the grid (README: tables clamp)."""

    def __init__(self, axes: tuple[np.ndarray, ...], values: np.ndarray):
        self.axes = tuple(np.asarray(a, float) for a in axes)
        self.values = np.asarray(values, float)
        self._rgi = RegularGridInterpolator(self.axes, self.values, method="linear")

    def __call__(self, *coords):
        coords = np.broadcast_arrays(*[np.asarray(c, float) for c in coords])
        shape = coords[0].shape
        pts = np.stack(
            [np.clip(c.ravel(), a[0], a[-1]) for c, a in zip(coords, self.axes)], axis=-1
        )
        out = self._rgi(pts).reshape(shape)
        return out if shape else float(out)


@lru_cache(maxsize=None)
def table(symbol: str) -> ClampedTable:
    """Clamped multilinear interpolant of table ``symbol`` (arguments in the order of its axes)."""
    _, axes = TABLE_FILES[symbol]
    return ClampedTable(tuple(breakpoints(a) for a in axes), raw_table(symbol))


def T(symbol: str, *coords):
    """Shorthand: evaluate table ``symbol`` at ``coords``."""
    return table(symbol)(*coords)


@dataclass
class Coefficients:
    """The six total coefficients (body axes) plus the table increments used to build them."""

    Cx: np.ndarray
    Cy: np.ndarray
    Cz: np.ndarray
    Cl: np.ndarray
    Cm: np.ndarray
    Cn: np.ndarray
    parts: dict

    def as_dict(self) -> dict:
        return {"Cx": self.Cx, "Cy": self.Cy, "Cz": self.Cz, "Cl": self.Cl, "Cm": self.Cm, "Cn": self.Cn}


def total_coefficients(alpha, beta, dh, da, dr, lef, p, q, r, vt_ft_s, x_cg=X_CG_REF) -> Coefficients:
    """README "Total coefficients", verbatim.

    Parameters are surface positions (deg) as seen by the tables, LEF position (deg),
    body rates (rad/s), true airspeed (ft/s) and the CG as a fraction of cbar.  With
    ``x_cg = 0.35`` (the default, x_cg,ref) C_m,t and C_n,t are about the reference;
    otherwise they include the README's transfer terms, i.e. they are about the CG.

    * alpha_l = min(alpha, 45), d_lef = 1 - lef/25, d_a = da/20, d_r = dr/30,
      k_c = cbar/(2 V_t), k_b = b/(2 V_t)
    * dC*_lef = C*_lef(alpha_l, beta) - C*(alpha_l, beta, dh=0)
    * dC*_a20 = C*_a20(alpha, beta) - C*(alpha, beta, 0)
    * dC*_a20_lef = C*_a20_lef(alpha_l, beta) - C*_lef(alpha_l, beta) - dC*_a20
    * dC*_r30 = C*_r30(alpha, beta) - C*(alpha, beta, 0)
    """
    alpha, beta, dh, da, dr, lef, p, q, r, vt = np.broadcast_arrays(
        *[np.asarray(v, float) for v in (alpha, beta, dh, da, dr, lef, p, q, r, vt_ft_s)]
    )
    alpha_l = np.minimum(alpha, 45.0)
    d_lef = 1.0 - lef / 25.0
    d_a = da / 20.0
    d_r = dr / 30.0
    k_c = CBAR_FT / (2.0 * vt)
    k_b = B_FT / (2.0 * vt)
    zero = np.zeros_like(alpha)

    # basic tables
    Cx = T("Cx", alpha, beta, dh)
    Cz = T("Cz", alpha, beta, dh)
    Cm = T("Cm", alpha, beta, dh)
    Cy = T("Cy", alpha, beta)
    Cn = T("Cn", alpha, beta, dh)
    Cl = T("Cl", alpha, beta, dh)

    # LEF increments: C*_lef(alpha_l, beta) - C*(alpha_l, beta, 0)
    dCx_lef = T("Cx_lef", alpha_l, beta) - T("Cx", alpha_l, beta, zero)
    dCz_lef = T("Cz_lef", alpha_l, beta) - T("Cz", alpha_l, beta, zero)
    dCm_lef = T("Cm_lef", alpha_l, beta) - T("Cm", alpha_l, beta, zero)
    dCy_lef = T("Cy_lef", alpha_l, beta) - T("Cy", alpha_l, beta)
    dCn_lef = T("Cn_lef", alpha_l, beta) - T("Cn", alpha_l, beta, zero)
    dCl_lef = T("Cl_lef", alpha_l, beta) - T("Cl", alpha_l, beta, zero)

    # aileron increments
    dCy_a20 = T("Cy_a20", alpha, beta) - T("Cy", alpha, beta)
    dCn_a20 = T("Cn_a20", alpha, beta) - T("Cn", alpha, beta, zero)
    dCl_a20 = T("Cl_a20", alpha, beta) - T("Cl", alpha, beta, zero)
    dCy_a20_lef = T("Cy_a20_lef", alpha_l, beta) - T("Cy_lef", alpha_l, beta) - dCy_a20
    dCn_a20_lef = T("Cn_a20_lef", alpha_l, beta) - T("Cn_lef", alpha_l, beta) - dCn_a20
    dCl_a20_lef = T("Cl_a20_lef", alpha_l, beta) - T("Cl_lef", alpha_l, beta) - dCl_a20

    # rudder increments
    dCy_r30 = T("Cy_r30", alpha, beta) - T("Cy", alpha, beta)
    dCn_r30 = T("Cn_r30", alpha, beta) - T("Cn", alpha, beta, zero)
    dCl_r30 = T("Cl_r30", alpha, beta) - T("Cl", alpha, beta, zero)

    # damping with LEF increments
    def damp(name):
        return T(name, alpha) + T("d" + name + "_lef", alpha_l) * d_lef

    Cxq, Czq, Cmq = damp("Cxq"), damp("Czq"), damp("Cmq")
    Cyp, Cyr = damp("Cyp"), damp("Cyr")
    Clp, Clr = damp("Clp"), damp("Clr")
    Cnp, Cnr = damp("Cnp"), damp("Cnr")

    dx = X_CG_REF - np.asarray(x_cg, float)

    C_X = Cx + dCx_lef * d_lef + k_c * Cxq * q
    C_Z = Cz + dCz_lef * d_lef + k_c * Czq * q
    C_m = (
        Cm * T("eta_dh", dh)
        + C_Z * dx
        + dCm_lef * d_lef
        + k_c * Cmq * q
        + T("dCm", alpha)
    )
    C_Y = (
        Cy
        + dCy_lef * d_lef
        + (dCy_a20 + dCy_a20_lef * d_lef) * d_a
        + dCy_r30 * d_r
        + k_b * (Cyr * r + Cyp * p)
    )
    C_n = (
        Cn
        + dCn_lef * d_lef
        - C_Y * dx * CBAR_FT / B_FT
        + (dCn_a20 + dCn_a20_lef * d_lef) * d_a
        + dCn_r30 * d_r
        + k_b * (Cnr * r + Cnp * p)
        + T("dCnbeta", alpha) * beta
    )
    C_l = (
        Cl
        + dCl_lef * d_lef
        + (dCl_a20 + dCl_a20_lef * d_lef) * d_a
        + dCl_r30 * d_r
        + k_b * (Clr * r + Clp * p)
        + T("dClbeta", alpha) * beta
    )
    parts = dict(
        dCx_lef=dCx_lef, dCz_lef=dCz_lef, dCm_lef=dCm_lef, dCy_lef=dCy_lef, dCn_lef=dCn_lef,
        dCl_lef=dCl_lef, dCy_a20=dCy_a20, dCn_a20=dCn_a20, dCl_a20=dCl_a20,
        dCy_a20_lef=dCy_a20_lef, dCn_a20_lef=dCn_a20_lef, dCl_a20_lef=dCl_a20_lef,
        dCy_r30=dCy_r30, dCn_r30=dCn_r30, dCl_r30=dCl_r30,
    )
    return Coefficients(Cx=C_X, Cy=C_Y, Cz=C_Z, Cl=C_l, Cm=C_m, Cn=C_n, parts=parts)


def coefficients_about_reference(alpha, beta, dh, da, dr, lef, p, q, r, vt_ft_s) -> Coefficients:
    """Totals about x_cg,ref = 0.35 cbar (the README formulas with x_cg = x_cg,ref)."""
    return total_coefficients(alpha, beta, dh, da, dr, lef, p, q, r, vt_ft_s, x_cg=X_CG_REF)


def transfer_to_cg(coeffs_ref: Coefficients, x_cg) -> dict:
    """README transfer of reference-point coefficients to the CG at ``x_cg`` (fraction of cbar).

    C_m += C_Z,t (x_ref - x_cg);  C_n += -C_Y,t (x_ref - x_cg) cbar/b; forces and C_l unchanged.
    """
    dx = X_CG_REF - np.asarray(x_cg, float)
    out = coeffs_ref.as_dict()
    out["Cm"] = coeffs_ref.Cm + coeffs_ref.Cz * dx
    out["Cn"] = coeffs_ref.Cn - coeffs_ref.Cy * dx * CBAR_FT / B_FT
    return out


def lef_steady_state(alpha, qbar, ps):
    """README "Leading-edge flap": steady state 1.38 alpha - 9.05 qbar/ps + 1.45, limited to 0..25 deg."""
    return np.clip(1.38 * np.asarray(alpha, float) - 9.05 * np.asarray(qbar, float) / ps + 1.45, 0.0, LEF_MAX_DEG)


# ----------------------------------------------------------------------------- airframe

def inertia_tensor() -> np.ndarray:
    """README "Airframe": J with -I_xz off-diagonals (Stevens & Lewis sign of I_xz)."""
    return np.array([[IXX, 0.0, -IXZ], [0.0, IYY, 0.0], [-IXZ, 0.0, IZZ]])


def angular_acceleration(omega, moments, J=None, h=(H_ENGINE, 0.0, 0.0)):
    """Euler's equations with a spinning rotor: J^{-1} (M - w x (J w) - w x h)."""
    J = inertia_tensor() if J is None else np.asarray(J, float)
    w = np.asarray(omega, float)
    rhs = np.asarray(moments, float) - np.cross(w, J @ w) - np.cross(w, np.asarray(h, float))
    return np.linalg.solve(J, rhs)


# ----------------------------------------------------------------------------- engine

def throttle_gearing(throttle):
    """README "Engine": P_c = 64.94 th (th <= 0.77), else 217.38 th - 117.38 (percent)."""
    th = np.asarray(throttle, float)
    return np.where(th <= 0.77, 64.94 * th, 217.38 * th - 117.38)


@lru_cache(maxsize=None)
def _thrust_tables() -> dict:
    """``engine_thrust.csv`` parsed by hand into clamped (altitude, Mach) interpolants."""
    lines = (DATA_DIR / "engine_thrust.csv").read_text().strip().splitlines()
    header = [h.strip() for h in lines[0].split(",")]
    assert header[0] == "power" and header[1] == "altitude_ft"
    machs = np.array([float(h.split("_", 1)[1]) for h in header[2:]])
    rows: dict[str, list] = {}
    for line in lines[1:]:
        cells = [c.strip() for c in line.split(",")]
        rows.setdefault(cells[0], []).append((float(cells[1]), [float(c) for c in cells[2:]]))
    out = {}
    for power, entries in rows.items():
        entries.sort()
        alts = np.array([a for a, _ in entries])
        vals = np.array([v for _, v in entries])  # [alt, mach]
        out[power] = ClampedTable((alts, machs), vals)
    return out


def thrust_lbf(power_pct, mach, alt_ft):
    """README "Engine": idle->mil below 50 % power, mil->max above; tables clamp at Mach 0..1, h 0..50 kft."""
    t = _thrust_tables()
    idle, mil, mx = t["idle"](alt_ft, mach), t["military"](alt_ft, mach), t["maximum"](alt_ft, mach)
    P = np.asarray(power_pct, float)
    return np.where(P < 50.0, idle + (mil - idle) * P / 50.0, mil + (mx - mil) * (P - 50.0) / 50.0)

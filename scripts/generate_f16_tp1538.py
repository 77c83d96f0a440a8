#!/usr/bin/env python3
"""Generate the JSBSim aircraft ``aircraft/f16_tp1538/f16_tp1538.xml``.

The XML is built from the NASA TP-1538 wind-tunnel tables kept in
``aircraft/f16_tp1538/data`` and encodes the complete coefficient build-up of
the Stevens & Lewis F-16 model (body axes, moments about 0.35 c̄), the
automatic leading-edge flap, first-order control actuators with position and
rate limits in the Stevens & Lewis form (the rate limit on the lag's own rate,
integrated exactly over each frame), the F100 engine with its power lag, the
engine angular momentum, and the mass and inertias of the data.

Run it again after changing the data or this script; the result is committed
and a test fails while the committed file is stale::

    python scripts/generate_f16_tp1538.py          # rewrite the XML
    python scripts/generate_f16_tp1538.py --check  # exit 1 if stale

Expressions are written as nested tuples ``(tag, child, ...)``: a ``str`` child
is a JSBSim property, a number a ``<value>``, a :class:`Table` a ``<table>``.

References
----------
Nguyen, L. T. et al. (1979) Simulator study of stall/post-stall characteristics
of a fighter airplane with relaxed longitudinal static stability. NASA TP-1538.
Stevens, B. L. and Lewis, F. L. (1992) Aircraft Control and Simulation. Wiley.
"""
from __future__ import annotations

import argparse
import csv
import sys
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
AIRCRAFT_DIR = ROOT / "aircraft" / "f16_tp1538"
DATA_DIR = AIRCRAFT_DIR / "data"
OUTPUT = AIRCRAFT_DIR / "f16_tp1538.xml"

# Airframe.
WEIGHT_LBS = 20500.0
IXX, IYY, IZZ, IXZ = 9496.0, 55814.0, 63100.0, 982.0  # [slug ft^2], Ixz as Stevens & Lewis
S_FT2, B_FT, CBAR_FT = 300.0, 30.0, 11.32
X_REF_MAC = 0.35
H_ENGINE = 160.0  # engine angular momentum along body X [slug ft^2/s]
# Structural frame (JSBSim: x aft, y right, z up), origin at the leading edge
# of the mean aerodynamic chord; the moment reference point is at 0.35 c̄.
X_REF_IN = X_REF_MAC * CBAR_FT * 12.0

# Control actuators: first order, position clip [deg], rate limit [deg/s].
ACTUATOR_LAG_RADPS = 20.2
SURFACES = {"elevator": (25.0, 60.0), "aileron": (20.0, 80.0), "rudder": (30.0, 120.0)}
# Leading-edge flap actuator: 1/(0.136 s + 1), 25 deg/s, 0..25 deg.
LEF_TAU_S, LEF_RATE_DPS, LEF_MAX_DEG = 0.136, 25.0, 25.0
# 1 (default): while integration is suspended (run_ic) the rate-limited actuators are put
# in steady state at their clipped commands; 0: they keep their positions.
INIT_STEADY = "fcs/actuators-init-steady"

# Planet: the data's equations of motion assume a flat, non-rotating Earth with
# constant gravity; a non-rotating sphere with standard gravity at sea level is
# JSBSim's closest equivalent (g falls by 0.03 % over the first 1000 m).
EARTH_RADIUS_FT = 20925646.32546
G0_FTPS2 = 9.80665 / 0.3048
GM_FT3PS2 = G0_FTPS2 * EARTH_RADIUS_FT**2

ALPHA, ALPHA_L, BETA = "aero/alpha-deg", "aero/tp1538/alpha-lef-deg", "aero/beta-deg"
ELEVATOR, AILERON, RUDDER = "fcs/elevator-eff-deg", "fcs/aileron-eff-deg", "fcs/rudder-eff-deg"
TP = "aero/tp1538/"
D_LEF = TP + "d-lef"
RATE = {"p": "velocities/p-aero-rad_sec", "q": "velocities/q-aero-rad_sec",
        "r": "velocities/r-aero-rad_sec"}
RATE_FACTOR = {"p": "aero/bi2vel", "q": "aero/ci2vel", "r": "aero/bi2vel"}

# Damping derivatives: (coefficient, rate) -> (table on ALPHA1, LEF increment on ALPHA2).
DAMPING = {
    ("Cx", "q"): ("CX1120_ALPHA1_204", "CX1420_ALPHA2_205"),
    ("Cz", "q"): ("CZ1120_ALPHA1_304", "CZ1420_ALPHA2_305"),
    ("Cm", "q"): ("CM1120_ALPHA1_104", "CM1420_ALPHA2_105"),
    ("Cy", "p"): ("CY1220_ALPHA1_408", "CY1520_ALPHA2_409"),
    ("Cy", "r"): ("CY1320_ALPHA1_406", "CY1620_ALPHA2_407"),
    ("Cl", "p"): ("CL1220_ALPHA1_608", "CL1520_ALPHA2_609"),
    ("Cl", "r"): ("CL1320_ALPHA1_606", "CL1620_ALPHA2_607"),
    ("Cn", "p"): ("CN1220_ALPHA1_508", "CN1520_ALPHA2_509"),
    ("Cn", "r"): ("CN1320_ALPHA1_506", "CN1620_ALPHA2_507"),
}
STATIC = {"Cx": "CX0120_ALPHA1_BETA1_DH1_201", "Cz": "CZ0120_ALPHA1_BETA1_DH1_301",
          "Cm": "CM0120_ALPHA1_BETA1_DH1_101", "Cn": "CN0120_ALPHA1_BETA1_DH2_501",
          "Cl": "CL0120_ALPHA1_BETA1_DH2_601", "Cy": "CY0320_ALPHA1_BETA1_401"}
LEF = {"Cx": "CX0820_ALPHA2_BETA1_202", "Cz": "CZ0820_ALPHA2_BETA1_302",
       "Cm": "CM0820_ALPHA2_BETA1_102", "Cy": "CY0820_ALPHA2_BETA1_402",
       "Cn": "CN0820_ALPHA2_BETA1_502", "Cl": "CL0820_ALPHA2_BETA1_602"}
AIL20 = {"Cy": "CY0620_ALPHA1_BETA1_403", "Cn": "CN0620_ALPHA1_BETA1_504",
         "Cl": "CL0620_ALPHA1_BETA1_604"}
AIL20_LEF = {"Cy": "CY0920_ALPHA2_BETA1_404", "Cn": "CN0920_ALPHA2_BETA1_505",
             "Cl": "CL0920_ALPHA2_BETA1_605"}
RUD30 = {"Cy": "CY0720_ALPHA1_BETA1_405", "Cn": "CN0720_ALPHA1_BETA1_503",
         "Cl": "CL0720_ALPHA1_BETA1_603"}
BRETT = {"dCnbeta": "CN9999_ALPHA1_brett", "dClbeta": "CL9999_ALPHA1_brett",
         "dCm": "CM9999_ALPHA1_brett"}

# Scale factors a scenario may change (``aero/scale/<name>``, default 1): each
# damping term, and the sideslip-dependent part of C_l and C_n.
SCALES = [c + r for c, r in DAMPING] + ["Clbeta", "Cnbeta"]


def numbers(name: str) -> list[float]:
    return [float(tok) for tok in (DATA_DIR / f"{name}.dat").read_text().split()]


def fmt(x: float) -> str:
    return f"{x:.8g}"


@dataclass
class Table:
    """A JSBSim table; ``values`` are stored with the first axis varying fastest."""

    axes: list[tuple[str, list[float]]]  # (property, breakpoints), 1 to 3 axes
    values: list[float]

    def __post_init__(self) -> None:
        size = 1
        for _, bps in self.axes:
            size *= len(bps)
        if size != len(self.values):
            raise ValueError(f"table of {size} points given {len(self.values)} values")

    def at(self, axis: int, breakpoint: float) -> "Table":
        """The slice of this table at one breakpoint of ``axis``."""
        counts = [len(b) for _, b in self.axes]
        k = self.axes[axis][1].index(breakpoint)
        stride = 1
        for n in counts[:axis]:
            stride *= n
        kept = [v for i, v in enumerate(self.values) if (i // stride) % counts[axis] == k]
        return Table(self.axes[:axis] + self.axes[axis + 1:], kept)

    def on(self, axis: int, prop: str) -> "Table":
        """The same numbers looked up with another property on ``axis``."""
        axes = list(self.axes)
        axes[axis] = (prop, axes[axis][1])
        return Table(axes, list(self.values))


# Breakpoints [deg].
A1, A2, B1 = numbers("ALPHA1"), numbers("ALPHA2"), numbers("BETA1")
DH1, DH2 = numbers("DH1"), numbers("DH2")


def static_table(coef: str) -> Table:
    axes = [(ALPHA, A1), (BETA, B1)]
    if coef in ("Cx", "Cz", "Cm"):
        axes.append((ELEVATOR, DH1))
    elif coef in ("Cn", "Cl"):
        axes.append((ELEVATOR, DH2))
    return Table(axes, numbers(STATIC[coef]))


def ab_table(file: str, alphas: list[float], alpha_prop: str) -> Table:
    return Table([(alpha_prop, alphas), (BETA, B1)], numbers(file))


def a_table(file: str, alphas: list[float], alpha_prop: str) -> Table:
    return Table([(alpha_prop, alphas)], numbers(file))


# --------------------------------------------------------------------------
# XML writing
# --------------------------------------------------------------------------

class Writer:
    def __init__(self) -> None:
        self.lines: list[str] = []
        self.depth = 0

    def line(self, text: str) -> None:
        self.lines.append("  " * self.depth + text)

    def open(self, tag: str, **attrs) -> None:
        self.line(f"<{tag}{attributes(attrs)}>")
        self.depth += 1

    def close(self, tag: str) -> None:
        self.depth -= 1
        self.line(f"</{tag}>")

    def leaf(self, tag: str, text, **attrs) -> None:
        text = fmt(text) if isinstance(text, (int, float)) else text
        self.line(f"<{tag}{attributes(attrs)}>{text}</{tag}>")

    def comment(self, text: str) -> None:
        self.line(f"<!-- {text} -->")

    def expr(self, e) -> None:
        if isinstance(e, str):
            self.leaf("property", e)
        elif isinstance(e, (int, float)):
            self.leaf("value", float(e))
        elif isinstance(e, Table):
            self.table(e)
        else:
            tag, *children = e
            self.open(tag)
            for child in children:
                self.expr(child)
            self.close(tag)

    def function(self, name: str, description: str, e) -> None:
        self.open("function", name=name)
        self.leaf("description", description)
        self.expr(e)
        self.close("function")

    def table(self, t: Table) -> None:
        self.open("table")
        if len(t.axes) == 1:
            self.leaf("independentVar", t.axes[0][0])
            self.open("tableData")
            for bp, v in zip(t.axes[0][1], t.values, strict=True):
                self.line(f"{fmt(bp):>8}{fmt(v):>12}")
            self.close("tableData")
        else:
            for (prop, _), lookup in zip(t.axes, ("row", "column", "table")):
                self.leaf("independentVar", prop, lookup=lookup)
            if len(t.axes) == 2:
                self.open("tableData")
                self.block(t)
                self.close("tableData")
            else:
                for bp in t.axes[2][1]:
                    self.open("tableData", breakPoint=fmt(bp))
                    self.block(t.at(2, bp))
                    self.close("tableData")
        self.close("table")

    def block(self, t: Table) -> None:
        rows, cols = t.axes[0][1], t.axes[1][1]
        self.line(" " * 8 + "".join(f"{fmt(c):>12}" for c in cols))
        for i, r in enumerate(rows):
            vals = (t.values[i + len(rows) * j] for j in range(len(cols)))
            self.line(f"{fmt(r):>8}" + "".join(f"{fmt(v):>12}" for v in vals))

    def text(self) -> str:
        return "\n".join(self.lines) + "\n"


def attributes(attrs: dict) -> str:
    return "".join(f' {k}="{v}"' for k, v in attrs.items())


def lef_mix(base, increment):
    """base + increment * d_lef"""
    return ("sum", base, ("product", increment, D_LEF))


# --------------------------------------------------------------------------
# Aerodynamics
# --------------------------------------------------------------------------

def aero_tables(w: Writer) -> None:
    w.function(ALPHA_L, "alpha_l = min(alpha, 45 deg): the LEF tables stop at 45 deg",
               ("min", ALPHA, 45.0))
    w.function(D_LEF, "d_lef = 1 - delta_lef/25", ("difference", 1.0,
                                                     ("product", "fcs/lef-pos-deg", 1 / 25)))
    w.function(TP + "d-a", "d_a = delta_a/20", ("product", AILERON, 1 / 20))
    w.function(TP + "d-r", "d_r = delta_r/30", ("product", RUDDER, 1 / 30))
    for coef, file in STATIC.items():
        t = static_table(coef)
        w.function(TP + coef, f"{file}: {coef}(alpha, beta{', dh' if len(t.axes) > 2 else ''})", t)
        zero = t.at(2, 0.0) if len(t.axes) > 2 else t
        if len(t.axes) > 2:
            w.function(TP + coef + "-dh0", f"{file} at dh = 0: {coef}(alpha, beta, 0)", zero)
        w.function(TP + coef + "-dh0-alpha-l", f"{file} at dh = 0: {coef}(alpha_l, beta, 0)",
                   zero.on(0, ALPHA_L))
    for coef, file in LEF.items():
        w.function(TP + coef + "-lef", f"{file}: {coef}_lef(alpha_l, beta)",
                   ab_table(file, A2, ALPHA_L))
        w.function(TP + f"d{coef}-lef", f"d{coef}_lef = {coef}_lef(alpha_l, beta) - "
                   f"{coef}(alpha_l, beta, 0)",
                   ("difference", TP + coef + "-lef", TP + coef + "-dh0-alpha-l"))
    for coef in AIL20:
        base = TP + (coef if coef == "Cy" else coef + "-dh0")
        w.function(TP + coef + "-a20", f"{AIL20[coef]}: {coef}_a20(alpha, beta)",
                   ab_table(AIL20[coef], A1, ALPHA))
        w.function(TP + coef + "-a20-lef", f"{AIL20_LEF[coef]}: {coef}_a20_lef(alpha_l, beta)",
                   ab_table(AIL20_LEF[coef], A2, ALPHA_L))
        w.function(TP + coef + "-r30", f"{RUD30[coef]}: {coef}_r30(alpha, beta)",
                   ab_table(RUD30[coef], A1, ALPHA))
        w.function(TP + f"d{coef}-a20", f"d{coef}_a20 = {coef}_a20(alpha, beta) - "
                   f"{coef}(alpha, beta, 0)", ("difference", TP + coef + "-a20", base))
        w.function(TP + f"d{coef}-a20-lef", f"d{coef}_a20_lef = {coef}_a20_lef(alpha_l, beta)"
                   f" - {coef}_lef(alpha_l, beta) - d{coef}_a20",
                   ("difference", TP + coef + "-a20-lef", TP + coef + "-lef", TP + f"d{coef}-a20"))
        w.function(TP + f"d{coef}-r30", f"d{coef}_r30 = {coef}_r30(alpha, beta) - "
                   f"{coef}(alpha, beta, 0)", ("difference", TP + coef + "-r30", base))
    for (coef, rate), (file, file_lef) in DAMPING.items():
        w.function(TP + coef + rate, f"{file}: {coef}{rate}(alpha)", a_table(file, A1, ALPHA))
        w.function(TP + f"d{coef}{rate}-lef", f"{file_lef}: d{coef}{rate}_lef(alpha_l)",
                   a_table(file_lef, A2, ALPHA_L))
    for name, file in BRETT.items():
        w.function(TP + name, f"{file}: {name}(alpha)", a_table(file, A1, ALPHA))
    w.function(TP + "eta-dh", "ETA_DH1_brett: elevator effectiveness on Cm, eta(dh)",
               Table([(ELEVATOR, DH1)], numbers("ETA_DH1_brett")))
    for coef in ("Cn", "Cl"):
        # Zero-sideslip slices, so that the sideslip-dependent part can be scaled.
        t = static_table(coef)
        w.function(TP + coef + "-beta0", f"{STATIC[coef]} at beta = 0: {coef}(alpha, 0, dh)",
                   t.at(1, 0.0))
        w.function(TP + f"d{coef}-lef-beta0", f"d{coef}_lef(alpha_l, 0)",
                   ("difference", ab_table(LEF[coef], A2, ALPHA_L).at(1, 0.0),
                    t.at(2, 0.0).at(1, 0.0).on(0, ALPHA_L)))


def damping(coef: str, rate: str):
    """k * [C + dC_lef * d_lef] * rate * scale, with k = c̄/2V (q) or b/2V (p, r)."""
    return ("product", RATE_FACTOR[rate], RATE[rate], f"aero/scale/{coef}{rate}",
            lef_mix(TP + coef + rate, TP + f"d{coef}{rate}-lef"))


def controls(coef: str):
    """[dC_a20 + dC_a20_lef * d_lef] * d_a + dC_r30 * d_r"""
    return ("sum", ("product", TP + "d-a", lef_mix(TP + f"d{coef}-a20", TP + f"d{coef}-a20-lef")),
            ("product", TP + f"d{coef}-r30", TP + "d-r"))


def lateral_static(coef: str):
    """C(alpha, beta, dh) + dC_lef d_lef + dC_beta(alpha) beta, its
    sideslip-dependent part scaled by ``aero/scale/<coef>beta``.

    At zero sideslip the sum is C(alpha, 0, dh) + dC_lef(alpha_l, 0) d_lef; the
    scale multiplies the difference between the full sum and that value.
    """
    at_zero = lef_mix(TP + coef + "-beta0", TP + f"d{coef}-lef-beta0")
    full = ("sum", lef_mix(TP + coef, TP + f"d{coef}-lef"), ("product", TP + f"d{coef}beta", BETA))
    return ("sum", at_zero, ("product", f"aero/scale/{coef}beta", ("difference", full, at_zero)))


def aero_totals(w: Writer) -> None:
    for coef in ("Cx", "Cz"):
        w.function(f"aero/coefficient/{coef}-total",
                   f"C_{coef[1].upper()},t = {coef} + d{coef}_lef d_lef"
                   f" + c/2V [{coef}q + d{coef}q_lef d_lef] q",
                   ("sum", lef_mix(TP + coef, TP + f"d{coef}-lef"), damping(coef, "q")))
    w.function("aero/coefficient/Cm-total",
               "C_m,t about 0.35 c = Cm eta_dh + dCm_lef d_lef + c/2V [Cmq + dCmq_lef d_lef] q"
               " + dCm(alpha)",
               ("sum", ("product", TP + "Cm", TP + "eta-dh"), ("product", TP + "dCm-lef", D_LEF),
                damping("Cm", "q"), TP + "dCm"))
    w.function("aero/coefficient/Cy-total",
               "C_Y,t = Cy + dCy_lef d_lef + [dCy_a20 + dCy_a20_lef d_lef] d_a + dCy_r30 d_r"
               " + b/2V {[Cyr + dCyr_lef d_lef] r + [Cyp + dCyp_lef d_lef] p}",
               ("sum", lef_mix(TP + "Cy", TP + "dCy-lef"), controls("Cy"),
                damping("Cy", "r"), damping("Cy", "p")))
    for coef in ("Cn", "Cl"):
        w.function(f"aero/coefficient/{coef}-total",
                   f"C_{coef[1]},t about 0.35 c = {coef} + d{coef}_lef d_lef"
                   f" + [d{coef}_a20 + d{coef}_a20_lef d_lef] d_a + d{coef}_r30 d_r"
                   f" + b/2V {{[{coef}r + d{coef}r_lef d_lef] r + [{coef}p + d{coef}p_lef d_lef] p}}"
                   f" + d{coef}beta(alpha) beta",
                   ("sum", lateral_static(coef), controls(coef),
                    damping(coef, "r"), damping(coef, "p")))


def aero_axes(w: Writer) -> None:
    qs = ("aero/qbar-psf", "metrics/Sw-sqft")
    for axis, coef, length in [("X", "Cx", None), ("Y", "Cy", None), ("Z", "Cz", None),
                               ("ROLL", "Cl", "metrics/bw-ft"),
                               ("PITCH", "Cm", "metrics/cbarw-ft"),
                               ("YAW", "Cn", "metrics/bw-ft")]:
        w.open("axis", name=axis)
        factors = qs + ((length,) if length else ())
        w.function(f"aero/{'force' if length is None else 'moment'}/{axis}",
                   f"qbar S{' ' + length.split('/')[1][0] if length else ''} {coef}_t",
                   ("product",) + factors + (f"aero/coefficient/{coef}-total",))
        w.close("axis")


def aerodynamics(w: Writer) -> None:
    w.open("aerodynamics")
    for name in SCALES:
        w.leaf("property", f"aero/scale/{name}", value=1)
    aero_tables(w)
    aero_totals(w)
    aero_axes(w)
    w.close("aerodynamics")


# --------------------------------------------------------------------------
# Flight control system: actuators, effectiveness, leading-edge flap, CG
# --------------------------------------------------------------------------

def fcs_function(w: Writer, name: str, e, output: str | None = None) -> None:
    w.open("fcs_function", name=name)
    w.open("function")
    w.expr(e)
    w.close("function")
    if output:
        w.leaf("output", output)
    w.close("fcs_function")


def clip(w: Writer, lo: float, hi: float) -> None:
    w.open("clipto")
    w.leaf("min", lo)
    w.leaf("max", hi)
    w.close("clipto")


def actuator(w: Writer, name: str, source: str, lag, output=None):
    """A plain first-order lag as a JSBSim ``<actuator>`` (Tustin discretisation;
    with the trim flag set it passes its input through, i.e. starts in steady
    state).  Not for rate-limited actuators: an ``<actuator>`` rate-limits the
    output of an unlimited lag (see :func:`rate_limited_actuator`)."""
    w.open("actuator", name=name)
    w.leaf("input", source)
    w.leaf("lag", lag)
    if output:
        w.leaf("output", output)
    w.close("actuator")


def rate_limited_actuator(w: Writer, prefix: str, command: str, lag_radps, rate_dps,
                          limits_deg, output: str | None = None) -> None:
    """The actuator of the Stevens & Lewis F-16 model with the TP-1538 limits,

        x' = clip(w (u_c - x), +-r),  u_c = clip(u, stops),  x within the stops,

    integrated exactly over each frame for the command held over the frame.

    Components, in this order (each frame reads the position x of the previous
    frame before it is overwritten):

    - ``<prefix>-cmd-clipped-deg`` (``<pure_gain>``, the stops): u_c;
    - ``<prefix>-error-deg`` (``<summer>``): e = u_c - x at the start of the frame;
    - ``<prefix>-error-next-deg`` (``<fcs_function>``): |e| at the end of the frame
      of length h.  While w |e| > r the surface moves at the rate limit, so |e|
      falls linearly until it reaches the knee b = r/w (after t_r = (|e| - b)/r);
      from there on it decays as exp(-w t).  In one expression:
      |e|' = max(|e| - r h, min(|e|, b) exp(-w max(0, h - max(0, |e| - b)/r)))
      (the first term is the ramp through the whole frame, the second the
      exponential, entered after t_r or at once if |e| <= b; degenerate w = 0 or
      r = 0 leaves x where it is);
    - ``<prefix>-actuator-deg`` (``<fcs_function>``, clipped to the stops):
      x' = u_c - clip(e, +-|e|').  While integration is suspended
      (``simulation/dt`` = 0: JSBSim's run_ic, nfc's held frames) x' = u_c, the
      steady state, so a run starts with every actuator at its trimmed position
      and the first frame moves nothing -- unless :data:`INIT_STEADY` is 0, when
      x' = x (the actuator keeps its position through a run_ic).

    The only state is x itself, within the stops: nothing runs ahead while the
    rate limit holds the surface back, nothing winds up at a stop.  ``lag_radps``
    and ``rate_dps`` are expressions (numbers, properties), read every frame.

    Not JSBSim's ``<actuator>``: it rate-limits the output of an unlimited lag,
    whose state runs on while the output is held back (the surface then catches
    up faster than a rate-saturated actuator).  Not an ``<integrator>`` fed with
    clip(w e, +-r) either: that is a ``<pid>`` with ki = c1 stepping from the
    rates of past frames only -- at w dt = 0.2 the first frame of a step moves
    10 % too far with type="rect" (explicit Euler) and about half as far as it
    should with the default "trap" (which averages with the previous frame's
    rate); its ``<clipto>`` clips the output, not the accumulated state, and its
    state is set only through ``<name>/initial-integrator-value`` or reset to
    zero by a trigger.
    """
    cmd, err = f"{prefix}-cmd-clipped-deg", f"{prefix}-error-deg"
    err_next, pos = f"{prefix}-error-next-deg", f"{prefix}-actuator-deg"
    h_s = "simulation/dt"
    w.comment("x' = clip(w (clip(u, stops) - x), +-r), x within the stops, integrated exactly "
              "over the frame (scripts/generate_f16_tp1538.py: rate_limited_actuator)")
    w.open("pure_gain", name=cmd)
    w.leaf("input", command)
    w.leaf("gain", 1)
    clip(w, *limits_deg)
    w.close("pure_gain")
    w.open("summer", name=err)
    w.leaf("input", cmd)
    w.leaf("input", "-" + pos)
    w.close("summer")
    abs_err_deg, knee_deg = ("abs", err), ("quotient", rate_dps, lag_radps)
    ramp_s = ("quotient", ("max", 0.0, ("difference", abs_err_deg, knee_deg)), rate_dps)
    fcs_function(w, err_next, ("max", ("difference", abs_err_deg, ("product", rate_dps, h_s)),
                               ("product", ("min", abs_err_deg, knee_deg),
                                ("exp", ("product", -1.0, lag_radps,
                                         ("max", 0.0, ("difference", h_s, ramp_s)))))))
    w.open("fcs_function", name=pos)
    w.open("function")
    w.expr(("ifthen", ("eq", h_s, 0.0), ("ifthen", ("ge", INIT_STEADY, 0.5), cmd, pos),
            ("difference", cmd, ("max", ("product", -1.0, err_next), ("min", err_next, err)))))
    w.close("function")
    clip(w, *limits_deg)
    if output:
        w.leaf("output", output)
    w.close("fcs_function")


def surface_channel(w: Writer, surface: str, limit: float) -> None:
    """Command [deg] -> the rate-limited first-order actuator of Stevens & Lewis
    (20.2 rad/s, TP-1538 limits; :func:`rate_limited_actuator`) -> the
    stuck-surface switch.

    Lag and rate limit are properties so a scenario can slow the actuator
    down; ``fcs/<surface>-stuck`` = 1 holds the surface at
    ``fcs/<surface>-stuck-deg`` whatever the actuator does.
    """
    w.open("channel", name=surface)
    rate_limited_actuator(w, f"fcs/{surface}", f"fcs/{surface}-cmd-deg",
                          f"fcs/{surface}-lag-radps", f"fcs/{surface}-rate-limit-dps",
                          (-limit, limit))
    w.open("switch", name=f"fcs/{surface}-position")
    w.open("default", value=f"fcs/{surface}-actuator-deg")
    w.close("default")
    w.open("test", value=f"fcs/{surface}-stuck-deg")
    w.line(f"fcs/{surface}-stuck GE 0.5")
    w.close("test")
    w.leaf("output", f"fcs/{surface}-pos-deg")
    w.close("switch")
    w.close("channel")


def effectiveness_channel(w: Writer) -> None:
    """delta_eff = M delta_pos: the deflections the aerodynamics see.

    M (``fcs/effectiveness/<to>-from-<from>``) is the identity unless a
    scenario changes it: a diagonal entry k < 1 is a loss of effectiveness,
    B = k B0 (Case 1 of the paper), off-diagonal entries give B = B0 (I + dB)
    (Case 2).
    """
    w.open("channel", name="effectiveness")
    for to in SURFACES:
        fcs_function(w, f"fcs/{to}-eff-deg",
                     ("sum",) + tuple(("product", f"fcs/effectiveness/{to}-from-{fr}",
                                       f"fcs/{fr}-pos-deg") for fr in SURFACES))
    w.close("channel")


def lef_channel(w: Writer) -> None:
    """delta_lef = 1.38 (2s+7.25)/(s+7.25) alpha - 9.05 qbar/ps + 1.45, limited
    to 0..25 deg, through 1/(0.136 s + 1) with a 25 deg/s rate limit (TP-1538,
    Stevens & Lewis), the flap actuator in the same form as the surfaces'
    (:func:`rate_limited_actuator`).

    (2s+7.25)/(s+7.25) = 2 - 7.25/(s+7.25): the lead-lag is twice alpha minus
    alpha through a first-order lag, the lag written as an ``<actuator>`` (it
    has no rate limit, so JSBSim's form is exact up to its Tustin
    discretisation) so that an initialisation with JSBSim's trim flag set
    starts it in steady state (a ``<lead_lag_filter>`` always starts from zero).
    """
    w.open("channel", name="leading-edge-flap")
    actuator(w, "fcs/lef-alpha-lag-deg", ALPHA, 7.25)
    fcs_function(w, "fcs/lef-cmd-deg",
                 ("sum", ("product", 1.38, ("difference", ("product", 2.0, ALPHA),
                                            "fcs/lef-alpha-lag-deg")),
                  ("product", -9.05, ("quotient", "aero/qbar-psf", "atmosphere/P-psf")), 1.45))
    rate_limited_actuator(w, "fcs/lef", "fcs/lef-cmd-deg", ("quotient", 1.0, LEF_TAU_S),
                          LEF_RATE_DPS, (0.0, LEF_MAX_DEG), "fcs/lef-pos-deg")
    w.close("channel")


def cg_channel(w: Writer) -> None:
    """Aerodynamic reference point relative to the CG.

    The build-up refers moments to 0.35 c̄ and corrects them to the CG at
    ``metrics/xcg-mac`` (fraction of c̄).  JSBSim applies the aerodynamic
    forces at ``metrics/aero-rp-x-in``; placing it (x_cg - 0.35) c̄ ahead of
    the CG gives exactly the transfer terms C_Z (x_ref - x_cg) in C_m and
    -C_Y (x_ref - x_cg) c̄/b in C_n.  Inertias stay those of the data.
    """
    w.open("channel", name="cg")
    fcs_function(w, "fcs/aero-rp-x-in",
                 ("difference", "inertia/cg-x-in",
                  ("product", ("difference", "metrics/xcg-mac", X_REF_MAC), CBAR_FT * 12)),
                 output="metrics/aero-rp-x-in")
    w.close("channel")


def outputs_channel(w: Writer) -> None:
    w.open("channel", name="outputs")
    fcs_function(w, "aero/mu-dot-rad_sec",
                 ("sum", ("product", "velocities/p-aero-rad_sec", ("cos", "aero/alpha-rad")),
                  ("product", "velocities/r-aero-rad_sec", ("sin", "aero/alpha-rad"))))
    w.close("channel")


def flight_control(w: Writer) -> None:
    w.open("flight_control", name="f16_tp1538")
    for surface, (_, rate) in SURFACES.items():
        w.leaf("property", f"fcs/{surface}-cmd-deg", value=0)
        w.leaf("property", f"fcs/{surface}-lag-radps", value=fmt(ACTUATOR_LAG_RADPS))
        w.leaf("property", f"fcs/{surface}-rate-limit-dps", value=fmt(rate))
        w.leaf("property", f"fcs/{surface}-stuck", value=0)
        w.leaf("property", f"fcs/{surface}-stuck-deg", value=0)
        for fr in SURFACES:
            w.leaf("property", f"fcs/effectiveness/{surface}-from-{fr}",
                   value=1 if fr == surface else 0)
    w.leaf("property", "metrics/xcg-mac", value=X_REF_MAC)
    w.leaf("property", INIT_STEADY, value=1)
    for surface, (limit, _) in SURFACES.items():
        surface_channel(w, surface, limit)
    effectiveness_channel(w)
    lef_channel(w)
    cg_channel(w)
    outputs_channel(w)
    w.close("flight_control")


# --------------------------------------------------------------------------
# Engine
# --------------------------------------------------------------------------

def thrust_tables() -> dict[str, Table]:
    """idle, military and maximum thrust [lbf] over (Mach, altitude [ft])."""
    with open(DATA_DIR / "engine_thrust.csv", newline="") as f:
        rows = list(csv.DictReader(f))
    machs = [float(k.split("_")[1]) for k in rows[0] if k.startswith("mach_")]
    alts = sorted({float(r["altitude_ft"]) for r in rows})
    out = {}
    for power in ("idle", "military", "maximum"):
        by_alt = {float(r["altitude_ft"]): r for r in rows if r["power"] == power}
        values = [float(by_alt[h][f"mach_{m:.1f}"]) for h in alts for m in machs]
        out[power] = Table([("velocities/mach", machs), ("position/h-sl-ft", alts)], values)
    return out


def engine(w: Writer) -> None:
    """F100 engine of Stevens & Lewis: throttle gearing, power lag, thrust.

    P_c = 64.94 th (th <= 0.77) or 217.38 th - 117.38 [%].  The power P
    follows a first-order lag toward P_2 at rate T: with P_c and P on the same
    side of 50 %, P_2 = P_c and T = 5 (above) or rtau(P_2 - P) (below);
    crossing 50 % from below P_2 = 60, T = rtau; from above P_2 = 40, T = 5.
    rtau(dp) = 1 (dp <= 25), 0.1 (dp >= 50), linear between.  Thrust
    interpolates idle -> military for P < 50 and military -> maximum above.
    While integration is suspended (initialisation, simulation/dt = 0) the
    engine is in steady state, P_2 = P_c.
    """
    pc, p3 = "propulsion/f100/power-cmd-pct", "propulsion/f100/power-pct"
    w.open("system", name="f100-engine")
    w.leaf("property", "fcs/throttle-cmd-norm", value=0)
    w.open("channel", name="engine")
    fcs_function(w, pc, ("ifthen", ("le", "fcs/throttle-cmd-norm", 0.77),
                         ("product", 64.94, "fcs/throttle-cmd-norm"),
                         ("difference", ("product", 217.38, "fcs/throttle-cmd-norm"), 117.38)))
    above_c, above = ("ge", pc, 50.0), ("ge", p3, 50.0)
    fcs_function(w, "propulsion/f100/power-target-pct",
                 ("ifthen", ("eq", "simulation/dt", 0.0), pc,
                  ("ifthen", above_c, ("ifthen", above, pc, 60.0),
                   ("ifthen", above, 40.0, pc))))
    rtau = Table([("propulsion/f100/power-gap-pct", [25.0, 50.0])], [1.0, 0.1])
    fcs_function(w, "propulsion/f100/power-gap-pct",
                 ("difference", "propulsion/f100/power-target-pct", p3))
    fcs_function(w, "propulsion/f100/power-rate-radps", ("ifthen", above, 5.0, rtau))
    actuator(w, "propulsion/f100/power-lag", "propulsion/f100/power-target-pct",
             "propulsion/f100/power-rate-radps", output=p3)
    t = thrust_tables()
    fcs_function(w, "propulsion/f100/thrust-lbs",
                 ("ifthen", ("lt", p3, 50.0),
                  ("sum", t["idle"], ("product", ("difference", t["military"], t["idle"]),
                                      ("product", p3, 0.02))),
                  ("sum", t["military"], ("product", ("difference", t["maximum"], t["military"]),
                                          ("product", ("difference", p3, 50.0), 0.02)))))
    w.close("channel")
    w.close("system")


def external_reactions(w: Writer) -> None:
    """Thrust along body X through the CG; engine gyroscopic moments.

    With h = [H_e, 0, 0] the moment is -omega x h = [0, -H_e r, H_e q].
    """
    w.open("external_reactions")
    w.open("force", name="f100-thrust", frame="BODY")
    w.function("propulsion/f100/thrust-applied-lbs", "thrust [lbf]", "propulsion/f100/thrust-lbs")
    w.open("location", unit="IN")
    for axis, v in zip("xyz", (X_REF_IN, 0.0, 0.0)):
        w.leaf(axis, v)
    w.close("location")
    w.open("direction")
    for axis, v in zip("xyz", (1.0, 0.0, 0.0)):
        w.leaf(axis, v)
    w.close("direction")
    w.close("force")
    for axis, name, e in [("y", "engine-gyro-pitch", ("product", -H_ENGINE, RATE["r"])),
                          ("z", "engine-gyro-yaw", ("product", H_ENGINE, RATE["q"]))]:
        w.open("moment", name=name, frame="BODY")
        w.function(f"propulsion/f100/{name}-lbsft", f"engine angular momentum {H_ENGINE} "
                   "slug ft^2/s", e)
        w.open("direction")
        for a in "xyz":
            w.leaf(a, 1.0 if a == axis else 0.0)
        w.close("direction")
        w.close("moment")
    w.close("external_reactions")


# --------------------------------------------------------------------------
# Airframe and document
# --------------------------------------------------------------------------

def location(w: Writer, name: str, x: float) -> None:
    w.open("location", name=name, unit="IN")
    for axis, v in zip("xyz", (x, 0.0, 0.0)):
        w.leaf(axis, v)
    w.close("location")


def airframe(w: Writer) -> None:
    w.open("metrics")
    w.leaf("wingarea", S_FT2, unit="FT2")
    w.leaf("wingspan", B_FT, unit="FT")
    w.leaf("chord", CBAR_FT, unit="FT")
    for name in ("AERORP", "EYEPOINT", "VRP"):
        location(w, name, X_REF_IN)
    w.close("metrics")
    w.comment("negated_crossproduct_inertia=false: ixz is the product of inertia "
              "Ixz = sum(x z dm), entering the tensor as -Ixz (Stevens & Lewis)")
    w.open("mass_balance", negated_crossproduct_inertia="false")
    for tag, v in (("ixx", IXX), ("iyy", IYY), ("izz", IZZ), ("ixz", IXZ)):
        w.leaf(tag, v, unit="SLUG*FT2")
    w.leaf("emptywt", WEIGHT_LBS, unit="LBS")
    location(w, "CG", X_REF_IN)
    w.comment("payload at the CG (weight 0 unless a scenario changes the mass)")
    w.open("pointmass", name="payload")
    w.leaf("weight", 0.0, unit="LBS")
    location(w, "POINTMASS", X_REF_IN)
    w.close("pointmass")
    w.close("mass_balance")
    w.open("planet", name="non-rotating sphere, standard gravity")
    w.leaf("equatorial_radius", EARTH_RADIUS_FT, unit="FT")
    w.leaf("polar_radius", EARTH_RADIUS_FT, unit="FT")
    w.leaf("rotation_rate", 0.0, unit="RAD/SEC")
    w.leaf("GM", f"{GM_FT3PS2:.10e}", unit="FT3/SEC2")
    w.leaf("J2", 0.0)
    w.close("planet")


def document() -> str:
    w = Writer()
    w.line('<?xml version="1.0"?>')
    w.comment("GENERATED by scripts/generate_f16_tp1538.py from aircraft/f16_tp1538/data;"
              " do not edit by hand.")
    w.open("fdm_config", name="f16_tp1538", version="2.0", release="ALPHA")
    w.open("fileheader")
    w.leaf("author", "nfc project")
    w.leaf("description", "F-16 from the NASA TP-1538 wind-tunnel data, Stevens &amp; Lewis "
           "coefficient build-up, automatic LEF, F100 engine")
    w.leaf("reference", "", refID="NASA TP-1538", author="Nguyen et al.",
           title="Simulator study of stall/post-stall characteristics of a fighter airplane "
           "with relaxed longitudinal static stability", date="1979")
    w.close("fileheader")
    airframe(w)
    w.leaf("ground_reactions", "")
    engine(w)
    flight_control(w)
    aerodynamics(w)
    external_reactions(w)
    w.close("fdm_config")
    return w.text()


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if the committed XML differs from a fresh generation")
    args = parser.parse_args(argv)
    text = document()
    if args.check:
        if not OUTPUT.exists() or OUTPUT.read_text() != text:
            print(f"{OUTPUT.relative_to(ROOT)} is stale: run scripts/generate_f16_tp1538.py",
                  file=sys.stderr)
            return 1
        return 0
    OUTPUT.write_text(text)
    print(f"wrote {OUTPUT.relative_to(ROOT)}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Unit conversions between JSBSim's units (feet, pounds, radians) and nfc's (SI, degrees).

Every factor is exact by definition (international foot and pound, standard
gravity 9.80665 m/s^2) and lives here only: a module that converts imports it.
"""
from __future__ import annotations

#: Metres per foot.
FT_M = 0.3048
#: Kilograms per pound (mass).
LB_KG = 0.45359237
#: Newtons per pound-force (LB_KG times standard gravity 9.80665 m/s^2).
LBF_N = 4.4482216152605
#: Degrees per radian (180 / pi).
DEG_PER_RAD = 57.29577951308232

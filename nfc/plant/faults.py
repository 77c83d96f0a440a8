"""Faults and uncertainty applied to the aircraft in JSBSim.

Every fault changes the plant itself through properties of the JSBSim model
(the controller keeps its nominal B0 and P, as in section 2.5 of the paper):

================ ================================================================
fault            effect (from ``time_s`` on)
================ ================================================================
effectiveness    a surface's deflection seen by the aerodynamics scaled by
                 ``scale``: B = k B0 for that column (Case 1)
mixing           effective deflections M delta with M = I + dB (``delta_b``,
                 3x3 over elevator, aileron, rudder): B = B0 (I + dB) (Case 2)
stuck            a surface held at ``position_deg`` (default: where it is)
actuator         a slower actuator: ``lag_radps`` and/or ``rate_limit_dps``
aero_scale       one aerodynamic term scaled (e.g. Cmq, Cnbeta)
cg               CG moved to ``xcg_mac`` (fraction of the chord)
mass             ``delta_kg`` added at the CG (inertias unchanged)
wind             constant wind ``[north, east, down]`` [m/s]
gust             a 1 - cos gust of ``magnitude_mps`` along ``direction`` (NED):
                 ``ramp_s`` up, ``hold_s``, ``ramp_s`` down, written every frame
                 into JSBSim's gust wind (``atmosphere/gust-*-fps``)
turbulence       JSBSim's MIL-F-8785C Dryden turbulence, ``severity`` 1..7 (the
                 probability-of-exceedance level) with ``wind_20ft_mps``, seeded
================ ================================================================

Which properties implement a fault is the aircraft profile's business
(``fault_hooks``, see :mod:`nfc.plant.profile`); wind, gusts and turbulence are
JSBSim's own atmosphere properties and work on every aircraft.  A fault the
aircraft has no hook for is refused before anything runs (:func:`check`).

Faults at ``time_s = 0`` are part of the aircraft the run starts with: they
are applied before the trim (a constant wind is then trimmed in, i.e. the
initial airspeed is relative to the air) -- except a surface stuck "where it
is", which is stuck at its trimmed position in the first frame.  Later faults
are applied at the first frame at or after their time (frame k is at k dt
exactly), before the step from it: they act from that frame's time on.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

from ..errors import ConfigError, ProfileError

FT_M = 0.3048
LB_KG = 0.45359237
SURFACES = ("elevator", "aileron", "rudder")
FAULT_TYPES = ("effectiveness", "mixing", "stuck", "actuator", "aero_scale", "cg", "mass",
               "wind", "gust", "turbulence")
# Profile hooks each fault type needs.
NEEDS = {"effectiveness": ("effectiveness",), "mixing": ("effectiveness",),
         "stuck": ("stuck",), "actuator": (), "aero_scale": ("aero_scale",),
         "cg": ("xcg_mac",), "mass": ("payload_lbs",), "wind": (), "gust": (),
         "turbulence": ()}
_TURB_MILSPEC = 3  # JSBSim tType: MIL-F-8785C (Dryden)


@dataclass(frozen=True)
class Fault:
    """One fault: its type, start time and parameters (validated by the scenario reader)."""

    kind: str
    time_s: float = 0.0
    surface: str | None = None
    scale: float | None = None
    delta_b: tuple[tuple[float, ...], ...] | None = None
    position_deg: float | None = None
    lag_radps: float | None = None
    rate_limit_dps: float | None = None
    term: str | None = None
    xcg_mac: float | None = None
    delta_kg: float | None = None
    wind_mps: tuple[float, float, float] | None = None
    magnitude_mps: float | None = None
    direction: tuple[float, float, float] | None = None
    ramp_s: float | None = None
    hold_s: float | None = None
    severity: int | None = None
    wind_20ft_mps: float | None = None
    seed: int = 0
    where: str = field(default="", compare=False)

    @property
    def is_environment(self) -> bool:
        return self.kind in ("wind", "gust", "turbulence")

    def describe(self) -> str:
        what = self.surface or self.term or ""
        return f"{self.kind}{(' ' + what) if what else ''} at {self.time_s:g} s"


def _hook(profile, name: str, fault: Fault, **fmt) -> str:
    pattern = profile.fault_hooks.get(name)
    if pattern is None:
        raise ConfigError(f"{fault.where + ': ' if fault.where else ''}aircraft {profile.name} "
                          f"does not support fault '{fault.kind}' (its profile has no "
                          f"'{name}' fault hook)")
    return pattern.format(**fmt)


def writes(fault: Fault, profile, position_deg=None) -> list[tuple[str, float]]:
    """(property, value) pairs that put ``fault`` into the model.

    ``position_deg(surface)`` gives the current deflection, for a surface
    stuck where it is.
    """
    k = fault.kind
    if k == "effectiveness":
        return [(_hook(profile, "effectiveness", fault, to=fault.surface, **{"from": fault.surface}),
                 fault.scale)]
    if k == "mixing":
        return [(_hook(profile, "effectiveness", fault, to=to, **{"from": fr}),
                 (1.0 if i == j else 0.0) + fault.delta_b[i][j])
                for i, to in enumerate(SURFACES) for j, fr in enumerate(SURFACES)]
    if k == "stuck":
        return _stuck(fault, profile, position_deg)
    if k == "actuator":
        out = []
        if fault.lag_radps is not None:
            out.append((_hook(profile, "lag_radps", fault, surface=fault.surface), fault.lag_radps))
        if fault.rate_limit_dps is not None:
            out.append((_hook(profile, "rate_limit_dps", fault, surface=fault.surface),
                        fault.rate_limit_dps))
        return out
    if k == "aero_scale":
        return [(_hook(profile, "aero_scale", fault, term=fault.term), fault.scale)]
    if k == "cg":
        return [(_hook(profile, "xcg_mac", fault), fault.xcg_mac)]
    if k == "mass":
        return [(_hook(profile, "payload_lbs", fault), fault.delta_kg / LB_KG)]
    if k == "wind":
        return [(f"atmosphere/wind-{axis}-fps", v / FT_M)
                for axis, v in zip(("north", "east", "down"), fault.wind_mps)]
    if k == "gust":
        return [(f"atmosphere/gust-{axis}-fps", v / FT_M)
                for axis, v in zip(("north", "east", "down"), gust_mps(fault, fault.time_s))]
    if k == "turbulence":
        return [("atmosphere/randomseed", fault.seed), ("atmosphere/turb-type", _TURB_MILSPEC),
                ("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps",
                 fault.wind_20ft_mps / FT_M),
                ("atmosphere/turbulence/milspec/severity", fault.severity)]
    raise ConfigError(f"unknown fault type '{k}' (expected one of: {', '.join(FAULT_TYPES)})")


def gust_mps(fault: Fault, time_s: float) -> tuple[float, float, float]:
    """The 1 - cos gust's wind [north, east, down] [m/s] at ``time_s``."""
    t = time_s - fault.time_s
    ramp, hold = fault.ramp_s, fault.hold_s
    if t <= 0.0 or t >= 2 * ramp + hold:
        shape = 0.0
    elif t < ramp:
        shape = 0.5 * (1.0 - math.cos(math.pi * t / ramp))
    elif t <= ramp + hold:
        shape = 1.0
    else:
        shape = 0.5 * (1.0 + math.cos(math.pi * (t - ramp - hold) / ramp))
    n = math.sqrt(sum(c * c for c in fault.direction))
    return tuple(fault.magnitude_mps * shape * c / n for c in fault.direction)


def _stuck(fault: Fault, profile, position_deg) -> list[tuple[str, float]]:
    flag = _hook(profile, "stuck", fault, surface=fault.surface)
    if "stuck_position_deg" not in profile.fault_hooks:
        if fault.position_deg is not None:
            raise ConfigError(f"{fault.where + ': ' if fault.where else ''}aircraft "
                              f"{profile.name} can hold a surface only where it is: remove "
                              "position_deg")
        return [(flag, 1.0)]
    where = fault.position_deg
    if where is None:
        where = position_deg(fault.surface) if position_deg else 0.0
    return [(_hook(profile, "stuck_position_deg", fault, surface=fault.surface), where),
            (flag, 1.0)]


def check(faults, profile) -> None:
    """Refuse faults the aircraft has no hooks for (before anything runs)."""
    for fault in faults:
        for name in NEEDS[fault.kind]:
            _hook(profile, name, fault, surface=fault.surface or "", to="", term="",
                  **{"from": ""})
        if fault.kind == "actuator":
            for name, value in (("lag_radps", fault.lag_radps),
                                ("rate_limit_dps", fault.rate_limit_dps)):
                if value is not None:
                    _hook(profile, name, fault, surface=fault.surface)
        if fault.kind == "stuck":
            _stuck(fault, profile, None)


class FaultSchedule:
    """Applies faults to a :class:`~nfc.plant.sim.Simulation` when their time comes,
    and restores the nominal aircraft afterwards (:meth:`restore`)."""

    def __init__(self, faults, sim):
        check(faults, sim.profile)
        self.sim = sim
        stuck_in_place = [f for f in faults if f.kind == "stuck" and f.position_deg is None]
        self.initial = [f for f in faults if f.time_s <= 0.0 and f not in stuck_in_place]
        self._pending = sorted((f for f in faults if f not in self.initial),
                               key=lambda f: f.time_s)
        self._gusts = [f for f in faults if f.kind == "gust"]
        self._gust_set = tuple(sim.node(f"atmosphere/gust-{axis}-fps").set_double_value
                               for axis in ("north", "east", "down")) if self._gusts else ()
        self._saved = {}
        for fault in faults:  # fail now, not mid-run, on a property the model lacks
            for prop, _ in writes(fault, sim.profile, lambda s: 0.0):
                try:
                    self._saved[prop] = sim.node(prop).get_double_value()
                except ProfileError as exc:
                    raise ConfigError(f"{fault.where + ': ' if fault.where else ''}"
                                      f"{fault.describe()}: {exc}") from exc
        self._next()

    def _next(self) -> None:
        """The time of the next frame that has work: a pending fault, or every
        frame while a gust may blow."""
        pending = self._pending[0].time_s if self._pending else math.inf
        gusting = -math.inf if self._gusts else math.inf
        self.next_time_s = min(pending, gusting)

    def apply(self, fault: Fault) -> None:
        for prop, value in writes(fault, self.sim.profile, self.sim.surface_position_deg):
            self.sim.fdm[prop] = value

    def apply_initial(self) -> None:
        """Faults present from the start (before trimming)."""
        for fault in self.initial:
            if fault.kind == "wind":
                if fault.wind_mps[2]:
                    raise ConfigError(f"{fault.where + ': ' if fault.where else ''}a vertical "
                                      "wind cannot be trimmed in at t = 0; start it later")
                self.sim.wind_ned_mps = fault.wind_mps
            else:
                self.apply(fault)

    def apply_due(self, frame: int) -> None:
        """Before the step from frame ``frame`` (at t_k = k dt exactly) to the
        next: apply every pending fault whose time has come and set the gust
        wind for the coming frame (call while :attr:`next_time_s` <= t_k)."""
        time_s = frame * self.sim.dt_s
        while self._pending and self._pending[0].time_s <= time_s + 1e-9:
            fault = self._pending.pop(0)
            if fault.kind != "gust":
                self.apply(fault)
        if self._gusts:
            # JSBSim's models see the time at the end of the coming frame.
            t = (frame + 1) * self.sim.dt_s
            wind = [0.0, 0.0, 0.0]
            for fault in self._gusts:
                for i, v in enumerate(gust_mps(fault, t)):
                    wind[i] += v
            for set_value, v in zip(self._gust_set, wind):
                set_value(v / FT_M)
            self._gusts = [f for f in self._gusts if t < f.time_s + 2 * f.ramp_s + f.hold_s]
        self._next()

    def restore(self) -> None:
        """Put back every property a fault wrote, and no wind at initialisation."""
        for prop, value in self._saved.items():
            self.sim.fdm[prop] = value
        self.sim.wind_ned_mps = (0.0, 0.0, 0.0)

"""Faults and uncertainty applied to the aircraft in JSBSim; each fault type is one class.

Every fault changes the plant itself through properties of the JSBSim model
(the controller keeps its nominal B0 and P, as in section 2.5 of the paper):

================ ================================================================
fault (``type``) effect (from ``time_s`` on)
================ ================================================================
effectiveness    a surface's deflection seen by the aerodynamics scaled by
                 ``scale``: B = k B0 for that column (Case 1)
mixing           effective deflections M delta with M = I + dB (``delta_b``,
                 3x3 over elevator, aileron, rudder): B = B0 (I + dB) (Case 2)
stuck            a surface held at ``position_deg`` (default: where it is)
actuator         a slower actuator: ``lag_radps`` and/or ``rate_limit_dps``
aero_scale       one aerodynamic term scaled (``term``: one of the profile's
                 ``aero_scale_terms``, e.g. Cmq, Cnbeta)
cg               CG moved to ``xcg_mac`` (fraction of the chord)
mass             ``delta_kg`` added at the CG (inertias unchanged)
wind             constant wind ``north_mps``, ``east_mps``, ``down_mps``
gust             JSBSim's own 1 - cos gust (``atmosphere/cosine-gust/*``,
                 FGWinds) of ``magnitude_mps`` along ``direction`` (NED, frame
                 3 of FGWinds): ``ramp_s`` up, ``hold_s``, ``ramp_s`` down
turbulence       JSBSim's MIL-F-8785C Dryden turbulence, ``severity`` 1..7 (the
                 probability-of-exceedance level) with ``wind_20ft_mps``, seeded
================ ================================================================

Each class holds its fields with their constraints (pydantic; unknown keys
are refused), the profile hooks it needs, its checks against the aircraft
(:meth:`Fault.check`) and what it writes to JSBSim (:meth:`Fault.writes`).
:data:`AnyFault` is their union, discriminated by ``type``, as the scenario
reader reads it.  Importing this module imports neither JSBSim nor numba.

Which properties implement a fault is the aircraft profile's business
(``fault_hooks``, see :mod:`nfc.plant.profile`); wind, gusts and turbulence are
JSBSim's own atmosphere properties and work on every aircraft.  A fault the
aircraft has no hook for, an aerodynamic term the profile does not list, or a
stuck position beyond the surface's stops is refused before anything runs
(:func:`check`), with the fault's ``file:line``.

Faults at ``time_s = 0`` are part of the aircraft the run starts with: they
are applied before the trim (a constant wind is then trimmed in, i.e. the
initial airspeed is relative to the air) -- except a surface stuck "where it
is", which is stuck at its trimmed position in the first frame, and a gust,
which starts in the first frame.  Later faults are applied at the first frame
at or after their time (frame k is at k dt exactly), before the step from it:
they act from that frame's time on.

The gust is JSBSim's: started in the frame at ``t0`` (the first frame at or
after ``time_s``), the wind acting over the frame that starts at ``t`` is
``magnitude * shape(t - t0) * direction / |direction|`` with shape
``(1 - cos(pi tau / ramp)) / 2`` up, 1 for ``hold_s``, and
``(1 + cos(pi (tau - ramp - hold) / ramp)) / 2`` down.  Two deviations come
with JSBSim's implementation and are accepted: it ends the gust in the frame
in which its accumulated elapsed time passes ``2 ramp + hold``, so the last
frame of the decay may be 0 instead of at most
``magnitude (1 - cos(pi dt / ramp)) / 2``; and it has one cosine gust at a
time, so gusts of one scenario must not overlap (a gust starts two frames or
more after the previous one has ended).  The hand-written gust this replaces
was one frame earlier (it evaluated the shape at the end of each frame).
"""
from __future__ import annotations

import math
import re
from typing import Annotated, Callable, ClassVar, Literal, Union

from pydantic import AfterValidator, Field, PrivateAttr, model_validator

from ..errors import ConfigError, ProfileError
from ..io.schema import Model, integer, invalid, number, vector
from ..io.yamlio import located
from ..units import FT_M, LB_KG, frame_time_s
from .profile import SURFACE_NAMES

#: Largest factor on a surface's effectiveness, a mixing entry or an aerodynamic term.
MAX_SCALE = 10.0
#: Largest wind, gust or turbulence speed [m/s].
MAX_WIND_MPS = 100.0
#: Largest mass added or removed [kg].
MAX_MASS_KG = 100_000.0
#: JSBSim's total weight of the aircraft [lbf], its point masses included.
TOTAL_WEIGHT = "inertia/weight-lbs"
#: Largest turbulence seed (JSBSim takes an int).
MAX_SEED = 2**31 - 1

_TURB_MILSPEC = 3  # JSBSim tType: MIL-F-8785C (Dryden)
_GUST = "atmosphere/cosine-gust/"
_GUST_LOCAL_FRAME = 3  # FGWinds eGustFrame gfLocal: the direction is NED
_NED = ("north", "east", "down")
_TERM = re.compile(r"[A-Za-z][A-Za-z0-9_]*")

Surface = Literal["elevator", "aileron", "rudder"]
PositionDeg = Callable[[str], float]


def _term_name(term: str) -> str:
    if not _TERM.fullmatch(term):
        raise invalid(f"must be a term name of letters, digits and '_' (such as Cmq), "
                      f"got {term!r}")
    return term


def _not_zero(direction: tuple[float, ...]) -> tuple[float, ...]:
    if not any(direction):
        raise invalid("must not be zero, got [0, 0, 0]")
    return direction


class Fault(Model):
    """What every fault has: a start time, a location in its file, the profile hooks
    it needs (:attr:`hooks`) and the checks and writes of its type."""

    type: str
    time_s: number(ge=0) = 0.0
    #: Profile fault hooks (nfc.plant.profile.FAULT_HOOKS) the fault writes through.
    hooks: ClassVar[tuple[str, ...]] = ()
    _source: str | None = PrivateAttr(None)
    _line: int | None = PrivateAttr(None)
    _key: str | None = PrivateAttr(None)

    def __eq__(self, other: object) -> bool:  # where a fault was written is not what it is
        return type(other) is type(self) and self.__dict__ == other.__dict__

    __hash__ = Model.__hash__

    def at(self, source: str, line: int, key: str) -> Fault:
        """This fault, remembering that it is ``key`` at ``source:line``."""
        self._source, self._line, self._key = source, line, key
        return self

    @property
    def where(self) -> str:
        """``file:line`` of the fault, empty when built in code."""
        return f"{self._source}:{self._line}" if self._source else ""

    def fail(self, message: str) -> ConfigError:
        """A ConfigError at the fault's ``file:line`` (none when built in code)."""
        if self._source is None:
            return ConfigError(message)
        return located(ConfigError, self._source, self._line, message, self._key)

    def describe(self) -> str:
        return f"{self.type} at {self.time_s:g} s"

    @property
    def before_trim(self) -> bool:
        """True if the fault is part of the aircraft the run is trimmed with."""
        return self.time_s <= 0.0

    def needed_hooks(self) -> tuple[str, ...]:
        return self.hooks

    def hook(self, profile, name: str, **fields: str) -> str:
        """The property of the profile's hook ``name`` with ``fields`` filled in."""
        pattern = profile.fault_hooks.get(name)
        if pattern is None:
            raise self.fail(f"aircraft {profile.name} does not support fault '{self.type}' "
                            f"(its profile has no '{name}' fault hook)")
        return pattern.format(**fields)

    def check(self, profile) -> None:
        """Refuse the fault if ``profile``'s aircraft cannot take it (before anything runs)."""
        for name in self.needed_hooks():
            self.hook(profile, name, surface="", to="", term="", **{"from": ""})

    def writes(self, profile, position_deg: PositionDeg | None = None
               ) -> list[tuple[str, float]]:
        """(property, value) pairs that put the fault into the model; ``position_deg``
        gives a surface's current deflection [deg] (for a surface stuck where it is)."""
        raise NotImplementedError

    def apply(self, sim) -> None:
        for prop, value in self.writes(sim.profile, sim.surface_position_deg):
            sim.fdm[prop] = value

    def apply_before_trim(self, sim) -> None:
        """Put a fault of the initial aircraft into ``sim`` (before it is trimmed)."""
        self.apply(sim)


class _SurfaceFault(Fault):
    surface: Surface

    def describe(self) -> str:
        return f"{self.type} {self.surface} at {self.time_s:g} s"


class EffectivenessFault(_SurfaceFault):
    """Case 1 of section 2.5: B = k B0 for the surface's column."""

    type: Literal["effectiveness"] = "effectiveness"
    scale: number(ge=0, le=MAX_SCALE)
    hooks: ClassVar[tuple[str, ...]] = ("effectiveness",)

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, "effectiveness", to=self.surface,
                           **{"from": self.surface}), self.scale)]


class MixingFault(Fault):
    """Case 2 of section 2.5: effective deflections (I + dB) delta."""

    type: Literal["mixing"] = "mixing"
    delta_b: vector(3, vector(3, number(ge=-MAX_SCALE, le=MAX_SCALE)))
    hooks: ClassVar[tuple[str, ...]] = ("effectiveness",)

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, "effectiveness", to=to, **{"from": fr}),
                 (1.0 if i == j else 0.0) + self.delta_b[i][j])
                for i, to in enumerate(SURFACE_NAMES) for j, fr in enumerate(SURFACE_NAMES)]


class StuckFault(_SurfaceFault):
    """A surface held at ``position_deg`` or, without it, where it is."""

    type: Literal["stuck"] = "stuck"
    position_deg: number(ge=-180, le=180) | None = None
    hooks: ClassVar[tuple[str, ...]] = ("stuck",)

    @property
    def before_trim(self) -> bool:
        return self.time_s <= 0.0 and self.position_deg is not None

    def check(self, profile) -> None:
        super().check(profile)
        if self.position_deg is None:
            return
        if "stuck_position_deg" not in profile.fault_hooks:
            raise self.fail(f"aircraft {profile.name} can hold a surface only where it is: "
                            "remove position_deg")
        lo, hi = profile.surfaces[self.surface].limits_deg
        if not lo <= self.position_deg <= hi:
            raise self.fail(f"'position_deg' {self.position_deg:g} deg is beyond the "
                            f"{self.surface}'s stops [{lo:g}, {hi:g}] deg")

    def writes(self, profile, position_deg=None):
        flag = self.hook(profile, "stuck", surface=self.surface)
        if "stuck_position_deg" not in profile.fault_hooks:
            return [(flag, 1.0)]
        held = self.position_deg
        if held is None:
            held = position_deg(self.surface) if position_deg else 0.0
        return [(self.hook(profile, "stuck_position_deg", surface=self.surface), held),
                (flag, 1.0)]


class ActuatorFault(_SurfaceFault):
    """A slower actuator: a lower bandwidth and/or a lower rate limit."""

    type: Literal["actuator"] = "actuator"
    lag_radps: number(gt=0, le=1e4) | None = None
    rate_limit_dps: number(gt=0, le=1e4) | None = None

    @model_validator(mode="after")
    def _changes_something(self) -> ActuatorFault:
        if self.lag_radps is None and self.rate_limit_dps is None:
            raise invalid("needs lag_radps and/or rate_limit_dps")
        return self

    def _values(self) -> dict[str, float]:
        return {name: value for name, value in (("lag_radps", self.lag_radps),
                                                ("rate_limit_dps", self.rate_limit_dps))
                if value is not None}

    def needed_hooks(self) -> tuple[str, ...]:
        return tuple(self._values())

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, name, surface=self.surface), value)
                for name, value in self._values().items()]


class AeroScaleFault(Fault):
    """One aerodynamic term of the model scaled (``aero/scale/<term>`` on the F-16)."""

    type: Literal["aero_scale"] = "aero_scale"
    term: Annotated[str, AfterValidator(_term_name)]
    scale: number(ge=0, le=MAX_SCALE)
    hooks: ClassVar[tuple[str, ...]] = ("aero_scale",)

    def describe(self) -> str:
        return f"{self.type} {self.term} at {self.time_s:g} s"

    def check(self, profile) -> None:
        super().check(profile)
        if self.term not in profile.aero_scale_terms:
            raise self.fail(f"aircraft {profile.name} has no aero_scale term {self.term!r} "
                            f"(its profile lists: {', '.join(profile.aero_scale_terms)})")

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, "aero_scale", term=self.term), self.scale)]


class CgFault(Fault):
    """The centre of gravity moved to ``xcg_mac`` (fraction of the mean chord)."""

    type: Literal["cg"] = "cg"
    xcg_mac: number(ge=0, le=1)
    hooks: ClassVar[tuple[str, ...]] = ("xcg_mac",)

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, "xcg_mac"), self.xcg_mac)]


class MassFault(Fault):
    """``delta_kg`` added at the CG as a point mass (inertias unchanged)."""

    type: Literal["mass"] = "mass"
    delta_kg: number(ge=-MAX_MASS_KG, le=MAX_MASS_KG)
    hooks: ClassVar[tuple[str, ...]] = ("payload_lbs",)

    def writes(self, profile, position_deg=None):
        return [(self.hook(profile, "payload_lbs"), self.delta_kg / LB_KG)]

    def check_mass(self, sim) -> None:
        """Refuse the fault if it leaves the aircraft ``sim`` loaded no positive mass
        (JSBSim would trim and fly it).  The fault replaces the payload point mass,
        so the total is the loaded weight without it, plus ``delta_kg``."""
        payload_lbs = sim.node(self.hook(sim.profile, "payload_lbs")).get_double_value()
        loaded_kg = (sim.node(TOTAL_WEIGHT).get_double_value() - payload_lbs) * LB_KG
        if loaded_kg + self.delta_kg <= 0.0:
            raise self.fail(f"'delta_kg' {self.delta_kg:g} kg leaves aircraft "
                            f"{sim.profile.name} a total mass of "
                            f"{loaded_kg + self.delta_kg:g} kg: it must stay above 0 "
                            f"(the aircraft is {loaded_kg:g} kg)")


WindMps = number(ge=-MAX_WIND_MPS, le=MAX_WIND_MPS)


class WindFault(Fault):
    """A constant wind (NED, the direction it blows towards) [m/s]."""

    type: Literal["wind"] = "wind"
    north_mps: WindMps = 0.0
    east_mps: WindMps = 0.0
    down_mps: WindMps = 0.0

    @property
    def wind_mps(self) -> tuple[float, float, float]:
        return (self.north_mps, self.east_mps, self.down_mps)

    def writes(self, profile, position_deg=None):
        return [(f"atmosphere/wind-{axis}-fps", v / FT_M) for axis, v in zip(_NED, self.wind_mps)]

    def apply_before_trim(self, sim) -> None:
        """Trimmed in: the initial airspeed is relative to the air."""
        if self.down_mps:
            raise self.fail("a vertical wind cannot be trimmed in at t = 0; start it later")
        sim.wind_ned_mps = self.wind_mps


class GustFault(Fault):
    """JSBSim's 1 - cos gust (FGWinds' cosine gust; see the module docstring)."""

    type: Literal["gust"] = "gust"
    magnitude_mps: number(gt=0, le=MAX_WIND_MPS)
    direction: Annotated[vector(3), AfterValidator(_not_zero)]
    ramp_s: number(gt=0) = 1.0
    hold_s: number(ge=0) = 0.0

    @property
    def end_s(self) -> float:
        """When the gust has blown over [s]."""
        return self.time_s + 2 * self.ramp_s + self.hold_s

    @property
    def before_trim(self) -> bool:
        return False

    def writes(self, profile, position_deg=None):
        norm = math.hypot(*self.direction)
        return _gust_writes(self.ramp_s, self.hold_s, self.magnitude_mps / FT_M) + [
            (f"{_GUST}{axis}-velocity-ft_sec", c / norm) for axis, c in zip("XYZ", self.direction)
        ] + [(_GUST + "frame", _GUST_LOCAL_FRAME), (_GUST + "start", 1)]

    @staticmethod
    def calm(sim) -> None:
        """End a gust that may still blow.  FGWinds ends a gust -- zeroes its wind and
        forgets its direction, which the next gust would otherwise reuse -- only in a
        frame in which its elapsed time passes its durations; with negative durations
        and no magnitude that is the next frame, which is held (no time passes)."""
        for prop, value in _gust_writes(-1.0, -1.0, 0.0) + [(_GUST + "start", 1)]:
            sim.fdm[prop] = value
        sim.held_frame()


def _gust_writes(ramp_s: float, hold_s: float, magnitude_fps: float) -> list[tuple[str, float]]:
    return [(_GUST + "startup-duration-sec", ramp_s), (_GUST + "steady-duration-sec", hold_s),
            (_GUST + "end-duration-sec", ramp_s), (_GUST + "magnitude-ft_sec", magnitude_fps)]


class TurbulenceFault(Fault):
    """JSBSim's MIL-F-8785C Dryden turbulence, seeded."""

    type: Literal["turbulence"] = "turbulence"
    severity: integer(ge=1, le=7)
    wind_20ft_mps: number(ge=0, le=MAX_WIND_MPS)
    seed: integer(ge=0, le=MAX_SEED) = 0

    def writes(self, profile, position_deg=None):
        return [("atmosphere/randomseed", self.seed), ("atmosphere/turb-type", _TURB_MILSPEC),
                ("atmosphere/turbulence/milspec/windspeed_at_20ft_AGL-fps",
                 self.wind_20ft_mps / FT_M),
                ("atmosphere/turbulence/milspec/severity", self.severity)]


FAULT_CLASSES = (EffectivenessFault, MixingFault, StuckFault, ActuatorFault, AeroScaleFault,
                 CgFault, MassFault, WindFault, GustFault, TurbulenceFault)
#: The ``type`` of each fault class, in the order of the table above.
FAULT_TYPES = tuple(cls.model_fields["type"].default for cls in FAULT_CLASSES)
#: One fault as written in a scenario: the class is chosen by ``type``.
AnyFault = Annotated[Union[FAULT_CLASSES], Field(discriminator="type")]


def check(faults, profile) -> None:
    """Refuse faults the aircraft cannot take (before anything runs)."""
    for fault in faults:
        fault.check(profile)


def _check_gusts(faults, dt_s: float) -> None:
    """JSBSim has one cosine gust: refuse a gust that starts before the previous has
    ended (two frames of margin for the frame on which each starts and ends)."""
    gusts = sorted((f for f in faults if isinstance(f, GustFault)), key=lambda f: f.time_s)
    for earlier, later in zip(gusts, gusts[1:]):
        if later.time_s < earlier.end_s + 2 * dt_s:
            raise later.fail(f"the gust at {later.time_s:g} s starts before the gust at "
                             f"{earlier.time_s:g} s has ended (JSBSim blows one cosine gust "
                             f"at a time): start it at {earlier.end_s + 2 * dt_s:g} s or later")


class FaultSchedule:
    """Applies faults to a :class:`~nfc.plant.sim.Simulation` when their time comes,
    and restores the nominal aircraft afterwards (:meth:`restore`)."""

    def __init__(self, faults, sim):
        check(faults, sim.profile)
        _check_gusts(faults, sim.dt_s)
        self.sim = sim
        self.initial = [f for f in faults if f.before_trim]
        self._pending = sorted((f for f in faults if not f.before_trim), key=lambda f: f.time_s)
        self._gusts = any(isinstance(f, GustFault) for f in faults)
        self._saved = {}
        for fault in faults:  # fail now, not mid-run, on a property the model lacks
            for prop, _ in fault.writes(sim.profile, lambda s: 0.0):
                try:
                    self._saved[prop] = sim.node(prop).get_double_value()
                except ProfileError as exc:
                    raise fault.fail(f"{fault.describe()}: {exc}") from exc
            if isinstance(fault, MassFault):
                fault.check_mass(sim)
        self._next()

    def _next(self) -> None:
        """The time of the next frame that has work: the next pending fault."""
        self.next_time_s = self._pending[0].time_s if self._pending else math.inf

    def apply_initial(self) -> None:
        """Faults present from the start (before trimming)."""
        for fault in self.initial:
            fault.apply_before_trim(self.sim)

    def apply_due(self, frame: int) -> None:
        """Before the step from frame ``frame`` (at t_k, :func:`~nfc.units.frame_time_s`) to the
        next, apply every pending fault whose time has come (call while
        :attr:`next_time_s` <= t_k)."""
        time_s = frame_time_s(frame, self.sim.dt_s)
        while self._pending and self._pending[0].time_s <= time_s + 1e-9:
            self._pending.pop(0).apply(self.sim)
        self._next()

    def restore(self) -> None:
        """Put back every property a fault wrote, no gust, and no wind at initialisation."""
        if self._gusts:
            GustFault.calm(self.sim)
        for prop, value in self._saved.items():
            self.sim.fdm[prop] = value
        self.sim.wind_ned_mps = (0.0, 0.0, 0.0)

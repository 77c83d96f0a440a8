"""Aircraft profiles: how nfc talks to one JSBSim aircraft.

A profile is a small YAML file in ``aircraft/`` naming the JSBSim model, the
properties the driver writes (surface commands, throttle) and reads (surface
positions, extra read-outs), their units and limits, and the range of the
aerodynamic data.  Everything else the driver needs (body velocities, rates,
attitude, position) is read from JSBSim's standard properties, so swapping in
another aircraft means writing one of these files::

    name: c172x
    description: Cessna 172 of the JSBSim distribution
    model: c172x
    aircraft_dir: jsbsim          # the wheel's stock aircraft; or a path relative to this file
    surfaces:
      elevator: {command: fcs/elevator-cmd-norm, command_unit: norm, norm_deg: [-28, 23],
                 position: fcs/elevator-pos-rad, position_unit: rad, limits_deg: [-19.5, 19.5]}
      ...
    throttle: fcs/throttle-cmd-norm
    readouts: {lef_deg: {property: fcs/lef-pos-deg}}
    envelope: {alpha_deg: [-20, 90], beta_deg: [-30, 30]}
    set: {fcs/mixture-cmd-norm: 1}
    engine_steady_state: true
    fault_hooks: {stuck: fcs/{surface}-actuator/malfunction/fail_stuck}
    aero_scale_terms: []          # the terms an aero_scale fault may scale (with its hook)
    substeps: 1                   # JSBSim integration steps per controller frame (default 1)

Surface units: ``deg``, ``rad``, or ``norm`` — a normalised value mapped
zero-centred onto the deflections ``norm_deg: [at -1, at +1]`` (JSBSim's
``aerosurface_scale``).  Positive deflections follow the aircraft's own sign
convention; controllers designed on the profile's linearization do not care.

Every property name (commands, positions, throttle, read-outs, ``set``) must
match :data:`PROPERTY_PATH`, and each fault hook of :data:`FAULT_HOOKS` may use
only its own placeholders, so that JSBSim never sees a name it cannot take (it
aborts the process on some) and a fault cannot reach an arbitrary property.
No property nfc writes (commands, throttle, ``set``, fault hooks with every
value of their placeholders) may be one of :data:`EXECUTIVE_PROPERTIES`.
``substeps`` (an integer from 1 to :data:`MAX_SUBSTEPS`, default 1) is the
aircraft's default integration: JSBSim integrates that many steps of
``dt_s / substeps`` per controller frame (:class:`~nfc.plant.sim.Simulation`).  A
scenario's ``substeps:`` overrides it, and ``--substeps`` on the command line
overrides both (docs/model.md, "Integration").

The file is read by :func:`nfc.io.yamlio.load_yaml` and checked by the pydantic
model ``_ProfileFile``; every problem is a :class:`~nfc.errors.ProfileError`
of one line ``file:line: ...`` naming the key.
"""
from __future__ import annotations

import functools
import hashlib
import itertools
import math
import re
import string
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Annotated, Literal

from pydantic import AfterValidator, Field, create_model, model_validator

from ..errors import ProfileError
from ..io import yamlio
from ..io.schema import Model, Number, integer, invalid, number, validate, vector
from ..resources import AIRCRAFT_ROOT

SURFACE_NAMES = ("elevator", "aileron", "rudder")
#: Property patterns a profile may give for faults (see :mod:`nfc.plant.faults`), each
#: with the placeholders it may use: ``{surface}``, ``{to}``/``{from}`` (surfaces) and
#: ``{term}`` (one of the profile's ``aero_scale_terms``) are filled in.
FAULT_HOOKS: dict[str, tuple[str, ...]] = {
    "effectiveness": ("to", "from"), "stuck": ("surface",), "stuck_position_deg": ("surface",),
    "lag_radps": ("surface",), "rate_limit_dps": ("surface",), "aero_scale": ("term",),
    "xcg_mac": (), "payload_lbs": ()}
UNITS = ("deg", "rad", "norm")
#: Largest surface deflection, norm_deg end or position limit [deg].
MAX_DEFLECTION_DEG = 180.0
#: Largest actuator rate limit [deg/s] and bandwidth [rad/s].
MAX_RATE_DPS = 1e4
MAX_LAG_RADPS = 1e4
#: Most JSBSim integration steps per controller frame.
MAX_SUBSTEPS = 64

#: A JSBSim property path: names (a letter or '_', then letters, digits, '_', '-',
#: '.'), each with an optional [index], joined by '/'; so no '..' segment, no spaces.
_NAME = r"[A-Za-z_][A-Za-z0-9_\-.]*(?:\[[0-9]+\])?"
PROPERTY_PATH = re.compile(rf"{_NAME}(?:/{_NAME})*")
#: Properties of JSBSim's executive that act when written instead of holding a value:
#: they trim, linearize, reset, pause or stop the run, hold the aircraft down or write
#: files (simulation/do_linearization writes one into the working directory, or
#: crashes the process; simulation/write-state-file one into JSBSim's own directory).
#: nfc trims, linearizes, steps and writes its files itself: a profile may not write them.
EXECUTIVE_PROPERTIES = frozenset({
    "simulation/do_simple_trim", "simulation/do_linearization", "simulation/reset",
    "simulation/terminate", "simulation/pause", "simulation/write-state-file",
    "simulation/force-output", "forces/hold-down"})
_INDEX_ZERO = re.compile(r"\[0+\](?=/|$)")  # name[0] is the property name


@dataclass(frozen=True)
class Surface:
    """One control surface: the property written, the property read, limits.

    ``limits_deg`` are the position limits [deg]; ``rate_limit_dps`` the rate
    limit [deg/s] and ``lag_radps`` the bandwidth of a first-order actuator
    [rad/s], each ``None`` if the aircraft has none (the lag is used by the
    linear plant, which appends it to the linearization).
    """

    name: str
    command: str
    position: str
    command_unit: str = "deg"
    position_unit: str = "deg"
    norm_deg: tuple[float, float] | None = None
    limits_deg: tuple[float, float] = (-math.inf, math.inf)
    rate_limit_dps: float | None = None
    lag_radps: float | None = None

    def to_command(self, deg: float) -> float:
        """The value to write for a commanded deflection ``deg`` [deg]."""
        return _from_deg(deg, self.command_unit, self.norm_deg)

    def from_position(self, value: float) -> float:
        """The deflection [deg] for a value read from the position property."""
        return _to_deg(value, self.position_unit, self.norm_deg)


def _from_deg(deg: float, unit: str, norm_deg) -> float:
    if unit == "deg":
        return deg
    if unit == "rad":
        return math.radians(deg)
    lo, hi = norm_deg
    return deg / hi if deg >= 0 else -deg / lo


def _to_deg(value: float, unit: str, norm_deg) -> float:
    if unit == "deg":
        return value
    if unit == "rad":
        return math.degrees(value)
    lo, hi = norm_deg
    return value * hi if value >= 0 else -value * lo


@dataclass(frozen=True)
class Readout:
    """An extra per-frame output: ``column = scale * property``."""

    property: str
    scale: float = 1.0


@dataclass(frozen=True)
class AircraftProfile:
    """Everything the driver needs to know about one JSBSim aircraft."""

    name: str
    model: str
    aircraft_dir: Path
    surfaces: dict[str, Surface]
    throttle: str
    description: str = ""
    readouts: dict[str, Readout] = field(default_factory=dict)
    alpha_range_deg: tuple[float, float] = (-90.0, 90.0)
    beta_range_deg: tuple[float, float] = (-90.0, 90.0)
    set_properties: dict[str, float] = field(default_factory=dict)
    engine_steady_state: bool = False
    fault_hooks: dict[str, str] = field(default_factory=dict)
    aero_scale_terms: tuple[str, ...] = ()
    #: JSBSim integration steps per controller frame, the aircraft's default.
    substeps: int = 1
    source: Path | None = None


def _property_path(text: str) -> str:
    if not PROPERTY_PATH.fullmatch(text) or "/../" in f"/{text}/":
        raise invalid("must be a JSBSim property path (names of letters, digits, '_', '-' "
                      f"and '.', each with an optional [index], joined by '/'), got {text!r}")
    return text


def _hook(placeholders: tuple[str, ...]):
    """A fault hook pattern: a property path with only ``placeholders`` in braces."""
    def check(text: str) -> str:
        try:
            parts = list(string.Formatter().parse(text))
        except ValueError as exc:
            raise invalid(f"is not a property pattern ({exc}), got {text!r}") from None
        for _, field, spec, conversion in parts:
            if field is not None and (field not in placeholders or spec or conversion):
                allowed = ", ".join(f"{{{name}}}" for name in placeholders) or "none"
                raise invalid(f"may use only the placeholders {allowed}, got {text!r}")
        _property_path(text.format(**{name: "x" for name in placeholders}))
        return text
    return Annotated[str, AfterValidator(check)] | None


def _increasing(pair: tuple[float, float]) -> tuple[float, float]:
    if not pair[0] < pair[1]:
        raise invalid(f"must have low < high, got [{pair[0]:g}, {pair[1]:g}]")
    return pair


def _interval(limit: float):
    """[low, high] with -limit <= low < high <= limit."""
    return Annotated[vector(2, number(ge=-limit, le=limit)), AfterValidator(_increasing)]


PropertyPath = Annotated[str, AfterValidator(_property_path)]
Angle = _interval(MAX_DEFLECTION_DEG)
Flag = Annotated[bool, Field(strict=True)]
#: JSBSim integration steps per controller frame (also a scenario's ``substeps:``).
Substeps = integer(ge=1, le=MAX_SUBSTEPS)


class _SurfaceFile(Model):
    command: PropertyPath
    position: PropertyPath
    command_unit: Literal[UNITS] = "deg"
    position_unit: Literal[UNITS] = "deg"
    norm_deg: Angle | None = None
    limits_deg: Angle = (-math.inf, math.inf)
    rate_limit_dps: number(gt=0, le=MAX_RATE_DPS) | None = None
    lag_radps: number(gt=0, le=MAX_LAG_RADPS) | None = None

    @model_validator(mode="after")
    def _norm_range(self) -> _SurfaceFile:
        norm = self.norm_deg
        if "norm" in (self.command_unit, self.position_unit) and (
                norm is None or not norm[0] < 0 < norm[1]):
            raise invalid("uses unit 'norm' and needs norm_deg: [deflection at -1 (< 0), "
                          "at +1 (> 0)]", "norm_deg")
        return self


class _Surfaces(Model):
    elevator: _SurfaceFile
    aileron: _SurfaceFile
    rudder: _SurfaceFile


class _Readout(Model):
    property: PropertyPath
    scale: Number = 1.0


class _Envelope(Model):
    alpha_deg: _interval(180.0) = (-90.0, 90.0)
    beta_deg: _interval(90.0) = (-90.0, 90.0)


_FaultHooks = create_model("_FaultHooks", __base__=Model, **{
    name: (_hook(placeholders), None) for name, placeholders in FAULT_HOOKS.items()})


def _fillings(placeholders: tuple[str, ...], terms: tuple[str, ...]) -> Iterator[dict]:
    """Every value of a hook's placeholders: the surfaces, or the aero_scale terms."""
    choices = [terms if name == "term" else SURFACE_NAMES for name in placeholders]
    for values in itertools.product(*choices):
        yield dict(zip(placeholders, values))


class _ProfileFile(Model):
    """An aircraft profile file as written (module docstring)."""

    name: str
    description: str = ""
    model: Annotated[str, Field(pattern=r"^[A-Za-z0-9_][A-Za-z0-9_.\-]*$")]
    aircraft_dir: str
    surfaces: _Surfaces
    throttle: PropertyPath
    readouts: dict[str, _Readout] = {}
    envelope: _Envelope = _Envelope()
    set_properties: dict[PropertyPath, Number] = Field({}, alias="set")
    engine_steady_state: Flag = False
    fault_hooks: _FaultHooks = _FaultHooks()
    aero_scale_terms: tuple[Annotated[str, Field(pattern=r"^[A-Za-z][A-Za-z0-9_]*$")], ...] = ()
    substeps: Substeps = 1

    @model_validator(mode="after")
    def _terms_of_the_hook(self) -> _ProfileFile:
        if self.fault_hooks.aero_scale is not None and not self.aero_scale_terms:
            raise invalid("must list the terms the aero_scale fault hook may scale",
                          "aero_scale_terms")
        return self

    @model_validator(mode="after")
    def _no_executive_command(self) -> _ProfileFile:
        for at, prop in self._written():
            if _INDEX_ZERO.sub("", prop) in EXECUTIVE_PROPERTIES:
                raise invalid(f"must not write {prop!r}, a command of JSBSim's executive (it "
                              "trims, linearizes, resets, pauses, stops or writes files); nfc "
                              "runs JSBSim itself", *at)
        return self

    def _written(self) -> Iterator[tuple[tuple[str, ...], str]]:
        """(location, property) of every property nfc writes through the profile."""
        for name in SURFACE_NAMES:
            yield ("surfaces", name, "command"), getattr(self.surfaces, name).command
        yield ("throttle",), self.throttle
        for prop in self.set_properties:
            yield ("set", prop), prop
        for hook, placeholders in FAULT_HOOKS.items():
            pattern = getattr(self.fault_hooks, hook)
            for fill in _fillings(placeholders, self.aero_scale_terms) if pattern else ():
                yield ("fault_hooks", hook), pattern.format(**fill)


def available_profiles(root: Path = AIRCRAFT_ROOT) -> list[str]:
    """Names of the profiles shipped in ``aircraft/``."""
    return sorted(p.stem for p in root.glob("*.yaml"))


def load_profile(name_or_path: str | Path, root: Path = AIRCRAFT_ROOT) -> AircraftProfile:
    """Load a profile by name (``aircraft/<name>.yaml``) or by path."""
    path = Path(name_or_path)
    if path.suffix not in (".yaml", ".yml"):
        path = root / f"{name_or_path}.yaml"
        if not path.is_file():
            raise ProfileError(f"unknown aircraft '{name_or_path}' (available: "
                               f"{', '.join(available_profiles(root)) or 'none'})")
    try:
        digest = hashlib.sha256(path.read_bytes()).hexdigest()
    except OSError:  # let the loader name the problem
        return parse_profile(yamlio.load_yaml(path, error=ProfileError), path)
    return _parsed(path, path.resolve(), digest)


@functools.lru_cache(maxsize=32)
def _parsed(path: Path, resolved: Path, digest: str) -> AircraftProfile:
    """The profile at ``path`` (``resolved``) with contents of SHA-256 ``digest``,
    parsed once per process: a sweep loads a simulation per run, and parsing the YAML
    with its line numbers took a fifth of an envelope run's wall time.  A
    profile is never mutated, so every caller can share it; an edited file is parsed
    again."""
    return parse_profile(yamlio.load_yaml(path, error=ProfileError), path)


def parse_profile(doc: yamlio.LocatedDict, path: Path) -> AircraftProfile:
    """Build an :class:`AircraftProfile` from a loaded YAML mapping."""
    spec = validate(_ProfileFile, doc, ProfileError, "aircraft profile")
    return AircraftProfile(
        name=spec.name,
        description=spec.description,
        model=spec.model,
        aircraft_dir=_aircraft_dir(spec.aircraft_dir, path),
        surfaces={name: Surface(name=name, **dict(getattr(spec.surfaces, name)))
                  for name in SURFACE_NAMES},
        throttle=spec.throttle,
        readouts={column: Readout(r.property, r.scale) for column, r in spec.readouts.items()},
        alpha_range_deg=spec.envelope.alpha_deg,
        beta_range_deg=spec.envelope.beta_deg,
        set_properties=dict(spec.set_properties),
        engine_steady_state=spec.engine_steady_state,
        fault_hooks=spec.fault_hooks.model_dump(exclude_none=True),
        aero_scale_terms=spec.aero_scale_terms,
        substeps=spec.substeps,
        source=path,
    )


def _aircraft_dir(text: str, profile_path: Path) -> Path:
    if text == "jsbsim":
        import jsbsim

        return Path(jsbsim.get_default_root_dir()) / "aircraft"
    return (profile_path.parent / text).resolve()

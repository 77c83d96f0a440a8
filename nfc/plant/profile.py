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

Surface units: ``deg``, ``rad``, or ``norm`` — a normalised value mapped
zero-centred onto the deflections ``norm_deg: [at -1, at +1]`` (JSBSim's
``aerosurface_scale``).  Positive deflections follow the aircraft's own sign
convention; controllers designed on the profile's linearization do not care.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

from ..errors import ProfileError
from ..resources import AIRCRAFT_ROOT
from ..io import yamlio

SURFACE_NAMES = ("elevator", "aileron", "rudder")
#: Property patterns a profile may give for faults (see :mod:`nfc.plant.faults`):
#: ``{surface}``, ``{to}``/``{from}`` (surfaces) and ``{term}`` are filled in.
FAULT_HOOKS = ("effectiveness", "stuck", "stuck_position_deg", "lag_radps", "rate_limit_dps",
               "aero_scale", "xcg_mac", "payload_lbs")
UNITS = ("deg", "rad", "norm")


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
    source: Path | None = None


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
    return parse_profile(yamlio.load_yaml(path, error=ProfileError), path)


_V = yamlio.Validator(ProfileError)
_SURFACE_OPTIONAL = ("command_unit", "position_unit", "norm_deg", "limits_deg",
                     "rate_limit_dps", "lag_radps")
_UNLIMITED = (-math.inf, math.inf)
_ANY_ANGLE_DEG = (-90.0, 90.0)


def parse_profile(doc: yamlio.LocatedDict, path: Path) -> AircraftProfile:
    """Build an :class:`AircraftProfile` from a loaded YAML mapping."""
    _V.check_keys(doc, required=("name", "model", "aircraft_dir", "surfaces", "throttle"),
                  optional=("description", "readouts", "envelope", "set",
                            "engine_steady_state", "fault_hooks"), context="aircraft profile")
    surfaces_doc = _V.mapping(doc, "surfaces")
    _V.check_keys(surfaces_doc, required=SURFACE_NAMES, context="surfaces")
    envelope = _optional_block(doc, "envelope", ("alpha_deg", "beta_deg"))
    readouts_doc = _V.mapping(doc, "readouts", default={})
    readouts = {}
    for column in readouts_doc:
        spec = _V.mapping(readouts_doc, column)
        _V.check_keys(spec, required=("property",), optional=("scale",),
                      context=f"readout {column}")
        readouts[column] = Readout(_V.string(spec, "property"),
                                   _V.number(spec, "scale", default=1.0))
    set_doc = _V.mapping(doc, "set", default={})
    hooks_doc = _optional_block(doc, "fault_hooks", FAULT_HOOKS)
    return AircraftProfile(
        name=_V.string(doc, "name"),
        description=_V.string(doc, "description", default=""),
        model=_V.string(doc, "model"),
        aircraft_dir=_aircraft_dir(_V.string(doc, "aircraft_dir"), path),
        surfaces={name: _surface(surfaces_doc, name) for name in SURFACE_NAMES},
        throttle=_V.string(doc, "throttle"),
        readouts=readouts,
        alpha_range_deg=_V.interval(envelope, "alpha_deg", default=_ANY_ANGLE_DEG),
        beta_range_deg=_V.interval(envelope, "beta_deg", default=_ANY_ANGLE_DEG),
        set_properties={k: _V.number(set_doc, k) for k in set_doc},
        engine_steady_state=_V.boolean(doc, "engine_steady_state", default=False),
        fault_hooks={k: _V.string(hooks_doc, k) for k in hooks_doc},
        source=path,
    )


def _optional_block(doc, key: str, allowed) -> dict:
    """The optional mapping ``key`` (empty if absent), its keys among ``allowed``."""
    block = _V.mapping(doc, key, default={})
    if block:
        _V.check_keys(block, optional=allowed, context=key)
    return block


def _surface(surfaces_doc, name: str) -> Surface:
    doc = _V.mapping(surfaces_doc, name)
    _V.check_keys(doc, required=("command", "position"), optional=_SURFACE_OPTIONAL,
                  context=f"surface {name}")
    units = {key: _V.choice(doc, key, UNITS, default="deg")
             for key in ("command_unit", "position_unit")}
    norm = _V.interval(doc, "norm_deg", default=None)
    if "norm" in units.values() and (norm is None or not norm[0] < 0 < norm[1]):
        raise ProfileError(f"{_V.where(doc, 'norm_deg')}: surface {name} uses unit 'norm' and "
                           "needs norm_deg: [deflection at -1 (< 0), at +1 (> 0)]")
    return Surface(name=name, command=_V.string(doc, "command"),
                   position=_V.string(doc, "position"),
                   command_unit=units["command_unit"], position_unit=units["position_unit"],
                   norm_deg=norm, limits_deg=_V.interval(doc, "limits_deg", default=_UNLIMITED),
                   rate_limit_dps=_V.positive_number(doc, "rate_limit_dps", default=None),
                   lag_radps=_V.positive_number(doc, "lag_radps", default=None))


def _aircraft_dir(text: str, profile_path: Path) -> Path:
    if text == "jsbsim":
        import jsbsim

        return Path(jsbsim.get_default_root_dir()) / "aircraft"
    return (profile_path.parent / text).resolve()

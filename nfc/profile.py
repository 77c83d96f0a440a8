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

from .errors import ProfileError
from . import yamlio

SURFACE_NAMES = ("elevator", "aileron", "rudder")
#: Property patterns a profile may give for faults (see :mod:`nfc.faults`):
#: ``{surface}``, ``{to}``/``{from}`` (surfaces) and ``{term}`` are filled in.
FAULT_HOOKS = ("effectiveness", "stuck", "stuck_position_deg", "lag_radps", "rate_limit_dps",
               "aero_scale", "xcg_mac", "payload_lbs")
UNITS = ("deg", "rad", "norm")
AIRCRAFT_ROOT = Path(__file__).resolve().parents[1] / "aircraft"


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


_E = {"error": ProfileError}
_SURFACE_OPTIONAL = ("command_unit", "position_unit", "norm_deg", "limits_deg",
                     "rate_limit_dps", "lag_radps")


def parse_profile(doc: yamlio.LocatedDict, path: Path) -> AircraftProfile:
    """Build an :class:`AircraftProfile` from a loaded YAML mapping."""
    yamlio.check_keys(doc, required=("name", "model", "aircraft_dir", "surfaces", "throttle"),
                      optional=("description", "readouts", "envelope", "set",
                                "engine_steady_state", "fault_hooks"), context="aircraft profile",
                      **_E)
    surfaces_doc = yamlio.get_mapping(doc, "surfaces", **_E)
    yamlio.check_keys(surfaces_doc, required=SURFACE_NAMES, context="surfaces", **_E)
    envelope = yamlio.get_mapping(doc, "envelope", default={}, **_E)
    if envelope:
        yamlio.check_keys(envelope, optional=("alpha_deg", "beta_deg"), context="envelope", **_E)
    readouts = {}
    for column, spec in yamlio.get_mapping(doc, "readouts", default={}, **_E).items():
        spec = yamlio.get_mapping(doc["readouts"], column, **_E)
        yamlio.check_keys(spec, required=("property",), optional=("scale",),
                          context=f"readout {column}", **_E)
        readouts[column] = Readout(yamlio.get_string(spec, "property", **_E),
                                   yamlio.get_number(spec, "scale", default=1.0, **_E))
    set_doc = yamlio.get_mapping(doc, "set", default={}, **_E)
    hooks_doc = yamlio.get_mapping(doc, "fault_hooks", default={}, **_E)
    if hooks_doc:
        yamlio.check_keys(hooks_doc, optional=FAULT_HOOKS, context="fault_hooks", **_E)
    steady = doc.get("engine_steady_state", False)
    if not isinstance(steady, bool):
        raise ProfileError(f"{yamlio.where(doc, 'engine_steady_state')}: engine_steady_state must "
                           f"be true or false, got {yamlio.format_value(steady)}")
    return AircraftProfile(
        name=yamlio.get_string(doc, "name", **_E),
        description=yamlio.get_string(doc, "description", default="", **_E),
        model=yamlio.get_string(doc, "model", **_E),
        aircraft_dir=_aircraft_dir(yamlio.get_string(doc, "aircraft_dir", **_E), path),
        surfaces={name: _surface(surfaces_doc, name) for name in SURFACE_NAMES},
        throttle=yamlio.get_string(doc, "throttle", **_E),
        readouts=readouts,
        alpha_range_deg=_interval(envelope, "alpha_deg", (-90.0, 90.0)) if envelope else (-90.0, 90.0),
        beta_range_deg=_interval(envelope, "beta_deg", (-90.0, 90.0)) if envelope else (-90.0, 90.0),
        set_properties={k: yamlio.get_number(set_doc, k, **_E) for k in set_doc},
        engine_steady_state=steady,
        fault_hooks={k: yamlio.get_string(hooks_doc, k, **_E) for k in hooks_doc},
        source=path,
    )


def _interval(node, key: str, default):
    """``[low, high]`` with low < high, or ``default`` if absent."""
    if key not in node:
        return default
    pair = yamlio.get_list(node, key, min_items=2, max_items=2, **_E)
    lo, hi = (yamlio.get_number(pair, i, name=f"{key}[{i}]", **_E) for i in range(2))
    if not lo < hi:
        raise ProfileError(f"{yamlio.where(node, key)}: {key} must be [low, high] with "
                           f"low < high, got [{lo:g}, {hi:g}]")
    return (lo, hi)


def _surface(surfaces_doc, name: str) -> Surface:
    doc = yamlio.get_mapping(surfaces_doc, name, **_E)
    yamlio.check_keys(doc, required=("command", "position"), optional=_SURFACE_OPTIONAL,
                      context=f"surface {name}", **_E)
    units = {key: yamlio.get_string(doc, key, choices=UNITS, default="deg", **_E)
             for key in ("command_unit", "position_unit")}
    norm = _interval(doc, "norm_deg", None)
    if "norm" in units.values() and (norm is None or not norm[0] < 0 < norm[1]):
        raise ProfileError(f"{yamlio.where(doc, 'norm_deg')}: surface {name} uses unit 'norm' and "
                           "needs norm_deg: [deflection at -1 (< 0), at +1 (> 0)]")
    return Surface(name=name, command=yamlio.get_string(doc, "command", **_E),
                   position=yamlio.get_string(doc, "position", **_E),
                   command_unit=units["command_unit"], position_unit=units["position_unit"],
                   norm_deg=norm, limits_deg=_interval(doc, "limits_deg", (-math.inf, math.inf)),
                   rate_limit_dps=yamlio.get_positive_number(doc, "rate_limit_dps", default=None,
                                                             **_E),
                   lag_radps=yamlio.get_positive_number(doc, "lag_radps", default=None, **_E))


def _aircraft_dir(text: str, profile_path: Path) -> Path:
    if text == "jsbsim":
        import jsbsim

        return Path(jsbsim.get_default_root_dir()) / "aircraft"
    return (profile_path.parent / text).resolve()

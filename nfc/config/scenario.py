"""Scenario files: what to fly, from which trimmed start, and for how long.

Format (YAML; every key is checked, unknown keys are errors)::

    name: elevator-doublet                 # required, text
    description: optional free text        # optional, text
    aircraft: f16_tp1538                   # required, name of an aircraft profile
    initial:                               # required: start trimmed, wings level
      vt_mps: 152.4                        #   true airspeed, m/s, > 0
      alt_m: 1000                          #   altitude, m, >= 0
      psi_deg: 0                           #   optional heading, deg (default 0)
    duration_s: 6                          # required, s, > 0
    surfaces:                              # optional, open loop: offsets added
      elevator_deg: {interp: step, points: [[0, 0], [1, -2], [1.5, 2], [2, 0]]}
      aileron_deg: {interp: step, points: [[0, 0], [3, 5], [3.5, 0]]}
    commands:                              # optional, closed loop: tracked outputs
      alpha_deg: {interp: smooth, points: [[0, trim], [3, 30], [16, 30], [18, trim]]}
      beta_deg: 0
      mu_dot_dps: {interp: smooth, points: [[0, 0], [5, 0], [6, 30], [9, 30], [10, 0]]}
    throttle: {interp: linear, points: [[0, trim], [1, 1]]}   # optional, 0..1
    faults:                                # optional, see nfc.plant.faults
      - {type: effectiveness, surface: elevator, scale: 0.3, time_s: 5}
    controller:                            # optional overrides of nfc.control.factory's settings
      design: {vt_mps: 50, alt_m: 1000}    #   e.g. another aircraft's design point
      grbf: {learning_rate: 0.01}

``surfaces`` may hold ``elevator_deg``, ``aileron_deg``, ``rudder_deg`` (deg);
each is added to the trim deflection of that surface.  ``commands`` may hold
``alpha_deg`` and ``beta_deg`` (deg) and ``mu_dot_dps`` (velocity-vector roll
rate, deg/s).  A scenario may have surfaces, commands, both or neither.
``throttle`` (optional, default ``trim``) is the throttle setting, 0..1,
absolute and held by no controller, e.g. ``{interp: linear, points: [[0,
trim], [1, 1]]}`` to push it to full power in the first second.

Each channel is one of

* a profile ``{interp: step | linear | smooth, points: [[t0_s, v0], ...]}``
  with times >= 0 that strictly increase; the interpolations are those of
  :mod:`nfc.control.commands` (the value before the first point is its value, after
  the last point the last value);
* a plain number: that value at all times;
* under ``commands`` only, the string ``trim``: the output's trimmed value at
  all times.  Under ``commands`` a point's value may also be ``trim``.

``trim`` is known only once the aircraft has been trimmed, so parsing keeps
it symbolic (:data:`TRIM`) in a :class:`ScenarioProfile`;
:meth:`ScenarioProfile.resolve` turns it into a :class:`CommandProfile`.

Implemented here: :func:`load_scenario` (file) and :func:`parse_scenario`
(a mapping from :func:`nfc.io.yamlio.load_yaml` and its file) return a
:class:`Scenario`.
Every problem raises :class:`ScenarioError` with a one-line message that
starts with ``file:line:`` and names the key and value.  The top-level keys
and their parsers are the table ``_BLOCKS``; a new block is a new entry there
plus a field of :class:`Scenario` with the same name.
"""

from __future__ import annotations

import dataclasses
import enum
import os
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import get_args

from nfc.control.commands import INTERPOLATIONS, CommandProfile
from nfc.errors import ScenarioError
from nfc.control.settings import SETTINGS_PARTS, ControllerSettings
from nfc.plant.faults import FAULT_TYPES, SURFACES, Fault
from nfc.io.yamlio import (FileLocations, LocatedDict, LocatedList, Validator, format_value,
                        is_number, load_yaml)

SURFACE_CHANNELS: tuple[str, ...] = ("elevator_deg", "aileron_deg", "rudder_deg")
COMMAND_CHANNELS: tuple[str, ...] = ("alpha_deg", "beta_deg", "mu_dot_dps")


class Trim(enum.Enum):
    """Marker for "the trimmed value of this output", resolved after trimming."""

    TRIM = "trim"

    def __repr__(self) -> str:
        return "TRIM"


TRIM = Trim.TRIM
KnotValue = float | Trim


@dataclass(frozen=True)
class ScenarioProfile:
    """A channel's profile as written in the scenario, where a value may be :data:`TRIM`.

    ``location`` is the ``file:line`` of the channel (empty when built in
    code); it is not compared.
    """

    interp: str
    times_s: tuple[float, ...]
    values: tuple[KnotValue, ...]
    location: str = field(default="", compare=False)

    @classmethod
    def constant(cls, value: KnotValue, location: str = "") -> ScenarioProfile:
        """The profile that is ``value`` (a number or :data:`TRIM`) at all times."""
        return cls("step", (0.0,), (value,), location)

    @property
    def uses_trim(self) -> bool:
        """True if some value is :data:`TRIM`."""
        return TRIM in self.values

    def resolve(self, trim_value: float | None = None) -> CommandProfile:
        """The :class:`CommandProfile` with :data:`TRIM` replaced by ``trim_value``.

        ``trim_value`` may be omitted for a profile without :data:`TRIM`.
        """
        if self.uses_trim and trim_value is None:
            prefix = f"{self.location}: " if self.location else ""
            raise ScenarioError(f"{prefix}profile uses 'trim' but no trim value was given")
        values = tuple(trim_value if value is TRIM else value for value in self.values)
        return CommandProfile(self.interp, self.times_s, values)  # type: ignore[arg-type]


@dataclass(frozen=True)
class InitialCondition:
    """Trimmed wings-level start: true airspeed, altitude and heading."""

    vt_mps: float
    alt_m: float
    psi_deg: float = 0.0


@dataclass(frozen=True)
class Scenario(FileLocations):
    """A parsed scenario file (see the module docstring).

    ``surfaces`` and ``commands`` map channel names to profiles in file
    order.  ``source`` is the file, ``line`` the line of the top-level
    mapping and ``key_lines`` the line of each top-level key, for
    :meth:`where`.
    """

    name: str
    description: str
    aircraft: str
    initial: InitialCondition
    duration_s: float
    surfaces: dict[str, ScenarioProfile]
    commands: dict[str, ScenarioProfile]
    throttle: ScenarioProfile
    faults: tuple[Fault, ...]
    controller: dict
    source: str
    line: int = field(compare=False, repr=False)
    key_lines: Mapping[str, int] = field(compare=False, repr=False)


# --------------------------------------------------------------------------
# Parsers of the top-level keys: each takes the scenario mapping and its key.

_V = Validator(ScenarioError)


def _initial(mapping: LocatedDict, key: str) -> InitialCondition:
    block = _V.mapping(mapping, key)
    _V.check_keys(block, required=("vt_mps", "alt_m"), optional=("psi_deg",), context=key)
    return InitialCondition(
        vt_mps=_V.positive_number(block, "vt_mps"),
        alt_m=_V.number(block, "alt_m", minimum=0.0),
        psi_deg=_V.number(block, "psi_deg", default=0.0),
    )


def _channels(
    mapping: LocatedDict, key: str, *, channels: tuple[str, ...], allow_trim: bool
) -> dict[str, ScenarioProfile]:
    block = _V.mapping(mapping, key)
    _V.check_keys(block, optional=channels, context=key)
    return {channel: _channel(block, channel, allow_trim) for channel in block}


def _channel(block: LocatedDict, channel: str, allow_trim: bool) -> ScenarioProfile:
    raw = block[channel]
    location = _V.where(block, channel)
    if isinstance(raw, LocatedDict):
        return _profile(raw, channel, allow_trim, location)
    if is_number(raw) or raw == TRIM.value:
        value = _knot_value(block, channel, repr(channel), allow_trim)
        return ScenarioProfile.constant(value, location)
    accepted = "a number, 'trim'" if allow_trim else "a number"
    raise ScenarioError(
        f"{location}: {channel!r} must be {accepted} or a profile "
        f"{{interp: ..., points: ...}}, got {format_value(raw)}"
    )


def _profile(
    profile: LocatedDict, channel: str, allow_trim: bool, location: str
) -> ScenarioProfile:
    _V.check_keys(profile, required=("interp", "points"), context=f"profile {channel!r}")
    interp = _V.choice(profile, "interp", INTERPOLATIONS)
    points = _V.list(profile, "points", min_items=1)
    knots = [_point(points, index, channel, allow_trim) for index in range(len(points))]
    times_s = tuple(time_s for time_s, _ in knots)
    _check_increasing(points, times_s, channel)
    return ScenarioProfile(interp, times_s, tuple(value for _, value in knots), location)


def _point(
    points: LocatedList, index: int, channel: str, allow_trim: bool
) -> tuple[float, KnotValue]:
    label = f"point {index + 1} of {channel!r}"
    pair = _V.list(points, index, min_items=2, max_items=2, name=f"{label} [time_s, value]")
    time_s = _V.number(pair, 0, minimum=0.0, name=f"time of {label}")
    return time_s, _knot_value(pair, 1, f"value of {label}", allow_trim)


def _knot_value(
    node: LocatedDict | LocatedList, key: str | int, label: str, allow_trim: bool
) -> KnotValue:
    if node[key] == TRIM.value:  # type: ignore[index]
        if allow_trim:
            return TRIM
        raise ScenarioError(
            f"{_V.where(node, key)}: {label} cannot be 'trim': surfaces are offsets "
            "added to the trim settings"
        )
    return _V.number(node, key, name=label)


def _check_increasing(points: LocatedList, times_s: tuple[float, ...], channel: str) -> None:
    for index in range(1, len(times_s)):
        if times_s[index] <= times_s[index - 1]:
            raise ScenarioError(
                f"{_V.where(points, index)}: times of {channel!r} must strictly increase, "
                f"but point {index + 1} at {times_s[index]:g} s is not after "
                f"point {index} at {times_s[index - 1]:g} s"
            )


# Keys of each fault type: (required, optional); every fault also has ``type``
# and an optional ``time_s`` (default 0).
_FAULT_KEYS: dict[str, tuple[tuple[str, ...], tuple[str, ...]]] = {
    "effectiveness": (("surface", "scale"), ()),
    "mixing": (("delta_b",), ()),
    "stuck": (("surface",), ("position_deg",)),
    "actuator": (("surface",), ("lag_radps", "rate_limit_dps")),
    "aero_scale": (("term", "scale"), ()),
    "cg": (("xcg_mac",), ()),
    "mass": (("delta_kg",), ()),
    "wind": ((), ("north_mps", "east_mps", "down_mps")),
    "gust": (("magnitude_mps", "direction"), ("ramp_s", "hold_s")),
    "turbulence": (("severity", "wind_20ft_mps"), ("seed",)),
}


def _faults(mapping: LocatedDict, key: str) -> tuple[Fault, ...]:
    items = _V.list(mapping, key)
    return tuple(_fault(items, i) for i in range(len(items)))


def _fault(items: LocatedList, index: int) -> Fault:
    block = _V.mapping(items, index, name=f"fault {index + 1}")
    kind = _V.choice(block, "type", FAULT_TYPES)
    required, optional = _FAULT_KEYS[kind]
    context = f"{kind} fault"
    _V.check_keys(block, required=("type",) + required, optional=("time_s",) + optional,
                  context=context)
    values: dict[str, object] = {"kind": kind, "where": _V.where(items, index),
                                 "time_s": _V.number(block, "time_s", minimum=0.0, default=0.0)}
    for name in required + optional:
        if name in block:
            values[name] = _fault_value(block, name)
    if kind == "actuator" and not set(optional) & set(block):
        raise ScenarioError(f"{_V.where(block)}: actuator fault needs lag_radps and/or "
                            "rate_limit_dps")
    if kind == "wind":
        values = {k: v for k, v in values.items() if not k.endswith("_mps")}
        values["wind_mps"] = tuple(_V.number(block, f"{axis}_mps", default=0.0)
                                   for axis in ("north", "east", "down"))
    if kind == "gust":
        values.setdefault("ramp_s", 1.0)
        values.setdefault("hold_s", 0.0)
    return Fault(**values)  # type: ignore[arg-type]


def _fault_value(block: LocatedDict, name: str) -> object:
    if name == "surface":
        return _V.choice(block, name, SURFACES)
    if name == "term":
        return _V.string(block, name)
    if name in ("severity", "seed"):
        return _V.integer(block, name, minimum=1.0 if name == "severity" else 0.0,
                          maximum=7.0 if name == "severity" else None, name=name)
    if name == "delta_b":
        rows = _V.list(block, name, min_items=3, max_items=3)
        return tuple(tuple(_V.number(_V.list(rows, i, min_items=3, max_items=3,
                                             name=f"row {i + 1} of delta_b"), j,
                                     name=f"delta_b[{i}][{j}]") for j in range(3))
                     for i in range(3))
    if name == "direction":
        vec = _V.list(block, name, min_items=3, max_items=3)
        direction = tuple(_V.number(vec, j, name=f"direction[{j}]") for j in range(3))
        if not any(direction):
            raise ScenarioError(f"{_V.where(block, name)}: direction must not be zero")
        return direction
    if name in ("scale", "ramp_s", "hold_s", "wind_20ft_mps"):
        return _V.number(block, name, minimum=0.0)
    if name in ("lag_radps", "rate_limit_dps", "magnitude_mps"):
        return _V.positive_number(block, name)
    if name == "xcg_mac":
        return _V.number(block, name, minimum=0.0, maximum=1.0)
    return _V.number(block, name)


def _controller(mapping: LocatedDict, key: str) -> dict:
    """Overrides of the controller settings (:mod:`nfc.control.factory`): each part a
    mapping of its fields to numbers or lists of numbers of the default's kind."""
    block = _V.mapping(mapping, key)
    _V.check_keys(block, optional=tuple(SETTINGS_PARTS) + ("input_scale",), context=key)
    defaults = ControllerSettings()
    out: dict = {}
    for part in block:
        if part == "input_scale":
            out[part] = _numbers(block, part, len(defaults.input_scale))
            continue
        values = _V.mapping(block, part)
        known = {name: getattr(getattr(defaults, part), name)
                 for name in SETTINGS_PARTS[part].model_fields}
        _V.check_keys(values, optional=tuple(known), context=f"controller {part}")
        out[part] = {name: _setting(values, name, known[name], part) for name in values}
    return out


def _numbers(node: LocatedDict, key: str, length: int | None) -> tuple[float, ...]:
    items = _V.list(node, key, min_items=length or 1, max_items=length)
    return tuple(_V.number(items, i, name=f"{key}[{i}]") for i in range(len(items)))


def _setting(node: LocatedDict, key: str, default, part: str):
    """A setting like its default: a list (of the default's length for the
    design weights), a string (a choice), an integer, or a number."""
    if isinstance(default, tuple):
        return _numbers(node, key, len(default) if part == "design" else None)
    if isinstance(default, str):
        choices = get_args(SETTINGS_PARTS[part].model_fields[key].annotation)
        return _V.choice(node, key, choices)
    if isinstance(default, int) and not isinstance(default, bool):
        return _V.integer(node, key, name=key)
    return _V.number(node, key)


@dataclass(frozen=True)
class _Block:
    """How one top-level key is read; ``absent`` makes its value when the key is missing.

    ``absent`` is None for a required key.
    """

    parse: Callable[[LocatedDict, str], object]
    absent: Callable[[], object] | None = None


# Top-level keys in the order of Scenario's fields; each key is a field name.
_BLOCKS: dict[str, _Block] = {
    "name": _Block(_V.string),
    "description": _Block(_V.string, absent=str),
    "aircraft": _Block(_V.string),
    "initial": _Block(_initial),
    "duration_s": _Block(_V.positive_number),
    "surfaces": _Block(
        partial(_channels, channels=SURFACE_CHANNELS, allow_trim=False), absent=dict
    ),
    "commands": _Block(
        partial(_channels, channels=COMMAND_CHANNELS, allow_trim=True), absent=dict
    ),
    "throttle": _Block(
        partial(_channel, allow_trim=True), absent=partial(ScenarioProfile.constant, TRIM)
    ),
    "faults": _Block(lambda mapping, key: _faults(mapping, key), absent=tuple),
    "controller": _Block(lambda mapping, key: _controller(mapping, key), absent=dict),
}


def parse_scenario(mapping: LocatedDict, source: str | os.PathLike[str]) -> Scenario:
    """The :class:`Scenario` of ``mapping``, as returned by :func:`nfc.io.yamlio.load_yaml`.

    ``source`` is the scenario's file, recorded as :attr:`Scenario.source`
    and used by :meth:`Scenario.where`; messages raised while parsing use the
    file and lines that ``mapping`` carries, normally the same file.
    """
    _V.check_keys(
        mapping,
        required=[key for key, block in _BLOCKS.items() if block.absent is None],
        optional=[key for key, block in _BLOCKS.items() if block.absent is not None],
        context="scenario",
    )
    fields = {
        key: block.parse(mapping, key) if key in mapping else block.absent()  # type: ignore[misc]
        for key, block in _BLOCKS.items()
    }
    return Scenario(
        **fields,  # type: ignore[arg-type]
        source=str(source),
        line=mapping.line,
        key_lines=dict(mapping.key_lines),
    )


def load_scenario(path: str | os.PathLike[str]) -> Scenario:
    """Load and check the scenario file ``path``; raises :class:`ScenarioError`."""
    return parse_scenario(load_yaml(path, error=ScenarioError), path)

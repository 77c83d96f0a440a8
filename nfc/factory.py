"""Controller settings and construction: design point -> K_p, P -> controllers.

:class:`ControllerSettings` gathers every hyper-parameter of the
conventional controller and of the two networks; :func:`design_for` trims
and linearizes the aircraft at the design point and designs K_p and P
(:mod:`nfc.design`); :func:`make_controller` builds ``none``, ``p``, ``rbf``
or ``grbf`` from them.  The defaults are the settings of the reproduction
(README); one set of settings flies every shipped maneuver.
"""
from __future__ import annotations

from dataclasses import dataclass, field, fields, replace

from .controller import (DEFAULT_INPUT_SCALE, Controller, NeuroFlightController,
                         ProportionalController)
from .design import DEFAULT_Q, DEFAULT_R, ProportionalDesign, design_proportional
from .errors import ConfigError, DesignError, TrimError
from .linearize import linearize
from .rbf import FixedRBFN, GrowingRBFN, grid_centers
from .sim import Simulation
from .trim import trim

CONTROLLERS = ("none", "p", "rbf", "grbf")


@dataclass(frozen=True)
class DesignSettings:
    """Design point of K_p (section 3.3) and the LQR / Lyapunov weights."""

    vt_mps: float = 70.0
    alt_m: float = 1000.0
    Q: tuple[float, ...] = DEFAULT_Q
    R: tuple[float, ...] = DEFAULT_R
    Q_lyapunov: tuple[float, ...] = (1.0, 30.0, 3.0, 1.0, 30.0)


@dataclass(frozen=True)
class GrbfSettings:
    """Hyper-parameters of :class:`~nfc.rbf.GrowingRBFN` (units: e in deg, deg/s)."""

    learning_rate: float = 0.015
    center_gain: float = 0.01
    width_gain: float = 0.01
    dead_zone: float = 0.2
    weight_bound: float = 10.0
    error_threshold: float = 2.0
    distance_threshold: float = 0.3
    rms_threshold: float = 1.0
    window: int = 50
    overlap: float = 0.8
    initial_width: float = 0.5
    min_width: float = 0.05
    max_neurons: int = 50
    growth_gain: float = 0.4


@dataclass(frozen=True)
class RbfSettings:
    """The fixed baseline: a grid of 5 x 3 = 15 units over the scaled
    (alpha_d, mu_dot_d) plane, the other inputs at 0, one width, weights only."""

    alpha_levels: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75, 1.0)
    mu_dot_levels: tuple[float, ...] = (0.0, 0.5, 1.0)
    width: float = 0.25
    learning_rate: float = 0.015
    dead_zone: float = 0.2
    weight_bound: float = 10.0


@dataclass(frozen=True)
class ControllerSettings:
    design: DesignSettings = field(default_factory=DesignSettings)
    grbf: GrbfSettings = field(default_factory=GrbfSettings)
    rbf: RbfSettings = field(default_factory=RbfSettings)
    input_scale: tuple[float, ...] = (30.0, 10.0, 30.0, 15.0, 10.0, 30.0)

    def to_dict(self) -> dict:
        def plain(obj):
            return {f.name: (plain(getattr(obj, f.name)) if hasattr(getattr(obj, f.name),
                                                                    "__dataclass_fields__")
                             else _listify(getattr(obj, f.name))) for f in fields(obj)}

        return plain(self)


def _listify(value):
    return list(value) if isinstance(value, tuple) else value


#: The parts of :class:`ControllerSettings` a scenario's ``controller:`` block may set.
SETTINGS_PARTS = {"design": DesignSettings, "grbf": GrbfSettings, "rbf": RbfSettings}


def settings_with(overrides: dict, base: ControllerSettings | None = None) -> ControllerSettings:
    """``base`` (default: the defaults) with ``overrides`` applied:
    ``{"design": {...}, "grbf": {...}, "rbf": {...}, "input_scale": [...]}``,
    each part a mapping of field names to values (sequences become tuples)."""
    base = base or ControllerSettings()
    changes = {}
    for part, values in overrides.items():
        if part == "input_scale":
            changes[part] = tuple(float(v) for v in values)
        else:
            cls = SETTINGS_PARTS[part]
            known = {f.name for f in fields(cls)}
            unknown = set(values) - known
            if unknown:
                raise ConfigError(f"unknown {part} setting(s) {sorted(unknown)} (expected: "
                                  f"{', '.join(sorted(known))})")
            fixed = {k: tuple(v) if isinstance(v, (list, tuple)) else v for k, v in values.items()}
            changes[part] = replace(getattr(base, part), **fixed)
    return replace(base, **changes)


def design_for(sim: Simulation, settings: DesignSettings) -> ProportionalDesign:
    """Trim and linearize at the design point, then design K_p and P."""
    try:
        point = trim(sim, settings.vt_mps, settings.alt_m)
    except TrimError as exc:
        raise DesignError(f"design point cannot be trimmed: {exc}") from exc
    model = linearize(sim, point)
    return design_proportional(model, settings.Q, settings.R, settings.Q_lyapunov,
                               design_point=point.to_dict())


def make_controller(name: str, design: ProportionalDesign,
                    settings: ControllerSettings = ControllerSettings()) -> Controller | None:
    """The controller ``name`` (one of :data:`CONTROLLERS`); ``none`` gives None."""
    if name not in CONTROLLERS:
        raise ConfigError(f"unknown controller '{name}' (expected one of: {', '.join(CONTROLLERS)})")
    if name == "none":
        return None
    if name == "p":
        return ProportionalController(design, settings.input_scale)
    if name == "grbf":
        g = settings.grbf
        net = GrowingRBFN(**{f.name: getattr(g, f.name) for f in fields(g) if f.name != "growth_gain"})
        return NeuroFlightController(design, net, name, settings.input_scale, g.growth_gain)
    else:
        r = settings.rbf
        centers = grid_centers({0: r.alpha_levels, 2: r.mu_dot_levels}, len(settings.input_scale))
        net = FixedRBFN(centers=centers, width=r.width, learning_rate=r.learning_rate,
                        dead_zone=r.dead_zone, weight_bound=r.weight_bound)
    return NeuroFlightController(design, net, name, settings.input_scale)

"""Controller settings and construction: design point -> K_p, P -> controllers.

:class:`~nfc.control.settings.ControllerSettings` gathers every
hyper-parameter of the conventional controller and of the two networks;
:func:`design_for` trims
and linearizes the aircraft at the design point and designs K_p and P
(:mod:`nfc.control.design`); :func:`make_controller` builds ``none``, ``p``, ``rbf``
or ``grbf`` from them, or a user's controller class named ``module:Class``
(:mod:`nfc.control.plugins`, :mod:`nfc.control.protocol`): the one place that
resolves controllers, for the CLI, sweeps and the reproduction.  The defaults
are the settings of the reproduction (README); one set of settings flies every
shipped maneuver.
"""
from __future__ import annotations

from .controller import NeuroFlightController, ProportionalController
from .design import ProportionalDesign, design_proportional
from ..errors import DesignError, TrimError
from ..plant.linearize import linearize
from .plugins import build_controller, check_controller_spec, is_builtin
from .protocol import ControllerProtocol
from .rbf import FixedRBFN, GrowingRBFN, grid_centers
from .settings import DEFAULTS, ControllerSettings, DesignSettings
from ..plant.sim import Simulation
from ..plant.trim import trim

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
                    settings: ControllerSettings = DEFAULTS) -> ControllerProtocol | None:
    """The controller ``name``: a built-in name (:data:`~nfc.control.settings.CONTROLLERS`;
    ``none`` gives None) or a user spec ``module:Class`` / ``file.py:Class``, constructed
    as ``Class(design, settings)`` (:func:`~nfc.control.plugins.build_controller`)."""
    if not is_builtin(check_controller_spec(name)):
        return build_controller(name, design, settings)
    if name == "none":
        return None
    if name == "p":
        return ProportionalController(design, settings.input_scale)
    if name == "grbf":
        g = settings.grbf
        net = GrowingRBFN(**g.model_dump(exclude={"growth_gain"}))
        return NeuroFlightController(design, net, name, settings.input_scale, g.growth_gain)
    else:
        r = settings.rbf
        centers = grid_centers({0: r.alpha_levels, 2: r.mu_dot_levels}, len(settings.input_scale))
        net = FixedRBFN(centers=centers, width=r.width, learning_rate=r.learning_rate,
                        dead_zone=r.dead_zone, weight_bound=r.weight_bound)
    return NeuroFlightController(design, net, name, settings.input_scale)

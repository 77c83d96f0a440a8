"""Trim of wings-level, unaccelerated, level flight.

At a given true airspeed V_t and altitude h, solve the six body-axis force and
moment equations u' = v' = w' = p' = q' = r' = 0 for the longitudinal
unknowns (alpha, elevator, throttle) and the lateral ones (aileron, rudder and
beta with phi = 0, or phi with beta = 0); the wind-tunnel data are slightly
asymmetric, so the lateral unknowns are not exactly zero.  The rates are
zero and the pitch attitude gives zero flight-path angle (with phi = 0,
theta = alpha).

The residual is ``[u', v', w'] [m/s^2]`` and ``[p', q', r'] [rad/s^2]``; a trim is
accepted when every component is below ``tol`` (default 1e-6).

A condition that cannot be trimmed raises :class:`~nfc.errors.TrimError`
saying why: the control or the angle of attack that ran into its limit, or
the residual that could not be removed.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from ..errors import ConfigError, TrimError
from .sim import Controls, FlightState, Simulation

RESIDUAL_NAMES = ("udot_mps2", "vdot_mps2", "wdot_mps2", "pdot_radps2", "qdot_radps2",
                  "rdot_radps2")
LATERAL_MODES = ("beta", "phi")


@dataclass(frozen=True)
class TrimResult:
    """A trimmed flight condition."""

    aircraft: str
    state: FlightState
    controls: Controls
    residuals: tuple[float, ...]
    lateral: str = "beta"

    @property
    def max_residual(self) -> float:
        return max(abs(r) for r in self.residuals)

    def to_dict(self) -> dict:
        """Plain JSON: the state, controls and residuals (the keys of ``nfc trim --json``)."""
        s, c = self.state, self.controls
        return {
            "aircraft": self.aircraft, "vt_mps": s.vt_mps, "alt_m": s.alt_m,
            "alpha_deg": s.alpha_deg, "beta_deg": s.beta_deg, "phi_deg": s.phi_deg,
            "theta_deg": s.theta_deg, "psi_deg": s.psi_deg,
            "elevator_deg": c.elevator_deg, "aileron_deg": c.aileron_deg,
            "rudder_deg": c.rudder_deg, "throttle": c.throttle, "lateral_unknown": self.lateral,
            "residuals": dict(zip(RESIDUAL_NAMES, self.residuals)),
            "max_residual": self.max_residual,
        }


def level_theta_deg(alpha_deg: float, beta_deg: float, phi_deg: float) -> float:
    """Pitch attitude giving zero flight-path angle [deg].

    sin(gamma) = cos(a) cos(b) sin(theta) - (sin(phi) sin(b) + cos(phi) sin(a) cos(b)) cos(theta)
    (Stevens & Lewis), zero at theta = atan2(sin(phi) sin(b) + cos(phi) sin(a) cos(b), cos(a) cos(b)).
    """
    a, b, f = (math.radians(x) for x in (alpha_deg, beta_deg, phi_deg))
    return math.degrees(math.atan2(math.sin(f) * math.sin(b) + math.cos(f) * math.sin(a) *
                                   math.cos(b), math.cos(a) * math.cos(b)))


def trim(sim: Simulation, vt_mps: float, alt_m: float, *, psi_deg: float = 0.0,
         lateral: str = "beta", tol: float = 1e-6) -> TrimResult:
    """Trim ``sim``'s aircraft in wings-level (or beta = 0) level flight.

    Parameters
    ----------
    vt_mps, alt_m
        True airspeed [m/s] and altitude above sea level [m].
    lateral
        ``"beta"``: phi = 0, solve for beta; ``"phi"``: beta = 0, solve for phi.
    tol
        Largest accepted residual component ([m/s^2] and [rad/s^2]).
    """
    if lateral not in LATERAL_MODES:
        raise ValueError(f"lateral must be one of {LATERAL_MODES}, got {lateral!r}")
    if not vt_mps > 0:
        raise TrimError(f"cannot trim at V_t = {vt_mps} m/s: the airspeed must be positive")
    problem = _Problem(sim, vt_mps, alt_m, psi_deg, lateral)
    best = None
    for alpha0 in (4.0, 12.0, 25.0):
        try:  # overflow far outside the data is judged by the residual, not warned about
            with np.errstate(over="ignore", invalid="ignore"):
                sol = least_squares(problem.residual, problem.start(alpha0), bounds=problem.bounds,
                                    x_scale=problem.scale, xtol=1e-15, ftol=1e-15,
                                    gtol=1e-15, max_nfev=400)
        except ConfigError:  # the model refused its profile (a ValueError too): as it is
            raise
        except ValueError as exc:  # SciPy refuses non-finite residuals
            raise TrimError(f"{problem.where()}: the equations of motion are not finite "
                            f"there ({exc})") from exc
        if best is None or sol.cost < best.cost:
            best = sol
        if np.max(np.abs(sol.fun)) < tol:
            break
    result = problem.result(best.x)
    if result.max_residual >= tol:
        raise TrimError(problem.why(best.x, result))
    sim.initialize(result.state, result.controls)
    return result


class _Problem:
    """The trim equations for one flight condition."""

    # unknowns: alpha, beta|phi, elevator, aileron, rudder, throttle
    def __init__(self, sim: Simulation, vt_mps: float, alt_m: float, psi_deg: float, lateral: str):
        self.sim, self.vt_mps, self.alt_m, self.psi_deg, self.lateral = (
            sim, vt_mps, alt_m, psi_deg, lateral)
        p = sim.profile
        s = p.surfaces
        lat_bounds = p.beta_range_deg if lateral == "beta" else (-90.0, 90.0)
        limits = [s[n].limits_deg for n in ("elevator", "aileron", "rudder")]
        lo = [p.alpha_range_deg[0], lat_bounds[0]] + [lim[0] for lim in limits] + [0.0]
        hi = [min(p.alpha_range_deg[1], 60.0), lat_bounds[1]] + [lim[1] for lim in limits] + [1.0]
        self.bounds = (np.array(lo, float), np.array(hi, float))
        self.scale = np.array([5.0, 1.0, 2.0, 1.0, 1.0, 0.2])

    def start(self, alpha0: float) -> np.ndarray:
        x = np.array([alpha0, 0.0, 0.0, 0.0, 0.0, 0.5])
        return np.clip(x, self.bounds[0] + 1e-9, self.bounds[1] - 1e-9)

    def point(self, x) -> tuple[FlightState, Controls]:
        alpha, lat, de, da, dr, th = (float(v) for v in x)
        beta, phi = (lat, 0.0) if self.lateral == "beta" else (0.0, lat)
        state = FlightState(vt_mps=self.vt_mps, alpha_deg=alpha, beta_deg=beta, phi_deg=phi,
                            theta_deg=level_theta_deg(alpha, beta, phi), psi_deg=self.psi_deg,
                            alt_m=self.alt_m)
        return state, Controls(de, da, dr, th)

    def residual(self, x) -> np.ndarray:
        state, controls = self.point(x)
        self.sim.derivatives(state, controls)
        return self.sim.body_accelerations()

    def result(self, x) -> TrimResult:
        state, controls = self.point(x)
        res = self.residual(x)
        return TrimResult(self.sim.profile.name, state, controls,
                          tuple(float(r) for r in res), self.lateral)

    def where(self) -> str:
        return (f"no level-flight trim of {self.sim.profile.name} at V_t = {self.vt_mps:g} m/s, "
                f"h = {self.alt_m:g} m")

    def why(self, x, result: TrimResult) -> str:
        names = ["angle of attack", "sideslip" if self.lateral == "beta" else "bank angle",
                 "elevator", "aileron", "rudder", "throttle"]
        units = ["deg", "deg", "deg", "deg", "deg", ""]
        lo, hi = self.bounds
        at_limit = [f"{names[i]} at its {'upper' if abs(x[i] - hi[i]) < abs(x[i] - lo[i]) else 'lower'}"
                    f" limit {x[i]:.4g}{(' ' + units[i]) if units[i] else ''}"
                    for i in range(len(x))
                    if min(abs(x[i] - lo[i]), abs(x[i] - hi[i])) < 1e-6 * max(1.0, abs(hi[i] - lo[i]))]
        worst = int(np.argmax(np.abs(result.residuals)))
        where = self.where()
        if at_limit:
            hint = " (not enough thrust)" if any(n.startswith("throttle at its upper")
                                                 for n in at_limit) else ""
            return f"{where}: {', '.join(at_limit)}{hint}; residual {RESIDUAL_NAMES[worst]} = " \
                   f"{result.residuals[worst]:.3g}"
        return (f"{where}: the solver stopped with residual {RESIDUAL_NAMES[worst]} = "
                f"{result.residuals[worst]:.3g}")

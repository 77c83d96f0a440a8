"""Design of the conventional proportional controller (section 3.3).

The error state is the tracking error and its rate,

    e = z - z_d,   z = [alpha_deg, beta_deg, mu_dot_dps, alpha_dot_dps, beta_dot_dps]

with mu_dot = p cos(alpha) + r sin(alpha) (Eq. 43), the stability-axis roll
rate.  The tracked states are x_t = [alpha, beta, mu_dot] and u = [elevator,
aileron, rudder], in deg.  Every component of z_d is known from the commands
(x_t,d and its derivative), so x_d is defined for all the error states, as
the tuning rule needs (the paper leaves x_d of untracked states open).

The design model is the full linearization at the design point reduced to
[alpha, beta, p, q, r] (truncation of airspeed, attitude and altitude, whose
slow modes the controller leaves alone), rotated into stability axes at the
trim alpha -- (p, r) to (mu_dot, r_stab), r_stab = r cos(alpha) - p sin(alpha)
-- and then written in z: alpha' and beta' are the model's own rows,
z = T x with T = [I_3 0; A_alpha; A_beta] (the small direct effect of the
surfaces on alpha' and beta' is left out of T).  On it:

* K_p by LQR (python-control ``lqr``): minimise the integral of
  e^T Q e + u^T R u, Q and R diagonal; u = K_p e with K_p = -K_lqr (Eq. 7);
* J = A + B K_p and P from the Lyapunov equation J^T P + P J = -Q_P (Eq. 12-13,
  with P constant because K_p is).

A proportional controller has no feed-forward: that is what the network learns.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..errors import DesignError
from ..plant.linearize import LinearModel
from .settings import DEFAULTS

ERROR_STATES = ("alpha_deg", "beta_deg", "mu_dot_dps", "alpha_dot_dps", "beta_dot_dps")
INPUTS = ("elevator_deg", "aileron_deg", "rudder_deg")

_DEFAULT = DEFAULTS.design


def stability_axis_model(lm: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """A, B of ``lm`` over [alpha, beta, mu_dot, q, r_stab].

    Selects [alpha, beta, p, q, r] and maps (p, r) to (mu_dot, r_stab) with the
    rotation by the trim alpha: mu_dot = cos(a0) p + sin(a0) r,
    r_stab = -sin(a0) p + cos(a0) r (p0 = r0 = 0 at a wings-level trim).
    """
    body = ("alpha_deg", "beta_deg", "p_dps", "q_dps", "r_dps")
    A, B = lm.submatrix(body, INPUTS)
    a0 = math.radians(lm.x0[lm.state_names.index("alpha_deg")])
    T = np.eye(5)
    T[2, 2], T[2, 4] = math.cos(a0), math.sin(a0)
    T[4, 2], T[4, 4] = -math.sin(a0), math.cos(a0)
    return T @ A @ np.linalg.inv(T), T @ B


def tracking_model(lm: LinearModel) -> tuple[np.ndarray, np.ndarray]:
    """A, B of ``lm`` in the error-state coordinates :data:`ERROR_STATES`.

    z = T x over x = [alpha, beta, mu_dot, q, r_stab], T = [I_3 0; A_alpha; A_beta].
    """
    A, B = stability_axis_model(lm)
    T = np.eye(5)
    T[3], T[4] = A[0], A[1]
    try:
        Ti = np.linalg.inv(T)
    except np.linalg.LinAlgError as exc:
        raise DesignError("alpha' and beta' do not depend on q and r_stab at the design point: "
                          "the tracking coordinates are singular") from exc
    return T @ A @ Ti, T @ B


@dataclass(frozen=True)
class ProportionalDesign:
    """K_p, P and N_x of the conventional controller, with what they came from."""

    A: np.ndarray
    B: np.ndarray
    K: np.ndarray
    P: np.ndarray
    Q: tuple[float, ...]
    R: tuple[float, ...]
    Q_lyapunov: tuple[float, ...]
    design_point: dict = field(default_factory=dict)
    #: Body-axis [p', r'] per [aileron, rudder] at the design point [(deg/s^2)/deg], for
    #: the roll feedforward's rotation on alpha (None: a design without a linear model).
    lateral_B: np.ndarray | None = None

    @property
    def J(self) -> np.ndarray:
        return self.A + self.B @ self.K

    @property
    def closed_loop_eigenvalues(self) -> np.ndarray:
        return np.linalg.eigvals(self.J)

    def to_dict(self) -> dict:
        eig = sorted(self.closed_loop_eigenvalues, key=lambda z: (z.real, z.imag))
        return {
            "method": "LQR on the reduced model at the design point, in tracking coordinates",
            "error_states": list(ERROR_STATES), "inputs": list(INPUTS),
            "Q": list(self.Q), "R": list(self.R), "Q_lyapunov": list(self.Q_lyapunov),
            "K_p": self.K.tolist(), "P": self.P.tolist(),
            "A": self.A.tolist(), "B": self.B.tolist(),
            "lateral_B": None if self.lateral_B is None else self.lateral_B.tolist(),
            "closed_loop_eigenvalues": [[float(z.real), float(z.imag)] for z in eig],
            "design_point": self.design_point,
        }


def design_proportional(lm: LinearModel, Q=_DEFAULT.Q, R=_DEFAULT.R,
                        Q_lyapunov=_DEFAULT.Q_lyapunov,
                        design_point: dict | None = None) -> ProportionalDesign:
    """LQR proportional gain and Lyapunov P on the reduced model of ``lm``."""
    return design_on(*tracking_model(lm), Q, R, Q_lyapunov, design_point,
                     lateral_B=lateral_body_B(lm))


def lateral_body_B(lm: LinearModel) -> np.ndarray:
    """[p', r'] per [aileron, rudder] of ``lm`` [(deg/s^2)/deg]."""
    return lm.submatrix(("p_dps", "r_dps"), INPUTS[1:])[1].copy()


def design_on(A: np.ndarray, B: np.ndarray, Q=_DEFAULT.Q, R=_DEFAULT.R,
              Q_lyapunov=_DEFAULT.Q_lyapunov,
              design_point: dict | None = None, *,
              lateral_B: np.ndarray | None = None) -> ProportionalDesign:
    """LQR proportional gain and Lyapunov P on the tracking model A, B
    (:func:`tracking_model`)."""
    import control

    Q, R = tuple(float(q) for q in Q), tuple(float(r) for r in R)
    Q_lyapunov = tuple(float(q) for q in Q_lyapunov)
    if len(Q) != 5 or len(R) != 3 or min(Q) < 0 or min(R) <= 0:
        raise DesignError(f"LQR weights need 5 non-negative Q and 3 positive R, got Q={Q}, R={R}")
    if len(Q_lyapunov) != 5 or min(Q_lyapunov) <= 0:
        raise DesignError(f"Q_lyapunov needs 5 positive weights, got {Q_lyapunov}")
    try:
        K_lqr, _, _ = control.lqr(A, B, np.diag(Q), np.diag(R))
    except Exception as exc:  # python-control raises several types for unstabilisable pairs
        raise DesignError(f"LQR design failed at the design point: {exc}") from exc
    K = -np.asarray(K_lqr)
    J = A + B @ K
    if np.max(np.linalg.eigvals(J).real) >= 0:
        raise DesignError("the LQR gain does not stabilise the design model")
    P = np.asarray(control.lyap(J.T, np.diag(Q_lyapunov)))
    P = 0.5 * (P + P.T)
    return ProportionalDesign(A, B, K, P, Q, R, Q_lyapunov, dict(design_point or {}),
                              lateral_B)


@dataclass(frozen=True)
class GainSchedule:
    """LQR designs at several trims and the scheduling variable at each.

    ``knots`` are q_bar [Pa] (``variable`` ``qbar_pa``), V_t [m/s] (``vt_mps``) or the
    trim alpha [deg] (``alpha_deg``) at the design points, the designs sorted so that
    they increase; ``K`` and ``S`` = B^T P their matrices stacked along the first axis,
    for interpolation each frame (:mod:`nfc.control.controller`).
    """

    designs: tuple[ProportionalDesign, ...]
    variable: str
    knots: np.ndarray
    K: np.ndarray
    S: np.ndarray

    @classmethod
    def from_designs(cls, designs, variable: str) -> GainSchedule:
        from ..plant.atmosphere import dynamic_pressure_pa

        def knot(d: ProportionalDesign) -> float:
            point = d.design_point
            if variable == "alpha_deg":
                return point["alpha_deg"]
            vt, alt = point["vt_mps"], point["alt_m"]
            return vt if variable == "vt_mps" else dynamic_pressure_pa(vt, alt)

        designs = sorted(designs, key=knot)
        return cls._stacked(designs, variable, [knot(d) for d in designs])

    @classmethod
    def at_one_trim(cls, designs, variable: str, knots) -> GainSchedule:
        """Designs at one trim with different weights, each held from its own knot of
        ``variable`` (given, increasing): the weights scheduled, not the trim (the
        inner loop's faded beta weight, :func:`~nfc.control.factory.inner_schedule_for`)."""
        schedule = cls._stacked(designs, variable, knots)
        if not schedule.one_trim:
            raise DesignError("a schedule of weights needs its designs at one trim")
        return schedule

    @classmethod
    def _stacked(cls, designs, variable: str, knots) -> GainSchedule:
        knots = np.asarray(knots, float)
        if len(knots) != len(designs) or len(knots) < 2 or np.any(np.diff(knots) <= 0):
            raise DesignError(f"a gain schedule needs at least two design points with "
                              f"increasing {variable}, got {knots.tolist()}")
        K, S = (np.ascontiguousarray(np.stack(m)) for m in zip(
            *[(d.K, d.B.T @ d.P) for d in designs]))
        return cls(tuple(designs), variable, knots, K, S)

    @property
    def one_trim(self) -> bool:
        """True if every design is at the same trim (the same design point and B): the
        trim's alpha, B and q_bar hold for every frame, as the inner loop's feedforward
        assumes."""
        first = self.designs[0]
        return all(d.design_point == first.design_point and np.array_equal(d.B, first.B)
                   for d in self.designs)

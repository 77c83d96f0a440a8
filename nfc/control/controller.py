"""Controllers flying the tracked outputs: proportional, and the neuro-flight-controller.

Both follow Fig. 1 of the paper.  At frame n the error e(n) = z(n) - z_d(n)
over the error states of :mod:`nfc.control.design`,
z = [alpha, beta, mu_dot, alpha', beta'], feeds the proportional controller
u_fb = K_p e (Eq. 7); the neuro-flight-controller (NFC) adds a network,

    u = u_0 + u_nn + K_p e,     u_nn = g(zeta(n)) = W^T phi(zeta(n))      Eq. (10)

with network input zeta = [x_t,d, x_t,d'] (the commanded tracked states and
their rates, deviations from the initial trim, divided by ``input_scale`` so
they lie in a compact set, section 2.3) and feedback-error learning: the
network adapts every frame along s = B^T P e (Eq. 32), no off-line training.
u_0 is the trim at the start of the run; commands are [deg].

The rates alpha' and beta' are measured by backward differences over one
frame (zero in the trimmed first frame); their desired values are the
commands' derivatives.

Everything a controller needs per frame is precomputed by :meth:`start`
(commands and their rates, network inputs for every frame), so
:meth:`command` only does arithmetic on the current outputs, in one
compiled call.
"""
from __future__ import annotations

import math

import numpy as np
from numba import njit

from .design import ProportionalDesign
from .protocol import TRACKED, Reference
from .rbf import RBFNetwork, _kernel
from .settings import DEFAULTS

#: Outputs the built-in controllers read (names of the plant's output row).
MEASURED = TRACKED
#: Network input scale [deg, deg, deg/s, deg/s, deg/s, deg/s^2] for
#: [alpha_d, beta_d, mu_dot_d, alpha_d', beta_d', mu_dot_d'] (nfc.control.settings).
DEFAULT_INPUT_SCALE = DEFAULTS.input_scale
EXTRA_COLUMNS = ("elevator_cmd_deg", "aileron_cmd_deg", "rudder_cmd_deg", "elevator_nn_deg",
                 "aileron_nn_deg", "rudder_nn_deg", "neurons")


def network_inputs(reference: Reference, input_scale=DEFAULT_INPUT_SCALE) -> np.ndarray:
    """zeta = [x_t,d - x_t,0, x_t,d'] / input_scale for every frame, (n, 6)."""
    zeta = np.hstack([reference.tracked - reference.tracked0, reference.rates])
    return np.ascontiguousarray(zeta / np.asarray(input_scale, float))


class Controller:
    """Base: a controller that turns plant outputs into surface commands
    (:class:`~nfc.control.protocol.ControllerProtocol`)."""

    name = "none"
    extra_columns = EXTRA_COLUMNS

    def __init__(self, design: ProportionalDesign, input_scale=DEFAULT_INPUT_SCALE):
        self.design = design
        self.input_scale = tuple(float(s) for s in input_scale)

    def start(self, reference: Reference, u0, columns) -> None:
        """Prepare a run; ``columns`` names the plant's output row (:data:`MEASURED`
        are read from it).  The plant starts in trim (rates zero)."""
        self.reference = reference
        self.u0 = np.asarray(u0, float)[:3].copy()
        self._idx = np.array([list(columns).index(m) for m in MEASURED], dtype=np.int64)
        self._prev = np.zeros(2)  # alpha, beta of the previous frame
        self._u = np.zeros(3)
        self._e = np.zeros(5)
        self._extra = np.zeros(len(EXTRA_COLUMNS))

    def command(self, k: int, y) -> np.ndarray:
        """Surface commands [deg] at frame ``k`` from the output row ``y``."""
        if k == 0:  # the run starts in trim: zero rates
            self._prev[:] = y[self._idx[:2]]
        self._frame(k, y)
        return self._u

    def _frame(self, k: int, y) -> None:
        raise NotImplementedError

    @property
    def extra(self) -> np.ndarray:
        """Per-frame log values, :data:`EXTRA_COLUMNS` (after :meth:`command`)."""
        return self._extra

    def summary(self) -> dict:
        return {"neurons_final": 0}


class ProportionalController(Controller):
    """u = u_0 + K_p (x - x_d): the conventional controller alone."""

    name = "p"

    def _frame(self, k: int, y) -> None:
        r = self.reference
        _p_frame(y, self._idx, r.tracked[k], r.rates[k], self._prev, r.dt_s, self.design.K,
                 self.u0, self._e, self._u, self._extra)


class NeuroFlightController(Controller):
    """u = u_0 + g(zeta) + K_p e with the network learning on-line (Fig. 1)."""

    def __init__(self, design: ProportionalDesign, network: RBFNetwork, name: str,
                 input_scale=DEFAULT_INPUT_SCALE, growth_gain: float = 1.0):
        super().__init__(design, input_scale)
        self.network = network
        self.name = name
        self.growth_gain = float(growth_gain)
        self._S = np.ascontiguousarray(design.B.T @ design.P)

    def start(self, reference: Reference, u0, columns) -> None:
        super().start(reference, u0, columns)
        self._zeta = network_inputs(reference, self.input_scale)
        self.network.start(self._zeta.shape[1], 3)
        self._fb = np.zeros(3)
        self._s = np.zeros(3)
        self._new_w = np.zeros(3)

    def _frame(self, k: int, y) -> None:
        n, r = self.network, self.reference
        _nfc_frame(y, self._idx, r.tracked[k], r.rates[k], self._prev, r.dt_s, self._zeta[k],
                   self.design.K, self._S, self.u0, self.growth_gain, self._e, self._u,
                   self._extra, self._fb, self._s, self._new_w, n._c, n._s, n._w, n._work,
                   n._window, n._hp, n._st, n._out)

    def summary(self) -> dict:
        return {"neurons_final": self.network.n_neurons_}


@njit(cache=True)
def _error(y, idx, xd, xd_dot, prev, dt, e):  # pragma: no cover - compiled
    """e = [alpha - alpha_d, beta - beta_d, mu_dot - mu_dot_d, alpha' - alpha_d',
    beta' - beta_d'] with backward-difference alpha', beta'."""
    alpha, beta = y[idx[0]], y[idx[1]]
    e[0] = alpha - xd[0]
    e[1] = beta - xd[1]
    e[2] = y[idx[2]] - xd[2]
    e[3] = (alpha - prev[0]) / dt - xd_dot[0]
    e[4] = (beta - prev[1]) / dt - xd_dot[1]
    prev[0] = alpha
    prev[1] = beta


@njit(cache=True)
def _p_frame(y, idx, xd, xd_dot, prev, dt, K, u0, e, u, extra):  # pragma: no cover - compiled
    _error(y, idx, xd, xd_dot, prev, dt, e)
    for i in range(3):
        fb = 0.0
        for j in range(5):
            fb += K[i, j] * e[j]
        u[i] = u0[i] + fb
        extra[i] = u[i]
        extra[3 + i] = 0.0
    extra[6] = 0.0


@njit(cache=True)
def _nfc_frame(y, idx, xd, xd_dot, prev, dt, zeta, K, S, u0, growth_gain, e, u, extra, fb, s,
               new_w, c, sig, w, work, window, hp, st, out):  # pragma: no cover - compiled
    _error(y, idx, xd, xd_dot, prev, dt, e)
    norm2 = 0.0
    for j in range(5):
        norm2 += e[j] * e[j]
    for i in range(3):
        acc_fb = 0.0
        acc_s = 0.0
        for j in range(5):
            acc_fb += K[i, j] * e[j]
            acc_s += S[i, j] * e[j]
        fb[i] = acc_fb
        s[i] = acc_s
        new_w[i] = growth_gain * acc_fb
    _kernel(zeta, s, math.sqrt(norm2), new_w, c, sig, w, work, window, hp, st, out)
    for i in range(3):
        u[i] = u0[i] + out[i] + fb[i]
        extra[i] = u[i]
        extra[3 + i] = out[i]
    extra[6] = st[0]

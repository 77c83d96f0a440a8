"""A user-written controller for nfc: PID on the alpha, beta and mu_dot errors.

Nothing here is part of the ``nfc`` package: this file only follows the
controller protocol of :mod:`nfc.control.protocol` (docs/controller.md, "Bring
your own controller").  Fly it from the repository's root::

    nfc run scenarios/pid_doublet.yaml --out results/pid \\
        --controller examples.pid_controller:PidController

or from anywhere with ``--controller path/to/examples/pid_controller.py:PidController``.

Three decoupled loops, with the errors e = x - x_d of the package
(measured minus commanded) and u0 the trimmed deflections:

==========  ========  ================================  ==========================
channel     surface   model of the channel              command [deg]
==========  ========  ================================  ==========================
alpha       elevator  alpha'' = b_e * elevator          u0 - (KP e + KI int e + KD e') / b_e
beta        rudder    beta''  = b_r * rudder            u0 - (KP e + KI int e + KD e') / b_r
mu_dot      aileron   mu_dot' = b_a * aileron           u0 - (KP e + KI int e) / b_a
==========  ========  ================================  ==========================

The control effectivenesses b come from the LQR design's B matrix over the
error states [alpha, beta, mu_dot, alpha', beta'] (:mod:`nfc.control.design`):
b_e = B[alpha', elevator], b_r = B[beta', rudder], b_a = B[mu_dot, aileron].
Dividing by b takes the sign convention from the model (positive elevator is
trailing edge down, so b_e < 0 on the F-16) and makes the gains those of the
channel's response: with KP = wn^2 and KD = 2 zeta wn an alpha or beta loop
is a double integrator placed at natural frequency wn and damping zeta, and
the mu_dot loop a first-order lag of time constant 1 / KP; KI = KP / T_i.
The aircraft's own stiffness and damping, which this model leaves out, act as
disturbances: the roll damping (about 3.2 /s at 152.4 m/s) would leave a
proportional mu_dot loop at KP / (KP + 3.2) of its command, so that loop is
fast (KP = 20 /s, within the aileron actuator's 20 /s) and its integrator
removes the rest.  Fly it with the design point at the flight condition
(``controller: {design: ...}`` in the scenario, as
``scenarios/pid_doublet.yaml`` does), else b, and so the gains, are those of
another dynamic pressure.

The rates e' are backward differences over one frame (zero in the trimmed first
frame) minus the commands' derivatives.  Anti-windup: each integral is clamped
so that its term never commands more than :attr:`PidController.INTEGRAL_LIMIT_DEG`
of deflection; the frames spent at a clamp are counted in the summary.  Per
frame the controller only does scalar arithmetic into preallocated arrays.
"""
from __future__ import annotations

import numpy as np

CHANNELS = ("alpha_deg", "beta_deg", "mu_dot_dps")  # the columns of Reference.tracked
SURFACE = (0, 2, 1)  # surface (elevator, aileron, rudder) index of each channel
B_ENTRY = ((3, 0), (4, 2), (2, 1))  # (row, column) of b in the design's B, per channel


class PidController:
    """PID on the alpha, beta and mu_dot errors onto elevator, rudder and aileron."""

    name = "pid"
    extra_columns = ("alpha_err_int_deg_s", "beta_err_int_deg_s", "mu_dot_err_int_deg")

    #: alpha and beta loops: natural frequency [rad/s] and damping ratio.
    WN_RADPS, ZETA = 4.0, 0.7
    #: mu_dot loop: bandwidth [1/s].
    MU_DOT_BANDWIDTH_PS = 20.0
    #: Integral times T_i of the alpha, beta and mu_dot loops [s].
    INTEGRAL_TIME_S = (1.5, 1.5, 1.0)
    #: Gains per channel (alpha, beta, mu_dot) in units of the channel's response.
    KP = (WN_RADPS**2, WN_RADPS**2, MU_DOT_BANDWIDTH_PS)  # [1/s^2, 1/s^2, 1/s]
    KD = (2 * ZETA * WN_RADPS, 2 * ZETA * WN_RADPS, 0.0)  # [1/s, 1/s, -]
    KI = tuple(kp / ti for kp, ti in zip(KP, INTEGRAL_TIME_S))  # [1/s^3, 1/s^3, 1/s^2]
    #: Largest deflection an integral term may command [deg] (anti-windup).
    INTEGRAL_LIMIT_DEG = 5.0

    def __init__(self, design, settings):
        """``design``: the LQR design (its B matrix gives b); ``settings`` are not used."""
        b = np.array([design.B[row, col] for row, col in B_ENTRY], dtype=float)
        if np.any(b == 0.0):
            raise ValueError(f"a surface has no effect on its channel at the design point: b = {b}")
        self.kp = np.asarray(self.KP) / b  # [deg of surface per unit of error]
        self.ki = np.asarray(self.KI) / b
        self.kd = np.asarray(self.KD) / b
        ki_abs = np.abs(self.ki)
        self.integral_limit = np.divide(self.INTEGRAL_LIMIT_DEG, ki_abs,
                                        out=np.full(3, np.inf), where=ki_abs > 0)
        self._u = np.zeros(3)
        self._integral = np.zeros(3)
        self._prev = np.zeros(3)

    def start(self, reference, u0, columns):
        """Reset the integrators; remember where alpha, beta and mu_dot are in ``y``."""
        self._reference = reference
        self._u0 = np.array(u0, dtype=float)
        self._index = [list(columns).index(name) for name in CHANNELS]
        self._integral[:] = 0.0
        self._clamped_frames = 0

    def command(self, k, y):
        """Absolute elevator, aileron, rudder [deg] at frame ``k``."""
        ref = self._reference
        clamped = False
        for j in range(3):
            x = y[self._index[j]]
            if k == 0:  # the run starts in trim: zero rates
                self._prev[j] = x
            e = x - ref.tracked[k, j]
            e_rate = (x - self._prev[j]) / ref.dt_s - ref.rates[k, j]
            self._prev[j] = x
            limit = self.integral_limit[j]
            integral = self._integral[j] + e * ref.dt_s
            if abs(integral) > limit:
                integral, clamped = (limit if integral > 0 else -limit), True
            self._integral[j] = integral
            s = SURFACE[j]
            self._u[s] = self._u0[s] - (self.kp[j] * e + self.ki[j] * integral
                                        + self.kd[j] * e_rate)
        self._clamped_frames += clamped
        return self._u

    @property
    def extra(self):
        """The integrals of the errors (logged as :attr:`extra_columns`)."""
        return self._integral

    def summary(self):
        """Added to summary.json: frames with an integrator at its clamp."""
        return {"pid_integrator_clamped_frames": int(self._clamped_frames)}

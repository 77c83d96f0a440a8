"""Controller settings: the one source of every design, controller and network default.

:class:`ControllerSettings` (pydantic, frozen, unknown keys refused) holds the
design point and weights of K_p and P (:mod:`nfc.control.design`), the
hyper-parameters of the growing network (:class:`GrbfSettings`, for
:class:`~nfc.control.rbf.GrowingRBFN`) and of the fixed baseline
(:class:`RbfSettings`), and the network input scale.  The library's
constructors, the CLI, scenarios (``controller:``) and sweeps all take their
defaults from here; :func:`settings_with` applies overrides and validates the
result.  Importing this module imports neither JSBSim nor numba.

Units: errors e in [deg] and [deg/s] (Eq. 32), network inputs scaled by
``input_scale`` = [deg, deg, deg/s, deg/s, deg/s, deg/s^2] for
[alpha_d, beta_d, mu_dot_d, alpha_d', beta_d', mu_dot_d'].
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import Any, Literal

from pydantic import Field, ValidationError, model_validator

from ..errors import HyperParameterError
from ..io.schema import Model, Number, integer, number

#: Controllers the package builds by name, with what each is (``nfc run --help``).
#: ``p_inner`` is the baseline of ``grbf``: the same inner loop without the network, so
#: that a difference between them is the network's; ``grbf_frozen`` is ``grbf`` with its
#: learning frozen (units grow as usual, eta, the centre and width steps 0), so that a
#: difference between ``grbf`` and it is the tuning rule's.
CONTROLLER_DESCRIPTIONS = {
    "none": "open loop (the scenario's surface offsets)",
    "p": "the proportional controller at the design point (the paper's)",
    "p_inner": "P on the inner loop of grbf (the network's own baseline)",
    "p_sched": "P with K_p scheduled on the dynamic pressure",
    "rbf": "the paper's fixed RBF network (15 units, weights tuned)",
    "grbf": "the growing, fully tuned RBF network on its inner loop (the default NFC)",
    "grbf_frozen": "grbf with learning frozen: units grow, nothing is tuned",
    "grbf_paper": "the GRBFN with the paper's rule as written (Eq. 34)",
    "grbf_sched": "the GRBFN on top of p_sched",
}
CONTROLLERS = tuple(CONTROLLER_DESCRIPTIONS)

#: Largest network and growth window a run may ask for (each unit and window
#: slot is preallocated, so a typo such as 1e9 must not reach the allocator).
MAX_NEURONS = 10_000
MAX_WINDOW = 100_000
#: Largest LQR / Lyapunov weight and design speed [m/s]: beyond them the Riccati and
#: Lyapunov solvers only overflow.
MAX_WEIGHT = 1e6
MAX_DESIGN_SPEED_MPS = 1000.0
MAX_DESIGN_ALT_M = 30_000.0

#: Smallest RBF width: a width of 1e-300 made exp(-d^2 / width^2) divide by zero (its
#: square underflows); six orders of magnitude below any useful width of the scaled inputs.
MIN_WIDTH = 1e-6

Positive = number(gt=0)
NonNegative = number(ge=0)
Width = number(ge=MIN_WIDTH)
Finite = Number
Weight = number(ge=0, le=MAX_WEIGHT)
PositiveWeight = number(gt=0, le=MAX_WEIGHT)


def _vector(length: int, default: tuple[float, ...]):
    return Field(default, min_length=length, max_length=length)


class _Settings(Model):
    """Frozen; unknown keys refused (:class:`nfc.io.schema.Model`)."""


class DesignSettings(_Settings):
    """Design point of K_p (section 3.3) and the LQR / Lyapunov weights.

    ``Q`` weights the errors [alpha, beta, mu_dot, alpha', beta'], ``R`` the
    surfaces [elevator, aileron, rudder] (LQR, Eq. 7); ``Q_lyapunov`` is Q_P of
    J^T P + P J = -Q_P (Eq. 12-13), positive definite.
    """

    vt_mps: number(gt=0, le=MAX_DESIGN_SPEED_MPS) = 70.0
    alt_m: number(ge=0, le=MAX_DESIGN_ALT_M) = 1000.0
    Q: tuple[Weight, ...] = _vector(5, (10.0, 10.0, 1.0, 0.1, 0.1))
    R: tuple[PositiveWeight, ...] = _vector(3, (1.0, 1.0, 1.0))
    Q_lyapunov: tuple[PositiveWeight, ...] = _vector(5, (1.0, 30.0, 3.0, 1.0, 30.0))


class GrbfSettings(_Settings):
    """Hyper-parameters of :class:`~nfc.control.rbf.GrowingRBFN` and its NFC.

    Tuning (Eq. 32-34): ``learning_rate`` eta of the weights (0: learning frozen, ``grbf_frozen``), ``center_gain``
    and ``width_gain`` scale eta for centres and widths, ``dead_zone`` e_0 on
    ||e||, ``weight_bound`` N of ||W|| <= sqrt(h) N.  Growth (MRAN, section 2.7):
    ``error_threshold`` E_1 on ||e||, ``distance_threshold`` E_2 on the
    distance to the nearest centre, ``rms_threshold`` E_3 on the RMS of ||e||
    over ``window`` frames; a new unit has width ``overlap`` (kappa) times that
    distance (the first ``initial_width``), at least ``min_width``, and weight
    ``growth_gain`` K_p e.

    Robust adaptation (issue 10): the defaults (learning rate, the gains, the
    growth thresholds, the weight bound, and normalisation, leakage,
    e-modification, the dead zone on ||e||_P and the leakage inside it, the
    q_bar-scaled direction, command limiting and the growth freeze on, the output
    not anchored at trim) were chosen
    by ``nfc tune`` on the tuning halves of the envelope suite, the extra tuning
    rolls of ``suites/envelope_tuning2.yaml`` and the tuning doublets of
    ``suites/doublets_tuning.yaml`` (README, "The envelope suite"; the sixteenth
    search, with the tuning half of ``suites/learning_rate_band.yaml`` too, on the
    inner loop of :class:`InnerLoopSettings` with its roll-rate limit, command-rate
    saturation and departures failures), rounded to two digits, and the elevator's own
    dead zone by the seventeenth (on the same data: its trial 1, the sixteenth's settings
    with 0.5, which none of the other trials beat); the q_bar input's scale 0.25 after
    the eighteenth, on the same data (of 0.1, 0.25, 0.5, 1 and 2 over its settings, the
    lowest objective; README, "The envelope suite and honest tuning"); the step, the
    growth gain and thresholds and the aileron's and rudder's gains by the twenty-third,
    with the inner loop's roll feedforward (its trial 37, rounded);
    ``weight_bound_mode`` ``project`` (W scaled back onto the bound after
    every step) or ``freeze`` (Eq. 34 as written: no tuning step while
    ||W|| > sqrt(h) N); ``normalization`` gamma of the normalised step
    eta / (1 + gamma ||alpha||^2); ``leakage`` sigma and ``e_modification`` nu
    of -eta (sigma + nu ||B^T P e||) W on the weights, ``leakage_onset`` M_0 of the
    switching sigma-modification (that leakage off while ||W|| <= M_0 sqrt(h) N,
    full at the bound; 0: always on), ``dead_zone_leakage`` sigma_0 of the leakage
    W <- (1 - eta sigma_0) W in the frames a dead zone stops the step (0: W held);
    ``center_bound``
    (the box |mu_i| <= b of the scaled inputs) and ``max_width`` projections
    (0: none); ``dead_zone_p`` e_0 on ||e||_P = sqrt(e^T P e); MRAN's decaying
    distance threshold E_2(n) = max(E_2 ``distance_decay``^n, ``distance_min``)
    and pruning of units whose normalised contribution stays below
    ``prune_threshold`` for ``prune_window`` frames (0: none); ``trim_anchor`` the
    output g(zeta) - g(0), zero at the trim input;
    ``qbar_exponent`` m of the learning direction (q_bar / q_bar_design)^m B_0^T P e
    (Case 1 of section 2.5 with k(t) from the dynamic pressure: m = 1; a step
    inversely proportional to the control effectiveness: m = -1);
    ``output_filter_radps`` a first-order lag on the network's output (0:
    none); ``saturation`` ``freeze`` stops learning in the direction of a
    surface command beyond its stop, ``clip`` also removes the network's
    share of a command beyond a stop, ``limit`` also holds the whole command
    within the stops (command limiting), ``rate`` also holds its change per frame
    within the surface's rate limit (a command rate limiter), ``actuator`` instead
    holds it within reach of the modelled actuator position (as near as the
    actuator can follow at its full rate); ``growth_freeze`` (with a saturation
    mode) zeroes a new unit's starting weight on a surface whose command it would
    push further against a limit, as the learning step is (measured on the doublets
    of ``suites/doublets_tuning.yaml`` and on the tuning rolls: README, "Doublets");
    ``dead_zone_pitch`` e_0 of a dead zone of the elevator's own, on the (alpha, alpha')
    block of ||e||_P: the elevator's step is also taken while that norm is at least
    e_0, though ||e||_P is inside ``dead_zone_p`` (0: one dead zone for all three);
    ``qbar_input`` s_q adds the measured dynamic pressure to the network's input,
    ln(q_bar / q_bar(0)) / s_q (0: none, the paper's input of the commands alone),
    low-passed with time constant ``qbar_input_tau_s`` [s] (0: unfiltered);
    ``learning_rate_scale`` multiplies ``learning_rate`` (eta = learning_rate x scale, the
    centre and width steps with it): a band of steps relative to whatever eta is, as
    ``suites/learning_rate_band.yaml`` flies (1: eta as set);
    ``elevator_gain``,
    ``aileron_gain`` and ``rudder_gain`` a diagonal adaptation gain on the learning direction (1: the
    paper's scalar eta).  The equations and references are in
    :mod:`nfc.control.rbf` and :mod:`nfc.control.controller`.
    """

    learning_rate: NonNegative = 0.018
    learning_rate_scale: Positive = 1.0
    center_gain: NonNegative = 0.007
    width_gain: NonNegative = 0.0047
    dead_zone: NonNegative = 0.2
    weight_bound: Positive = 2.5
    error_threshold: NonNegative = 3.4
    distance_threshold: NonNegative = 0.47
    rms_threshold: NonNegative = 1.0
    window: integer(ge=1, le=MAX_WINDOW) = 50
    overlap: Positive = 0.8
    initial_width: Width = 0.5
    min_width: Width = 0.05
    max_neurons: integer(ge=1, le=MAX_NEURONS) = 50
    growth_gain: Finite = 0.99
    weight_bound_mode: Literal["project", "freeze"] = "project"
    normalization: NonNegative = 2.1
    leakage: NonNegative = 0.097
    e_modification: NonNegative = 0.031
    leakage_onset: number(ge=0, lt=1) = 0.26
    dead_zone_leakage: NonNegative = 0.69
    center_bound: NonNegative = 0.0
    max_width: NonNegative = 0.0
    dead_zone_p: NonNegative = 2.1
    distance_decay: number(gt=0, le=1) = 1.0
    distance_min: NonNegative = 0.0
    prune_threshold: number(ge=0, lt=1) = 0.0
    prune_window: integer(ge=1, le=MAX_WINDOW) = 50
    trim_anchor: bool = False
    qbar_exponent: number(ge=-2, le=2) = 0.88
    output_filter_radps: NonNegative = 0.0
    saturation: Literal["ignore", "freeze", "clip", "limit", "rate", "actuator"] = "rate"
    growth_freeze: bool = True
    elevator_gain: Positive = 1.5
    aileron_gain: Positive = 0.85
    rudder_gain: Positive = 0.91
    dead_zone_pitch: NonNegative = 0.5
    qbar_input: NonNegative = 0.25
    qbar_input_tau_s: number(ge=0, le=100) = 0.0

    @model_validator(mode="after")
    def _width_floor(self) -> GrbfSettings:
        if self.min_width > self.initial_width:
            raise ValueError(f"min_width ({self.min_width:g}) must not exceed initial_width "
                             f"({self.initial_width:g})")
        if self.max_width and self.max_width < self.initial_width:
            raise ValueError(f"max_width ({self.max_width:g}) must be 0 (no bound) or at least "
                             f"initial_width ({self.initial_width:g})")
        if self.eta * self.dead_zone_leakage > 1.0:  # 1 - eta sigma_0 would flip W
            raise ValueError(f"dead_zone_leakage ({self.dead_zone_leakage:g}) times the "
                             f"learning rate ({self.eta:g}) must not exceed 1")
        if self.distance_min > self.distance_threshold:
            raise ValueError(f"distance_min ({self.distance_min:g}) must not exceed "
                             f"distance_threshold ({self.distance_threshold:g})")
        return self

    @property
    def eta(self) -> float:
        """The step the network takes: ``learning_rate`` x ``learning_rate_scale``."""
        return self.learning_rate * self.learning_rate_scale

    def paper(self) -> GrbfSettings:
        """These settings with the paper's rule as written (``grbf_paper``)."""
        return self.model_copy(update=PAPER_RULE)


#: What :meth:`GrbfSettings.paper` sets: the paper's rule as written -- the update
#: frozen while ||W|| > sqrt(h) N (Eq. 34), a constant E_2, no modification, the
#: command not limited -- with the step and gains searched for it on the paper's
#: roll before the envelope suite existed (eta 0.015, centre and width gains 0.01,
#: growth gain 0.4, E_1 2.0, E_2 0.3, N 10).
PAPER_RULE: dict[str, Any] = {
    "normalization": 0.0, "leakage": 0.0, "e_modification": 0.0, "leakage_onset": 0.0,
    "dead_zone_leakage": 0.0, "dead_zone_pitch": 0.0, "qbar_input": 0.0,
    "qbar_input_tau_s": 0.0, "center_bound": 0.0,
    "max_width": 0.0, "dead_zone_p": 0.0, "distance_decay": 1.0, "distance_min": 0.0,
    "prune_threshold": 0.0, "qbar_exponent": 0.0, "output_filter_radps": 0.0,
    "saturation": "ignore", "weight_bound_mode": "freeze", "learning_rate": 0.015,
    "center_gain": 0.01, "width_gain": 0.01, "growth_gain": 0.4, "distance_threshold": 0.3,
    "trim_anchor": False, "weight_bound": 10.0, "error_threshold": 2.0,
    "elevator_gain": 1.0, "aileron_gain": 1.0, "rudder_gain": 1.0}


class RbfSettings(_Settings):
    """The fixed baseline: a grid of 5 x 3 = 15 units over the scaled
    (alpha_d, mu_dot_d) plane, the other inputs at 0, one width, weights only."""

    alpha_levels: tuple[Finite, ...] = Field((0.0, 0.25, 0.5, 0.75, 1.0), min_length=1)
    mu_dot_levels: tuple[Finite, ...] = Field((0.0, 0.5, 1.0), min_length=1)
    width: Width = 0.25
    learning_rate: Positive = 0.015
    dead_zone: NonNegative = 0.2
    weight_bound: Positive = 10.0


class ScheduleSettings(_Settings):
    """The gain schedule of ``p_sched`` and ``grbf_sched``: K_p, P and B designed
    (as :class:`DesignSettings`' point, with its weights) at trims at each of
    ``vt_mps`` (increasing) and ``alt_m``, interpolated linearly each frame on
    ``variable``: the measured dynamic pressure ``qbar_pa`` (to which the
    control effectiveness is proportional), the airspeed ``vt_mps`` or the angle
    of attack ``alpha_deg`` (the designs ordered by their trim alpha, which falls
    as the trim speed rises: a high-alpha maneuver flown on the gains of a
    high-alpha trim); held at the end points outside the schedule."""

    vt_mps: tuple[Positive, ...] = (70.0, 100.0, 130.0, 160.0, 200.0)
    alt_m: NonNegative = 1000.0
    variable: Literal["qbar_pa", "vt_mps", "alpha_deg"] = "qbar_pa"

    @model_validator(mode="after")
    def _increasing(self) -> ScheduleSettings:
        v = self.vt_mps
        if len(v) < 2:
            raise ValueError(f"a schedule needs at least two design points, got {list(v)}")
        if any(b <= a for a, b in zip(v, v[1:])):
            raise ValueError(f"the design points must increase, got {list(v)}")
        return self


class InnerLoopSettings(_Settings):
    """The inner loop of the default NFC (``grbf``) and of ``p_inner``: K_p, B_0 and P
    designed (with :class:`DesignSettings`' weights, at its altitude) at a trim
    ``speed_ratio`` times the design point's speed -- a slower trim sits at a higher
    alpha, where the LQR coordinates a roll about the velocity vector with the rudder
    (README, "What sets max |beta|") -- and each surface's row of K_p scaled,
    K_p,i(t) = K_p,i min(1, (q_bar_d / q_bar)^m_i), with m_i = ``qbar_exponent`` on the
    aileron's and rudder's rows and ``elevator_qbar_exponent`` on the elevator's: the
    gains scaled down as the dynamic pressure, to which the control effectiveness is
    proportional, rises above the inner loop's design q_bar_d (scheduling on dynamic
    pressure; Rugh & Shamma 2000, Automatica 36(10)), so that the loop gain of a
    high-alpha design stays that of its trim.  The elevator's exponent is 0 (its row
    not scaled): through the seventeenth search one exponent scaled all three rows, and
    the elevator's row lowered with the others cost alpha tracking at high q_bar
    (README, "The NFC's inner loop").  Set it equal to ``qbar_exponent`` for one
    exponent on all rows.
    ``beta_weight_scale`` multiplies the LQR weight on beta (Q[1] of
    :class:`DesignSettings`) in that design alone: the price of sideslip against the
    other errors and the surfaces, of which max |beta| is the target the inner loop
    missed.  ``beta_weight_fade_start`` r_0 and ``beta_weight_fade_end`` r_1 fade it
    out with the measured speed: K_p, B_0^T P and P are the weighted design's up to V_t
    = r_0 V_d (V_d the design point's speed), those of the same trim with beta's design
    weight from r_1 V_d, and linear in V_t between
    (:func:`~nfc.control.factory.inner_schedule_for`; a gain schedule over the weights
    at one trim, so that the coordination, the feedforward and the q_bar scaling keep
    their trim); 0: not faded.  A constant weight 2 chose lowest on the 632 tuning samples
    once the objective counted issue 10's 1 deg sideslip target and took the validation
    median max |beta| from 1.08 to 0.73 deg, but it doubled the departures on the
    validation doublets and on the 240 further tuning doublets of
    ``suites/doublets_tuning2.yaml`` (5 failures at 1, 12 at 2), all of them fast
    doublets, 2.4-2.7 times their design speed; the rolls' sideslip is made after the
    pull has slowed the aircraft.  The defaults, 2.5 faded over 1.8-2.2, scored lowest
    of the weights 1-3 and fades over 1.5-2.4 flown on all 872 tuning samples (0.5424
    against 0.5995 at 1 unfaded, 7 failures against 8; README, "The β weight faded with
    speed").
    ``elevator_weight_scale`` multiplies the LQR weight on the elevator (R[0])
    in that design alone: a dearer elevator lowers the pitch gains, so that a fast alpha
    command drives the elevator into its rate limit less, where the rate-limited loop
    overshoots (the doublets of ``suites/doublets_tuning.yaml``: README, "Doublets");
    P keeps the design's R.  ``alpha_rate_limit_dps`` L_alpha limits the rate of the
    alpha command the loop tracks, |alpha_d'| <= L_alpha (a command limiter ahead of the
    pitch loop, :func:`~nfc.control.controller.limited_alpha`; 0: none): the other
    remedy for that overshoot, which leaves the pitch gains alone.  Its default, 13 deg/s,
    was chosen on the 512 tuning samples over the shipped settings (README, "The envelope
    suite and honest tuning"): 12 deg/s scored a little lower, but cut the pull of the
    paper's roll, the tuning maneuver (alpha from trim to 30 deg over 3 s, 13.3 deg/s at
    most), and grew its network to 15 units, the issue's bound; a doublet's ramps are
    limited at either.
    ``roll_feedforward`` f feeds the commanded roll acceleration forward, u = u_0 +
    u_ff + K_p e with u_ff = f min(1, q_bar_d / q_bar) B_3^-1 [mu_dot_d'', 0, 0] (B_3 the
    design model's rows of mu_dot'', alpha'' and beta'': the surfaces that start the
    commanded roll about the velocity vector without sideslip at the design trim, a
    two-degree-of-freedom controller's feedforward; Astrom & Murray, Feedback Systems),
    its aileron and rudder rotated with the measured alpha by ``feedforward_rotation``
    c_ff as ``coordination`` rotates K_p, a = c_ff (alpha_d - alpha) both ways
    (:func:`~nfc.control.controller._feedforward`); 0: none.  A proportional loop
    answers a roll command only once its error has grown, and the network starts every
    run empty, so a roll's onset is flown on K_p's coordination alone, which is that of
    the design trim's alpha (README, "The inner loop's roll feedforward").
    ``feedforward_max_dps2`` A clips the roll acceleration fed forward to |mu_dot_d''|
    <= A (0: none): a doublet's roll-rate reversal commands up to 400 deg/s^2, ten
    times a roll's onset.  Its default, 30 deg/s^2, was chosen by hand on the 512 tuning
    samples over the twenty-third search's settings (of 0, 30, 45, 60 and 90 the lowest
    objective, the only one without the band's departure: README, "The inner loop's
    roll feedforward").
    ``roll_rate_feedforward`` c_s feeds the commanded roll rate forward, u_ss = -c_s
    (V_d / V) B_lat^-1 A_lat[:, mu_dot] mu_dot_d (the design model's mu_dot'' and beta''
    rows, its aileron and rudder: the surfaces that hold the commanded rate against the
    roll damping without sideslip, the rate derivatives scaled as 1 / V), rotated as u_ff
    is; 0: none.  A proportional loop holds a roll rate only from a standing error: on
    the paper's roll mu_dot stayed near 20 of the commanded 30 deg/s.
    ``alpha_integral_radps`` omega_I makes the loop proportional-integral in alpha, u =
    u_0 + K_p (e + omega_I [z_I, 0, 0, 0, 0]) with z_I the integral of the alpha error,
    held while the command is at a stop and clamped to |omega_I z_I| <=
    ``alpha_integral_max_deg`` (0: not clamped; :func:`~nfc.control.controller._integral`);
    0: none.  It removes the standing alpha error a proportional loop holds as the trim
    changes, e.g. as the c172x banks, descends and gains speed.  On beta and mu_dot too
    it wound up where the speed decays and the roll-rate limit cuts the command (a long
    fast roll at trim throttle, README "The inner loop's integral on alpha").  Unclamped,
    0.1 rad/s scored lowest on the 512 tuning samples and was shipped once: with the
    elevator at 30 % of its effectiveness (``sweeps/elevator_effectiveness.yaml``) it
    wound up over the eleven seconds at alpha 30 deg that the weak elevator reaches only
    slowly (never at a stop, so never held) and overshot the recovery, flagged unstable
    for the GRBFN and ``p_inner`` in all three cases.  The clamp bounds the integral's
    authority to a standing error of z_max: of omega_I 0.1-2 rad/s and z_max 0.15-4 deg
    (and none) 2 rad/s with 0.15 deg scored lowest on the tuning samples (0.1370 against
    0.2468 without the integral), and neither it nor those flown there with omega_I 0.1 or
    0.2 and z_max 0.5-2 deg is unstable in that sweep.
    ``beta_integral_radps`` and ``roll_rate_integral_radps`` integrate the beta and
    mu_dot errors likewise, clamped by ``beta_integral_max_deg`` and
    ``roll_rate_integral_max_dps`` (README, "The lateral integrals"); 0: none.
    ``roll_rate_limit_dps`` L limits the roll-rate command the loop tracks to
    |mu_dot_d| <= L sqrt(q_bar / q_bar_d) (an envelope limiter against the inertia
    coupling of a fast roll at low dynamic pressure, :mod:`nfc.control.controller`;
    0: none).  ``pitch_speed_ratio``, if not 0, designs the longitudinal loop (the
    elevator from alpha and alpha') at that ratio times the design speed and the
    lateral-directional loop at ``speed_ratio``, decoupled
    (:func:`~nfc.control.design.decoupled_model`): the coordination of a high-alpha
    trim without its pitch gains at high q_bar.  ``coordination`` c rotates the
    aileron's and rudder's rows of K_p with the measured alpha above the design trim's,
    K_lat(t) = B^-1 R(a) B K_lat with a = c (alpha_d - alpha) for alpha > alpha_d, |a| at
    most ``coordination_max_deg`` (B the design's body-axis [p', r'] per [aileron,
    rudder], R the rotation of (p, r) into stability axes): at c = 1 the loop asks at
    alpha for the stability-axis accelerations it was designed to ask for at alpha_d,
    so that a roll about the velocity vector gets the yaw rate r = mu_dot sin(alpha) it
    needs (Stevens, Lewis & Johnson 2016, the stability axes; README, "What sets max
    |beta|"); 0: none.  Below alpha_d the design's own coordination is kept: rotated
    both ways, it raised the GRBFN's median max |beta| on the tuning rolls from 1.05
    to 1.22 deg.  ``speed_ratio`` 1, both exponents 0, ``coordination`` 0,
    both feedforwards and the integral 0, both weight scales 1 and both rate limits 0: the
    design point's constant K_p, the paper's experiment (``p``, ``rbf`` and
    ``grbf_paper`` always fly that; ``p_sched`` and ``grbf_sched`` their schedule).

    The default, 0.86 (60.2 m/s for the F-16's 70 m/s design, trim alpha 22 deg), and
    the constant K_p were chosen on the tuning half of the envelope suite
    (``scripts/baseline_study.sh``; README, "The NFC's inner loop"): of the speed
    ratios 0.79-0.86 and q_bar exponents 0-1 flown there, the only one with no
    failure of the GRBFN.  The roll-rate limit was first measured with the eighth
    search's network settings on the tuning half and the extra tuning rolls of
    ``suites/envelope_tuning2.yaml`` (README, "The roll-rate limiter": without it a
    long fast roll at trim throttle departs in pitch at its arrest; 55 deg/s was best
    of 0 and 30-100 deg/s), then searched with the network (30-100 deg/s) by the
    eleventh search on the same rolls, which chose 59 deg/s; the twelfth, with the
    tuning doublets too, kept 59 deg/s and set the q_bar exponent to 0.012; the
    thirteenth chose 41 deg/s and 0.037 (K_p 8 % lower at ten times q_bar_d), the
    fifteenth 40 deg/s and 0.014, the sixteenth 51 deg/s and 0.046, which the
    eighteenth kept, with the elevator's exponent 0.  The roll feedforward (0.64, its
    rotation 1.2) and the coordination (0.15, its cap 28 deg) are the twenty-third
    search's, with the network's step, growth and lateral gains, on the 512 tuning
    samples (README, "The inner loop's roll feedforward"; its trial 37, rounded)."""

    speed_ratio: number(gt=0, le=2) = 0.86
    pitch_speed_ratio: number(ge=0, le=2) = 0.0
    qbar_exponent: number(ge=0, le=2) = 0.046
    elevator_qbar_exponent: number(ge=0, le=2) = 0.0
    beta_weight_scale: number(gt=0, le=100) = 2.5
    beta_weight_fade_start: number(ge=0, le=10) = 1.8
    beta_weight_fade_end: number(ge=0, le=10) = 2.2
    roll_rate_limit_dps: number(ge=0, le=1000) = 51.0
    coordination: number(ge=0, le=10) = 0.15
    coordination_max_deg: number(gt=0, le=90) = 28.0
    elevator_weight_scale: number(gt=0, le=1000) = 1.0
    alpha_rate_limit_dps: number(ge=0, le=1000) = 13.0
    roll_feedforward: number(ge=0, le=10) = 0.64
    feedforward_rotation: number(ge=0, le=10) = 1.2
    feedforward_max_dps2: number(ge=0, le=10000) = 30.0
    roll_rate_feedforward: number(ge=0, le=10) = 0.0
    alpha_integral_radps: number(ge=0, le=100) = 2.0
    alpha_integral_max_deg: number(ge=0, le=90) = 0.15
    beta_integral_radps: number(ge=0, le=100) = 0.0
    beta_integral_max_deg: number(ge=0, le=90) = 0.0
    roll_rate_integral_radps: number(ge=0, le=100) = 0.0
    roll_rate_integral_max_dps: number(ge=0, le=1000) = 0.0

    @model_validator(mode="after")
    def _fade(self) -> InnerLoopSettings:
        start, end = self.beta_weight_fade_start, self.beta_weight_fade_end
        if (start or end) and not 0 < start < end:
            raise ValueError(f"beta_weight_fade_start ({start:g}) and beta_weight_fade_end "
                             f"({end:g}) must be 0 (no fade) or 0 < start < end, a schedule "
                             "of two speeds")
        return self

    @property
    def fades_beta_weight(self) -> bool:
        """A fade is set and has a weight to fade (``beta_weight_scale`` not 1)."""
        return bool(self.beta_weight_fade_start) and self.beta_weight_scale != 1.0

    def weights(self, design: DesignSettings) -> tuple[float, ...]:
        """The LQR weights Q of the inner loop: ``design``'s, Q_beta scaled."""
        Q = list(design.Q)
        Q[1] *= self.beta_weight_scale
        return tuple(Q)

    def input_weights(self, design: DesignSettings) -> tuple[float, ...]:
        """The LQR weights R of the inner loop: ``design``'s, the elevator's scaled."""
        R = list(design.R)
        R[0] *= self.elevator_weight_scale
        return tuple(R)


class ControllerSettings(_Settings):
    """Every setting of the conventional controller and the two networks."""

    design: DesignSettings = DesignSettings()
    schedule: ScheduleSettings = ScheduleSettings()
    inner: InnerLoopSettings = InnerLoopSettings()
    grbf: GrbfSettings = GrbfSettings()
    rbf: RbfSettings = RbfSettings()
    input_scale: tuple[Positive, ...] = _vector(6, (30.0, 10.0, 30.0, 15.0, 10.0, 30.0))

    def to_dict(self) -> dict:
        """Plain JSON-ready values (tuples as lists)."""
        return self.model_dump(mode="json")


#: The parts of :class:`ControllerSettings` that are groups of fields.
SETTINGS_PARTS = {"design": DesignSettings, "schedule": ScheduleSettings,
                  "inner": InnerLoopSettings, "grbf": GrbfSettings, "rbf": RbfSettings}
DEFAULTS = ControllerSettings()


def validation_message(exc: ValidationError) -> tuple[str, str]:
    """(dotted location, message) of the first error of ``exc``, for one-line errors."""
    err = exc.errors()[0]
    ctx = err.get("ctx") or {}
    loc = ".".join(str(part) for part in tuple(err["loc"]) + tuple(ctx.get("at", ())))
    if err["type"] == "nfc_unknown_key":
        return loc, f"unknown key (expected one of: {', '.join(ctx['expected'])})"
    msg = err["msg"].removeprefix("Value error, ")
    if "input" in err and err["type"] != "missing" and not isinstance(err["input"], Mapping):
        msg += f", got {err['input']!r}"
    return loc, msg


def settings_with(overrides: Mapping[str, Any], base: ControllerSettings = DEFAULTS
                  ) -> ControllerSettings:
    """``base`` with ``overrides`` applied and the result validated:
    ``{"design": {...}, "grbf": {...}, "rbf": {...}, "input_scale": [...]}``.

    Raises :class:`~nfc.errors.HyperParameterError` naming the setting.
    """
    merged = base.model_dump()
    for part, values in overrides.items():
        if isinstance(values, Mapping) and isinstance(merged.get(part), dict):
            merged[part] = {**merged[part], **values}
        else:
            merged[part] = values
    try:
        return ControllerSettings.model_validate(merged)
    except ValidationError as exc:
        loc, msg = validation_message(exc)
        raise HyperParameterError(f"controller setting {loc}: {msg}") from None

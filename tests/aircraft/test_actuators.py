"""Actuator dynamics in time-stepped runs (dt = 0.01 s) from a run_ic'd state.

README "Control actuators": first order, 20.2 rad/s; elevator +-25 deg / 60 deg/s,
aileron +-20 deg / 80 deg/s, rudder +-30 deg / 120 deg/s.
README "Leading-edge flap": 1/(0.136 s + 1), 0..25 deg, 25 deg/s rate limit.

The form is that of Stevens & Lewis (and TP-1538): the rate limit acts on the lag's own
rate, and the position is the only state,

    x' = clip(w (clip(u, stops) - x), +-r),   x within the stops.

For a command held constant from x0 its solution is, with e0 = u - x0 and the knee
b = r/w: if |e0| > b a ramp at the rate limit, x = x0 + sign(e0) r t, until |u - x| = b at
t1 = (|e0| - b)/r, then the exponential tail x = u - sign(e0) b exp(-w (t - t1)); if
|e0| <= b the pure exponential x = u - e0 exp(-w t).  :func:`held` is that solution.

The command written before a frame is held over that frame, and the model integrates the
equation over the frame with this closed-form solution (scripts/generate_f16_tp1538.py,
``rate_limited_actuator``), so there is no integration error at the frame time: positions
are compared with the continuous solution to TOL = 1e-9 deg, which is floating-point
round-off only (about 1e-15 deg of a 25 deg deflection per frame, over at most a few
hundred frames, ~1e-13 deg) with margin.  A first-order discretisation at this frame time
would be off by percent (explicit Euler at w dt = 0.2 moves 10 % too far in the first
frame), JSBSim's Tustin ``<actuator>`` by about half a frame (0.09 of a step's size at
20.2 rad/s), and its rate limit on an unlimited lag by up to 0.77 deg for a 10 deg aileron
step -- each far outside TOL.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import reference_buildup as ref
from f16_harness import DT, load_fdm, set_state

SURFACES = {
    # name: (position limit, rate limit deg/s)
    "elevator": (ref.ELEVATOR_LIMIT_DEG, ref.ELEVATOR_RATE_DPS),
    "aileron": (ref.AILERON_LIMIT_DEG, ref.AILERON_RATE_DPS),
    "rudder": (ref.RUDDER_LIMIT_DEG, ref.RUDDER_RATE_DPS),
}
OMEGA = ref.ACTUATOR_BANDWIDTH_RADPS  # rad/s
LEF_OMEGA = 1 / 0.136  # rad/s
TOL = 1e-9  # deg: round-off only (module docstring)
CMDS = {"elevator": "de", "aileron": "da", "rudder": "dr"}


@pytest.fixture(scope="module")
def fdm():
    return load_fdm(DT)


def held(x0_deg, u_deg, omega_radps, rate_dps, t_s):
    """x(t) of x' = clip(omega (u - x), +-rate) from x(0) = x0 with u held (module docstring)."""
    t_s = np.asarray(t_s, float)
    e0_deg = u_deg - x0_deg
    sign, knee_deg = math.copysign(1.0, e0_deg), rate_dps / omega_radps
    if abs(e0_deg) <= knee_deg:
        return u_deg - e0_deg * np.exp(-omega_radps * t_s)
    t1_s = (abs(e0_deg) - knee_deg) / rate_dps
    return np.where(t_s < t1_s, x0_deg + sign * rate_dps * t_s,
                    u_deg - sign * knee_deg * np.exp(-omega_radps * (t_s - t1_s)))


def piecewise(x0_deg, commands, omega_radps, rate_dps, times_s):
    """The continuous solution for a command held piecewise: ``commands`` is
    [(t_start_s, u_deg), ...], the first at t = 0; evaluated at ``times_s``."""
    out = np.empty(len(times_s))
    starts_s = [c[0] for c in commands] + [math.inf]
    x_deg = x0_deg
    for (t0_s, u_deg), t_next_s in zip(commands, starts_s[1:]):
        sel = (times_s >= t0_s) & (times_s <= t_next_s)
        out[sel] = held(x_deg, u_deg, omega_radps, rate_dps, times_s[sel] - t0_s)
        if math.isfinite(t_next_s):
            x_deg = float(held(x_deg, u_deg, omega_radps, rate_dps, t_next_s - t0_s))
    return out


def fly(fdm, surface, start, commands, frames):
    """run_ic (trim flag) with ``surface`` commanded to ``start``, then fly ``frames`` frames,
    writing the command of ``commands`` ({frame: value}) before the frame it acts over.

    Returns the positions [x_0 (after run_ic), x_1, ..., x_frames] and their times k dt.
    """
    set_state(fdm, alpha=3.0, vt=600.0, h=15000.0, theta=3.0, throttle=0.6, **{CMDS[surface]: start})
    assert fdm["simulation/dt"] == pytest.approx(DT)
    pos = [fdm[f"fcs/{surface}-pos-deg"]]
    for k in range(frames):
        if k in commands:
            fdm[f"fcs/{surface}-cmd-deg"] = commands[k]
        fdm.run()
        pos.append(fdm[f"fcs/{surface}-pos-deg"])
    return np.array(pos), np.arange(frames + 1) * DT


# --------------------------------------------------------------------------
# Surfaces


@pytest.mark.parametrize("surface", list(SURFACES))
def test_steady_at_the_start(fdm, surface):
    """run_ic puts the actuator at its clipped command; with the command unchanged it
    stays there exactly from the first frame on (no settling, nothing to catch up)."""
    x, _ = fly(fdm, surface, 7.0, {}, 20)
    assert np.all(x == 7.0)
    # the rule is the model's, not the trim flag's: while integration is suspended
    # (simulation/dt = 0) the actuator is in steady state, fcs/actuators-init-steady = 1
    fdm[f"fcs/{surface}-cmd-deg"] = -4.0
    assert fdm["fcs/actuators-init-steady"] == 1.0
    fdm.run_ic()
    assert fdm[f"fcs/{surface}-pos-deg"] == -4.0
    # ... or, with fcs/actuators-init-steady = 0 (the harness without its trim flag),
    # keeps its position through run_ic
    set_state(fdm, **{CMDS[surface]: 3.0}, trim=False)
    assert fdm[f"fcs/{surface}-pos-deg"] == -4.0


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("start,target", [(0.0, 1.0), (0.0, -1.0), (5.0, 6.0), (-3.0, -4.0)])
def test_small_step_is_a_pure_exponential(fdm, surface, start, target):
    """A 1 deg step (w * 1 deg = 20.2 deg/s, below every rate limit) is
    x(t) = u - (u - x0) exp(-w t) -- for x0 = 0, x = u (1 - exp(-w t)) -- at every frame,
    starting in the frame after the command is written (no half-frame delay)."""
    x, t = fly(fdm, surface, start, {0: target}, 150)
    assert x[0] == start
    np.testing.assert_allclose(x, target - (target - start) * np.exp(-OMEGA * t), rtol=0, atol=TOL)
    assert x[1] - start == pytest.approx((target - start) * (1 - math.exp(-OMEGA * DT)), abs=TOL)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_large_step_is_a_ramp_then_the_exponential_tail(fdm, surface, sign):
    """-0.8 -> +0.8 of the stop: a ramp at exactly the rate limit until w (u - x) = r, at
    t1 = (|u - x0| - r/w)/r (between frames), then x = u - (r/w) exp(-w (t - t1))."""
    limit, rate = SURFACES[surface]
    x0, u = -sign * 0.8 * limit, sign * 0.8 * limit
    x, t = fly(fdm, surface, x0, {0: u}, 200)
    knee_deg = rate / OMEGA
    t1_s = (abs(u - x0) - knee_deg) / rate
    ramp, tail = t <= t1_s, t >= t1_s
    assert ramp.sum() >= 10 and tail.sum() >= 100
    np.testing.assert_allclose(x[ramp], x0 + sign * rate * t[ramp], rtol=0, atol=TOL)
    np.testing.assert_allclose(x[tail], u - sign * knee_deg * np.exp(-OMEGA * (t[tail] - t1_s)),
                               rtol=0, atol=TOL)
    # frames wholly on the ramp move by exactly r dt; none moves faster
    steps = np.diff(x) * sign
    assert np.all(steps <= rate * DT + TOL)
    assert np.sum(np.abs(steps - rate * DT) < TOL) == math.floor(t1_s / DT + 1e-9)


def test_aileron_step_and_rudder_doublet_do_not_run_ahead(fdm):
    """The cases where JSBSim's ``<actuator>`` (rate limit after an unlimited lag) ran ahead
    of a rate-saturated actuator: a 10 deg aileron step (0.77 deg ahead at the end of the
    ramp) and a +10 -> -10 deg rudder doublet reversed before the surface arrives (1.6 deg
    ahead).  Both follow the continuous solution, piece by piece."""
    x, t = fly(fdm, "aileron", 0.0, {0: 10.0}, 100)
    np.testing.assert_allclose(x, held(0.0, 10.0, OMEGA, 80.0, t), rtol=0, atol=TOL)
    x, t = fly(fdm, "rudder", 0.0, {0: 10.0, 5: -10.0}, 100)
    np.testing.assert_allclose(x, piecewise(0.0, [(0.0, 10.0), (5 * DT, -10.0)], OMEGA, 120.0, t),
                               rtol=0, atol=TOL)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_nothing_winds_up_at_the_stops(fdm, surface, sign):
    """Commanded three times past the stop for 1 s, then as far past the other stop.  The
    command is clipped to the stop, so the surface closes on it (ramp, then the exponential
    tail) and never passes it; after the reversal it leaves in the very first frame at the
    full rate, on the continuous solution from where it was -- nothing stored up while
    the command was beyond the stop delays or speeds it."""
    limit, rate = SURFACES[surface]
    k_rev = 100
    x, t = fly(fdm, surface, 0.0, {0: 3 * sign * limit, k_rev: -3 * sign * limit}, k_rev + 250)
    assert np.all(np.abs(x) <= limit)
    assert abs(x[k_rev] - sign * limit) < 1e-3
    assert x[k_rev + 1] == pytest.approx(x[k_rev] - sign * rate * DT, abs=TOL)
    np.testing.assert_allclose(
        x, piecewise(0.0, [(0.0, sign * limit), (t[k_rev], -sign * limit)], OMEGA, rate, t),
        rtol=0, atol=TOL)
    assert x[-1] == pytest.approx(-sign * limit, abs=1e-6)


def test_lag_and_rate_limit_are_properties(fdm):
    """The fault hooks ``fcs/<s>-lag-radps`` and ``fcs/<s>-rate-limit-dps`` change the
    equation (here w = 5 rad/s, r = 10 deg/s), read every frame."""
    try:
        fdm["fcs/elevator-lag-radps"] = 5.0
        fdm["fcs/elevator-rate-limit-dps"] = 10.0
        x, t = fly(fdm, "elevator", 0.0, {0: 4.0}, 150)
    finally:
        fdm["fcs/elevator-lag-radps"] = OMEGA
        fdm["fcs/elevator-rate-limit-dps"] = ref.ELEVATOR_RATE_DPS
    np.testing.assert_allclose(x, held(0.0, 4.0, 5.0, 10.0, t), rtol=0, atol=TOL)
    assert np.sum(np.isclose(np.diff(x), 10.0 * DT, rtol=0, atol=TOL)) == 20  # 2 deg of ramp


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("start,target", [(0.0, -1.0), (5.0, 6.0), (-3.0, -4.0)])
def test_small_signal_is_linear_and_symmetric(fdm, surface, start, target):
    """Any 1 deg step (either sign, any offset inside the limits) has the same response."""
    x, _ = fly(fdm, surface, start, {0: target}, 40)
    unit, _ = fly(fdm, surface, 0.0, {0: 1.0}, 40)
    np.testing.assert_allclose((x - start) / (target - start), unit, atol=1e-12)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_position_clip(fdm, surface, sign):
    limit, _ = SURFACES[surface]
    x, _ = fly(fdm, surface, 0.0, {0: sign * 1.6 * limit}, 250)
    assert np.all(np.abs(x) <= limit)
    assert x[-1] == pytest.approx(sign * limit, abs=1e-6)
    # with the trim flag the command is clipped too
    set_state(fdm, **{CMDS[surface]: sign * 2 * limit})
    assert fdm[f"fcs/{surface}-pos-deg"] == sign * limit


# --------------------------------------------------------------------------
# Leading-edge flap


def lef_run(fdm, alpha, frames, x0=None):
    """run_ic (trim flag) at ``alpha`` [deg] (500 ft/s, 10000 ft), optionally putting the
    flap at ``x0`` (its actuator state), then ``frames`` frames.  Returns the flap position
    and clipped command after each frame, and their times from the start of the first frame."""
    set_state(fdm, alpha=alpha, vt=500.0, h=10000.0, theta=alpha)
    if x0 is not None:
        fdm["fcs/lef-actuator-deg"] = x0
    pos, cmd = [], []
    for _ in range(frames):
        fdm.run()
        pos.append(fdm["fcs/lef-pos-deg"])
        cmd.append(fdm["fcs/lef-cmd-clipped-deg"])
    return np.array(pos), np.array(cmd), np.arange(1, frames + 1) * DT


@pytest.mark.parametrize("alpha,stop", [(50.0, ref.LEF_MAX_DEG), (-10.0, 0.0)])
@pytest.mark.parametrize("offset", [1.0, ref.LEF_MAX_DEG])
def test_lef_step_responses(fdm, alpha, stop, offset):
    """With the schedule beyond a stop (alpha = 50 deg: about 69 deg; alpha = -10 deg:
    about -14 deg) the clipped command is the stop throughout, so a flap put ``offset``
    away from it answers a held step: 1 deg (w 1 = 7.35 deg/s < 25 deg/s) is the pure
    exponential at 1/0.136 rad/s; 25 deg is the 25 deg/s ramp, then the exponential tail."""
    x0 = stop - offset if stop > 0 else stop + offset
    x, cmd, t = lef_run(fdm, alpha, 140, x0)
    assert np.all(cmd == stop)
    np.testing.assert_allclose(x, held(x0, stop, LEF_OMEGA, ref.LEF_RATE_DPS, t), rtol=0, atol=TOL)
    if offset > 5:
        assert np.sum(np.isclose(np.abs(np.diff(x)), ref.LEF_RATE_DPS * DT, rtol=0, atol=TOL)) >= 80


def test_lef_leaves_its_stop_at_once(fdm):
    """Pitching down from alpha = 40 deg (q = -0.5 rad/s, full nose-down elevator): the
    schedule is far beyond the 25 deg stop (55 deg) for a while, the flap sits exactly at the
    stop; then the command falls below it and the flap leaves the stop in that very frame.
    Every frame is the continuous solution over the frame for the command held over it
    (the command computed in the frame, before the actuator)."""
    set_state(fdm, alpha=40.0, vt=500.0, h=10000.0, theta=40.0, q=-0.5, de=25.0)
    x, cmd, raw = [fdm["fcs/lef-pos-deg"]], [], []
    for _ in range(100):
        fdm.run()
        x.append(fdm["fcs/lef-pos-deg"])
        cmd.append(fdm["fcs/lef-cmd-clipped-deg"])
        raw.append(fdm["fcs/lef-cmd-deg"])
    x, cmd, raw = map(np.array, (x, cmd, raw))
    first = int(np.argmax(cmd < ref.LEF_MAX_DEG))
    assert first >= 20 and np.all(raw[:10] > ref.LEF_MAX_DEG + 20)
    assert np.all(x[:first + 1] == ref.LEF_MAX_DEG)
    assert x[first + 1] < ref.LEF_MAX_DEG
    exact = [float(held(x[k], cmd[k], LEF_OMEGA, ref.LEF_RATE_DPS, DT)) for k in range(len(cmd))]
    np.testing.assert_allclose(x[1:], exact, rtol=0, atol=TOL)
    assert np.sum(np.isclose(np.diff(x), -ref.LEF_RATE_DPS * DT, rtol=0, atol=TOL)) >= 30


def _lef_lag_model(lead_pole=7.25):
    """z = p/(s + p) alpha, the lag inside the lead-lag (2s + p)/(s + p) = 2 - p/(s + p)."""
    from scipy import signal

    return signal.StateSpace([[-lead_pole]], [[lead_pole]], [[1.0]], [[0.0]])


def _lef_actuator_model(tau=0.136):
    """1/(tau s + 1) with state and output the flap position."""
    from scipy import signal

    return signal.StateSpace([[-1 / tau]], [[1 / tau]], [[1.0]], [[0.0]])


def test_lef_dynamic_law(fdm):
    """Small-signal LEF response in a pitching manoeuvre vs the README transfer functions
    (1.38 (2s+7.25)/(s+7.25) alpha - 9.05 qbar/ps + 1.45, then 1/(0.136 s + 1)), simulated
    exactly with scipy lsim from the alpha and qbar/ps the model reports.

    Timing, from JSBSim's execution order: the FCS of frame k sees the flight state at the
    start of that frame (the values read back after frame k-1, hence the one-frame shift of
    the inputs).  The lag on alpha is a Tustin ``<actuator>``: its input is taken linear
    between frames.  The command it gives is computed once per frame and held over the
    frame by the flap actuator: the flap's input is held (zero-order hold) -- with the
    command of frame k over (t_{k-1}, t_k]."""
    from scipy import signal

    set_state(fdm, alpha=6.0, vt=350.0, h=10000.0, theta=6.0, de=-2.0, throttle=0.5)
    alpha, rho, lef = [fdm["aero/alpha-deg"]], [fdm["aero/qbar-psf"] / fdm["atmosphere/P-psf"]], [fdm["fcs/lef-pos-deg"]]
    schedule = {20: -3.5, 80: -0.5, 140: -2.0}
    for k in range(220):
        if k in schedule:
            fdm["fcs/elevator-cmd-deg"] = schedule[k]
        fdm.run()
        alpha.append(fdm["aero/alpha-deg"])
        rho.append(fdm["aero/qbar-psf"] / fdm["atmosphere/P-psf"])
        lef.append(fdm["fcs/lef-pos-deg"])
    alpha, rho, lef = map(np.array, (alpha, rho, lef))
    t = np.arange(len(lef)) * DT
    shift = lambda x: np.r_[x[0], x[:-1]]  # noqa: E731
    a_in, rho_in = shift(alpha), shift(rho)  # what the FCS of each frame sees

    def simulate(lead_pole=7.25, gain=1.38, qbar_gain=9.05, bias=1.45, tau=0.136):
        _, z, _ = signal.lsim(_lef_lag_model(lead_pole), a_in, t, X0=[alpha[0]])
        cmd = gain * (2 * a_in - z) - qbar_gain * rho_in + bias  # cmd[k]: over (t_{k-1}, t_k]
        held_cmd = np.r_[cmd[1:], cmd[-1]]                     # lsim holds U[k] over [t_k, t_k+1)
        _, y, _ = signal.lsim(_lef_actuator_model(tau), held_cmd, t, X0=[lef[0]], interp=False)
        return y

    y = simulate()
    # the manoeuvre is in the linear regime: no clipping, no rate limiting, real excitation
    assert 1.0 < y.min() and y.max() < 24.0
    assert np.max(np.abs(np.diff(lef))) < 0.8 * ref.LEF_RATE_DPS * DT
    assert np.ptp(alpha) > 3.0
    err = np.max(np.abs(lef - y))
    assert err < 2e-3, f"LEF differs from the README law by up to {err:.4g} deg"
    # the comparison discriminates: perturbed laws are rejected by a wide margin
    for kw in (dict(lead_pole=6.5), dict(tau=0.15), dict(gain=1.40), dict(qbar_gain=9.5)):
        assert np.max(np.abs(lef - simulate(**kw))) > 10 * 2e-3, kw

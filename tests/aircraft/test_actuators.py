"""Actuator dynamics in time-stepped runs (dt = 0.01 s) from a run_ic'd state.

README "Control actuators": first order, 20.2 rad/s; elevator +-25 deg / 60 deg/s,
aileron +-20 deg / 80 deg/s, rudder +-30 deg / 120 deg/s.
README "Leading-edge flap": 0..25 deg, 25 deg/s rate limit.

JSBSim's ``lag`` is a Tustin (bilinear) discretisation: the discrete error ratio per frame
is (2 - a dt)/(2 + a dt) ~= exp(-a dt), and the input step is seen as a ramp over the first
frame, so the continuous-time step starts, in effect, half a frame after the command.
"""

from __future__ import annotations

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
TAU = 1.0 / ref.ACTUATOR_BANDWIDTH_RADPS


@pytest.fixture(scope="module")
def fdm():
    return load_fdm(DT)


def step_response(fdm, surface, start, target, frames):
    """run_ic (trim flag) with ``surface`` commanded to ``start``, then step the command to ``target``.

    Returns the positions [x_0 (after run_ic), x_1, ..., x_frames].
    """
    cmds = {"elevator": "de", "aileron": "da", "rudder": "dr"}
    set_state(fdm, alpha=3.0, vt=600.0, h=15000.0, theta=3.0, throttle=0.6, **{cmds[surface]: start})
    assert fdm["simulation/dt"] == pytest.approx(DT)
    pos = [fdm[f"fcs/{surface}-pos-deg"]]
    fdm[f"fcs/{surface}-cmd-deg"] = target
    for _ in range(frames):
        fdm.run()
        pos.append(fdm[f"fcs/{surface}-pos-deg"])
    return np.array(pos)


@pytest.mark.parametrize("surface", list(SURFACES))
def test_small_signal_first_order_lag(fdm, surface):
    x = step_response(fdm, surface, 0.0, 1.0, 150)
    assert x[0] == 0.0
    # never rate limited in the small-signal regime: max rate a*1deg = 20.2 deg/s
    limit, rate = SURFACES[surface]
    assert np.max(np.diff(x)) < 0.5 * rate * DT
    # final value
    assert x[-1] == pytest.approx(1.0, abs=1e-6)
    # geometric decay of the error: ratio per frame -> bandwidth (1 % tolerance)
    e = 1.0 - x[1:60]
    ratios = e[1:] / e[:-1]
    bandwidth = -np.log(ratios) / DT
    np.testing.assert_allclose(bandwidth, ref.ACTUATOR_BANDWIDTH_RADPS, rtol=0.01)
    # 63 % after one time constant (step taken at mid-frame, see module docstring)
    t = np.arange(len(x)) * DT
    y_tau = np.interp(DT / 2 + TAU, t, x)
    assert y_tau == pytest.approx(1.0 - np.exp(-1.0), abs=0.02)
    # and without that half-frame correction it is still within a few % of the step
    assert np.interp(TAU, t, x) == pytest.approx(1.0 - np.exp(-1.0), abs=0.05)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("start,target", [(0.0, -1.0), (5.0, 6.0), (-3.0, -4.0)])
def test_small_signal_is_linear_and_symmetric(fdm, surface, start, target):
    """Any 1 deg step (either sign, any offset inside the limits) has the same response."""
    x = step_response(fdm, surface, start, target, 40)
    unit = step_response(fdm, surface, 0.0, 1.0, 40)
    np.testing.assert_allclose((x - start) / (target - start), unit, atol=1e-12)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_rate_limit(fdm, surface, sign):
    limit, rate = SURFACES[surface]
    target = sign * 0.8 * limit
    x = step_response(fdm, surface, -target, target, 200)
    slope = np.diff(x) * sign
    max_step = rate * DT
    assert np.all(slope <= max_step + 1e-9), f"{surface}: max step {slope.max():.6g} deg > {max_step} deg/frame"
    assert np.all(slope >= -1e-12)  # monotone approach
    # the limit is active (not some lower limit): several frames at exactly the limit
    assert np.sum(np.isclose(slope, max_step, atol=1e-9)) >= 10
    assert x[-1] == pytest.approx(target, abs=1e-6)


@pytest.mark.parametrize("surface", list(SURFACES))
@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_position_clip(fdm, surface, sign):
    limit, _ = SURFACES[surface]
    x = step_response(fdm, surface, 0.0, sign * 1.6 * limit, 250)
    assert np.all(np.abs(x) <= limit + 1e-12)
    assert x[-1] == pytest.approx(sign * limit, abs=1e-6)
    # with the trim flag the command is clipped too
    cmds = {"elevator": "de", "aileron": "da", "rudder": "dr"}
    set_state(fdm, **{cmds[surface]: sign * 2 * limit})
    assert fdm[f"fcs/{surface}-pos-deg"] == pytest.approx(sign * limit, abs=1e-12)


@pytest.mark.parametrize(
    "alpha_from,alpha_to,direction",
    [(0.0, 30.0, 1.0), (30.0, -5.0, -1.0)],
)
def test_lef_rate_limit(fdm, alpha_from, alpha_to, direction):
    """LEF steady at alpha_from (trim flag), then an un-trimmed run_ic at alpha_to: the LEF
    command jumps and the flap slews at 25 deg/s (0.25 deg per frame)."""
    set_state(fdm, alpha=alpha_from, vt=500.0, h=10000.0, theta=alpha_from)
    lef0 = fdm["fcs/lef-pos-deg"]
    set_state(fdm, alpha=alpha_to, vt=500.0, h=10000.0, theta=alpha_to, trim=False)
    x = [lef0, fdm["fcs/lef-pos-deg"]]
    for _ in range(40):
        fdm.run()
        x.append(fdm["fcs/lef-pos-deg"])
    x = np.array(x)
    slope = np.diff(x) * direction
    max_step = ref.LEF_RATE_DPS * DT
    assert np.all(np.abs(np.diff(x)) <= max_step + 1e-9)
    assert np.all((x >= -1e-12) & (x <= ref.LEF_MAX_DEG + 1e-12))
    # slewing at exactly the limit while far from the command
    assert np.sum(np.isclose(slope, max_step, atol=1e-9)) >= 20


def _lef_linear_model(lead_pole=7.25, gain=1.38, qbar_gain=9.05, bias=1.45, tau=0.136):
    """README LEF law as a continuous LTI system, inputs [alpha, qbar/ps, 1], output delta_lef:

    cmd = gain (2 s + p)/(s + p) alpha - qbar_gain qbar/ps + bias, lef = cmd/(tau s + 1).
    (2s + p)/(s + p) = 2 - p/(s + p): state z = p/(s + p) alpha.
    """
    from scipy import signal

    a2 = 1.0 / tau
    A = np.array([[-lead_pole, 0.0], [-gain * a2, -a2]])
    B = np.array([[lead_pole, 0.0, 0.0], [2 * gain * a2, -qbar_gain * a2, bias * a2]])
    return signal.StateSpace(A, B, np.array([[0.0, 1.0]]), np.zeros((1, 3)))


def test_lef_dynamic_law(fdm):
    """Small-signal LEF response in a pitching manoeuvre vs the README transfer functions
    (1.38 (2s+7.25)/(s+7.25) alpha - 9.05 qbar/ps + 1.45, then 1/(0.136 s + 1)), simulated
    exactly (scipy lsim, inputs linear between frames) from the alpha and qbar/ps the model
    reports.  The FCS of frame k sees the flight state at the start of that frame, i.e. the
    values read back after frame k-1 (JSBSim's execution order), hence the one-frame shift."""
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
    U = np.c_[shift(alpha), shift(rho), np.ones_like(t)]

    def simulate(**kw):
        _, y, _ = signal.lsim(_lef_linear_model(**kw), U, t, X0=[alpha[0], lef[0]])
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

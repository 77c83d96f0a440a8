"""Tests of nfc.plant.linearize and nfc.plant.linsim on the F-16 (TP-1538).

The kinematic rows of A and the output matrix C are checked against the rigid-body
formulas derived here; the aerodynamic rows by comparing the linear plant's
small-step responses with the nonlinear JSBSim model flown by nfc.plant.sim.
"""
from __future__ import annotations

import json
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from nfc.plant.faults import CgFault, FaultSchedule
from nfc.plant.linearize import OUTPUT_NAMES, LinearModel, linearize
from nfc.plant.linsim import LinearPlant
from nfc.plant.sim import STATE_NAMES, Simulation
from nfc.plant.trim import trim

# the independent README build-up (tests/aircraft/reference_buildup.py)
import reference_buildup as ref  # noqa: E402

ALT = 1000.0
S = {n: i for i, n in enumerate(STATE_NAMES)}
Y = {n: i for i, n in enumerate(OUTPUT_NAMES)}
D2R = math.pi / 180


@pytest.fixture(scope="module")
def f16():
    return Simulation("f16_tp1538")


@pytest.fixture(scope="module")
def points(f16):
    """{V: (trim, linear model)} at the paper's two speeds, 1000 m."""
    out = {}
    for vt in (152.4, 70.0):
        t = trim(f16, vt, ALT)
        out[vt] = (t, linearize(f16, t))
    return out


# --------------------------------------------------------------------------
# Structure and kinematics


@pytest.mark.parametrize("vt", [152.4, 70.0])
def test_shapes_and_operating_point(points, vt):
    t, m = points[vt]
    assert m.state_names == STATE_NAMES
    assert m.input_names == ("elevator_deg", "aileron_deg", "rudder_deg")
    assert m.output_names == OUTPUT_NAMES
    assert m.A.shape == (10, 10) and m.B.shape == (10, 3)
    assert m.C.shape == (7, 10) and m.D.shape == (7, 3)
    assert_allclose(m.x0, t.state.as_array())
    assert_allclose(m.u0, [t.controls.elevator_deg, t.controls.aileron_deg,
                           t.controls.rudder_deg])
    assert_allclose(m.D, 0.0)
    assert_allclose(m.y0, [t.state.alpha_deg, t.state.beta_deg, 0.0, 0.0, 0.0, 0.0, vt],
                    atol=1e-12)


@pytest.mark.parametrize("vt", [152.4, 70.0])
def test_euler_angle_rows_of_A(points, vt):
    """phi' = p + tan(theta)(q sin(phi) + r cos(phi)), theta' = q cos(phi) - r sin(phi),
    psi' = (q sin(phi) + r cos(phi)) / cos(theta); at p = q = r = 0 and phi = 0 the
    partials w.r.t. the rates are exact, those w.r.t. every other state vanish."""
    t, m = points[vt]
    A = m.A
    th = math.radians(t.state.theta_deg)
    rows = {"phi_deg": {"p_dps": 1.0, "q_dps": 0.0, "r_dps": math.tan(th)},
            "theta_deg": {"p_dps": 0.0, "q_dps": 1.0, "r_dps": 0.0},
            "psi_deg": {"p_dps": 0.0, "q_dps": 0.0, "r_dps": 1.0 / math.cos(th)}}
    for row, expected in rows.items():
        for c in STATE_NAMES:
            assert_allclose(A[S[row], S[c]], expected.get(c, 0.0), atol=1e-7,
                            err_msg=f"d({row})'/d({c})")
    # psi and altitude (1000 m of 6.4e6) play no role in the angular kinematics
    assert t.state.theta_deg == pytest.approx(t.state.alpha_deg)


@pytest.mark.parametrize("vt", [152.4, 70.0])
def test_altitude_row_of_A(points, vt):
    """h' = u sin(theta) - v sin(phi) cos(theta) - w cos(phi) cos(theta) with
    u = V cos(a) cos(b), v = V sin(b), w = V sin(a) cos(b).  At the level trim
    (theta = alpha, phi = 0):
      dh'/dtheta = V cos(b) cos(theta - alpha) = V cos(b)   [m/s per rad]
      dh'/dalpha = -V cos(b)
      dh'/dphi   = -V sin(b) cos(theta)
      dh'/dV     = sin(gamma) = 0
    per degree: times pi/180."""
    t, m = points[vt]
    b, th = math.radians(t.state.beta_deg), math.radians(t.state.theta_deg)
    row = m.A[S["alt_m"]]
    assert_allclose(row[S["theta_deg"]], vt * math.cos(b) * D2R, rtol=1e-6)
    assert_allclose(row[S["alpha_deg"]], -vt * math.cos(b) * D2R, rtol=1e-6)
    assert_allclose(row[S["phi_deg"]], -vt * math.sin(b) * math.cos(th) * D2R, atol=1e-6)
    assert_allclose(row[S["vt_mps"]], 0.0, atol=1e-8)
    for c in ("p_dps", "q_dps", "r_dps", "psi_deg"):
        assert_allclose(row[S[c]], 0.0, atol=1e-8, err_msg=c)
    # sanity of the magnitude: 152.4 m/s -> 2.66 m/s of climb per degree of pitch
    assert row[S["theta_deg"]] == pytest.approx(vt * math.pi / 180, rel=1e-4)


def test_heading_does_not_enter_the_dynamics(points):
    t, m = points[152.4]
    assert_allclose(m.A[:, S["psi_deg"]], 0.0, atol=1e-6)


@pytest.mark.parametrize("vt", [152.4, 70.0])
def test_output_matrix(points, vt):
    """y = [alpha, beta, mu_dot, p, q, r, vt]; mu_dot = p cos(a) + r sin(a) (Eq. 43) so
    d(mu_dot)/dp = cos(a0), d(mu_dot)/dr = sin(a0), d(mu_dot)/da = 0 at p = r = 0."""
    t, m = points[vt]
    a0 = math.radians(t.state.alpha_deg)
    expected = np.zeros((7, 10))
    for out, state in (("alpha_deg", "alpha_deg"), ("beta_deg", "beta_deg"), ("p_dps", "p_dps"),
                       ("q_dps", "q_dps"), ("r_dps", "r_dps"), ("vt_mps", "vt_mps")):
        expected[Y[out], S[state]] = 1.0
    expected[Y["mu_dot_dps"], S["p_dps"]] = math.cos(a0)
    expected[Y["mu_dot_dps"], S["r_dps"]] = math.sin(a0)
    assert_allclose(m.C, expected, atol=1e-10)


LON = ("vt_mps", "alpha_deg", "theta_deg", "q_dps", "alt_m")
LAT = ("beta_deg", "phi_deg", "psi_deg", "p_dps", "r_dps")


def block_eigs(m, names):
    i = [S[s] for s in names]
    return np.linalg.eigvals(m.A[np.ix_(i, i)])


def test_modes_at_152_mps(points):
    """Physical sanity of the modes at 152.4 m/s: the eigenvalues contain an
    oscillatory pair with natural frequency of a few rad/s and a slow phugoid pair
    (omega_n < 0.2 rad/s; the classical estimate sqrt(2) g / V = 0.09 rad/s)."""
    _, m = points[152.4]
    eig, vec = np.linalg.eig(m.A)
    wn = np.abs(eig)
    fast = np.flatnonzero((eig.imag > 1e-6) & (wn > 1.0) & (wn < 10.0))
    slow = np.flatnonzero((eig.imag > 1e-6) & (wn < 0.2))
    assert fast.size >= 1 and slow.size >= 1, eig
    assert eig[fast[0]].real < 0 and eig[slow[0]].real < 0  # both damped
    # heading is a pure integrator: one eigenvalue at 0
    assert np.min(wn) < 1e-8
    # Which motion is which (eigenvector weight per degree / deg/s / m/s):
    # the slow pair is the phugoid (speed and pitch attitude) ...
    lon = [S[s] for s in ("vt_mps", "theta_deg")]
    ph = np.abs(vec[:, slow[0]])
    assert ph[lon].max() == ph[:9].max()
    # ... and the fast pair at 152.4 m/s is lateral: the Dutch roll (beta, p, r),
    # not the short period -- see test_relaxed_static_stability_short_period.
    dr = np.abs(vec[:, fast[0]])
    assert dr[[S[s] for s in ("beta_deg", "p_dps", "r_dps")]].max() > \
        10 * dr[[S[s] for s in ("alpha_deg", "q_dps", "vt_mps")]].max()


def test_relaxed_static_stability_short_period(f16, points):
    """TP-1538 is a study of relaxed longitudinal static stability.  At the
    reference CG (0.35 c) the independent README build-up gives dCm/dalpha > 0
    at the 152.4 m/s trim (LEF on its schedule), so the longitudinal "short period"
    is two real roots, one of them unstable (static divergence), with no
    oscillatory pair in 1..10 rad/s.  Moving the CG forward to 0.30 c restores
    the stable airframe: a short-period pair with omega_n in 1..10 rad/s and a
    phugoid pair with omega_n < 0.2 rad/s."""
    t, m = points[152.4]
    s, c = t.state, t.controls
    f16.initialize(s, c)
    qbar, ps, vt_fps = (f16.fdm[p] for p in ("aero/qbar-psf", "atmosphere/P-psf",
                                             "velocities/vt-fps"))

    def cm(alpha):
        lef = ref.lef_steady_state(alpha, qbar, ps)
        return float(ref.total_coefficients(alpha, s.beta_deg, c.elevator_deg, c.aileron_deg,
                                            c.rudder_deg, lef, 0, 0, 0, vt_fps).Cm)

    cm_alpha = (cm(s.alpha_deg + 0.01) - cm(s.alpha_deg - 0.01)) / 0.02
    assert cm_alpha > 0  # statically unstable (per deg)
    lon = block_eigs(m, LON)
    assert np.max(lon.real) > 0.01
    wn = np.abs(lon[lon.imag > 1e-6])
    assert not np.any((wn > 1) & (wn < 10)), lon
    assert np.any(wn < 0.2), lon  # the phugoid pair is there

    faults = FaultSchedule([CgFault(xcg_mac=0.30)], f16)
    faults.apply_initial()
    try:
        fwd = linearize(f16, trim(f16, 152.4, ALT))
    finally:
        faults.restore()
    lon = block_eigs(fwd, LON)
    pairs = lon[lon.imag > 1e-6]
    wn = np.abs(pairs)
    short = pairs[(wn > 1) & (wn < 10)]
    assert short.size == 1 and short[0].real < 0, lon
    assert np.sum(wn < 0.2) == 1, lon
    # the full model splits into the same longitudinal and lateral modes
    full = np.linalg.eigvals(fwd.A)
    both = np.concatenate([block_eigs(fwd, LON), block_eigs(fwd, LAT)])
    assert_allclose(np.sort_complex(full), np.sort_complex(both), atol=0.05)


def test_submatrix(points):
    _, m = points[70.0]
    lon = ("vt_mps", "alpha_deg", "theta_deg", "q_dps")
    A, B = m.submatrix(lon, ["elevator_deg"])
    assert A.shape == (4, 4) and B.shape == (4, 1)
    assert_allclose(A, m.A[np.ix_([S[s] for s in lon], [S[s] for s in lon])])
    assert_allclose(B[:, 0], m.B[[S[s] for s in lon], 0])
    A2, B2 = m.submatrix(lon)
    assert B2.shape == (4, 3)
    # at the 70 m/s design point (alpha 15.6 deg) the airframe has an oscillatory
    # longitudinal pair and a phugoid pair
    wn = np.abs(block_eigs(m, LON))
    assert np.sum((wn > 0.5) & (wn < 10)) == 2 and np.sum(wn < 0.2) >= 2


def test_linearize_leaves_the_simulation_at_the_trim(f16, points):
    t, _ = points[70.0]
    linearize(f16, t)
    row = np.empty(len(f16.output_names))
    f16.read(row)
    assert_allclose(row[f16.output_names.index("alpha_deg")], t.state.alpha_deg, atol=1e-9)
    assert_allclose(row[f16.output_names.index("vt_mps")], 70.0, atol=1e-9)
    assert row[0] == 0.0


# --------------------------------------------------------------------------
# to_dict and with_actuators


def test_to_dict_names_rows_and_columns(points):
    _, m = points[152.4]
    d = json.loads(json.dumps(m.to_dict()))  # plain JSON
    assert d["state_names"] == list(STATE_NAMES)
    for key, M, rows, cols in (("A", m.A, m.state_names, m.state_names),
                               ("B", m.B, m.state_names, m.input_names),
                               ("C", m.C, m.output_names, m.state_names),
                               ("D", m.D, m.output_names, m.input_names)):
        assert list(d[key]) == list(rows)
        for i, r in enumerate(rows):
            assert list(d[key][r]) == list(cols)
            for j, c in enumerate(cols):
                assert d[key][r][c] == M[i, j]
    assert d["x0"]["alpha_deg"] == m.x0[S["alpha_deg"]]
    assert d["u0"]["elevator_deg"] == m.u0[0]
    assert d["y0"]["vt_mps"] == pytest.approx(152.4)
    eig = np.sort_complex([complex(re, im) for re, im in d["eigenvalues"]])
    assert_allclose(eig, np.sort_complex(np.linalg.eigvals(m.A)), atol=1e-12)


def test_with_actuators_structure(points):
    _, m = points[152.4]
    n = len(m.state_names)
    lags = {"elevator_deg": 20.2, "aileron_deg": None, "rudder_deg": 8.0}
    a = m.with_actuators(lags)
    assert a.state_names == m.state_names + ("elevator_pos_deg", "rudder_pos_deg")
    assert a.A.shape == (n + 2, n + 2) and a.B.shape == (n + 2, 3)
    assert_allclose(a.A[:n, :n], m.A)
    # the lagged inputs drive the airframe through the actuator states ...
    assert_allclose(a.A[:n, n], m.B[:, 0])
    assert_allclose(a.A[:n, n + 1], m.B[:, 2])
    assert_allclose(a.B[:n, 0], 0.0)
    assert_allclose(a.B[:n, 2], 0.0)
    # ... which obey d' = lag (u - d)
    assert_allclose(a.A[n:, :n], 0.0)
    assert_allclose(a.A[n:, n:], np.diag([-20.2, -8.0]))
    assert_allclose(a.B[n:], [[20.2, 0.0, 0.0], [0.0, 0.0, 8.0]])
    # an input without lag stays direct
    assert_allclose(a.B[:n, 1], m.B[:, 1])
    assert_allclose(a.C[:, :n], m.C)
    assert_allclose(a.C[:, n:], 0.0)
    assert_allclose(a.x0, np.concatenate([m.x0, m.u0[[0, 2]]]))
    # in steady state the actuated model has the same DC gain as the direct one
    # (actuators have unit DC gain): states from 0 = A x + B u agree on the airframe part
    lon = [S[s] for s in ("vt_mps", "alpha_deg", "theta_deg", "q_dps")]
    lon_a = lon + [n]
    x_direct = np.linalg.solve(m.A[np.ix_(lon, lon)], -m.B[lon, 0])
    x_act = np.linalg.solve(a.A[np.ix_(lon_a, lon_a)], -a.B[lon_a, 0])
    assert_allclose(x_act[:4], x_direct, rtol=1e-9)
    assert_allclose(x_act[4], 1.0, rtol=1e-12)


def test_linear_plant_discretisation_of_the_actuator(f16, points):
    """The linear plant appends the profile's 20.2 rad/s actuators and steps the
    exact zero-order-hold discretisation: a held step moves the actuator state by
    1 - exp(-20.2 k dt) after k frames."""
    t, m = points[152.4]
    plant = LinearPlant(m, f16.profile, 0.01)
    assert plant.model.state_names[-3:] == ("elevator_pos_deg", "aileron_pos_deg",
                                             "rudder_pos_deg")
    u0 = m.u0
    row = np.empty(len(plant.output_names))
    for k in range(1, 11):
        plant.set_surfaces(u0[0] + 1.0, u0[1], u0[2])
        plant.step()
        plant.read(row)
        assert row[0] == pytest.approx(0.01 * k)
        assert_allclose(row[plant.output_names.index("elevator_deg")] - u0[0],
                        1 - math.exp(-20.2 * 0.01 * k), rtol=1e-9)
    assert math.isnan(row[plant.output_names.index("north_m")])


# --------------------------------------------------------------------------
# THE REQUIRED CHECK: linear vs nonlinear small-perturbation responses

RESPONSE = ("alpha_deg", "beta_deg", "p_dps", "q_dps", "r_dps", "mu_dot_dps")
# The outputs each step excites at first order (others only through the data's
# slight asymmetry and, for a roll, second-order gravity coupling through phi).
PRIMARY = {"elevator_deg": ("alpha_deg", "q_dps"),
           "aileron_deg": ("beta_deg", "p_dps", "r_dps", "mu_dot_dps"),
           "rudder_deg": ("beta_deg", "p_dps", "r_dps", "mu_dot_dps")}
STEP = {"elevator_deg": 0.5, "aileron_deg": 1.0, "rudder_deg": 1.0}
# Responses must not be trivially zero: least peak of each primary output over 1 s
# (at 70 m/s the rudder's roll coupling is the weakest, ~0.3 deg/s).
MIN_PEAK = {"alpha_deg": 0.1, "beta_deg": 0.01, "p_dps": 0.2, "q_dps": 0.3, "r_dps": 0.2,
            "mu_dot_dps": 0.2}


def responses(plant, u0, throttle, du, n=100):
    """Deviations of RESPONSE from the first row over n frames of a held step du."""
    names = plant.output_names
    idx = [names.index(k) for k in RESPONSE]
    row = np.empty(len(names))
    plant.read(row)
    rows = [row[idx].copy()]
    for _ in range(n):
        plant.set_surfaces(*(u0 + du))
        plant.set_throttle(throttle)
        plant.step()
        plant.read(row)
        rows.append(row[idx].copy())
    rows = np.array(rows)
    return rows - rows[0]


def step_runs(f16, t, m, surface, size):
    du = np.zeros(3)
    du[m.input_names.index(surface)] = size
    f16.initialize(t.state, t.controls)
    nonlinear = responses(f16, m.u0, t.controls.throttle, du)
    linear = responses(LinearPlant(m, f16.profile, f16.dt_s), m.u0, t.controls.throttle, du)
    return nonlinear, linear


@pytest.mark.parametrize("vt", [152.4, 70.0])
@pytest.mark.parametrize("surface", ["elevator_deg", "aileron_deg", "rudder_deg"])
def test_linear_model_matches_nonlinear_step_response(f16, points, vt, surface):
    """From the trim, a small held step of one surface for 1 s, flown by JSBSim
    (nfc.plant.sim) and by the linear plant (nfc.plant.linsim, with the profile's actuators).

    Tolerance of a primary output y: max |y_nl - y_lin| <= max one-frame change of
    y_nl + 5 % of peak |y_nl|.  The first term is the timing offset between the two
    plants: both integrate the actuator exactly for the held command, but JSBSim's
    aerodynamics see the surface at frame boundaries and its rigid body is integrated
    with its own (explicit) schemes, while the linear plant's zero-order hold is exact
    -- up to about one frame, i.e. dt * max|y'|.  The 8 % covers the genuine nonlinearity over a
    step of this size (LEF dynamics vs its quasi-static schedule in the model, the
    table kinks): measured against the converged integration (issue 9), 0-6.5 %,
    the largest beta's weak response to the aileron at 152.4 m/s (peak 0.016 deg).  The total must stay within 10 % of the peak.

    Cross-axis outputs move only through the data's slight asymmetry and second-order
    coupling; they must agree to 2 % of the largest primary response (deg and deg/s
    side by side: within 1 s an angle is of the order of a rate times 1 s).
    """
    t, m = points[vt]
    nl, lin = step_runs(f16, t, m, surface, STEP[surface])
    primary = PRIMARY[surface]
    biggest = max(np.max(np.abs(nl[:, RESPONSE.index(k)])) for k in primary)
    for j, name in enumerate(RESPONSE):
        y, yl = nl[:, j], lin[:, j]
        peak = np.max(np.abs(y))
        err = np.max(np.abs(y - yl))
        if name in primary:
            assert peak > MIN_PEAK[name], (name, peak)
            frame = np.max(np.abs(np.diff(y)))
            assert err <= frame + 0.08 * peak, (name, err, frame, peak)
            assert err <= 0.10 * peak, (name, err, peak)
        else:
            assert err <= 0.02 * biggest, (name, err, biggest)


@pytest.mark.parametrize("vt", [152.4, 70.0])
@pytest.mark.parametrize("surface", ["elevator_deg", "aileron_deg", "rudder_deg"])
def test_nonlinear_response_is_linear_in_the_small_signal_regime(f16, points, vt, surface):
    """Three times the step gives (nearly) three times the response: within 8 % of
    the larger peak (the 1.5 deg elevator at 152 m/s moves alpha by ~3.7 deg, where
    the LEF schedule and table interpolation begin to bend the response; observed
    <= 5 %)."""
    t, m = points[vt]
    nl1, _ = step_runs(f16, t, m, surface, STEP[surface])
    nl3, _ = step_runs(f16, t, m, surface, 3 * STEP[surface])
    for name in PRIMARY[surface]:
        j = RESPONSE.index(name)
        peak3 = np.max(np.abs(nl3[:, j]))
        assert peak3 > 3 * MIN_PEAK[name]
        assert np.max(np.abs(nl3[:, j] - 3 * nl1[:, j])) <= 0.08 * peak3, name
    # and the linear plant's states are exactly linear in the input (its mu_dot output
    # is p cos(alpha) + r sin(alpha) at the full alpha, so it is left out)
    _, lin1 = step_runs(f16, t, m, surface, STEP[surface])
    _, lin3 = step_runs(f16, t, m, surface, 3 * STEP[surface])
    states = [RESPONSE.index(k) for k in RESPONSE if k != "mu_dot_dps"]
    assert_allclose(lin3[:, states], 3 * lin1[:, states], rtol=1e-9, atol=1e-12)


def test_elevator_sign_convention(f16, points):
    """Positive elevator is trailing edge down (nose down, README): alpha and q fall."""
    t, m = points[152.4]
    nl, lin = step_runs(f16, t, m, "elevator_deg", 0.5)
    for r in (nl, lin):
        assert r[-1, RESPONSE.index("alpha_deg")] < -0.1
        assert np.min(r[:, RESPONSE.index("q_dps")]) < -1.0


def test_linear_model_is_a_linear_model(points):
    _, m = points[152.4]
    assert isinstance(m, LinearModel)
    ss = m.to_statespace()
    assert_allclose(ss.A, m.A)
    assert list(ss.output_labels) == list(OUTPUT_NAMES)

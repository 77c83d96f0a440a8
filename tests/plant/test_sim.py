"""Tests of nfc.plant.sim, the stepping driver, on the F-16 (TP-1538) and the stock c172x.

Expectations are independent of the driver's code path: outputs are recomputed
from JSBSim's raw properties (``velocities/u-fps`` ...), kinematics from the
standard rigid-body formulas written out here, positions from integrating
JSBSim's NED velocities, and wind effects from the vector sum
ground velocity = air velocity + wind.
"""
from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from nfc.errors import EnvelopeError, NfcError
from nfc.io.output import TIMESERIES_CSV, write_run
from nfc.campaign.runner import run_scenario
from nfc.config.scenario import load_scenario
from nfc.plant.sim import OUTPUT_NAMES, STATE_NAMES, Controls, FlightState, Simulation
from nfc.plant.trim import trim

FT = 0.3048
VT, ALT = 152.4, 1000.0


@pytest.fixture(scope="module")
def f16():
    return Simulation("f16_tp1538")


@pytest.fixture(scope="module")
def trim152(f16):
    return trim(f16, VT, ALT)


@pytest.fixture(scope="module")
def c172():
    return Simulation("c172x")


def col(sim, name):
    return sim.output_names.index(name)


def read_row(sim):
    row = np.empty(len(sim.output_names))
    sim.read(row)
    return row


def fly(sim, controls: Controls, n: int, raw=()):
    """Step ``n`` frames holding ``controls``; rows (n+1, outputs) and raw property values."""
    rows = [read_row(sim)]
    raws = [[sim.fdm[p] for p in raw]]
    for _ in range(n):
        sim.set_surfaces(controls.elevator_deg, controls.aileron_deg, controls.rudder_deg)
        sim.set_throttle(controls.throttle)
        sim.step()
        rows.append(read_row(sim))
        raws.append([sim.fdm[p] for p in raw])
    return np.array(rows), np.array(raws)


def body_to_ned(vec, phi, theta, psi):
    """Standard 3-2-1 Euler rotation: a body-axis vector in NED [angles rad]."""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cs, ss = math.cos(psi), math.sin(psi)
    R = np.array([  # body -> NED
        [ct * cs, sf * st * cs - cf * ss, cf * st * cs + sf * ss],
        [ct * ss, sf * st * ss + cf * cs, cf * st * ss - sf * cs],
        [-st, sf * ct, cf * ct],
    ])
    return R @ np.asarray(vec, float)


def air_velocity_body(vt, alpha_deg, beta_deg):
    a, b = math.radians(alpha_deg), math.radians(beta_deg)
    return np.array([vt * math.cos(a) * math.cos(b), vt * math.sin(b),
                     vt * math.sin(a) * math.cos(b)])


# --------------------------------------------------------------------------
# Frame time


def test_default_frame_time_is_one_hundredth(f16, trim152):
    assert f16.dt_s == 0.01
    assert f16.fdm.get_delta_t() == pytest.approx(0.01, abs=1e-15)
    f16.initialize(trim152.state, trim152.controls)
    rows, _ = fly(f16, trim152.controls, 37)
    assert np.array_equal(rows[:, 0], np.arange(38) / 100)  # k / f (issue 34), not k dt
    assert rows[35, 0] == 0.35
    assert f16.frame == 37 and f16.time_s == 0.37


def test_other_frame_time_is_honoured_by_time_and_actuators():
    sim = Simulation("f16_tp1538", dt_s=1 / 120)
    assert sim.dt_s == 1 / 120
    assert sim.fdm.get_delta_t() == pytest.approx(1 / 120, abs=1e-15)
    t = trim(sim, VT, ALT)
    step = t.controls.replace(elevator_deg=t.controls.elevator_deg + 1.0)
    rows, _ = fly(sim, step, 120)
    assert np.array_equal(rows[:, 0], np.arange(121) / 120)  # k / f (issue 34)
    # The elevator is a first-order lag of 20.2 rad/s (README) that the model integrates
    # exactly over each frame of simulation/dt (tests/aircraft/test_actuators.py): after
    # n frames of a held 1 deg step it has moved 1 - exp(-a n dt), 0.636 after 6 frames
    # at 1/120 s; had the actuator stepped 1/100 s per frame it would be at 0.702.
    a, dt, n = 20.2, 1 / 120, 6
    moved = rows[n, col(sim, "elevator_deg")] - t.controls.elevator_deg
    assert moved == pytest.approx(1 - math.exp(-a * n * dt), abs=1e-12)
    assert abs(moved - (1 - math.exp(-a * n * 0.01))) > 0.05


STEP_AT_3S = """\
name: {name}
aircraft: f16_tp1538
initial: {{vt_mps: 152.4, alt_m: 1000}}
duration_s: 3.5
"""


def test_time_is_k_dt_and_a_command_acts_over_the_next_frame(tmp_path):
    """Frame k is at exactly k dt, written k / f (issue 34), also in the CSV (row 300
    reads 3.0, not JSBSim's accumulated 2.99999999999998; row 35 0.35, not k dt's
    0.35000000000000003), and the command computed at frame k acts over
    (t_k, t_k+1]: a -1 deg elevator step at t = 3 s leaves row 300 (t = 3.00) exactly
    as without the step, moves the elevator in row 301 by the actuator's first frame,
    1 - exp(-20.2 dt) of the step, and reaches the airframe from the frame after."""
    dt = 0.01
    (tmp_path / "nominal.yaml").write_text(STEP_AT_3S.format(name="nominal"))
    (tmp_path / "step.yaml").write_text(STEP_AT_3S.format(name="step") + (
        "surfaces:\n  elevator_deg: {interp: step, points: [[0, 0], [3, -1]]}\n"))
    nominal = run_scenario(load_scenario(tmp_path / "nominal.yaml"))
    r = run_scenario(load_scenario(tmp_path / "step.yaml"))
    t = r.column("time_s")
    assert len(t) == 351
    assert all(t[k] == k / 100 for k in range(len(t)))
    assert t[300] == 3.0 and r.summary()["sim_time_s"] == 3.5
    write_run(r, tmp_path / "out")
    lines = (tmp_path / "out" / TIMESERIES_CSV).read_text().splitlines()
    assert lines[0].split(",")[0] == "time_s"
    assert lines[1 + 300].split(",")[0] == "3.0" and lines[1 + 35].split(",")[0] == "0.35"
    assert all(float(line.split(",")[0]) == k / 100 for k, line in enumerate(lines[1:]))
    # up to t = 3.00 the run is the nominal one, bit for bit
    np.testing.assert_array_equal(r.data[:301], nominal.data[:301])
    # the step is written before the step from 3.00 to 3.01
    moved = r.column("elevator_deg") - r.trim.controls.elevator_deg
    assert moved[301] == pytest.approx(-(1 - math.exp(-20.2 * dt)), abs=1e-12)
    # JSBSim integrates the rigid body with the forces at the start of each frame: the
    # new deflection's forces act from t = 3.01 on
    i_q = r.columns.index("q_dps")
    assert r.data[301, i_q] == nominal.data[301, i_q]
    assert r.data[302, i_q] != nominal.data[302, i_q]


@pytest.mark.parametrize("dt", [0.0, -0.01, math.nan])
def test_nonpositive_frame_time_is_refused(dt):
    with pytest.raises(ValueError, match="dt_s"):
        Simulation("f16_tp1538", dt_s=dt)


# --------------------------------------------------------------------------
# Initialisation at a trim


def test_derivatives_vanish_at_the_trim(f16, trim152):
    d = f16.derivatives(trim152.state, trim152.controls)
    assert d.shape == (len(STATE_NAMES),)
    # trim residuals < 1e-6 m/s^2 and rad/s^2; in nfc units (deg) that is < 6e-5
    assert_allclose(d, 0.0, atol=1e-4)


def test_first_row_is_the_trimmed_state(f16, trim152):
    f16.initialize(trim152.state, trim152.controls)
    row = dict(zip(f16.output_names, read_row(f16)))
    s, c = trim152.state, trim152.controls
    assert row["time_s"] == 0.0
    expected = {
        "vt_mps": s.vt_mps, "alt_m": s.alt_m, "alpha_deg": s.alpha_deg, "beta_deg": s.beta_deg,
        "phi_deg": s.phi_deg, "theta_deg": s.theta_deg, "north_m": 0.0, "east_m": 0.0,
        "p_dps": 0.0, "q_dps": 0.0, "r_dps": 0.0, "mu_dot_dps": 0.0,
        "elevator_deg": c.elevator_deg, "aileron_deg": c.aileron_deg,
        "rudder_deg": c.rudder_deg, "throttle": c.throttle,
    }
    for name, value in expected.items():
        assert_allclose(row[name], value, atol=1e-9, err_msg=name)
    assert row["psi_deg"] % 360.0 == pytest.approx(0.0, abs=1e-9)
    # level flight: theta = alpha with phi = 0 (zero flight-path angle)
    assert_allclose(row["theta_deg"], row["alpha_deg"], atol=1e-9)
    assert list(f16.output_names[:len(OUTPUT_NAMES)]) == list(OUTPUT_NAMES)


def test_trim_is_held_for_one_second(f16, trim152):
    """With the trim controls the state stays put.

    The trim is exact to 1e-6 (m/s^2, rad/s^2) and the slowest unstable mode of the
    linearization grows as exp(0.07 t), so after 1 s alpha and the rates move by
    << 1e-4 deg.  What does move is geometry: JSBSim's planet is a sphere, the
    aircraft flies straight in inertial space and the local horizon turns under it
    at V/R.  So theta grows by V t / R, the altitude by (V t)^2 / (2 R), and gravity
    tilted by up to ~V t / R rad slows the aircraft by ~g (V/R) t^2 / 2 ~ 1e-4 m/s.
    """
    f16.initialize(trim152.state, trim152.controls)
    rows, raw = fly(f16, trim152.controls, 100, raw=("position/radius-to-vehicle-ft",))
    first, last = rows[0], rows[-1]
    assert last[0] == 1.0
    # the actuators start in steady state at the trim: not a bit of motion, first frame on
    for name in ("elevator_deg", "aileron_deg", "rudder_deg"):
        assert np.all(rows[:, col(f16, name)] == getattr(trim152.controls, name)), name
    for name, tol in (("alpha_deg", 1e-4), ("beta_deg", 1e-5), ("vt_mps", 1e-3),
                      ("p_dps", 1e-4), ("q_dps", 1e-4), ("r_dps", 1e-4), ("phi_deg", 1e-4)):
        k = col(f16, name)
        assert np.max(np.abs(rows[:, k] - first[k])) < tol, name
    radius_m = raw[0, 0] * FT
    dtheta = last[col(f16, "theta_deg")] - first[col(f16, "theta_deg")]
    assert_allclose(dtheta, math.degrees(VT * 1.0 / radius_m), rtol=0.05)
    dalt = last[col(f16, "alt_m")] - first[col(f16, "alt_m")]
    assert_allclose(dalt, VT ** 2 / (2 * radius_m), rtol=0.1)


# --------------------------------------------------------------------------
# read(): consistency with the raw JSBSim properties

RAW = ("velocities/u-fps", "velocities/v-fps", "velocities/w-fps",
       "velocities/p-rad_sec", "velocities/q-rad_sec", "velocities/r-rad_sec",
       "attitude/phi-rad", "attitude/theta-rad", "attitude/psi-rad",
       "velocities/v-north-fps", "velocities/v-east-fps", "position/h-sl-ft",
       "fcs/elevator-pos-deg", "fcs/aileron-pos-deg", "fcs/rudder-pos-deg",
       "propulsion/f100/thrust-lbs", "simulation/sim-time-sec")


@pytest.fixture(scope="module")
def manoeuvre(f16):
    """2 s of a rolling, yawing pull-up from a trim heading 30 deg (no wind)."""
    t = trim(f16, VT, ALT, psi_deg=30.0)
    c = t.controls
    step = c.replace(elevator_deg=c.elevator_deg - 1.0, aileron_deg=c.aileron_deg + 3.0,
                     rudder_deg=c.rudder_deg - 2.0)
    rows, raw = fly(f16, step, 200, raw=RAW)
    return rows, dict(zip(RAW, raw.T))


def test_read_angles_from_raw_body_velocities(f16, manoeuvre):
    rows, raw = manoeuvre
    u, v, w = (raw[f"velocities/{c}-fps"] for c in "uvw")
    vt = np.sqrt(u ** 2 + v ** 2 + w ** 2)
    assert_allclose(rows[:, col(f16, "vt_mps")], vt * FT, rtol=1e-12)
    assert_allclose(rows[:, col(f16, "alpha_deg")], np.degrees(np.arctan2(w, u)), atol=1e-10)
    assert_allclose(rows[:, col(f16, "beta_deg")], np.degrees(np.arcsin(v / vt)), atol=1e-10)
    # the manoeuvre really moved them
    assert np.ptp(rows[:, col(f16, "beta_deg")]) > 0.5
    assert np.ptp(rows[:, col(f16, "alpha_deg")]) > 0.5


def test_read_rates_attitude_units(f16, manoeuvre):
    rows, raw = manoeuvre
    for c in "pqr":
        assert_allclose(rows[:, col(f16, f"{c}_dps")], np.degrees(raw[f"velocities/{c}-rad_sec"]),
                        atol=1e-10)
    for c in ("phi", "theta", "psi"):
        assert_allclose(rows[:, col(f16, f"{c}_deg")], np.degrees(raw[f"attitude/{c}-rad"]),
                        atol=1e-10)
    assert_allclose(rows[:, col(f16, "alt_m")], raw["position/h-sl-ft"] * FT, rtol=1e-14)
    assert_allclose(rows[:, 0], raw["simulation/sim-time-sec"], atol=1e-12)
    for s in ("elevator", "aileron", "rudder"):
        assert_allclose(rows[:, col(f16, f"{s}_deg")], raw[f"fcs/{s}-pos-deg"], atol=1e-12)
    # read-out of the profile: thrust lbf -> N
    assert_allclose(rows[:, col(f16, "thrust_n")],
                    raw["propulsion/f100/thrust-lbs"] * 4.4482216152605, rtol=1e-12)
    assert_allclose(rows[0, col(f16, "psi_deg")], 30.0, atol=1e-9)
    assert np.ptp(rows[:, col(f16, "p_dps")]) > 5.0


def test_read_stability_axis_roll_rate_eq43(f16, manoeuvre):
    rows, _ = manoeuvre
    a = np.radians(rows[:, col(f16, "alpha_deg")])
    p, r = rows[:, col(f16, "p_dps")], rows[:, col(f16, "r_dps")]
    assert_allclose(rows[:, col(f16, "mu_dot_dps")], p * np.cos(a) + r * np.sin(a), atol=1e-10)


def test_read_position_integrates_the_ned_velocity(f16, manoeuvre):
    rows, raw = manoeuvre
    t = rows[:, 0]
    north_int = np.concatenate([[0], np.cumsum(np.diff(t) * 0.5 * (raw["velocities/v-north-fps"][1:]
                                                                  + raw["velocities/v-north-fps"][:-1]))]) * FT
    east_int = np.concatenate([[0], np.cumsum(np.diff(t) * 0.5 * (raw["velocities/v-east-fps"][1:]
                                                                 + raw["velocities/v-east-fps"][:-1]))]) * FT
    north, east = rows[:, col(f16, "north_m")], rows[:, col(f16, "east_m")]
    assert north[0] == 0.0 and east[0] == 0.0
    # heading 30 deg: both components are large (~263 m and ~152 m at 2 s)
    assert north[-1] > 200 and east[-1] > 100
    assert_allclose(north, north_int, atol=0.05, rtol=1e-3)
    assert_allclose(east, east_int, atol=0.05, rtol=1e-3)


# --------------------------------------------------------------------------
# Wind


@pytest.mark.parametrize("wind, psi", [((10.0, 0.0, 0.0), 0.0), ((0.0, 10.0, 0.0), 0.0),
                                       ((-6.0, 8.0, 0.0), 0.0), ((10.0, 0.0, 0.0), 45.0),
                                       ((0.0, -12.0, 0.0), 250.0)])
def test_uniform_wind_is_trimmed_in_and_read_relative_to_the_air(trim152, wind, psi):
    sim = Simulation("f16_tp1538")
    sim.wind_ned_mps = wind
    t = trim(sim, VT, ALT, psi_deg=psi)
    # a uniform wind does not change the aerodynamics: same trim
    assert_allclose(t.state.alpha_deg, trim152.state.alpha_deg, atol=1e-8)
    assert_allclose(t.state.beta_deg, trim152.state.beta_deg, atol=1e-8)
    assert_allclose(t.controls.elevator_deg, trim152.controls.elevator_deg, atol=1e-8)
    assert_allclose(t.controls.throttle, trim152.controls.throttle, atol=1e-8)
    assert_allclose([sim.fdm[f"atmosphere/total-wind-{c}-fps"] * FT for c in ("north", "east")],
                    wind[:2], atol=1e-9)
    rows, raw = fly(sim, t.controls, 100, raw=RAW)
    first = dict(zip(sim.output_names, rows[0]))
    assert_allclose(first["vt_mps"], VT, atol=1e-9)  # the airspeed, not the ground speed
    assert_allclose(first["alpha_deg"], t.state.alpha_deg, atol=1e-9)
    assert_allclose(first["beta_deg"], t.state.beta_deg, atol=1e-9)
    assert_allclose((first["psi_deg"] - psi + 180) % 360 - 180, 0.0, atol=1e-9)
    # ground velocity = air velocity (body axes -> NED) + wind
    air_ned = body_to_ned(air_velocity_body(VT, t.state.alpha_deg, t.state.beta_deg),
                          0.0, math.radians(t.state.theta_deg), math.radians(psi))
    ground = air_ned + np.asarray(wind)
    assert_allclose(raw[0, RAW.index("velocities/v-north-fps")] * FT, ground[0], atol=1e-6)
    assert_allclose(raw[0, RAW.index("velocities/v-east-fps")] * FT, ground[1], atol=1e-6)
    # displacement over 1 s of (nearly) steady flight = ground speed x 1 s
    last = dict(zip(sim.output_names, rows[-1]))
    assert_allclose(last["north_m"], ground[0] * 1.0, atol=0.01)
    assert_allclose(last["east_m"], ground[1] * 1.0, atol=0.01)
    assert_allclose(last["vt_mps"], VT, atol=1e-3)
    # read() after 1 s: alpha, beta from the body velocity relative to the air,
    # recomputed here with the standard rotation of the wind into body axes
    f = {n: raw[-1, RAW.index(n)] for n in RAW}
    R = np.array([body_to_ned(e, f["attitude/phi-rad"], f["attitude/theta-rad"],
                              f["attitude/psi-rad"]) for e in np.eye(3)]).T  # body -> NED
    wind_body = R.T @ (np.asarray(wind) / FT)
    u, v, w = np.array([f["velocities/u-fps"], f["velocities/v-fps"],
                        f["velocities/w-fps"]]) - wind_body
    vt = math.sqrt(u * u + v * v + w * w)
    assert_allclose(last["vt_mps"], vt * FT, rtol=1e-12)
    assert_allclose(last["alpha_deg"], math.degrees(math.atan2(w, u)), atol=1e-10)
    assert_allclose(last["beta_deg"], math.degrees(math.asin(v / vt)), atol=1e-10)


# --------------------------------------------------------------------------
# Surfaces through the profile's units (c172x: normalised commands)

C172_STATE = FlightState(vt_mps=50.0, alpha_deg=2.0, theta_deg=2.0, alt_m=1000.0)
C172_NORM = {"elevator": (-28.0, 23.0), "aileron": (-17.5, 17.5), "rudder": (-16.0, 16.0)}
C172_CMD = {"elevator": "fcs/elevator-cmd-norm", "aileron": "fcs/aileron-cmd-norm",
            "rudder": "fcs/rudder-cmd-norm"}
# How far the c172x's own surface model lets the position differ from the mapped
# command (c172x.xml): the elevator actuator has a bias of 0.002 rad and a
# hysteresis of width 0.05 rad (the output trails by up to half of it), the ailerons
# a hysteresis of width 0.005 rad; the rudder has no actuator.  The aerosurface
# scales use 0.01745 rad/deg (0.02 % short of pi/180).
C172_TOL_DEG = {"elevator": math.degrees(0.002 + 0.025) + 0.01,
                "aileron": math.degrees(0.0025) + 0.01, "rudder": 0.01}


def norm_of(deg, lo, hi):
    """Independent arithmetic: deg/hi for deg > 0, deg/|lo| for deg < 0."""
    return deg / hi if deg >= 0 else deg / abs(lo)


@pytest.mark.parametrize("cmd", [(10.0, 5.0, -8.0), (-10.0, -5.0, 8.0), (4.0, -12.0, 3.0)])
def test_c172x_commanded_degrees_come_back_as_positions(c172, cmd):
    c172.initialize(C172_STATE, Controls(0.0, 0.0, 0.0, 0.7))
    c172.set_surfaces(*cmd)
    for (name, deg) in zip(("elevator", "aileron", "rudder"), cmd):
        assert_allclose(c172.fdm[C172_CMD[name]], norm_of(deg, *C172_NORM[name]), rtol=1e-12,
                        err_msg=name)
    for _ in range(60):  # 0.6 s: the elevator lag (60 rad/s) and aileron rate limit settle
        c172.set_surfaces(*cmd)
        c172.step()
    for name, deg in zip(("elevator", "aileron", "rudder"), cmd):
        pos = c172.surface_position_deg(name)
        assert abs(pos - deg) <= C172_TOL_DEG[name], (name, deg, pos)
    row = dict(zip(c172.output_names, read_row(c172)))
    for name in ("elevator", "aileron", "rudder"):
        assert row[f"{name}_deg"] == c172.surface_position_deg(name)


@pytest.mark.parametrize("sign", [1.0, -1.0])
def test_c172x_positions_stay_within_the_profile_limits(c172, sign):
    c172.initialize(C172_STATE, Controls(0.0, 0.0, 0.0, 0.7))
    cmd = (30.0 * sign,) * 3
    positions = []
    for _ in range(100):
        c172.set_surfaces(*cmd)
        c172.step()
        positions.append([c172.surface_position_deg(n) for n in ("elevator", "aileron", "rudder")])
    positions = np.array(positions)
    limits = c172.profile.surfaces
    for j, name in enumerate(("elevator", "aileron", "rudder")):
        lo, hi = limits[name].limits_deg
        assert np.all(positions[:, j] <= hi + 0.01) and np.all(positions[:, j] >= lo - 0.01), name
    # commands beyond the range end at the limit: elevator clipped at 0.34 rad (19.48 deg),
    # rudder at the end of its +-16 deg scale, aileron near +-17.5 (left 0.26 rad clip)
    assert_allclose(positions[-1, 0], sign * 19.48, atol=0.01)
    assert_allclose(positions[-1, 2], sign * 16.0, atol=0.01)
    assert 16.9 <= abs(positions[-1, 1]) <= 17.5 + 0.01
    assert np.sign(positions[-1, 1]) == sign


def test_issue10_c172x_derivatives_do_not_depend_on_the_previous_evaluation(c172):
    """JSBSim's alpha-dot comes from the previous run's accelerations; the c172x has
    alpha-dot terms, so without settling a 5 deg step before changed q' by 7e-6 rad/s^2."""
    controls = Controls(1.0, -0.8, 0.2, 0.6)
    first = c172.derivatives(C172_STATE, controls)
    c172.derivatives(C172_STATE.replace(alpha_deg=7.0), controls.replace(throttle=0.4))
    again = c172.derivatives(C172_STATE, controls)
    assert_allclose(again, first, rtol=0, atol=1e-10)
    # and the alpha-dot JSBSim's aerodynamics used is the state's own
    alpha_dot_dps = first[STATE_NAMES.index("alpha_deg")]
    assert_allclose(math.degrees(c172.fdm["aero/alphadot-rad_sec"]), alpha_dot_dps, atol=1e-9)


@pytest.mark.parametrize("vt_mps", [39.0, 42.0, 43.0, 47.0, 53.0])
def test_issue10_c172x_trims_where_the_stale_alpha_dot_stopped_it(vt_mps):
    """No trim was found at these speeds while alpha-dot lagged one evaluation."""
    point = trim(Simulation("c172x"), vt_mps, 1000.0)
    assert point.max_residual < 1e-6
    assert 0.0 < point.state.alpha_deg < 10.0  # unstalled, nose up: slower is higher


# --------------------------------------------------------------------------
# Envelope


def test_check_envelope_inside_and_on_the_edges(f16):
    f16.check_envelope(2.0, 0.0, 0.0)
    f16.check_envelope(-20.0, -30.0, 1.0)
    f16.check_envelope(90.0, 30.0, 1.0)


@pytest.mark.parametrize("alpha, beta, what", [(95.0, 0.0, "angle of attack"),
                                               (-20.5, 0.0, "angle of attack"),
                                               (5.0, -31.0, "sideslip"),
                                               (5.0, 30.2, "sideslip")])
def test_check_envelope_raises_with_time_and_variable(f16, alpha, beta, what):
    with pytest.raises(EnvelopeError) as info:
        f16.check_envelope(alpha, beta, 1.23)
    err = info.value
    assert isinstance(err, RuntimeError) and isinstance(err, NfcError)
    assert err.time_s == 1.23
    assert what in str(err)
    assert "1.23" in str(err)


@pytest.mark.parametrize("state, what", [
    (FlightState(vt_mps=100, alpha_deg=88, theta_deg=60, q_dps=60, alt_m=5000), "angle of attack"),
    (FlightState(vt_mps=150, alpha_deg=5, beta_deg=29, theta_deg=5, r_dps=-40, alt_m=5000),
     "sideslip"),
])
def test_envelope_is_left_in_flight(f16, state, what):
    """Pitching up through alpha = 90 (or yawing through beta = 30) is caught at the
    first frame outside, with that frame's time."""
    f16.initialize(state, Controls(0.0, 0.0, 0.0, 0.5))
    ia, ib = col(f16, "alpha_deg"), col(f16, "beta_deg")
    for _ in range(50):
        f16.step()
        row = read_row(f16)
        outside = not (-20 <= row[ia] <= 90 and -30 <= row[ib] <= 30)
        if outside:
            with pytest.raises(EnvelopeError, match=what) as info:
                f16.check_envelope(row[ia], row[ib], row[0])
            assert info.value.time_s == row[0]
            assert row[0] > 0
            return
        f16.check_envelope(row[ia], row[ib], row[0])
    pytest.fail("the state never left the envelope")


# --------------------------------------------------------------------------
# derivatives(): rigid-body kinematics


def random_states(seed, n):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield FlightState(
            vt_mps=float(rng.uniform(80, 200)), alpha_deg=float(rng.uniform(-5, 25)),
            beta_deg=float(rng.uniform(-8, 8)), phi_deg=float(rng.uniform(-70, 70)),
            theta_deg=float(rng.uniform(-40, 40)), psi_deg=float(rng.uniform(0, 360)),
            p_dps=float(rng.uniform(-60, 60)), q_dps=float(rng.uniform(-20, 20)),
            r_dps=float(rng.uniform(-20, 20)), alt_m=float(rng.uniform(500, 8000))), Controls(
            float(rng.uniform(-10, 10)), float(rng.uniform(-10, 10)), float(rng.uniform(-10, 10)),
            float(rng.uniform(0.2, 0.9)))


def test_derivatives_euler_kinematics(f16):
    idx = {n: i for i, n in enumerate(STATE_NAMES)}
    for state, controls in random_states(20240611, 5):
        d = f16.derivatives(state, controls)
        phi, theta = math.radians(state.phi_deg), math.radians(state.theta_deg)
        p, q, r = state.p_dps, state.q_dps, state.r_dps  # deg/s in, deg/s out
        phi_dot = p + math.tan(theta) * (q * math.sin(phi) + r * math.cos(phi))
        theta_dot = q * math.cos(phi) - r * math.sin(phi)
        psi_dot = (q * math.sin(phi) + r * math.cos(phi)) / math.cos(theta)
        assert_allclose(d[idx["phi_deg"]], phi_dot, rtol=1e-9, atol=1e-9)
        assert_allclose(d[idx["theta_deg"]], theta_dot, rtol=1e-9, atol=1e-9)
        assert_allclose(d[idx["psi_deg"]], psi_dot, rtol=1e-9, atol=1e-9)
        # climb rate: minus the down component of the velocity in NED
        vel = body_to_ned(air_velocity_body(state.vt_mps, state.alpha_deg, state.beta_deg),
                          phi, theta, math.radians(state.psi_deg))
        assert_allclose(d[idx["alt_m"]], -vel[2], rtol=1e-9, atol=1e-9)


def test_derivatives_predict_the_first_frame_of_the_propagation():
    """Every derivative (including vt, alpha, beta and the angular accelerations) is
    the slope JSBSim actually integrates: a 1 ms frame from the state moves each
    state by d * dt up to O(dt^2) (0.5 % of the slope + a small floor)."""
    dt = 1e-3
    sim = Simulation("f16_tp1538", dt_s=dt)
    for state, controls in random_states(7, 3):
        d = sim.derivatives(state, controls)
        sim.initialize(state, controls)
        x0 = read_row(sim)
        sim.set_surfaces(controls.elevator_deg, controls.aileron_deg, controls.rudder_deg)
        sim.set_throttle(controls.throttle)
        sim.step()
        x1 = read_row(sim)
        for j, name in enumerate(STATE_NAMES):
            k = col(sim, name)
            delta = x1[k] - x0[k]
            if name == "psi_deg":
                delta = (delta + 180.0) % 360.0 - 180.0
            slope = delta / dt
            assert abs(slope - d[j]) <= 5e-3 * abs(d[j]) + 0.02, (name, slope, d[j])


def _entries(root):
    return {p: p.stat().st_mtime_ns for p in root.rglob("*") if p.is_file()}


def test_issue8_a_models_own_output_directive_writes_no_file(tmp_path, monkeypatch):
    """The stock c172x's ``<output name="JSBout172B.csv">``: disabled, JSBSim still
    opened the file and wrote its header into the jsbsim package at every run_ic()
    (found by tests/test_fuzz.py, which watches that directory)."""
    import jsbsim
    from pathlib import Path

    monkeypatch.chdir(tmp_path)
    root = Path(jsbsim.get_default_root_dir())
    before = _entries(root)
    sim = Simulation("c172x")
    trim(sim, 50.0, 1000.0)
    sim.step()
    assert _entries(root) == before
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("vt_mps", [1e-300, 5e-324])
def test_issue8_an_airspeed_that_underflows_is_a_trim_error(vt_mps):
    """V_t = 1e-300 m/s (> 0, so accepted) underflowed to zero speed in the state
    derivative: ZeroDivisionError, a traceback of ``nfc trim`` and ``nfc run``."""
    from nfc.errors import TrimError

    with pytest.raises(TrimError, match="no level-flight trim"):
        trim(Simulation("f16_tp1538"), vt_mps, 1000.0)

"""Airframe, rigid-body equations, LEF schedule and engine of the JSBSim model vs the README.

README "Airframe": weight 20,500 lbf (637.2 slug); I_x, I_y, I_z, I_xz = 9,496; 55,814;
63,100; 982 slug ft^2 with I_xz entering with the Stevens & Lewis sign (tensor
off-diagonals -I_xz); engine angular momentum H_e = 160 slug ft^2/s along body X.
README "Leading-edge flap": steady state 1.38 alpha - 9.05 qbar/p_s + 1.45, 0..25 deg.
README "Engine": throttle gearing and thrust interpolation of ``engine_thrust.csv``.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import reference_buildup as ref
from f16_harness import load_fdm, read_state, set_state


@pytest.fixture(scope="module")
def fdm():
    return load_fdm()


def random_states(seed, n):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield dict(
            alpha=float(rng.uniform(-20, 60)), beta=float(rng.uniform(-20, 20)),
            vt=float(rng.uniform(150, 900)), h=float(rng.choice([0.0, 10000.0, 20000.0, 35000.0])),
            phi=float(rng.uniform(-80, 80)), theta=float(rng.uniform(-60, 60)), psi=float(rng.uniform(0, 360)),
            p=float(rng.uniform(-2, 2)), q=float(rng.uniform(-1, 1)), r=float(rng.uniform(-1, 1)),
            de=float(rng.uniform(-25, 25)), da=float(rng.uniform(-20, 20)), dr=float(rng.uniform(-30, 30)),
            throttle=float(rng.uniform(0, 1)),
        )


# ----------------------------------------------------------------------------- mass and inertia


def test_mass(fdm):
    set_state(fdm)
    m = fdm["inertia/mass-slugs"]
    assert m == pytest.approx(ref.MASS_SLUG_README, abs=0.05)
    assert fdm["inertia/weight-lbs"] == pytest.approx(ref.WEIGHT_LBF, rel=1e-12)
    # weight / g0 with standard gravity 32.174 ft/s^2
    assert m * 32.174049 == pytest.approx(ref.WEIGHT_LBF, rel=1e-6)


@pytest.mark.filterwarnings("ignore::PendingDeprecationWarning")  # jsbsim returns numpy.matrix
def test_inertia_tensor(fdm):
    set_state(fdm)
    J = np.asarray(fdm.get_mass_balance().get_J(), float)
    expected = np.array([[9496.0, 0.0, -982.0], [0.0, 55814.0, 0.0], [-982.0, 0.0, 63100.0]])
    np.testing.assert_allclose(J, expected, rtol=0, atol=1e-9)
    np.testing.assert_allclose(ref.inertia_tensor(), expected, rtol=0, atol=0)


def test_external_reactions_are_thrust_and_engine_gyro(fdm):
    for st in random_states(7, 30):
        set_state(fdm, **st)
        s = read_state(fdm)
        thrust = fdm["propulsion/f100/thrust-lbs"]
        np.testing.assert_allclose(
            [fdm["forces/fbx-external-lbs"], fdm["forces/fby-external-lbs"], fdm["forces/fbz-external-lbs"]],
            [thrust, 0.0, 0.0], rtol=1e-12, atol=1e-9,
        )
        # README: -H_e r in the pitching moment, +H_e q in the yawing moment
        np.testing.assert_allclose(
            [fdm["moments/l-external-lbsft"], fdm["moments/m-external-lbsft"], fdm["moments/n-external-lbsft"]],
            [0.0, -ref.H_ENGINE * s["r"], ref.H_ENGINE * s["q"]], rtol=1e-12, atol=1e-9,
        )


def test_rotational_equations_of_motion(fdm):
    """pdot, qdot, rdot == J^{-1}(M_aero - w x (J w) - w x h), h = [160, 0, 0] (README J, not JSBSim's)."""
    got, exp, info = [], [], []
    for st in random_states(11, 60):
        set_state(fdm, **st)
        w = np.array([fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"]])
        M = np.array([fdm["moments/l-aero-lbsft"], fdm["moments/m-aero-lbsft"], fdm["moments/n-aero-lbsft"]])
        exp.append(ref.angular_acceleration(w, M))
        got.append([fdm["accelerations/pdot-rad_sec2"], fdm["accelerations/qdot-rad_sec2"], fdm["accelerations/rdot-rad_sec2"]])
        info.append(st)
    got, exp = np.array(got), np.array(exp)
    assert np.max(np.abs(got)) > 1.0
    np.testing.assert_allclose(got, exp, rtol=1e-10, atol=1e-10)


def test_rotational_equations_sign_sensitivity(fdm):
    """Flipping the sign of I_xz or H_e would change the accelerations well beyond the tolerance."""
    set_state(fdm, alpha=20, beta=5, vt=400, h=10000, p=1.5, q=0.8, r=-0.9, de=5, da=10, dr=-10)
    w = np.array([fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"]])
    M = np.array([fdm["moments/l-aero-lbsft"], fdm["moments/m-aero-lbsft"], fdm["moments/n-aero-lbsft"]])
    got = np.array([fdm["accelerations/pdot-rad_sec2"], fdm["accelerations/qdot-rad_sec2"], fdm["accelerations/rdot-rad_sec2"]])
    np.testing.assert_allclose(got, ref.angular_acceleration(w, M), rtol=1e-10, atol=1e-10)
    J_wrong = ref.inertia_tensor() * np.array([[1, 1, -1], [1, 1, 1], [-1, 1, 1]])
    assert np.max(np.abs(got - ref.angular_acceleration(w, M, J=J_wrong))) > 1e-3
    assert np.max(np.abs(got - ref.angular_acceleration(w, M, h=(-ref.H_ENGINE, 0, 0)))) > 1e-3
    assert np.max(np.abs(got - ref.angular_acceleration(w, M, h=(0, 0, 0)))) > 1e-3


def test_translational_equations_of_motion(fdm):
    """udot, vdot, wdot == (F_aero + T x_b)/m - w x v + g_body (non-rotating spherical planet)."""
    m = ref.WEIGHT_LBF / 32.174049
    for st in random_states(13, 40):
        set_state(fdm, **st)
        w = np.array([fdm["velocities/p-rad_sec"], fdm["velocities/q-rad_sec"], fdm["velocities/r-rad_sec"]])
        v = np.array([fdm["velocities/u-fps"], fdm["velocities/v-fps"], fdm["velocities/w-fps"]])
        F = np.array([fdm["forces/fbx-aero-lbs"], fdm["forces/fby-aero-lbs"], fdm["forces/fbz-aero-lbs"]])
        F[0] += fdm["propulsion/f100/thrust-lbs"]
        g = fdm["accelerations/gravity-ft_sec2"]
        ph, th = np.radians(fdm["attitude/phi-deg"]), np.radians(fdm["attitude/theta-deg"])
        g_body = g * np.array([-np.sin(th), np.sin(ph) * np.cos(th), np.cos(ph) * np.cos(th)])
        exp = F / m - np.cross(w, v) + g_body
        got = [fdm["accelerations/udot-ft_sec2"], fdm["accelerations/vdot-ft_sec2"], fdm["accelerations/wdot-ft_sec2"]]
        np.testing.assert_allclose(got, exp, rtol=1e-8, atol=1e-8, err_msg=str(st))


def test_gravity_is_inverse_square(fdm):
    """Not in the README; loose sanity check: ~standard gravity at sea level, inverse-square in h."""
    R = 20925646.0  # ft, equatorial radius of the Earth
    set_state(fdm, h=0.0)
    g0 = fdm["accelerations/gravity-ft_sec2"]
    assert g0 == pytest.approx(32.174, abs=0.05)
    for h in (20000.0, 40000.0):
        set_state(fdm, h=h)
        assert fdm["accelerations/gravity-ft_sec2"] == pytest.approx(g0 * (R / (R + h)) ** 2, rel=1e-4)


# ----------------------------------------------------------------------------- LEF


def test_lef_steady_state_law(fdm):
    got, exp = [], []
    rng = np.random.default_rng(99)
    for _ in range(200):
        alpha = float(rng.uniform(-20, 60))
        vt = float(rng.uniform(120, 1100))
        h = float(rng.uniform(0, 45000))
        set_state(fdm, alpha=alpha, vt=vt, h=h, beta=float(rng.uniform(-10, 10)), q=float(rng.uniform(-0.5, 0.5)))
        s = read_state(fdm)
        got.append(s["lef"])
        exp.append(ref.lef_steady_state(s["alpha"], s["qbar"], s["ps"]))
    got, exp = np.array(got), np.array(exp)
    assert np.sum((exp > 0.5) & (exp < 24.5)) >= 40
    assert np.sum(exp == 0) >= 10 and np.sum(exp == 25) >= 10
    np.testing.assert_allclose(got, exp, rtol=0, atol=1e-9)


# ----------------------------------------------------------------------------- engine


@pytest.mark.parametrize("throttle", [0.0, 0.1, 0.3, 0.5, 0.7, 0.77, 0.7700001, 0.78, 0.85, 0.95, 1.0])
def test_throttle_gearing(fdm, throttle):
    set_state(fdm, throttle=throttle)
    pc = fdm["propulsion/f100/power-cmd-pct"]
    expected = 64.94 * throttle if throttle <= 0.77 else 217.38 * throttle - 117.38
    assert pc == pytest.approx(expected, abs=1e-9)
    assert pc == pytest.approx(float(ref.throttle_gearing(throttle)), abs=1e-12)
    # steady state: power = commanded power
    assert fdm["propulsion/f100/power-pct"] == pytest.approx(pc, abs=1e-9)


def test_throttle_gearing_end_points():
    assert float(ref.throttle_gearing(1.0)) == pytest.approx(100.0, abs=1e-9)
    assert float(ref.throttle_gearing(0.77)) == pytest.approx(50.0, abs=0.01)
    assert float(ref.throttle_gearing(0.7700001)) == pytest.approx(50.0, abs=0.01)


def test_engine_thrust_table_file():
    """engine_thrust.csv parsed as README says: idle/mil/max x altitude 0..50 kft x Mach 0..1."""
    t = ref._thrust_tables()
    assert set(t) == {"idle", "military", "maximum"}
    for tab in t.values():
        np.testing.assert_array_equal(tab.axes[0], np.arange(0, 50001, 10000))
        np.testing.assert_allclose(tab.axes[1], np.arange(0, 1.01, 0.2), atol=1e-12)
    assert t["military"](0.0, 0.0) == 12680 and t["maximum"](0.0, 0.0) == 20000 and t["idle"](0.0, 0.0) == 1060


ENGINE_CASES = list(
    itertools.product(
        [0.0, 0.25, 0.5, 0.7, 0.77, 0.8, 0.9, 1.0],
        [0.0, 7000.0, 23000.0, 50000.0, 55000.0],
        [0.05, 0.35, 0.65, 0.95, 1.2],
    )
)


def test_engine_thrust_at_steady_state(fdm):
    failures = []
    n_clamped = 0
    for throttle, h, mach in ENGINE_CASES:
        set_state(fdm, h=h, vt=300.0, throttle=throttle)
        a = fdm["atmosphere/a-fps"]
        set_state(fdm, h=h, vt=mach * a, throttle=throttle, alpha=3.0)
        s = read_state(fdm)
        P = fdm["propulsion/f100/power-pct"]
        assert P == pytest.approx(float(ref.throttle_gearing(throttle)), abs=1e-9)
        exp = float(ref.thrust_lbf(P, s["mach"], s["h"]))
        got = fdm["propulsion/f100/thrust-lbs"]
        n_clamped += s["mach"] > 1.0 or s["h"] > 50000.0
        if not np.isclose(got, exp, rtol=1e-12, atol=1e-6):
            failures.append(f"th={throttle} h={s['h']:.1f} M={s['mach']:.4f} P={P:.4f}: expected {exp:.6f} got {got:.6f}")
        assert fdm["forces/fbx-external-lbs"] == pytest.approx(got, rel=1e-12, abs=1e-9)
    assert n_clamped > 0
    assert not failures, "\n".join(failures[:10])


def test_engine_thrust_grid_values(fdm):
    """At the csv grid points and the three power levels the thrust is the csv entry itself."""
    rows = [r.split(",") for r in (ref.DATA_DIR / "engine_thrust.csv").read_text().strip().splitlines()]
    header = rows[0]
    machs = [float(c.split("_")[1]) for c in header[2:]]
    lookup = {(r[0], float(r[1])): [float(x) for x in r[2:]] for r in rows[1:]}
    for (power, throttle), h, (im, mach) in itertools.product(
        [("idle", 0.0), ("military", 50.0 / 64.94), ("maximum", 1.0)],
        [0.0, 20000.0, 40000.0],
        list(enumerate(machs))[1::2],
    ):
        set_state(fdm, h=h, vt=300.0, throttle=throttle)
        a = fdm["atmosphere/a-fps"]
        set_state(fdm, h=h, vt=mach * a, throttle=throttle)
        s = read_state(fdm)
        assert s["mach"] == pytest.approx(mach, abs=1e-9)
        assert s["h"] == pytest.approx(h, abs=1e-6)
        expected = lookup[(power, h)][im]
        assert fdm["propulsion/f100/power-pct"] == pytest.approx({"idle": 0, "military": 50, "maximum": 100}[power], abs=1e-9)
        assert fdm["propulsion/f100/thrust-lbs"] == pytest.approx(expected, abs=1e-3), (power, h, mach)

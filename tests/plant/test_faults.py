"""Tests of nfc.plant.faults: every fault changes the plant, in JSBSim.

Expectations are built independently: aerodynamic effects from the README build-up
(tests/aircraft/reference_buildup.py) evaluated at the state JSBSim actually uses,
actuator effects from first-order-lag and rate-limit arithmetic, wind effects from
the vector relation air velocity = ground velocity - wind, mass and CG effects from
units and the README transfer term C_m += C_Z,t (x_ref - x_cg).
"""
from __future__ import annotations

import math
import textwrap

import numpy as np
import pytest
from numpy.testing import assert_allclose

import nfc.campaign.runner
from nfc.errors import ConfigError, ScenarioError
from nfc.plant.faults import (AeroScaleFault, CgFault, EffectivenessFault, FaultSchedule, GustFault,
                              MassFault, MixingFault, WindFault, check)
from nfc.plant.linearize import linearize
from nfc.plant.profile import load_profile
from nfc.campaign.runner import run_scenario
from nfc.config.scenario import load_scenario
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim

import reference_buildup as ref  # noqa: E402

FT = 0.3048
VT, ALT = 152.4, 1000.0
SLUG_KG = 14.5939029  # 1 slug in kg


@pytest.fixture(scope="module")
def f16():
    return Simulation("f16_tp1538")


@pytest.fixture(scope="module")
def nominal_trim(f16):
    return trim(f16, VT, ALT)


# --------------------------------------------------------------------------
# Helpers


def raw_eval(fdm, *, alpha, beta=0.0, vt_fps=500.0, h_ft=10000.0, p=0.0, q=0.0, r=0.0,
             de=0.0, da=0.0, dr=0.0, throttle=0.5):
    """Set a state and commands on the raw FDM and run_ic with the trim flag (actuators
    pass their commands through, LEF on its schedule).  Rates in rad/s."""
    fdm["ic/h-sl-ft"] = h_ft
    fdm["ic/phi-deg"] = 0.0
    fdm["ic/theta-deg"] = 0.0
    fdm["ic/psi-true-deg"] = 0.0
    a, b = math.radians(alpha), math.radians(beta)
    fdm["ic/u-fps"] = vt_fps * math.cos(a) * math.cos(b)
    fdm["ic/v-fps"] = vt_fps * math.sin(b)
    fdm["ic/w-fps"] = vt_fps * math.sin(a) * math.cos(b)
    fdm["ic/p-rad_sec"], fdm["ic/q-rad_sec"], fdm["ic/r-rad_sec"] = p, q, r
    fdm["fcs/elevator-cmd-deg"] = de
    fdm["fcs/aileron-cmd-deg"] = da
    fdm["fcs/rudder-cmd-deg"] = dr
    fdm["fcs/throttle-cmd-norm"] = throttle
    fdm.set_trim_status(True)
    fdm.run_ic()
    fdm.set_trim_status(False)
    g = lambda n: float(fdm[n])  # noqa: E731
    return dict(alpha=g("aero/alpha-deg"), beta=g("aero/beta-deg"), vt=g("velocities/vt-fps"),
                p=g("velocities/p-aero-rad_sec"), q=g("velocities/q-aero-rad_sec"),
                r=g("velocities/r-aero-rad_sec"), lef=g("fcs/lef-pos-deg"),
                pos=np.array([g(f"fcs/{s}-pos-deg") for s in ("elevator", "aileron", "rudder")]),
                eff=np.array([g(f"fcs/{s}-eff-deg") for s in ("elevator", "aileron", "rudder")]),
                qbar=g("aero/qbar-psf"),
                coef={c: g(f"aero/coefficient/{c}-total") for c in ("Cx", "Cy", "Cz", "Cl", "Cm", "Cn")},
                m_aero=g("moments/m-aero-lbsft"))


def reference(s, deflections, **override):
    """README build-up at the state JSBSim used, with the given (effective) deflections."""
    st = dict(s, **override)
    de, da, dr = deflections
    c = ref.total_coefficients(st["alpha"], st["beta"], de, da, dr, st["lef"], st["p"], st["q"],
                               st["r"], st["vt"])
    return {k: float(v) for k, v in c.as_dict().items()}


def random_states(seed, n):
    rng = np.random.default_rng(seed)
    for _ in range(n):
        yield dict(alpha=float(rng.uniform(-5, 35)), beta=float(rng.uniform(-10, 10)),
                   vt_fps=float(rng.uniform(250, 800)), h_ft=float(rng.uniform(0, 30000)),
                   p=float(rng.uniform(-1, 1)), q=float(rng.uniform(-0.5, 0.5)),
                   r=float(rng.uniform(-0.5, 0.5)), de=float(rng.uniform(-20, 20)),
                   da=float(rng.uniform(-15, 15)), dr=float(rng.uniform(-25, 25)))


class applied:
    """Context manager: faults applied to ``sim`` (the initial ones), restored afterwards."""

    def __init__(self, sim, *faults):
        self.schedule = FaultSchedule(list(faults), sim)

    def __enter__(self):
        self.schedule.apply_initial()
        return self.schedule

    def __exit__(self, *exc):
        self.schedule.restore()


SCENARIO = """\
name: fault-test
aircraft: {aircraft}
initial: {{vt_mps: {vt}, alt_m: 1000}}
duration_s: {duration}
"""


def scenario(tmp_path, *, faults=(), surfaces=None, duration=2.0, aircraft="f16_tp1538",
             vt=VT, name="s.yaml"):
    """Write a scenario file; ``faults`` are YAML flow mappings, one per line."""
    text = SCENARIO.format(aircraft=aircraft, vt=vt, duration=duration)
    if surfaces:
        text += "surfaces:\n" + "".join(f"  {k}: {v}\n" for k, v in surfaces.items())
    if faults:
        text += "faults:\n" + "".join(f"  - {f}\n" for f in faults)
    path = tmp_path / name
    path.write_text(text)
    return load_scenario(path)


def column(result, name):
    return result.column(name)


def index_at(result, t):
    return int(np.argmin(np.abs(column(result, "time_s") - t)))


# --------------------------------------------------------------------------
# Effectiveness and mixing


def test_effectiveness_scales_the_deflection_the_aerodynamics_see(f16):
    fault = EffectivenessFault(surface="elevator", scale=0.5)
    with applied(f16, fault):
        for st in random_states(11, 12):
            s = raw_eval(f16.fdm, **st)
            assert_allclose(s["pos"], np.clip([st["de"], st["da"], st["dr"]],
                                              [-25, -20, -30], [25, 20, 30]), atol=1e-12)
            effective = s["pos"] * [0.5, 1.0, 1.0]
            assert_allclose(s["eff"], effective, atol=1e-12)
            expected = reference(s, effective)
            for c in ("Cx", "Cz", "Cm", "Cl", "Cn", "Cy"):
                assert_allclose(s["coef"][c], expected[c], atol=1e-9, err_msg=c)
    # restored: the aerodynamics see the position again
    s = raw_eval(f16.fdm, alpha=5.0, de=10.0)
    assert_allclose(s["eff"], s["pos"], atol=1e-12)
    assert_allclose(s["coef"]["Cm"], reference(s, s["pos"])["Cm"], atol=1e-9)


DELTA_B = ((-0.3, 0.1, 0.0), (0.05, -0.2, 0.1), (0.0, 0.25, -0.5))


def test_mixing_gives_effective_deflections_M_delta(f16):
    M = np.eye(3) + np.array(DELTA_B)
    with applied(f16, MixingFault(delta_b=DELTA_B)):
        for st in random_states(12, 12):
            s = raw_eval(f16.fdm, **st)
            effective = M @ s["pos"]
            assert_allclose(s["eff"], effective, atol=1e-12)
            expected = reference(s, effective)
            for c in ("Cx", "Cz", "Cm", "Cl", "Cn", "Cy"):
                assert_allclose(s["coef"][c], expected[c], atol=1e-9, err_msg=c)


def test_mixing_writes_the_whole_matrix():
    profile = load_profile("f16_tp1538")
    w = dict(MixingFault(delta_b=DELTA_B).writes(profile))
    assert len(w) == 9
    assert w["fcs/effectiveness/elevator-from-elevator"] == pytest.approx(0.7)
    assert w["fcs/effectiveness/elevator-from-aileron"] == pytest.approx(0.1)
    assert w["fcs/effectiveness/rudder-from-aileron"] == pytest.approx(0.25)
    assert w["fcs/effectiveness/aileron-from-rudder"] == pytest.approx(0.1)


def test_effectiveness_at_t0_is_trimmed_in(tmp_path, nominal_trim):
    """With half the elevator effectiveness the same aerodynamic trim needs twice the
    elevator deflection; alpha and throttle do not change."""
    r = run_scenario(scenario(tmp_path, duration=0.5, faults=[
        "{type: effectiveness, surface: elevator, scale: 0.5}"]))
    assert_allclose(r.trim.state.alpha_deg, nominal_trim.state.alpha_deg, atol=1e-8)
    assert_allclose(r.trim.controls.throttle, nominal_trim.controls.throttle, atol=1e-8)
    assert_allclose(r.trim.controls.elevator_deg, 2 * nominal_trim.controls.elevator_deg,
                    atol=1e-7)
    # and the trim holds with the fault: alpha stays put
    assert np.ptp(column(r, "alpha_deg")) < 1e-4


def test_mixing_at_t0_trim_is_M_inverse_of_nominal(tmp_path, nominal_trim):
    M = np.eye(3) + np.array(DELTA_B)
    rows = ", ".join("[" + ", ".join(f"{x:g}" for x in row) + "]" for row in DELTA_B)
    r = run_scenario(scenario(tmp_path, duration=0.2,
                              faults=[f"{{type: mixing, delta_b: [{rows}]}}"]))
    c0 = nominal_trim.controls
    expected = np.linalg.solve(M, [c0.elevator_deg, c0.aileron_deg, c0.rudder_deg])
    c = r.trim.controls
    assert_allclose([c.elevator_deg, c.aileron_deg, c.rudder_deg], expected, atol=1e-6)
    assert_allclose(r.trim.state.alpha_deg, nominal_trim.state.alpha_deg, atol=1e-8)


def test_effectiveness_and_mixing_change_the_linear_B(f16, nominal_trim):
    """Case 1: B = k B0 for the faulted column; Case 2: B = B0 (I + dB); A unchanged."""
    m0 = linearize(f16, nominal_trim)
    with applied(f16, EffectivenessFault(surface="rudder", scale=0.4)):
        m1 = linearize(f16, trim(f16, VT, ALT))
    with applied(f16, MixingFault(delta_b=DELTA_B)):
        m2 = linearize(f16, trim(f16, VT, ALT))
    scale = np.max(np.abs(m0.B), axis=0)
    assert_allclose(m1.B / scale, (m0.B * [1.0, 1.0, 0.4]) / scale, atol=1e-6)
    assert_allclose(m2.B / scale, (m0.B @ (np.eye(3) + np.array(DELTA_B))) / scale, atol=1e-6)
    assert_allclose(m1.A, m0.A, rtol=1e-6, atol=1e-8)
    assert_allclose(m2.A, m0.A, rtol=1e-6, atol=1e-8)


# --------------------------------------------------------------------------
# Stuck


AILERON_STEPS = {"aileron_deg": "{interp: step, points: [[0, 0], [0.5, 2], [1.2, 5], [1.6, -3]]}"}


def test_stuck_aileron_stays_where_it_was(tmp_path):
    nominal = run_scenario(scenario(tmp_path, surfaces=AILERON_STEPS, name="n.yaml"))
    r = run_scenario(scenario(tmp_path, surfaces=AILERON_STEPS,
                              faults=["{type: stuck, surface: aileron, time_s: 1}"]))
    k = index_at(r, 1.0)
    a, a_nom = column(r, "aileron_deg"), column(nominal, "aileron_deg")
    trim_a = r.trim.controls.aileron_deg
    # before the fault the runs are identical; at 1 s the aileron sits near trim + 2
    assert np.array_equal(r.data[:k + 1], nominal.data[:k + 1])
    assert a[k] == pytest.approx(trim_a + 2.0, abs=1e-3)
    # from then on it does not move, although the command goes to +5 and -3
    assert_allclose(a[k:], a[k], rtol=0, atol=0)
    assert a_nom[index_at(nominal, 1.5)] == pytest.approx(trim_a + 5.0, abs=0.01)
    assert a_nom[-1] == pytest.approx(trim_a - 3.0, abs=0.05)
    # the roll response differs once the nominal aileron moves on
    assert np.max(np.abs(column(r, "p_dps")[k:] - column(nominal, "p_dps")[k:])) > 1.0


def test_stuck_at_a_position(tmp_path):
    r = run_scenario(scenario(tmp_path, surfaces=AILERON_STEPS, faults=[
        "{type: stuck, surface: aileron, position_deg: 4, time_s: 1}"]))
    k = index_at(r, 1.0)
    a = column(r, "aileron_deg")
    assert a[k] == pytest.approx(r.trim.controls.aileron_deg + 2.0, abs=1e-3)
    assert_allclose(a[k + 1:], 4.0, rtol=0, atol=1e-12)


def test_stuck_rudder_from_the_start_holds_the_trim_position(tmp_path):
    """A stuck fault at t = 0 is part of the aircraft the run starts with, stuck
    "where it is".  Before the trim a surface is nowhere in particular, so the run
    must either hold the rudder at its trimmed position (and fly the trim), or
    refuse the fault up front with a ConfigError naming the stuck surface -- not
    hold it wherever the simulation left it (0 on a fresh one) and fail in the trim."""
    sc = scenario(tmp_path, duration=1.0, surfaces={
        "rudder_deg": "{interp: step, points: [[0, 0], [0.2, 5]]}"},
        faults=["{type: stuck, surface: rudder}"])
    try:
        r = run_scenario(sc)
    except ConfigError as exc:  # an up-front refusal is acceptable
        assert "stuck" in str(exc) and "rudder" in str(exc)
        return
    assert_allclose(column(r, "rudder_deg"), r.trim.controls.rudder_deg, atol=1e-12)
    assert abs(r.trim.controls.rudder_deg) > 0.1  # the F-16 trims with ~-0.46 deg rudder


def test_c172x_aileron_and_rudder_cannot_be_stuck(tmp_path, monkeypatch):
    """The c172x profile's stuck hook is JSBSim's actuator malfunction; the c172x has
    an elevator actuator but left/right aileron actuators and no rudder actuator, so
    those are refused before anything runs, naming the missing property."""
    monkeypatch.setattr(nfc.campaign.runner, "trim", lambda *a, **k: pytest.fail("trim ran"))
    for surface in ("aileron", "rudder"):
        sc = scenario(tmp_path, aircraft="c172x", vt=50, name=f"{surface}.yaml",
                      faults=[f"{{type: stuck, surface: {surface}, time_s: 0.1}}"])
        with pytest.raises(ConfigError) as info:
            run_scenario(sc)
        assert f"fcs/{surface}-actuator/malfunction/fail_stuck" in str(info.value)
        assert str(info.value).startswith(f"{sc.source}:")


def test_c172x_elevator_can_be_stuck(tmp_path):
    """The stock c172x uses JSBSim's own actuator malfunction (fail_stuck)."""
    surfaces = {"elevator_deg": "{interp: step, points: [[0, 0], [0.3, -4]]}"}
    r = run_scenario(scenario(tmp_path, aircraft="c172x", vt=50, duration=0.6,
                              surfaces=surfaces,
                              faults=["{type: stuck, surface: elevator, time_s: 0.2}"]))
    k = index_at(r, 0.2)
    e = column(r, "elevator_deg")
    assert_allclose(e[k:], e[k], atol=1e-12)
    assert abs(e[k] - r.trim.controls.elevator_deg) < 0.2  # near trim (c172x bias 0.11 deg)


# --------------------------------------------------------------------------
# Actuator


ELEVATOR_STEP = {"elevator_deg": "{interp: step, points: [[0, 0], [0.5, 1]]}"}


def time_to_63(r, t0=0.5):
    t = column(r, "time_s")
    moved = column(r, "elevator_deg") - r.trim.controls.elevator_deg
    return t[np.argmax(moved >= 1 - math.exp(-1))] - t0


def test_actuator_lag_fault_slows_the_elevator(tmp_path):
    """First order: 63 % of a step after 1/lag; nominal 1/20.2 = 0.05 s, faulted
    1/5 = 0.2 s (frames are 0.01 s)."""
    nominal = run_scenario(scenario(tmp_path, duration=1.2, surfaces=ELEVATOR_STEP, name="n.yaml"))
    r = run_scenario(scenario(tmp_path, duration=1.2, surfaces=ELEVATOR_STEP, faults=[
        "{type: actuator, surface: elevator, lag_radps: 5}"]))
    t_nom, t_slow = time_to_63(nominal), time_to_63(r)
    assert t_nom == pytest.approx(1 / 20.2, abs=0.011)
    assert t_slow == pytest.approx(1 / 5, abs=0.011)
    assert t_slow / t_nom == pytest.approx(20.2 / 5, rel=0.25)
    # the whole response is the 5 rad/s lag (5 deg/s for the 1 deg step, below the rate
    # limit): the command of the frame at 0.5 s acts from 0.5 s on, and the model's
    # actuator integrates it exactly (tests/aircraft/test_actuators.py)
    t = column(r, "time_s")
    after = t >= 0.5
    expected = 1 - np.exp(-5 * (t[after] - 0.5))
    moved = column(r, "elevator_deg")[after] - r.trim.controls.elevator_deg
    assert_allclose(moved, expected, rtol=0, atol=1e-9)
    # the other surfaces keep their nominal actuators: the trim is unchanged
    assert_allclose(r.trim.controls.elevator_deg, nominal.trim.controls.elevator_deg, atol=1e-9)


def test_actuator_rate_limit_fault(tmp_path):
    surfaces = {"elevator_deg": "{interp: step, points: [[0, 0], [0.5, 2], [1.0, -1]]}"}
    nominal = run_scenario(scenario(tmp_path, duration=1.5, surfaces=surfaces, name="n.yaml"))
    r = run_scenario(scenario(tmp_path, duration=1.5, surfaces=surfaces, faults=[
        "{type: actuator, surface: elevator, rate_limit_dps: 10}"]))
    rate = np.diff(column(r, "elevator_deg")) / 0.01
    assert np.max(np.abs(rate)) <= 10 + 1e-6
    # the 2 deg step is rate limited most of the way: +10 deg/s for 0.1 s and more
    assert np.sum(np.isclose(rate, 10.0, atol=1e-6)) >= 10
    assert np.sum(np.isclose(rate, -10.0, atol=1e-6)) >= 20  # the 3 deg step down
    k = index_at(r, 0.6)
    assert column(r, "elevator_deg")[k] - r.trim.controls.elevator_deg == pytest.approx(1.0, abs=1e-6)
    # nominal: 60 deg/s limit, the same steps are not rate limited at 10 deg/s
    assert np.max(np.abs(np.diff(column(nominal, "elevator_deg")))) / 0.01 > 30


# --------------------------------------------------------------------------
# Aerodynamic scale


@pytest.mark.parametrize("term, coef, rate", [("Cmq", "Cm", "q"), ("Clp", "Cl", "p"),
                                              ("Cnr", "Cn", "r")])
def test_aero_scale_halves_the_damping_term(f16, term, coef, rate):
    for st in random_states(21, 6):
        st[rate] = 0.6 if st[rate] >= 0 else -0.6
        still = dict(st, **{rate: 0.0})
        s_nom = raw_eval(f16.fdm, **st)
        s_nom0 = raw_eval(f16.fdm, **still)
        with applied(f16, AeroScaleFault(term=term, scale=0.5)):
            s = raw_eval(f16.fdm, **st)
            s0 = raw_eval(f16.fdm, **still)
        # build-up damping term: the coefficient at the rate minus at zero rate
        damping = (reference(s_nom, s_nom["pos"])[coef]
                   - reference(s_nom0, s_nom0["pos"])[coef])
        assert abs(damping) > 1e-4
        assert_allclose(s_nom["coef"][coef] - s_nom0["coef"][coef], damping, atol=1e-9)
        assert_allclose(s["coef"][coef] - s0["coef"][coef], 0.5 * damping, atol=1e-9)
        # nothing else changes
        assert_allclose(s0["coef"][coef], s_nom0["coef"][coef], atol=1e-12)
        for other in {"Cx", "Cz", "Cy", "Cl", "Cm", "Cn"} - {coef}:
            assert_allclose(s["coef"][other], s_nom["coef"][other], atol=1e-12)


# --------------------------------------------------------------------------
# CG and mass


def test_cg_fault_adds_the_readme_transfer_term(f16):
    """C_m about the CG = C_m,t(ref) + C_Z,t (0.35 - x_cg); the reference-point
    coefficients do not change."""
    for st in random_states(31, 8):
        s_nom = raw_eval(f16.fdm, **st)
        with applied(f16, CgFault(xcg_mac=0.30)):
            assert f16.fdm["metrics/xcg-mac"] == 0.30
            s = raw_eval(f16.fdm, **st)
        assert f16.fdm["metrics/xcg-mac"] == 0.35
        qsc = s["qbar"] * ref.S_FT2 * ref.CBAR_FT
        cm_cg, cm_cg_nom = s["m_aero"] / qsc, s_nom["m_aero"] / qsc
        assert_allclose(cm_cg_nom, s_nom["coef"]["Cm"], atol=1e-9)  # nominal CG at 0.35
        assert_allclose(cm_cg - cm_cg_nom, s["coef"]["Cz"] * (0.35 - 0.30), atol=1e-9)
        assert_allclose(cm_cg, ref.transfer_to_cg(
            ref.total_coefficients(s["alpha"], s["beta"], *s["eff"], s["lef"], s["p"], s["q"],
                                   s["r"], s["vt"]), 0.30)["Cm"], atol=1e-9)
        for c in ("Cx", "Cz", "Cm", "Cl", "Cn", "Cy"):
            assert_allclose(s["coef"][c], s_nom["coef"][c], atol=1e-12)


def test_cg_forward_retrims_with_more_nose_up_elevator(f16, nominal_trim):
    """Forward CG (0.30 < 0.35): the lift-to-CG moment C_Z,t (0.35 - 0.30) is nose
    down, so the trim needs more nose-up (negative) elevator and, for the lift the
    tail then loses, a little more alpha.  First-order prediction from the build-up:
    [dCz/da dCz/de; dCm/da dCm/de] [da; de] = [0; -C_Z,t * 0.05]."""
    with applied(f16, CgFault(xcg_mac=0.30)):
        fwd = trim(f16, VT, ALT)
    s, c = nominal_trim.state, nominal_trim.controls
    f16.initialize(s, c)
    qbar, ps, vt_fps = (f16.fdm[n] for n in ("aero/qbar-psf", "atmosphere/P-psf",
                                             "velocities/vt-fps"))

    def cz_cm(alpha, de):
        lef = ref.lef_steady_state(alpha, qbar, ps)
        k = ref.total_coefficients(alpha, s.beta_deg, de, c.aileron_deg, c.rudder_deg, lef,
                                   0, 0, 0, vt_fps)
        return np.array([float(k.Cz), float(k.Cm)])

    h = 1e-3
    J = np.column_stack([(cz_cm(s.alpha_deg + h, c.elevator_deg)
                          - cz_cm(s.alpha_deg - h, c.elevator_deg)) / (2 * h),
                         (cz_cm(s.alpha_deg, c.elevator_deg + h)
                          - cz_cm(s.alpha_deg, c.elevator_deg - h)) / (2 * h)])
    cz0 = cz_cm(s.alpha_deg, c.elevator_deg)[0]
    d_alpha, d_elev = np.linalg.solve(J, [0.0, -cz0 * (0.35 - 0.30)])
    assert d_elev < 0 and d_alpha > 0
    assert fwd.controls.elevator_deg - c.elevator_deg == pytest.approx(d_elev, rel=0.05)
    assert fwd.state.alpha_deg - s.alpha_deg == pytest.approx(d_alpha, rel=0.05)


def test_mass_fault_adds_mass_and_retrims(f16, nominal_trim):
    f16.initialize(nominal_trim.state, nominal_trim.controls)
    m0 = f16.fdm["inertia/mass-slugs"]
    inertia0 = [f16.fdm[f"inertia/i{a}-slugs_ft2"] for a in ("xx", "yy", "zz")]
    cg0 = f16.fdm["inertia/cg-x-in"]
    cz0 = f16.fdm["aero/coefficient/Cz-total"]
    assert m0 == pytest.approx(ref.WEIGHT_LBF / 32.174, rel=1e-3)  # README 637.2 slug
    with applied(f16, MassFault(delta_kg=1000.0)):
        heavy = trim(f16, VT, ALT)
        m1 = f16.fdm["inertia/mass-slugs"]
        inertia1 = [f16.fdm[f"inertia/i{a}-slugs_ft2"] for a in ("xx", "yy", "zz")]
        cg1 = f16.fdm["inertia/cg-x-in"]
        cz1 = f16.fdm["aero/coefficient/Cz-total"]
    assert_allclose(m1 - m0, 1000.0 / SLUG_KG, rtol=1e-6)
    assert_allclose(inertia1, inertia0, rtol=1e-12)  # a point mass at the CG
    assert cg1 == pytest.approx(cg0, abs=1e-9)
    assert heavy.state.alpha_deg > nominal_trim.state.alpha_deg + 0.1
    # same speed and altitude: the lift coefficient scales with the weight
    # (thrust and C_X contribute sin(alpha) ~ 0.05 of a small force)
    assert_allclose(cz1 / cz0, m1 / m0, rtol=0.01)
    f16.initialize(nominal_trim.state, nominal_trim.controls)
    assert f16.fdm["inertia/mass-slugs"] == pytest.approx(m0, rel=1e-12)


# --------------------------------------------------------------------------
# Wind, gusts, turbulence


def air_ned(row, names):
    """Air-relative velocity in NED [m/s] from a row's vt, alpha, beta and attitude."""
    g = {n: row[names.index(n)] for n in names}
    vt = g["vt_mps"]
    a, b = math.radians(g["alpha_deg"]), math.radians(g["beta_deg"])
    body = np.array([vt * math.cos(a) * math.cos(b), vt * math.sin(b),
                     vt * math.sin(a) * math.cos(b)])
    f, t, p = (math.radians(g[n]) for n in ("phi_deg", "theta_deg", "psi_deg"))
    cf, sf, ct, st, cp, sp = math.cos(f), math.sin(f), math.cos(t), math.sin(t), math.cos(p), math.sin(p)
    R = np.array([[ct * cp, sf * st * cp - cf * sp, cf * st * cp + sf * sp],
                  [ct * sp, sf * st * sp + cf * cp, cf * st * sp - sf * cp],
                  [-st, sf * ct, cf * ct]])
    return R @ body


def test_wind_at_t0_is_trimmed_in(tmp_path, nominal_trim):
    r = run_scenario(scenario(tmp_path, duration=1.0, faults=[
        "{type: wind, north_mps: 10, east_mps: -5}"]))
    assert_allclose(r.trim.state.alpha_deg, nominal_trim.state.alpha_deg, atol=1e-8)
    assert_allclose(r.trim.controls.elevator_deg, nominal_trim.controls.elevator_deg, atol=1e-8)
    assert column(r, "vt_mps")[0] == pytest.approx(VT, abs=1e-9)  # airspeed
    names = list(r.columns)
    ground = air_ned(r.data[0], names) + [10.0, -5.0, 0.0]
    assert column(r, "north_m")[-1] == pytest.approx(ground[0], abs=0.01)
    assert column(r, "east_m")[-1] == pytest.approx(ground[1], abs=0.01)
    assert np.ptp(column(r, "alpha_deg")) < 1e-3


@pytest.mark.parametrize("wind", [(10.0, 0.0, 0.0), (-8.0, 0.0, 0.0), (0.0, 10.0, 0.0),
                                  (0.0, 0.0, 5.0)])
def test_wind_step_changes_the_air_relative_velocity(tmp_path, wind):
    """At the frame of the step the ground velocity cannot change, so the air
    velocity jumps by -wind: new airspeed = |v_air - w| (to within one frame of
    acceleration), i.e. about the airspeed minus the wind's component along the
    flight path; alpha and beta turn by the wind's normal components."""
    n, e, d = wind
    r = run_scenario(scenario(tmp_path, duration=2.5, faults=[
        f"{{type: wind, north_mps: {n}, east_mps: {e}, down_mps: {d}, time_s: 2}}"]))
    assert r.complete
    names = list(r.columns)
    k = index_at(r, 2.0)
    before, after = r.data[k], r.data[k + 1]
    v_air = air_ned(before, names)
    expected = v_air - np.array(wind)
    vt = column(r, "vt_mps")
    assert vt[k] == pytest.approx(vt[k - 1], abs=1e-3)  # nothing happened before
    assert vt[k + 1] == pytest.approx(np.linalg.norm(expected), abs=0.02)
    along = np.dot(wind, v_air) / np.linalg.norm(v_air)
    assert vt[k + 1] - vt[k] == pytest.approx(-along, abs=0.5)
    # direction of the new air velocity: compare with the row's own angles
    assert_allclose(air_ned(after, names), expected, atol=0.05)


def cosine_gust(tau, magnitude, ramp, hold):
    """The documented 1 - cos shape: up over ramp, hold, down over ramp (0 outside)."""
    tau = np.asarray(tau, float)
    up = 0.5 * (1 - np.cos(np.pi * np.clip(tau / ramp, 0, 1)))
    down = 0.5 * (1 + np.cos(np.pi * np.clip((tau - ramp - hold) / ramp, 0, 1)))
    shape = np.where(tau <= ramp + hold, up, down)
    return magnitude * np.where((tau < 0) | (tau > 2 * ramp + hold), 0.0, shape)


def gust_winds(f16, nominal_trim, *gusts, frames=130):
    """Fly ``frames`` frames with ``gusts``: (start time of each frame, the total wind
    JSBSim applied over it in NED [m/s])."""
    f16.initialize(nominal_trim.state, nominal_trim.controls)
    schedule = FaultSchedule(list(gusts), f16)
    try:
        schedule.apply_initial()
        times, winds = [], []
        for k in range(frames):
            t = k * 0.01
            if t >= schedule.next_time_s - 1e-9:
                schedule.apply_due(k)
            f16.step()
            times.append(t)
            winds.append([f16.fdm[f"atmosphere/total-wind-{c}-fps"] * FT
                          for c in ("north", "east", "down")])
    finally:
        schedule.restore()
    return np.array(times), np.array(winds)


def test_gust_follows_the_one_minus_cosine_profile(f16, nominal_trim):
    """JSBSim's cosine gust (FGWinds): over the frame that starts at t the wind is
    M shape(t - t0) along the unit direction, NED, exactly; except that JSBSim may end
    the gust one frame early, in the last frame of the decay, where the shape is at
    most (1 - cos(pi dt / ramp)) / 2."""
    gust = GustFault(time_s=0.5, magnitude_mps=5.0, direction=(0.0, 3.0, 4.0), ramp_s=0.3,
                     hold_s=0.2)
    times, winds = gust_winds(f16, nominal_trim, gust)
    unit = np.array([0.0, 0.6, 0.8])
    expected = cosine_gust(times - 0.5, 5.0, 0.3, 0.2)[:, None] * unit
    error = np.max(np.abs(winds - expected), axis=1)
    last = int(np.argmax(times >= 0.5 + 0.8 - 0.01 - 1e-9))  # the last frame of the decay
    assert_allclose(np.delete(error, last), 0.0, atol=1e-9)
    assert error[last] <= 5.0 * (1 - math.cos(math.pi * 0.01 / 0.3)) / 2 + 1e-9
    assert_allclose(winds[times < 0.5], 0.0, atol=1e-9)
    assert_allclose(np.max(np.linalg.norm(winds, axis=1)), 5.0, atol=1e-9)  # the hold
    assert_allclose(winds[times > 1.3], 0.0, atol=1e-9)  # over after 0.5 + 0.3 + 0.2 + 0.3 s


def test_gust_between_frames_starts_at_the_next_frame(f16, nominal_trim):
    """Like every fault, a gust starts at the first frame at or after its time."""
    times, winds = gust_winds(f16, nominal_trim, GustFault(
        time_s=0.505, magnitude_mps=2.0, direction=(1.0, 0.0, 0.0), ramp_s=0.2), frames=80)
    assert_allclose(winds[:, 0], cosine_gust(times - 0.51, 2.0, 0.2, 0.0), atol=1e-9)


def test_two_gusts_blow_one_after_the_other(f16, nominal_trim):
    first = GustFault(time_s=0.1, magnitude_mps=3.0, direction=(0.0, 0.0, 1.0), ramp_s=0.1)
    second = GustFault(time_s=0.4, magnitude_mps=1.0, direction=(-1.0, 0.0, 0.0), ramp_s=0.1,
                       hold_s=0.1)
    times, winds = gust_winds(f16, nominal_trim, second, first, frames=80)
    assert np.max(np.abs(winds[:, 2] - cosine_gust(times - 0.1, 3.0, 0.1, 0.0))) < 0.3
    assert_allclose(winds[times < 0.4, 0], 0.0, atol=1e-9)
    assert_allclose(winds[:, 0], -cosine_gust(times - 0.4, 1.0, 0.1, 0.1), atol=0.3)
    assert np.min(winds[:, 0]) == pytest.approx(-1.0, abs=1e-9)


def test_issue8_overlapping_gusts_are_refused(f16):
    """JSBSim blows one cosine gust at a time; a second one would rewrite the first."""
    first = GustFault(time_s=0.1, magnitude_mps=3.0, direction=(0.0, 0.0, 1.0), ramp_s=0.5)
    with pytest.raises(ConfigError, match=r"starts before the gust at 0\.1 s has ended.*"
                                          r"1\.12 s or later"):
        FaultSchedule([first, GustFault(time_s=1.0, magnitude_mps=1.0,
                                        direction=(1.0, 0.0, 0.0))], f16)


def test_gust_run(tmp_path):
    """A vertical (downward) gust of 5 m/s: before it the run is nominal; during it
    alpha drops by about atan(5 / 152.4) = 1.9 deg (less the aircraft's response)."""
    nominal = run_scenario(scenario(tmp_path, duration=2.0, name="n.yaml"))
    r = run_scenario(scenario(tmp_path, duration=2.0, faults=[
        "{type: gust, magnitude_mps: 5, direction: [0, 0, 1], ramp_s: 0.1, hold_s: 0.3, "
        "time_s: 1}"]))
    assert r.complete
    k = index_at(r, 1.0)
    assert np.array_equal(r.data[:k + 1], nominal.data[:k + 1])
    d_alpha = column(r, "alpha_deg") - column(nominal, "alpha_deg")
    jump = math.degrees(math.atan(5.0 / VT))
    assert -1.05 * jump < np.min(d_alpha) < -0.7 * jump


def turbulence_run(tmp_path, seed, name):
    return run_scenario(scenario(tmp_path, duration=2.0, name=name, faults=[
        f"{{type: turbulence, severity: 4, wind_20ft_mps: 15, seed: {seed}}}"]))


def test_turbulence_is_deterministic_for_a_seed(tmp_path):
    a = turbulence_run(tmp_path, 7, "a.yaml")
    b = turbulence_run(tmp_path, 7, "b.yaml")
    c = turbulence_run(tmp_path, 8, "c.yaml")
    nominal = run_scenario(scenario(tmp_path, duration=2.0, name="n.yaml"))
    assert a.complete and b.complete and c.complete
    assert np.array_equal(a.data, b.data)
    alpha = a.columns.index("alpha_deg")
    assert np.max(np.abs(a.data[:, alpha] - c.data[:, alpha])) > 0.01
    assert np.max(np.abs(a.data[:, alpha] - nominal.data[:, alpha])) > 0.01


# --------------------------------------------------------------------------
# Restoring the nominal aircraft


FAULTS = {
    "effectiveness": "{type: effectiveness, surface: elevator, scale: 0.5}",
    "mixing": "{type: mixing, delta_b: [[-0.2, 0.1, 0], [0, -0.3, 0.1], [0.1, 0, -0.4]], time_s: 0.5}",
    "stuck": "{type: stuck, surface: aileron, time_s: 0.5}",
    "stuck_at": "{type: stuck, surface: rudder, position_deg: 2, time_s: 0.5}",
    "actuator": "{type: actuator, surface: elevator, lag_radps: 5, rate_limit_dps: 10}",
    "aero_scale": "{type: aero_scale, term: Cmq, scale: 0.5}",
    "cg": "{type: cg, xcg_mac: 0.30}",
    "mass": "{type: mass, delta_kg: 1000}",
    "wind": "{type: wind, north_mps: 10, east_mps: 5}",
    "wind_later": "{type: wind, north_mps: 10, down_mps: 3, time_s: 0.5}",
    "gust_over": "{type: gust, magnitude_mps: 5, direction: [0, 1, 1], ramp_s: 0.2, time_s: 0.2}",
    "gust_in_progress": "{type: gust, magnitude_mps: 5, direction: [0, 1, 1], ramp_s: 0.5, "
                        "hold_s: 5, time_s: 0.5}",
    "turbulence": "{type: turbulence, severity: 4, wind_20ft_mps: 15, seed: 3}",
}
MANOEUVRE = {"aileron_deg": "{interp: step, points: [[0, 0], [0.3, 1]]}",
             "elevator_deg": "{interp: step, points: [[0, 0], [0.2, 0.5]]}"}


def test_a_nominal_run_after_a_faulted_run_is_nominal(tmp_path):
    """Each run loads its own simulation by default: bit-identical."""
    nominal = scenario(tmp_path, duration=1.5, surfaces=MANOEUVRE, name="n.yaml")
    before = run_scenario(nominal)
    faulted = run_scenario(scenario(tmp_path, duration=1.5, surfaces=MANOEUVRE,
                                    faults=list(FAULTS.values())[:9]))
    after = run_scenario(nominal)
    assert not np.array_equal(faulted.data, before.data)
    assert np.array_equal(after.data, before.data)


@pytest.mark.parametrize("fault", list(FAULTS), ids=list(FAULTS))
def test_faults_are_restored_on_a_shared_simulation(tmp_path, fault):
    """run_scenario(sim=...) restores every property a fault wrote: a nominal run on
    the same simulation afterwards gives the nominal result (to 1e-6; reusing a
    simulation leaves ~1e-11 of JSBSim initial-condition rounding, see
    nfc.campaign.runner.run_scenario) and the fault properties are back at their values."""
    sim = Simulation("f16_tp1538")
    nominal = scenario(tmp_path, duration=1.5, surfaces=MANOEUVRE, name="n.yaml")
    faulted = scenario(tmp_path, duration=1.5, surfaces=MANOEUVRE, faults=[FAULTS[fault]])
    before = run_scenario(nominal, sim=sim)
    props = [p for f in faulted.faults for p, _ in f.writes(sim.profile, lambda s: 0.0)]
    props += ["atmosphere/total-wind-north-fps", "atmosphere/total-wind-east-fps",
              "atmosphere/total-wind-down-fps"]
    saved = {p: sim.fdm[p] for p in props}
    r = run_scenario(faulted, sim=sim)
    assert r.complete
    assert not np.allclose(r.data, before.data, atol=1e-6, equal_nan=True)
    after = run_scenario(nominal, sim=sim)
    assert sim.wind_ned_mps == (0.0, 0.0, 0.0)
    assert_allclose(after.data, before.data, atol=1e-6, rtol=0,
                    err_msg=f"nominal run after a '{fault}' fault differs")
    for p, v in saved.items():
        assert sim.fdm[p] == pytest.approx(v, abs=1e-9), p


def test_faults_are_restored_when_the_run_fails(tmp_path):
    """A fault that makes the trim impossible (100 t of payload) raises TrimError;
    the simulation is still handed back nominal."""
    from nfc.errors import TrimError

    sim = Simulation("f16_tp1538")
    nominal = scenario(tmp_path, duration=0.5, name="n.yaml")
    before = run_scenario(nominal, sim=sim)
    mass0 = sim.fdm["inertia/pointmass-weight-lbs[0]"]
    with pytest.raises(TrimError):
        run_scenario(scenario(tmp_path, duration=0.5, faults=["{type: mass, delta_kg: 100000}"]),
                     sim=sim)
    assert sim.fdm["inertia/pointmass-weight-lbs[0]"] == mass0
    after = run_scenario(nominal, sim=sim)
    assert_allclose(after.data, before.data, atol=1e-6, rtol=0)


def test_a_fault_between_frames_acts_from_the_next_frame(tmp_path):
    """Faults after t = 0 are applied at the first frame at or after their time."""
    r = run_scenario(scenario(tmp_path, duration=1.5, surfaces={
        "aileron_deg": "{interp: linear, points: [[0, 0], [1.5, 3]]}"},
        faults=["{type: stuck, surface: aileron, time_s: 1.005}"]))
    t, a = column(r, "time_s"), column(r, "aileron_deg")
    k = int(np.argmax(t >= 1.005 - 1e-9))
    assert t[k] == pytest.approx(1.01)
    assert a[k] > a[k - 1] + 0.01  # still moving up to that frame
    assert_allclose(a[k:], a[k], rtol=0, atol=0)


# --------------------------------------------------------------------------
# Refusals


@pytest.mark.parametrize("spec, hook", [
    ("{type: effectiveness, surface: elevator, scale: 0.5}", "effectiveness"),
    ("{type: mixing, delta_b: [[0, 0, 0], [0, 0, 0], [0, 0, 0]]}", "effectiveness"),
    ("{type: aero_scale, term: Cmq, scale: 0.5}", "aero_scale"),
    ("{type: cg, xcg_mac: 0.3}", "xcg_mac"),
    ("{type: mass, delta_kg: 100}", "payload_lbs"),
    ("{type: actuator, surface: elevator, lag_radps: 5}", "lag_radps"),
    ("{type: actuator, surface: rudder, rate_limit_dps: 5}", "rate_limit_dps"),
])
def test_fault_without_a_hook_is_refused_before_anything_runs(tmp_path, monkeypatch, spec, hook):
    sc = scenario(tmp_path, aircraft="c172x", vt=50, faults=[spec])

    def no_trim(*args, **kwargs):
        raise AssertionError("trim ran before the fault was refused")

    monkeypatch.setattr(nfc.campaign.runner, "trim", no_trim)
    with pytest.raises(ConfigError) as info:
        run_scenario(sc)
    message = str(info.value)
    assert "c172x" in message and hook in message
    assert f"{sc.source}:" in message  # the fault's file:line
    assert "\n" not in message
    with pytest.raises(ConfigError, match=hook):
        check(sc.faults, load_profile("c172x"))


def test_c172x_cannot_hold_a_surface_at_a_position(tmp_path, monkeypatch):
    sc = scenario(tmp_path, aircraft="c172x", vt=50, faults=[
        "{type: stuck, surface: elevator, position_deg: 3}"])
    monkeypatch.setattr(nfc.campaign.runner, "trim", lambda *a, **k: pytest.fail("trim ran"))
    with pytest.raises(ConfigError, match="position_deg"):
        run_scenario(sc)


def test_vertical_wind_at_t0_is_refused(tmp_path):
    sc = scenario(tmp_path, faults=["{type: wind, north_mps: 3, down_mps: 2}"])
    with pytest.raises(ConfigError) as info:
        run_scenario(sc)
    message = str(info.value)
    assert "vertical wind" in message
    assert f"{sc.source}:" in message


def test_faults_on_the_linear_model_are_refused(tmp_path):
    sc = scenario(tmp_path, faults=["{type: cg, xcg_mac: 0.3}"])
    with pytest.raises(ScenarioError) as info:
        run_scenario(sc, linear=True)
    assert "linear" in str(info.value)
    assert str(info.value).startswith(f"{sc.source}:")
    assert run_scenario(scenario(tmp_path, name="lin.yaml", duration=0.5), linear=True).complete


INVALID_FAULTS = [
    ("unknown_key", "{type: stuck, surface: aileron, colour: red}", "colour"),
    ("unknown_surface", "{type: stuck, surface: flaperon}", "flaperon"),
    ("negative_lag", "{type: actuator, surface: elevator, lag_radps: -5}", "lag_radps"),
    ("zero_rate_limit", "{type: actuator, surface: elevator, rate_limit_dps: 0}", "rate_limit_dps"),
    ("actuator_without_change", "{type: actuator, surface: elevator}", "lag_radps"),
    ("severity_9", "{type: turbulence, severity: 9, wind_20ft_mps: 10}", "severity"),
    ("severity_not_integer", "{type: turbulence, severity: 2.5, wind_20ft_mps: 10}", "severity"),
    ("missing_scale", "{type: effectiveness, surface: elevator}", "scale"),
    ("negative_scale", "{type: effectiveness, surface: elevator, scale: -0.5}", "scale"),
    ("unknown_type", "{type: explosion}", "explosion"),
    ("negative_time", "{type: cg, xcg_mac: 0.3, time_s: -1}", "time_s"),
    ("xcg_out_of_range", "{type: cg, xcg_mac: 1.5}", "xcg_mac"),
    ("zero_gust_direction", "{type: gust, magnitude_mps: 3, direction: [0, 0, 0]}", "direction"),
    ("delta_b_not_3x3", "{type: mixing, delta_b: [[0, 0], [0, 0]]}", "delta_b"),
    ("seed_not_integer", "{type: turbulence, severity: 2, wind_20ft_mps: 10, seed: 1.5}", "seed"),
]


@pytest.mark.parametrize("spec, key", [c[1:] for c in INVALID_FAULTS],
                         ids=[c[0] for c in INVALID_FAULTS])
def test_invalid_fault_spec_is_located(tmp_path, spec, key):
    text = SCENARIO.format(aircraft="f16_tp1538", vt=VT, duration=1.0)
    text += "faults:\n  - {type: cg, xcg_mac: 0.32}\n" + f"  - {spec}\n"
    line = len(text.splitlines())
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    message = str(info.value)
    assert message.startswith(f"{path}:{line}:"), message
    assert key in message
    assert "\n" not in message


def test_scenario_faults_parse_into_fault_objects(tmp_path):
    text = textwrap.dedent(f"""\
        name: parsed
        aircraft: f16_tp1538
        initial: {{vt_mps: {VT}, alt_m: 1000}}
        duration_s: 1
        faults:
          - {{type: wind, east_mps: 4, time_s: 0.5}}
          - {{type: gust, magnitude_mps: 3, direction: [1, 0, 0]}}
          - {{type: turbulence, severity: 3, wind_20ft_mps: 10}}
        """)
    path = tmp_path / "ok.yaml"
    path.write_text(text)
    faults = load_scenario(path).faults
    assert faults[0] == WindFault(time_s=0.5, east_mps=4.0)
    assert faults[0].wind_mps == (0.0, 4.0, 0.0)
    assert faults[1].ramp_s == 1.0 and faults[1].hold_s == 0.0  # documented defaults
    assert faults[2].seed == 0 and faults[2].severity == 3
    assert faults[0].where.startswith(f"{path}:6")


# --------------------------------------------------------------------------
# Issue 8: names that become property paths, and values beyond the aircraft


@pytest.mark.parametrize("term", ["C mq", "../../metrics/xcg-mac", "Cmq/../../x", ""])
def test_issue8_an_aero_term_that_is_not_a_name_is_refused_when_read(tmp_path, term):
    """'C mq' aborted the process inside JSBSim (exit 134) and a path wrote an
    arbitrary property; the scenario reader refuses both, at the fault's line."""
    with pytest.raises(ScenarioError) as info:
        scenario(tmp_path, faults=[f"{{type: aero_scale, term: '{term}', scale: 1}}"])
    assert str(info.value).startswith(f"{tmp_path / 's.yaml'}:6: 'faults[0].term' must be a term")
    assert info.value.key == "faults[0].term"


def test_issue8_an_aero_term_the_profile_does_not_list_is_refused_before_anything_runs(
        tmp_path, monkeypatch):
    monkeypatch.setattr(nfc.campaign.runner, "trim", lambda *a, **k: pytest.fail("trim ran"))
    sc = scenario(tmp_path, faults=["{type: aero_scale, term: Cmx, scale: 0.5}"])
    with pytest.raises(ConfigError) as info:
        run_scenario(sc)
    assert str(info.value) == (
        f"{sc.source}:6: aircraft f16_tp1538 has no aero_scale term 'Cmx' (its profile lists: "
        "Cxq, Czq, Cmq, Cyp, Cyr, Clp, Clr, Cnp, Cnr, Clbeta, Cnbeta)")
    assert (info.value.line, info.value.key) == (6, "faults[0]")


def test_issue8_a_stuck_position_beyond_the_stops_is_refused(tmp_path, monkeypatch):
    """The F-16's aileron stops are +-20 deg (README, actuators)."""
    monkeypatch.setattr(nfc.campaign.runner, "trim", lambda *a, **k: pytest.fail("trim ran"))
    sc = scenario(tmp_path, faults=["{type: cg, xcg_mac: 0.3}",
                                    "{type: stuck, surface: aileron, position_deg: 90}"])
    with pytest.raises(ConfigError) as info:
        run_scenario(sc)
    assert str(info.value) == (f"{sc.source}:7: 'position_deg' 90 deg is beyond the aileron's "
                               "stops [-20, 20] deg")
    check(sc.faults[:1], load_profile("f16_tp1538"))
    check([sc.faults[1].model_copy(update={"position_deg": 20.0})], load_profile("f16_tp1538"))


def test_issue8_a_run_longer_than_the_frame_limit_is_refused(tmp_path):
    from nfc.campaign.runner import MAX_FRAMES, frame_times

    assert len(frame_times(3600.0, 0.01)) == MAX_FRAMES + 1
    with pytest.raises(ScenarioError, match=f"more than the limit of {MAX_FRAMES}"):
        frame_times(3600.0, 0.001)
    sim = Simulation("f16_tp1538", dt_s=0.001)
    sc = scenario(tmp_path, duration=3600.0)
    with pytest.raises(ScenarioError) as info:
        run_scenario(sc, sim=sim)
    assert str(info.value).startswith(f"{sc.source}:4: 'duration_s' 3600 s is 3600000 frames")

"""Total aerodynamic coefficients of the JSBSim model vs the independent README build-up.

For ~200 seeded random states (alpha -20..60 deg, beta +-20 deg, all three surfaces over
their full ranges, nonzero p, q, r, speeds 150..900 ft/s and altitudes 0..40 kft so that
the LEF spans 0..25 deg) the model is initialised with ``run_ic`` under the trim flag
(actuators passed through, LEF and engine at steady state); the state the model actually
uses is read back and fed to ``reference_buildup.total_coefficients``.

* ``aero/coefficient/C*-total`` (about x_cg,ref = 0.35 cbar) == README totals;
* ``forces/fb*-aero-lbs`` / (qbar S) and ``moments/*-aero-lbsft`` / (qbar S {b, cbar, b})
  == the same totals when x_cg = 0.35;
* with x_cg = 0.30 and 0.40 the moments about the CG equal the README transfer terms
  C_m += C_Z,t (x_ref - x_cg), C_n += -C_Y,t (x_ref - x_cg) cbar/b, while the
  reference-point coefficients and the forces do not change.
"""

from __future__ import annotations

import numpy as np
import pytest

import reference_buildup as ref
from f16_harness import load_fdm, read_state, set_state

N_STATES = 200
ATOL = 1e-9
COEFS = ("Cx", "Cy", "Cz", "Cl", "Cm", "Cn")


def random_commands(seed=20240611, n=N_STATES):
    rng = np.random.default_rng(seed)
    return dict(
        alpha=rng.uniform(-20, 60, n),
        beta=rng.uniform(-20, 20, n),
        de=rng.uniform(-25, 25, n),
        da=rng.uniform(-20, 20, n),
        dr=rng.uniform(-30, 30, n),
        p=rng.choice([-1, 1], n) * rng.uniform(0.05, 1.5, n),
        q=rng.choice([-1, 1], n) * rng.uniform(0.05, 1.0, n),
        r=rng.choice([-1, 1], n) * rng.uniform(0.05, 1.0, n),
        vt=rng.uniform(150, 900, n),
        h=rng.choice([0.0, 5000.0, 15000.0, 25000.0, 40000.0], n),
        phi=rng.uniform(-60, 60, n),
        theta=rng.uniform(-30, 30, n),
        throttle=rng.uniform(0, 1, n),
    )


def run_states(fdm, xcg):
    cmds = random_commands()
    rows = []
    for k in range(N_STATES):
        kw = {key: float(v[k]) for key, v in cmds.items()}
        set_state(fdm, xcg=xcg, **kw)
        st = read_state(fdm)
        st.update(
            {c: float(fdm[f"aero/coefficient/{c}-total"]) for c in COEFS},
            fx=fdm["forces/fbx-aero-lbs"], fy=fdm["forces/fby-aero-lbs"], fz=fdm["forces/fbz-aero-lbs"],
            ml=fdm["moments/l-aero-lbsft"], mm=fdm["moments/m-aero-lbsft"], mn=fdm["moments/n-aero-lbsft"],
            dh_eff=fdm["fcs/elevator-eff-deg"], da_eff=fdm["fcs/aileron-eff-deg"], dr_eff=fdm["fcs/rudder-eff-deg"],
            xcg=fdm["metrics/xcg-mac"],
        )
        rows.append(st)
    return {key: np.array([row[key] for row in rows]) for key in rows[0]}


def run_transient_states(fdm, xcg, seed=4711, n=N_STATES):
    """States the trim flag cannot produce: LEF away from its schedule (e.g. alpha > 45 with the
    LEF < 25 deg, as after a fast pitch-up).  A trimmed run_ic at a random alpha_0 in -20..25
    sets the LEF anywhere in 0..25; an un-trimmed run_ic at the target state then leaves the
    LEF (and the surfaces) where they were.  alpha here spans -20..90."""
    rng = np.random.default_rng(seed)
    rows = []
    for k in range(n):
        vt = float(rng.uniform(150, 900))
        h = float(rng.choice([0.0, 10000.0, 30000.0]))
        alpha = float(rng.uniform(35, 90)) if k % 2 == 0 else float(rng.uniform(-20, 60))
        set_state(fdm, alpha=float(rng.uniform(-20, 25)), vt=vt, h=h, xcg=xcg,
                  de=float(rng.uniform(-25, 25)), da=float(rng.uniform(-20, 20)), dr=float(rng.uniform(-30, 30)))
        set_state(
            fdm, trim=False, xcg=xcg, alpha=alpha, beta=float(rng.uniform(-20, 20)), vt=vt, h=h,
            p=float(rng.uniform(-1.5, 1.5)), q=float(rng.uniform(-1, 1)), r=float(rng.uniform(-1, 1)),
            de=float(rng.uniform(-25, 25)), da=float(rng.uniform(-20, 20)), dr=float(rng.uniform(-30, 30)),
        )
        st = read_state(fdm)
        st.update(
            {c: float(fdm[f"aero/coefficient/{c}-total"]) for c in COEFS},
            fx=fdm["forces/fbx-aero-lbs"], fy=fdm["forces/fby-aero-lbs"], fz=fdm["forces/fbz-aero-lbs"],
            ml=fdm["moments/l-aero-lbsft"], mm=fdm["moments/m-aero-lbsft"], mn=fdm["moments/n-aero-lbsft"],
            xcg=fdm["metrics/xcg-mac"],
        )
        rows.append(st)
    return {key: np.array([row[key] for row in rows]) for key in rows[0]}


def reference(s, x_cg=ref.X_CG_REF):
    return ref.total_coefficients(
        s["alpha"], s["beta"], s["dh"], s["da"], s["dr"], s["lef"], s["p"], s["q"], s["r"], s["vt"], x_cg=x_cg
    )


def model_coefficients_about_cg(s):
    """JSBSim forces/moments (about the CG) made non-dimensional."""
    qs = s["qbar"] * ref.S_FT2
    return dict(
        Cx=s["fx"] / qs, Cy=s["fy"] / qs, Cz=s["fz"] / qs,
        Cl=s["ml"] / (qs * ref.B_FT), Cm=s["mm"] / (qs * ref.CBAR_FT), Cn=s["mn"] / (qs * ref.B_FT),
    )


def describe(s, k):
    keys = ("alpha", "beta", "dh", "da", "dr", "lef", "p", "q", "r", "vt", "h", "xcg")
    return ", ".join(f"{key}={s[key][k]:.6g}" for key in keys)


def assert_coef(got, exp, s, label):
    bad = np.flatnonzero(~np.isclose(got, exp, rtol=0, atol=ATOL))
    if bad.size:
        lines = [f"  [{describe(s, k)}] expected {exp[k]:.12g} got {got[k]:.12g} (diff {got[k] - exp[k]:.3g})" for k in bad[:6]]
        pytest.fail(f"{label}: {bad.size}/{got.size} states differ (atol {ATOL}):\n" + "\n".join(lines))
    np.testing.assert_allclose(got, exp, rtol=0, atol=ATOL, err_msg=label)


@pytest.fixture(scope="module")
def fdm():
    return load_fdm()


@pytest.fixture(scope="module")
def states(fdm):
    return {xcg: run_states(fdm, xcg) for xcg in (0.35, 0.30, 0.40)}


@pytest.fixture(scope="module")
def transient_states(fdm):
    return {xcg: run_transient_states(fdm, xcg) for xcg in (0.35, 0.40)}


def test_state_coverage(states):
    """The sample really exercises the ranges (LEF at 0, between, and at 25; surfaces full range)."""
    s = states[0.35]
    lef = s["lef"]
    assert np.sum(lef <= 1e-12) >= 10
    assert np.sum(lef >= 25 - 1e-12) >= 10
    assert np.sum((lef > 0.5) & (lef < 24.5)) >= 30
    assert s["alpha"].min() < -15 and s["alpha"].max() > 55
    assert np.sum(s["alpha"] > 45) >= 20  # alpha_l = min(alpha, 45) branch
    assert s["dh"].min() < -20 and s["dh"].max() > 20
    assert s["da"].min() < -15 and s["da"].max() > 15
    assert s["dr"].min() < -25 and s["dr"].max() > 25
    for k in ("p", "q", "r"):
        assert np.all(np.abs(s[k]) > 0.04)


def test_state_read_back_matches_commands(states):
    """With the trim flag the surfaces sit at their commands and the effective deflections equal them."""
    s = states[0.35]
    cmds = random_commands()
    np.testing.assert_allclose(s["dh"], np.clip(cmds["de"], -25, 25), atol=1e-12)
    np.testing.assert_allclose(s["da"], np.clip(cmds["da"], -20, 20), atol=1e-12)
    np.testing.assert_allclose(s["dr"], np.clip(cmds["dr"], -30, 30), atol=1e-12)
    np.testing.assert_allclose(s["dh_eff"], s["dh"], atol=1e-12)
    np.testing.assert_allclose(s["da_eff"], s["da"], atol=1e-12)
    np.testing.assert_allclose(s["dr_eff"], s["dr"], atol=1e-12)
    np.testing.assert_allclose(s["alpha"], cmds["alpha"], atol=1e-9)
    np.testing.assert_allclose(s["beta"], cmds["beta"], atol=1e-9)
    np.testing.assert_allclose(s["vt"], cmds["vt"], rtol=1e-12)
    np.testing.assert_allclose(s["lef"], ref.lef_steady_state(s["alpha"], s["qbar"], s["ps"]), atol=1e-9)


@pytest.mark.parametrize("coef", COEFS)
def test_total_coefficient_matches_readme(states, coef):
    s = states[0.35]
    exp = reference(s).as_dict()[coef]
    assert_coef(s[coef], exp, s, f"aero/coefficient/{coef}-total")


@pytest.mark.parametrize("coef", COEFS)
def test_forces_and_moments_match_coefficients_at_reference_cg(states, coef):
    s = states[0.35]
    exp = reference(s).as_dict()[coef]
    assert_coef(model_coefficients_about_cg(s)[coef], exp, s, f"JSBSim force/moment -> {coef} at x_cg=0.35")


@pytest.mark.parametrize("xcg", [0.30, 0.40])
@pytest.mark.parametrize("coef", COEFS)
def test_reference_point_coefficients_independent_of_cg(states, xcg, coef):
    s = states[xcg]
    assert np.all(s["xcg"] == xcg)
    exp = reference(s, x_cg=ref.X_CG_REF).as_dict()[coef]
    assert_coef(s[coef], exp, s, f"aero/coefficient/{coef}-total at x_cg={xcg}")


@pytest.mark.parametrize("xcg", [0.30, 0.40])
@pytest.mark.parametrize("coef", COEFS)
def test_moments_about_cg_include_transfer_terms(states, xcg, coef):
    s = states[xcg]
    about_ref = reference(s, x_cg=ref.X_CG_REF)
    exp_formula = reference(s, x_cg=xcg).as_dict()[coef]        # README C_m,t / C_n,t with x_cg
    exp_transfer = ref.transfer_to_cg(about_ref, xcg)[coef]     # reference totals + transfer terms
    np.testing.assert_allclose(exp_formula, exp_transfer, rtol=0, atol=1e-12)
    got = model_coefficients_about_cg(s)[coef]
    assert_coef(got, exp_formula, s, f"JSBSim force/moment -> {coef} about CG at x_cg={xcg}")
    if coef in ("Cm", "Cn"):
        # the transfer is not trivially zero in this sample
        assert np.max(np.abs(exp_formula - about_ref.as_dict()[coef])) > 1e-3


def test_transient_state_coverage(transient_states):
    s = transient_states[0.35]
    high = s["alpha"] > 45
    assert np.sum(high & (s["lef"] < 20)) >= 30   # alpha_l = 45 branch with d_lef != 0
    assert np.sum(high & (s["lef"] < 5)) >= 10
    assert s["alpha"].max() > 85


@pytest.mark.parametrize("coef", COEFS)
def test_total_coefficient_matches_readme_off_schedule_lef(transient_states, coef):
    s = transient_states[0.35]
    exp = reference(s).as_dict()[coef]
    assert_coef(s[coef], exp, s, f"aero/coefficient/{coef}-total (LEF off schedule)")
    assert_coef(model_coefficients_about_cg(s)[coef], exp, s, f"JSBSim force/moment -> {coef} (LEF off schedule)")


@pytest.mark.parametrize("coef", COEFS)
def test_moments_about_cg_off_schedule_lef(transient_states, coef):
    s = transient_states[0.40]
    assert_coef(s[coef], reference(s).as_dict()[coef], s, f"aero/coefficient/{coef}-total at x_cg=0.40")
    exp = reference(s, x_cg=0.40).as_dict()[coef]
    assert_coef(model_coefficients_about_cg(s)[coef], exp, s, f"JSBSim force/moment -> {coef} about CG at x_cg=0.40")


def test_readme_trim_points_sanity(fdm):
    """Seed-paper trim (h = 1000 m, V = 152.4 m/s, alpha = 2.37, dh = -0.5803): C_m,t ~ 0 and
    lift ~ weight.  A loose physical sanity check of the whole build-up, not a table check."""
    h_ft = 1000 / 0.3048
    vt = 152.4 / 0.3048
    set_state(fdm, alpha=2.37, beta=0, vt=vt, h=h_ft, theta=2.37, de=-0.5803, throttle=0.3)
    s = read_state(fdm)
    c = ref.total_coefficients(s["alpha"], s["beta"], s["dh"], 0, 0, s["lef"], 0, 0, 0, s["vt"])
    assert abs(float(c.Cm)) < 5e-3
    a = np.radians(s["alpha"])
    lift = -(float(c.Cz) * np.cos(a) - float(c.Cx) * np.sin(a)) * s["qbar"] * ref.S_FT2
    assert lift == pytest.approx(ref.WEIGHT_LBF, rel=0.1)

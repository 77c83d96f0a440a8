"""The JSBSim table properties ``aero/tp1538/*`` against the raw ``.dat`` tables.

Checks (README "Breakpoints", "Tables"; table layout ``[k_dh][j_beta][i_alpha]`` at flat
index ``i + n_alpha*(j + n_beta*k)``; all tables clamp at their edges):

* every grid point of ALPHA1 x BETA1 x DH1 (which contains ALPHA2 and DH2) reproduces
  the ``.dat`` value exactly, for every table;
* the two corner points the README singles out;
* values between grid points equal multilinear interpolation (scipy
  RegularGridInterpolator, and a hand-written bilinear/trilinear formula at cell centres);
* lookups outside the grid clamp at the edges (alpha = 95 / -25, beta = +-35).
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

import reference_buildup as ref
from f16_harness import load_fdm, read_state, set_state

# JSBSim property (under aero/tp1538/) -> (reference symbol, lookup kind)
#   "abd": (alpha, beta, dh); "ab": (alpha, beta); "lb": (alpha_l, beta);
#   "a": alpha; "l": alpha_l; "d": dh
TABLE_PROPS: dict[str, tuple[str, str]] = {
    "Cx": ("Cx", "abd"),
    "Cz": ("Cz", "abd"),
    "Cm": ("Cm", "abd"),
    "Cn": ("Cn", "abd"),
    "Cl": ("Cl", "abd"),
    "Cy": ("Cy", "ab"),
    "Cx-lef": ("Cx_lef", "lb"),
    "Cz-lef": ("Cz_lef", "lb"),
    "Cm-lef": ("Cm_lef", "lb"),
    "Cy-lef": ("Cy_lef", "lb"),
    "Cn-lef": ("Cn_lef", "lb"),
    "Cl-lef": ("Cl_lef", "lb"),
    "Cy-a20": ("Cy_a20", "ab"),
    "Cn-a20": ("Cn_a20", "ab"),
    "Cl-a20": ("Cl_a20", "ab"),
    "Cy-a20-lef": ("Cy_a20_lef", "lb"),
    "Cn-a20-lef": ("Cn_a20_lef", "lb"),
    "Cl-a20-lef": ("Cl_a20_lef", "lb"),
    "Cy-r30": ("Cy_r30", "ab"),
    "Cn-r30": ("Cn_r30", "ab"),
    "Cl-r30": ("Cl_r30", "ab"),
    "Cxq": ("Cxq", "a"),
    "Czq": ("Czq", "a"),
    "Cmq": ("Cmq", "a"),
    "Cyp": ("Cyp", "a"),
    "Cyr": ("Cyr", "a"),
    "Clp": ("Clp", "a"),
    "Clr": ("Clr", "a"),
    "Cnp": ("Cnp", "a"),
    "Cnr": ("Cnr", "a"),
    "dCxq-lef": ("dCxq_lef", "l"),
    "dCzq-lef": ("dCzq_lef", "l"),
    "dCmq-lef": ("dCmq_lef", "l"),
    "dCyp-lef": ("dCyp_lef", "l"),
    "dCyr-lef": ("dCyr_lef", "l"),
    "dClp-lef": ("dClp_lef", "l"),
    "dClr-lef": ("dClr_lef", "l"),
    "dCnp-lef": ("dCnp_lef", "l"),
    "dCnr-lef": ("dCnr_lef", "l"),
    "dCnbeta": ("dCnbeta", "a"),
    "dClbeta": ("dClbeta", "a"),
    "dCm": ("dCm", "a"),
    "eta-dh": ("eta_dh", "d"),
}
PROPS = list(TABLE_PROPS)
ATOL = 1e-10  # alpha read back from the IC is exact to ~1e-12 deg; slopes reach ~5 per deg

A1, A2, B1, D1, D2 = (ref.breakpoints(n) for n in ("ALPHA1", "ALPHA2", "BETA1", "DH1", "DH2"))


def sample(fdm, alpha, beta, dh, vt=400.0, h=10000.0):
    """run_ic at (alpha, beta, dh) and return (model state, {prop: value})."""
    set_state(fdm, alpha=alpha, beta=beta, de=dh, vt=vt, h=h, throttle=0.5)
    st = read_state(fdm)
    vals = {name: float(fdm["aero/tp1538/" + name]) for name in PROPS}
    return st, vals


def reference_value(name, alpha, beta, dh):
    """Reference interpolation (clamped multilinear) of the table behind property ``name``."""
    sym, kind = TABLE_PROPS[name]
    al = np.minimum(alpha, 45.0)
    args = {"abd": (alpha, beta, dh), "ab": (alpha, beta), "lb": (al, beta), "a": (alpha,), "l": (al,), "d": (dh,)}[kind]
    return ref.T(sym, *args)


def grid_value(name, i_a1, j_b, k_d1):
    """Exact ``.dat`` entry of property ``name`` at ALPHA1[i_a1], BETA1[j_b], DH1[k_d1].

    DH2 tables are only asked at DH1 points that belong to DH2; LEF tables at alpha > 45
    are asked at alpha_l = 45 (the last ALPHA2 point).
    """
    sym, kind = TABLE_PROPS[name]
    raw = ref.raw_table(sym)
    alpha, dh = A1[i_a1], D1[k_d1]
    i_l = int(np.flatnonzero(A2 == min(alpha, 45.0))[0])
    if kind == "abd":
        axis = ref.TABLE_FILES[sym][1][2]
        k = int(np.flatnonzero((D1 if axis == "DH1" else D2) == dh)[0])
        return raw[i_a1, j_b, k]
    return {
        "ab": lambda: raw[i_a1, j_b],
        "lb": lambda: raw[i_l, j_b],
        "a": lambda: raw[i_a1],
        "l": lambda: raw[i_l],
        "d": lambda: raw[k_d1],
    }[kind]()


@pytest.fixture(scope="module")
def fdm():
    return load_fdm()


@pytest.fixture(scope="module")
def grid_sweep(fdm):
    """All ALPHA1 x BETA1 x DH1 grid points (1900 run_ic's, ~0.1 s)."""
    pts, states, values = [], [], []
    for (i, a), (j, b), (k, d) in itertools.product(enumerate(A1), enumerate(B1), enumerate(D1)):
        st, vals = sample(fdm, a, b, d)
        pts.append((i, j, k))
        states.append(st)
        values.append(vals)
    return pts, states, values


# ----------------------------------------------------------------------------- data files


def test_breakpoints_match_readme():
    assert len(A1) == 20 and A1[0] == -20 and A1[-1] == 90
    np.testing.assert_array_equal(A1[:17], np.arange(-20, 61, 5))
    np.testing.assert_array_equal(A1[17:], [70, 80, 90])
    np.testing.assert_array_equal(A2, np.arange(-20, 46, 5))
    assert len(B1) == 19 and B1[0] == -30 and B1[-1] == 30
    np.testing.assert_array_equal(D1, [-25, -10, 0, 10, 25])
    np.testing.assert_array_equal(D2, [-25, 0, 25])


def test_readme_corner_points_in_data_files():
    """README: Cz(-10, -8, -25) = 0.8888 and Cl(-20, -30, -25) = -0.0045 in these files."""
    iz = (int(np.flatnonzero(A1 == -10)[0]), int(np.flatnonzero(B1 == -8)[0]), 0)
    assert ref.raw_table("Cz")[iz] == pytest.approx(0.8888, abs=1e-12)
    # flat index i + n_alpha*(j + n_beta*k), read straight from the file
    flat = ref.read_dat(ref.TABLE_FILES["Cz"][0])
    assert flat[iz[0] + len(A1) * (iz[1] + len(B1) * iz[2])] == pytest.approx(0.8888, abs=1e-12)
    assert ref.raw_table("Cl")[0, 0, 0] == pytest.approx(-0.0045, abs=1e-12)


@pytest.mark.parametrize(
    "alpha,beta,dh,name,expected",
    [(-10.0, -8.0, -25.0, "Cz", 0.8888), (-20.0, -30.0, -25.0, "Cl", -0.0045)],
)
def test_readme_corner_points_in_model(fdm, alpha, beta, dh, name, expected):
    st, vals = sample(fdm, alpha, beta, dh)
    assert st["dh"] == pytest.approx(dh, abs=1e-12)
    assert vals[name] == pytest.approx(expected, abs=1e-10), (st, vals[name])


# ----------------------------------------------------------------------------- grid points


def test_grid_sweep_states(grid_sweep):
    """The run_ic states really are at the grid points (so the table checks are meaningful)."""
    pts, states, _ = grid_sweep
    got = np.array([[s["alpha"], s["beta"], s["dh"]] for s in states])
    exp = np.array([[A1[i], B1[j], D1[k]] for i, j, k in pts])
    np.testing.assert_allclose(got, exp, atol=1e-9)


@pytest.mark.parametrize("name", PROPS)
def test_table_equals_dat_at_grid_points(grid_sweep, name):
    pts, states, values = grid_sweep
    sym, kind = TABLE_PROPS[name]
    sel = range(len(pts))
    if kind == "abd" and ref.TABLE_FILES[sym][1][2] == "DH2":
        sel = [n for n in sel if D1[pts[n][2]] in D2]
    got = np.array([values[n][name] for n in sel])
    exp = np.array([grid_value(name, *pts[n]) for n in sel])
    bad = np.flatnonzero(~np.isclose(got, exp, rtol=0, atol=ATOL))
    msg = "; ".join(
        f"(alpha={A1[pts[sel[b]][0]]}, beta={B1[pts[sel[b]][1]]}, dh={D1[pts[sel[b]][2]]}): "
        f"expected {exp[b]!r}, got {got[b]!r}"
        for b in bad[:8]
    )
    assert bad.size == 0, f"aero/tp1538/{name}: {bad.size} of {len(got)} grid points differ: {msg}"


# ----------------------------------------------------------------------------- interpolation


@pytest.fixture(scope="module")
def random_sweep(fdm):
    rng = np.random.default_rng(1538)
    n = 300
    alpha = rng.uniform(-20, 90, n)
    beta = rng.uniform(-30, 30, n)
    dh = rng.uniform(-25, 25, n)
    states, values = [], []
    for a, b, d in zip(alpha, beta, dh):
        st, vals = sample(fdm, a, b, d)
        states.append(st)
        values.append(vals)
    return states, values


@pytest.mark.parametrize("name", PROPS)
def test_table_interpolates_multilinearly(random_sweep, name):
    states, values = random_sweep
    a = np.array([s["alpha"] for s in states])
    b = np.array([s["beta"] for s in states])
    d = np.array([s["dh"] for s in states])
    got = np.array([v[name] for v in values])
    exp = reference_value(name, a, b, d)
    np.testing.assert_allclose(got, exp, rtol=0, atol=1e-10, err_msg=f"aero/tp1538/{name}")


def _hand_multilinear(axes, values, point):
    """Textbook multilinear interpolation (no scipy) at a point inside the grid."""
    idx, wts = [], []
    for ax, x in zip(axes, point):
        i = int(np.clip(np.searchsorted(ax, x, side="right") - 1, 0, len(ax) - 2))
        idx.append(i)
        wts.append((x - ax[i]) / (ax[i + 1] - ax[i]))
    total = 0.0
    for corner in itertools.product((0, 1), repeat=len(axes)):
        w = np.prod([wt if c else 1.0 - wt for wt, c in zip(wts, corner)])
        total += w * values[tuple(i + c for i, c in zip(idx, corner))]
    return total


@pytest.mark.parametrize("name", ["Cx", "Cz", "Cm", "Cn", "Cl", "Cy", "Cm-lef", "Cl-a20-lef", "Cn-r30", "Cmq", "dCnr-lef", "eta-dh"])
def test_cell_centres_are_corner_averages(fdm, name):
    """At cell centres (alpha, beta midpoints; dh midpoint of a DH1 cell) vs hand-written interpolation."""
    rng = np.random.default_rng(42)
    sym, kind = TABLE_PROPS[name]
    axes_names = ref.TABLE_FILES[sym][1]
    axes = [ref.breakpoints(n) for n in axes_names]
    raw = ref.raw_table(sym)
    for _ in range(25):
        ia = rng.integers(0, len(A1) - 1)
        ib = rng.integers(0, len(B1) - 1)
        idh = rng.integers(0, len(D1) - 1)
        alpha = 0.5 * (A1[ia] + A1[ia + 1])
        beta = 0.5 * (B1[ib] + B1[ib + 1])
        dh = 0.5 * (D1[idh] + D1[idh + 1])
        st, vals = sample(fdm, alpha, beta, dh)
        coords = {"abd": (st["alpha"], st["beta"], st["dh"]), "ab": (st["alpha"], st["beta"]),
                  "lb": (min(st["alpha"], 45.0), st["beta"]), "a": (st["alpha"],),
                  "l": (min(st["alpha"], 45.0),), "d": (st["dh"],)}[kind]
        coords = tuple(np.clip(c, ax[0], ax[-1]) for c, ax in zip(coords, axes))
        exp = _hand_multilinear(axes, raw, coords)
        assert vals[name] == pytest.approx(exp, abs=1e-10), (name, alpha, beta, dh)


# ----------------------------------------------------------------------------- clamping


@pytest.mark.parametrize("alpha,beta", [(95.0, 35.0), (95.0, -35.0), (-25.0, 35.0), (-25.0, -35.0), (95.0, 0.0), (0.0, 35.0)])
@pytest.mark.parametrize("dh", [-25.0, -17.0, 0.0, 6.0, 25.0])
def test_tables_clamp_outside_grid(fdm, alpha, beta, dh):
    st, vals = sample(fdm, alpha, beta, dh)
    assert st["alpha"] == pytest.approx(alpha, abs=1e-9)
    assert st["beta"] == pytest.approx(beta, abs=1e-9)
    a_edge = float(np.clip(alpha, A1[0], A1[-1]))
    b_edge = float(np.clip(beta, B1[0], B1[-1]))
    for name in PROPS:
        # expected: the table evaluated ON the edge (reference clips too, so also check by hand
        # against the edge value at the grid corner when dh is on a breakpoint)
        exp = reference_value(name, a_edge, b_edge, st["dh"])
        assert vals[name] == pytest.approx(exp, abs=1e-10), (name, st)
        sym, kind = TABLE_PROPS[name]
        if kind in ("abd",) and st["dh"] in ref.breakpoints(ref.TABLE_FILES[sym][1][2]):
            k = int(np.flatnonzero(ref.breakpoints(ref.TABLE_FILES[sym][1][2]) == st["dh"])[0])
            i = int(np.flatnonzero(A1 == a_edge)[0])
            j = int(np.flatnonzero(B1 == b_edge)[0])
            assert vals[name] == pytest.approx(ref.raw_table(sym)[i, j, k], abs=1e-10), (name, st)

"""Tests of nfc.control.rbf: Gaussian RBF networks learning on-line (no JSBSim).

Every expectation is computed here independently of the package from the
paper's equations (Li, Sundararajan & Saratchandran):

* Eq. (10): g(zeta) = sum_k w_k exp(-||zeta - mu_k||^2 / sigma_k^2);
* Eq. (33): alpha = d g / d chi, chi = [w_1, mu_1, sigma_1, ..., w_h, mu_h, sigma_h],
  checked against central finite differences;
* Eq. (28), (30)-(32): chi(n+1) = chi(n) - eta alpha(n) s;
* Eq. (34): dead zone ||e|| >= e0 and bound ||W|| <= sqrt(h) N;
* section 2.7: the MRAN growth criteria (a)-(c) and the new unit's parameters.
"""
from __future__ import annotations

import math
from collections import deque

import numpy as np
import pytest
from numpy.testing import assert_allclose

from nfc.errors import HyperParameterError
from nfc.control.rbf import (FixedRBFN, GrowingRBFN, network_output, pack_parameters,
                             parameter_gradient)

# --------------------------------------------------------------------------
# Independent reference implementations


def ref_output(zeta, centers, widths, weights):
    """Eq. (10), one unit at a time."""
    zeta = np.asarray(zeta, float)
    g = np.zeros(weights.shape[1])
    for k in range(len(widths)):
        dist2 = sum((zeta[i] - centers[k, i]) ** 2 for i in range(len(zeta)))
        g += weights[k] * math.exp(-dist2 / widths[k] ** 2)
    return g


def unpack(chi, d, p):
    """chi = [w_1 (p), mu_1 (d), sigma_1, ...] -> centers (h, d), widths (h,), weights (h, p)."""
    m = p + d + 1
    assert len(chi) % m == 0
    blocks = np.asarray(chi, float).reshape(-1, m)
    return blocks[:, p:p + d].copy(), blocks[:, p + d].copy(), blocks[:, :p].copy()


def pack(centers, widths, weights):
    return np.concatenate([np.concatenate([weights[k], centers[k], [widths[k]]])
                           for k in range(len(widths))])


def fd_gradient(zeta, centers, widths, weights, step=1e-6):
    """d g / d chi by central differences of Eq. (10); shape (len(chi), p)."""
    d, p = centers.shape[1], weights.shape[1]
    chi = pack(centers, widths, weights)
    grad = np.zeros((len(chi), p))
    for i in range(len(chi)):
        plus, minus = chi.copy(), chi.copy()
        plus[i] += step
        minus[i] -= step
        grad[i] = (ref_output(zeta, *unpack(plus, d, p)) -
                   ref_output(zeta, *unpack(minus, d, p))) / (2 * step)
    return grad


def ref_gradient(zeta, centers, widths, weights):
    """Eq. (33) written out (validated against fd_gradient below)."""
    zeta = np.asarray(zeta, float)
    p = weights.shape[1]
    rows = []
    for k in range(len(widths)):
        diff = zeta - centers[k]
        dist2 = float(diff @ diff)
        phi = math.exp(-dist2 / widths[k] ** 2)
        for j in range(p):  # d g / d w_kj = phi e_j
            row = np.zeros(p)
            row[j] = phi
            rows.append(row)
        for i in range(len(zeta)):  # d g / d mu_ki = phi 2 w_k (zeta_i - mu_ki) / sigma^2
            rows.append(phi * 2.0 * weights[k] * diff[i] / widths[k] ** 2)
        rows.append(phi * 2.0 * weights[k] * dist2 / widths[k] ** 3)
    return np.array(rows)


def random_network(rng, h, d, p):
    centers = rng.uniform(-1.0, 1.0, (h, d))
    widths = rng.uniform(0.6, 1.5, h)
    weights = rng.normal(0.0, 1.0, (h, p))
    return centers, widths, weights


def snapshot(net):
    return net.centers_.copy(), net.widths_.copy(), net.weights_.copy()


def grow_units(net, zetas, weights, err_norm=100.0):
    """Recruit one unit per zeta (the thresholds of ``net`` must allow it)."""
    for z, w in zip(zetas, weights):
        n = net.n_neurons_
        net.step(np.asarray(z, float), np.zeros(len(w)), err_norm, np.asarray(w, float))
        assert net.n_neurons_ == n + 1


def tuning_net(d, p, h, rng, *, center_gain=1.0, width_gain=1.0, learning_rate=0.05,
               dead_zone=0.0, error_threshold=10.0, weight_bound=1e6, **options):
    """A GrowingRBFN with h units grown at random inputs; a later step with
    err_norm <= error_threshold cannot grow, so it only tunes.  ``options``: the
    other hyper-parameters (weight_bound_mode)."""
    net = GrowingRBFN(learning_rate=learning_rate, center_gain=center_gain, width_gain=width_gain,
                      dead_zone=dead_zone, weight_bound=weight_bound,
                      error_threshold=error_threshold, distance_threshold=0.0, rms_threshold=0.0,
                      window=5, overlap=1.2, initial_width=0.9, min_width=1e-3,
                      max_neurons=h + 5, **options).start(d, p)
    zetas = rng.uniform(-1.0, 1.0, (h, d))
    grow_units(net, zetas, rng.normal(0.0, 1.0, (h, p)))
    return net


# --------------------------------------------------------------------------
# Pure functions


@pytest.mark.parametrize("h,d,p", [(1, 2, 1), (3, 6, 3), (7, 2, 3), (4, 6, 1)])
def test_network_output_is_eq10(h, d, p):
    rng = np.random.default_rng(100 + 10 * h + d + p)
    for _ in range(5):
        c, s, w = random_network(rng, h, d, p)
        zeta = rng.uniform(-1.5, 1.5, d)
        assert_allclose(network_output(zeta, c, s, w), ref_output(zeta, c, s, w), rtol=1e-13,
                        atol=1e-15)


def test_network_output_single_unit_analytic():
    c = np.array([[1.0, -2.0]])
    s = np.array([0.5])
    w = np.array([[3.0, -1.0]])
    zeta = np.array([1.5, -2.0])  # ||zeta - mu||^2 = 0.25, / sigma^2 = 1
    assert_allclose(network_output(zeta, c, s, w), [3.0 * math.exp(-1.0), -math.exp(-1.0)],
                    rtol=1e-14)
    assert_allclose(network_output(c[0], c, s, w), w[0], rtol=1e-14)  # phi = 1 at the centre


def test_pack_parameters_order():
    rng = np.random.default_rng(1)
    c, s, w = random_network(rng, 3, 2, 2)
    chi = pack_parameters(c, s, w)
    assert chi.shape == (3 * (2 + 2 + 1),)
    # [w_1, mu_1, sigma_1, w_2, ...]
    assert_allclose(chi[:5], [w[0, 0], w[0, 1], c[0, 0], c[0, 1], s[0]])
    c2, s2, w2 = unpack(chi, 2, 2)
    assert_allclose(c2, c)
    assert_allclose(s2, s)
    assert_allclose(w2, w)


@pytest.mark.parametrize("h", [1, 3, 7])
@pytest.mark.parametrize("d", [2, 6])
@pytest.mark.parametrize("p", [1, 3])
def test_parameter_gradient_matches_finite_differences(h, d, p):
    rng = np.random.default_rng(1000 * h + 10 * d + p)
    for _ in range(2):
        c, s, w = random_network(rng, h, d, p)
        zeta = c[rng.integers(h)] + rng.normal(0.0, 0.4, d)  # near a centre: phi not tiny
        grad = parameter_gradient(zeta, c, s, w)
        assert grad.shape == (h * (p + d + 1), p)
        fd = fd_gradient(zeta, c, s, w)
        assert_allclose(grad, fd, rtol=1e-6, atol=1e-8)
        assert_allclose(ref_gradient(zeta, c, s, w), fd, rtol=1e-6, atol=1e-8)


# --------------------------------------------------------------------------
# One learning step: Eq. (32), (28)


@pytest.mark.parametrize("h,d,p", [(1, 2, 1), (3, 6, 3), (7, 2, 3)])
def test_step_is_eq32_full_tuning(h, d, p):
    rng = np.random.default_rng(7 * h + d + p)
    eta = 0.05
    net = tuning_net(d, p, h, rng, learning_rate=eta)
    for _ in range(3):
        c, s, w = snapshot(net)
        zeta = c[rng.integers(h)] + rng.normal(0.0, 0.3, d)
        s_dir = rng.normal(0.0, 1.0, p)
        expected_out = ref_output(zeta, c, s, w)
        expected_chi = pack(c, s, w) - eta * ref_gradient(zeta, c, s, w) @ s_dir
        out = net.step(zeta, s_dir, 1.0, rng.normal(size=p)).copy()
        assert net.n_neurons_ == h  # err_norm 1 <= E1 = 10: no growth
        assert_allclose(out, expected_out, rtol=1e-12, atol=1e-14)
        assert_allclose(pack(*snapshot(net)), expected_chi, rtol=1e-12, atol=1e-14)
        assert not np.allclose(pack(*snapshot(net)), pack(c, s, w))


def test_step_scales_centres_and_widths_by_their_gains():
    """Eq. (30)-(31): centres move with eta * center_gain, widths with eta * width_gain."""
    rng = np.random.default_rng(11)
    h, d, p, eta, gc, gs = 3, 2, 3, 0.04, 0.3, 0.7
    net = tuning_net(d, p, h, rng, learning_rate=eta, center_gain=gc, width_gain=gs)
    c, s, w = snapshot(net)
    zeta = c[0] + 0.2
    s_dir = rng.normal(size=p)
    grad = ref_gradient(zeta, c, s, w) @ s_dir
    m = p + d + 1
    rate = np.tile(np.r_[np.full(p, eta), np.full(d, eta * gc), eta * gs], h)
    assert rate.shape == (h * m,)
    net.step(zeta, s_dir, 1.0, np.zeros(p))
    assert_allclose(pack(*snapshot(net)), pack(c, s, w) - rate * grad, rtol=1e-12, atol=1e-14)


def test_step_with_zero_gains_moves_only_the_weights():
    rng = np.random.default_rng(12)
    h, d, p, eta = 4, 3, 2, 0.1
    net = tuning_net(d, p, h, rng, learning_rate=eta, center_gain=0.0, width_gain=0.0)
    for _ in range(5):
        c, s, w = snapshot(net)
        zeta = c[rng.integers(h)] + rng.normal(0, 0.3, d)
        s_dir = rng.normal(size=p)
        phi = np.array([math.exp(-np.sum((zeta - c[k]) ** 2) / s[k] ** 2) for k in range(h)])
        net.step(zeta, s_dir, 1.0, np.zeros(p))
        c2, s2, w2 = snapshot(net)
        assert np.array_equal(c2, c)
        assert np.array_equal(s2, s)
        assert_allclose(w2, w - eta * np.outer(phi, s_dir), rtol=1e-12, atol=1e-14)  # Eq. (28)


def test_fixed_rbfn_tunes_weights_only():
    rng = np.random.default_rng(13)
    h, d, p, eta, width = 6, 2, 3, 0.2, 0.4
    centers = rng.uniform(-1, 1, (h, d))
    net = FixedRBFN(centers=centers, width=width, learning_rate=eta).start(d, p)
    assert net.n_neurons_ == h
    assert np.array_equal(net.weights_, np.zeros((h, p)))
    for _ in range(200):
        c, s, w = snapshot(net)
        zeta = rng.uniform(-1, 1, d)
        s_dir = rng.normal(size=p)
        phi = np.exp(-np.sum((zeta - centers) ** 2, axis=1) / width ** 2)
        out = net.step(zeta, s_dir, 50.0, rng.normal(size=p)).copy()
        assert_allclose(out, ref_output(zeta, c, s, w), rtol=1e-12, atol=1e-14)
        assert_allclose(net.weights_, w - eta * np.outer(phi, s_dir), rtol=1e-12, atol=1e-14)
    assert net.n_neurons_ == h  # never grows
    assert np.array_equal(net.centers_, centers)
    assert np.array_equal(net.widths_, np.full(h, width))


def test_step_does_not_modify_inputs_and_predict_has_no_side_effect():
    rng = np.random.default_rng(14)
    net = tuning_net(2, 2, 3, rng)
    zeta, s_dir, new_w = np.array([0.1, 0.2]), np.array([1.0, -1.0]), np.array([0.5, 0.5])
    before = snapshot(net)
    assert_allclose(net.predict(zeta), ref_output(zeta, *before), rtol=1e-13)
    assert all(np.array_equal(a, b) for a, b in zip(before, snapshot(net)))
    net.step(zeta, s_dir, 1.0, new_w)
    assert np.array_equal(zeta, [0.1, 0.2])
    assert np.array_equal(s_dir, [1.0, -1.0])
    assert np.array_equal(new_w, [0.5, 0.5])


# --------------------------------------------------------------------------
# Eq. (34): dead zone and weight bound


@pytest.mark.parametrize("kind", ["growing", "fixed"])
def test_dead_zone(kind):
    rng = np.random.default_rng(21)
    e0, d, p = 0.5, 2, 2
    if kind == "growing":
        net = tuning_net(d, p, 3, rng, dead_zone=e0)
    else:
        net = FixedRBFN(centers=rng.uniform(-1, 1, (4, d)), width=0.8, learning_rate=0.1,
                        dead_zone=e0).start(d, p)
        net.step(np.zeros(d), np.ones(p), 1.0)  # non-zero weights so every block can move
    zeta, s_dir = np.array([0.1, -0.2]), np.array([1.0, -2.0])
    for err in (0.0, 0.25, np.nextafter(e0, 0.0)):
        before = snapshot(net)
        out = net.step(zeta, s_dir, err, np.ones(p)).copy()
        assert_allclose(out, ref_output(zeta, *before), rtol=1e-13)
        after = snapshot(net)
        assert all(np.array_equal(a, b) for a, b in zip(before, after)), err
    for err in (e0, 2.0):
        before = snapshot(net)
        net.step(zeta, s_dir, err, np.ones(p))
        assert not np.array_equal(net.weights_, before[2]), err
        assert net.n_neurons_ == len(before[1])


@pytest.mark.parametrize("kind", ["growing", "fixed"])
def test_weight_bound_under_huge_tuning_direction(kind):
    rng = np.random.default_rng(22)
    d, p, bound, wmin = 2, 3, 2.0, 0.05
    if kind == "growing":
        net = GrowingRBFN(learning_rate=0.05, weight_bound=bound, error_threshold=0.5,
                          distance_threshold=0.2, rms_threshold=0.1, window=10, max_neurons=30,
                          initial_width=0.5, min_width=wmin).start(d, p)
    else:
        net = FixedRBFN(centers=rng.uniform(-1, 1, (9, d)), width=0.5, learning_rate=0.05,
                        weight_bound=bound).start(d, p)
    ratio_max = 0.0
    for _ in range(3000):
        zeta = rng.uniform(-1, 1, d)
        s_dir = rng.choice([-1.0, 1.0], p) * 1e6
        new_w = rng.normal(size=p)
        new_w *= min(1.0, bound / np.linalg.norm(new_w))  # a new unit's own weight within N
        net.step(zeta, s_dir, rng.uniform(0, 2), new_w)
        h = net.n_neurons_
        if h:
            ratio = np.linalg.norm(net.weights_) / (math.sqrt(h) * bound)
            assert ratio <= 1.0 + 1e-12
            ratio_max = max(ratio_max, ratio)
        for a in snapshot(net):
            assert np.all(np.isfinite(a))
        if kind == "growing":
            assert np.all(net.widths_ >= wmin)
    assert ratio_max > 0.999  # the bound was actually reached and enforced
    assert net.n_neurons_ > 1


# --------------------------------------------------------------------------
# Section 2.7: MRAN growth


def mran(**kw):
    args = dict(learning_rate=0.05, dead_zone=0.0, weight_bound=100.0, error_threshold=1.0,
                distance_threshold=0.3, rms_threshold=0.0, window=5, overlap=0.8,
                initial_width=0.5, min_width=1e-3, max_neurons=20)
    args.update(kw)
    return GrowingRBFN(**args)


def test_first_unit_parameters():
    net = mran().start(3, 2)
    zeta, new_w = np.array([0.1, 0.2, -0.3]), np.array([1.5, -0.5])
    out = net.step(zeta, np.array([3.0, 4.0]), 2.0, new_w).copy()
    assert_allclose(out, [0.0, 0.0])  # no unit before the step
    assert net.n_neurons_ == 1
    assert_allclose(net.centers_, [zeta])
    assert_allclose(net.widths_, [0.5])  # initial_width
    assert_allclose(net.weights_, [new_w])  # the given weight, not tuned in the growing step


def test_criterion_a_error_norm():
    net = mran(error_threshold=1.0).start(2, 1)
    net.step(np.zeros(2), np.zeros(1), 5.0, np.ones(1))
    far = np.array([2.0, 0.0])
    for err in (0.5, 1.0):  # strict: ||e|| must exceed E1
        net.step(far, np.zeros(1), err, np.ones(1))
        assert net.n_neurons_ == 1, err
    net.step(far, np.zeros(1), np.nextafter(1.0, 2.0), np.ones(1))
    assert net.n_neurons_ == 2


def test_criterion_b_distance_and_new_width():
    kappa, e2 = 0.8, 0.25  # powers of two: the distances below are exact
    net = mran(distance_threshold=e2, overlap=kappa).start(2, 2)
    net.step(np.array([0.0, 0.0]), np.zeros(2), 5.0, np.array([1.0, 2.0]))
    net.step(np.array([1.0, 0.0]), np.zeros(2), 5.0, np.array([-1.0, 0.5]))
    assert net.n_neurons_ == 2
    assert_allclose(net.widths_[1], kappa * 1.0)
    # too close (distance 0.2 and exactly E2 to the nearest centre): no unit
    for z in (np.array([0.2, 0.0]), np.array([1.0, e2])):
        before = snapshot(net)
        net.step(z, np.zeros(2), 5.0, np.ones(2))
        assert net.n_neurons_ == 2
        assert all(np.array_equal(a, b) for a, b in zip(before, snapshot(net)))  # s = 0
    # farther than E2 from every centre: a unit with sigma = kappa * nearest distance
    z = np.array([1.3, 0.4])
    nearest = min(np.linalg.norm(z - np.array([0.0, 0.0])), np.linalg.norm(z - np.array([1.0, 0.0])))
    assert nearest == pytest.approx(0.5)
    net.step(z, np.zeros(2), 5.0, np.array([0.25, -0.75]))
    assert net.n_neurons_ == 3
    assert_allclose(net.centers_[2], z)
    assert_allclose(net.widths_[2], kappa * nearest, rtol=1e-14)
    assert_allclose(net.weights_[2], [0.25, -0.75])


def test_criterion_c_window_counts_missing_samples_as_zero():
    # N_w = 3, p = 1: the first sample alone gives sqrt(1.5^2 / 3) = 0.866 < E3 = 1,
    # (it would be 1.5 > 1 if the window averaged only the samples seen so far)
    net = mran(window=3, rms_threshold=1.0, error_threshold=0.05, distance_threshold=0.0).start(1, 1)
    net.step(np.array([0.0]), np.zeros(1), 1.5, np.ones(1))
    assert net.n_neurons_ == 0
    # two samples: sqrt(2 * 2.25 / 3) = 1.22 > 1
    net.step(np.array([0.0]), np.zeros(1), 1.5, np.ones(1))
    assert net.n_neurons_ == 1


def test_criterion_c_divides_by_outputs():
    # N_w = 2, p = 3: sqrt((2^2 + 2^2) / 6) = 1.155; > E3 = 1.1 grows, > 1.2 does not
    for e3, grows in ((1.1, True), (1.2, False)):
        net = mran(window=2, rms_threshold=e3, error_threshold=0.0).start(2, 3)
        net.step(np.array([5.0, 5.0]), np.zeros(3), 2.0, np.zeros(3))  # rms 0.816: no unit
        assert net.n_neurons_ == 0
        net.step(np.array([5.0, 5.0]), np.zeros(3), 2.0, np.zeros(3))
        assert net.n_neurons_ == int(grows), e3


def test_criterion_c_threshold_is_exact():
    # N_w = 4, p = 2, squared errors 1 and 0.25 (exact): rms = sqrt(1.25 / 8) exactly as
    # computed here; growth needs rms > E3 (strict)
    rms = math.sqrt((1.0 + 0.25) / (4 * 2))
    for e3, grows in ((np.nextafter(rms, 0.0), True), (rms, False)):
        net = mran(window=4, rms_threshold=e3, error_threshold=0.25).start(2, 2)
        net.step(np.array([9.0, 9.0]), np.zeros(2), 1.0, np.ones(2))  # rms 0.354 < E3
        assert net.n_neurons_ == 0
        net.step(np.array([9.0, 9.0]), np.zeros(2), 0.5, np.ones(2))
        assert net.n_neurons_ == int(grows), e3


def test_criterion_c_window_slides():
    # N_w = 3, p = 1, E3 = 1: one large error keeps the window above E3 for 3 steps.
    net = mran(window=3, rms_threshold=1.0, error_threshold=0.05, distance_threshold=0.0,
               max_neurons=50).start(1, 1)
    errs = [3.0, 0.1, 0.1, 0.1, 0.1]
    counts = []
    for i, err in enumerate(errs):
        net.step(np.array([10.0 * i]), np.zeros(1), err, np.ones(1))
        counts.append(net.n_neurons_)
    # rms: sqrt(9/3)=1.73, sqrt(9.01/3)=1.73, sqrt(9.02/3)=1.73, sqrt(0.03/3)=0.1, 0.1
    assert counts == [1, 2, 3, 3, 3]


def test_growth_decisions_follow_mran_on_a_random_sequence():
    """All three criteria and the window arithmetic against an independent model."""
    rng = np.random.default_rng(31)
    d, p, nw, e1, e2, e3 = 2, 2, 7, 0.8, 0.25, 0.6
    net = mran(window=nw, rms_threshold=e3, error_threshold=e1, distance_threshold=e2,
               max_neurons=1000, learning_rate=0.02, dead_zone=0.3).start(d, p)
    window = deque([0.0] * nw, maxlen=nw)
    fired = {"a": 0, "b": 0, "c": 0, "grew": 0}
    for _ in range(1500):
        zeta = rng.uniform(-2, 2, d)
        err = rng.uniform(0.0, 1.5)
        new_w = rng.normal(size=p)
        c, s, w = snapshot(net)
        window.append(err * err)
        dist = np.min(np.linalg.norm(c - zeta, axis=1)) if len(s) else np.inf
        rms = math.sqrt(sum(window) / (nw * p))
        crit = (err > e1, dist > e2, rms > e3)
        for key, ok in zip("abc", crit):
            fired[key] += ok
        grows = all(crit)
        out = net.step(zeta, rng.normal(size=p), err, new_w).copy()
        assert_allclose(out, ref_output(zeta, c, s, w), rtol=1e-12, atol=1e-14)
        assert net.n_neurons_ == len(s) + int(grows)
        if grows:
            fired["grew"] += 1
            c2, s2, w2 = snapshot(net)
            # a growing step does not also tune the existing units
            assert np.array_equal(c2[:-1], c) and np.array_equal(s2[:-1], s)
            assert np.array_equal(w2[:-1], w)
            assert_allclose(c2[-1], zeta)
            assert_allclose(s2[-1], 0.5 if len(s) == 0 else 0.8 * dist, rtol=1e-12)
            assert_allclose(w2[-1], new_w)
    # each criterion both fired and did not fire somewhere
    assert 0 < fired["grew"] < min(fired["a"], fired["b"], fired["c"])
    assert all(0 < fired[k] < 1500 for k in "abc")


def test_growing_step_does_not_tune():
    rng = np.random.default_rng(32)
    net = tuning_net(2, 3, 3, rng, error_threshold=10.0)
    before = snapshot(net)
    zeta = np.array([5.0, 5.0])  # far from every unit
    net.step(zeta, np.array([1e3, -1e3, 1e3]), 50.0, np.array([0.1, 0.2, 0.3]))
    assert net.n_neurons_ == 4
    after = snapshot(net)
    assert np.array_equal(after[0][:3], before[0])
    assert np.array_equal(after[1][:3], before[1])
    assert np.array_equal(after[2][:3], before[2])


@pytest.mark.parametrize("options", [{}, {"weight_bound_mode": "freeze"}])
def test_issue32_frozen_learning_holds_every_parameter_and_still_grows(options):
    """learning_rate 0 (grbf_frozen): no tuning step, but MRAN growth."""
    rng = np.random.default_rng(320)
    net = tuning_net(2, 3, 3, rng, learning_rate=0.0, dead_zone=1.0, **options)
    before = snapshot(net)
    for err in (5.0, 0.5):  # outside, then inside the dead zone
        net.step(np.array([0.1, -0.2]), np.array([10.0, -10.0, 5.0]), err)
        for got, held in zip(snapshot(net), before):
            assert np.array_equal(got, held)
    net.step(np.array([5.0, 5.0]), np.zeros(3), 50.0, np.array([0.1, 0.2, 0.3]))
    assert net.n_neurons_ == 4
    assert_allclose(net.weights_[3], [0.1, 0.2, 0.3])


def test_growth_stops_at_max_neurons():
    net = mran(max_neurons=3, error_threshold=0.1, distance_threshold=0.1).start(1, 1)
    for z in (0.0, 0.5, 1.0):
        net.step(np.array([z]), np.zeros(1), 5.0, np.ones(1))
    assert net.n_neurons_ == 3
    for z in (1.2, 1.4, -0.2, -0.4, 0.25, 0.75):  # each farther than E2 from every centre
        before = snapshot(net)
        assert np.min(np.abs(before[0][:, 0] - z)) > 0.1
        net.step(np.array([z]), np.array([1.0]), 5.0, np.ones(1))
        assert net.n_neurons_ == 3
        assert net.centers_.shape == (3, 1)
        # the criteria hold, but at capacity the step tunes instead
        assert not np.array_equal(net.weights_, before[2])


# --------------------------------------------------------------------------
# Hyper-parameters and learned state


@pytest.mark.parametrize("name,value", [
    ("learning_rate", -0.1), ("initial_width", -0.5),
    ("initial_width", 0.0), ("min_width", -0.01), ("window", 2.5), ("window", 0),
    ("max_neurons", 0), ("max_neurons", -3), ("overlap", -1.0), ("dead_zone", -0.1),
    ("weight_bound", 0.0), ("error_threshold", -1.0), ("learning_rate", float("nan")),
])
def test_growing_hyper_parameter_validation(name, value):
    net = GrowingRBFN(**{"learning_rate": 0.1, name: value})  # the constructor only stores
    assert getattr(net, name) is value
    with pytest.raises(HyperParameterError, match=name) as info:
        net.start(2, 1)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("kw,name", [
    ({"learning_rate": 0.0}, "learning_rate"), ({"learning_rate": -1.0}, "learning_rate"),
    ({"width": -0.25}, "width"), ({"width": 0.0}, "width"),
])
def test_fixed_hyper_parameter_validation(kw, name):
    args = {"centers": np.zeros((2, 3)), "learning_rate": 0.1, **kw}
    net = FixedRBFN(**args)
    with pytest.raises(HyperParameterError, match=name) as info:
        net.start(3, 1)
    assert isinstance(info.value, ValueError)


@pytest.mark.parametrize("centers", [np.zeros((4, 2)), np.zeros(3), np.zeros((0, 3)),
                                     np.zeros((2, 3, 1))])
def test_fixed_centres_shape(centers):
    net = FixedRBFN(centers=centers, learning_rate=0.1)
    with pytest.raises(HyperParameterError, match="centers"):
        net.start(3, 1)


def test_constructor_stores_hyper_parameters_unchanged():
    kw = dict(learning_rate=0.3, center_gain=0.2, width_gain=0.1, dead_zone=0.4,
              weight_bound=7.0, error_threshold=1.5, distance_threshold=0.6, rms_threshold=0.7,
              window=13, overlap=0.9, initial_width=0.45, min_width=0.02, max_neurons=17)
    net = GrowingRBFN(**kw)
    for k, v in kw.items():
        assert getattr(net, k) == v and type(getattr(net, k)) is type(v), k
    net.start(4, 2)
    for k, v in kw.items():
        assert getattr(net, k) == v, k
    centers = [[0.0, 1.0], [1.0, 0.0]]
    f = FixedRBFN(centers=centers, width=0.3, learning_rate=0.2, dead_zone=0.1, weight_bound=3.0)
    assert f.centers is centers
    assert (f.width, f.learning_rate, f.dead_zone, f.weight_bound) == (0.3, 0.2, 0.1, 3.0)


def test_learned_state_shapes():
    d, p = 4, 3
    net = GrowingRBFN(learning_rate=0.1, error_threshold=0.0, distance_threshold=0.0,
                      rms_threshold=0.0, max_neurons=10).start(d, p)
    assert net.n_neurons_ == 0
    assert net.centers_.shape == (0, d)
    assert net.widths_.shape == (0,)
    assert net.weights_.shape == (0, p)
    assert_allclose(net.predict(np.ones(d)), np.zeros(p))
    rng = np.random.default_rng(41)
    for i in range(1, 4):
        net.step(rng.normal(size=d), np.zeros(p), 1.0, np.ones(p))
        assert net.n_neurons_ == i
        assert net.centers_.shape == (i, d)
        assert net.widths_.shape == (i,)
        assert net.weights_.shape == (i, p)
    h = 5
    f = FixedRBFN(centers=rng.normal(size=(h, d)), width=0.3, learning_rate=0.1).start(d, p)
    assert (f.n_neurons_, f.centers_.shape, f.widths_.shape, f.weights_.shape) == (
        h, (h, d), (h,), (h, p))


def test_restart_forgets_learned_state():
    rng = np.random.default_rng(42)
    net = tuning_net(2, 2, 3, rng)
    net.start(2, 2)
    assert net.n_neurons_ == 0
    net.step(np.array([0.3, 0.3]), np.zeros(2), 100.0, np.array([1.0, 1.0]))
    assert net.n_neurons_ == 1
    assert_allclose(net.widths_, [0.9])


def run_sequence(seed):
    rng = np.random.default_rng(seed)
    net = GrowingRBFN(learning_rate=0.05, center_gain=0.5, width_gain=0.5, dead_zone=0.1,
                      weight_bound=3.0, error_threshold=0.5, distance_threshold=0.2,
                      rms_threshold=0.3, window=10, max_neurons=25).start(3, 2)
    outs = []
    for _ in range(800):
        outs.append(net.step(rng.uniform(-1, 1, 3), rng.normal(size=2), rng.uniform(0, 2),
                             rng.normal(size=2)).copy())
    return snapshot(net), np.array(outs)


def test_determinism():
    (c1, s1, w1), o1 = run_sequence(5)
    (c2, s2, w2), o2 = run_sequence(5)
    assert c1.shape[0] > 1
    for a, b in ((c1, c2), (s1, s2), (w1, w2), (o1, o2)):
        assert np.array_equal(a, b)
    (c3, _, _), _ = run_sequence(6)
    assert c3.shape != c1.shape or not np.array_equal(c3, c1)


# --------------------------------------------------------------------------
# Function approximation: plain gradient descent (B^T P = I)


@pytest.mark.parametrize("d", [1, 2])
def test_grbfn_learns_a_function(d):
    rng = np.random.default_rng(50 + d)

    def target(z):
        return np.array([np.sin(np.pi * z[0]) + (0.5 * np.cos(np.pi * z[1]) if d == 2 else 0.0)])

    net = GrowingRBFN(learning_rate=0.2, center_gain=0.2, width_gain=0.2, dead_zone=0.0,
                      weight_bound=10.0, error_threshold=0.05, distance_threshold=0.1,
                      rms_threshold=0.02, window=20, overlap=0.8, initial_width=0.4,
                      min_width=0.02, max_neurons=60).start(d, 1)
    zs = rng.uniform(-1, 1, (3000, d))
    targets = np.array([target(z) for z in zs])
    online = np.empty(len(zs))
    for i, (z, u) in enumerate(zip(zs, targets)):
        err = net.predict(z) - u  # s = g - u*
        out = net.step(z, err, float(np.linalg.norm(err)), -err)
        online[i] = (out - u)[0]
    final = np.array([net.predict(z)[0] for z in zs]) - targets[:, 0]
    rms_target = np.sqrt(np.mean(targets ** 2))  # RMS error of the empty network
    rms_final = np.sqrt(np.mean(final ** 2))
    assert rms_final < 0.1 * rms_target
    assert np.sqrt(np.mean(online[-500:] ** 2)) < 0.5 * np.sqrt(np.mean(online[:500] ** 2))
    assert 1 < net.n_neurons_ <= 60


def test_numpy_scalar_hyper_parameters_are_accepted():
    """An integer is an integer whatever its type: ``window=20.0`` is accepted, so
    numpy scalars (e.g. read from an array of settings) must be too."""
    net = GrowingRBFN(learning_rate=np.float64(0.1), window=np.int64(20),
                      max_neurons=np.int64(5), overlap=np.float32(0.5)).start(np.int64(2), 1)
    assert net.n_neurons_ == 0
    net.step(np.zeros(2), np.zeros(1), 10.0, np.ones(1))
    assert net.n_neurons_ == 1


def test_weight_bound_holds_after_a_growing_step():
    """The module promises ||W|| <= sqrt(h) N "at every step" (Eq. 34 kept by
    projection); a recruited unit whose given weight is large (the controller
    passes growth_gain * K_p e, unbounded) must not break it."""
    bound = 2.0
    net = GrowingRBFN(learning_rate=0.1, weight_bound=bound, error_threshold=0.0,
                      distance_threshold=0.0, rms_threshold=0.0).start(2, 1)
    net.step(np.zeros(2), np.zeros(1), 1.0, np.array([50.0]))
    assert net.n_neurons_ == 1
    assert np.linalg.norm(net.weights_) <= math.sqrt(net.n_neurons_) * bound * (1 + 1e-12)


def test_first_unit_width_respects_min_width():
    """Widths are kept at or above min_width: an initial_width below min_width
    is either rejected at start() or not given to the first unit."""
    net = GrowingRBFN(learning_rate=0.1, initial_width=0.01, min_width=0.05)
    try:
        net.start(2, 1)
    except HyperParameterError as exc:
        assert "width" in str(exc)
        return
    net.step(np.zeros(2), np.zeros(1), 10.0, np.ones(1))
    assert net.n_neurons_ == 1
    assert np.all(net.widths_ >= 0.05)


# --------------------------------------------------------------------------
# Robust adaptation (issue 10): each option against its equation


def test_issue10_freeze_at_the_weight_bound_is_eq34_as_written():
    """weight_bound_mode freeze: no step while ||W|| > sqrt(h) N, and W is not projected."""
    rng = np.random.default_rng(35)
    h, bound = 3, 0.5
    net = tuning_net(2, 2, h, rng, weight_bound=bound, weight_bound_mode="freeze")
    net._w[:h] = 1.0  # ||W|| = sqrt(6) > sqrt(3) * 0.5
    before = pack(*snapshot(net))
    net.step(np.zeros(2), np.ones(2), 1.0)
    assert np.array_equal(pack(*snapshot(net)), before)
    net._w[:h] = 0.2  # ||W|| = sqrt(6) * 0.2 < sqrt(3) * 0.5: Eq. (32)
    c, s, w = snapshot(net)
    zeta, s_dir = np.zeros(2), np.ones(2)
    net.step(zeta, s_dir, 1.0)
    assert_allclose(pack(*snapshot(net)), pack(c, s, w) - 0.05 * ref_gradient(zeta, c, s, w)
                    @ s_dir, rtol=1e-12)
    projected = tuning_net(2, 2, h, np.random.default_rng(35), weight_bound=bound)
    projected._w[:h] = 1.0
    projected.step(np.zeros(2), np.zeros(2), 1.0)
    assert_allclose(np.linalg.norm(projected.weights_), math.sqrt(h) * bound, rtol=1e-12)


@pytest.mark.parametrize("width", [1e-300, 5e-324])
def test_issue8_a_width_whose_square_underflows_is_refused(width, tmp_path):
    """``controller: {rbf: {width: 1e-300}}`` passed (> 0) and divided by zero in the
    network's first frame (width**2 is 0): a traceback mid-run of ``nfc run``."""
    from nfc.config.scenario import load_scenario
    from nfc.control.settings import MIN_WIDTH
    from nfc.errors import ScenarioError

    with pytest.raises(HyperParameterError, match="^width: .* greater than or equal to 0.000001"):
        FixedRBFN(centers=np.zeros((1, 6)), width=width).start(6, 3)
    with pytest.raises(HyperParameterError, match="initial_width"):
        GrowingRBFN(initial_width=width, min_width=width).start(6, 3)
    path = tmp_path / "width.yaml"
    path.write_text("name: w\naircraft: f16_tp1538\ninitial: {vt_mps: 152.4, alt_m: 1000}\n"
                    f"duration_s: 1\ncontroller:\n  rbf: {{width: {width!r}}}\n")
    with pytest.raises(ScenarioError, match=rf":6: 'controller.rbf.width' must be >= {MIN_WIDTH:g}"):
        load_scenario(path)

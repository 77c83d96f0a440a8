"""Tests of nfc.control.commands: step, linear and smooth profiles and their derivatives."""

import dataclasses

import numpy as np
import pytest

from nfc.control.commands import INTERPOLATIONS, CommandProfile
from nfc.errors import ConfigError

TIMES_S = (1.0, 2.0, 4.0, 5.0)  # first knot after 0 on purpose
VALUES = (0.0, 10.0, -2.0, -2.0)


def profile(interp):
    return CommandProfile(interp, TIMES_S, VALUES)


# --------------------------------------------------------------------------
# Semantics of each interpolation


def test_step_jumps_at_each_knot():
    step = profile("step")
    assert step.value(1.999) == 0.0
    assert step.value(2.0) == 10.0  # the jump happens AT t_i
    assert step.value(3.999) == 10.0
    assert step.value(4.0) == -2.0
    assert all(step.derivative(t_s) == 0.0 for t_s in (0.0, 2.0, 3.0, 9.0))


def test_linear_values_and_right_hand_slope():
    linear = profile("linear")
    assert linear.value(1.5) == pytest.approx(5.0)
    assert linear.value(3.0) == pytest.approx(4.0)
    assert linear.derivative(1.5) == pytest.approx(10.0)
    assert linear.derivative(3.0) == pytest.approx(-6.0)
    # at a knot: slope of the segment to the right
    assert linear.derivative(1.0) == pytest.approx(10.0)
    assert linear.derivative(2.0) == pytest.approx(-6.0)
    assert linear.derivative(4.0) == pytest.approx(0.0)


def test_smooth_analytic_values():
    smooth = profile("smooth")
    # s = 0.25 on [1, 2]: 3 s^2 - 2 s^3 = 0.15625; derivative 6 s (1 - s) / 1 s
    assert smooth.value(1.25) == pytest.approx(10.0 * 0.15625)
    assert smooth.derivative(1.25) == pytest.approx(10.0 * 6 * 0.25 * 0.75)
    # midpoint of [2, 4] is the mean of its ends; slope 6 * 0.25 * (-12) / 2 s
    assert smooth.value(3.0) == pytest.approx(4.0)
    assert smooth.derivative(3.0) == pytest.approx(-9.0)
    for t_s, v in zip(TIMES_S, VALUES):
        assert smooth.value(t_s) == pytest.approx(v)
        assert smooth.derivative(t_s) == 0.0


@pytest.mark.parametrize("interp", INTERPOLATIONS)
def test_constant_before_first_and_after_last_knot(interp):
    command = profile(interp)
    for t_s in (-5.0, 0.0, 0.999):
        assert command.value(t_s) == VALUES[0]
        assert command.derivative(t_s) == 0.0
    for t_s in (5.0, 5.001, 100.0):
        assert command.value(t_s) == VALUES[-1]
        assert command.derivative(t_s) == 0.0


@pytest.mark.parametrize("interp", ["linear", "smooth"])
def test_derivative_matches_central_differences_away_from_knots(interp):
    command = profile(interp)
    step_s = 1e-6
    times_s = np.array([1.1, 1.5, 1.9, 2.3, 3.0, 3.7, 4.5])
    values_plus, _ = command.sample(times_s + step_s)
    values_minus, _ = command.sample(times_s - step_s)
    _, derivatives = command.sample(times_s)
    central = (values_plus - values_minus) / (2 * step_s)
    np.testing.assert_allclose(derivatives, central, rtol=1e-6, atol=1e-6)


def test_smooth_is_c1_at_every_knot():
    smooth = profile("smooth")
    epsilon_s = 1e-9
    for t_s in TIMES_S:
        left_values, left_slopes = smooth.sample(np.array([t_s - epsilon_s]))
        right_values, right_slopes = smooth.sample(np.array([t_s + epsilon_s]))
        assert left_values[0] == pytest.approx(right_values[0], abs=1e-6)
        assert left_slopes[0] == pytest.approx(0.0, abs=1e-6)
        assert right_slopes[0] == pytest.approx(0.0, abs=1e-6)


def test_smooth_does_not_overshoot():
    smooth = profile("smooth")
    times_s = np.linspace(0.0, 6.0, 6001)
    values, _ = smooth.sample(times_s)
    for start_s, end_s, start, end in zip(TIMES_S, TIMES_S[1:], VALUES, VALUES[1:]):
        inside = values[(times_s >= start_s) & (times_s <= end_s)]
        assert inside.min() >= min(start, end) - 1e-12
        assert inside.max() <= max(start, end) + 1e-12
        assert np.all(np.diff(inside) * np.sign(end - start) >= -1e-12)  # monotone


# --------------------------------------------------------------------------
# Vectorisation, constants, construction


@pytest.mark.parametrize("interp", INTERPOLATIONS)
def test_vectorised_sample_equals_scalar_calls(interp):
    command = profile(interp)
    times_s = np.concatenate([np.random.default_rng(0).uniform(-1.0, 7.0, 200), TIMES_S])
    values, derivatives = command.sample(times_s)
    assert values.shape == derivatives.shape == times_s.shape
    assert values.tolist() == [command.value(t_s) for t_s in times_s]
    assert derivatives.tolist() == [command.derivative(t_s) for t_s in times_s]


@pytest.mark.parametrize("interp", INTERPOLATIONS)
def test_sample_keeps_the_shape_of_its_input(interp):
    times_s = np.linspace(0.0, 6.0, 12).reshape(3, 4)
    values, derivatives = profile(interp).sample(times_s)
    assert values.shape == derivatives.shape == (3, 4)
    assert values[1, 2] == profile(interp).value(times_s[1, 2])


@pytest.mark.parametrize("interp", INTERPOLATIONS)
def test_single_knot_is_constant(interp):
    command = CommandProfile(interp, (3.0,), (7.5,))
    values, derivatives = command.sample(np.array([0.0, 3.0, 9.0]))
    assert values.tolist() == [7.5, 7.5, 7.5]
    assert derivatives.tolist() == [0.0, 0.0, 0.0]


def test_constant():
    command = CommandProfile.constant(-4)
    assert command == CommandProfile("step", (0.0,), (-4.0,))
    assert command.value(-10.0) == command.value(10.0) == -4.0
    assert command.derivative(1.0) == 0.0


def test_construction_normalises_to_float_tuples_and_is_frozen():
    command = CommandProfile("linear", [0, np.float64(1.5)], [np.int64(2), 3])
    assert command.times_s == (0.0, 1.5) and command.values == (2.0, 3.0)
    assert all(type(x) is float for x in command.times_s + command.values)
    with pytest.raises(dataclasses.FrozenInstanceError):
        command.interp = "step"


@pytest.mark.parametrize(
    "interp, times_s, values, reason",
    [
        ("cubic", (0.0,), (1.0,), "unknown command interpolation 'cubic' (expected one of: step, linear, smooth)"),
        ("step", (), (), "at least one knot"),
        ("step", (0.0, 1.0), (1.0,), "got 2 times and 1 values"),
        ("linear", (0.0, 2.0, 1.0), (0.0, 1.0, 2.0), "strictly increasing, got 1 s after 2 s (knot 3)"),
        ("smooth", (0.0, 1.0, 1.0), (0.0, 1.0, 2.0), "strictly increasing, got 1 s after 1 s (knot 3)"),
        ("step", (0.0, float("nan")), (0.0, 1.0), "times must be finite numbers, got nan"),
        ("step", (0.0,), (float("inf"),), "values must be finite numbers, got inf"),
        ("step", (0.0,), (True,), "values must be finite numbers, got True"),
        ("step", (0.0,), ("1",), "values must be finite numbers, got '1'"),
    ],
)
def test_invalid_construction_names_the_reason(interp, times_s, values, reason):
    with pytest.raises(ConfigError) as info:
        CommandProfile(interp, times_s, values)
    assert reason in str(info.value)

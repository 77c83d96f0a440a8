"""Tests of nfc.campaign.completion: maneuver completion (issue 32).

Synthetic signals whose roll angles are known in closed form, the flight-path
geometry of a few attitudes worked out by hand, then a flown run: the keys are in
``summary.json`` and agree with the integral of the time series.
"""
from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

from nfc.campaign import completion
from nfc.campaign.completion import path_change, roll_angle, roll_completion, velocity_direction

DT = 0.01


def trapezoid(t, start, rise, hold, rate):
    """A roll-rate command: ramp to ``rate`` over ``rise``, hold, ramp back [deg/s]."""
    knots = [start, start + rise, start + rise + hold, start + 2 * rise + hold]
    return np.interp(t, knots, [0.0, rate, rate, 0.0])


def test_issue32_a_trapezoidal_roll_rate_integrates_to_its_area():
    t = np.arange(2001) * DT
    mu_dot = trapezoid(t, 5.0, 1.0, 5.0, 30.0)
    # area: 30 deg/s over the 5 s hold and half of it over the two 1 s ramps
    assert_allclose(roll_angle(t, mu_dot)[-1], 30.0 * 5.0 + 30.0 * 1.0, rtol=1e-12)
    assert roll_angle(t, mu_dot)[0] == 0.0


def test_issue32_a_roll_flown_at_two_thirds_of_the_rate_reaches_two_thirds():
    t = np.arange(2001) * DT
    cmd = trapezoid(t, 5.0, 1.0, 5.0, 30.0)
    out = roll_completion(t, cmd * 2.0 / 3.0, cmd)
    assert_allclose([out["roll_deg"], out["roll_cmd_deg"]], [120.0, 180.0], rtol=1e-12)
    assert_allclose(out["roll_reached_frac"], 2.0 / 3.0, rtol=1e-12)
    assert_allclose(out["roll_lag_max_deg"], 60.0, rtol=1e-12)  # at the end of the roll
    assert out["roll_flown"] is False


def test_issue32_a_delayed_roll_lags_by_rate_times_delay_and_is_flown():
    t = np.arange(2001) * DT
    cmd = trapezoid(t, 5.0, 1.0, 5.0, 30.0)
    late = trapezoid(t, 5.2, 1.0, 5.0, 30.0)  # the same roll 0.2 s late
    out = roll_completion(t, late, cmd)
    assert_allclose(out["roll_lag_max_deg"], 30.0 * 0.2, rtol=1e-9)
    assert_allclose(out["roll_deg"], 180.0, rtol=1e-12)
    assert out["roll_flown"] is True


@pytest.mark.parametrize("factor, flown", [(0.91, True), (0.89, False), (1.09, True),
                                           (1.11, False)])
def test_issue32_the_roll_must_end_within_ten_percent_either_way(factor, flown):
    t = np.arange(2001) * DT
    cmd = trapezoid(t, 5.0, 1.0, 5.0, 30.0)
    assert roll_completion(t, factor * cmd, cmd)["roll_flown"] is flown


def test_issue32_a_doublet_is_judged_against_its_peak_roll():
    """A roll-rate doublet rolls out and back: 0 deg net, 30 deg at its peak."""
    t = np.arange(1001) * DT
    cmd = trapezoid(t, 1.0, 0.5, 0.5, 30.0) - trapezoid(t, 3.0, 0.5, 0.5, 30.0)
    out = roll_completion(t, cmd, cmd)
    assert_allclose(out["roll_cmd_deg"], 0.0, atol=1e-9)
    assert out["roll_reached_frac"] is None  # no net roll to be a share of
    assert out["roll_flown"] is True
    # ending 2 deg off a 30 deg peak is within 10 %, 4 deg is not (1 s at 2 or 4 deg/s)
    assert roll_completion(t, cmd + 2.0 * (t > 9.0), cmd)["roll_flown"] is True
    assert roll_completion(t, cmd + 4.0 * (t > 9.0), cmd)["roll_flown"] is False


def test_issue32_no_roll_commanded_has_no_completion_to_judge():
    t = np.arange(101) * DT
    out = roll_completion(t, np.full_like(t, 0.5), np.zeros_like(t))
    assert out["roll_flown"] is None and out["roll_reached_frac"] is None
    assert_allclose(out["roll_deg"], 0.5, rtol=1e-12)


@pytest.mark.parametrize("alpha, beta, phi, theta, psi, chi, gamma", [
    (0, 0, 0, 10, 30, 30, 10),      # velocity along the nose
    (5, 0, 0, 5, 0, 0, 0),          # level: pitch up by alpha
    (10, 0, 90, 0, 0, -10, 0),      # on the right wing: alpha points the path left
    (0, 10, 0, 0, 0, 10, 0),        # sideslip from the right: the path right of the nose
    (10, 0, 180, 0, 0, 0, 10),      # inverted: alpha points the path up
])
def test_issue32_velocity_direction_of_hand_worked_attitudes(alpha, beta, phi, theta, psi,
                                                             chi, gamma):
    got = np.degrees(velocity_direction(alpha, beta, phi, theta, psi))
    assert_allclose(got, [chi, gamma], atol=1e-12)


def test_issue32_heading_change_is_unwrapped_through_north():
    psi = np.linspace(0.0, -400.0, 401)  # a left turn of 400 deg
    zero = np.zeros_like(psi)
    out = path_change(zero, zero, zero, zero, psi)
    assert_allclose(out["heading_change_deg"], -400.0, atol=1e-9)
    assert_allclose(out["flight_path_change_deg"], 0.0, atol=1e-12)


def test_issue32_the_keys_are_in_every_summary(tmp_path):
    from nfc.campaign.runner import run_scenario, scenario_simulation
    from nfc.config.scenario import load_scenario
    from nfc.control.factory import design_for, make_controller
    from pathlib import Path

    scenario = load_scenario(Path(__file__).parents[1] / "data" / "maneuvers" / "short_roll.yaml")
    sim = scenario_simulation(scenario)
    result = run_scenario(scenario, make_controller(
        "p", design_for(sim, scenario.controller.design)))
    summary = result.summary()
    assert set(completion.KEYS) <= set(summary)
    frame = result.to_frame()
    t = frame["time_s"].to_numpy()
    # the trapezoidal rule by hand
    mu_dot = frame["mu_dot_dps"].to_numpy()
    assert_allclose(summary["roll_deg"], np.sum((mu_dot[1:] + mu_dot[:-1]) / 2 * np.diff(t)),
                    rtol=1e-12)
    assert summary["roll_cmd_deg"] > 45.0

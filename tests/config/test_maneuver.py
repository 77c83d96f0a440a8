"""Tests of nfc.config.maneuver: the parametric stability-axis roll and doublet."""
from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydantic import ValidationError

from nfc.config.maneuver import Doublet, StabilityAxisRoll
from nfc.config.scenario import load_scenario
from nfc.control.commands import CommandProfile
from nfc.resources import scenario_path


def _profile(spec, trim=0.0):
    times, values = zip(*spec["points"])
    return CommandProfile(spec["interp"], times, tuple(trim if v == "trim" else v for v in values))


@pytest.mark.parametrize("shape", ["smooth", "sharp"])
@pytest.mark.parametrize("rate,roll", [(30, 180), (60, 90), (20, 360), (45, 270)])
def test_the_commanded_roll_angle_is_roll_deg(shape, rate, roll):
    """The integral of the commanded mu_dot (trapezoid on a fine grid) is roll_deg."""
    m = StabilityAxisRoll(mu_dot_dps=rate, roll_deg=roll, shape=shape)
    out = m.expand()
    t = np.linspace(0.0, out["duration_s"], 200_001)
    mu_dot, _ = _profile(out["commands"]["mu_dot_dps"]).sample(t)
    assert_allclose(np.trapezoid(mu_dot, t), roll, rtol=1e-6)
    assert np.max(mu_dot) == pytest.approx(rate)


def test_timeline_of_the_papers_roll():
    """alpha 30 deg by 3 s, roll from 5 s at 30 deg/s for 180 deg (1 s ramps, 5 s hold)."""
    m = StabilityAxisRoll()
    t = m.times_s()
    assert (t["roll_start"], t["roll_end"]) == (5.0, 12.0)
    out = m.expand()
    alpha = out["commands"]["alpha_deg"]["points"]
    assert alpha == [[0.0, "trim"], [3.0, 30.0], [14.0, 30.0], [18.0, "trim"]]
    assert out["duration_s"] == 25.0
    assert out["throttle"] == {"interp": "linear", "points": [[0.0, "trim"], [1.0, 1.0]]}
    assert StabilityAxisRoll(throttle="trim").expand()["throttle"] == "trim"
    assert StabilityAxisRoll(shape="sharp").expand()["commands"]["mu_dot_dps"]["interp"] == "linear"


@pytest.mark.parametrize("shape", ["smooth", "sharp"])
def test_a_left_roll_mirrors_the_right_one(shape):
    """direction left: the same timeline with mu_dot negated, so the commanded roll angle
    is -roll_deg; alpha, beta, the throttle and the duration are the right roll's."""
    right, left = (StabilityAxisRoll(mu_dot_dps=40, roll_deg=270, shape=shape, direction=d)
                   .expand() for d in ("right", "left"))
    assert [[t, -v] for t, v in right["commands"]["mu_dot_dps"]["points"]] == \
        left["commands"]["mu_dot_dps"]["points"]
    for key in ("alpha_deg", "beta_deg"):
        assert left["commands"][key] == right["commands"][key]
    assert (left["throttle"], left["duration_s"]) == (right["throttle"], right["duration_s"])
    t = np.linspace(0.0, left["duration_s"], 200_001)
    mu_dot, _ = _profile(left["commands"]["mu_dot_dps"]).sample(t)
    assert_allclose(np.trapezoid(mu_dot, t), -270.0, rtol=1e-6)


@pytest.mark.parametrize("bad", [{"roll_deg": 30, "mu_dot_dps": 30}, {"mu_dot_dps": 0},
                                 {"direction": "up"}, {"mu_dot_dps": -30},
                                 {"shape": "square"}, {"throttle": 0.5}, {"ramp_s": -1},
                                 {"alpha_deg": float("nan")}, {"extra": 1}])
def test_invalid_maneuvers_are_refused(bad):
    with pytest.raises(ValidationError):
        StabilityAxisRoll(**bad)


@pytest.mark.parametrize("shape", ["smooth", "sharp"])
@pytest.mark.parametrize("ramp,hold", [(0.5, 1.0), (0.3, 0.0), (1.0, 2.0)])
def test_doublet_levels_and_timeline(shape, ramp, hold):
    """Each level is reached one ramp after the last, held hold_s, and the roll-rate
    doublet's bank angle (its integral) returns to 0."""
    m = Doublet(alpha_high_deg=12, alpha_low_deg=-2, mu_dot_dps=40, ramp_s=ramp,
                hold_s=hold, shape=shape, start_s=2, gap_s=0.5, settle_s=4)
    out = m.expand()
    t = m.times_s()
    assert t["alpha_end"] == pytest.approx(2 + 3 * ramp + 2 * hold)
    assert t["roll_start"] == pytest.approx(t["alpha_end"] + 0.5)
    assert out["duration_s"] == pytest.approx(t["roll_end"] + 4)
    trim = 3.0
    alpha = _profile(out["commands"]["alpha_deg"], trim)
    mu_dot = _profile(out["commands"]["mu_dot_dps"])
    level = np.array([2 + ramp + hold / 2, 2 + 2 * ramp + 1.5 * hold])
    assert_allclose(alpha.sample(level)[0], [12, -2])
    assert_allclose(alpha.sample(np.array([1.0, t["alpha_end"], out["duration_s"]]))[0], trim)
    r0 = t["roll_start"]
    assert_allclose(mu_dot.sample(np.array([r0 + ramp + hold / 2,
                                            r0 + 2 * ramp + 1.5 * hold]))[0], [40, -40])
    grid = np.linspace(0.0, out["duration_s"], 100_001)
    assert abs(np.trapezoid(mu_dot.sample(grid)[0], grid)) < 1e-6


def test_doublet_defaults_are_the_pid_doublets_commands():
    """The default doublet is pid_doublet.yaml's alpha and roll-rate doublets, written
    there by hand: the same commands at every time."""
    written = load_scenario(scenario_path("pid_doublet"))
    made = Doublet().expand()
    grid = np.linspace(0.0, written.duration_s, 2001)
    assert made["duration_s"] == written.duration_s
    for channel in ("alpha_deg", "mu_dot_dps"):
        expected = written.commands[channel].resolve(2.5).sample(grid)[0]
        assert_allclose(_profile(made["commands"][channel], 2.5).sample(grid)[0], expected)


@pytest.mark.parametrize("bad", [{"mu_dot_dps": -1}, {"ramp_s": 0}, {"hold_s": -1},
                                 {"alpha_low_deg": 90}, {"roll_deg": 90}, {"shape": "step"}])
def test_invalid_doublets_are_refused(bad):
    with pytest.raises(ValidationError):
        Doublet(**bad)

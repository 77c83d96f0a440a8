"""Tests of nfc.config.maneuver: the parametric stability-axis roll."""
from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydantic import ValidationError

from nfc.config.maneuver import StabilityAxisRoll
from nfc.control.commands import CommandProfile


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


@pytest.mark.parametrize("bad", [{"roll_deg": 30, "mu_dot_dps": 30}, {"mu_dot_dps": 0},
                                 {"shape": "square"}, {"throttle": 0.5}, {"ramp_s": -1},
                                 {"alpha_deg": float("nan")}, {"extra": 1}])
def test_invalid_maneuvers_are_refused(bad):
    with pytest.raises(ValidationError):
        StabilityAxisRoll(**bad)

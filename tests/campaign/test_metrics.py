"""Tests of nfc.campaign.metrics: command saturation, settling and limit cycles (issue 10).

The checks are pure functions on arrays, tested here on synthetic signals whose
answers are known by construction; then on flown runs: a stable P run is not
flagged, an open-loop run has the settling keys null, and the GRBFN limit
cycle of issue 10 (``tests/data/maneuvers/issue10_slow_roll.yaml``) is flagged
unstable while P on the same maneuver is not.
"""
from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from nfc.control.factory import design_for, make_controller
from nfc.control.settings import ControllerSettings, settings_with
from nfc.campaign.metrics import (COMMAND_CHANGE_TOL, DEPARTURE_FACTOR, ERROR_THRESHOLDS,
                                  FINAL_WINDOW_S, MIN_SWINGS, SETTLE_TIME_S, SURFACES,
                                  command_saturation, count_swings, last_change_index,
                                  settle_time, settling_and_stability, settling_keys)
from nfc.campaign.runner import run_scenario, scenario_simulation
from nfc.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]
ISSUE10 = Path(__file__).parents[1] / "data" / "maneuvers" / "issue10_slow_roll.yaml"
DT = 0.01
LIMITS = {"elevator": (-25.0, 25.0), "aileron": (-20.0, 20.0), "rudder": (-30.0, 30.0)}


def times(duration_s: float = 20.0) -> np.ndarray:
    return np.arange(int(round(duration_s / DT)) + 1) * DT


def damped_step(t, t0, size, zeta=0.5, wn=3.0):
    """Unit-gain second-order response to a step of ``size`` at ``t0``."""
    tau = np.clip(t - t0, 0.0, None)
    wd = wn * math.sqrt(1 - zeta**2)
    y = 1 - np.exp(-zeta * wn * tau) * (np.cos(wd * tau) + zeta * wn / wd * np.sin(wd * tau))
    return size * np.where(t >= t0, y, 0.0)


def judge(t, errors=None, commands=None, surfaces=None):
    """settling_and_stability with zero errors and centred surfaces by default."""
    zero = np.zeros_like(t)
    errors = {name: zero for name in ERROR_THRESHOLDS} | (errors or {})
    surfaces = {s: zero for s in SURFACES} | (surfaces or {})
    return settling_and_stability(t, errors, commands, surfaces, LIMITS)


# ------------------------------------------------------------- saturation
def test_command_saturation_counts_frames_beyond_the_stop():
    c = np.zeros(100)
    c[40:45] = 20.5  # 5 frames past +20
    c[60:65] = -21.0  # 5 frames past -20
    sat = command_saturation(c, DT, (-20.0, 20.0), None)
    assert sat["position_limit_frac"] == 0.1
    assert sat["rate_limit_frac"] == 0.0  # no rate limit given
    assert sat["max_abs_deg"] == 21.0


def test_a_command_at_the_stop_is_not_beyond_it():
    c = np.full(100, 20.0)
    c[10] = 20.0 + 2e-6
    assert command_saturation(c, DT, (-20.0, 20.0), None)["position_limit_frac"] == 0.01


def test_command_rate_beyond_the_limit_is_counted_per_frame():
    # 100 frames: 10 frames ramp at 100 deg/s (limit 60), the rest still.
    c = np.zeros(100)
    c[20:31] = np.arange(11) * 100.0 * DT  # 10 steps of 1 deg, then held
    c[31:] = c[30]
    sat = command_saturation(c, DT, (-25.0, 25.0), 60.0)
    assert sat["rate_limit_frac"] == 0.1
    assert sat["position_limit_frac"] == 0.0
    assert sat["limit_frac"] == 0.1


def test_a_rate_exactly_at_the_limit_is_not_beyond_it():
    c = np.arange(100) * 60.0 * DT  # 60 deg/s throughout
    assert command_saturation(c, DT, (-100.0, 100.0), 60.0)["rate_limit_frac"] == 0.0
    assert command_saturation(c, DT, (-100.0, 100.0), 59.9)["rate_limit_frac"] == 0.99


def test_position_or_rate_is_counted_once_per_frame():
    c = np.zeros(100)
    c[50:] = 30.0  # a jump past the stop: frame 50 is beyond both, 51.. beyond the position
    sat = command_saturation(c, DT, (-25.0, 25.0), 60.0)
    assert (sat["position_limit_frac"], sat["rate_limit_frac"], sat["limit_frac"]) == (0.5, 0.01,
                                                                                       0.5)


# ---------------------------------------------------------------- pieces
def test_last_change_index():
    c = np.zeros((100, 3))
    assert last_change_index(c) == 0
    c[30:, 0] = 5.0
    c[70:, 2] = 1.0
    assert last_change_index(c) == 70
    c[90:, 1] = COMMAND_CHANGE_TOL / 2  # below the tolerance: no change
    assert last_change_index(c) == 70


def test_settle_time_is_strictly_below_the_threshold_and_stays():
    t = times(10.0)
    e = np.where(t < 4.0, 2.0, 0.5)
    assert settle_time(t, e, 1.0, 2.0) == pytest.approx(2.0)
    assert settle_time(t, e, 2.0, 2.0) == pytest.approx(2.0)  # |e| = threshold is not below
    assert settle_time(t, e, 2.0 + 1e-9, 2.0) == 0.0
    e[-1] = 1.5  # outside again in the last frame: never settled
    assert settle_time(t, e, 1.0, 2.0) is None


def test_count_swings_on_known_signals():
    t = times(4.0)
    assert count_swings(np.zeros_like(t), 1.0) == 0
    assert count_swings(t, 1.0) == 1  # a ramp
    assert count_swings(np.where(t > 1, 5.0, 0.0), 5.0) == 1  # a step, exactly the amplitude
    assert count_swings(np.where(t > 1, 5.0, 0.0), 5.0 + 1e-9) == 0
    square = np.where(np.sin(2 * np.pi * t + 0.1) > 0, 20.0, -20.0)  # 1 Hz: 8 edges in 4 s
    assert count_swings(square, 4.0) == 8
    ripple = 0.4 * np.sin(2 * np.pi * 10 * t)  # fast but below the amplitude
    assert count_swings(ripple, 1.0) == 0
    assert count_swings(damped_step(t, 0.0, 10.0, zeta=0.3), 2.0) == 2  # rise and one overshoot
    assert count_swings(np.array([0.0, np.nan, 3.0]), 2.0) == 1


# ------------------------------------------------- settling and stability
def test_a_damped_second_order_settle_is_not_flagged():
    t = times(20.0)
    alpha_cmd = np.where(t >= 2.0, 10.0, 0.0)
    alpha = damped_step(t, 2.0, 10.0, zeta=0.5, wn=3.0)
    elevator = -0.5 * (alpha_cmd - alpha)  # the command that flies it: decays too
    commands = np.column_stack([alpha_cmd, 0 * t, 0 * t])
    out = judge(t, {"alpha": alpha - alpha_cmd}, commands, {"elevator": elevator})
    assert out["settling_basis"] == "last_command_change"
    assert out["commands_quiet_from_s"] == pytest.approx(2.0)
    assert 0 < out["alpha_settle_time_s"] < SETTLE_TIME_S
    assert out["beta_settle_time_s"] == 0.0
    assert out["settled"] is True
    assert out["unstable"] is False and out["unstable_reason"] is None


def test_a_slow_settle_is_not_settled_but_not_unstable():
    t = times(20.0)
    e = 5.0 * np.exp(-t / 3.0)  # below 1 deg only after 4.8 s
    out = judge(t, {"alpha": e}, np.zeros((len(t), 3)))
    assert out["alpha_settle_time_s"] == pytest.approx(3.0 * math.log(5.0), abs=DT)
    assert out["settled"] is False
    assert out["unstable"] is False


def test_a_surface_command_square_waving_between_the_stops_is_unstable():
    t = times(20.0)
    aileron = np.where(np.sin(2 * np.pi * 1.0 * t) >= 0, 20.0, -20.0)  # on the stops, 1 Hz
    aileron[-1] = 0.0  # not on a stop in the last frame: the swings alone flag it
    out = judge(t, surfaces={"aileron": aileron})
    assert out["aileron_final_cmd_swings"] >= 2 * FINAL_WINDOW_S - 1
    assert out["aileron_final_cmd_ptp_deg"] == 40.0
    assert out["settled"] is True  # the errors are zero: the flag comes from the surface
    assert out["unstable"] is True
    assert out["unstable_reason"].startswith("aileron command oscillates (")


def test_a_constant_amplitude_error_oscillation_is_unstable():
    t = times(20.0)
    beta_err = 1.5 * np.sin(2 * np.pi * 0.8 * t)  # +-1.5 deg: swings of 3 deg (>= 2)
    out = judge(t, {"beta": beta_err}, np.zeros((len(t), 3)))
    assert out["beta_final_err_swings"] >= MIN_SWINGS
    assert out["settled"] is False
    assert out["unstable"] is True and "beta error oscillates" in out["unstable_reason"]


def test_an_error_oscillation_just_below_the_swing_amplitude_is_not_unstable():
    t = times(20.0)
    beta_err = 0.999 * np.sin(2 * np.pi * 0.8 * t)
    out = judge(t, {"beta": beta_err}, np.zeros((len(t), 3)))
    assert out["beta_final_err_swings"] == 0
    assert out["settled"] is True and out["unstable"] is False


def test_swings_at_the_boundary():
    """Edges of 6 deg on the rudder (travel 60 deg: swings from 6 deg count), one
    every 0.5 s inside the final window: MIN_SWINGS - 1 are not a limit cycle."""
    t = times(20.0)
    for n, flagged in ((MIN_SWINGS - 1, False), (MIN_SWINGS, True)):
        rudder = np.zeros_like(t)
        for j in range(n):
            rudder[t >= 16.5 + 0.5 * j - 1e-9] = 6.0 * ((j + 1) % 2)
        out = judge(t, surfaces={"rudder": rudder})
        assert out["rudder_final_cmd_swings"] == n
        assert out["unstable"] is flagged
    out = judge(t, surfaces={"rudder": np.where((t > 16.2) & (np.sin(8 * t) > 0), 5.999, 0.0)})
    assert out["rudder_final_cmd_swings"] == 0 and out["unstable"] is False


def test_a_command_sitting_on_a_stop_at_the_end_is_unstable():
    t = times(20.0)
    rudder = np.clip((t - 15.0) * 10.0, 0.0, 30.0)  # ramps onto the +30 deg stop
    out = judge(t, surfaces={"rudder": rudder})
    assert out["rudder_final_cmd_swings"] == 1
    assert out["unstable"] is True
    assert out["unstable_reason"] == ("rudder command at 30.0 deg in the last frame, on or "
                                      "beyond a stop (travel [-30, 30] deg)")
    just_off = judge(t, surfaces={"rudder": np.minimum(rudder, 30.0 - 1e-3)})
    assert just_off["unstable"] is False


def test_issue10_a_departure_that_does_not_oscillate_is_unstable():
    """A deep stall after the roll (held-out envelope sample 97 of the GRBFN before the
    check existed): alpha climbs to 60 deg at full nose-down elevator and is still 39 deg
    off in the final window, with no swing and no command on a stop in the last frame."""
    t = times(27.0)
    alpha_err = np.interp(t, [0, 13, 19, 23, 26, 27], [0, 3, 55, 39, -2, -1])
    elevator = np.where((t > 13) & (t < 26), 25.0, 0.0)
    out = judge(t, {"alpha": alpha_err}, np.zeros((len(t), 3)), {"elevator": elevator})
    assert out["alpha_final_err_swings"] < MIN_SWINGS
    assert out["unstable"] is True
    assert out["unstable_reason"].startswith("alpha error reaches 39.0 deg in the final 4 s, "
                                             "beyond 5 deg: departed from the command")


def test_issue10_departure_threshold_is_five_times_the_settling_threshold():
    t = times(20.0)
    for name, threshold in ERROR_THRESHOLDS.items():
        limit = DEPARTURE_FACTOR * threshold
        below = judge(t, {name: np.full_like(t, limit * (1 - 1e-9))}, np.zeros((len(t), 3)))
        assert below["settled"] is False and below["unstable"] is False  # an offset
        at = judge(t, {name: np.full_like(t, -limit)}, np.zeros((len(t), 3)))
        assert at["unstable"] is True and "departed from the command" in at["unstable_reason"]
        nan = judge(t, {name: np.where(t > 19, np.nan, 0.0)}, np.zeros((len(t), 3)))
        assert nan["unstable"] is True


def test_commands_active_to_the_end_judge_the_final_window():
    t = times(20.0)
    alpha_cmd = np.where(t < 18.0, 25.0 * np.minimum(t / 3.0, 1.0), 0.0)
    commands = np.column_stack([alpha_cmd, 0 * t, 0 * t])
    error = np.where(t >= 20.0 - FINAL_WINDOW_S, 0.5, 3.0)
    out = judge(t, {"alpha": error}, commands)
    assert out["settling_basis"] == "final_window"
    assert out["commands_quiet_from_s"] == pytest.approx(18.0)
    assert out["final_window_start_s"] == pytest.approx(20.0 - FINAL_WINDOW_S)
    assert out["alpha_settle_time_s"] is None
    assert out["alpha_final_err_max_deg"] == 0.5
    assert out["settled"] is True
    out = judge(t, {"alpha": np.where(t >= 19.0, 0.5, 1.0)}, commands)  # = 1 deg in the window
    assert out["settled"] is False and out["unstable"] is False


def test_the_quiet_time_needed_for_settling_from_the_last_change():
    t = times(20.0)
    needed = SETTLE_TIME_S + FINAL_WINDOW_S
    for quiet_s, basis in ((20.0 - needed, "last_command_change"),
                           (20.0 - needed + 0.05, "final_window")):
        commands = np.column_stack([np.where(t >= quiet_s - 1e-9, 1.0, 0.0), 0 * t, 0 * t])
        assert judge(t, commands=commands)["settling_basis"] == basis


def test_settling_keys_match_the_judged_keys():
    t = times(5.0)
    assert tuple(judge(t, commands=np.zeros((len(t), 3)))) == settling_keys()


# ------------------------------------------------------------------- runs
STEP = """
name: alpha-step
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 9
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [1, 8]]}
  beta_deg: 0
  mu_dot_dps: 0
"""


@pytest.fixture(scope="module")
def design():
    return design_for(scenario_simulation(load_scenario(ISSUE10)), ControllerSettings().design)


def new_keys() -> list[str]:
    cmd = [f"{s}_cmd_{m}" for s in SURFACES
           for m in ("max_abs_deg", "position_limit_frac", "rate_limit_frac", "limit_frac")]
    return cmd + list(settling_keys())


def test_a_stable_p_run_has_the_new_keys_and_is_not_flagged(design, tmp_path):
    path = tmp_path / "step.yaml"
    path.write_text(STEP)
    result = run_scenario(load_scenario(path), make_controller("p", design))
    summary = result.summary()
    for key in new_keys():
        assert key in summary, key
    assert summary["settling_basis"] == "last_command_change"
    assert summary["commands_quiet_from_s"] == pytest.approx(1.0)
    assert summary["unstable"] is False and summary["unstable_reason"] is None
    assert summary["diverged"] is False
    for s in SURFACES:
        assert summary[f"{s}_cmd_max_abs_deg"] == pytest.approx(
            np.max(np.abs(result.column(f"{s}_cmd_deg"))))
        assert summary[f"{s}_cmd_limit_frac"] == 0.0


def test_open_loop_commands_come_from_the_runner_and_nothing_is_judged():
    result = run_scenario(load_scenario(ROOT / "scenarios" / "doublet.yaml"))
    summary = result.summary()
    assert all(summary[key] is None for key in settling_keys())
    elevator = result.info["surface_cmd_deg"]["elevator"]
    assert len(elevator) == len(result.data)
    assert summary["elevator_cmd_max_abs_deg"] == pytest.approx(np.max(np.abs(elevator)))
    # the doublet's steps move the command 2 and 4 deg in one frame: beyond 60 deg/s
    assert summary["elevator_cmd_rate_limit_frac"] == pytest.approx(3 / len(result.data))
    assert summary["elevator_cmd_position_limit_frac"] == 0.0


def test_a_result_without_commanded_surfaces_reports_null():
    result = run_scenario(load_scenario(ROOT / "scenarios" / "doublet.yaml"))
    del result.info["surface_cmd_deg"]
    summary = result.summary()
    assert summary["aileron_cmd_limit_frac"] is None and summary["unstable"] is None


def test_issue10_grbf_limit_cycle_flagged_unstable(design):
    """Issue 10: after the roll the GRBFN's aileron command swings far past its
    +-20 deg stops (the position, lagging, never within 1e-6 of them); it must be
    flagged unstable, and P on the same maneuver must not."""
    scenario = load_scenario(ISSUE10)
    settings = scenario.controller  # learning rate 0.06 (the file says why)
    grbf = run_scenario(scenario, make_controller("grbf", design, settings,
                                                  sim=scenario_simulation(scenario))).summary()
    p = run_scenario(scenario, make_controller("p", design)).summary()
    assert grbf["complete"] and not grbf["diverged"]
    assert grbf["unstable"] is True
    assert grbf["aileron_final_cmd_swings"] >= MIN_SWINGS
    assert grbf["aileron_final_cmd_ptp_deg"] > 40.0  # stop to stop and beyond
    assert grbf["aileron_cmd_position_limit_frac"] > 0.15
    assert "aileron command oscillates" in grbf["unstable_reason"]
    assert grbf["settled"] is False
    assert p["complete"] and p["unstable"] is False and p["unstable_reason"] is None
    assert p["aileron_cmd_limit_frac"] == 0.0


def test_issue10_nfc_run_prints_why_the_run_is_unstable(tmp_path, capsys):
    from nfc.cli import main

    assert main(["run", str(ISSUE10), "--out", str(tmp_path / "grbf"), "--controller",
                 "grbf"]) == 0
    out = capsys.readouterr().out
    assert "\n  unstable: " in out and "aileron command oscillates" in out
    assert main(["run", str(ISSUE10), "--out", str(tmp_path / "p"), "--controller", "p"]) == 0
    assert "unstable" not in capsys.readouterr().out


def test_issue10_a_run_stopped_early_reports_a_finite_command_peak_to_peak():
    """A run that leaves the data has no command in its last frame (NaN): the final
    window's peak-to-peak is that of the commands it has, not NaN (tuning doublet 35
    of the seventeenth search's defaults read "peak-to-peak nan deg" and wrote null)."""
    t = times(20.0)
    elevator = np.where(np.sin(2 * np.pi * 1.5 * t) > 0, 8.0, -8.0)
    elevator[-1] = np.nan
    out = judge(t, surfaces={"elevator": elevator})
    assert out["elevator_final_cmd_ptp_deg"] == 16.0
    assert out["unstable"] is True
    assert "peak-to-peak 16.0 deg" in out["unstable_reason"]
    assert judge(t, surfaces={"elevator": np.full_like(t, np.nan)}
                 )["elevator_final_cmd_ptp_deg"] == 0.0


def test_issue34_summaries_of_controllers_without_a_network_have_no_network_keys(tmp_path):
    import json

    from nfc.io.output import write_run
    from nfc.resources import scenario_path

    scenario = load_scenario(Path(__file__).parents[1] / "data" / "maneuvers" / "short_roll.yaml")
    sim = scenario_simulation(scenario)
    design = design_for(sim, scenario.controller.design)
    written = {}
    for name in ("p", "p_inner", "p_sched", "grbf"):
        controller = make_controller(name, design, scenario.controller, sim=sim)
        write_run(run_scenario(scenario, controller), tmp_path / name)
        written[name] = json.loads((tmp_path / name / "summary.json").read_text())
    write_run(run_scenario(load_scenario(scenario_path("doublet"))), tmp_path / "none")
    written["none"] = json.loads((tmp_path / "none" / "summary.json").read_text())
    for name in ("none", "p", "p_inner", "p_sched"):
        assert "neurons_final" not in written[name], name
    assert written["grbf"]["neurons_final"] >= 1

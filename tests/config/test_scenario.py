"""Tests of nfc.config.scenario: the sample scenario files, every kind of error, trim resolution."""

from pathlib import Path

import pytest
from error_cases import marked_line

from nfc.control.commands import CommandProfile
from nfc.control.settings import (MAX_NEURONS, MAX_WEIGHT, MAX_WINDOW, ControllerSettings,
                                  settings_with)
from nfc.errors import ScenarioError
from nfc.config.scenario import (
    MAX_DURATION_S,
    TRIM,
    InitialCondition,
    ScenarioProfile,
    load_scenario,
    parse_scenario,
)
from nfc.io.yamlio import load_yaml

from nfc.resources import SCENARIO_ROOT

DATA = Path(__file__).parents[1] / "data" / "scenarios"
VALID = DATA / "valid"
INVALID = DATA / "invalid"


# --------------------------------------------------------------------------
# Valid files


def test_doublet_parses():
    scenario = load_scenario(VALID / "doublet.yaml")
    assert scenario.name == "elevator-doublet"
    assert scenario.description == "optional free text"
    assert scenario.aircraft == "f16_tp1538"
    assert scenario.initial == InitialCondition(vt_mps=152.4, alt_m=1000.0, psi_deg=0.0)
    assert scenario.duration_s == 6.0
    assert scenario.source == str(VALID / "doublet.yaml")
    assert list(scenario.surfaces) == ["elevator_deg", "aileron_deg"]
    assert scenario.surfaces["elevator_deg"] == ScenarioProfile(
        "step", (0.0, 1.0, 1.5, 2.0), (0.0, -2.0, 2.0, 0.0)
    )
    assert scenario.surfaces["aileron_deg"] == ScenarioProfile(
        "step", (0.0, 3.0, 3.5), (0.0, 5.0, 0.0)
    )
    assert list(scenario.commands) == ["alpha_deg", "beta_deg", "mu_dot_dps"]
    assert scenario.commands["alpha_deg"] == ScenarioProfile(
        "smooth", (0.0, 3.0, 16.0, 18.0), (TRIM, 30.0, 30.0, TRIM)
    )
    assert scenario.commands["beta_deg"] == ScenarioProfile.constant(0.0)
    assert scenario.commands["mu_dot_dps"].values == (0.0, 0.0, 30.0, 30.0, 0.0)


def test_open_loop_file_with_every_surface_and_optional_heading():
    scenario = load_scenario(VALID / "open_loop.yaml")
    assert scenario.initial == InitialCondition(vt_mps=150.0, alt_m=0.0, psi_deg=90.0)
    assert scenario.duration_s == 10.0  # written 1e1
    assert scenario.description == ""
    assert list(scenario.surfaces) == ["elevator_deg", "aileron_deg", "rudder_deg"]
    assert scenario.surfaces["rudder_deg"] == ScenarioProfile("smooth", (1.0, 2.0), (0.0, 3.0))
    assert scenario.throttle.resolve() == CommandProfile.constant(0.1)
    assert scenario.commands == {}


def test_tracking_file_has_commands_only():
    scenario = load_scenario(VALID / "tracking.yaml")
    assert scenario.surfaces == {}
    assert scenario.commands["beta_deg"] == ScenarioProfile.constant(TRIM)
    assert scenario.commands["mu_dot_dps"] == ScenarioProfile.constant(0.0)
    assert scenario.description.startswith("Hold the trimmed sideslip")


def test_minimal_file_has_neither_surfaces_nor_commands():
    scenario = load_scenario(VALID / "minimal.yaml")
    assert (scenario.surfaces, scenario.commands) == ({}, {})
    assert scenario.duration_s == 2.5


def test_where_gives_the_line_of_each_top_level_key():
    path = VALID / "doublet.yaml"
    scenario = load_scenario(path)
    assert scenario.where("aircraft") == f"{path}:4"
    assert scenario.where("commands") == f"{path}:10"
    assert scenario.where("nonexistent") == f"{path}:2"  # start of the scenario mapping


def test_profiles_remember_where_they_were_written():
    path = VALID / "doublet.yaml"
    scenario = load_scenario(path)
    assert scenario.surfaces["aileron_deg"].location == f"{path}:9"
    assert scenario.commands["alpha_deg"].location == f"{path}:11"


def test_parse_scenario_takes_an_already_loaded_mapping():
    path = VALID / "minimal.yaml"
    assert parse_scenario(load_yaml(path), path) == load_scenario(path)


# --------------------------------------------------------------------------
# Trim resolution and constants


def test_trim_resolution_replaces_every_trim_value():
    alpha = load_scenario(VALID / "doublet.yaml").commands["alpha_deg"]
    assert alpha.uses_trim
    resolved = alpha.resolve(trim_value=2.5)
    assert resolved == CommandProfile("smooth", (0.0, 3.0, 16.0, 18.0), (2.5, 30.0, 30.0, 2.5))
    assert [resolved.value(t_s) for t_s in (0.0, 10.0, 20.0)] == [2.5, 30.0, 2.5]


def test_trim_constant_resolves_to_a_constant_profile():
    beta = load_scenario(VALID / "tracking.yaml").commands["beta_deg"]
    assert beta.resolve(-0.25) == CommandProfile.constant(-0.25)


def test_plain_number_becomes_a_constant_profile():
    elevator = load_scenario(VALID / "open_loop.yaml").surfaces["elevator_deg"]
    assert not elevator.uses_trim
    command = elevator.resolve()
    assert command == CommandProfile.constant(-0.5)
    assert command.value(0.0) == command.value(1e3) == -0.5


def test_profile_without_trim_ignores_the_trim_value():
    mu_dot = load_scenario(VALID / "doublet.yaml").commands["mu_dot_dps"]
    assert mu_dot.resolve(7.0) == mu_dot.resolve()


def test_resolving_trim_without_a_trim_value_is_an_error():
    path = VALID / "doublet.yaml"
    alpha = load_scenario(path).commands["alpha_deg"]
    with pytest.raises(ScenarioError) as info:
        alpha.resolve()
    assert str(info.value) == f"{path}:11: profile uses 'trim' but no trim value was given"


# --------------------------------------------------------------------------
# Invalid files: each marks the line of its error with "# <- error"

INVALID_CASES = {
    "unknown_top_key.yaml": "unknown key 'durations_s' in scenario (expected one of: aircraft, commands, "
    "controller, description, duration_s, faults, initial, name, substeps, surfaces, throttle)",
    "missing_name.yaml": "missing key 'name' in scenario",
    "unknown_initial_key.yaml": "unknown key 'gamma_deg' in initial (expected one of: alt_m, psi_deg, vt_mps)",
    "missing_alt.yaml": "missing key 'alt_m' in initial",
    "initial_not_mapping.yaml": "'initial' must be a mapping of keys, got 152.4",
    "zero_speed.yaml": "'initial.vt_mps' must be > 0, got 0",
    "negative_altitude.yaml": "'initial.alt_m' must be >= 0, got -5",
    "bool_altitude.yaml": "'initial.alt_m' must be a finite number, got true",
    "negative_duration.yaml": "'duration_s' must be > 0, got -1",
    "duration_string.yaml": "'duration_s' must be a finite number, got '6 s'",
    "name_not_string.yaml": "'name' must be a string, got 42",
    "unknown_surface.yaml": "unknown key 'flap_deg' in surfaces (expected one of: aileron_deg, elevator_deg, "
    "rudder_deg)",
    "unknown_command.yaml": "unknown key 'theta_deg' in commands (expected one of: alpha_deg, beta_deg, mu_dot_dps)",
    "surfaces_not_mapping.yaml": "'surfaces' must be a mapping of keys, got ['elevator_deg']",
    "channel_bad_value.yaml": "'commands.alpha_deg' must be a number, 'trim' or a profile {interp: ..., points: ...}, got 'up'",
    "trim_in_surfaces.yaml": "'surfaces.elevator_deg.points[1][1]' cannot be 'trim': surfaces are "
    "offsets added to the trim settings",
    "unknown_profile_key.yaml": "unknown key 'point' in surfaces.elevator_deg (expected one of: interp, "
    "points)",
    "missing_points.yaml": "missing key 'points' in commands.alpha_deg",
    "bad_interp.yaml": "'commands.alpha_deg.interp' must be one of: step, linear, smooth; got 'cubic'",
    "empty_points.yaml": "'commands.alpha_deg.points' must have at least 1 item, got []",
    "decreasing_times.yaml": "'surfaces.elevator_deg.points[2]' at 1.5 s is not after points[1] at "
    "2 s: times must strictly increase",
    "equal_times.yaml": "'commands.mu_dot_dps.points[2]' at 2 s is not after points[1] at 2 s: times "
    "must strictly increase",
    "point_not_pair.yaml": "'surfaces.elevator_deg.points[1]' must be a point [time_s, value], got "
    "[1, 2, 3]",
    "point_not_list.yaml": "'surfaces.elevator_deg.points[0]' must be a point [time_s, value], got 0",
    "point_time_not_number.yaml": "'surfaces.aileron_deg.points[1][0]' must be a finite number, got "
    "'one'",
    "point_negative_time.yaml": "'surfaces.aileron_deg.points[0][0]' must be >= 0, got -1",
    "point_value_not_number.yaml": "'commands.alpha_deg.points[1][1]' must be a finite number or "
    "'trim', got 'thirty'",
    "duplicate_key.yaml": "duplicate key 'aircraft' (first defined at line 3)",
    "syntax_error.yaml": "invalid YAML: mapping values are not allowed here",
    "top_level_list.yaml": "the top level must be a mapping of keys, got [{'name': 'doublet', 'aircraft': 'f16_tp1538'}]",
    "empty.yaml": "file is empty, expected a mapping of keys",
}


def test_every_invalid_file_has_a_case():
    assert sorted(path.name for path in INVALID.glob("*.yaml")) == sorted(INVALID_CASES)


@pytest.mark.parametrize("file_name", sorted(INVALID_CASES))
def test_invalid_file_gives_located_one_line_message(file_name):
    path = INVALID / file_name
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == f"{path}:{marked_line(path)}: {INVALID_CASES[file_name]}"


def test_missing_scenario_file_is_a_scenario_error(tmp_path):
    with pytest.raises(ScenarioError, match="absent.yaml: cannot read file"):
        load_scenario(tmp_path / "absent.yaml")


def test_resolving_trim_of_a_profile_built_in_code_is_an_error():
    with pytest.raises(ScenarioError) as info:
        ScenarioProfile.constant(TRIM).resolve()
    assert str(info.value) == "profile uses 'trim' but no trim value was given"


def test_issue7_reading_a_scenario_imports_no_jsbsim_or_numba():
    """The config layer reads files without loading the simulation or the compiler."""
    import subprocess
    import sys

    code = ("import sys, nfc.config.scenario as s, nfc.config.sweepfile\n"
            "s.load_scenario(sys.argv[1])\n"
            "print(sorted(m for m in ('jsbsim', 'numba', 'scipy', 'matplotlib') "
            "if m in sys.modules))")
    out = subprocess.run([sys.executable, "-c", code, str(SCENARIO_ROOT / "stability_axis_roll.yaml")],
                         capture_output=True, text=True, check=True).stdout
    assert out.strip() == "[]"


# --------------------------------------------------------------------------
# Issue 8: values that were accepted but wrong, refused with one located line

SCENARIO_HEAD = """\
name: limits
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 6
"""


def located_error_of(tmp_path, body: str, head: str = SCENARIO_HEAD) -> ScenarioError:
    """The error of the scenario ``head + body``, checked to be one line at the last
    line of the file (where each case writes its offending value)."""
    path = tmp_path / "s.yaml"
    path.write_text(head + body, encoding="utf-8")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    error = info.value
    line = len((head + body).splitlines())
    assert str(error).startswith(f"{path}:{line}: "), str(error)
    assert "\n" not in str(error)
    assert (error.source, error.line) == (str(path), line)
    return error


@pytest.mark.parametrize("body, key, message", [
    ("throttle: 5\n", "throttle", "'throttle' must be within [0, 1], got 5"),
    ("throttle: {interp: linear, points: [[0, trim], [1, 1.5]]}\n", "throttle.points[1][1]",
     "'throttle.points[1][1]' must be within [0, 1], got 1.5"),
    ("throttle: -0.1\n", "throttle", "must be within [0, 1], got -0.1"),
])
def test_issue8_throttle_outside_0_to_1_is_refused_not_clipped(tmp_path, body, key, message):
    error = located_error_of(tmp_path, body)
    assert message in str(error) and error.key.startswith(key.split(".")[0])


def test_issue8_duration_beyond_the_limit_is_refused(tmp_path):
    head = SCENARIO_HEAD.replace("duration_s: 6\n", "")
    error = located_error_of(tmp_path, "duration_s: 1e9\n", head)
    assert str(error).endswith(f"'duration_s' must be <= {MAX_DURATION_S:g}, got 1000000000.0")
    assert error.key == "duration_s"


@pytest.mark.parametrize("body, key, problem", [
    ("controller:\n  design: {vt_mps: 0}\n", "controller.design.vt_mps", "must be > 0, got 0"),
    ("controller:\n  input_scale: [30, -10, 30, 15, 10, 30]\n", "controller.input_scale[1]",
     "must be > 0, got -10"),
    ("controller:\n  grbf: {min_width: 0.6, initial_width: 0.5}\n", "controller.grbf",
     "min_width (0.6) must not exceed initial_width (0.5)"),
    ("controller:\n  design: {Q_lyapunov: [1, -30, 3, 1, 30]}\n",
     "controller.design.Q_lyapunov[1]", "must be > 0, got -30"),
    ("controller:\n  grbf: {max_neurons: 1e9}\n", "controller.grbf.max_neurons",
     f"must be <= {MAX_NEURONS}, got 1000000000.0"),
    ("controller:\n  grbf: {window: 1e12}\n", "controller.grbf.window",
     f"must be <= {MAX_WINDOW}, got 1000000000000.0"),
    ("controller:\n  design: {Q: [1e308, 10, 1, 0.1, 0.1]}\n", "controller.design.Q[0]",
     f"must be <= {MAX_WEIGHT:g}, got 1e+308"),
    ("controller:\n  grbf: {learning_rate: '0.01'}\n", "controller.grbf.learning_rate",
     "must be a finite number, got '0.01'"),
])
def test_issue8_controller_settings_are_refused_at_their_line(tmp_path, body, key, problem):
    """The settings model refused these; they now reach the user as file:line one-liners
    naming the setting (including the design point, controller: {design: {vt_mps: 0}})."""
    error = located_error_of(tmp_path, body)
    assert error.key == key
    assert str(error).endswith(problem), str(error)


def test_issue7_the_controller_block_is_applied_over_the_defaults(tmp_path):
    path = tmp_path / "s.yaml"
    path.write_text(SCENARIO_HEAD + "controller:\n  design: {vt_mps: 50}\n  grbf: {window: 20.0}\n",
                    encoding="utf-8")
    settings = load_scenario(path).controller
    assert settings == settings_with({"design": {"vt_mps": 50.0}, "grbf": {"window": 20}})
    assert isinstance(settings.grbf.window, int)
    assert load_scenario(VALID / "minimal.yaml").controller == ControllerSettings()


def test_issue10_a_maneuver_writes_commands_throttle_and_duration(tmp_path):
    from nfc.config.maneuver import StabilityAxisRoll

    path = tmp_path / "roll.yaml"
    path.write_text("name: r\naircraft: f16_tp1538\ninitial: {vt_mps: 150, alt_m: 2000}\n"
                    "maneuver: {alpha_deg: 20, mu_dot_dps: 45, roll_deg: 270, shape: sharp,\n"
                    "           throttle: trim}\n")
    scenario = load_scenario(path)
    m = StabilityAxisRoll(alpha_deg=20, mu_dot_dps=45, roll_deg=270, shape="sharp",
                          throttle="trim")
    assert scenario.maneuver == m and scenario.duration_s == m.times_s()["end"]
    assert scenario.commands["mu_dot_dps"].interp == "linear"
    assert scenario.commands["mu_dot_dps"].values == (0.0, 0.0, 45.0, 45.0, 0.0)
    assert scenario.throttle.values == (TRIM,)
    assert scenario.where("commands") == f"{path}:4"


@pytest.mark.parametrize("extra, message", [
    ("duration_s: 5\n", "'duration_s' cannot be given with 'maneuver'"),
    ("commands: {beta_deg: 0}\n", "'commands' cannot be given with 'maneuver'"),
])
def test_issue10_a_maneuver_refuses_what_it_writes(tmp_path, extra, message):
    path = tmp_path / "roll.yaml"
    path.write_text("name: r\naircraft: f16_tp1538\ninitial: {vt_mps: 150, alt_m: 2000}\n"
                    "maneuver: {roll_deg: 90}\n" + extra)
    with pytest.raises(ScenarioError, match=rf"^{path}:5: {message}"):
        load_scenario(path)

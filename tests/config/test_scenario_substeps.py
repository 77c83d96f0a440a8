"""Issue 9: a scenario's ``substeps:`` and the sweep parameter ``substeps``.

A scenario may set the JSBSim integration steps per frame (an integer 1..64)
over the aircraft profile's; absent, :attr:`Scenario.substeps` is None (the
profile decides).  A sweep varies it like ``duration_s``.
"""
from __future__ import annotations

import pytest

from nfc.config.scenario import load_scenario
from nfc.config.sweepfile import load_sweep
from nfc.errors import ConfigError, ScenarioError

SCENARIO = """\
name: tiny
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 1
"""


def scenario_file(tmp_path, extra: str = "", name: str = "tiny.yaml"):
    path = tmp_path / name
    path.write_text(SCENARIO + extra, encoding="utf-8")
    return path


def test_issue9_a_scenario_without_substeps_leaves_it_to_the_profile(tmp_path):
    assert load_scenario(scenario_file(tmp_path)).substeps is None


def test_issue9_a_scenario_sets_substeps(tmp_path):
    assert load_scenario(scenario_file(tmp_path, "substeps: 4\n")).substeps == 4
    assert load_scenario(scenario_file(tmp_path, "substeps: 64\n")).substeps == 64


@pytest.mark.parametrize("written, problem", [
    ("0", "must be >= 1, got 0"),
    ("65", "must be <= 64, got 65"),
    ("1.5", "must be an integer, got 1.5"),
    ("two", "must be an integer, got 'two'"),
])
def test_issue9_an_invalid_scenario_substeps_is_one_line_at_its_line(tmp_path, written, problem):
    path = scenario_file(tmp_path, f"substeps: {written}\n")
    with pytest.raises(ScenarioError) as info:
        load_scenario(path)
    assert str(info.value) == f"{path}:5: 'substeps' {problem}"  # the fifth line of the file


def sweep_file(tmp_path, values: str):
    scenario_file(tmp_path, "commands: {alpha_deg: trim}\n", "base.yaml")
    path = tmp_path / "sweep.yaml"
    path.write_text("name: substeps\nbase: base.yaml\ncontrollers: [p]\nparameters:\n"
                    f"  substeps: {{values: {values}}}\n", encoding="utf-8")
    return path


def test_issue9_a_sweep_varies_substeps(tmp_path):
    sweep = load_sweep(sweep_file(tmp_path, "[1, 2, 8]"))
    assert [s.scenario.substeps for s in sweep.samples] == [1, 2, 8]
    assert [s.values["substeps"] for s in sweep.samples] == [1, 2, 8]


def test_issue9_a_sweep_refuses_a_fractional_substeps_naming_the_sample(tmp_path):
    path = sweep_file(tmp_path, "[2, 4.5]")
    with pytest.raises(ConfigError) as info:
        load_sweep(path)
    assert str(info.value) == (f"{path}:5: sample 1: substeps = 4.5: {tmp_path / 'base.yaml'}:1: "
                               "'substeps' must be an integer, got 4.5")

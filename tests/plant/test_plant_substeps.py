"""Issue 9: the profile's ``substeps`` and the driver's precedence.

A profile's ``substeps`` (an integer 1..64, default 1) is the aircraft's
default integration; ``Simulation(..., substeps=N)`` overrides it.  JSBSim's
own step (``fdm.get_delta_t()``) must be the frame time divided by the value
in force, and a bad value is one line at the profile's line naming the key.
"""
from __future__ import annotations

import numpy as np
import pytest

from nfc.control.commands import CommandProfile
from nfc.errors import ConfigError, ProfileError
from nfc.plant.profile import AIRCRAFT_ROOT, MAX_SUBSTEPS, load_profile
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim

F16_YAML = AIRCRAFT_ROOT / "f16_tp1538.yaml"


def profile_with(tmp_path, line: str):
    """The shipped F-16 profile with its ``substeps:`` line replaced by ``line``
    (dropped if empty), written to ``tmp_path``; (path, 1-based line number of it)."""
    lines = F16_YAML.read_text(encoding="utf-8").splitlines()
    index = lines.index("substeps: 1")
    lines[index:index + 1] = [line] if line else []
    text = "\n".join(lines).replace("aircraft_dir: .", f"aircraft_dir: {AIRCRAFT_ROOT}") + "\n"
    path = tmp_path / "f16_custom.yaml"
    path.write_text(text, encoding="utf-8")
    return path, index + 1


def test_issue9_the_limit_is_64():
    assert MAX_SUBSTEPS == 64


def test_issue9_shipped_profiles_integrate_one_step_per_frame():
    # aircraft/f16_tp1538.yaml says so explicitly; the c172x keeps the default
    assert "\nsubsteps: 1\n" in F16_YAML.read_text(encoding="utf-8")
    assert "substeps" not in (AIRCRAFT_ROOT / "c172x.yaml").read_text(encoding="utf-8")
    assert load_profile("f16_tp1538").substeps == 1
    assert load_profile("c172x").substeps == 1


def test_issue9_a_profile_without_substeps_defaults_to_one(tmp_path):
    path, _ = profile_with(tmp_path, "")
    assert load_profile(path).substeps == 1


def test_issue9_simulation_takes_the_profiles_substeps_unless_given(tmp_path):
    path, _ = profile_with(tmp_path, "substeps: 3")
    assert load_profile(path).substeps == 3
    sim = Simulation(path)
    assert sim.substeps == 3
    assert sim.fdm.get_delta_t() == pytest.approx(0.01 / 3, rel=1e-12)
    given = Simulation(path, substeps=2)
    assert given.substeps == 2
    assert given.fdm.get_delta_t() == pytest.approx(0.005, rel=1e-12)
    assert Simulation("f16_tp1538").fdm.get_delta_t() == pytest.approx(0.01, rel=1e-12)


def test_issue9_a_whole_float_is_an_integer(tmp_path):
    path, _ = profile_with(tmp_path, "substeps: 4.0")
    assert load_profile(path).substeps == 4


@pytest.mark.parametrize("written, problem", [
    ("0", "must be >= 1, got 0"),
    ("65", "must be <= 64, got 65"),
    ("1.5", "must be an integer, got 1.5"),
    ("two", "must be an integer, got 'two'"),
    ("true", "must be an integer, got true"),
])
def test_issue9_an_invalid_profile_substeps_is_one_line_at_its_line(tmp_path, written, problem):
    path, line = profile_with(tmp_path, f"substeps: {written}")
    with pytest.raises(ProfileError) as info:
        load_profile(path)
    assert str(info.value) == f"{path}:{line}: 'substeps' {problem}"
    assert info.value.line == line and info.value.key == "substeps"


@pytest.mark.parametrize("value", [0, 65, 1.5, "two", True])
def test_issue9_simulation_refuses_an_invalid_substeps(value):
    with pytest.raises(ConfigError, match="substeps must be an integer from 1 to 64, got "):
        Simulation("f16_tp1538", substeps=value)


#: Offsets from the trim [deg], steps far beyond what the actuators follow at their rate limits.
DOUBLETS = (CommandProfile("step", (0.0, 0.5, 1.0, 1.5), (0.0, -5.0, 5.0, 0.0)),
            CommandProfile("step", (0.0, 1.0, 1.3), (0.0, 10.0, -10.0)),
            CommandProfile("step", (0.0, 2.0, 2.2), (0.0, 10.0, 0.0)))
SURFACES = ("elevator_deg", "aileron_deg", "rudder_deg")


def _positions(substeps: int) -> np.ndarray:
    """Surface positions at the frame times over 3 s of :data:`DOUBLETS` (frames x 3)."""
    sim = Simulation("f16_tp1538", substeps=substeps)
    c = trim(sim, 152.4, 1000.0).controls
    times = np.arange(301) * sim.dt_s
    inputs = np.column_stack([t0 + p.sample(times)[0] for t0, p in
                              zip((c.elevator_deg, c.aileron_deg, c.rudder_deg), DOUBLETS)])
    columns = [sim.output_names.index(name) for name in SURFACES]
    row = np.empty(len(sim.output_names))
    out = np.empty((len(times) - 1, 3))
    for k in range(len(times) - 1):
        sim.set_surfaces(*inputs[k])
        sim.step()
        sim.read(row)
        out[k] = row[columns]
    return out


def test_issue9_surface_positions_at_the_frame_times_do_not_depend_on_substeps():
    """The actuators are solved exactly over each JSBSim step for the command held
    over it (scripts/generate_f16_tp1538.py, rate_limited_actuator): N steps of
    dt/N compose to the solution over dt, so only rounding differs."""
    one = _positions(1)
    assert np.ptp(one[:, 1]) > 15  # the aileron ramps at its rate limit
    for substeps in (4, 7):
        assert np.max(np.abs(_positions(substeps) - one)) < 1e-9, substeps

"""Tests of nfc.plant.profile: the shipped aircraft profiles, every kind of invalid profile,
profiles the JSBSim model cannot satisfy, and the surface unit mappings.

Expectations come from the model specification (/work/shared/nasa_tp1538/README.md:
actuators, breakpoints) and from the profile format documented in nfc/plant/profile.py
(``norm`` = JSBSim's zero-centred ``aerosurface_scale``), not from the code's output.
"""
from __future__ import annotations

import logging
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

from nfc.errors import ConfigError, ProfileError
from nfc.plant.profile import (
    AIRCRAFT_ROOT,
    SURFACE_NAMES,
    Surface,
    available_profiles,
    load_profile,
)
from nfc.plant.sim import Simulation
from nfc.units import LBF_N


# --------------------------------------------------------------------------
# Shipped profiles


def test_available_profiles_lists_the_shipped_ones():
    names = available_profiles()
    assert "f16_tp1538" in names
    assert "c172x" in names
    assert names == sorted(names)
    # exactly the YAML files of aircraft/
    assert set(names) == {p.stem for p in AIRCRAFT_ROOT.glob("*.yaml")}


def test_f16_profile_matches_the_model_spec():
    p = load_profile("f16_tp1538")
    assert p.name == "f16_tp1538"
    assert p.model == "f16_tp1538"
    assert p.source == AIRCRAFT_ROOT / "f16_tp1538.yaml"
    assert (p.aircraft_dir / p.model / f"{p.model}.xml").is_file()
    assert set(p.surfaces) == set(SURFACE_NAMES)
    # README "Control actuators (first order, 20.2 rad/s)": limits and rate limits
    readme = {"elevator": (25.0, 60.0), "aileron": (20.0, 80.0), "rudder": (30.0, 120.0)}
    for name, (limit, rate) in readme.items():
        s = p.surfaces[name]
        assert s.limits_deg == (-limit, limit), name
        assert s.rate_limit_dps == rate, name
        assert s.lag_radps == 20.2, name
        assert s.command_unit == "deg" and s.position_unit == "deg"
    # README breakpoints: ALPHA1 -20 ... 90, BETA1 -30 ... 30
    assert p.alpha_range_deg == (-20.0, 90.0)
    assert p.beta_range_deg == (-30.0, 30.0)
    assert p.engine_steady_state is False
    assert p.readouts["thrust_n"].scale == LBF_N  # lbf -> N


def test_c172x_profile_loads_with_norm_units():
    p = load_profile("c172x")
    assert p.name == "c172x"
    assert p.aircraft_dir.name == "aircraft"  # the jsbsim wheel's stock aircraft
    assert (p.aircraft_dir / "c172x" / "c172x.xml").is_file()
    e = p.surfaces["elevator"]
    assert e.command_unit == "norm" and e.position_unit == "rad"
    assert e.norm_deg == (-28.0, 23.0)
    assert p.engine_steady_state is True
    assert set(p.fault_hooks) == {"stuck"}
    assert p.set_properties["fcs/mixture-cmd-norm"] == 1.0


def test_load_profile_by_path(tmp_path):
    path = tmp_path / "custom.yaml"
    path.write_text(base_profile())
    p = load_profile(path)
    assert p.name == "custom"
    assert p.source == path
    assert p.surfaces["elevator"].limits_deg == (-25.0, 25.0)
    assert p.surfaces["aileron"].limits_deg == (-math.inf, math.inf)  # default: unlimited
    assert p.surfaces["aileron"].rate_limit_dps is None
    assert p.alpha_range_deg == (-90.0, 90.0)  # default envelope


def test_a_profile_is_parsed_once_and_again_when_its_file_changes(tmp_path):
    """A sweep loads a simulation per run: the parse is shared, an edit is seen."""
    path = tmp_path / "custom.yaml"
    path.write_text(base_profile())
    first = load_profile(path)
    assert load_profile(path) is first
    path.write_text(base_profile().replace("name: custom", "name: edited"))  # same size
    assert load_profile(path).name == "edited"


# --------------------------------------------------------------------------
# Unknown aircraft


def test_unknown_aircraft_names_it_and_lists_the_available_ones():
    with pytest.raises(ProfileError) as info:
        load_profile("b747_nonexistent")
    message = str(info.value)
    assert "b747_nonexistent" in message
    for name in available_profiles():
        assert name in message
    assert "\n" not in message


def test_profile_error_is_a_value_error_and_a_config_error():
    with pytest.raises(ValueError):
        load_profile("no_such_aircraft")
    with pytest.raises(ConfigError):
        load_profile("no_such_aircraft")


def test_unknown_aircraft_in_simulation_is_a_profile_error():
    with pytest.raises(ProfileError, match="no_such_aircraft"):
        Simulation("no_such_aircraft")


# --------------------------------------------------------------------------
# Invalid profile files

F16_DIR = str(AIRCRAFT_ROOT)

# Block style so that every key has its own line (line numbers are asserted).
BASE = """\
name: custom
model: f16_tp1538
aircraft_dir: {aircraft_dir}
surfaces:
  elevator:
    command: fcs/elevator-cmd-deg
    position: fcs/elevator-pos-deg
    limits_deg: [-25, 25]
  aileron:
    command: fcs/aileron-cmd-deg
    position: fcs/aileron-pos-deg
  rudder:
    command: fcs/rudder-cmd-deg
    position: fcs/rudder-pos-deg
throttle: fcs/throttle-cmd-norm
fault_hooks:
  stuck: fcs/{{surface}}-stuck
"""


def base_profile(aircraft_dir: str = F16_DIR) -> str:
    return BASE.format(aircraft_dir=aircraft_dir)


def line_of(text: str, fragment: str) -> int:
    """1-based line of the (unique) line containing ``fragment``."""
    hits = [i for i, line in enumerate(text.splitlines(), 1) if fragment in line]
    assert len(hits) == 1, (fragment, hits)
    return hits[0]


def replace_line(text: str, fragment: str, new: str | None) -> str:
    """Replace the line containing ``fragment`` by ``new`` (or drop it)."""
    out = []
    for line in text.splitlines():
        if fragment in line:
            if new is not None:
                out.append(new)
        else:
            out.append(line)
    return "\n".join(out) + "\n"


def insert_after(text: str, fragment: str, new: str) -> str:
    out = []
    for line in text.splitlines():
        out.append(line)
        if fragment in line:
            out.append(new)
    return "\n".join(out) + "\n"


def _drop_rudder(text):
    return replace_line(replace_line(replace_line(text, "  rudder:", None),
                                     "fcs/rudder-cmd-deg", None), "fcs/rudder-pos-deg", None)


# (id, edit of the base text, fragment of the offending line, key named in the message)
INVALID = [
    ("unknown_key", lambda t: insert_after(t, "model: f16_tp1538", "colour: red"),
     "colour: red", "colour"),
    ("unknown_surface_key",
     lambda t: insert_after(t, "fcs/aileron-pos-deg", "    trim_tab: 3"),
     "trim_tab: 3", "trim_tab"),
    # the missing key is reported at the surfaces mapping (its first line)
    ("missing_surface", _drop_rudder, "  elevator:", "rudder"),
    ("bad_unit", lambda t: insert_after(t, "fcs/elevator-pos-deg", "    command_unit: degrees"),
     "command_unit: degrees", "command_unit"),
    # 'norm' without norm_deg: reported at the surface's mapping
    ("norm_without_norm_deg",
     lambda t: insert_after(t, "fcs/aileron-pos-deg", "    command_unit: norm"),
     "command: fcs/aileron-cmd-deg", "norm_deg"),
    ("norm_deg_not_zero_centred",
     lambda t: insert_after(t, "fcs/aileron-pos-deg",
                            "    command_unit: norm\n    norm_deg: [2, 23]"),
     "norm_deg: [2, 23]", "norm_deg"),
    ("limits_low_not_below_high",
     lambda t: replace_line(t, "limits_deg: [-25, 25]", "    limits_deg: [25, -25]"),
     "limits_deg: [25, -25]", "limits_deg"),
    ("limits_equal",
     lambda t: replace_line(t, "limits_deg: [-25, 25]", "    limits_deg: [5, 5]"),
     "limits_deg: [5, 5]", "limits_deg"),
    ("unknown_fault_hook",
     lambda t: insert_after(t, "stuck: fcs/", "  jammed: fcs/{surface}-jammed"),
     "jammed:", "jammed"),
    ("negative_rate_limit",
     lambda t: insert_after(t, "fcs/rudder-pos-deg", "    rate_limit_dps: -60"),
     "rate_limit_dps: -60", "rate_limit_dps"),
    ("zero_lag",
     lambda t: insert_after(t, "fcs/rudder-pos-deg", "    lag_radps: 0"),
     "lag_radps: 0", "lag_radps"),
    ("unknown_envelope_key",
     lambda t: t + "envelope:\n  mach: [0, 2]\n", "mach: [0, 2]", "mach"),
    ("engine_steady_state_not_bool",
     lambda t: t + "engine_steady_state: yes please\n", "engine_steady_state:",
     "engine_steady_state"),
]


def refused(tmp_path, edit, fragment) -> ProfileError:
    """The one-line error of the base profile edited by ``edit``, checked to be located
    at the line of ``fragment``."""
    text = edit(base_profile())
    path = tmp_path / "bad.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError) as info:
        load_profile(path)
    message = str(info.value)
    assert message.startswith(f"{path}:{line_of(text, fragment)}:"), message
    assert "\n" not in message
    return info.value


@pytest.mark.parametrize("edit, fragment, key", [c[1:] for c in INVALID],
                         ids=[c[0] for c in INVALID])
def test_invalid_profile_is_located(tmp_path, edit, fragment, key):
    error = refused(tmp_path, edit, fragment)
    assert key in str(error), str(error)


def test_base_profile_of_the_invalid_cases_is_valid(tmp_path):
    """The invalid cases differ from a valid file only by the edit under test."""
    path = tmp_path / "ok.yaml"
    path.write_text(base_profile())
    sim = Simulation(path)
    assert sim.profile.name == "custom"


# --------------------------------------------------------------------------
# Profiles the JSBSim model cannot satisfy


def test_missing_jsbsim_model_is_refused_when_the_simulation_is_built(tmp_path):
    text = replace_line(base_profile(), "model: f16_tp1538", "model: no_such_model")
    path = tmp_path / "nomodel.yaml"
    path.write_text(text)
    profile = load_profile(path)  # the file itself is well-formed
    assert profile.model == "no_such_model"
    with pytest.raises(ProfileError) as info:
        Simulation(path)
    message = str(info.value)
    assert "no_such_model" in message
    assert str(path) in message
    with pytest.raises(ProfileError):
        Simulation(profile)


def test_missing_aircraft_dir_is_refused(tmp_path):
    path = tmp_path / "nodir.yaml"
    path.write_text(base_profile(aircraft_dir=str(tmp_path / "nowhere")))
    with pytest.raises(ProfileError, match="f16_tp1538"):
        Simulation(path)


@pytest.mark.parametrize("fragment, wrong", [
    ("fcs/elevator-pos-deg", "fcs/elevator-position-degrees"),
    ("fcs/rudder-cmd-deg", "fcs/rudder-command"),
    ("throttle: fcs/throttle-cmd-norm", "fcs/throttle-lever"),
])
def test_property_the_model_lacks_is_named(tmp_path, fragment, wrong):
    text = base_profile()
    line = text.splitlines()[line_of(text, fragment) - 1]
    text = replace_line(text, fragment, line.replace(fragment.split(": ")[-1], wrong))
    path = tmp_path / "badprop.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError) as info:
        Simulation(path)
    assert wrong in str(info.value)
    assert "\n" not in str(info.value)


def test_readout_property_the_model_lacks_is_named(tmp_path):
    text = base_profile() + "readouts:\n  flap: {property: fcs/no-such-flap-deg}\n"
    path = tmp_path / "badreadout.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError, match="fcs/no-such-flap-deg"):
        Simulation(path)


# --------------------------------------------------------------------------
# Surface unit mappings


def test_deg_surface_is_identity():
    s = Surface("elevator", "c", "p")
    for deg in (-25.0, -0.3, 0.0, 7.5):
        assert s.to_command(deg) == deg
        assert s.from_position(deg) == deg


def test_rad_surface_converts_degrees():
    s = Surface("rudder", "c", "p", command_unit="rad", position_unit="rad")
    assert_allclose(s.to_command(180.0), math.pi, rtol=1e-15)
    assert_allclose(s.to_command(-30.0), -math.pi / 6, rtol=1e-15)
    assert_allclose(s.from_position(math.pi / 2), 90.0, rtol=1e-15)


def test_norm_surface_is_zero_centred_and_asymmetric():
    # JSBSim aerosurface_scale: -1 -> min, 0 -> 0, +1 -> max (min, max of different size)
    s = Surface("elevator", "c", "p", command_unit="norm", position_unit="norm",
                norm_deg=(-28.0, 23.0))
    assert s.to_command(23.0) == pytest.approx(1.0)
    assert s.to_command(-28.0) == pytest.approx(-1.0)
    assert s.to_command(0.0) == 0.0
    assert s.to_command(11.5) == pytest.approx(0.5)
    assert s.to_command(-14.0) == pytest.approx(-0.5)
    assert s.from_position(1.0) == pytest.approx(23.0)
    assert s.from_position(-1.0) == pytest.approx(-28.0)
    assert s.from_position(-0.25) == pytest.approx(-7.0)


@pytest.mark.parametrize("command_unit, position_unit", [
    ("deg", "deg"), ("rad", "rad"), ("norm", "norm"), ("norm", "rad"), ("rad", "deg")])
def test_command_position_round_trip(command_unit, position_unit):
    s = Surface("elevator", "c", "p", command_unit=command_unit, position_unit=position_unit,
                norm_deg=(-28.0, 23.0))
    rng = np.random.default_rng(1538)
    for deg in np.concatenate([rng.uniform(-28, 23, 50), [0.0, -28.0, 23.0]]):
        command = s.to_command(deg)
        # a perfect actuator puts the position where commanded; read it in the position unit
        if command_unit == "norm":
            lo, hi = s.norm_deg
            expected_deg = command * (hi if command >= 0 else -lo)
            assert -1.0 - 1e-12 <= command <= 1.0 + 1e-12
        elif command_unit == "rad":
            expected_deg = math.degrees(command)
        else:
            expected_deg = command
        assert_allclose(expected_deg, deg, atol=1e-12)
        position = {"deg": expected_deg, "rad": math.radians(expected_deg),
                    "norm": (expected_deg / s.norm_deg[1] if expected_deg >= 0
                             else expected_deg / -s.norm_deg[0])}[position_unit]
        assert_allclose(s.from_position(position), deg, atol=1e-12)


def test_c172x_surfaces_map_degrees_to_normalised_commands():
    p = load_profile("c172x")
    e, a, r = (p.surfaces[n] for n in SURFACE_NAMES)
    # independent arithmetic: norm = deg / hi for deg > 0, deg / |lo| for deg < 0
    assert_allclose(e.to_command(10.0), 10.0 / 23.0)
    assert_allclose(e.to_command(-10.0), -10.0 / 28.0)
    assert_allclose(a.to_command(-5.0), -5.0 / 17.5)
    assert_allclose(r.to_command(8.0), 8.0 / 16.0)
    # positions are read in radians
    assert_allclose(e.from_position(math.radians(-12.0)), -12.0)


# --------------------------------------------------------------------------
# Issue 8: every name that becomes a JSBSim property path is checked first

ISSUE8_INVALID = [
    # a fault hook may use only its documented placeholders ({surface} for stuck)
    ("hook_attribute_access", lambda t: replace_line(t, "stuck: fcs/", "  stuck: fcs/{surface.__class__}"),
     "stuck: fcs/{surface.__class__}", "fault_hooks.stuck"),
    ("hook_format_spec", lambda t: replace_line(t, "stuck: fcs/", "  stuck: fcs/{surface:>99}"),
     "stuck: fcs/{surface:>99}", "fault_hooks.stuck"),
    ("hook_other_placeholder", lambda t: replace_line(t, "stuck: fcs/", "  stuck: fcs/{term}-stuck"),
     "stuck: fcs/{term}-stuck", "fault_hooks.stuck"),
    ("hook_positional", lambda t: replace_line(t, "stuck: fcs/", "  stuck: fcs/{0}"),
     "stuck: fcs/{0}", "fault_hooks.stuck"),
    ("hook_parent_segment", lambda t: t + "  xcg_mac: aero/../../metrics/xcg-mac\n",
     "xcg_mac:", "fault_hooks.xcg_mac"),
    ("hook_space", lambda t: t + "  aero_scale: aero/scale/{term} x\naero_scale_terms: [Cmq]\n",
     "aero_scale:", "fault_hooks.aero_scale"),
    # a missing key is reported at the mapping that lacks it (the profile's first line)
    ("aero_scale_hook_without_terms", lambda t: t + "  aero_scale: aero/scale/{term}\n",
     "name: custom", "aero_scale_terms"),
    ("aero_scale_term_not_a_name",
     lambda t: t + "  aero_scale: aero/scale/{term}\naero_scale_terms: [Cmq, C mq]\n",
     "aero_scale_terms:", "aero_scale_terms[1]"),
    ("command_with_space", lambda t: replace_line(t, "fcs/elevator-cmd-deg", "    command: fcs/elevator cmd"),
     "fcs/elevator cmd", "surfaces.elevator.command"),
    ("position_parent_segment",
     lambda t: replace_line(t, "fcs/aileron-pos-deg", "    position: fcs/../fcs/aileron-pos-deg"),
     "fcs/../fcs/aileron-pos-deg", "surfaces.aileron.position"),
    ("absolute_throttle", lambda t: replace_line(t, "throttle:", "throttle: /fdm/jsbsim/fcs/throttle"),
     "throttle:", "throttle"),
    ("readout_property", lambda t: t.replace("fault_hooks:", "readouts:\n  x: {property: 'a b'}\nfault_hooks:"),
     "x: {property:", "readouts.x.property"),
    ("set_property", lambda t: t.replace("fault_hooks:", "set:\n  'fcs/x[': 1\nfault_hooks:"),
     "'fcs/x[': 1", "set.fcs/x["),
    ("model_path", lambda t: replace_line(t, "model: f16_tp1538", "model: ../f16_tp1538"),
     "model: ../f16_tp1538", "model"),
    # absurd magnitudes made numpy warn over several lines of stderr
    ("limits_absurd", lambda t: replace_line(t, "limits_deg: [-25, 25]", "    limits_deg: [-1e300, 1e300]"),
     "limits_deg: [-1e300", "surfaces.elevator.limits_deg[0]"),
    ("rate_limit_absurd", lambda t: insert_after(t, "fcs/rudder-pos-deg", "    rate_limit_dps: 1e300"),
     "rate_limit_dps: 1e300", "surfaces.rudder.rate_limit_dps"),
    ("envelope_absurd", lambda t: t + "envelope:\n  alpha_deg: [-20, 1e9]\n", "alpha_deg: [-20, 1e9]",
     "envelope.alpha_deg[1]"),
]


@pytest.mark.parametrize("edit, fragment, key", [c[1:] for c in ISSUE8_INVALID],
                         ids=[c[0] for c in ISSUE8_INVALID])
def test_issue8_property_names_and_magnitudes_are_checked_before_jsbsim(tmp_path, edit, fragment, key):
    """A profile's property names, hook patterns and limits are refused with one
    located line naming the key; JSBSim never sees them (it aborted the process on
    some, e.g. a hook '{surface.__class__}')."""
    assert refused(tmp_path, edit, fragment).key == key


ISSUE8_EXECUTIVE = [
    ("set", lambda t: t + "set: {simulation/do_linearization: 1}\n", "set:",
     "set.simulation/do_linearization"),
    ("set_indexed", lambda t: t + "set: {'simulation[0]/do_simple_trim[0]': 1}\n", "set:",
     "set.simulation[0]/do_simple_trim[0]"),
    ("command", lambda t: replace_line(t, "fcs/elevator-cmd-deg", "    command: simulation/terminate"),
     "simulation/terminate", "surfaces.elevator.command"),
    ("throttle", lambda t: replace_line(t, "throttle:", "throttle: forces/hold-down"),
     "throttle:", "throttle"),
    ("hook", lambda t: t + "  xcg_mac: simulation/write-state-file\n", "xcg_mac:",
     "fault_hooks.xcg_mac"),
    ("hook_term", lambda t: t + "  aero_scale: simulation/{term}\naero_scale_terms: [Cmq, reset]\n",
     "aero_scale:", "fault_hooks.aero_scale"),
]


@pytest.mark.parametrize("edit, fragment, key", [c[1:] for c in ISSUE8_EXECUTIVE],
                         ids=[c[0] for c in ISSUE8_EXECUTIVE])
def test_issue8_a_profile_cannot_write_jsbsim_executive_commands(tmp_path, edit, fragment, key):
    """``set: {simulation/do_linearization: 1}`` crashed the F-16's process (SIGSEGV) and
    wrote a file into the working directory for the c172x; do_simple_trim raised
    JSBSim's TrimFailureError (a traceback); write-state-file wrote into JSBSim's own
    directory; terminate, pause and hold-down silently spoilt the trim.  Refused with
    one located line, also through a hook pattern filled with a term."""
    error = refused(tmp_path, edit, fragment)
    assert f": {key!r} must not write " in str(error)
    assert "a command of JSBSim's executive" in str(error)
    assert error.key == key


def test_issue8_a_set_value_jsbsim_refuses_is_a_profile_error(tmp_path, caplog):
    """The c172x with ``propulsion/set-running: 1`` (its only engine is 0) raised JSBSim's
    LogExceptionError through the CLI (a traceback) and logged the message again on
    stderr (found by tests/test_fuzz.py)."""
    text = (AIRCRAFT_ROOT / "c172x.yaml").read_text().replace("propulsion/set-running: -1",
                                                              "propulsion/set-running: 1")
    path = tmp_path / "engine1.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError) as info:
        Simulation(path)
    assert str(info.value) == (f"{path}: set propulsion/set-running = 1: JSBSim refused it: "
                               "Tried to initialize a non-existent engine!")
    assert not [r for r in caplog.records if r.levelno >= logging.WARNING]


def test_issue8_a_state_jsbsim_refuses_to_initialise_is_a_profile_error(tmp_path):
    """A waypoint latitude beyond 90 deg in the c172x's ``set:`` made JSBSim's run_ic
    raise LogExceptionError at the first trim evaluation (a traceback); found by writing
    1e308 to each of the model's properties."""
    from nfc.plant.trim import trim

    text = (AIRCRAFT_ROOT / "c172x.yaml").read_text().replace(
        "\nset:\n", "\nset:\n  guidance/target_wp_latitude_rad: 1e308\n")
    path = tmp_path / "waypoint.yaml"
    path.write_text(text)
    with pytest.raises(ProfileError) as info:
        trim(Simulation(path), 50.0, 1000.0)
    assert str(info.value).startswith(f"{path}: JSBSim failed to initialise: Target latitude")
    assert "\n" not in str(info.value)


def test_the_f16_profile_lists_the_aero_scale_terms_of_its_model():
    """README (aircraft/f16_tp1538): the model's aero/scale/<term> factors."""
    terms = load_profile("f16_tp1538").aero_scale_terms
    assert set(terms) == {"Cxq", "Czq", "Cmq", "Cyp", "Cyr", "Clp", "Clr", "Cnp", "Cnr",
                          "Clbeta", "Cnbeta"}
    xml = (AIRCRAFT_ROOT / "f16_tp1538" / "f16_tp1538.xml").read_text(encoding="utf-8")
    assert all(f">aero/scale/{term}</property>" in xml for term in terms)

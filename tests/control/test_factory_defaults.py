"""Issue 7: one source of truth -- the library's defaults are the CLI's controller."""
from __future__ import annotations

import json

import pytest
from numpy.testing import assert_allclose

from nfc.cli import main
from nfc.control.controller import DEFAULT_INPUT_SCALE, NeuroFlightController
from nfc.control.design import design_proportional
from nfc.control.factory import DESIGN_OPTIONS, design_for, make_controller
from nfc.control.rbf import FixedRBFN, GrowingRBFN
from nfc.control.settings import DEFAULTS, ControllerSettings, settings_with
from nfc.errors import HyperParameterError
from nfc.plant.linearize import linearize
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim
from nfc.resources import SCENARIO_ROOT


def test_issue7_the_cli_flies_the_library_defaults(tmp_path):
    """``nfc run --controller grbf`` on a scenario without a controller block records
    exactly the defaults of ControllerSettings."""
    assert main(["run", str(SCENARIO_ROOT / "stability_axis_roll.yaml"), "--out",
                 str(tmp_path / "run"), "--controller", "grbf"]) == 0
    recorded = json.loads((tmp_path / "run" / "summary.json").read_text())["settings"]
    assert recorded == ControllerSettings().to_dict() == DEFAULTS.to_dict()


def test_issue7_constructors_default_to_the_settings():
    """A network, a controller and a design built with library defaults equal the
    ones the factory builds from the default settings."""
    sim = Simulation("f16_tp1538")
    design = design_for(sim, DEFAULTS.design)
    built = make_controller("grbf", design, sim=sim)
    assert isinstance(built, NeuroFlightController)
    assert vars(GrowingRBFN()) == vars(built.network)
    assert built.input_scale == DEFAULT_INPUT_SCALE == DEFAULTS.input_scale
    fixed = make_controller("rbf", design).network
    assert {k: v for k, v in vars(FixedRBFN(centers=fixed.centers)).items()
            if k != "centers"} == {k: v for k, v in vars(fixed).items() if k != "centers"}
    fresh = Simulation("f16_tp1538")  # as design_for's: a trim of an unflown aircraft
    point = trim(fresh, DEFAULTS.design.vt_mps, DEFAULTS.design.alt_m)
    library = design_proportional(linearize(fresh, point), design_point=point.to_dict())
    assert (library.Q, library.R, library.Q_lyapunov) == (design.Q, design.R, design.Q_lyapunov)
    assert_allclose(library.K, design.K, rtol=1e-12)
    assert_allclose(library.P, design.P, rtol=1e-12)


def test_issue10_the_fixed_rbfn_takes_none_of_the_grbfns_options():
    """The weights-only baseline is the paper's: the GRBFN's saturation mode (a default of
    the NFC constructor) must not reach it."""
    design = design_for(Simulation("f16_tp1538"), DEFAULTS.design)
    assert DEFAULTS.grbf.saturation != "ignore"  # else this test checks nothing
    assert make_controller("rbf", design).saturation == "ignore"
    grbf = make_controller("grbf", design, sim=Simulation("f16_tp1538"))
    assert grbf.saturation == DEFAULTS.grbf.saturation


def test_issue10_the_learning_rate_scale_multiplies_the_step_it_is_given():
    """eta = learning_rate x learning_rate_scale, whatever learning_rate is (the band of
    suites/learning_rate_band.yaml over a candidate's eta in nfc tune); a scale <= 0 is
    refused."""
    sim = Simulation("f16_tp1538")
    design = design_for(sim, DEFAULTS.design)
    settings = settings_with({"grbf": {"learning_rate": 0.04, "learning_rate_scale": 2.5}})
    built = make_controller("grbf", design, settings, sim=sim)
    assert built.network.learning_rate == 0.04 * 2.5
    assert make_controller("grbf", design, sim=sim).network.learning_rate == \
        DEFAULTS.grbf.learning_rate
    with pytest.raises(HyperParameterError, match="learning_rate_scale"):
        settings_with({"grbf": {"learning_rate_scale": 0.0}})


def test_every_inner_setting_reaches_the_controllers_of_the_inner_loop():
    """Each ``inner:`` setting but the design's is a keyword of ``p_inner`` and ``grbf``;
    none is dropped on the way."""
    sim = Simulation("f16_tp1538")
    design = design_for(sim, DEFAULTS.design)
    fields = set(type(DEFAULTS.inner).model_fields) - DESIGN_OPTIONS
    changed = {k: getattr(DEFAULTS.inner, k) + 0.25 for k in fields}
    settings = settings_with({"inner": changed})
    for name in ("p_inner", "grbf"):
        built = make_controller(name, design, settings, sim=sim)
        got = {k: getattr(built, k) for k in fields}
        assert got == changed

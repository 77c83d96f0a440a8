"""Issue 9: the plant integration at the default settings is converged.

Open-loop elevator, aileron and rudder doublets that drive the actuators onto
their rate limits, flown at the profile's default integration (one JSBSim
step per 1/100 s frame, second-order rotational integration) and at four
times as many steps, agree within the tolerances the default was chosen for
(scripts/convergence.py, docs/model.md "Integration").
"""
from __future__ import annotations

import numpy as np
import pytest

from nfc.control.commands import CommandProfile
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim

TOLERANCES = {"alpha_deg": 0.02, "beta_deg": 0.02, "p_dps": 0.2, "q_dps": 0.2, "r_dps": 0.2,
              "vt_mps": 0.3}
DOUBLETS = (CommandProfile("step", (0.0, 1.0, 1.5, 2.0), (0.0, -5.0, 5.0, 0.0)),
            CommandProfile("step", (0.0, 3.0, 3.5, 4.0), (0.0, 10.0, -10.0, 0.0)),
            CommandProfile("step", (0.0, 5.0, 5.5, 6.0), (0.0, 10.0, -10.0, 0.0)))


def _doublets(vt_mps: float, substeps: int) -> dict[str, np.ndarray]:
    sim = Simulation("f16_tp1538", substeps=substeps)
    point = trim(sim, vt_mps, 1000.0)
    times = np.arange(801) * sim.dt_s
    c = point.controls
    trims = (c.elevator_deg, c.aileron_deg, c.rudder_deg)
    inputs = np.column_stack([t0 + p.sample(times)[0] for t0, p in zip(trims, DOUBLETS)])
    rows = np.empty((len(times), len(sim.output_names)))
    sim.read(rows[0])
    for k in range(len(times) - 1):
        sim.set_surfaces(*inputs[k])
        sim.step()
        sim.read(rows[k + 1])
    return {name: rows[:, sim.output_names.index(name)] for name in TOLERANCES}


@pytest.mark.parametrize("vt_mps", [152.4, 100.0])
def test_issue9_default_integration_agrees_with_four_times_the_steps(vt_mps):
    default, fine = _doublets(vt_mps, 1), _doublets(vt_mps, 4)
    assert np.ptp(default["p_dps"]) > 20  # the doublets do excite the aircraft
    for name, tol in TOLERANCES.items():
        assert np.max(np.abs(default[name] - fine[name])) <= tol, name


def test_issue9_trim_is_the_same_at_any_substeps():
    points = [trim(Simulation("f16_tp1538", substeps=n), 152.4, 1000.0) for n in (1, 3, 8)]
    for p in points[1:]:
        assert p.state == points[0].state and p.controls == points[0].controls


def _convergence_script():
    import importlib.util
    from pathlib import Path

    path = Path(__file__).resolve().parents[2] / "scripts" / "convergence.py"
    spec = importlib.util.spec_from_file_location("convergence_script", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_issue9_convergence_script_flies_jsbsims_default_integrators_as_default():
    """The profile chooses Adams-Bashforth 2 for the rotation in its set: block; the
    script's "default" candidate must still be JSBSim's rectangular Euler (it was
    silently the profile's AB2, so that both rows of the table were the same)."""
    script = _convergence_script()
    assert script.JSBSIM_DEFAULTS == {"rate/rotational": 1, "rate/translational": 3,
                                      "position/rotational": 1, "position/translational": 4}
    euler, _ = script.fly(152.4, "default", 1)
    ab2, _ = script.fly(152.4, "ab2-rates", 1)
    assert np.max(np.abs(euler["p_dps"] - ab2["p_dps"])) > 0.2

"""Speed benchmark: wall time per simulated second of the maneuver.

Three ways in one process, on the same aircraft and scenario:

``bare``  JSBSim stepping through the driver with fixed inputs (the trim) and
          no controller -- the same loop, outputs read and recorded every frame;
``p``     the proportional controller;
``grbf``  the neuro-flight-controller with the growing RBF network.

Only the frame loop is timed (not loading, trim or the controller design),
each way ``repeat`` times after a warm-up that compiles the kernels; the best
time is kept.  Keys of :func:`run_bench`:
``bare_s_per_sim_s``, ``p_s_per_sim_s``, ``grbf_s_per_sim_s`` [s of wall time
per s simulated], ``p_ratio``, ``grbf_ratio`` (to bare), ``realtime_factor_grbf``
(simulated per wall second), plus ``jsbsim_only_s_per_sim_s`` (``fdm.run()``
alone, no driver) for reference.
"""
from __future__ import annotations

import dataclasses
import time

from ..control.factory import design_for, make_controller
from .runner import run_scenario, scenario_simulation
from ..config.scenario import Scenario, ScenarioProfile, TRIM


def _timed(scenario: Scenario, controller_name: str | None, sim, design, settings) -> float:
    controller = make_controller(controller_name, design, settings) if controller_name else None
    result = run_scenario(scenario, controller, sim=sim)
    return result.info["loop_time_s"] / float(result.data[-1, 0])


def _jsbsim_only(sim, seconds: float) -> float:
    frames = int(round(seconds / sim.dt_s))
    run = sim.fdm.run
    t0 = time.perf_counter()
    for _ in range(frames):
        run()
    return (time.perf_counter() - t0) / seconds


def run_bench(scenario: Scenario, repeat: int = 3) -> dict:
    """The benchmark of the module docstring on ``scenario`` (its controller settings)."""
    settings = scenario.controller
    sim = scenario_simulation(scenario)
    design = design_for(sim, settings.design)
    bare = dataclasses.replace(scenario, commands={}, surfaces={},
                               throttle=ScenarioProfile.constant(TRIM), faults=())
    short = dataclasses.replace(scenario, duration_s=min(1.0, scenario.duration_s))
    for name in ("p", "grbf"):  # warm-up: compile the kernels
        _timed(short, name, sim, design, settings)
    times = {"bare": [], "p": [], "grbf": []}
    for _ in range(repeat):
        times["bare"].append(_timed(bare, None, sim, design, settings))
        times["p"].append(_timed(scenario, "p", sim, design, settings))
        times["grbf"].append(_timed(scenario, "grbf", sim, design, settings))
    best = {k: min(v) for k, v in times.items()}
    return {
        "scenario": scenario.name, "aircraft": scenario.aircraft, "dt_s": sim.dt_s,
        "repeat": repeat,
        "bare_s_per_sim_s": best["bare"], "p_s_per_sim_s": best["p"],
        "grbf_s_per_sim_s": best["grbf"],
        "p_ratio": best["p"] / best["bare"], "grbf_ratio": best["grbf"] / best["bare"],
        "realtime_factor_grbf": 1.0 / best["grbf"],
        "jsbsim_only_s_per_sim_s": _jsbsim_only(sim, scenario.duration_s),
    }

"""Speed benchmark: wall time per simulated second of the maneuver.

In one process, on the same aircraft and scenario, JSBSim integrating the
scenario's ``substeps`` per frame (the profile's if it has none; ``nfc bench
--substeps N`` sets it):

``bare``        JSBSim stepping through the driver with fixed inputs (the trim)
                and no controller -- the same loop, outputs read and recorded
                every frame;
``p``, ``grbf``, ``p_sched``, ``grbf_paper``
                the controllers of :data:`CONTROLLERS` (the proportional
                controller, the neuro-flight-controller with the growing RBF
                network, P with K_p scheduled on q-bar, the GRBFN with Eq. 34
                as written), flying the scenario's commands.

Bare stepping is also timed at one sub-step and at four times the sub-steps
in use, which is what integrating more finely would cost.

Only the frame loop is timed (not loading, trim or the controller design),
each way ``repeat`` times after a warm-up that compiles the kernels; the best
time is kept.  Keys of :func:`run_bench` (times are seconds of wall time per
second simulated):

==================================== ==========================================
``scenario``, ``aircraft``            names
``dt_s``                              the controller's frame time [s]
``substeps``                          JSBSim steps per frame, N
``repeat``                            repetitions (the best is kept)
``controllers``                       the controllers timed, :data:`CONTROLLERS`
``bare_s_per_sim_s``                  bare stepping at N
``<c>_s_per_sim_s``                   controller ``c`` at N
``<c>_ratio``                         ``<c>_s_per_sim_s / bare_s_per_sim_s``;
                                      ``grbf_ratio``'s target is below 2
``realtime_factor_grbf``              simulated seconds per wall second, GRBFN
``bare_1_substep_s_per_sim_s``        bare stepping at N = 1 (the same
                                      measurement as ``bare_s_per_sim_s`` when
                                      N is 1)
``substep_cost_ratio``                ``bare_s_per_sim_s /
                                      bare_1_substep_s_per_sim_s``: what the
                                      N sub-steps cost
``substeps_4x``                       4 N
``bare_4x_substeps_s_per_sim_s``      bare stepping at 4 N; null if 4 N is
                                      more than :data:`~nfc.plant.sim.MAX_SUBSTEPS`
``jsbsim_only_s_per_sim_s``           ``fdm.run()`` alone at N, no driver, for
                                      reference
==================================== ==========================================
"""
from __future__ import annotations

import dataclasses
import time

from ..control.factory import design_for, make_controller
from ..plant.sim import MAX_SUBSTEPS
from .runner import run_scenario, scenario_simulation
from ..config.scenario import Scenario, ScenarioProfile, TRIM

#: The controllers timed, in order.
CONTROLLERS = ("p", "grbf", "p_sched", "grbf_paper")


def _timed(scenario: Scenario, controller_name: str | None, sim, design, settings) -> float:
    controller = (make_controller(controller_name, design, settings, sim=sim)
                  if controller_name else None)
    result = run_scenario(scenario, controller, sim=sim)
    return result.info["loop_time_s"] / float(result.data[-1, 0])


def _jsbsim_only(sim, seconds: float) -> float:
    steps = int(round(seconds / sim.dt_s)) * sim.substeps
    run = sim.fdm.run
    t0 = time.perf_counter()
    for _ in range(steps):
        run()
    return (time.perf_counter() - t0) / seconds


def run_bench(scenario: Scenario, repeat: int = 3) -> dict:
    """The benchmark of the module docstring on ``scenario`` (its controller
    settings and sub-steps)."""
    settings = scenario.controller
    sim = scenario_simulation(scenario)
    n = sim.substeps
    design = design_for(sim, settings.design)
    bare = dataclasses.replace(scenario, commands={}, surfaces={},
                               throttle=ScenarioProfile.constant(TRIM), faults=())
    # Bare stepping at N, at 1 and at 4 N sub-steps (one simulation for each count).
    bare_sims = {count: sim if count == n else
                 scenario_simulation(dataclasses.replace(scenario, substeps=count))
                 for count in (n, 1, 4 * n) if count <= MAX_SUBSTEPS}
    short = dataclasses.replace(scenario, duration_s=min(1.0, scenario.duration_s))
    for name in CONTROLLERS:  # warm-up: compile the kernels
        _timed(short, name, sim, design, settings)
    bare_times = {count: [] for count in bare_sims}
    times = {name: [] for name in CONTROLLERS}
    for _ in range(repeat):
        for count, bare_sim in bare_sims.items():
            bare_times[count].append(_timed(bare, None, bare_sim, design, settings))
        for name in CONTROLLERS:
            times[name].append(_timed(scenario, name, sim, design, settings))
    bare_best = {count: min(v) for count, v in bare_times.items()}
    best = {name: min(v) for name, v in times.items()}
    out = {"scenario": scenario.name, "aircraft": scenario.aircraft, "dt_s": sim.dt_s,
           "substeps": n, "repeat": repeat, "controllers": list(CONTROLLERS),
           "bare_s_per_sim_s": bare_best[n]}
    for name in CONTROLLERS:
        out[f"{name}_s_per_sim_s"] = best[name]
    for name in CONTROLLERS:
        out[f"{name}_ratio"] = best[name] / bare_best[n]
    out.update({
        "realtime_factor_grbf": 1.0 / best["grbf"],
        "bare_1_substep_s_per_sim_s": bare_best[1],
        "substep_cost_ratio": bare_best[n] / bare_best[1],
        "substeps_4x": 4 * n,
        "bare_4x_substeps_s_per_sim_s": bare_best.get(4 * n),
        "jsbsim_only_s_per_sim_s": _jsbsim_only(sim, scenario.duration_s),
    })
    return out

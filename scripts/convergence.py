"""Convergence of the plant integration under a fixed controller frame.

Flies open-loop elevator, aileron and rudder doublets, large enough to drive
every actuator onto its rate limit, from level trims at 152.4 and 100 m/s
(1000 m), with the controller's frame fixed at 1/100 s and JSBSim integrating
N sub-steps per frame, for N = 1, 2, 4, 8, 16, 32 and for other settings of
JSBSim's integrators (``simulation/integrator/...``).  Each candidate's error
is the largest difference over the run, at the frame times, from the
converged solution in alpha, beta, p, q, r and V_t; its cost is the wall time
of the frame loop.  The converged solution is N = 32 with second-order
(Adams-Bashforth 2) integration of the rotational rates and attitude: JSBSim's
default integrates them by rectangular Euler, a first-order method whose error
at N = 32 is still about half of that at N = 16, while the second-order runs
agree with each other (and with Adams-Bashforth 4) to a few thousandths of a
degree from N = 2 on.  The default is
the cheapest candidate within the tolerances at both speeds.

Usage (from the repository, with the project's virtual environment)::

    .venv/bin/python scripts/convergence.py [--json]
"""
from __future__ import annotations

import argparse
import json
import time

import numpy as np

from nfc.control.commands import CommandProfile
from nfc.plant.sim import Simulation
from nfc.plant.trim import trim

AIRCRAFT = "f16_tp1538"
SPEEDS_MPS = (152.4, 100.0)
ALT_M = 1000.0
DURATION_S = 8.0
DT_S = 0.01
#: Open-loop offsets from the trim [deg]: every step is far beyond what the
#: 20.2 rad/s actuators can follow at their rate limits (60, 80, 120 deg/s).
DOUBLETS_DEG = {
    "elevator": CommandProfile("step", (0.0, 1.0, 1.5, 2.0), (0.0, -5.0, 5.0, 0.0)),
    "aileron": CommandProfile("step", (0.0, 3.0, 3.5, 4.0), (0.0, 10.0, -10.0, 0.0)),
    "rudder": CommandProfile("step", (0.0, 5.0, 5.5, 6.0), (0.0, 10.0, -10.0, 0.0)),
}
#: Compared outputs and the tolerance on each [deg, deg/s, m/s].
TOLERANCES = {"alpha_deg": 0.02, "beta_deg": 0.02, "p_dps": 0.2, "q_dps": 0.2, "r_dps": 0.2,
              "vt_mps": 0.3}
INTEGRATOR = "simulation/integrator/"
#: Integrator choices of JSBSim (FGPropagate): 1 rectangular Euler, 2
#: trapezoidal, 3/4/5 Adams-Bashforth 2/3/4.  JSBSim's defaults, which every
#: candidate starts from (so that the profile's own ``set:`` block, which
#: chooses Adams-Bashforth 2 for the rotation, does not leak into the others):
JSBSIM_DEFAULTS = {"rate/rotational": 1, "rate/translational": 3, "position/rotational": 1,
                   "position/translational": 4}
#: Each candidate's changes to :data:`JSBSIM_DEFAULTS`.
INTEGRATORS = {
    "default": {},
    "ab2-rates": {"rate/rotational": 3, "position/rotational": 3},
    "trapezoidal": {"rate/rotational": 2, "rate/translational": 2,
                    "position/rotational": 2, "position/translational": 2},
    "ab4": {"rate/rotational": 5, "rate/translational": 5, "position/rotational": 5,
            "position/translational": 5},
}
REFERENCE = ("ab2-rates", 32)
CANDIDATES = ([("default", n) for n in (1, 2, 4, 8, 16, 32)]
              + [("ab2-rates", n) for n in (1, 2, 4, 8, 16, 32)]
              + [(name, n) for name in ("trapezoidal", "ab4") for n in (1, 2, 4, 8)])


def fly(vt_mps: float, integrator: str, substeps: int) -> tuple[dict[str, np.ndarray], float]:
    """The doublets from the trim at ``vt_mps``: outputs per frame, and the loop's wall time."""
    sim = Simulation(AIRCRAFT, dt_s=DT_S, substeps=substeps)
    for prop, value in {**JSBSIM_DEFAULTS, **INTEGRATORS[integrator]}.items():
        sim.fdm[INTEGRATOR + prop] = value
    point = trim(sim, vt_mps, ALT_M)
    times = np.arange(int(round(DURATION_S / DT_S)) + 1) * DT_S
    c = point.controls
    trims = (c.elevator_deg, c.aileron_deg, c.rudder_deg)
    surfaces = np.column_stack([trims[i] + profile.sample(times)[0]
                                for i, profile in enumerate(DOUBLETS_DEG.values())])
    data = np.empty((len(times), len(sim.output_names)))
    sim.read(data[0])
    start = time.perf_counter()
    for k in range(len(times) - 1):
        sim.set_surfaces(*surfaces[k])
        sim.step()
        sim.read(data[k + 1])
    wall_s = time.perf_counter() - start
    return {name: data[:, sim.output_names.index(name)] for name in TOLERANCES}, wall_s


def errors(run: dict[str, np.ndarray], reference: dict[str, np.ndarray]) -> dict[str, float]:
    return {name: float(np.max(np.abs(run[name] - reference[name]))) for name in TOLERANCES}


def study() -> list[dict]:
    """One row per candidate and speed: max errors, wall time and whether it converged."""
    rows = []
    for vt in SPEEDS_MPS:
        reference, _ = fly(vt, *REFERENCE)
        for integrator, substeps in CANDIDATES:
            run, wall_s = fly(vt, integrator, substeps)
            err = errors(run, reference)
            rows.append({"vt_mps": vt, "integrator": integrator, "substeps": substeps,
                         **{f"{k}_max_err": v for k, v in err.items()}, "loop_wall_s": wall_s,
                         "within": all(err[k] <= tol for k, tol in TOLERANCES.items())})
    return rows


def choose(rows: list[dict]) -> tuple[str, int]:
    """The cheapest candidate within the tolerances at every speed.

    Cost is the number of JSBSim steps per frame, N: every integrator
    evaluates the model once per step (the Adams-Bashforth methods reuse past
    derivatives), so their wall times differ only by noise.  Among equal N the
    integrator listed first in :data:`INTEGRATORS` (the least change from
    JSBSim's defaults) wins.
    """
    order = list(INTEGRATORS)
    ok = [(substeps, order.index(integrator), integrator)
          for integrator, substeps in CANDIDATES
          if all(r["within"] for r in rows
                 if (r["integrator"], r["substeps"]) == (integrator, substeps))]
    substeps, _, integrator = min(ok) if ok else (REFERENCE[1], 0, REFERENCE[0])
    return integrator, substeps


def markdown(rows: list[dict], choice: tuple[str, int]) -> str:
    cols = list(TOLERANCES)
    head = ("| V_t [m/s] | integrator | N | " + " | ".join(f"{c} err" for c in cols)
            + " | loop [ms] | within |")
    lines = [head, "|" + "---|" * (len(cols) + 5)]
    for r in rows:
        mark = " **(default)**" if (r["integrator"], r["substeps"]) == choice else ""
        lines.append(f"| {r['vt_mps']:g} | {r['integrator']} | {r['substeps']}{mark} | "
                     + " | ".join(f"{r[c + '_max_err']:.4f}" for c in cols)
                     + f" | {1e3 * r['loop_wall_s']:.0f} | {'yes' if r['within'] else 'no'} |")
    return "\n".join(lines)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", action="store_true", help="print the rows as JSON")
    args = parser.parse_args()
    rows = study()
    choice = choose(rows)
    if args.json:
        print(json.dumps({"rows": rows, "choice": list(choice)}, indent=2))
    else:
        print(markdown(rows, choice))
        print(f"\ncheapest within {TOLERANCES} at both speeds: integrator {choice[0]}, "
              f"N = {choice[1]}")


if __name__ == "__main__":
    main()

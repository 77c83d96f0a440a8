#!/usr/bin/env python3
"""Fly scenarios with every controller and print a Markdown table of the metrics.

A table of single maneuvers (docs/guide.md, "Shipped scenarios")::

    .venv/bin/python scripts/maneuver_table.py scenarios/roll_alpha20.yaml \
        scenarios/roll_fast_alpha25.yaml scenarios/c172x_coordinated_roll.yaml

Each scenario uses its own controller settings (its ``controller:`` block over
the defaults of nfc.control.factory) with one design of K_p and P.
"""
from __future__ import annotations

import argparse
import sys

from nfc.control.factory import design_for, make_controller
from nfc.campaign.runner import run_scenario, scenario_simulation
from nfc.config.scenario import load_scenario

COLUMNS = [("alpha RMS [deg]", "alpha_rms_err_deg"), ("mu_dot RMS [deg/s]", "mu_dot_rms_err_dps"),
           ("max abs beta [deg]", "beta_max_abs_deg"), ("neurons", "neurons_final"),
           ("frames commanded beyond a stop [%]", None), ("unstable", "unstable")]


def row(scenario, name: str, summary: dict) -> str:
    limit = 100 * max(summary[f"{s}_cmd_position_limit_frac"]
                      for s in ("elevator", "aileron", "rudder"))
    cells = []
    for _, key in COLUMNS:
        value = limit if key is None else summary[key]
        cells.append(f"{value:.2f}" if isinstance(value, float) else str(value).lower())
    return f"| {scenario.name} | {name} | " + " | ".join(cells) + " |"


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("scenarios", nargs="+")
    parser.add_argument("--controllers", default="p,p_sched,p_inner,rbf,grbf,grbf_paper")
    args = parser.parse_args(argv)
    print("| maneuver | controller | " + " | ".join(c for c, _ in COLUMNS) + " |")
    print("|---|---|" + "---|" * len(COLUMNS))
    for path in args.scenarios:
        scenario = load_scenario(path)
        settings = scenario.controller
        sim = scenario_simulation(scenario)
        design = design_for(sim, settings.design)
        for name in args.controllers.split(","):
            result = run_scenario(scenario, make_controller(name, design, settings, sim=sim))
            print(row(scenario, name, result.summary()), flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Markdown table of a sweep's results over its first parameter.

For every value of the first swept parameter and every controller: the worst
max |beta|, the worst alpha and mu_dot RMS errors over the other parameters,
and how many runs succeeded (the sweep file's thresholds).  The robustness
tables come from::

    nfc sweep scenarios/sweeps/elevator_effectiveness.yaml --out out/sweeps/elevator
    python scripts/sweep_table.py out/sweeps/elevator
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

METRICS = (("max abs beta [deg]", "beta_max_abs_deg"), ("alpha RMS [deg]", "alpha_rms_err_deg"),
           ("mu_dot RMS [deg/s]", "mu_dot_rms_err_dps"))


def table(out_dir: Path) -> str:
    results = pd.read_csv(out_dir / "results.csv")
    sweep = json.loads((out_dir / "sweep.json").read_text())
    params = [c for c in results.columns if c not in ("sample", "controller")
              and c in results.columns[:results.columns.get_loc("status")]]
    first = params[0]
    controllers = list(dict.fromkeys(results["controller"]))
    header = f"| {first} | controller | " + " | ".join(m for m, _ in METRICS) + " | successes |"
    lines = [f"{sweep.get('name', out_dir.name)} (worst over {', '.join(params[1:]) or 'nothing'})",
             "", header, "|---|---|" + "---|" * (len(METRICS) + 1)]
    for value, group in results.groupby(first, sort=False):
        for name in controllers:
            g = group[group["controller"] == name]
            cells = [f"{g[key].max():.2f}" for _, key in METRICS]
            lines.append(f"| {value:g} | {name} | " + " | ".join(cells)
                         + f" | {int(g['success'].sum())}/{len(g)} |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="output directories of nfc sweep")
    args = parser.parse_args(argv)
    print("\n\n".join(table(d) for d in args.dirs))
    return 0


if __name__ == "__main__":
    sys.exit(main())

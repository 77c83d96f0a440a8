#!/usr/bin/env python3
"""Score a search's best trials with their settings rounded to two significant digits.

The defaults are shipped rounded; this checks, on the tuning half only, that the
rounding keeps what the search measured.  From the eighth search on, the default is
the best-ranked trial whose rounded settings still have no failure on the tuning
half (README, "The envelope suite and honest tuning"): the search's own best lost
a gentle roll to rounding.  Prints one line per trial: its number, the search's and
the rounded objective, failures, the fraction that beats P, the failed samples and
the rounded settings as JSON::

    .venv/bin/python scripts/round_trials.py out/tune/trials.csv --top 6
"""
from __future__ import annotations

import argparse
import json
import sys

import pandas as pd

from nfc.campaign.sweep import local_pool, prepare
from nfc.campaign.tune import DEFAULT_SPACE, failed, fly_samples, nest, score, _with_overrides
from nfc.config.sweepfile import load_sweep
from nfc.resources import scenario_path

SUITES = ("suites/envelope", "suites/faults", "suites/delta_b", "suites/c172x",
          "suites/paper_roll")


def rounded(value):
    """``value`` to two significant digits (choices and booleans as they are)."""
    if isinstance(value, (bool, str)) or value == 0:
        return value
    return float(f"{value:.2g}")


def settings_of(trial: pd.Series) -> dict:
    flat = {path: rounded(trial[path].item() if hasattr(trial[path], "item") else trial[path])
            for path in DEFAULT_SPACE}
    if isinstance(flat.get("grbf.trim_anchor"), str):  # read back from the CSV
        flat["grbf.trim_anchor"] = flat["grbf.trim_anchor"] == "True"
    return flat


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("trials", help="trials.csv of nfc tune")
    parser.add_argument("--top", type=int, default=6, help="how many of the best trials")
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args(argv)
    trials = pd.read_csv(args.trials)
    top = trials[trials["objective"].notna()].sort_values(["objective", "trial"]).head(args.top)
    plans = [prepare(load_sweep(scenario_path(s), half="tuning")) for s in SUITES]
    cases = [(plan, sample) for plan in plans for sample in plan.sweep.samples]
    with local_pool(args.workers) as pool:
        baselines = fly_samples(cases, "p", pool)
        for _, trial in top.iterrows():
            flat = settings_of(trial)
            tried = [(plan, _with_overrides(s, nest(flat))) for plan, s in cases]
            rows = fly_samples(tried, "grbf", pool)
            parts = score(rows, baselines)
            lost = [f"{plan.sweep.name}:{sample.index}" for (plan, sample), row, base
                    in zip(cases, rows, baselines) if failed(row, base)]
            print(f"trial {int(trial['trial'])}: search {trial['objective']:.4f}, rounded "
                  f"{parts['objective']:.4f}, failures {parts['failures']} {lost}, beats P "
                  f"{parts['beats_baseline_frac']:.1%}: {json.dumps(flat)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

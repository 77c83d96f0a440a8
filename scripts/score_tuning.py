#!/usr/bin/env python3
"""Score settings on the tuning half with ``nfc tune``'s objective (nothing else is flown).

Two uses, both on the tuning halves of the suites ``nfc tune`` searches:

* ``--trials trials.csv --top N``: a search's N best trials with their settings rounded
  to two significant digits, as the defaults are shipped.  From the eighth search on,
  the default is the best-ranked trial whose rounded settings still have no failure
  (commit ``cf26c13``): that search's own best lost a
  gentle roll to rounding.
* ``--variant JSON`` (repeatable): the defaults with these settings, by path, e.g.
  ``'{"inner.speed_ratio": 1.0, "inner.beta_weight_scale": 3.0}'``.

``--more SUITE`` (repeatable) also flies an unsplit file of extra tuning rolls whole, as
``nfc tune --more`` does (``suites/envelope_tuning2``); ``--suite SUITE`` (repeatable) the
tuning half of another split file, as a further ``nfc tune`` argument does (the sixteenth
search's ``suites/learning_rate_band``).

``--rows DIR`` also writes every flown row: ``DIR/baseline.csv`` (P) and
``DIR/candidate<i>.csv`` (the i-th candidate, from 0), one row per sample with its suite
file's name (``suite``) and index there (``sample``), to look at what a score is made of
(e.g. the median max |beta|).

Prints one line per candidate: the search's objective (trials only), the objective
measured here, failures and the failed samples, the fraction with max |beta| beyond
1 deg, the fraction that beats P (over all, then per suite file), and the settings as JSON::

    .venv/bin/python scripts/score_tuning.py --trials out/tune/trials.csv --top 6
"""
from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import pandas as pd

from nfc.campaign.sweep import executor
from nfc.campaign.tune import (DEFAULT_SPACE, cases_of, failed, fly_samples, fly_with, nest,
                               score, tuning_plans)
from nfc.errors import NfcError

SUITES = ("suites/envelope", "suites/faults", "suites/delta_b", "suites/c172x",
          "suites/paper_roll")


def rounded(value):
    """``value`` to two significant digits (choices and booleans as they are)."""
    if isinstance(value, (bool, str)) or value == 0:
        return value
    return float(f"{value:.2g}")


def trial_settings(trial: pd.Series) -> dict:
    flat = {path: rounded(trial[path].item() if hasattr(trial[path], "item") else trial[path])
            for path in DEFAULT_SPACE if path in trial}  # a search --only some settings
    for path, searched in DEFAULT_SPACE.items():  # a choice of booleans read back as text
        if isinstance(flat.get(path), str) and any(c is True for c in searched.choices):
            flat[path] = flat[path] == "True"
    return flat


def candidates(args) -> list[tuple[str, dict]]:
    if args.trials:
        trials = pd.read_csv(args.trials)
        top = trials[trials["objective"].notna()].sort_values(["objective", "trial"])
        return [(f"trial {int(t['trial'])}: search {t['objective']:.4f}", trial_settings(t))
                for _, t in top.head(args.top).iterrows()]
    return [("variant", json.loads(v)) for v in args.variant]


def by_suite(cases, rows, baselines) -> str:
    """The fraction that beats P in each suite file, e.g. ``envelope-tuning 75%``: the
    rolls and the doublets apart, which the objective sums."""
    parts = {}
    for (plan, _), row, base in zip(cases, rows, baselines):
        parts.setdefault(plan.sweep.name, []).append((row, base))
    return ", ".join(f"{name} {score(*zip(*pairs))['beats_baseline_frac']:.0%}"
                     for name, pairs in parts.items())


def write_rows(folder: Path | None, name: str, cases, rows) -> None:
    """``rows`` as ``folder/name.csv`` with each sample's suite file (if a folder is
    given); a row's ``sample`` is its index in that file."""
    if folder is None:
        return
    folder.mkdir(parents=True, exist_ok=True)
    frame = pd.DataFrame(rows)
    frame.insert(0, "suite", [plan.sweep.name for plan, _ in cases])
    frame.to_csv(folder / f"{name}.csv", index=False)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--trials", help="trials.csv of nfc tune")
    group.add_argument("--variant", action="append", help="settings by path, as JSON")
    parser.add_argument("--top", type=int, default=6, help="how many of the best trials")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--more", action="append", default=[], metavar="SUITE",
                        help="an unsplit file of extra tuning rolls, flown whole")
    parser.add_argument("--suite", action="append", default=[], metavar="SUITE",
                        help="a split file whose tuning half is flown too, after the "
                             "default ones (e.g. suites/learning_rate_band)")
    parser.add_argument("--rows", type=Path, metavar="DIR",
                        help="write the rows flown to DIR (baseline.csv, candidate<i>.csv)")
    args = parser.parse_args(argv)
    todo = candidates(args)
    try:
        plans = tuning_plans(SUITES + tuple(args.suite), args.more)
    except NfcError as exc:  # e.g. a split file given to --more
        parser.exit(2, f"{parser.prog}: error: {exc}\n")
    cases = cases_of(plans)
    with executor(args.workers) as pool:
        baselines = fly_samples(cases, "p", pool)
        write_rows(args.rows, "baseline", cases, baselines)
        for i, (label, flat) in enumerate(todo):
            rows = fly_with(cases, nest(flat), "grbf", pool)
            write_rows(args.rows, f"candidate{i}", cases, rows)
            parts = score(rows, baselines)
            lost = [f"{plan.sweep.name}:{sample.index}" for (plan, sample), row, base
                    in zip(cases, rows, baselines) if failed(row, base)]
            print(f"{label}, measured {parts['objective']:.4f}, failures {parts['failures']} "
                  f"{lost}, max |beta| > 1 deg {parts['beta_beyond_frac']:.1%}, "
                  f"beats P {parts['beats_baseline_frac']:.1%} "
                  f"({by_suite(cases, rows, baselines)}): {json.dumps(flat)}", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

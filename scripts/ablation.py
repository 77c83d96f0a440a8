#!/usr/bin/env python3
"""The ablation table of issue 32: each option of the default reset to its neutral value.

For every entry of :data:`ABLATIONS` the GRBFN is flown with that option at its neutral
value (the value that switches it off) on every sample of an evaluation file (default
``evaluations/ablation``, a part of the validation data), beside the default GRBFN and ``p_inner`` (each flown once).
The table gives, per entry, the failures where p_inner completes, the command flown and
the median roll reached, then the change of each tracking metric from the default: the
mean over samples of the paired difference (variant - default) with its 95 % bootstrap
interval (2000 resamples of the samples, seeded).  An interval that holds 0 on every
metric, with the same failures and roll flown, is a change within the run-to-run spread
of the set: the option does not pay there.  Writes the markdown table to ``--out`` (the
docs include it) and prints it::

    .venv/bin/python scripts/ablation.py --out docs/results/ablation.md

An inner-loop option changes p_inner as well; the table compares the variant with the
*default* p_inner, so that every row is judged against the same baseline.
"""
from __future__ import annotations

import argparse
import math
import sys
from pathlib import Path

import numpy as np

from nfc.campaign.compare import METRICS, completed, failed, flew
from nfc.campaign.sweep import executor, prepare
from nfc.campaign.tune import cases_of, fly_samples, fly_with, nest
from nfc.config.evaluation import load_evaluation
from nfc.errors import NfcError
from nfc.io.output import write_text
from nfc.resources import scenario_path

#: (name, overrides by path, what the option is): each flown with its option neutral.
ABLATIONS = (
    ("learning frozen", {"grbf.learning_rate": 0.0},
     "the tuning rule itself: eta 0 (grbf_frozen), units still grow"),
    ("centres and widths fixed", {"grbf.center_gain": 0.0, "grbf.width_gain": 0.0},
     "the paper's full tuning of centres and widths (Eq. 30-31)"),
    ("no dead zone", {"grbf.dead_zone": 0.0}, "the dead zone e_0 of Eq. (34)"),
    ("no weight bound", {"grbf.weight_bound": 1e6}, "the projection onto ||W|| <= sqrt(h) N"),
    ("update frozen at the bound", {"grbf.weight_bound_mode": "freeze"},
     "W projected onto the bound, not Eq. (34)'s update frozen there"),
    ("the paper's 50 units", {"grbf.max_neurons": 50}, "the network's capacity of 6 units"),
    ("new units start at 0", {"grbf.growth_gain": 0.0},
     "MRAN's starting weight, growth_gain K_p e (tuning alone)"),
    ("elevator grows too", {"grbf.grow_elevator": True},
     "no elevator share in a new unit's starting weight"),
    ("no command rate limit", {"grbf.saturation": "ignore"},
     "commands held within the stops and the rate limits, learning frozen against them"),
    ("inner loop at the design point", {"inner.speed_ratio": 1.0},
     "the inner loop designed at 0.86 of the design speed"),
    ("beta weight 1", {"inner.beta_weight_scale": 1.0, "inner.beta_weight_fade_start": 0.0,
                       "inner.beta_weight_fade_end": 0.0}, "the LQR weight on beta, faded"),
    ("beta weight not faded", {"inner.beta_weight_fade_start": 0.0,
                               "inner.beta_weight_fade_end": 0.0},
     "the weight on beta faded to the design's at speed"),
    ("no roll-rate limit", {"inner.roll_rate_limit_dps": 0.0},
     "the envelope limit of the roll-rate command on q_bar"),
    ("no alpha-rate limit", {"inner.alpha_rate_limit_dps": 0.0},
     "the rate limit of the alpha command"),
    ("no roll feedforward", {"inner.roll_feedforward": 0.0},
     "the commanded roll acceleration fed forward"),
    ("feedforward not rotated", {"inner.feedforward_rotation": 0.0},
     "the feedforward's rotation with alpha"),
    ("feedforward not clipped", {"inner.feedforward_max_dps2": 0.0},
     "the roll acceleration fed forward clipped"),
    ("no alpha integral", {"inner.alpha_integral_radps": 0.0,
                           "inner.alpha_integral_max_deg": 0.0}, "the clamped alpha integral"),
    ("alpha integral not clamped", {"inner.alpha_integral_max_deg": 0.0},
     "the clamp of the alpha integral"),
)
RESAMPLES = 2000
SEED = 32


def paired_interval(diff: np.ndarray, rng: np.random.Generator) -> tuple[float, float, float]:
    """Mean of ``diff`` and its 95 % percentile-bootstrap interval."""
    if len(diff) == 0:
        return math.nan, math.nan, math.nan
    means = rng.choice(diff, size=(RESAMPLES, len(diff))).mean(axis=1)
    return float(diff.mean()), float(np.percentile(means, 2.5)), float(np.percentile(means, 97.5))


def row_figures(rows, default, inner, rng) -> dict:
    both = [i for i, (r, d) in enumerate(zip(rows, default)) if completed(r) and completed(d)]
    reached = [r["roll_reached_frac"] for r in rows if r.get("roll_reached_frac") is not None]
    out = {"failures": sum(failed(r, b) for r, b in zip(rows, inner)),
           "flown": float(np.mean([flew(r) for r in rows])),
           "median_reached": float(np.median(reached)) if reached else math.nan}
    for m in METRICS:
        diff = np.array([float(rows[i][m]) - float(default[i][m]) for i in both])
        out[m] = paired_interval(diff, rng)
    return out


def _interval(mean: float, lo: float, hi: float) -> str:
    mark = "" if lo <= 0.0 <= hi else " *"
    return f"{mean:+.3f} [{lo:+.3f}, {hi:+.3f}]{mark}"


def table(results: list[tuple[str, str, dict]], default: dict) -> str:
    lines = ["| option reset | what it is | failures | command flown | median roll reached | "
             "d alpha RMS [deg] | d mu_dot RMS [deg/s] | d max abs beta [deg] |",
             "|---|---|---|---|---|---|---|---|",
             f"| (the default) | | {default['failures']} | {100 * default['flown']:.0f} % | "
             f"{100 * default['median_reached']:.0f} % | | | |"]
    for name, what, f in results:
        lines.append(f"| {name} | {what} | {f['failures']} | {100 * f['flown']:.0f} % | "
                     f"{100 * f['median_reached']:.0f} % | "
                     + " | ".join(_interval(*f[m]) for m in METRICS) + " |")
    return "\n".join(lines)


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--evaluation", default="evaluations/ablation")
    parser.add_argument("--out", type=Path, help="write the markdown table here")
    parser.add_argument("--workers", type=int)
    parser.add_argument("--only", action="append", default=[], help="an entry's name")
    args = parser.parse_args(argv)
    try:
        evaluation = load_evaluation(scenario_path(args.evaluation))
        cases = cases_of([prepare(sweep) for sweep in evaluation.sweeps])
        chosen = [a for a in ABLATIONS if not args.only or a[0] in args.only]
        rng = np.random.default_rng(SEED)
        with executor(args.workers) as pool:
            inner = fly_samples(cases, "p_inner", pool)
            default = fly_samples(cases, "grbf", pool)
            base = row_figures(default, default, inner, rng)
            results = []
            for name, overrides, what in chosen:
                print(f"flying: {name} ...", file=sys.stderr, flush=True)
                rows = fly_with(cases, nest(overrides), "grbf", pool)
                results.append((name, what, row_figures(rows, default, inner, rng)))
    except NfcError as exc:
        print(f"ablation: error: {exc}", file=sys.stderr)
        return 2
    text = (f"Ablation on `{evaluation.name}` ({len(cases)} samples): each option reset to "
            "its neutral value, one at a time.  d: the mean paired change from the default "
            "GRBFN, with its 95 % bootstrap interval; * where the interval excludes 0.\n\n"
            + table(results, base) + "\n")
    if args.out:
        args.out.parent.mkdir(parents=True, exist_ok=True)
        write_text(args.out, text)
    print(text)
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""Markdown tables of an envelope-suite half, and the issue-10 targets measured on it.

Reads the output directories of ``nfc sweep SUITE --half H`` (one or more suite
files) and prints, per controller over all their samples: cases, runs flagged
unstable, runs that stopped early, runs commanding a surface beyond a stop, and
faster than its rate limit, in more than 1 % of their frames, the medians of
alpha RMS, mu_dot RMS, max |beta| and of the hidden units at the end, and how
often the GRBFN beats P and p_sched on all three metrics;
then each target of the issue with the measured figure, the failures by ``nfc tune``'s
criterion, those where P completes without being flagged unstable itself (in
turbulence no error settles, so P is flagged too) and how many runs the
roll-rate limiter acted in.  The suite tables come from
``bash scripts/suite.sh validation`` (and ``tuning``), that is::

    .venv/bin/nfc sweep suites/envelope suites/paper_roll suites/faults suites/delta_b \
      suites/c172x --half validation --out out/suite/validation
    .venv/bin/python scripts/suite_table.py out/suite/validation/*
"""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

from nfc.campaign.tune import MAX_CMD_LIMIT_FRAC, SURFACES, failed

METRICS = ("alpha_rms_err_deg", "mu_dot_rms_err_dps", "beta_max_abs_deg")


def load(dirs) -> pd.DataFrame:
    tables = []
    for d in dirs:
        table = pd.read_csv(Path(d) / "results.csv")
        table.insert(0, "suite", Path(d).name)
        tables.append(table)
    t = pd.concat(tables, ignore_index=True)
    for kind, column in (("position", "cmd_beyond_stop"), ("rate", "cmd_beyond_rate")):
        t[column] = t[[f"{s}_cmd_{kind}_limit_frac" for s in SURFACES]].max(axis=1)
    return t


def saturated(g: pd.DataFrame, column: str) -> int:
    """Runs of ``g`` with ``column`` (a fraction of frames) above the 1 % bound."""
    return int((g[column] > MAX_CMD_LIMIT_FRAC).sum())


def wide(t: pd.DataFrame, name: str) -> pd.DataFrame:
    return t[t["controller"] == name].set_index(["suite", "sample"])


def wins(x: pd.DataFrame, y: pd.DataFrame) -> float:
    """Of the cases both ``x`` and ``y`` (rows indexed alike) completed, the fraction where
    ``x`` is lower on every one of :data:`METRICS`."""
    both = (x["status"] == "ok") & (y["status"] == "ok")
    return float(((x.loc[both, list(METRICS)] < y.loc[both, list(METRICS)]).all(axis=1)).mean())


def beats(t: pd.DataFrame, a: str, b: str) -> float:
    return wins(wide(t, a), wide(t, b))


def fails_where_p_calm(g: pd.DataFrame, p: pd.DataFrame) -> tuple[int, int]:
    """Cases ``g`` is unstable or stops early in where P completes without being flagged
    unstable itself (in turbulence no error settles, so P is flagged too), and those cases."""
    calm = (p["status"] == "ok") & (p["unstable"] != True)  # noqa: E712
    worse = calm & ((g["status"] != "ok") | (g["unstable"] == True))  # noqa: E712
    return int(worse.sum()), int(calm.sum())


def table(t: pd.DataFrame) -> str:
    lines = ["| controller | cases | unstable | stopped early | commands beyond a stop > 1 % | "
             "commands beyond the rate limit > 1 % | median alpha RMS [deg] | "
             "median mu_dot RMS [deg/s] | median max abs beta [deg] | median units |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for name, g in t.groupby("controller", sort=False):
        lines.append(f"| {name} | {len(g)} | {int((g['unstable'] == True).sum())} | "  # noqa: E712
                     f"{int((g['status'] != 'ok').sum())} | "
                     f"{saturated(g, 'cmd_beyond_stop')} | {saturated(g, 'cmd_beyond_rate')} | "
                     + " | ".join(f"{g[m].median():.2f}" for m in METRICS)
                     + f" | {g['neurons_final'].median():.0f} |")
    return "\n".join(lines)


def targets(t: pd.DataFrame, candidate: str = "grbf") -> str:
    g, p = wide(t, candidate), wide(t, "p")
    p_ok = p["status"] == "ok"
    bad = p_ok & ((g["status"] != "ok") | (g["unstable"] == True))  # noqa: E712
    faults = g.index.get_level_values("suite").str.contains("faults|delta")
    p_small = p_ok & (p["beta_max_abs_deg"] < 3.0) & faults
    lower = (g.loc[p_small, "beta_max_abs_deg"] < p.loc[p_small, "beta_max_abs_deg"]).mean()
    rows = [
        ("never unstable or stopped early where P completes", f"{int(bad.sum())} of "
         f"{int(p_ok.sum())} cases fail"),
        ("no run commands beyond a stop in more than 1 % of its frames",
         f"{saturated(g, 'cmd_beyond_stop')} runs do"),
        ("(command saturation) no run commands faster than the rate limit in more than "
         "1 % of its frames",
         f"{saturated(g, 'cmd_beyond_rate')} runs do"),
        ("beats P on alpha RMS, mu_dot RMS and max |beta| in >= 90 % of the cases",
         f"{beats(t, candidate, 'p'):.0%}"),
        ("beats p_sched in most cases", f"{beats(t, candidate, 'p_sched'):.0%}"),
        ("median max |beta| below 1 deg", f"{g['beta_max_abs_deg'].median():.2f} deg"),
    ]
    tuned = sum(failed(row, base) for row, base in zip(
        g.reset_index().to_dict("records"), p.reindex(g.index).reset_index().to_dict("records")))
    rows.append(("(not a target) fails by nfc tune's criterion, departures during the run "
                 "included", f"{tuned} of {len(g)} cases"))
    worse, calm = fails_where_p_calm(g, p)
    rows.append(("(not a target) unstable or stopped early where P completes unflagged",
                 f"{worse} of {calm} cases"))
    if "roll_rate_limited_frac" in g:
        rows.append(("(not a target) runs whose roll-rate command the limiter cut",
                     f"{int((g['roll_rate_limited_frac'] > 0).sum())} of {len(g)}"))
    if "p_inner" in set(t["controller"]):  # what the network adds to its own inner loop
        rows.append(("(not a target) beats p_inner, P on the same inner loop",
                     f"{beats(t, candidate, 'p_inner'):.0%}"))
    if faults.any():  # a table of suites without fault cases has no fault targets
        rows += [
            ("faults: never unstable", f"{int(((g['unstable'] == True) & faults).sum())} "  # noqa: E712
             f"of {int(faults.sum())} fault cases unstable"),
            ("faults: where P keeps max |beta| < 3 deg, lower max |beta|",
             f"{lower:.0%} of {int(p_small.sum())} cases")]
    return "\n".join(["| target | measured |", "|---|---|"]
                     + [f"| {a} | {b} |" for a, b in rows])


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path, help="output directories of nfc sweep")
    parser.add_argument("--candidate", default="grbf", help="the controller the targets judge")
    args = parser.parse_args(argv)
    missing = [str(d) for d in args.dirs if not (d / "results.csv").is_file()]
    if missing:  # e.g. a sweep still flying, or a typo
        parser.exit(2, f"{parser.prog}: error: no results.csv in {', '.join(missing)} "
                       "(give output directories of nfc sweep)\n")
    t = load(args.dirs)
    flown = set(t["controller"])
    if {args.candidate, "p"} <= flown:
        print(table(t) + "\n\n" + targets(t, args.candidate))
    else:  # e.g. the learning-rate band, which flies the GRBFN alone: no comparison
        print(table(t) + f"\n\n(no targets: they compare {args.candidate} with p, "
              f"and these sweeps flew {', '.join(sorted(flown))})")
    return 0


if __name__ == "__main__":
    sys.exit(main())

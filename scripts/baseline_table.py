"""The table of scripts/baseline_study.sh: each variant's baseline (its first controller,
p or p_sched) and the network on top of it, against that baseline and against P at the
paper's design point (P of the last directory)."""
from __future__ import annotations

import argparse
import sys
from pathlib import Path

import pandas as pd

sys.path.insert(0, str(Path(__file__).parent))
from suite_table import MAX_CMD_LIMIT_FRAC, METRICS, beats, load  # noqa: E402


def rows(t: pd.DataFrame, paper_p: pd.DataFrame, variant: str) -> list[str]:
    """One row per controller of ``t``; ``paper_p`` is P at the paper's design point."""
    both = pd.concat([t, paper_p.assign(suite=variant, controller="p_paper")], ignore_index=True)
    baseline = t["controller"].iloc[0]
    lines = []
    for name, g in t.groupby("controller", sort=False):
        failed = int(((g["status"] != "ok") | (g["unstable"] == True)).sum())  # noqa: E712
        beyond = int((g["cmd_beyond_stop"] > MAX_CMD_LIMIT_FRAC).sum())
        medians = " | ".join(f"{g[m].median():.2f}" for m in METRICS)
        own = "–" if name == baseline else f"{beats(both, name, baseline):.0%}"
        lines.append(f"| {variant}, {name} | {len(g)} | {failed} | {beyond} | {medians} | "
                     f"{own} | {beats(both, name, 'p_paper'):.0%} |")
    return lines


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("dirs", nargs="+", type=Path,
                        help="nfc sweep outputs, one per baseline, the paper's design last")
    args = parser.parse_args(argv)
    paper = load(args.dirs[-1:])
    paper_p = paper[paper["controller"] == "p"]
    print("| baseline, controller | cases | unstable or stopped early | commands beyond "
          "a stop > 1 % | median alpha RMS [deg] | median mu_dot RMS [deg/s] | median max "
          "abs beta [deg] | beats its baseline | beats P at 70 m/s |\n"
          "|---|---|---|---|---|---|---|---|---|")
    for d in args.dirs:
        print("\n".join(rows(load([d]), paper_p, d.name)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

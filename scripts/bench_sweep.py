"""Benchmark of sweeps: runs per minute with 1 and with 2 local worker processes.

Flies one sweep (default: scenarios/sweeps/elevator_effectiveness.yaml, 54
runs of the 20 s stability-axis roll) into fresh output directories in a
temporary directory, once per worker count, and prints the wall time and the
runs per minute of each.  The time is that of :func:`nfc.campaign.sweep.run_sweep`
without plots: starting the workers, flying, writing the run files and the
table; the sweep file is read and the design computed once, before.

    .venv/bin/python scripts/bench_sweep.py [--sweep SWEEP.yaml] [--workers 1 2]
"""
from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from nfc.campaign.sweep import prepare, run_sweep
from nfc.config.sweepfile import load_sweep

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_SWEEP = ROOT / "scenarios" / "sweeps" / "elevator_effectiveness.yaml"


def runs_per_minute(plan, workers: int, out_dir: Path) -> tuple[float, float]:
    """(wall time [s], runs per minute) of flying ``plan`` with ``workers`` processes."""
    start = time.perf_counter()
    outcome = run_sweep(plan, out_dir, workers=workers, quiet=True)
    wall_s = time.perf_counter() - start
    return wall_s, 60.0 * outcome.flown / wall_s


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", type=Path, default=DEFAULT_SWEEP, help="the sweep file")
    parser.add_argument("--workers", type=int, nargs="+", default=[1, 2],
                        help="worker counts to compare (default: 1 2)")
    args = parser.parse_args()
    plan = prepare(load_sweep(args.sweep))
    print(f"{plan.sweep.name}: {len(plan.runs)} runs")
    with tempfile.TemporaryDirectory(prefix="nfc-bench-sweep-") as tmp:
        for workers in args.workers:
            wall_s, rate = runs_per_minute(plan, workers, Path(tmp) / f"workers_{workers}")
            print(f"  {workers} worker{'s' if workers > 1 else ' '}: {wall_s:6.2f} s, "
                  f"{rate:7.1f} runs/min")


if __name__ == "__main__":  # workers are spawned: they re-import this file as a module
    main()

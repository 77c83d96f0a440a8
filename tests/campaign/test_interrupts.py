"""Issue 8: SIGINT, SIGTERM and SIGKILL at random points of ``nfc run`` and ``nfc sweep``.

Each trial starts the command as a subprocess, sends the signal after a seeded
random delay within the command's uninterrupted duration, and checks what is
on disk: the previous outputs or complete new ones, never a mix.  A run's set
is checked by its own facts (the CSV's rows are the summary's frames, the
summary names the scenario whose frame count that is, the plot is there
exactly when that run asked for it); a sweep's table and plots by their
agreement (the Parquet and CSV tables hold the same measured wall times).
After the trials an uninterrupted resume gives the reference table, flown
without interruption.
"""
from __future__ import annotations

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
from nfc.campaign.sweep import RESULTS_CSV, RESULTS_PARQUET, RUNS_DIR

ROOT = Path(__file__).resolve().parents[2]
TINY = Path(__file__).parents[1] / "data" / "sweeps" / "tiny.yaml"
# Two runs that differ in every fact checked: scenario, frames and plot.
RUNS = {"elevator-doublet": (ROOT / "scenarios" / "doublet.yaml", 601, ["--plots"]),
        "short-stability-axis-roll": (Path(__file__).parents[1] / "data" / "maneuvers" /
                                      "short_roll.yaml", 1001, [])}
SIGNALS = (signal.SIGINT, signal.SIGTERM, signal.SIGKILL)
EXPECTED_EXIT = {signal.SIGINT: 130, signal.SIGTERM: 130, signal.SIGKILL: -signal.SIGKILL}


def nfc(*args) -> list[str]:
    return [sys.executable, "-m", "nfc.cli", *map(str, args)]


def interrupted(command, signum, delay_s) -> int:
    """Run ``command``, send ``signum`` after ``delay_s``: the exit code (0 or 3 if it
    finished first, else the signal's)."""
    proc = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            text=True)
    try:
        proc.wait(timeout=delay_s)
    except subprocess.TimeoutExpired:
        proc.send_signal(signum)
    _, stderr = proc.communicate(timeout=60)
    assert proc.returncode in (0, 3, EXPECTED_EXIT[signum]), stderr
    assert "Traceback" not in stderr, stderr
    return proc.returncode


def timed(command) -> float:
    start = time.monotonic()
    subprocess.run(command, check=True, capture_output=True, timeout=120)
    return time.monotonic() - start


def assert_whole_run(out: Path) -> str:
    """The run set in ``out`` is one run's; its scenario."""
    summary = json.loads((out / "summary.json").read_text(encoding="utf-8"))
    frame = pd.read_csv(out / "timeseries.csv")
    _, frames, plots = RUNS[summary["scenario"]]
    assert summary["frames"] == len(frame) == frames
    assert frame["time_s"].iloc[-1] == summary["sim_time_s"]
    assert (out / "timeseries.png").exists() == bool(plots)
    assert {p.name for p in out.iterdir()} <= {"summary.json", "timeseries.csv",
                                               "timeseries.png", ".nfc.lock"}
    return summary["scenario"]


def test_issue8_signals_at_random_points_of_a_run_leave_a_whole_set(tmp_path):
    rng = np.random.default_rng(8)
    out = tmp_path / "run"
    names = list(RUNS)
    first, _, first_plots = RUNS[names[0]]
    duration_s = timed(nfc("run", first, "--out", out, *first_plots))
    assert assert_whole_run(out) == names[0]
    for trial, signum in enumerate(SIGNALS):
        name = names[(trial + 1) % 2]
        scenario, _, plots = RUNS[name]
        previous = assert_whole_run(out)
        code = interrupted(nfc("run", scenario, "--out", out, *plots), signum,
                           rng.uniform(0.2, 1.1) * duration_s)
        now = assert_whole_run(out)
        assert now == (name if code in (0, 3) else now) and now in (previous, name)
    scenario, _, plots = RUNS[names[0]]
    subprocess.run(nfc("run", scenario, "--out", out, *plots), check=True, capture_output=True,
                   timeout=120)  # leftovers of a SIGKILL are no obstacle
    assert assert_whole_run(out) == names[0]
    assert sorted(p.name for p in tmp_path.iterdir()) == ["run"]


def assert_whole_table(out: Path) -> None:
    """Either no table, or a Parquet and a CSV table from the same sweep's end."""
    if not (out / RESULTS_CSV).exists():
        assert not (out / RESULTS_PARQUET).exists()
        return
    csv, parquet = pd.read_csv(out / RESULTS_CSV), pd.read_parquet(out / RESULTS_PARQUET)
    assert np.array_equal(csv["wall_time_s"].to_numpy(float),
                          parquet["wall_time_s"].to_numpy(float), equal_nan=True)
    for path in (out / RUNS_DIR).glob("*.json"):
        json.loads(path.read_text(encoding="utf-8"))


def test_issue8_signals_at_random_points_of_a_sweep_then_a_resume_gives_the_table(tmp_path):
    rng = np.random.default_rng(80)
    out = tmp_path / "sweep"
    command = nfc("sweep", TINY, "--out", out, "--workers", "2", "--quiet", "--no-plots")
    duration_s = timed(command)  # the reference, flown uninterrupted
    assert_whole_table(out)
    reference = pd.read_parquet(out / RESULTS_PARQUET)
    for path in (out / RUNS_DIR).glob("*.json"):  # fly again, from nothing
        path.unlink()
    for signum in SIGNALS:
        interrupted(command, signum, rng.uniform(0.3, 1.0) * duration_s)
        assert_whole_table(out)
    subprocess.run(command, check=True, capture_output=True, timeout=120)
    table = pd.read_parquet(out / RESULTS_PARQUET)
    pd.testing.assert_frame_equal(table.drop(columns="wall_time_s"),
                                  reference.drop(columns="wall_time_s"), check_exact=True)

"""Tests of nfc.campaign.sweep (and ``nfc sweep``): the same table from 1 worker, 2 workers and a Dask
cluster; failed runs as rows; resuming flies only the missing runs; the outputs and plots.

The sweep is tests/data/sweeps/tiny.yaml: 4 samples of a 3 s maneuver, 2 controllers.
"""
import json
import os
import re
import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest

from nfc.cli import main
from nfc.errors import ConfigError, OutputError
from nfc.plots.sweepplots import render_sweep
from nfc.campaign.sweep import (RESULTS_CSV, RESULTS_PARQUET, RUNS_DIR, SWEEP_JSON, format_summary,
                                prepare,
                       results_table, run_sweep)
from nfc.config.sweepfile import load_sweep

DATA = Path(__file__).parents[1] / "data" / "sweeps"
TINY = DATA / "tiny.yaml"
MEASURED = "wall_time_s"  # the one column that is timed, not computed
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def computed(table: pd.DataFrame) -> pd.DataFrame:
    return table.drop(columns=MEASURED)


def copy_sweep(tmp_path, text_change=("", "")) -> Path:
    """tiny.yaml in ``tmp_path`` (its base made absolute), with one text replacement."""
    text = TINY.read_text(encoding="utf-8").replace("base: base.yaml",
                                                    f"base: {DATA / 'base.yaml'}")
    path = tmp_path / "tiny.yaml"
    path.write_text(text.replace(*text_change), encoding="utf-8")
    return path


@pytest.fixture(scope="module")
def plan():
    return prepare(load_sweep(TINY))


@pytest.fixture(scope="module")
def serial(plan, tmp_path_factory):
    """The sweep flown by one worker, with plots: (output directory, outcome)."""
    out = tmp_path_factory.mktemp("serial")
    return out, run_sweep(plan, out, workers=1, plot=render_sweep, quiet=True)


def copy_of(serial, tmp_path) -> Path:
    out = tmp_path / "copy"
    shutil.copytree(serial[0], out)
    return out


# --------------------------------------------------------------------------
# The table


def test_plan_lists_sample_major_runs_with_stable_ids(plan):
    assert [(r.sample.index, r.controller) for r in plan.runs] == [
        (i, c) for i in range(4) for c in ("p", "grbf")]
    assert all(re.fullmatch(rf"000{r.sample.index}-{r.controller}-[0-9a-f]{{12}}", r.run_id)
               for r in plan.runs)
    assert [r.run_id for r in prepare(load_sweep(TINY)).runs] == [r.run_id for r in plan.runs]
    assert len(plan.designs) == 1


def test_one_row_per_run_with_parameters_status_and_summary(serial):
    table = serial[1].table
    assert list(table.columns[:7]) == ["sample", "controller", "initial.vt_mps",
                                       "faults[1].time_s", "status", "error", "success"]
    assert {"beta_max_abs_deg", "alpha_rms_err_deg", "mu_dot_rms_err_dps", "neurons_final",
            "frames", MEASURED} <= set(table.columns)
    assert list(table["sample"]) == [0, 0, 1, 1, 2, 2, 3, 3]
    assert list(table["controller"]) == ["p", "grbf"] * 4
    assert list(table["status"]) == ["ok"] * 2 + ["incomplete"] * 2 + ["error"] * 4


def test_a_run_that_cannot_be_trimmed_is_an_error_row(serial):
    failed = serial[1].table[serial[1].table["initial.vt_mps"] == 40.0]
    assert len(failed) == 4
    assert failed["error"].str.startswith("TrimError: no level-flight trim of f16_tp1538 at "
                                          "V_t = 40 m/s").all()
    assert not failed["success"].any()
    assert failed["beta_max_abs_deg"].isna().all()


def test_a_run_that_departs_is_incomplete_with_its_stop_reason(serial):
    departed = serial[1].table.query("sample == 1")
    assert departed["error"].str.contains("left the range of the aerodynamic data").all()
    assert (departed["complete"] == False).all()  # noqa: E712 - a column of objects
    assert not departed["success"].any()


def test_success_is_complete_and_within_the_thresholds(serial):
    table = serial[1].table
    flown = table.query("status == 'ok'")
    assert list(flown["success"]) == list(flown["beta_max_abs_deg"] <= 1.0)
    rows = json.loads(table.drop(columns="success").to_json(orient="records"))
    strict = results_table(rows, {"beta_max_abs_deg": 0.0})
    assert not strict["success"].any()


def test_success_may_require_a_run_not_flagged_unstable():
    rows = [{"sample": i, "controller": "grbf", "status": status, "error": None,
             "beta_max_abs_deg": 0.5, "unstable": unstable}
            for i, (status, unstable) in enumerate([("ok", False), ("ok", True), ("ok", None),
                                                    ("error", None)])]
    assert list(results_table(rows, {"beta_max_abs_deg": 1.0})["success"]) == [True, True, True,
                                                                               False]
    table = results_table(rows, {"beta_max_abs_deg": 1.0, "unstable": False})
    assert list(table["success"]) == [True, False, False, False]
    assert list(results_table(rows, {"unstable": True})["success"]) == [True, True, False, False]
    summary = format_summary(table)
    assert summary.splitlines()[0].split()[:3] == ["runs", "successes", "unstable"]
    assert summary.splitlines()[-1].split()[:4] == ["grbf", "4", "1", "1"]


def test_one_two_workers_and_dask_give_the_same_table(plan, serial, tmp_path):
    from dask.distributed import LocalCluster

    two = run_sweep(plan, tmp_path / "two", workers=2, quiet=True)
    with LocalCluster(n_workers=2, threads_per_worker=1, dashboard_address=None) as cluster:
        dask = run_sweep(plan, tmp_path / "dask", scheduler=cluster.scheduler_address,
                         quiet=True)
    reference = computed(serial[1].table)
    pd.testing.assert_frame_equal(computed(two.table), reference, check_exact=True)
    pd.testing.assert_frame_equal(computed(dask.table), reference, check_exact=True)
    assert (two.flown, dask.flown) == (8, 8)


# --------------------------------------------------------------------------
# Resuming


def test_resume_flies_only_the_missing_runs(plan, serial, tmp_path):
    out = copy_of(serial, tmp_path)
    files = sorted((out / RUNS_DIR).glob("*.json"))
    for path in files[:3]:
        path.unlink()
    kept = {path: path.stat().st_mtime_ns for path in files[3:]}
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert (outcome.flown, outcome.reused) == (3, 5)
    assert {path: path.stat().st_mtime_ns for path in kept} == kept
    pd.testing.assert_frame_equal(computed(outcome.table), computed(serial[1].table),
                                  check_exact=True)
    again = run_sweep(plan, out, quiet=True)
    assert (again.flown, again.reused) == (0, 8)
    pd.testing.assert_frame_equal(again.table, outcome.table, check_exact=True)


def test_a_changed_sweep_reuses_only_the_unchanged_runs(serial, tmp_path):
    out = copy_of(serial, tmp_path)
    changed = prepare(load_sweep(copy_sweep(tmp_path, ("values: [150, 40]", "values: [150, 45]"))))
    outcome = run_sweep(changed, out, workers=1, quiet=True)
    assert (outcome.flown, outcome.reused) == (4, 4)
    assert list(outcome.table["initial.vt_mps"]) == [150.0] * 4 + [45.0] * 4
    record = json.loads((out / SWEEP_JSON).read_text(encoding="utf-8"))
    assert "values: [150, 45]" in record["text"] and len(record["sha256"]) == 64


def test_a_directory_of_another_sweep_is_refused(serial, tmp_path):
    out = copy_of(serial, tmp_path)
    before = sorted(p.name for p in out.rglob("*"))
    other = prepare(load_sweep(copy_sweep(tmp_path, ("name: tiny", "name: other"))))
    with pytest.raises(ConfigError, match=r"holds the results of sweep 'tiny', not of 'other' "
                                          r"\(.*tiny.yaml:4\)"):
        run_sweep(other, out, quiet=True)
    assert sorted(p.name for p in out.rglob("*")) == before


# --------------------------------------------------------------------------
# Outputs


def test_parquet_and_csv_hold_the_table(serial):
    out, outcome = serial
    pd.testing.assert_frame_equal(pd.read_parquet(out / RESULTS_PARQUET), outcome.table,
                                  check_exact=True, check_dtype=False)
    csv = pd.read_csv(out / RESULTS_CSV)
    assert list(csv.columns) == list(outcome.table.columns)
    pd.testing.assert_series_equal(csv["beta_max_abs_deg"], outcome.table["beta_max_abs_deg"],
                                   check_exact=True)
    assert len(list((out / RUNS_DIR).glob("*.json"))) == 8


def test_plots_are_written(serial):
    out, outcome = serial
    for name in ("metrics.png", "success_map.png"):
        assert (out / name).read_bytes().startswith(PNG_MAGIC)
        assert out / name in outcome.files


@pytest.mark.parametrize("parameter,message", [
    ("design.vt_mps: {values: [20]}",
     r":9: sample 0, controller p: design point cannot be trimmed: no level-flight trim"),
    # issue 10: the GRBFN's inner loop at 0.3 x 70 m/s = 21 m/s, named before any run
    ("inner.speed_ratio: {values: [0.3]}",
     r":9: sample 0, controller grbf: inner.speed_ratio 0.3 \(21 m/s\): design point "
     r"cannot be trimmed: .*; inner: \{speed_ratio: 1\}"),
    ("grbf.learning_rate: {values: [0.01, -0.5]}",
     r":11: sample 1: grbf.learning_rate = -0.5: .*'controller.grbf.learning_rate' must be "
     r">= 0, got -0.5$"),
], ids=["design_point_without_trim", "issue10_inner_loop_without_trim",
        "network_hyper_parameter_out_of_range"])
def test_prepare_refuses_a_bad_sample_naming_its_line(tmp_path, parameter, message):
    path = copy_sweep(tmp_path, ("  faults[1].time_s: {values: [10, 0.5]}", f"  {parameter}"))
    with pytest.raises(ConfigError, match=rf"^{re.escape(str(path))}{message}"):
        prepare(load_sweep(path))


# --------------------------------------------------------------------------
# The command line


def test_cli_sweep_writes_the_outputs_and_prints_a_summary(tmp_path, capsys):
    out = tmp_path / "out"
    code = main(["sweep", str(TINY), "--out", str(out), "--workers", "2", "--quiet",
                 "--no-plots"])
    stdout, stderr = capsys.readouterr()
    assert code == 0, stderr
    assert f"wrote {out / RESULTS_PARQUET}\nwrote {out / RESULTS_CSV}\n" in stdout
    assert "tiny: 8 runs (8 flown now, 0 already in" in stdout
    assert re.search(r"^p\s+4\s+\d\s", stdout, re.MULTILINE)
    assert re.search(r"^grbf\s+4\s+\d\s", stdout, re.MULTILINE)
    assert not (out / "metrics.png").exists()


@pytest.mark.parametrize("args, fragment", [
    (["sweep", str(DATA / "invalid" / "negative_speed.yaml"), "--out", "{out}"],
     "negative_speed.yaml:6: sample 1: initial.vt_mps = -10: "),
    (["sweep", str(TINY), "--out", "{out}", "--workers", "0"], "argument --workers: expected an integer from 1 to 1024, got '0'"),
    (["sweep", str(TINY), "--out", "{out}", "--workers", "2", "--scheduler", "tcp://x:1"],
     "not allowed with argument"),
])
def test_cli_sweep_errors_are_one_line_and_exit_2(tmp_path, capsys, args, fragment):
    out = tmp_path / "out"
    code = main([a.replace("{out}", str(out)) for a in args])
    stdout, stderr = capsys.readouterr()
    assert code == 2 and stdout == ""
    assert stderr.startswith("nfc: error: ") and stderr.count("\n") == 1 and fragment in stderr
    assert not out.exists()


def test_issue10_several_sweep_files_fly_on_one_pool_into_a_directory_each(
        serial, tmp_path, capsys, monkeypatch):
    """A worker's start costs seconds: ``nfc sweep A B`` starts the workers once."""
    import nfc.campaign.sweep as sweep_module

    other = tmp_path / "files" / "tiny_again.yaml"
    other.parent.mkdir()
    other.write_text(copy_sweep(tmp_path).read_text(encoding="utf-8").replace(
        "name: tiny", "name: tiny-again"), encoding="utf-8")
    started, real = [], sweep_module.executor

    def counted(*args, **kwargs):
        started.append(kwargs.get("runs"))
        return real(*args, **kwargs)

    monkeypatch.setattr(sweep_module, "executor", counted)
    out = tmp_path / "out"
    code = main(["sweep", str(TINY), str(other), "--out", str(out), "--workers", "2",
                 "--quiet", "--no-plots"])
    stdout, stderr = capsys.readouterr()
    assert code == 0, stderr
    assert started == [16]  # one pool for both files' 8 runs each
    assert f"tiny: 8 runs (8 flown now, 0 already in {out / 'tiny'})" in stdout
    assert f"tiny-again: 8 runs (8 flown now, 0 already in {out / 'tiny_again'})" in stdout
    for name in ("tiny", "tiny_again"):  # the same runs as one worker's, one sweep at a time
        pd.testing.assert_frame_equal(computed(pd.read_csv(out / name / RESULTS_CSV)),
                                      computed(pd.read_csv(serial[0] / RESULTS_CSV)))


def test_issue10_two_sweep_files_of_one_name_are_refused_before_anything_flies(
        tmp_path, capsys):
    same = tmp_path / "elsewhere" / "tiny.yaml"
    same.parent.mkdir()
    same.write_text(copy_sweep(tmp_path).read_text(encoding="utf-8"), encoding="utf-8")
    out = tmp_path / "out"
    code = main(["sweep", str(TINY), str(same), "--out", str(out), "--quiet"])
    stdout, stderr = capsys.readouterr()
    assert code == 2 and stdout == ""
    assert stderr.startswith("nfc: error: two sweep files are named 'tiny' (")
    assert stderr.count("\n") == 1 and "sweep them apart" in stderr
    assert not out.exists()


def test_issue10_several_sweep_files_do_not_write_into_one_sweeps_directory(
        serial, tmp_path, capsys):
    out = copy_of(serial, tmp_path)
    before = sorted(p.name for p in out.iterdir())
    code = main(["sweep", str(TINY), str(DATA / "grid.yaml"), "--out", str(out), "--quiet"])
    stdout, stderr = capsys.readouterr()
    assert code == 2 and stdout == ""
    assert stderr == (f"nfc: error: {out} holds the results of one sweep ({out / SWEEP_JSON}); "
                      "several sweep files write a directory each inside --out: give another "
                      "directory\n")
    assert sorted(p.name for p in out.iterdir()) == before


# --------------------------------------------------------------------------
# Issue 8: damaged run files, lost workers, directories in use, whole sets


def die_at_sample_1(run, design):
    """A worker's fly() that kills its process at sample 1 (as the OOM killer would)."""
    import os

    from nfc.campaign.sweep import fly

    if run.sample.index == 1:
        os._exit(9)
    return fly(run, design)


@pytest.mark.parametrize("damage", [b"", b'{"sample": 0, "contr', b"\xff\xfe not utf-8",
                                    b"[1, 2]", b'{"sample": 3, "controller": "p", "status": "ok"}'])
def test_issue8_an_unreadable_run_file_is_flown_again(plan, serial, tmp_path, damage):
    out = copy_of(serial, tmp_path)
    damaged = out / RUNS_DIR / f"{plan.runs[0].run_id}.json"
    damaged.write_bytes(damage)
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert (outcome.flown, outcome.reused) == (1, 7)
    assert outcome.unreadable == (damaged,)
    pd.testing.assert_frame_equal(computed(outcome.table), computed(serial[1].table),
                                  check_exact=True)
    assert json.loads(damaged.read_text(encoding="utf-8"))["sample"] == 0


def test_issue8_a_killed_worker_is_one_error_and_a_rerun_resumes(plan, serial, tmp_path,
                                                                monkeypatch):
    import nfc.campaign.sweep as sweep_module
    from nfc.errors import WorkerError

    monkeypatch.setattr(sweep_module, "fly", die_at_sample_1)
    out = tmp_path / "out"
    with pytest.raises(WorkerError, match=r"^BrokenProcessPool: .*: 6 of 8 runs lost "
                                          r"\(0001-p-.*, \.\.\.\); the 2 finished runs are in "
                                          rf"{out / RUNS_DIR}: run the same command again"):
        run_sweep(plan, out, workers=1, quiet=True)
    assert len(list((out / RUNS_DIR).glob("*.json"))) == 2
    assert not (out / RESULTS_CSV).exists()
    monkeypatch.undo()
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert (outcome.flown, outcome.reused) == (6, 2)
    pd.testing.assert_frame_equal(computed(outcome.table), computed(serial[1].table),
                                  check_exact=True)


def test_issue8_a_rerun_without_plots_drops_the_old_plots(plan, serial, tmp_path):
    out = copy_of(serial, tmp_path)
    run_sweep(plan, out, workers=1, quiet=True)
    assert sorted(p.name for p in out.iterdir()) == [RESULTS_CSV, RESULTS_PARQUET, RUNS_DIR,
                                                      SWEEP_JSON]
    assert len(list((out / RUNS_DIR).iterdir())) == 8


def test_issue8_a_failing_plot_keeps_the_previous_table_and_plots(plan, serial, tmp_path):
    out = copy_of(serial, tmp_path)
    before = {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()}

    def broken(*args):
        raise RuntimeError("plot failed")

    with pytest.raises(RuntimeError, match="plot failed"):
        run_sweep(plan, out, workers=1, plot=broken, quiet=True)
    assert {p.name: p.read_bytes() for p in out.iterdir() if p.is_file()} == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["copy"]


def test_issue8_a_sweep_into_a_directory_with_other_files_is_refused(plan, tmp_path):
    (tmp_path / "out").mkdir()
    (tmp_path / "out" / "notes.txt").write_text("mine")
    with pytest.raises(OutputError, match=r"holds files nfc does not write there \(notes.txt\)"):
        run_sweep(plan, tmp_path / "out", quiet=True)
    assert os.listdir(tmp_path / "out") == ["notes.txt"]


def test_issue8_an_unknown_scheduler_is_one_line_and_claims_nothing(tmp_path, capsys):
    out = tmp_path / "out"
    for address in ("bogus", "foo://x:1"):
        code = main(["sweep", str(TINY), "--out", str(out), "--scheduler", address, "--quiet"])
        stderr = capsys.readouterr().err
        assert code == 2 and stderr.count("\n") == 1
        assert stderr.startswith(f"nfc: error: cannot connect to the Dask scheduler at "
                                 f"'{address}': ValueError: ")
    assert not out.exists()


@pytest.mark.parametrize("workers", ["-1", "1025", "1e3", "two"])
def test_issue8_odd_worker_counts_are_usage_errors(tmp_path, capsys, workers):
    code = main(["sweep", str(TINY), "--out", str(tmp_path / "out"), "--workers", workers])
    stderr = capsys.readouterr().err
    assert code == 2 and stderr.count("\n") == 1
    assert f"argument --workers: expected an integer from 1 to 1024, got '{workers}'" in stderr


def long_sweep(tmp_path) -> Path:
    """tiny.yaml's maneuver at 1000 speeds drawn from 140-160 m/s (2000 runs, about a
    minute on two workers): a sweep that is still flying when a test interrupts it,
    however fast the machine (tiny.yaml's 8 runs can end first)."""
    path = tmp_path / "long.yaml"
    text = copy_sweep(tmp_path).read_text(encoding="utf-8")
    for old, new in (("{values: [150, 40]}", "{range: [140, 160]}"),
                     ("  faults[1].time_s: {values: [10, 0.5]}",
                      "sampling: {random: {samples: 1000, seed: 1}}")):
        assert old in text
        text = text.replace(old, new)
    path.write_text(text, encoding="utf-8")
    return path


def test_issue8_two_sweeps_into_one_directory_are_refused_and_sigterm_stops_the_workers(
        tmp_path):
    """The second of two sweeps started into one DIR is refused at once; SIGTERM to the
    first stops it (exit 130) and leaves no worker process."""
    import psutil

    out = tmp_path / "out"
    first_sweep = long_sweep(tmp_path)
    other = copy_sweep(tmp_path, ("name: tiny", "name: other"))
    first = subprocess.Popen([sys.executable, "-m", "nfc.cli", "sweep", str(first_sweep),
                              "--out", str(out), "--workers", "2", "--quiet"],
                             stdout=subprocess.PIPE,
                             stderr=subprocess.PIPE, text=True)
    try:
        deadline = time.monotonic() + 60
        while not (out / RUNS_DIR).is_dir() and time.monotonic() < deadline:
            time.sleep(0.05)  # the runs directory: claimed, workers starting
        second = subprocess.run([sys.executable, "-m", "nfc.cli", "sweep", str(other), "--out",
                                 str(out), "--quiet"], capture_output=True, text=True, timeout=60)
        assert second.returncode == 2
        assert second.stderr == (f"nfc: error: {out} is in use by another nfc process "
                                 f"(pid {first.pid})\n")
        workers = psutil.Process(first.pid).children(recursive=True)
        first.send_signal(signal.SIGTERM)
        _, stderr = first.communicate(timeout=30)
    finally:
        first.kill()
    assert (first.returncode, stderr) == (130, "nfc: interrupted\n")
    assert workers
    _, alive = psutil.wait_procs(workers, timeout=5)
    assert alive == []
    assert not (out / RESULTS_CSV).exists()


def test_issue34_sweep_json_records_the_versions_and_the_platform(serial):
    from nfc.provenance import provenance

    record = json.loads((serial[0] / SWEEP_JSON).read_text(encoding="utf-8"))
    assert record["versions"] == provenance()["versions"]
    assert set(record["versions"]) == {"nfc", "jsbsim", "numpy", "scipy", "numba", "python"}
    assert record["platform"] == provenance()["platform"]

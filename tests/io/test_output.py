"""Tests of nfc.io.output: whole-or-nothing files, strict JSON, exact CSV, run outputs."""
import io
import json
import math
import os
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from nfc.io import output
from nfc.plots.plotting import render_run
from nfc.io.output import (json_text, run_files, write_bytes, write_csv, write_json, write_run,
                        write_text)
from nfc.campaign.runner import run_scenario
from nfc.config.scenario import load_scenario

ROOT = Path(__file__).resolve().parents[2]


def strict_json(text):
    """json.loads that refuses NaN and Infinity."""
    def refuse(name):
        raise ValueError(f"non-standard JSON constant {name}")

    return json.loads(text, parse_constant=refuse)


def fail_fsync(fd):
    raise OSError(28, "No space left on device")


@pytest.fixture(scope="module")
def doublet_result():
    return run_scenario(load_scenario(ROOT / "scenarios" / "doublet.yaml"))


@pytest.fixture(scope="module")
def departure_result():
    return run_scenario(load_scenario(Path(__file__).parents[1] / "data" / "cli" /
                                      "alpha_departure.yaml"))


# ----------------------------------------------------------- atomic files
def test_write_text_creates_and_replaces_whole(tmp_path):
    path = tmp_path / "note.txt"
    write_text(path, "a much longer first version\n" * 100)
    write_text(path, "short\n")
    assert path.read_text() == "short\n"
    assert os.listdir(tmp_path) == ["note.txt"]


def test_failure_while_writing_leaves_no_file(tmp_path, monkeypatch):
    monkeypatch.setattr(output.os, "fsync", fail_fsync)
    with pytest.raises(OSError, match="No space"):
        write_bytes(tmp_path / "data.bin", b"x" * 100_000)
    assert os.listdir(tmp_path) == []


def test_failure_while_writing_keeps_the_old_file_whole(tmp_path, monkeypatch):
    path = tmp_path / "summary.json"
    write_json(path, {"version": 1})
    monkeypatch.setattr(output.os, "fsync", fail_fsync)
    with pytest.raises(OSError):
        write_json(path, {"version": 2, "long": list(range(1000))})
    assert strict_json(path.read_text()) == {"version": 1}
    assert os.listdir(tmp_path) == ["summary.json"]


def test_interrupt_during_rename_removes_the_temporary_file(tmp_path, monkeypatch):
    def interrupted(src, dst):
        raise KeyboardInterrupt

    monkeypatch.setattr(output.os, "replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_text(tmp_path / "out.txt", "text")
    assert os.listdir(tmp_path) == []


def test_serialisation_failure_creates_no_file(tmp_path):
    with pytest.raises(TypeError):
        write_json(tmp_path / "bad.json", {"ok": 1, "not json": object()})
    assert os.listdir(tmp_path) == []


def test_written_file_follows_the_umask(tmp_path):
    old = os.umask(0o022)
    try:
        write_text(tmp_path / "f.txt", "x")
    finally:
        os.umask(old)
    assert (tmp_path / "f.txt").stat().st_mode & 0o777 == 0o644


# ------------------------------------------------------------------- JSON
def test_json_writes_non_finite_numbers_as_null_in_insertion_order(tmp_path):
    obj = {"z": math.nan, "a": [1.5, math.inf, -math.inf], "n": np.float64(2.5),
           "i": np.int64(3), "t": (1, 2), "arr": np.array([0.5, np.nan]), "none": None,
           "flag": True}
    write_json(tmp_path / "x.json", obj)
    text = (tmp_path / "x.json").read_text()
    assert strict_json(text) == {"z": None, "a": [1.5, None, None], "n": 2.5, "i": 3,
                                 "t": [1, 2], "arr": [0.5, None], "none": None, "flag": True}
    assert list(strict_json(text)) == ["z", "a", "n", "i", "t", "arr", "none", "flag"]
    assert text.startswith('{\n  "z": null') and text.endswith("}\n")


def test_json_text_keeps_full_precision():
    assert strict_json(json_text({"x": 0.1 + 0.2}))["x"] == 0.1 + 0.2


# -------------------------------------------------------------------- CSV
def test_csv_round_trips_exactly_without_index(tmp_path):
    rng = np.random.default_rng(1)
    values = rng.normal(size=(200, 3)) * 10.0 ** rng.integers(-12, 12, size=(200, 3))
    values[3, 1] = np.nan
    frame = pd.DataFrame(values, columns=["time_s", "alpha_deg", "q_dps"])
    write_csv(tmp_path / "a.csv", frame)
    text = (tmp_path / "a.csv").read_text()
    assert text.splitlines()[0] == "time_s,alpha_deg,q_dps"
    back = pd.read_csv(io.StringIO(text))
    assert np.array_equal(back.to_numpy(), values, equal_nan=True)
    write_csv(tmp_path / "b.csv", frame.copy())
    assert (tmp_path / "a.csv").read_bytes() == (tmp_path / "b.csv").read_bytes()
    assert b"\r" not in (tmp_path / "a.csv").read_bytes()


# --------------------------------------------------------------- write_run
def test_write_run_writes_csv_and_summary(tmp_path, doublet_result):
    out_dir = tmp_path / "deep" / "run"
    summary = write_run(doublet_result, out_dir)
    assert sorted(os.listdir(out_dir)) == ["summary.json", "timeseries.csv"]
    assert strict_json((out_dir / "summary.json").read_text()) == json.loads(json_text(summary))
    assert summary["complete"] is True and "settings" not in summary
    frame = pd.read_csv(out_dir / "timeseries.csv")
    assert list(frame.columns) == list(doublet_result.columns)
    assert np.array_equal(frame.to_numpy(), doublet_result.data)


def test_write_run_adds_settings_only_when_given(tmp_path, doublet_result):
    summary = write_run(doublet_result, tmp_path, settings={"learning_rate": 0.002})
    assert summary["settings"] == {"learning_rate": 0.002}
    assert strict_json((tmp_path / "summary.json").read_text())["settings"] == {
        "learning_rate": 0.002}


def test_write_run_writes_an_incomplete_run(tmp_path, departure_result):
    summary = write_run(departure_result, tmp_path)
    written = strict_json((tmp_path / "summary.json").read_text())
    assert written["complete"] is False and written["stop_reason"] == summary["stop_reason"]
    assert "angle of attack" in written["stop_reason"]
    assert len(pd.read_csv(tmp_path / "timeseries.csv")) == len(departure_result.data)


def test_write_run_with_plots(tmp_path, doublet_result):
    write_run(doublet_result, tmp_path, plot=render_run)
    assert sorted(p.name for p in run_files(tmp_path, plots=True)) == sorted(os.listdir(tmp_path))
    assert (tmp_path / "timeseries.png").read_bytes()[:4] == b"\x89PNG"


def test_failing_plot_leaves_nothing_written(tmp_path, doublet_result, monkeypatch):
    def broken(*args, **kwargs):
        raise RuntimeError("plot failed")

    with pytest.raises(RuntimeError, match="plot failed"):
        write_run(doublet_result, tmp_path / "run", plot=broken)
    assert not (tmp_path / "run").exists()


# ------------------------------------------------------- output directories (issue 8)
SET_A = {"timeseries.csv": "a,b\n1,2\n", "summary.json": "{}\n", "timeseries.png": "png A"}


def write_set(directory, files):
    for name, text in files.items():
        write_text(Path(directory) / name, text)


def contents(directory):
    return {p.name: p.read_text() for p in Path(directory).iterdir()}


def test_issue8_second_holder_of_an_output_directory_is_refused(tmp_path):
    with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT):
        with pytest.raises(output.OutputError, match=rf"^{tmp_path / 'out'} is in use by "
                                                     rf"another nfc process \(pid {os.getpid()}\)$"):
            output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT).__enter__()
    with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT):  # released
        pass


@pytest.mark.parametrize("below", ["", "out"])
def test_an_output_path_at_or_below_a_file_names_the_file(tmp_path, below):
    (tmp_path / "a_file").write_text("mine\n")
    given = tmp_path / "a_file" / below if below else tmp_path / "a_file"
    with pytest.raises(output.OutputError, match=rf"^{given}: {tmp_path / 'a_file'} is a file, "
                                                 "not a directory: give a directory"):
        output.OutputDirectory(given, output.RUN_LAYOUT).__enter__()
    assert (tmp_path / "a_file").read_text() == "mine\n"


def test_issue8_a_directory_nothing_was_written_to_is_not_left_behind(tmp_path):
    with output.OutputDirectory(tmp_path / "deep" / "out", output.RUN_LAYOUT) as out:
        assert (out.path / output.LOCK_FILE).read_text() == f"{os.getpid()}\n"
    assert not (tmp_path / "deep" / "out").exists()


def test_issue8_rerun_replaces_the_set_whole_and_drops_a_stale_plot(tmp_path):
    with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
        with out.replace() as stage:
            write_set(stage, SET_A)
    with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
        with out.replace() as stage:
            write_set(stage, {"timeseries.csv": "B\n", "summary.json": "{\"b\": 1}\n"})
    assert contents(tmp_path / "out") == {"timeseries.csv": "B\n", "summary.json": "{\"b\": 1}\n"}
    assert os.listdir(tmp_path) == ["out"]  # no staging or old directory left


@pytest.mark.parametrize("failure", [OSError(28, "No space left on device"), KeyboardInterrupt])
def test_issue8_a_failure_while_writing_the_set_keeps_the_old_one(tmp_path, failure):
    with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
        with out.replace() as stage:
            write_set(stage, SET_A)
    with pytest.raises(type(failure) if isinstance(failure, OSError) else failure):
        with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
            with out.replace() as stage:
                write_text(stage / "timeseries.csv", "half of the new set\n")
                raise failure
    assert contents(tmp_path / "out") == SET_A
    assert os.listdir(tmp_path) == ["out"]


def test_issue8_a_full_disk_names_the_file_in_the_output_directory(tmp_path, monkeypatch):
    monkeypatch.setattr(output.os, "fsync", fail_fsync)
    with pytest.raises(OSError) as caught:
        with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
            with out.replace() as stage:
                write_text(stage / "timeseries.csv", "x")
    assert (caught.value.errno, caught.value.filename) == (28, str(tmp_path / "out" /
                                                                   "timeseries.csv"))
    assert os.listdir(tmp_path) == []


def test_issue8_sets_are_exchanged_without_renameat2_too(tmp_path, monkeypatch):
    monkeypatch.setattr(output, "_renameat2", lambda: None)
    for files in (SET_A, {"summary.json": "new\n"}):
        with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT) as out:
            with out.replace() as stage:
                write_set(stage, files)
    assert contents(tmp_path / "out") == {"summary.json": "new\n"}
    assert os.listdir(tmp_path) == ["out"]


def test_issue8_kept_entries_are_linked_into_the_new_set(tmp_path):
    layout = output.Layout(frozenset({"table.csv", "record.json"}),
                           {"runs": output.Layout(patterns=("*.json",))})
    with output.OutputDirectory(tmp_path / "out", layout) as out:
        (out.path / "runs").mkdir()
        write_text(out.path / "runs" / "1.json", "one\n")
        write_text(out.path / "record.json", "record\n")
        write_text(out.path / "table.csv", "old table\n")
        inode = (out.path / "runs" / "1.json").stat().st_ino
        with out.replace(keep=("record.json", "runs", "missing")) as stage:
            write_text(stage / "table.csv", "new table\n")
    assert sorted(os.listdir(tmp_path / "out")) == ["record.json", "runs", "table.csv"]
    assert (tmp_path / "out" / "table.csv").read_text() == "new table\n"
    assert (tmp_path / "out" / "record.json").read_text() == "record\n"
    assert (tmp_path / "out" / "runs" / "1.json").stat().st_ino == inode


@pytest.mark.parametrize("entry", ["notes.txt", "timeseries.csv/", "sub/file"])
def test_issue8_a_directory_with_files_nfc_does_not_write_is_refused_not_emptied(tmp_path,
                                                                                entry):
    target = tmp_path / "out" / entry.rstrip("/")
    target.parent.mkdir(parents=True)
    target.mkdir() if entry.endswith("/") else target.write_text("mine")
    before = sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*"))
    with pytest.raises(output.OutputError, match="holds files nfc does not write there "
                                                 rf"\({entry.split('/')[0]}"):
        with output.OutputDirectory(tmp_path / "out", output.RUN_LAYOUT):
            pass
    assert sorted(p.relative_to(tmp_path) for p in tmp_path.rglob("*")) == before


def test_issue8_the_current_directory_and_empty_text_are_refused(tmp_path, monkeypatch):
    (tmp_path / "here").mkdir()
    monkeypatch.chdir(tmp_path / "here")
    for given in (".", "..", str(tmp_path / "here"), ""):
        with pytest.raises(output.OutputError, match="current directory|empty text"):
            output.OutputDirectory(given, output.RUN_LAYOUT)


def test_issue8_a_name_too_long_for_the_staging_sibling_is_refused(tmp_path):
    with pytest.raises(output.OutputError, match="longer than 200 bytes"):
        output.OutputDirectory(tmp_path / ("d" * 201), output.RUN_LAYOUT)


def test_issue8_a_symbolic_link_is_followed_and_a_loop_is_an_os_error(tmp_path):
    (tmp_path / "real").mkdir()
    (tmp_path / "link").symlink_to(tmp_path / "real")
    with output.OutputDirectory(tmp_path / "link", output.RUN_LAYOUT) as out:
        with out.replace() as stage:
            write_set(stage, {"summary.json": "{}\n"})
    assert (tmp_path / "link").is_symlink() and contents(tmp_path / "real") == {
        "summary.json": "{}\n"}
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    with pytest.raises(OSError, match="symbolic links"):
        output.OutputDirectory(tmp_path / "a", output.RUN_LAYOUT)


def test_issue8_leftovers_of_a_killed_writer_are_removed_by_the_next_holder(tmp_path):
    out_dir = tmp_path / "out"
    out_dir.mkdir()
    (out_dir / output.LOCK_FILE).write_text("12345\n")  # its lock: dead with it
    (out_dir / ".summary.json.0123456789ab.tmp").write_text("half")
    leftover = tmp_path / ".out.nfc-new-deadbeef"
    leftover.mkdir()
    write_text(leftover / output.STAGE_MARKER,  # what a killed writer leaves (issue 35)
               json.dumps({"nfc": "staging directory", "of": str(out_dir)}))
    write_text(leftover / "summary.json", "half\n")
    (tmp_path / ".other.nfc-new-deadbeef").mkdir()  # another directory's: kept
    with output.OutputDirectory(out_dir, output.RUN_LAYOUT) as out:
        assert not leftover.exists()
        with out.replace() as stage:
            write_set(stage, {"summary.json": "{}\n"})
    assert sorted(os.listdir(tmp_path)) == [".other.nfc-new-deadbeef", "out"]
    assert os.listdir(out_dir) == ["summary.json"]

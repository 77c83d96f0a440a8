"""Issue 35: a sweep's resume files are data (nfc.campaign.sweep): every ``runs/*.json``
and ``sweep.json`` is read with a size and a depth limit and validated before use;
one that is not valid is flown again (written again) with a one-line note, never a
traceback."""
from __future__ import annotations

import io
import json
import shutil
from pathlib import Path

import pandas as pd
import pytest

from nfc.campaign.sweep import (RESULTS_PARQUET, RUNS_DIR, SWEEP_JSON, prepare, results_table,
                                run_sweep)
from nfc.cli import main
from nfc.config.sweepfile import load_sweep
from nfc.errors import ConfigError

BASE = """\
name: quick
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 0.3
commands: {alpha_deg: trim, beta_deg: 0, mu_dot_dps: 0}
"""
SWEEP = """\
name: quick-sweep
base: base.yaml
controllers: [p]
parameters:
  initial.vt_mps: {values: [150, 152]}
"""


@pytest.fixture(scope="module")
def flown(tmp_path_factory):
    """The sweep file, its plan and a directory it was flown into."""
    root = tmp_path_factory.mktemp("quick")
    (root / "base.yaml").write_text(BASE, encoding="utf-8")
    (root / "sweep.yaml").write_text(SWEEP, encoding="utf-8")
    plan = prepare(load_sweep(root / "sweep.yaml"))
    outcome = run_sweep(plan, root / "out", workers=1, quiet=True)
    return root, plan, outcome


def copy(flown, tmp_path) -> Path:
    shutil.copytree(flown[0] / "out", tmp_path / "out")
    return tmp_path / "out"


def first_run_file(out: Path, plan) -> Path:
    return out / RUNS_DIR / f"{plan.runs[0].run_id}.json"


def edited(path: Path, **changes) -> None:
    row = json.loads(path.read_text(encoding="utf-8"))
    row.update(changes)
    path.write_text(json.dumps(row), encoding="utf-8")


@pytest.mark.parametrize("change, reason", [
    ({"alpha_rms_err_deg": "0.1 deg"}, "'alpha_rms_err_deg' is '0.1 deg'"),
    ({"alpha_rms_err_deg": {"value": 0.1}}, "'alpha_rms_err_deg' is {'value': 0.1}"),
    ({"complete": "yes"}, "'complete' is 'yes'"),
    ({"frames": 30.5}, "'frames' is 30.5"),
    ({"status": "done"}, "'status' is 'done'"),
    ({"sample": "0"}, "'sample' is '0'"),
    ({"initial.vt_mps": 151.0}, "its parameter 'initial.vt_mps' is not the sample's"),
    ({"note": [1, 2]}, "'note' is [1, 2]"),
    ({"big": 10**30}, "'big' is 1000000000000000000000000000000"),
])
def test_issue35_5_a_hand_edited_run_file_is_flown_again_with_a_note(flown, tmp_path, change,
                                                                     reason):
    root, plan, reference = flown
    out = copy(flown, tmp_path)
    path = first_run_file(out, plan)
    edited(path, **change)
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert (outcome.flown, outcome.reused) == (1, 1) and outcome.unreadable == (path,)
    assert len(outcome.notes) == 1 and outcome.notes[0].startswith(
        f"{path} was not a valid run record ({reason}")
    assert outcome.notes[0].endswith("; its run was flown again") and "\n" not in outcome.notes[0]
    pd.testing.assert_frame_equal(outcome.table.drop(columns="wall_time_s"),
                                  reference.table.drop(columns="wall_time_s"))


@pytest.mark.parametrize("data, reason", [
    (b"[" * 100_000 + b"]" * 100_000, "nested deeper than 32 levels"),
    (b'{"sample": NaN}', "not JSON (the constant NaN)"),
    (b"{" + b'"k": 1, ' * 200_000 + b'"z": 0}', "larger than 1048576 bytes"),
    (b"\xef\xbb\xbf{}", "not JSON"),
])
def test_issue35_5_a_damaged_run_file_is_flown_again_never_a_traceback(flown, tmp_path, data,
                                                                       reason):
    root, plan, _ = flown
    out = copy(flown, tmp_path)
    path = first_run_file(out, plan)
    path.write_bytes(data)
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert outcome.flown == 1 and reason in outcome.notes[0]
    assert json.loads(path.read_text(encoding="utf-8"))["sample"] == 0


@pytest.mark.parametrize("record", [
    b"[" * 100_000, b'{"name": 3}', b'{"name": "quick-sweep"}', b"\xff", b"null",
    b'{"name": "quick-sweep", "source": "s", "sha256": "x", "text": ""}'])
def test_issue35_5_a_damaged_sweep_record_is_written_again_with_a_note(flown, tmp_path, record):
    root, plan, _ = flown
    out = copy(flown, tmp_path)
    (out / SWEEP_JSON).write_bytes(record)
    outcome = run_sweep(plan, out, workers=1, quiet=True)
    assert outcome.flown == 0 and len(outcome.notes) == 1
    assert outcome.notes[0].startswith(f"{out / SWEEP_JSON} was not a valid sweep record (")
    assert json.loads((out / SWEEP_JSON).read_text())["name"] == "quick-sweep"


def test_issue35_5_a_valid_record_of_another_sweep_is_still_refused(flown, tmp_path):
    root, plan, _ = flown
    out = copy(flown, tmp_path)
    edited(out / SWEEP_JSON, name="another")
    with pytest.raises(ConfigError, match="holds the results of sweep 'another'"):
        run_sweep(plan, out, workers=1, quiet=True)


def test_issue35_5_the_cli_notes_each_damaged_file_in_one_line(flown, tmp_path, capsys):
    root, plan, _ = flown
    out = copy(flown, tmp_path)
    first_run_file(out, plan).write_bytes(b"[" * 100_000)
    edited(out / RUNS_DIR / f"{plan.runs[1].run_id}.json", alpha_rms_err_deg="text")
    (out / SWEEP_JSON).write_bytes(b'{"name": [1]}')
    code = main(["sweep", str(root / "sweep.yaml"), "--out", str(out), "--workers", "1",
                 "--quiet", "--no-plots"])
    stdout, stderr = capsys.readouterr()
    assert code == 0, stderr
    lines = stderr.splitlines()
    assert len(lines) == 3 and all(line.startswith("nfc: note: ") for line in lines), stderr
    assert "2 flown now" in stdout
    assert len(pd.read_parquet(out / RESULTS_PARQUET)) == 2


def test_issue35_5_a_controller_key_of_two_kinds_is_one_column_of_text():
    rows = [{"sample": 0, "controller": "c", "status": "ok", "error": None, "gain": 1.5},
            {"sample": 1, "controller": "c", "status": "ok", "error": None, "gain": "high"},
            {"sample": 2, "controller": "c", "status": "ok", "error": None, "gain": True}]
    table = results_table(rows, {})
    assert table["gain"].tolist() == ["1.5", "high", "true"]
    table.to_parquet(io.BytesIO())  # Parquet takes one kind per column


def test_issue35_5_the_row_schema_knows_every_metric_of_a_run(flown):
    from nfc.campaign.metrics import metric_keys, metric_kind

    root, plan, outcome = flown
    row = json.loads(next((root / "out" / RUNS_DIR).glob("*.json")).read_text())
    others = set(row) - set(metric_keys())
    assert others == {"sample", "initial.vt_mps", "status", "error", "design_vt_mps"}
    kinds = {"text": str, "flag": bool, "count": int, "number": (int, float)}
    # P has no network: its row leaves neurons_final out (issue 34), every other key is there
    assert set(metric_keys()) - set(row) == {"neurons_final"}
    for key in set(metric_keys()) & set(row):
        value = row[key]
        assert value is None or (isinstance(value, kinds[metric_kind(key)])
                                 and (metric_kind(key) == "flag") == isinstance(value, bool)), key

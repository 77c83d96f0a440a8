"""Issue 35 through the command line: hostile inputs end in one line and the right exit
code, never a traceback, a file touched outside ``--out`` or a user's file lost."""
from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest

from nfc.cli import main

ROOT = Path(__file__).resolve().parents[1]
DATA = Path(__file__).parent / "data"
OPEN_LOOP = ROOT / "scenarios" / "doublet.yaml"
SHORT = """\
name: {name}
aircraft: f16_tp1538
initial: {{vt_mps: 152.4, alt_m: 1000}}
duration_s: {duration}
commands:
  alpha_deg: {{interp: smooth, points: [[0, trim], [0.5, 4]]}}
  beta_deg: 0
  mu_dot_dps: 0
"""


@pytest.fixture
def nfc(capsys):
    """Run ``nfc ARGS`` in-process: (exit code, stdout, stderr)."""
    def run(*args):
        code = main([str(a) for a in args])
        out, err = capsys.readouterr()
        return code, out, err

    return run


def one_line_error(code, err, *fragments):
    assert code == 2, err
    assert err.startswith("nfc: error: ") and err.count("\n") == 1, err
    assert "Traceback" not in err
    for fragment in fragments:
        assert fragment in err, err


def short_scenario(tmp_path: Path, name: str = "short", duration: float = 0.5) -> Path:
    path = tmp_path / f"{name}.yaml"
    path.write_text(SHORT.format(name=json.dumps(name), duration=duration), encoding="utf-8")
    return path


# ----------------------------------------------------------- 1. the lock file
def test_issue35_1_a_symlinked_lock_file_overwrites_nothing_outside_out(nfc, tmp_path,
                                                                       monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("victim.txt").write_text("the user's text\n")
    Path("o").mkdir()
    Path("o/.nfc.lock").symlink_to("../victim.txt")
    code, out, err = nfc("run", OPEN_LOOP, "--out", "o")
    one_line_error(code, err, "o: .nfc.lock is a symbolic link")
    assert Path("victim.txt").read_text() == "the user's text\n"
    assert os.readlink("o/.nfc.lock") == "../victim.txt"

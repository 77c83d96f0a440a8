"""The committed JSBSim XML is what scripts/generate_f16_tp1538.py makes from the data.

A change to the tables in aircraft/f16_tp1538/data or to the generator without
rerunning it (``make xml``) fails here.
"""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
GENERATOR = ROOT / "scripts" / "generate_f16_tp1538.py"


def test_committed_xml_is_up_to_date():
    done = subprocess.run([sys.executable, str(GENERATOR), "--check"], capture_output=True,
                          text=True)
    assert done.returncode == 0, done.stderr


def test_check_notices_a_stale_file(tmp_path, monkeypatch):
    """--check compares against a fresh generation: a one-character edit is stale."""
    sys.path.insert(0, str(GENERATOR.parent))
    try:
        import generate_f16_tp1538 as gen
    finally:
        sys.path.remove(str(GENERATOR.parent))
    stale = tmp_path / "f16_tp1538.xml"
    stale.write_text(gen.document().replace("20500", "20501", 1))
    monkeypatch.setattr(gen, "OUTPUT", stale)
    monkeypatch.setattr(gen, "ROOT", tmp_path)
    assert gen.main(["--check"]) == 1
    stale.write_text(gen.document())
    assert gen.main(["--check"]) == 0

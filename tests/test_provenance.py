"""nfc.provenance (issue 34): versions and platform in every summary.json."""
from __future__ import annotations

import json
import platform
from importlib import metadata

from nfc.campaign.runner import run_scenario
from nfc.config.scenario import load_scenario
from nfc.io.output import write_run
from nfc.provenance import provenance
from nfc.resources import scenario_path


def test_issue34_provenance_names_the_versions_and_the_platform():
    record = provenance()
    assert set(record) == {"versions", "platform"}
    versions = record["versions"]
    assert list(versions) == ["nfc", "jsbsim", "numpy", "scipy", "numba", "python"]
    assert versions["jsbsim"] == metadata.version("jsbsim")
    assert versions["python"] == platform.python_version()
    assert record["platform"] == platform.platform()


def test_issue34_summary_json_records_them(tmp_path):
    written = write_run(run_scenario(load_scenario(scenario_path("doublet"))), tmp_path)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["versions"] == provenance()["versions"] == written["versions"]
    assert summary["platform"] == provenance()["platform"]

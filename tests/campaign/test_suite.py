"""Issue 10: a shortened envelope suite through the command line, both halves."""
from __future__ import annotations

from pathlib import Path

import pandas as pd

from nfc.cli import main
from nfc.config.sweepfile import load_sweep

SUITE = Path(__file__).parents[1] / "data" / "suites" / "short_suite.yaml"


def test_issue10_a_short_suite_flies_each_half_with_the_new_metrics(tmp_path, capsys):
    tables = {}
    for half in ("tuning", "validation"):
        out = tmp_path / half
        assert main(["sweep", str(SUITE), "--half", half, "--out", str(out), "--workers", "2",
                     "--no-plots", "--quiet"]) == 0
        tables[half] = pd.read_csv(out / "results.csv")
    indices = {half: set(t["sample"]) for half, t in tables.items()}
    assert not indices["tuning"] & indices["validation"]
    assert indices["tuning"] | indices["validation"] == set(range(6))
    for table in tables.values():
        assert set(table["controller"]) == {"p", "grbf"}
        assert (table["status"] == "ok").all()
        for column in ("unstable", "settled", "aileron_cmd_position_limit_frac",
                       "maneuver.shape", "maneuver.throttle"):
            assert column in table
    out = capsys.readouterr().out
    assert "short-suite-tuning" in out and "short-suite-validation" in out


def test_issue10_a_split_suite_without_half_is_one_line(tmp_path, capsys):
    assert main(["sweep", str(SUITE), "--out", str(tmp_path / "x")]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "choose one (--half tuning" in err
    assert load_sweep(SUITE, half="all").name == "short-suite"

"""scripts/suite_table.py on sweeps of its own making (docs/guide.md, "Suites and their halves")."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pandas as pd

SCRIPT = Path(__file__).resolve().parents[2] / "scripts" / "suite_table.py"
SURFACES = ("elevator", "aileron", "rudder")


def _results(out: Path, rows: list[dict]) -> Path:
    out.mkdir()
    frame = pd.DataFrame([{"status": "ok", "unstable": False, "neurons_final": 0,
                           **{f"{s}_cmd_{k}_limit_frac": 0.0 for s in SURFACES
                              for k in ("position", "rate")}, **row} for row in rows])
    frame.to_csv(out / "results.csv", index=False)
    return out


def _table(*dirs: Path) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(SCRIPT), *map(str, dirs)], capture_output=True,
                          text=True, check=False)


def _case(sample: int, controller: str, alpha: float, mu_dot: float, beta: float) -> dict:
    return {"sample": sample, "controller": controller, "alpha_rms_err_deg": alpha,
            "mu_dot_rms_err_dps": mu_dot, "beta_max_abs_deg": beta}


def test_a_sweep_without_p_gets_its_table_and_no_targets(tmp_path):
    """The learning-rate band flies the GRBFN alone: its table, not a traceback."""
    band = _results(tmp_path / "band", [_case(k, "grbf", 0.4, 4.0, 1.2 + k) for k in range(3)])
    done = _table(band)
    assert done.returncode == 0, done.stderr
    assert "| grbf | 3 | 0 | 0 | 0 | 0 | 0.40 | 4.00 | 2.20 | 0 |" in done.stdout
    assert "no targets: they compare grbf with p, and these sweeps flew grbf" in done.stdout


def test_the_targets_count_the_cases_that_beat_p_on_all_three(tmp_path):
    rows = [_case(0, "p", 1.0, 5.0, 2.0), _case(0, "grbf", 0.5, 4.0, 1.0),   # wins
            _case(1, "p", 1.0, 5.0, 2.0), _case(1, "grbf", 1.1, 4.0, 1.0),   # loses on alpha
            _case(2, "p", 1.0, 5.0, 2.0), _case(2, "grbf", 0.9, 4.5, 1.5),   # wins
            _case(3, "p", 1.0, 5.0, 2.0), _case(3, "grbf", 0.9, 4.5, 2.5)]   # loses on beta
    rows += [_case(k, "p_sched", 1.0, 5.0, 2.0) for k in range(4)]
    done = _table(_results(tmp_path / "suite", rows))
    assert done.returncode == 0, done.stderr
    assert "| beats P on alpha RMS, mu_dot RMS and max |beta| in >= 90 % of the cases | 50% |" \
        in done.stdout
    assert "| never unstable or stopped early where P completes | 0 of 4 cases fail |" \
        in done.stdout


def test_a_missing_results_file_is_one_line_and_exit_2(tmp_path):
    done = _table(tmp_path / "nowhere")
    assert done.returncode == 2
    assert done.stderr.count("\n") == 1 and "no results.csv in" in done.stderr

"""Tests of the ``nfc`` command line, run in-process through :func:`nfc.cli.main`.

The trim numbers are the paper's (independent expectations): at 1000 m the
F-16 trims at alpha = 15.6474 deg, elevator = 0.5851 deg at 70 m/s and
elevator = -0.5803 deg at 152.4 m/s.
"""
import errno
import json
import os
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from nfc.config.ledger import load_ledger
from nfc.config.sweepfile import Draw, load_sweep
from nfc.io import output

ROOT = Path(__file__).resolve().parents[1]
DOUBLET = ROOT / "scenarios" / "doublet.yaml"
DATA = Path(__file__).parent / "data" / "cli"
PAPER_TOL_DEG = 0.05
TRIM_KEYS = ("alpha_deg", "beta_deg", "phi_deg", "theta_deg", "elevator_deg", "aileron_deg",
             "rudder_deg", "throttle", "residuals")
REQUIRED_COLUMNS = ("time_s", "vt_mps", "alt_m", "north_m", "east_m", "alpha_deg", "beta_deg",
                    "mu_dot_dps", "phi_deg", "theta_deg", "psi_deg", "p_dps", "q_dps", "r_dps",
                    "elevator_deg", "aileron_deg", "rudder_deg", "lef_deg", "throttle")
F16 = ["--aircraft", "f16_tp1538"]


def assert_one_line_error(code, out, err, *fragments):
    assert code == 2
    assert out == ""
    assert err.startswith("nfc: error: ") and err.endswith("\n") and err.count("\n") == 1, err
    for fragment in fragments:
        assert fragment in err


def trim_json(nfc, vt_mps, alt_m=1000, *extra):
    code, out, err = nfc("trim", *F16, "--vt-mps", vt_mps, "--alt-m", alt_m, "--json", *extra)
    assert code == 0, err
    return json.loads(out)


# ------------------------------------------------------------------ trim
def test_trim_json_reproduces_the_paper_at_70_mps(nfc):
    result = trim_json(nfc, 70)
    assert set(TRIM_KEYS) <= set(result)
    assert result["alpha_deg"] == pytest.approx(15.6474, abs=PAPER_TOL_DEG)
    assert result["elevator_deg"] == pytest.approx(0.5851, abs=PAPER_TOL_DEG)
    assert all(abs(r) < 1e-6 for r in result["residuals"].values())
    assert len(result["residuals"]) == 6
    assert 0.0 <= result["throttle"] <= 1.0
    assert result["phi_deg"] == 0.0


def test_trim_json_reproduces_the_paper_at_152_mps(nfc):
    result = trim_json(nfc, 152.4)
    assert result["elevator_deg"] == pytest.approx(-0.5803, abs=PAPER_TOL_DEG)
    assert max(abs(r) for r in result["residuals"].values()) < 1e-6
    assert 0.0 <= result["throttle"] <= 1.0


def test_trim_with_phi_as_lateral_unknown_has_zero_sideslip(nfc):
    result = trim_json(nfc, 152.4, 1000, "--lateral", "phi", "--psi-deg", "90")
    assert result["beta_deg"] == 0.0
    assert result["psi_deg"] == 90.0
    assert result["lateral_unknown"] == "phi"


def test_trim_table_is_readable(nfc):
    code, out, err = nfc("trim", *F16, "--vt-mps", 70, "--alt-m", 1000)
    assert code == 0 and err == ""
    lines = out.splitlines()
    assert "70 m/s" in lines[0] and "1000 m" in lines[0]
    alpha = next(line for line in lines if line.split()[0] == "alpha_deg")
    assert float(alpha.split()[1]) == pytest.approx(15.6474, abs=PAPER_TOL_DEG)
    assert alpha.split()[2] == "deg"
    assert any(line.split()[0] == "udot_mps2" for line in lines)


def test_trim_unknown_aircraft_names_it(nfc):
    assert_one_line_error(*nfc("trim", "--aircraft", "f22_raptor", "--vt-mps", 70,
                               "--alt-m", 1000), "f22_raptor")


def test_trim_of_an_impossible_condition_says_why(nfc):
    assert_one_line_error(*nfc("trim", *F16, "--vt-mps", 30, "--alt-m", 1000),
                          "no level-flight trim", "30 m/s")


@pytest.mark.parametrize("option, value", [("--vt-mps", "-3"), ("--vt-mps", "0"),
                                           ("--vt-mps", "fast"), ("--vt-mps", "nan"),
                                           ("--alt-m", "-1"), ("--alt-m", "inf"),
                                           ("--psi-deg", "north")])
def test_trim_rejects_bad_numbers(nfc, option, value):
    args = {"--vt-mps": "70", "--alt-m": "1000", option: value}
    flat = [item for pair in args.items() for item in pair]
    assert_one_line_error(*nfc("trim", *F16, *flat), f"argument {option}", f"'{value}'")


@pytest.mark.parametrize("args, fragment", [
    ((), "required"),
    (("trim", "--vt-mps", "70", "--alt-m", "1000"), "--aircraft"),
    (("trim", *F16, "--vt-mps", "70", "--alt-m", "1000", "--speed", "3"), "--speed"),
    (("trim", *F16, "--vt-mps", "70", "--alt-m", "1000", "--lateral", "psi"), "psi"),
    (("fly",), "fly"),
    (("run", str(DOUBLET)), "--out"),
])
def test_usage_errors_are_one_line(nfc, args, fragment):
    assert_one_line_error(*nfc(*args), fragment)


def test_help_exits_zero(nfc):
    code, out, _ = nfc("run", "--help")
    assert code == 0
    assert "--controller" in out and "exit" in out


def test_issue34_reproduce_help_counts_the_runs_it_flies(nfc, monkeypatch):
    """nfc reproduce --help builds its text from RUNS: no fixed number of runs."""
    from nfc.campaign import reproduce

    def help_text():
        code, out, _ = nfc("reproduce", "--help")
        assert code == 0
        return " ".join(out.split())

    text = help_text()
    assert f"roll {len(reproduce.RUNS)} times (" in text
    for key, run in reproduce.RUNS.items():
        assert f"{key}: {run.title}" in text
    two = dict(list(reproduce.RUNS.items())[:2])
    monkeypatch.setattr(reproduce, "RUNS", two)
    text = help_text()
    assert "roll 2 times (" in text
    assert all(key not in text for key in ("grbf_frozen", "grbf_eta_x3", "p_sched"))


def test_keyboard_interrupt_exits_130(nfc, monkeypatch):
    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("nfc.plant.trim.trim", interrupted)
    code, out, err = nfc("trim", *F16, "--vt-mps", 70, "--alt-m", 1000)
    assert code == 130
    assert out == "" and err.count("\n") == 1 and "interrupted" in err


def test_console_script_stdout_is_exactly_one_json_document():
    # A separate process: JSBSim's start-up banner would go to the real stdout.
    proc = subprocess.run([sys.executable, "-m", "nfc.cli", "trim", *F16, "--vt-mps", "152.4",
                           "--alt-m", "1000", "--json"], capture_output=True, text=True,
                          cwd=ROOT, timeout=60)
    assert proc.returncode == 0, proc.stderr
    assert json.loads(proc.stdout)["aircraft"] == "f16_tp1538"


# ------------------------------------------------------------- linearize
def test_linearize_json_has_named_rows_and_columns(nfc):
    code, out, err = nfc("linearize", *F16, "--vt-mps", 152.4, "--alt-m", 1000, "--json")
    assert code == 0, err
    result = json.loads(out)
    assert result["trim"]["vt_mps"] == 152.4
    model = result["model"]
    names = ("alpha_deg", "beta_deg", "p_dps", "q_dps", "r_dps")
    assert set(names) <= set(model["A"])
    assert all(set(names) <= set(row) for row in model["A"].values())
    assert set(names) <= set(model["B"])
    assert list(model["B"]["q_dps"]) == ["elevator_deg", "aileron_deg", "rudder_deg"]
    assert "mu_dot_dps" in model["C"]
    assert model["C"]["mu_dot_dps"]["p_dps"] == pytest.approx(np.cos(np.radians(
        result["trim"]["alpha_deg"])), abs=1e-6)
    # the short period pitches: dq'/d elevator is negative (elevator positive nose down)
    assert model["B"]["q_dps"]["elevator_deg"] < 0


def test_linearize_with_throttle_adds_an_input(nfc):
    code, out, _ = nfc("linearize", *F16, "--vt-mps", 152.4, "--alt-m", 1000, "--throttle",
                       "--json")
    assert code == 0
    assert json.loads(out)["model"]["input_names"][-1] == "throttle"


def test_linearize_text_shows_orders_matrices_and_eigenvalues(nfc):
    code, out, _ = nfc("linearize", *F16, "--vt-mps", 152.4, "--alt-m", 1000)
    assert code == 0
    assert "alpha_deg [deg]" in out and "p_dps [deg/s]" in out and "vt_mps [m/s]" in out
    for block in ("\nA ", "\nB\n", "\nC\n", "eigenvalues"):
        assert block in out
    eigen = out[out.index("eigenvalues"):].splitlines()[1:]
    assert len(eigen) == 10


def test_linearize_rejects_bad_numbers(nfc):
    assert_one_line_error(*nfc("linearize", *F16, "--vt-mps", "-3", "--alt-m", 1000),
                          "--vt-mps")


# ------------------------------------------------------------------- run
def run_ok(nfc, out_dir, *extra, scenario=DOUBLET):
    code, out, err = nfc("run", scenario, "--out", out_dir, *extra)
    assert code == 0, err
    return out


def test_run_doublet_writes_one_row_per_frame_from_the_trim(nfc, tmp_path):
    out = run_ok(nfc, tmp_path / "doublet")
    csv, summary_path = tmp_path / "doublet" / "timeseries.csv", tmp_path / "doublet" / "summary.json"
    assert f"wrote {csv}" in out.splitlines() and f"wrote {summary_path}" in out.splitlines()
    frame = pd.read_csv(csv)
    assert set(REQUIRED_COLUMNS) <= set(frame.columns)
    assert len(frame) == 601
    assert np.allclose(np.diff(frame["time_s"]), 0.01)
    assert frame["time_s"].iloc[0] == 0.0 and frame["time_s"].iloc[-1] == pytest.approx(6.0)
    trim = trim_json(nfc, 152.4)
    first = frame.iloc[0]
    assert first["alpha_deg"] == pytest.approx(trim["alpha_deg"], abs=1e-9)
    assert first["vt_mps"] == pytest.approx(152.4) and first["alt_m"] == pytest.approx(1000)
    assert (first["p_dps"], first["q_dps"], first["r_dps"]) == (0.0, 0.0, 0.0)
    assert first["elevator_deg"] == pytest.approx(trim["elevator_deg"], abs=1e-9)
    # the doublet: 2 deg nose up about the trim between 1 and 1.5 s (after the actuator)
    assert frame.loc[frame["time_s"].round(2) == 1.45, "elevator_deg"].item() == pytest.approx(
        trim["elevator_deg"] - 2.0, abs=0.05)
    summary = json.loads(summary_path.read_text())
    assert summary["scenario"] == "elevator-doublet" and summary["controller"] == "none"
    assert summary["complete"] is True and summary["stop_reason"] is None
    assert summary["frames"] == 601
    assert "settings" not in summary
    assert "complete" in out and "601 frames" in out


def test_run_is_reproducible_byte_for_byte(nfc, tmp_path):
    run_ok(nfc, tmp_path / "a")
    run_ok(nfc, tmp_path / "b")
    first = (tmp_path / "a" / "timeseries.csv").read_bytes()
    assert first == (tmp_path / "b" / "timeseries.csv").read_bytes()
    run_ok(nfc, tmp_path / "a")  # into the same directory: replaced whole
    assert (tmp_path / "a" / "timeseries.csv").read_bytes() == first
    assert sorted(os.listdir(tmp_path / "a")) == ["summary.json", "timeseries.csv"]
    assert sorted(os.listdir(tmp_path)) == ["a", "b"]


def test_run_closed_loop_with_plots(nfc, tmp_path):
    out = run_ok(nfc, tmp_path / "grbf", "--controller", "grbf", "--plots")
    png = tmp_path / "grbf" / "timeseries.png"
    assert f"wrote {png}" in out.splitlines()
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    frame = pd.read_csv(tmp_path / "grbf" / "timeseries.csv")
    assert {"alpha_cmd_deg", "elevator_nn_deg", "neurons"} <= set(frame.columns)
    summary = json.loads((tmp_path / "grbf" / "summary.json").read_text())
    assert summary["controller"] == "grbf" and summary["complete"] is True
    assert summary["settings"]["design"]["vt_mps"] == 70.0
    assert "alpha_rms_err_deg" in out


def test_run_scenario_with_a_misspelled_key_names_file_line_and_key(nfc, tmp_path):
    scenario = DATA / "misspelled_key.yaml"
    assert_one_line_error(*nfc("run", scenario, "--out", tmp_path / "x"),
                          f"{scenario}:6", "duraton_s")
    assert not (tmp_path / "x").exists()


def test_run_scenario_with_an_unknown_aircraft_names_file_and_line(nfc, tmp_path):
    scenario = DATA / "unknown_aircraft.yaml"
    assert_one_line_error(*nfc("run", scenario, "--out", tmp_path / "x"),
                          f"{scenario}:3", "f22_raptor")


def test_run_that_leaves_the_data_is_written_incomplete_and_exits_3(nfc, tmp_path):
    code, out, err = nfc("run", DATA / "alpha_departure.yaml", "--out", tmp_path / "dep")
    assert code == 3
    assert err.count("\n") == 1 and "angle of attack" in err
    frame = pd.read_csv(tmp_path / "dep" / "timeseries.csv")
    summary = json.loads((tmp_path / "dep" / "summary.json").read_text())
    assert summary["complete"] is False and summary["diverged"] is True
    stop_time_s = frame["time_s"].iloc[-1]
    assert 0.5 < stop_time_s < 10.0
    assert summary["frames"] == len(frame)
    assert f"t = {stop_time_s:.2f} s" in summary["stop_reason"]
    assert "angle of attack" in summary["stop_reason"]
    assert frame["alpha_deg"].iloc[-1] > 90.0 and (frame["alpha_deg"].iloc[:-1] <= 90.0).all()
    assert "incomplete" in out


def test_run_unknown_controller_is_a_usage_error(nfc, tmp_path):
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / "x", "--controller",
                               "nonsense"), "nonsense")
    assert not (tmp_path / "x").exists()


def test_run_missing_scenario_file(nfc, tmp_path):
    missing = tmp_path / "nowhere.yaml"
    assert_one_line_error(*nfc("run", missing, "--out", tmp_path / "x"), str(missing))


def test_run_output_directory_that_is_a_file(nfc, tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("not a directory")
    assert_one_line_error(*nfc("run", DOUBLET, "--out", blocker), str(blocker))
    assert blocker.read_text() == "not a directory"


def test_issue10_run_flies_one_sample_of_a_sweep_as_the_sweep_does(nfc, tmp_path):
    """``nfc run SWEEP --sample N``: the sample's scenario (its drawn values and faults),
    with the time series a sweep does not write; its metrics are the sweep's row."""
    tiny = ROOT / "tests" / "data" / "sweeps" / "tiny.yaml"
    code, _, err = nfc("sweep", tiny, "--out", tmp_path / "sweep", "--workers", 1,
                       "--no-plots", "--quiet")
    assert code == 0, err
    rows = pd.read_csv(tmp_path / "sweep" / "results.csv")
    row = rows[(rows["sample"] == 0) & (rows["controller"] == "grbf")].iloc[0]
    code, _, err = nfc("run", tiny, "--sample", 0, "--controller", "grbf",
                       "--out", tmp_path / "one")
    assert code == 0, err
    summary = json.loads((tmp_path / "one" / "summary.json").read_text())
    for key in ("alpha_rms_err_deg", "mu_dot_rms_err_dps", "beta_max_abs_deg", "frames"):
        assert summary[key] == row[key], key
    frame = pd.read_csv(tmp_path / "one" / "timeseries.csv")
    assert len(frame) == summary["frames"]
    assert frame["vt_mps"].iloc[0] == pytest.approx(row["initial.vt_mps"])


def test_issue10_run_sample_errors_are_one_line(nfc, tmp_path):
    tiny = ROOT / "tests" / "data" / "sweeps" / "tiny.yaml"
    assert_one_line_error(*nfc("run", tiny, "--sample", 4, "--out", tmp_path / "x"),
                          f"{tiny}: no sample 4 (its samples are numbered 0 to 3)")
    assert_one_line_error(*nfc("run", DOUBLET, "--sample", 0, "--out", tmp_path / "x"),
                          "--sample 0 reads a sweep file: ", str(DOUBLET),
                          "unknown key 'aircraft' in sweep")
    assert not (tmp_path / "x").exists()


# ------------------------------------------------------------- issue 32
SHORT_DRAW = ROOT / "tests" / "data" / "suites" / "short_draw.yaml"


def test_issue32_draw_then_sweep_the_draw_resume_it_and_run_one_of_its_samples(nfc, tmp_path):
    """``nfc draw`` records a seed, ``nfc sweep --draw`` flies its samples (and resumes
    into the same directory), ``nfc run --draw --sample`` flies one as the sweep did."""
    ledger = tmp_path / "draws.yaml"
    code, out, err = nfc("draw", SHORT_DRAW, "--seed", 921, "--purpose", "test",
                         "--ledger", ledger)
    assert code == 0, err
    assert out.startswith(f"{ledger}:7: drew seed 921 of short-draw (2 samples, ")
    assert load_ledger(ledger).find(921).purpose == "test"
    sweep = ("sweep", SHORT_DRAW, "--draw", 921, "--ledger", ledger, "--out", tmp_path / "s",
             "--workers", 1, "--no-plots", "--quiet")
    code, out, err = nfc(*sweep)
    assert code == 0, err
    assert "short-draw-draw921: 2 runs (2 flown now, 0 already in" in out
    rows = pd.read_csv(tmp_path / "s" / "results.csv")
    drawn = load_sweep(SHORT_DRAW, draw=Draw(921)).samples
    assert list(rows["initial.vt_mps"]) == [s.values["initial.vt_mps"] for s in drawn]
    code, out, err = nfc(*sweep)
    assert code == 0, err
    assert "2 runs (0 flown now, 2 already in" in out
    code, _, err = nfc("run", SHORT_DRAW, "--draw", 921, "--ledger", ledger, "--sample", 1,
                       "--controller", "p", "--out", tmp_path / "one")
    assert code == 0, err
    summary = json.loads((tmp_path / "one" / "summary.json").read_text())
    row = rows[rows["sample"] == 1].iloc[0]
    for key in ("alpha_rms_err_deg", "beta_max_abs_deg", "frames"):
        assert summary[key] == row[key], key


def test_issue32_a_seed_drawn_before_is_refused_and_the_ledger_untouched(nfc, tmp_path):
    ledger = tmp_path / "draws.yaml"
    assert nfc("draw", SHORT_DRAW, "--seed", 922, "--purpose", "test", "--ledger", ledger)[0] == 0
    before = ledger.read_bytes()
    assert_one_line_error(*nfc("draw", SHORT_DRAW, "--seed", 922, "--purpose", "again",
                               "--ledger", ledger),
                          f"{ledger}:7: seed 922 is already drawn (from short-draw")
    assert_one_line_error(*nfc("draw", "suites/envelope", "--seed", 2026, "--purpose", "x",
                               "--ledger", ledger), "sampling.random.seed is 2026")
    assert ledger.read_bytes() == before


SWEEP_OPTIONS = ("--ledger", "LEDGER", "--out", "OUT")


@pytest.mark.parametrize("args, fragment", [
    (("sweep", SHORT_DRAW, "--draw", 923, *SWEEP_OPTIONS), "seed 923 is not in this ledger of "
     f"draws: record it first with 'nfc draw {SHORT_DRAW} --seed 923 --purpose TEXT --ledger"),
    (("sweep", "suites/envelope", "--draw", 1, "--half", "tuning", *SWEEP_OPTIONS),
     "argument --half: not allowed with argument --draw"),
    (("sweep", "sweeps/delta_b", "--draw", 1, *SWEEP_OPTIONS),
     "delta-b samples a grid, which has nothing to draw"),
    (("sweep", SHORT_DRAW, "--samples", 1, "--out", "OUT"),
     "--samples and --ledger are options of a draw"),
    (("sweep", SHORT_DRAW, SHORT_DRAW, "--draw", 1, *SWEEP_OPTIONS),
     "--draw 1 draws from one sweep file, not 2"),
    (("run", SHORT_DRAW, "--draw", 1, *SWEEP_OPTIONS),
     "--draw and --ledger choose a drawn sample: give --sample N"),
    (("run", SHORT_DRAW, "--draw", 923, "--sample", 0, *SWEEP_OPTIONS),
     "seed 923 is not in this ledger"),
    (("draw", SHORT_DRAW, "--seed", -1, "--purpose", "x", "--ledger", "LEDGER"),
     "argument --seed: expected an integer from 0 to 4294967295, got '-1'"),
    (("draw", "sweeps/delta_b", "--seed", 924, "--purpose", "x", "--ledger", "LEDGER"),
     "delta-b samples a grid"),
])
def test_issue32_draw_errors_are_one_line(nfc, tmp_path, args, fragment):
    ledger = tmp_path / "draws.yaml"
    ledger.write_text("draws: []\n")
    paths = {"LEDGER": ledger, "OUT": tmp_path / "x"}
    assert_one_line_error(*nfc(*(paths.get(a, a) for a in args)), fragment)
    assert not (tmp_path / "x").exists() and ledger.read_text() == "draws: []\n"


def test_issue32_the_shipped_ledger_is_not_a_scenario(nfc):
    code, out, _ = nfc("list", "--json")
    names = json.loads(out)["scenarios"]
    assert code == 0 and "suites/envelope" in names and "suites/draws" not in names


def test_issue32_a_shipped_draw_flies_by_its_suites_name(nfc, tmp_path):
    """The shipped ledger, beside the shipped suites, is the default: the envelope's draw
    44683 (once envelope_unseen21.yaml) loads by the suite's name with its 120 recorded
    samples, and no more are flown."""
    from nfc.config.ledger import load_drawn
    from nfc.resources import scenario_path

    sweep = load_drawn(scenario_path("suites/envelope"), 44683)
    assert sweep.name == "envelope-draw44683" and len(sweep.samples) == 120
    assert_one_line_error(*nfc("sweep", "suites/envelope", "--draw", 44683, "--samples", 121,
                               "--out", tmp_path / "x"),
                          "seed 44683 was drawn for 120 samples, not 121")


def test_issue32_the_samples_limit_is_the_sweeps():
    from nfc.cli import SAMPLES_MAX
    from nfc.config.sweepfile import MAX_RUNS

    assert SAMPLES_MAX == MAX_RUNS


# ------------------------------------------------------------- issue 8
def test_issue8_run_of_a_device_is_refused_without_reading_it(nfc, tmp_path):
    """``nfc run /dev/zero`` read until memory ran out."""
    assert_one_line_error(*nfc("run", "/dev/zero", "--out", tmp_path / "x"),
                          "/dev/zero: not a regular file")
    assert not (tmp_path / "x").exists()


def test_issue8_a_bad_aero_term_is_a_located_error_not_an_abort(tmp_path):
    """term: "C mq" aborted the process inside JSBSim (exit 134, a C++ exception)."""
    scenario = tmp_path / "term.yaml"
    scenario.write_text("name: t\naircraft: f16_tp1538\ninitial: {vt_mps: 152.4, alt_m: 1000}\n"
                        "duration_s: 1\nfaults:\n  - {type: aero_scale, term: C mq, scale: 1}\n")
    proc = subprocess.run([sys.executable, "-m", "nfc.cli", "run", str(scenario), "--out",
                           str(tmp_path / "x")], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr.count("\n") == 1
    assert proc.stderr.startswith(f"nfc: error: {scenario}:6: 'faults[0].term' must be a term")


def test_issue8_design_point_errors_name_file_and_line(nfc, tmp_path):
    scenario = tmp_path / "design.yaml"
    scenario.write_text(DOUBLET.read_text() + "controller: {design: {vt_mps: 0}}\n")
    line = len(scenario.read_text().splitlines())
    assert_one_line_error(*nfc("run", scenario, "--out", tmp_path / "x", "--controller", "p"),
                          f"{scenario}:{line}: 'controller.design.vt_mps' must be > 0, got 0")


def test_issue8_a_design_that_fails_names_the_scenarios_controller_line(nfc, tmp_path):
    """An LQR weight of 1e-300 (> 0, so accepted) failed the Riccati solver: the error
    named neither the file nor the line."""
    scenario = tmp_path / "lqr.yaml"
    scenario.write_text(DOUBLET.read_text() + "controller:\n  design: {R: [1e-300, 1, 1]}\n")
    line = len(scenario.read_text().splitlines()) - 1
    assert_one_line_error(*nfc("run", scenario, "--out", tmp_path / "x", "--controller", "p"),
                          f"{scenario}:{line}: LQR design failed at the design point: ")


def test_issue8_numerical_warnings_do_not_reach_stderr():
    """A numpy RuntimeWarning (here an overflow in the trim) used to print several lines
    of stderr; a separate process, as pytest would catch the warning itself."""
    code = ("import sys, numpy as np\n"
            "from nfc import cli\n"
            "from nfc.errors import TrimError\n"
            "def trim(*args, **kwargs):\n"
            "    np.float64(1e308) * np.float64(10.0)\n"
            "    raise TrimError('no level-flight trim (the test)')\n"
            "import nfc.plant.trim\n"
            "nfc.plant.trim.trim = trim\n"
            "sys.exit(cli.main(sys.argv[1:]))\n")
    proc = subprocess.run([sys.executable, "-W", "default", "-c", code, "trim", *F16, "--vt-mps",
                           "70", "--alt-m", "1000"], capture_output=True, text=True, timeout=60)
    assert proc.returncode == 2
    assert proc.stderr == "nfc: error: no level-flight trim (the test)\n"


# ---------------------------------------------------------------- issue 8
SHORT_ROLL = Path(__file__).parent / "data" / "maneuvers" / "short_roll.yaml"


@pytest.mark.parametrize("option, value", [("--vt-mps", "1e100"), ("--vt-mps", "1000.5"),
                                           ("--alt-m", "20001"), ("--alt-m", "1e300"),
                                           ("--psi-deg", "1e300"), ("--psi-deg", "-361")])
def test_issue8_flight_condition_out_of_its_physical_bounds_is_one_line(nfc, option, value):
    args = {"--vt-mps": "70", "--alt-m": "1000", option: value}
    flat = [item for pair in args.items() for item in pair]
    assert_one_line_error(*nfc("trim", *F16, *flat), f"argument {option}", f"'{value}'",
                          "<= ")


def test_issue8_trim_where_the_equations_are_not_finite_is_a_trim_error():
    from nfc.errors import TrimError
    from nfc.plant.sim import Simulation
    from nfc.plant.trim import trim

    with pytest.raises(TrimError, match="equations of motion are not finite"):
        trim(Simulation("f16_tp1538"), 1e100, 1000.0)


@pytest.mark.parametrize("out", ["", "   "])
def test_issue8_empty_out_is_refused(nfc, tmp_path, monkeypatch, out):
    monkeypatch.chdir(tmp_path)
    assert_one_line_error(*nfc("run", DOUBLET, "--out", out), "argument --out")
    assert os.listdir(tmp_path) == []


def test_issue8_out_as_the_current_directory_is_refused(nfc, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    assert_one_line_error(*nfc("run", DOUBLET, "--out", "."), "current directory")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("code", [errno.ENOSPC, errno.EROFS, errno.EACCES])
def test_issue8_os_errors_writing_the_outputs_are_one_line(nfc, tmp_path, monkeypatch, code):
    def fail(fd):
        raise OSError(code, os.strerror(code))

    monkeypatch.setattr(output.os, "fsync", fail)
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / "x"), os.strerror(code),
                          str(tmp_path / "x" / "timeseries.csv"))
    assert os.listdir(tmp_path) == []


def test_issue8_a_name_too_long_is_one_line(nfc, tmp_path):
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / ("n" * 300)), "longer than")
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / ("n" * 300) / "x"),
                          "File name too long")


def test_issue8_out_in_a_symlink_loop_is_one_line(nfc, tmp_path):
    (tmp_path / "a").symlink_to(tmp_path / "b")
    (tmp_path / "b").symlink_to(tmp_path / "a")
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / "a"), "symbolic links")


def test_issue8_run_into_a_directory_in_use_is_refused(nfc, tmp_path):
    with output.OutputDirectory(tmp_path / "busy", output.RUN_LAYOUT):
        assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / "busy"),
                              f"{tmp_path / 'busy'} is in use by another nfc process "
                              f"(pid {os.getpid()})")


def test_issue8_run_into_a_directory_with_other_files_is_refused(nfc, tmp_path):
    (tmp_path / "mine").mkdir()
    (tmp_path / "mine" / "thesis.tex").write_text("years of work")
    assert_one_line_error(*nfc("run", DOUBLET, "--out", tmp_path / "mine"), "thesis.tex")
    assert (tmp_path / "mine" / "thesis.tex").read_text() == "years of work"


def test_issue8_a_stale_plot_does_not_survive_a_rerun_without_plots(nfc, tmp_path):
    run_ok(nfc, tmp_path / "run", "--plots")
    assert (tmp_path / "run" / "timeseries.png").exists()
    run_ok(nfc, tmp_path / "run")
    assert sorted(os.listdir(tmp_path / "run")) == ["summary.json", "timeseries.csv"]


def test_issue8_commands_flown_open_loop_get_a_note(nfc, tmp_path):
    code, out, err = nfc("run", SHORT_ROLL, "--out", tmp_path / "x")
    assert code == 0
    assert err == (f"nfc: note: {SHORT_ROLL}:8: short-stability-axis-roll has commands but "
                   "flies open loop; pass --controller p|rbf|grbf\n")


def test_issue8_surfaces_ignored_by_a_controller_get_a_note(nfc, tmp_path):
    code, out, err = nfc("run", DOUBLET, "--out", tmp_path / "x", "--controller", "p")
    assert code == 0
    assert err.startswith(f"nfc: note: {DOUBLET}:") and err.count("\n") == 1
    assert "surface offsets of elevator-doublet are ignored: the p controller" in err


def test_issue8_sigterm_interrupts_like_ctrl_c(nfc, monkeypatch, tmp_path):
    import nfc.campaign.runner as runner

    def terminated(*args, **kwargs):
        os.kill(os.getpid(), signal.SIGTERM)
        raise AssertionError("SIGTERM did not interrupt")

    monkeypatch.setattr(runner, "run_scenario", terminated)
    previous = signal.getsignal(signal.SIGTERM)
    code, out, err = nfc("run", DOUBLET, "--out", tmp_path / "x")
    assert (code, err) == (130, "nfc: interrupted\n")
    assert signal.getsignal(signal.SIGTERM) is previous  # restored after main
    assert os.listdir(tmp_path) == []


def test_issue8_an_interrupted_extension_import_is_an_interrupt(nfc, monkeypatch, tmp_path):
    """Ctrl-C while a C extension initialises surfaces as ``ImportError: initialization
    failed`` raised from the KeyboardInterrupt (seen once in CI, SciPy's HiGHS wrapper):
    still one line and exit 130; an import error of another cause stays an error."""
    import nfc.campaign.runner as runner

    def interrupted_import(*args, **kwargs):
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt as exc:
            raise ImportError("initialization failed") from exc

    monkeypatch.setattr(runner, "run_scenario", interrupted_import)
    code, out, err = nfc("run", DOUBLET, "--out", tmp_path / "x")
    assert (code, err) == (130, "nfc: interrupted\n")

    def broken_import(*args, **kwargs):
        raise ImportError("no module named nowhere")

    monkeypatch.setattr(runner, "run_scenario", broken_import)
    with pytest.raises(ImportError, match="nowhere"):
        nfc("run", DOUBLET, "--out", tmp_path / "y")


def test_issue8_interrupt_while_the_library_loads_is_one_line():
    # Ctrl-C (SIGINT) soon: the process is still importing nfc's library (pandas, SciPy).
    proc = subprocess.Popen([sys.executable, "-m", "nfc.cli", "trim", *F16, "--vt-mps", "70",
                             "--alt-m", "1000"], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, cwd=ROOT)
    import time

    time.sleep(0.5)
    proc.send_signal(signal.SIGINT)
    out, err = proc.communicate(timeout=60)
    assert (proc.returncode, err) in ((130, "nfc: interrupted\n"), (0, "")), err


# ---------------------------------------------------------------- issue 9
SUBSTEP_COMMANDS = {
    "run": ("run", DOUBLET, "--out", "unused"),
    "reproduce": ("reproduce", "--out", "unused"),
    "bench": ("bench",),
    "trim": ("trim", *F16, "--vt-mps", "152.4", "--alt-m", "1000"),
    "linearize": ("linearize", *F16, "--vt-mps", "152.4", "--alt-m", "1000"),
}


@pytest.mark.parametrize("value", ["0", "65", "1.5", "two", ""])
@pytest.mark.parametrize("command", sorted(SUBSTEP_COMMANDS))
def test_issue9_bad_substeps_is_a_one_line_error_naming_the_argument(nfc, tmp_path, monkeypatch,
                                                                      command, value):
    monkeypatch.chdir(tmp_path)
    code, out, err = nfc(*SUBSTEP_COMMANDS[command], "--substeps", value)
    assert_one_line_error(code, out, err, f"argument --substeps: expected an integer from 1 to "
                                          f"64, got '{value}'", f"nfc {command} --help")
    assert os.listdir(tmp_path) == []


@pytest.mark.parametrize("command", ["trim", "linearize"])
def test_issue9_trim_and_linearize_do_not_depend_on_substeps(nfc, command):
    """Both evaluate derivatives: the JSON is identical at any number of sub-steps."""
    outputs = set()
    for substeps in ("1", "3", "8"):
        code, out, err = nfc(*SUBSTEP_COMMANDS[command], "--substeps", substeps, "--json")
        assert code == 0, err
        outputs.add(out)
    assert len(outputs) == 1
    default = nfc(*SUBSTEP_COMMANDS[command], "--json")[1]
    assert outputs == {default}


def test_issue9_run_substeps_precedence_cli_over_scenario_over_profile(nfc, tmp_path):
    profile = (ROOT / "aircraft" / "f16_tp1538.yaml").read_text(encoding="utf-8")
    (tmp_path / "fine.yaml").write_text(
        profile.replace("substeps: 1", "substeps: 3").replace(
            "aircraft_dir: .", f"aircraft_dir: {ROOT / 'aircraft'}"), encoding="utf-8")
    base = ("name: short\naircraft: {aircraft}\ninitial: {{vt_mps: 152.4, alt_m: 1000}}\n"
            "duration_s: 0.5\n")
    cases = [  # (aircraft, scenario's substeps, --substeps, flown)
        ("f16_tp1538", None, None, 1), ("fine.yaml", None, None, 3), ("fine.yaml", 5, None, 5),
        ("fine.yaml", 5, "2", 2), ("f16_tp1538", None, "4", 4)]
    for i, (aircraft, in_scenario, on_cli, flown) in enumerate(cases):
        scenario = tmp_path / f"s{i}.yaml"
        scenario.write_text(base.format(aircraft=aircraft)
                            + (f"substeps: {in_scenario}\n" if in_scenario else ""))
        extra = ("--substeps", on_cli) if on_cli else ()
        run_ok(nfc, tmp_path / f"out{i}", *extra, scenario=scenario)
        summary = json.loads((tmp_path / f"out{i}" / "summary.json").read_text())
        assert summary["substeps"] == flown, (aircraft, in_scenario, on_cli)


def test_issue8_an_interrupt_a_finalizer_swallows_still_stops_the_command(nfc, monkeypatch):
    """A KeyboardInterrupt raised inside a ``__del__`` (a stop signal handled while a
    finalizer runs) is only printed by Python, as ``Exception ignored in``; nfc delivers
    it again: one line, exit 130, the command stopped; other unraisable exceptions are
    still reported; the hook is restored after main."""
    import time

    import nfc.cli as cli

    class Swallows:
        def __del__(self):
            raise KeyboardInterrupt

    def handler(args):
        Swallows()  # collected at once: its __del__'s interrupt is unraisable
        for _ in range(500):  # the interrupt ends this loop, not its end
            time.sleep(0.002)
        return 0

    hook = sys.unraisablehook
    monkeypatch.setattr(cli, "_list", handler)
    assert nfc("list")[::2] == (130, "nfc: interrupted\n")
    assert sys.unraisablehook is hook
    seen = []
    monkeypatch.setattr(sys, "unraisablehook", seen.append)

    class Fails:
        def __del__(self):
            raise ValueError("not an interrupt")

    def other(args):
        Fails()
        return 0

    monkeypatch.setattr(cli, "_list", other)
    assert nfc("list")[::2] == (0, "")
    assert [type(u.exc_value) for u in seen] == [ValueError]


def test_issue34_nfc_list_prints_one_line_per_shipped_file_with_its_description(nfc):
    from nfc.resources import shipped_aircraft, shipped_scenarios

    code, out, err = nfc("list")
    assert (code, err) == (0, "")
    lines = out.splitlines()
    heads = [line for line in lines if not line.startswith("  ")]
    assert [h.split()[0] for h in heads] == ["aircraft/", "scenarios/", "scenarios/evaluations/",
                                             "scenarios/suites/", "scenarios/sweeps/"]
    files = [line.split()[0] for line in lines if line.startswith("  ")]
    assert files == shipped_aircraft() + sorted(shipped_scenarios(),
                                                key=lambda n: (n.rpartition("/")[0], n))
    by_name = {line.split()[0]: line.split(None, 1)[1] for line in lines if line.startswith("  ")}
    assert by_name["suites/paper_roll"] == ("The paper's high-alpha stability-axis roll from "
                                            "140, 152.4 and 165 m/s, 1000 m.")
    assert all(len(line) <= 140 for line in lines if line.startswith("  "))
    code, out, _ = nfc("list", "--json")
    listed = json.loads(out)
    assert listed["descriptions"]["suites/paper_roll"].startswith("The paper's high-alpha")
    assert set(listed["descriptions"]) == set(listed["aircraft"]) | set(listed["scenarios"])

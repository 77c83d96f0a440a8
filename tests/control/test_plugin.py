"""Tests of the controller plug-in API (issue 7, "Bring your own controller"):
nfc.control.protocol, nfc.control.plugins, make_controller with a ``module:Class``
spec, the runner driving a user's controller, ``nfc run --controller`` and a sweep.

The user controllers are written here, into a module in a temporary directory
that is not on the import path (so the loader's "current directory first"
is what finds it).  Expectations are the protocol's definitions: what start()
receives (the plant's output names, the trimmed surfaces, the commands) and
what a run records (the frames, the columns, the summary keys).
"""
from __future__ import annotations

import dataclasses
import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from nfc.campaign.runner import run_scenario
from nfc.campaign.sweep import prepare, run_sweep
from nfc.cli import main
from nfc.config.scenario import load_scenario
from nfc.config.sweepfile import load_sweep
from nfc.control.controller import EXTRA_COLUMNS, ProportionalController
from nfc.control.factory import design_for, make_controller
from nfc.control.plugins import check_controller_spec, resolve_controller
from nfc.control.protocol import SURFACES, TRACKED, check_controller
from nfc.control.settings import CONTROLLERS, ControllerSettings
from nfc.errors import ConfigError
from nfc.plant.sim import Simulation

ROOT = Path(__file__).resolve().parents[2]
SWEEPS = ROOT / "tests" / "data" / "sweeps"
MODULE = "nfc_issue7_user_controllers"

# The user's module: a controller that holds the trim deflections and records
# what the run gave it, and controllers that break the protocol one way each.
USER_MODULE = '''
import numpy as np


class HoldTrim:
    """Holds the trimmed surfaces; no log columns; records every call."""

    name = "hold"
    extra_columns = ()
    extra = ()

    def __init__(self, design, settings):
        self.design, self.settings = design, settings
        self.frames, self.rows = [], []

    def start(self, reference, u0, columns):
        self.reference, self.u0, self.columns = reference, np.array(u0), columns
        self.starts = getattr(self, "starts", 0) + 1

    def command(self, k, y):
        self.frames.append(k)
        self.rows.append(np.array(y))
        return self.u0

    def summary(self):
        return {"frames_commanded": len(self.frames), "note": "held"}


class Logged(HoldTrim):
    """Logs alpha and the frame index in columns of its own."""

    name = "logged"
    extra_columns = ("seen_alpha_deg", "frame_index")

    def start(self, reference, u0, columns):
        super().start(reference, u0, columns)
        self._alpha = columns.index("alpha_deg")
        self._extra = np.zeros(2)

    def command(self, k, y):
        self._extra[0], self._extra[1] = y[self._alpha], k
        return super().command(k, y)

    @property
    def extra(self):
        return self._extra


class NoSummary:
    name = "incomplete"
    extra_columns = ()

    def __init__(self, design, settings):
        pass

    def start(self, reference, u0, columns):
        pass

    def command(self, k, y):
        return (0.0, 0.0, 0.0)


class Raises(HoldTrim):
    def __init__(self, design, settings):
        raise RuntimeError("gains file missing")


class NoArguments(HoldTrim):
    def __init__(self):
        pass


class BadName(HoldTrim):
    name = ""


class BadColumns(HoldTrim):
    extra_columns = ["a_deg"]


class ClashingColumn(Logged):
    extra_columns = ("alpha_deg", "frame_index")


class WrongExtraLength(Logged):
    extra_columns = ("one_deg",)


class ClashingSummary(HoldTrim):
    def summary(self):
        return {"alpha_rms_err_deg": 0.0}


NOT_A_CLASS = 42
'''

SHORT = """\
name: short-hold
aircraft: f16_tp1538
initial: {vt_mps: 152.4, alt_m: 1000}
duration_s: 1
commands:
  alpha_deg: {interp: smooth, points: [[0, trim], [1, 4]]}
  beta_deg: 0
  mu_dot_dps: 0
"""


@pytest.fixture(scope="module")
def user_dir(tmp_path_factory):
    """A directory holding the user's module (not on sys.path)."""
    directory = tmp_path_factory.mktemp("user")
    (directory / f"{MODULE}.py").write_text(USER_MODULE, encoding="utf-8")
    yield directory
    sys.modules.pop(MODULE, None)


@pytest.fixture
def in_user_dir(user_dir, monkeypatch):
    monkeypatch.chdir(user_dir)
    return user_dir


@pytest.fixture(scope="module")
def design():
    return design_for(Simulation("f16_tp1538"), ControllerSettings().design)


@pytest.fixture(scope="module")
def short(tmp_path_factory):
    path = tmp_path_factory.mktemp("scenario") / "short.yaml"
    path.write_text(SHORT, encoding="utf-8")
    return load_scenario(path)


def spec(cls: str) -> str:
    return f"{MODULE}:{cls}"


# --------------------------------------------------------------------------
# Specs


@pytest.mark.parametrize("text", list(CONTROLLERS) + [
    "examples.pid_controller:PidController", "pkg:Cls", "a.b.c:_Private2",
    "path/to/file.py:Class", "file.py:Class", "../up/one.py:C"])
def test_check_controller_spec_accepts_names_and_class_specs(text):
    assert check_controller_spec(text) == text


@pytest.mark.parametrize("text", ["nonsense", "P", "pkg:", ":Cls", "pkg:Cls:More",
                                  "pkg.:Cls", "1pkg:Cls", "pkg:1Cls", "pkg:a.b", "", None, 3])
def test_check_controller_spec_refuses_other_text_in_one_line(text):
    with pytest.raises(ConfigError) as info:
        check_controller_spec(text)
    message = str(info.value)
    assert repr(text) in message and "\n" not in message
    for form in (*CONTROLLERS, "package.module:Class", "path/to/file.py:Class"):
        assert form in message


def test_checking_a_spec_imports_neither_the_class_nor_numba():
    code = ("import sys; from nfc.control.plugins import check_controller_spec; "
            "check_controller_spec('nowhere_module:Cls'); "
            "assert not {'numba', 'jsbsim', 'nowhere_module'} & set(sys.modules)")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, proc.stderr


def test_resolve_controller_imports_from_the_current_directory(in_user_dir):
    assert str(in_user_dir) not in sys.path
    cls = resolve_controller(spec("HoldTrim"))
    assert cls.__name__ == "HoldTrim" and cls.__module__ == MODULE
    assert str(in_user_dir) not in sys.path  # only while importing
    assert resolve_controller("grbf") is None


def test_resolve_controller_loads_a_file(user_dir):
    cls = resolve_controller(f"{user_dir / MODULE}.py:Logged")
    assert cls.__name__ == "Logged"
    assert resolve_controller(f"{user_dir / MODULE}.py:Logged") is cls  # loaded once


# --------------------------------------------------------------------------
# make_controller: one place for built-in names and user classes


def test_make_controller_builds_a_user_class_with_the_design_and_settings(in_user_dir, design):
    settings = ControllerSettings()
    controller = make_controller(spec("HoldTrim"), design, settings)
    assert type(controller).__name__ == "HoldTrim"
    assert controller.design is design and controller.settings is settings
    check_controller(controller, "HoldTrim")


def test_built_in_controllers_follow_the_protocol(design):
    for name in ("p", "rbf", "grbf", "p_inner"):
        controller = make_controller(name, design, sim=Simulation("f16_tp1538"))
        check_controller(controller, name)  # before start: extra is not read
        assert controller.extra_columns == EXTRA_COLUMNS


@pytest.mark.parametrize("cls, fragments", [
    ("Missing", ["has no 'Missing'"]),
    ("NOT_A_CLASS", ["is not a class", "int"]),
    ("NoSummary", ["is not a controller", "summary"]),
    ("Raises", ["Raises(design, settings) raised RuntimeError: gains file missing"]),
    ("NoArguments", ["NoArguments(design, settings) raised TypeError"]),
    ("BadName", ["name must be a non-empty string"]),
    ("BadColumns", ["extra_columns must be a tuple"]),
])
def test_make_controller_refuses_a_bad_user_class_in_one_line(in_user_dir, design, cls,
                                                              fragments):
    with pytest.raises(ConfigError) as info:
        make_controller(spec(cls), design)
    message = str(info.value)
    assert f"controller '{spec(cls)}'" in message and "\n" not in message
    for fragment in fragments:
        assert fragment in message


def test_make_controller_refuses_a_missing_module_or_file(tmp_path, design, monkeypatch):
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError, match="cannot import no_such_module_7: "
                                          "ModuleNotFoundError"):
        make_controller("no_such_module_7:Cls", design)
    with pytest.raises(ConfigError, match="no such file: nowhere.py"):
        make_controller("nowhere.py:Cls", design)


def test_an_error_while_importing_the_users_module_is_one_line(tmp_path, design, monkeypatch):
    (tmp_path / "broken_issue7.py").write_text("import numpy\nraise ValueError('bad\\ngains')\n")
    monkeypatch.chdir(tmp_path)
    with pytest.raises(ConfigError) as info:
        make_controller("broken_issue7:Cls", design)
    assert "cannot import broken_issue7: ValueError: bad" in str(info.value)
    assert "broken_issue7" not in sys.modules


def _without_the_repository(monkeypatch, tmp_path):
    """The current directory ``tmp_path`` and an import path without the repository's
    root, as an installed wheel run elsewhere has it; no examples module imported."""
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys, "path", [p for p in sys.path
                                      if Path(p or ".").resolve() != ROOT])
    for name in [m for m in sys.modules if m == "examples" or m.startswith("examples.")]:
        monkeypatch.delitem(sys.modules, name)


def test_issue34_the_example_controller_outside_the_repository_is_one_line(tmp_path,
                                                                           monkeypatch):
    _without_the_repository(monkeypatch, tmp_path)
    with pytest.raises(ConfigError) as info:
        resolve_controller("examples.pid_controller:PidController")
    message = str(info.value)
    assert "\n" not in message and "ModuleNotFoundError" not in message
    assert "controller 'examples.pid_controller:PidController'" in message
    assert "repository's examples/" in message and "repository's root" in message
    assert "--controller path/to/pid_controller.py:PidController" in message


def test_issue34_an_example_missing_a_module_of_its_own_says_which(tmp_path, monkeypatch):
    _without_the_repository(monkeypatch, tmp_path)
    (tmp_path / "examples").mkdir()
    (tmp_path / "examples" / "needs_more.py").write_text("import no_such_dependency_34\n")
    with pytest.raises(ConfigError, match="cannot import examples.needs_more: "
                                          "ModuleNotFoundError: No module named "
                                          "'no_such_dependency_34'"):
        resolve_controller("examples.needs_more:Cls")


def test_issue34_the_example_runs_by_its_path_from_anywhere(tmp_path, monkeypatch):
    _without_the_repository(monkeypatch, tmp_path)
    cls = resolve_controller(f"{ROOT / 'examples' / 'pid_controller.py'}:PidController")
    assert cls.__name__ == "PidController"


# --------------------------------------------------------------------------
# The runner drives a user controller by the protocol


def test_issue7_runner_calls_a_user_controller_by_the_protocol(in_user_dir, design, short):
    controller = make_controller(spec("HoldTrim"), design)
    result = run_scenario(short, controller)
    outputs = result.columns[:len(controller.columns)]
    # start: once, with the plant's output names, the trimmed surfaces and the commands
    assert controller.starts == 1
    assert controller.columns == outputs and {"alpha_deg", "beta_deg", "mu_dot_dps"} <= set(outputs)
    trim = result.trim.controls
    assert np.array_equal(controller.u0, [trim.elevator_deg, trim.aileron_deg, trim.rudder_deg])
    ref = controller.reference
    commanded = np.column_stack([result.column(c) for c in
                                 ("alpha_cmd_deg", "beta_cmd_deg", "mu_dot_cmd_dps")])
    assert np.array_equal(ref.tracked, commanded)
    assert ref.rates.shape == ref.tracked.shape and ref.dt_s == pytest.approx(0.01)
    assert ref.tracked0 == pytest.approx([result.trim.state.alpha_deg,
                                          result.trim.state.beta_deg, 0.0])
    assert ref.tracked[-1, 0] == pytest.approx(4.0)
    # command: every frame, with that frame's outputs; its return value is flown
    assert controller.frames == list(range(len(result.data)))
    assert np.array_equal(np.array(controller.rows), result.data[:, :len(outputs)])
    for j, s in enumerate(SURFACES):
        assert np.array_equal(result.info["surface_cmd_deg"][s.removesuffix("_deg")],
                              np.full(len(result.data), controller.u0[j]))
    # no log columns of its own: the outputs and the commands only
    assert result.columns == outputs + ("alpha_cmd_deg", "beta_cmd_deg", "mu_dot_cmd_dps")
    summary = result.summary()
    assert summary["controller"] == "hold" and "neurons_final" not in summary
    assert summary["frames_commanded"] == len(result.data) and summary["note"] == "held"
    assert list(summary)[-2:] == ["frames_commanded", "note"]
    # closed loop: judged on what it commanded (the trim, never at a limit)
    assert summary["elevator_cmd_max_abs_deg"] == pytest.approx(abs(trim.elevator_deg))
    assert summary["settled"] is not None and summary["unstable"] is False


def test_a_user_controller_logs_its_own_columns(in_user_dir, design, short):
    result = run_scenario(short, make_controller(spec("Logged"), design))
    assert result.columns[-2:] == ("seen_alpha_deg", "frame_index")
    assert np.array_equal(result.column("seen_alpha_deg"), result.column("alpha_deg"))
    assert np.array_equal(result.column("frame_index"), np.arange(len(result.data)))


@pytest.mark.parametrize("cls, fragment", [
    ("ClashingColumn", "extra_columns ['alpha_deg'] repeat columns of the run"),
    ("WrongExtraLength", "extra has 2 values for the 1 extra_columns"),
])
def test_a_run_refuses_bad_log_columns(in_user_dir, design, short, cls, fragment):
    with pytest.raises(ConfigError, match=fragment.replace("[", r"\[").replace("]", r"\]")):
        run_scenario(short, make_controller(spec(cls), design))


def test_a_summary_key_may_not_replace_a_metric(in_user_dir, design, short):
    result = run_scenario(short, make_controller(spec("ClashingSummary"), design))
    with pytest.raises(ConfigError, match="summary\\(\\) keys \\['alpha_rms_err_deg'\\]"):
        result.summary()


def test_built_in_runs_keep_their_columns(design, short):
    result = run_scenario(short, ProportionalController(design))
    assert result.columns[-len(EXTRA_COLUMNS):] == EXTRA_COLUMNS
    assert result.controller_summary == {"design_vt_mps": 70.0}
    assert TRACKED == ("alpha_deg", "beta_deg", "mu_dot_dps")


# --------------------------------------------------------------------------
# The command line


@pytest.mark.parametrize("cls, fragment", [
    ("Missing", "has no 'Missing'"), ("NOT_A_CLASS", "is not a class"),
    ("NoSummary", "is not a controller"), ("Raises", "raised RuntimeError"),
])
def test_nfc_run_with_a_bad_user_class_is_one_line_exit_2(in_user_dir, capsys, tmp_path, cls,
                                                           fragment):
    out_dir = tmp_path / "out"
    code = main(["run", str(SWEEPS / "base.yaml"), "--out", str(out_dir), "--controller",
                 spec(cls)])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.startswith(f"nfc: error: controller '{spec(cls)}'") and err.count("\n") == 1
    assert fragment in err
    assert not out_dir.exists()


@pytest.mark.parametrize("value, fragment", [
    ("no_module_issue7:Cls", "cannot import no_module_issue7"),
    ("nowhere.py:Cls", "no such file"),
    ("pid", "argument --controller: unknown controller 'pid'"),
])
def test_nfc_run_with_a_bad_spec_is_one_line_exit_2(tmp_path, capsys, monkeypatch, value,
                                                    fragment):
    monkeypatch.chdir(tmp_path)
    code = main(["run", str(SWEEPS / "base.yaml"), "--out", "out", "--controller", value])
    out, err = capsys.readouterr()
    assert code == 2 and out == ""
    assert err.startswith("nfc: error: ") and err.count("\n") == 1 and fragment in err
    assert not (tmp_path / "out").exists()


def test_nfc_run_flies_a_user_class_from_the_current_directory(in_user_dir, capsys, tmp_path):
    out_dir = tmp_path / "logged"
    code = main(["run", str(SWEEPS / "base.yaml"), "--out", str(out_dir), "--controller",
                 spec("Logged")])
    assert code == 0, capsys.readouterr().err
    frame = pd.read_csv(out_dir / "timeseries.csv")
    assert list(frame.columns[-2:]) == ["seen_alpha_deg", "frame_index"]
    summary = json.loads((out_dir / "summary.json").read_text())
    assert summary["controller"] == "logged" and summary["frames_commanded"] == len(frame)


# --------------------------------------------------------------------------
# Sweeps build user controllers through the same factory


def test_a_sweep_flies_a_user_controller_in_its_workers(user_dir, tmp_path):
    user = f"{user_dir / MODULE}.py:Logged"
    sweep = dataclasses.replace(load_sweep(SWEEPS / "tiny.yaml"), controllers=("p", user))
    plan = prepare(sweep)
    ids = [run.run_id for run in plan.runs if run.controller == user]
    assert all("/" not in i and ":" not in i for i in ids)
    table = run_sweep(plan, tmp_path / "sweep", workers=1, quiet=True).table
    mine = table[table["controller"] == user]
    assert list(mine["status"]) == ["ok", "incomplete", "error", "error"]
    assert mine["frames_commanded"].iloc[0] == mine["frames"].iloc[0]
    for run_id in ids:
        assert (tmp_path / "sweep" / "runs" / f"{run_id}.json").is_file()


def test_a_sweep_refuses_a_bad_user_controller_before_flying(user_dir):
    bad = f"{user_dir / MODULE}.py:Raises"
    sweep = dataclasses.replace(load_sweep(SWEEPS / "tiny.yaml"), controllers=(bad,))
    with pytest.raises(ConfigError, match="raised RuntimeError: gains file missing"):
        prepare(sweep)

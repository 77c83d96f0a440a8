"""Issue 35 through the command line: hostile inputs end in one line and the right exit
code, never a traceback, a file touched outside ``--out`` or a user's file lost."""
from __future__ import annotations

import json
import math
import os
import shutil
import signal
import subprocess
import sys
import textwrap
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st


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


# ------------------------------------- 2. files saved into --out during a run survive
SAVING_CONTROLLER = '''
import os
import shutil
from pathlib import Path

import numpy as np


class SavesNotes:
    """Holds the trim; at frame 10 saves what a user would into $NFC_TEST_OUT."""

    name = "saves-notes"
    extra_columns = ()
    extra = ()

    def __init__(self, design, settings):
        pass

    def start(self, reference, u0, columns):
        self.u = np.array(u0)

    def command(self, k, y):
        out = Path(os.environ["NFC_TEST_OUT"])
        if k == 10 and out.is_dir() and not (out / "notes.md").exists():
            (out / "notes.md").write_text("my notes\\n")
            (out / "analysis").mkdir()
            (out / "analysis" / "fit.py").write_text("print(1)\\n")
        return self.u

    def summary(self):
        return {}
'''


def saving_controller(tmp_path: Path) -> str:
    path = tmp_path / "saving_controller.py"
    path.write_text(SAVING_CONTROLLER, encoding="utf-8")
    return f"{path}:SavesNotes"


def assert_saved_files(out: Path) -> None:
    assert (out / "notes.md").read_text() == "my notes\n"
    assert (out / "analysis" / "fit.py").read_text() == "print(1)\n"


def test_issue35_2_files_saved_during_a_run_survive_its_end(nfc, tmp_path, monkeypatch):
    out = tmp_path / "o"
    monkeypatch.setenv("NFC_TEST_OUT", str(out))
    scenario = short_scenario(tmp_path)
    assert nfc("run", scenario, "--out", out, "--controller", "p", "--plots")[0] == 0
    code, stdout, err = nfc("run", scenario, "--out", out, "--controller",
                            saving_controller(tmp_path))
    assert code == 0, err
    assert_saved_files(out)
    assert sorted(os.listdir(out)) == ["analysis", "notes.md", "summary.json",
                                       "timeseries.csv"]  # the old plot gone
    assert sorted(os.listdir(tmp_path)) == ["o", "saving_controller.py", "short.yaml"]


def test_issue35_2_files_saved_during_a_sweep_survive_its_end(nfc, tmp_path, monkeypatch):
    out = tmp_path / "o"
    monkeypatch.setenv("NFC_TEST_OUT", str(out))
    short_scenario(tmp_path, "base")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: saving\nbase: base.yaml\ncontrollers: "
                     f"['{saving_controller(tmp_path)}']\nparameters:\n"
                     "  initial.vt_mps: {values: [150, 152]}\n", encoding="utf-8")
    code, stdout, err = nfc("sweep", sweep, "--out", out, "--workers", "1", "--quiet",
                            "--no-plots")
    assert code == 0, err
    assert_saved_files(out)
    assert {"results.csv", "results.parquet", "runs", "sweep.json"} <= set(os.listdir(out))


# ------------------------------------------------------- 9. a mount point as --out
def _in_private_mount(tmp_path: Path, *argv) -> subprocess.CompletedProcess:
    """``nfc ARGV`` with an empty tmpfs mounted at ``tmp_path/mnt`` in a mount namespace
    of its own (``unshare -m``): the real thing, seen by nobody else."""
    mnt = tmp_path / "mnt"
    mnt.mkdir(exist_ok=True)
    script = 'mount -t tmpfs -o size=1m tmpfs "$0" && exec "$@"'
    return subprocess.run(["unshare", "-m", "sh", "-c", script, str(mnt), sys.executable, "-m",
                           "nfc.cli", *map(str, argv)], capture_output=True, text=True,
                          timeout=300, cwd=tmp_path)


@pytest.fixture
def private_mounts(tmp_path):
    probe = subprocess.run(["unshare", "-m", "sh", "-c", f'mount -t tmpfs tmpfs "{tmp_path}"'],
                           capture_output=True, timeout=30) if shutil.which("unshare") else None
    if probe is None or probe.returncode != 0:
        pytest.skip("needs unshare -m and mount (root)")


@pytest.mark.parametrize("command", ["run", "sweep"])
def test_issue35_9_an_empty_mount_point_as_out_is_refused_before_flying(tmp_path,
                                                                       private_mounts, command):
    args = ((OPEN_LOOP,) if command == "run" else
            (DATA / "sweeps" / "tiny.yaml", "--workers", "1", "--quiet"))
    proc = _in_private_mount(tmp_path, command, *args, "--out", tmp_path / "mnt")
    assert proc.returncode == 2, proc.stderr
    assert proc.stderr == (f"nfc: error: {tmp_path / 'mnt'} is a mount point: nfc replaces its "
                           "output directory by renaming a new one into its place, which a "
                           "mount point refuses: give a directory inside it\n")
    assert proc.stdout == ""  # nothing was flown (a sweep prints its table)


# --------------------------------- 4, 6. the controller boundary, through the CLI
BAD_CONTROLLERS = '''
import math
import sys

import numpy as np


class Base:
    name = "bad"
    extra_columns = ()
    extra = ()

    def __init__(self, design, settings):
        pass

    def start(self, reference, u0, columns):
        self.u = np.array(u0)

    def command(self, k, y):
        return self.u

    def summary(self):
        return {}


class Exits(Base):
    def command(self, k, y):
        if k == 5:
            sys.exit(0)
        return self.u


class TwoValues(Base):
    def command(self, k, y):
        return self.u[:2]


class Text(Base):
    def command(self, k, y):
        return "abc"


class Raises(Base):
    def command(self, k, y):
        raise ValueError("gains file gone")


class NanNeurons(Base):
    def summary(self):
        return {"neurons_final": math.nan}


class NotJson(Base):
    def summary(self):
        return {"thing": object()}


class NanValue(Base):
    def summary(self):
        return {"score": math.nan}


class Interrupted(Base):
    def command(self, k, y):
        raise KeyboardInterrupt


class ExitsOnImport(Base):
    pass


if "NFC_TEST_EXIT_ON_IMPORT" in __import__("os").environ:
    sys.exit(0)
'''


@pytest.fixture
def bad(tmp_path):
    path = tmp_path / "bad_controllers.py"
    path.write_text(BAD_CONTROLLERS, encoding="utf-8")
    return lambda cls: f"{path}:{cls}"


@pytest.mark.parametrize("cls, fragment", [
    ("Exits", "command(k=5, y) at t = 0.05 s raised SystemExit(0) (sys.exit"),
    ("TwoValues", "command(k=0, y) at t = 0.00 s returned array(["),
    ("Text", "command(k=0, y) at t = 0.00 s returned 'abc'"),
    ("Raises", "command(k=0, y) at t = 0.00 s raised ValueError: gains file gone"),
    ("NanNeurons", "summary() key 'neurons_final' must be an integer from 0"),
    ("NotJson", "summary() key 'thing': <object object> is not a JSON value"),
])
def test_issue35_4_6_a_controller_that_breaks_the_contract_is_exit_2_and_no_outputs(
        nfc, tmp_path, bad, cls, fragment):
    code, out, err = nfc("run", short_scenario(tmp_path), "--out", tmp_path / "o",
                         "--controller", bad(cls))
    one_line_error(code, err, f"nfc: error: controller 'bad': {fragment}")
    assert out == "" and not (tmp_path / "o").exists()


def test_issue35_4_sys_exit_while_importing_a_controller_is_exit_2(nfc, tmp_path, bad,
                                                                  monkeypatch):
    monkeypatch.setenv("NFC_TEST_EXIT_ON_IMPORT", "1")
    code, out, err = nfc("run", short_scenario(tmp_path), "--out", tmp_path / "o",
                         "--controller", bad("ExitsOnImport"))
    one_line_error(code, err, "cannot import", "SystemExit(0)")


def test_issue35_4_a_controller_raising_keyboardinterrupt_is_an_interrupt(nfc, tmp_path, bad):
    code, out, err = nfc("run", short_scenario(tmp_path), "--out", tmp_path / "o",
                         "--controller", bad("Interrupted"))
    assert (code, err) == (130, "nfc: interrupted\n")
    assert not (tmp_path / "o").exists()


def test_issue35_4_6_in_a_sweep_a_failing_controller_is_an_error_row_with_its_reason(
        nfc, tmp_path, bad):
    import pandas as pd

    short_scenario(tmp_path, "base")
    controllers = ["Exits", "NanNeurons", "NotJson", "NanValue", "Raises", "Interrupted"]
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("name: bad\nbase: base.yaml\ncontrollers: ["
                     + ", ".join(f"'{bad(c)}'" for c in controllers) + ", p]\nparameters:\n"
                     "  initial.vt_mps: {values: [152.4]}\n", encoding="utf-8")
    code, out, err = nfc("sweep", sweep, "--out", tmp_path / "o", "--workers", "2", "--quiet",
                         "--no-plots")
    assert code == 0, err
    table = pd.read_csv(tmp_path / "o" / "results.csv").set_index("controller")
    assert "bad: 7 runs (7 flown now" in out
    status = table["status"].to_dict()
    assert status == {**{bad(c): "error" for c in controllers if c != "NanValue"},
                      bad("NanValue"): "ok", "p": "ok"}
    error = table["error"].to_dict()
    assert "raised SystemExit(0)" in error[bad("Exits")]
    assert "'neurons_final' must be an integer" in error[bad("NanNeurons")]
    assert "is not a JSON value" in error[bad("NotJson")]
    assert error[bad("Interrupted")] == "controller raised KeyboardInterrupt"
    assert math.isnan(table.loc[bad("NanValue"), "score"])  # NaN is a value (null in JSON)


# ------------------------------------------------------------ 7. JSBSim's messages
def nfc_process(*argv, cwd=None) -> subprocess.CompletedProcess:
    """``python -m nfc.cli ARGV`` in a fresh process: JSBSim's own output counts."""
    return subprocess.run([sys.executable, "-m", "nfc.cli", *map(str, argv)],
                          capture_output=True, text=True, timeout=300, cwd=cwd)


def broken_model(tmp_path: Path, text: str) -> Path:
    """A copy of the F-16's profile whose model XML is ``text``."""
    model = tmp_path / "models" / "f16_tp1538"
    model.mkdir(parents=True)
    (model / "f16_tp1538.xml").write_text(text, encoding="utf-8")
    profile = (ROOT / "aircraft" / "f16_tp1538.yaml").read_text(encoding="utf-8")
    path = tmp_path / "broken.yaml"
    path.write_text(profile.replace("aircraft_dir: .", "aircraft_dir: models"),
                    encoding="utf-8")
    return path


@pytest.mark.parametrize("cut, line, message", [
    (5000, 143, "XML parse error: unclosed token"),
    (0, 1, "XML parse error: no element found"),
])
def test_issue35_7_a_truncated_model_xml_is_one_line_naming_file_and_line(tmp_path, cut, line,
                                                                         message):
    xml = (ROOT / "aircraft" / "f16_tp1538" / "f16_tp1538.xml").read_text(encoding="utf-8")
    profile = broken_model(tmp_path, xml[:cut])
    proc = nfc_process("trim", "--aircraft", profile, "--vt-mps", 150, "--alt-m", 1000)
    model = tmp_path / "models" / "f16_tp1538" / "f16_tp1538.xml"
    assert proc.returncode == 2 and proc.stdout == ""
    assert proc.stderr.startswith(f"nfc: error: {model}:{line}: {message} (model 'f16_tp1538' "
                                  f"of the aircraft profile {profile}")
    assert proc.stderr.count("\n") == 1, proc.stderr


def test_issue35_7_jsbsims_complaints_come_in_the_error_not_before_it(tmp_path):
    profile = broken_model(tmp_path, "<foo/>")
    proc = nfc_process("trim", "--aircraft", profile, "--vt-mps", 150, "--alt-m", 1000)
    assert proc.returncode == 2 and proc.stderr.count("\n") == 1, proc.stderr
    assert proc.stderr.startswith("nfc: error: YOU HAVE AN INCOMPATIBLE CFG FILE")
    assert "No metrics element was found" in proc.stderr


# ------------------------------------------- 8. SIGHUP to the whole process group
def _group_gone(pgid: int, timeout_s: float = 20.0) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            os.killpg(pgid, 0)
        except ProcessLookupError:
            return True
        time.sleep(0.1)
    return False


@pytest.mark.parametrize("signum", [signal.SIGHUP, signal.SIGTERM, signal.SIGINT],
                         ids=lambda s: s.name)
def test_issue35_8_a_signal_to_the_process_group_of_a_sweep_is_one_line(tmp_path, signum):
    out = tmp_path / "o"
    proc = subprocess.Popen([sys.executable, "-m", "nfc.cli", "sweep",
                             DATA / "sweeps" / "tiny.yaml", "--out", out, "--workers", "2",
                             "--quiet", "--no-plots"], stdout=subprocess.DEVNULL,
                            stderr=subprocess.PIPE, text=True, start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not (out / "runs").is_dir() and time.monotonic() < deadline:  # workers started
            time.sleep(0.05)
        time.sleep(2.0)  # the workers loading JSBSim, or flying
        os.killpg(proc.pid, signum)  # as a closed terminal (SIGHUP) or Ctrl-C does
        _, stderr = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert (proc.returncode, stderr) == (130, "nfc: interrupted\n")
    assert _group_gone(proc.pid), "a process of the sweep outlived it"


# ------------------------------------------------ 10. names are data, not terminal codes
#: What a hostile name holds: clear the screen, set the window title (OSC ... BEL), a
#: carriage return, a C1 CSI, a right-to-left override, a tag character beyond the BMP.
HOSTILE = "\x1b[2J\x1b]0;pwned\x07\rx\x9b31m\u202eevil\U000e0041"
ACTED_ON = ("\x1b", "\x07", "\r", "\x9b", "\u202e", "\U000e0041")


def assert_inert(text: str) -> None:
    assert not [ch for ch in ACTED_ON if ch in text], repr(text)


def test_issue35_10_printable_escapes_what_a_terminal_acts_on():
    from nfc.io.terminal import printable

    shown = printable(HOSTILE)
    assert shown == ("\\u001b[2J\\u001b]0;pwned\\u0007\\u000dx\\u009b31m\\u202eevil"
                     "\\udb40\\udc41")
    assert json.loads(f'"{shown}"') == HOSTILE  # the escapes are JSON's
    assert printable("α = 20°, −3 dB\n\tβ") == "α = 20°, −3 dB\n\tβ"  # kept as is
    assert printable("undecodable \udcff byte") == "undecodable \\udcff byte"
    assert printable(shown) == shown


@settings(max_examples=300, deadline=None, derandomize=True)
@given(st.text(alphabet=st.characters(codec=None), max_size=40))
def test_issue35_10_printable_leaves_nothing_a_terminal_acts_on(text):
    import unicodedata

    from nfc.io.terminal import printable

    shown = printable(text)
    assert not [ch for ch in shown if ch not in "\n\t"
                and unicodedata.category(ch) in ("Cc", "Cf", "Cs", "Zl", "Zp")]
    assert printable(shown) == shown
    if "\\" not in text:  # the escapes are JSON's: they decode back
        assert json.loads(json.dumps(shown).replace("\\\\u", "\\u")) == text


def test_issue35_10_a_hostile_scenario_name_and_out_path_print_escaped(nfc, tmp_path):
    out = tmp_path / "o\x1b[31m"
    code, stdout, err = nfc("run", short_scenario(tmp_path, HOSTILE), "--out", out,
                            "--controller", "p")
    assert code == 0, err
    assert_inert(stdout + err)
    assert "\\u001b[2J\\u001b]0;pwned" in stdout and "o\\u001b[31m/summary.json" in stdout
    assert json.loads((out / "summary.json").read_text())["scenario"] == HOSTILE  # data kept


def test_issue35_10_a_hostile_key_or_path_in_an_error_is_escaped(nfc, tmp_path):
    scenario = short_scenario(tmp_path)
    scenario.write_text(scenario.read_text() + f"{json.dumps(HOSTILE)}: 1\n")
    code, stdout, err = nfc("run", scenario, "--out", tmp_path / "o")
    one_line_error(code, err, "unknown key")
    assert_inert(err)
    code, stdout, err = nfc("run", tmp_path / f"{HOSTILE}.yaml", "--out", tmp_path / "o")
    one_line_error(code, err, "\\u001b[2J")
    assert_inert(err)
    code, stdout, err = nfc("run", scenario, "--out", tmp_path / "o", "--controller", HOSTILE)
    one_line_error(code, err, "--controller")
    assert_inert(err)


def test_issue35_10_a_hostile_sweep_name_prints_escaped(nfc, tmp_path):
    short_scenario(tmp_path, "base")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text(f"name: {json.dumps(HOSTILE)}\nbase: base.yaml\ncontrollers: [p]\n"
                     "parameters:\n  initial.vt_mps: {values: [152.4]}\n", encoding="utf-8")
    code, stdout, err = nfc("sweep", sweep, "--out", tmp_path / "o", "--workers", "1",
                            "--quiet", "--no-plots")
    assert code == 0, err
    assert_inert(stdout + err)
    assert "\\u001b[2J" in stdout


def test_issue35_10_log_records_print_escaped(capsys):
    import logging

    from nfc.io.terminal import TerminalHandler

    logger = logging.getLogger("jsbsim.test_issue35")
    handler = TerminalHandler()
    logger.addHandler(handler)
    try:
        logger.warning("model %s", HOSTILE)
        logger.info("below the handler's level")
    finally:
        logger.removeHandler(handler)
    err = capsys.readouterr().err
    assert err.startswith("model \\u001b[2J") and err.count("\n") == 1
    assert_inert(err)


def test_issue35_10_every_line_the_command_line_prints_passes_say():
    """The print boundary is one function: nothing else in nfc/cli.py prints."""
    import ast

    import nfc.cli

    tree = ast.parse(Path(nfc.cli.__file__).read_text(encoding="utf-8"))
    say = next(node for node in ast.walk(tree)
               if isinstance(node, ast.FunctionDef) and node.name == "say")
    inside = {id(node) for node in ast.walk(say)}
    printing = [node.lineno for node in ast.walk(tree)
                if isinstance(node, ast.Call) and id(node) not in inside
                and (isinstance(node.func, ast.Name) and node.func.id == "print"
                     or isinstance(node.func, ast.Attribute) and node.func.attr == "write"
                     and ast.unparse(node.func.value) in ("sys.stdout", "sys.stderr"))]
    assert not printing, f"nfc/cli.py prints outside say() at lines {printing}"


# ---------------------------------------- 11. physical bounds, refused before the run
def test_issue35_11_a_mass_fault_leaving_no_positive_mass_is_refused(nfc, tmp_path):
    for time_s in (0, 0.3):  # before the trim, and during the run
        scenario = short_scenario(tmp_path)
        scenario.write_text(scenario.read_text() + "faults:\n  - {type: mass, delta_kg: "
                            f"-100000, time_s: {time_s}}}\n", encoding="utf-8")
        code, out, err = nfc("run", scenario, "--out", tmp_path / "o", "--controller", "p")
        one_line_error(code, err, "short.yaml:10: 'delta_kg' -100000 kg leaves aircraft "
                                  "f16_tp1538 a total mass of", "must stay above 0")
        assert not (tmp_path / "o").exists() and out == ""


@pytest.mark.parametrize("command, value, shown", [
    ("alpha_deg", "1e300", "1e+300 deg"), ("alpha_deg", "-21", "-21 deg"),
    ("alpha_deg", "90.5", "90.5 deg"), ("beta_deg", "31", "31 deg")])
def test_issue35_11_a_command_beyond_the_aircrafts_data_is_refused(nfc, tmp_path, command,
                                                                   value, shown):
    scenario = short_scenario(tmp_path)
    text = scenario.read_text()
    text = (text.replace("[0.5, 4]", f"[0.5, {value}]") if command == "alpha_deg"
            else text.replace("beta_deg: 0", f"beta_deg: {value}"))
    scenario.write_text(text, encoding="utf-8")
    code, out, err = nfc("run", scenario, "--out", tmp_path / "o", "--controller", "p")
    one_line_error(code, err, f"short.yaml:", f"commands.{command}: {shown} is outside the "
                   "range of aircraft f16_tp1538's aerodynamic data")
    assert not (tmp_path / "o").exists() and out == ""


def test_issue35_11_in_a_sweep_a_command_beyond_the_data_is_an_error_row(nfc, tmp_path):
    import pandas as pd

    short_scenario(tmp_path, "base")
    sweep = tmp_path / "sweep.yaml"
    sweep.write_text("name: scaled\nbase: base.yaml\ncontrollers: [p]\nparameters:\n"
                     "  commands.alpha_deg.scale: {values: [1, 100]}\n", encoding="utf-8")
    code, out, err = nfc("sweep", sweep, "--out", tmp_path / "o", "--workers", "1",
                         "--quiet", "--no-plots")
    assert code == 0, err
    table = pd.read_csv(tmp_path / "o" / "results.csv")
    assert table["status"].tolist() == ["ok", "error"]
    assert "commands.alpha_deg: 400 deg is outside the range" in table["error"][1]


# ------------------------------------------- symbolic links: the lock, staging, DIR itself
def test_issue35_symlinked_out_is_replaced_through_the_link_keeping_the_users_files(
        nfc, tmp_path, monkeypatch):
    """DIR a link to a directory: the set is replaced in the target, the link stays a
    link, and what the user saves through the link while nfc runs survives."""
    (tmp_path / "real").mkdir()
    link = tmp_path / "o"
    link.symlink_to("real")
    monkeypatch.setenv("NFC_TEST_OUT", str(link))
    scenario = short_scenario(tmp_path)
    assert nfc("run", scenario, "--out", link, "--controller", "p", "--plots")[0] == 0
    code, out, err = nfc("run", scenario, "--out", link, "--controller",
                         saving_controller(tmp_path))
    assert code == 0, err
    assert os.readlink(link) == "real"
    assert_saved_files(tmp_path / "real")
    assert sorted(os.listdir(tmp_path / "real")) == ["analysis", "notes.md", "summary.json",
                                                      "timeseries.csv"]
    assert sorted(os.listdir(tmp_path)) == ["o", "real", "saving_controller.py", "short.yaml"]


def test_issue35_a_dangling_or_file_link_as_out_is_refused_and_nothing_is_made(nfc, tmp_path,
                                                                               monkeypatch):
    monkeypatch.chdir(tmp_path)
    Path("dangling").symlink_to("../victim_dir")
    code, out, err = nfc("run", OPEN_LOOP, "--out", "dangling")
    one_line_error(code, err, "dangling is a symbolic link to ../victim_dir, which does not "
                              "exist")
    assert not (tmp_path.parent / "victim_dir").exists()
    Path("victim.txt").write_text("the user's text\n")
    Path("file_link").symlink_to("victim.txt")
    code, out, err = nfc("run", OPEN_LOOP, "--out", "file_link")
    one_line_error(code, err, "is a file, not a directory")
    assert Path("victim.txt").read_text() == "the user's text\n"
    assert sorted(os.listdir()) == ["dangling", "file_link", "victim.txt"]


def test_issue35_symlinks_to_a_victim_as_lock_or_staging_directory_are_left_alone(
        nfc, tmp_path, monkeypatch):
    """Through the command line: a link named like nfc's staging directory, and a link
    as the lock of a directory given through a link, touch no file behind them."""
    monkeypatch.chdir(tmp_path)
    victim = Path("victim_dir")
    victim.mkdir()
    (victim / "summary.json").write_text("the user's\n")
    (victim / ".nfc-staging").write_text("{}")
    Path(".o.nfc-new-linked").symlink_to("victim_dir")
    code, out, err = nfc("run", OPEN_LOOP, "--out", "o")
    assert code == 0, err
    assert os.readlink(".o.nfc-new-linked") == "victim_dir"
    assert sorted(os.listdir(victim)) == [".nfc-staging", "summary.json"]
    assert (victim / "summary.json").read_text() == "the user's\n"
    Path("o/.nfc.lock").symlink_to("../victim_dir/summary.json")
    Path("via").symlink_to("o")
    code, out, err = nfc("run", OPEN_LOOP, "--out", "via")
    one_line_error(code, err, ".nfc.lock is a symbolic link")
    assert (victim / "summary.json").read_text() == "the user's\n"


# ------------------------------------------------------ the contract, in the docs
def test_issue35_the_controller_contract_is_documented_with_its_exit_codes():
    page = ROOT / "docs" / "controller_contract.md"
    text = page.read_text(encoding="utf-8")
    for call in ("start(reference, u0, columns)", "command(k, y)", "summary()"):
        assert call in text, call
    for code in ("**2**", "**3**", "**130**", "exit code 0", "SystemExit"):
        assert code in text, code
    assert "controller_contract.md" in (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    assert "controller_contract.md" in (ROOT / "docs" / "controller.md").read_text(
        encoding="utf-8")
